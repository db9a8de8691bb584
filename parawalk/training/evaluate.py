"""Evaluation of a trained policy on the robot it will run on (``parawalk eval RUN``).

Each episode starts at the beginning of the reference with a small random perturbation of the
joints (one seed per episode, ``reset_noise`` rad, projected onto the closures) and runs the
deterministic policy until a fall or the end (``max_episode_s`` or the end of the reference).
Per episode it measures:

* ``success``: the whole duration walked without falling;
* ``end``: why the episode ended, ``"time"`` (the full duration) or the environment's
  ``info["termination"]`` (``"base_height"`` or ``"tilt"``: a fall; ``"off_path"``: more than
  ``max_base_position_error`` from the reference base; ``"unstable"``);
* ``joint_rms_rad``: RMS error of the 12 serial joints against the reference;
* ``base_error_m``: horizontal distance between the base and the reference base at the end;
* ``speed_mps``: achieved mean forward speed, next to the reference's over the same span
  (``reference_speed_mps``: the walk starts from rest, so it is below the OCP's nominal speed,
  ``nominal_speed_mps``);
* ``peak_torque_ratio`` / ``rms_torque_ratio``: largest and RMS actuator torque over its limit
  (sampled at the policy rate), per actuator, and their maxima;
* ``closure_pos_m`` / ``closure_rot_rad``: largest loop-closure violation (complete robot);
* ``knee_flexion_min_rad``: the straightest knee (the four-bar's dead centre lies at
  ``robots.battobot.description.KNEE_DEAD_CENTRES[0]``), and on the complete robot
  ``knee_motor_torque_peak_nm`` / ``knee_motor_speed_peak_radps``: the knee motors' largest
  torque and speed (NaN on the simplified model, which has no knee motor).

The policy is the best one kept by the selection during training (``<run>/best``, see
:class:`PolicySelector`), unless asked for the final one or the run has none.

A policy trained on the simplified model is evaluated on the complete robot through closed-loop
inverse kinematics (:class:`~parawalk.training.transfer.SerialPolicyOnComplete`), tracking the
same motion converted to the complete model, which is how it would be deployed. The first episode
is also recorded as an MP4 when offscreen rendering works (``MUJOCO_GL=egl`` or ``osmesa``);
otherwise the video is skipped with a message.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from parawalk.policies import Policy, load_policy
from parawalk.training import checkpoints as ck
from parawalk.training.config import TrainConfig
from parawalk.training.transfer import SerialPolicyOnComplete, complete_gait_path


def serial_gait_path(cfg: TrainConfig) -> Path:
    """The simplified reference of a run (its own, else the package's default)."""
    from parawalk.gaits.reference_gait import default_gait_path

    return Path(cfg.reference) if cfg.reference else default_gait_path("simplified")


def make_eval_env(
    cfg: TrainConfig,
    robot: str,
    work_dir: Path,
    reset_noise: float,
    randomize: bool,
    render_mode: str | None = None,
) -> gym.Env:
    """The environment a policy of run ``cfg`` is evaluated in, on the ``robot`` model."""
    import parawalk.envs  # noqa: F401  (registers the environments)
    from parawalk.envs.config import EnvConfig

    env_cfg = dataclasses.replace(EnvConfig(), actuation=robot, reset_noise_scale=reset_noise)
    kwargs: dict[str, Any] = {**cfg.make_env_kwargs(), "actuation": robot, "config": env_cfg}
    kwargs["randomize"] = randomize
    transfer = cfg.actuation == "simplified" and robot == "complete"
    if transfer:
        kwargs["gait"] = str(complete_gait_path(serial_gait_path(cfg), work_dir))
    elif robot != cfg.actuation:
        raise ValueError(f"a {cfg.actuation} policy cannot be evaluated on the {robot} robot")
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    env = gym.make(cfg.env_id, **kwargs)
    return SerialPolicyOnComplete(env) if transfer else env


def run_episode(
    env: gym.Env, policy: Policy, seed: int, frames: list[np.ndarray] | None = None
) -> dict[str, Any]:
    """One evaluation episode from the start of the reference; its metrics."""
    walk = env.unwrapped
    obs, info = env.reset(seed=seed, options={"time": 0.0})
    x0, x0_ref = walk.data.qpos[:2].copy(), walk.reference_state().qpos[:2].copy()
    limits = walk.model.actuator_forcerange[:, 1]
    sq_err, peak, sq_tau, closure_pos, closure_rot = [], np.zeros(walk.model.nu), 0.0, 0.0, 0.0
    knees = walk.serial_qpos_index[[n.endswith("_knee") for n in walk.robot.serial_joints]]
    knee_motors = [i for i, n in enumerate(walk.robot.actuated_joints) if n.endswith("knee_motor")]
    knee_dofs = [walk.model.jnt_dofadr[walk.model.actuator_trnid[a, 0]] for a in knee_motors]
    flexion_min, knee_torque, knee_speed = np.inf, 0.0, 0.0
    steps, terminated = 0, False
    horizon = min(walk.cfg.termination.max_episode_s, walk.reference.duration)
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        steps += 1
        ref, ser = walk.reference_state(), walk.serial_qpos_index
        sq_err.append(np.mean((walk.data.qpos[ser] - ref.qpos[ser]) ** 2))
        ratio = np.abs(walk.data.actuator_force) / limits
        peak = np.maximum(peak, ratio)
        sq_tau = sq_tau + ratio**2
        closure_pos = max(closure_pos, float(info["closure_pos"]))
        closure_rot = max(closure_rot, float(info["closure_rot"]))
        flexion_min = min(flexion_min, float(walk.data.qpos[knees].min()))
        if knee_motors:
            knee_torque = max(
                knee_torque, float(np.abs(walk.data.actuator_force[knee_motors]).max())
            )
            knee_speed = max(knee_speed, float(np.abs(walk.data.qvel[knee_dofs]).max()))
        if frames is not None:
            frames.append(env.render())
        if terminated or truncated:
            break
    duration = steps * walk.dt
    ref_end = walk.reference_state()
    rms = np.sqrt(sq_tau / steps)
    return {
        "seed": seed,
        "success": bool(not terminated and duration >= horizon - walk.dt),
        "end": (info.get("termination") or "terminated") if terminated else "time",
        "duration_s": duration,
        "target_duration_s": horizon,
        "joint_rms_rad": float(np.sqrt(np.mean(sq_err))),
        "base_error_m": float(np.linalg.norm(walk.data.qpos[:2] - ref_end.qpos[:2])),
        "speed_mps": float((walk.data.qpos[0] - x0[0]) / duration),
        "reference_speed_mps": float((ref_end.qpos[0] - x0_ref[0]) / duration),
        "nominal_speed_mps": float(walk.reference.speed),
        "peak_torque_ratio": float(peak.max()),
        "rms_torque_ratio": float(rms.max()),
        "peak_torque_ratio_per_actuator": peak.tolist(),
        "closure_pos_m": closure_pos,
        "closure_rot_rad": closure_rot,
        "knee_flexion_min_rad": flexion_min,
        "knee_motor_torque_peak_nm": knee_torque if knee_motors else float("nan"),
        "knee_motor_speed_peak_radps": knee_speed if knee_motors else float("nan"),
    }


#: first episode seed of the selection evaluations during training (``parawalk eval`` uses 0..)
SELECTION_SEED = 1000


class PolicySelector:
    """Scores policies during training, on ``cfg.select_robot``, from the start of the reference.

    A policy's score is ``(mean time walked, -mean distance to the reference base at the end)``
    over ``episodes`` episodes (seeds from :data:`SELECTION_SEED`, joint noise ``reset_noise``):
    higher is better, compared as a tuple.
    """

    def __init__(
        self, cfg: TrainConfig, work_dir: Path, episodes: int, reset_noise: float = 0.02
    ) -> None:
        self.env = make_eval_env(cfg, cfg.select_robot, work_dir, reset_noise, randomize=False)
        self.episodes = episodes

    def score(self, policy: Policy) -> dict[str, Any]:
        eps = [run_episode(self.env, policy, SELECTION_SEED + k) for k in range(self.episodes)]
        summary = summarize(eps)
        return {k: summary[k] for k in ("duration_s", "base_error_m", "speed_mps", "success_rate")}

    @staticmethod
    def better(a: dict[str, Any], b: dict[str, Any] | None) -> bool:
        """Whether score ``a`` beats ``b`` (``None``: nothing yet)."""
        if b is None:
            return True
        return (a["duration_s"], -a["base_error_m"]) > (b["duration_s"], -b["base_error_m"])

    def close(self) -> None:
        self.env.close()


def write_video(path: Path, frames: list[np.ndarray], fps: int) -> None:
    import imageio.v2 as imageio

    tmp = path.with_name(f".{path.stem}.tmp.mp4")
    imageio.mimwrite(tmp, frames, fps=fps, macro_block_size=1)
    tmp.replace(path)


def summarize(episodes: list[dict[str, Any]]) -> dict[str, float]:
    """Means over episodes (success as a share), maxima for peaks and violations, and how many
    episodes ended for each reason (``ends``)."""
    mean = {
        k: float(np.mean([e[k] for e in episodes]))
        for k in (
            "success",
            "duration_s",
            "joint_rms_rad",
            "base_error_m",
            "speed_mps",
            "reference_speed_mps",
        )
    }
    worst = {
        k: float(np.max([e[k] for e in episodes]))
        for k in (
            "peak_torque_ratio",
            "rms_torque_ratio",
            "closure_pos_m",
            "closure_rot_rad",
            "knee_motor_torque_peak_nm",
            "knee_motor_speed_peak_radps",
        )
    }
    worst["knee_flexion_min_rad"] = float(np.min([e["knee_flexion_min_rad"] for e in episodes]))
    ends: dict[str, int] = {}
    for e in episodes:
        ends[e["end"]] = ends.get(e["end"], 0) + 1
    return {
        "success_rate": mean.pop("success"),
        **mean,
        "ends": ends,
        "nominal_speed_mps": episodes[0]["nominal_speed_mps"],
        "target_duration_s": episodes[0]["target_duration_s"],
        **worst,
    }


def evaluate(
    run_dir: str | Path,
    robot: str = "complete",
    seeds: int = 5,
    reset_noise: float = 0.02,
    randomize: bool = False,
    video: bool = True,
    out_dir: str | Path | None = None,
    which: str = "best",
) -> dict[str, Any]:
    """Evaluate the policy of ``run_dir`` on ``robot`` over ``seeds`` episodes.

    ``which="best"`` takes the policy kept by the selection during training (``<run>/best``)
    when there is one, else the final policy; ``"final"`` the last one.

    Writes ``eval_<robot>.json`` (and ``eval_<robot>.mp4``) into ``out_dir`` (default: the run
    directory) and returns the summary and the episodes.
    """
    run_dir = Path(run_dir)
    cfg = ck.load_run_config(run_dir)
    out = Path(out_dir) if out_dir is not None else run_dir
    policy_path, chosen = ck.policy_dir(run_dir, which)
    policy = load_policy(policy_path)
    env = make_eval_env(cfg, robot, out, reset_noise, randomize)
    episodes = [run_episode(env, policy, seed) for seed in range(seeds)]
    env.close()
    result: dict[str, Any] = {
        "run": str(run_dir),
        "trained_on": cfg.actuation,
        "robot": robot,
        "policy": chosen,
        "env_steps": policy.metadata.get("env_steps"),
        "reset_noise_rad": reset_noise,
        "randomize": randomize,
        "summary": summarize(episodes),
        "episodes": episodes,
    }
    if video:
        result["video"] = _record(cfg, robot, out, reset_noise, randomize, policy)
    ck.write_json(out / f"eval_{robot}.json", result)
    return result


def _record(
    cfg: TrainConfig, robot: str, out: Path, reset_noise: float, randomize: bool, policy: Policy
) -> str | None:
    """Record the seed-0 episode; ``None`` (and a message) when rendering is unavailable."""
    try:
        env = make_eval_env(cfg, robot, out, reset_noise, randomize, render_mode="rgb_array")
        frames: list[np.ndarray] = []
        run_episode(env, policy, 0, frames)
        fps = env.metadata.get("render_fps", 50)
        env.close()
        path = out / f"eval_{robot}.mp4"
        write_video(path, frames, fps)
    except Exception as exc:  # rendering needs an OpenGL backend (MUJOCO_GL=egl or osmesa)
        print(f"video skipped: offscreen rendering is unavailable ({type(exc).__name__}: {exc})")
        return None
    return str(path)


def format_summary(result: dict[str, Any]) -> str:
    """A few readable lines of an evaluation's summary."""
    s = result["summary"]
    lines = [
        f"{result['run']}: {result['trained_on']} policy on the {result['robot']} robot, "
        f"{len(result['episodes'])} episodes of up to {s['target_duration_s']:.2f} s, "
        f"{result['policy']} policy ({result['env_steps']} steps)",
        f"  success {100 * s['success_rate']:.0f} %   mean duration {s['duration_s']:.2f} s   "
        f"ends: {', '.join(f'{n} {why}' for why, n in s['ends'].items())}",
        f"  joint RMS error {s['joint_rms_rad']:.3f} rad   base error {s['base_error_m']:.3f} m",
        f"  speed {s['speed_mps']:.3f} m/s (reference {s['reference_speed_mps']:.3f} over the "
        f"same time, nominal {s['nominal_speed_mps']:.3f})",
        f"  torque / limit: peak {s['peak_torque_ratio']:.2f}, RMS {s['rms_torque_ratio']:.2f}",
        f"  closure violation {1e3 * s['closure_pos_m']:.3f} mm, {s['closure_rot_rad']:.2e} rad",
    ]
    if result.get("video"):
        lines.append(f"  video {result['video']}")
    return "\n".join(lines)
