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
  ``nominal_speed_mps``, the episode's command in a commanded task: the episodes' commands
  spread evenly over the task's range, :func:`commands`), and ``speed_error_mps``, the
  achieved minus the reference's;
* ``climb_m``: how much higher the base ends than it started, next to the reference's
  (``reference_climb_m``): 0 on flat ground, the flight's height on the stairs;
* ``peak_torque_ratio`` / ``rms_torque_ratio``: largest and RMS actuator torque over its limit
  (sampled at the policy rate), per actuator, and their maxima;
* ``closure_pos_m`` / ``closure_rot_rad``: largest loop-closure violation (complete robot);
* ``envelope_excess_nm``: largest excess of a motor over its torque-speed envelope at any
  physics substep (``info["envelope_excess"]``); ``peak_speed_ratio``: the largest actuator
  speed over its no-load speed (sampled at the policy rate);
* for each linkage of the robot with dead centres (its spec's ``RobotCfg.linkages``: on the
  BattoBot the knee's four-bar, ``knee``), ``<linkage>_flexion_min_rad``: the smallest value of
  the first joint it drives (the straightest knee, against the lower dead centre), and on the
  complete robot ``<linkage>_motor_torque_peak_nm`` / ``<linkage>_motor_speed_peak_radps``: its
  motors' largest torque and speed (NaN on the simplified model, which has no such motor).

The policy is the best one kept by the selection during training (``<run>/best``, see
:class:`PolicySelector`), unless asked for the final one or the run has none.

A policy trained on the simplified model is evaluated on the complete robot through closed-loop
inverse kinematics (:class:`~parawalk.envs.deployment.SerialPolicyOnComplete`), tracking the
same motion converted to the complete model, which is how it would be deployed. The first episode
is also recorded as an MP4 when offscreen rendering works (``MUJOCO_GL=egl`` or ``osmesa``);
otherwise the video is skipped with a message.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from parawalk.envs.config import TaskCfg
from parawalk.envs.deployment import (
    SerialPolicyOnComplete,
    deployment_task,
    deploys_through_ik,
)
from parawalk.envs.rendering import write_mp4
from parawalk.gaits.conversion import complete_gait_path
from parawalk.policies import Policy, load_policy
from parawalk.robots import Linkage
from parawalk.training import checkpoints as ck
from parawalk.training.config import RunCfg
from parawalk.training.envs import make_env
from parawalk.utils.io import source_commit, versions, write_json

#: per linkage with dead centres, the suffixes of its metrics: the smallest value of its first
#: driven joint (summarised by the minimum), its motors' peak torque and speed (by the maximum)
LINKAGE_MIN = "_flexion_min_rad"
LINKAGE_PEAKS = ("_motor_torque_peak_nm", "_motor_speed_peak_radps")


def make_eval_env(
    run: RunCfg,
    variant: str,
    work_dir: Path,
    reset_noise: float,
    randomize: bool,
    render_mode: str | None = None,
    deployment_bound: float = math.inf,
) -> gym.Env:
    """The environment a policy of ``run`` is evaluated in, on the robot's ``variant`` model:
    the run's task with ``reset_noise`` and the randomisation on or off; a simplified policy on
    the complete robot tracks its references converted by closed-loop inverse kinematics
    (converted once into ``work_dir``), its motor residuals bounded by ``deployment_bound``
    (:func:`~parawalk.envs.deployment.deployment_task`: none by default)."""
    task = run.task
    transfer = deploys_through_ik(task.actuation, variant)
    eval_task = dataclasses.replace(
        task,
        actuation=variant,
        reset_noise_scale=reset_noise,
        randomization=dataclasses.replace(task.randomization, enabled=randomize),
    )
    if transfer:
        eval_task = deployment_task(eval_task, deployment_bound)
        converted = tuple(
            str(complete_gait_path(path, work_dir, task.robot))
            for path in task.gait_files("simplified")
        )
        if task.command.speed_range is not None:
            command = dataclasses.replace(task.command, gaits=converted)
            eval_task = dataclasses.replace(eval_task, command=command)
        elif converted:  # (the standing reference is the same on both models)
            eval_task = dataclasses.replace(eval_task, gait=converted[0])
    env = make_env(run, eval_task, render_mode)
    return SerialPolicyOnComplete(env) if transfer else env


class _LinkageWatch:
    """How close an episode comes to a linkage's dead centres: the smallest value of the first
    joint it drives (both legs), its motors' largest torque and speed (when they are actuated)."""

    def __init__(self, walk: Any, link: Linkage) -> None:
        robot, cfg = walk.robot, walk.robot.cfg
        self.name = link.name
        joints = [robot.serial_joints.index(j) for j in cfg.per_leg(link.joints[:1])]
        self.joint_q = walk.serial_qpos_index[joints]
        actuated = robot.actuated_joints
        self.motors = [actuated.index(m) for m in cfg.per_leg(link.motors) if m in actuated]
        self.motor_v = walk.model.jnt_dofadr[walk.model.actuator_trnid[self.motors, 0]]
        self.joint_min, self.torque, self.speed = np.inf, 0.0, 0.0

    def update(self, data: Any) -> None:
        """Fold in the current state."""
        self.joint_min = min(self.joint_min, float(data.qpos[self.joint_q].min()))
        if self.motors:
            self.torque = max(self.torque, float(np.abs(data.actuator_force[self.motors]).max()))
            self.speed = max(self.speed, float(np.abs(data.qvel[self.motor_v]).max()))

    def metrics(self) -> dict[str, float]:
        """The episode's metrics, named after the linkage."""
        nan = float("nan")
        torque, speed = LINKAGE_PEAKS
        return {
            f"{self.name}{LINKAGE_MIN}": self.joint_min,
            f"{self.name}{torque}": self.torque if self.motors else nan,
            f"{self.name}{speed}": self.speed if self.motors else nan,
        }


def commands(task: TaskCfg, episodes: int) -> list[float | None]:
    """The commanded speed of each of ``episodes`` evaluation episodes: spread evenly over the
    task's command range (both ends included), so that every policy of a commanded task is
    judged on the same speeds from the slowest to the fastest; ``None`` (the reference's own
    speed) without a command."""
    if task.command.speed_range is None:
        return [None] * episodes
    return [float(v) for v in np.linspace(*task.command.speed_range, episodes)]


def run_episode(
    env: gym.Env,
    policy: Policy,
    seed: int,
    frames: list[np.ndarray] | None = None,
    speed: float | None = None,
) -> dict[str, Any]:
    """One evaluation episode from the start of the reference (commanded at ``speed`` in a
    commanded task); its metrics."""
    walk = env.unwrapped
    options: dict[str, float] = {"time": 0.0} | ({} if speed is None else {"speed": speed})
    obs, info = env.reset(seed=seed, options=options)
    x0, x0_ref = walk.data.qpos[:3].copy(), walk.reference_state().qpos[:3].copy()
    limits = walk.model.actuator_forcerange[:, 1]
    sq_err, peak, sq_tau, closure_pos, closure_rot = [], np.zeros(walk.model.nu), 0.0, 0.0, 0.0
    excess, speed_ratio = 0.0, 0.0
    no_load = walk.robot.velocity_limits
    linkages = [_LinkageWatch(walk, link) for link in walk.robot.cfg.singular_linkages]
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
        excess = max(excess, float(info["envelope_excess"]))
        motor_speed = np.abs(walk.data.qvel[walk.actuated_qvel_index]) / no_load
        speed_ratio = max(speed_ratio, float(motor_speed.max()))
        for watch in linkages:
            watch.update(walk.data)
        if frames is not None:
            frames.append(env.render())
        if terminated or truncated:
            break
    duration = steps * walk.dt
    ref_end = walk.reference_state()
    rms = np.sqrt(sq_tau / steps)
    speed = float((walk.data.qpos[0] - x0[0]) / duration)
    reference_speed = float((ref_end.qpos[0] - x0_ref[0]) / duration)
    result = {
        "seed": seed,
        "success": bool(not terminated and duration >= horizon - walk.dt),
        "end": (info.get("termination") or "terminated") if terminated else "time",
        "duration_s": duration,
        "target_duration_s": horizon,
        "joint_rms_rad": float(np.sqrt(np.mean(sq_err))),
        "base_error_m": float(np.linalg.norm(walk.data.qpos[:2] - ref_end.qpos[:2])),
        "speed_mps": speed,
        "reference_speed_mps": reference_speed,
        "speed_error_mps": speed - reference_speed,
        "nominal_speed_mps": walk.speed_command,
        "climb_m": float(walk.data.qpos[2] - x0[2]),
        "reference_climb_m": float(ref_end.qpos[2] - x0_ref[2]),
        "peak_torque_ratio": float(peak.max()),
        "rms_torque_ratio": float(rms.max()),
        "peak_torque_ratio_per_actuator": peak.tolist(),
        "closure_pos_m": closure_pos,
        "closure_rot_rad": closure_rot,
        "envelope_excess_nm": excess,
        "peak_speed_ratio": speed_ratio,
    }
    for watch in linkages:
        result |= watch.metrics()
    return result


#: first episode seed of the selection evaluations during training (``parawalk eval`` uses 0..)
SELECTION_SEED = 1000


class PolicySelector:
    """Scores policies during training, on ``select_variant``, from the start of the reference.

    A policy's score is ``(mean time walked, -mean distance to the reference base at the end)``
    over ``episodes`` episodes (seeds from :data:`SELECTION_SEED`, joint noise ``reset_noise``):
    higher is better, compared as a tuple.
    """

    def __init__(
        self, run: RunCfg, work_dir: Path, episodes: int, reset_noise: float = 0.02
    ) -> None:
        self.env = make_eval_env(
            run, run.train.select_variant, work_dir, reset_noise, randomize=False
        )
        self.episodes = episodes
        self.speeds = commands(run.task, episodes)

    def score(self, policy: Policy) -> dict[str, Any]:
        """Mean time walked, base error, speed and success rate of ``policy`` (a commanded
        task's episodes at speeds spread over its range, :func:`commands`)."""
        eps = [
            run_episode(self.env, policy, SELECTION_SEED + k, speed=v)
            for k, v in enumerate(self.speeds)
        ]
        summary = summarize(eps)
        return {k: summary[k] for k in ("duration_s", "base_error_m", "speed_mps", "success_rate")}

    @staticmethod
    def better(a: dict[str, Any], b: dict[str, Any] | None) -> bool:
        """Whether score ``a`` beats ``b`` (``None``: nothing yet)."""
        if b is None:
            return True
        return (a["duration_s"], -a["base_error_m"]) > (b["duration_s"], -b["base_error_m"])

    def close(self) -> None:
        """Close the evaluation environment."""
        self.env.close()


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
            "nominal_speed_mps",
            "climb_m",
            "reference_climb_m",
        )
    }
    mean["speed_error_rms_mps"] = float(
        np.sqrt(np.mean([e["speed_error_mps"] ** 2 for e in episodes]))
    )
    peaks = (
        "peak_torque_ratio",
        "rms_torque_ratio",
        "closure_pos_m",
        "closure_rot_rad",
        "envelope_excess_nm",
        "peak_speed_ratio",
    )
    peaks += tuple(k for k in episodes[0] if k.endswith(LINKAGE_PEAKS))
    worst = {k: float(np.max([e[k] for e in episodes])) for k in peaks}
    for k in (k for k in episodes[0] if k.endswith(LINKAGE_MIN)):
        worst[k] = float(np.min([e[k] for e in episodes]))
    ends: dict[str, int] = {}
    for e in episodes:
        ends[e["end"]] = ends.get(e["end"], 0) + 1
    return {
        "success_rate": mean.pop("success"),
        **mean,
        "ends": ends,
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
    when there is one, else the final policy; ``"final"`` the last one. The episodes of a
    commanded task are commanded at speeds spread evenly over its range (:func:`commands`).

    Writes ``eval_<robot>.json`` (and ``eval_<robot>.mp4``) into ``out_dir`` (default: the run
    directory) and returns the summary and the episodes.

    Raises:
        ValueError: ``seeds`` below 1 or a negative ``reset_noise`` (before anything is read),
            or a damaged file of the run (the message names it).
    """
    if seeds < 1:
        raise ValueError(f"--seeds must be at least 1 (episodes to evaluate), not {seeds}")
    if not reset_noise >= 0.0:
        raise ValueError(f"--reset-noise must be >= 0 (rad), not {reset_noise}")
    run_dir = Path(run_dir)
    run = ck.load_run_config(run_dir)
    out = Path(out_dir) if out_dir is not None else run_dir
    policy_path, chosen = ck.policy_dir(run_dir, which)
    policy = load_policy(policy_path)
    env = make_eval_env(run, robot, out, reset_noise, randomize)
    speeds = commands(run.task, seeds)
    episodes = [run_episode(env, policy, seed, speed=speeds[seed]) for seed in range(seeds)]
    env.close()
    result: dict[str, Any] = {
        "run": str(run_dir),
        "trained_on": run.task.actuation,
        "robot": robot,
        "policy": chosen,
        "env_steps": policy.metadata.get("env_steps"),
        "reset_noise_rad": reset_noise,
        "randomize": randomize,
        "summary": summarize(episodes),
        "episodes": episodes,
        "versions": versions(),
        "commit": source_commit(),
    }
    if video:
        result["video"] = _record(run, robot, out, reset_noise, randomize, policy)
    write_json(out / f"eval_{robot}.json", result)
    return result


def _record(
    run: RunCfg, robot: str, out: Path, reset_noise: float, randomize: bool, policy: Policy
) -> str | None:
    """Record the seed-0 episode; ``None`` (and a message) when rendering is unavailable."""
    try:
        env = make_eval_env(run, robot, out, reset_noise, randomize, render_mode="rgb_array")
        frames: list[np.ndarray] = []
        run_episode(env, policy, 0, frames, speed=commands(run.task, 1)[0])
        fps = env.metadata.get("render_fps", 50)
        env.close()
        path = write_mp4(frames, out / f"eval_{robot}.mp4", fps)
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
        f"same time, nominal {s['nominal_speed_mps']:.3f}; RMS error "
        f"{s['speed_error_rms_mps']:.3f})",
        f"  climb {s['climb_m']:.3f} m (reference {s['reference_climb_m']:.3f})",
        f"  torque / limit: peak {s['peak_torque_ratio']:.2f}, RMS {s['rms_torque_ratio']:.2f}",
        f"  closure violation {1e3 * s['closure_pos_m']:.3f} mm, {s['closure_rot_rad']:.2e} rad",
    ]
    if result.get("video"):
        lines.append(f"  video {result['video']}")
    return "\n".join(lines)
