"""Replay a reference gait in the simulator: feed-forward torque plus PD tracking, zero residual.

:func:`replay_gait` runs the walking environment from the start of the reference with a zero
action (optionally a policy) and measures how long the robot stays up, how far it drifts from the
reference, how well the loop closures hold and the peak actuator torques.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from parawalk.envs.config import TaskCfg
from parawalk.envs.walk_env import WalkEnv

#: why the reference alone falls, said after a replay without a policy that fell
OPEN_LOOP_FALL = (
    "  expected: without a policy the reference is tracked open loop (PD on the OCP's motion and "
    "its feed-forward torques, nothing that reacts to a loss of balance), so the small errors "
    "between the OCP's model and the simulation grow until the robot falls; a trained policy "
    "adds that feedback (`parawalk play` renders the shipped one walking)"
)


@dataclass
class ReplayReport:
    """What a replay measured (errors against the reference, over the time the robot was up)."""

    actuation: str
    duration: float
    time_up: float
    fell: bool
    #: why the episode ended early (``WalkEnv``'s ``info["termination"]``), ``""`` if it did not
    end: str
    #: whether a policy acted; without one the reference is tracked open loop (zero residual)
    with_policy: bool
    joint_rms: float
    joint_max: float
    base_max: float
    feet_rms: float
    com_max: float
    closure_pos_max: float
    closure_rot_max: float
    #: frames per second of ``frames`` (the policy rate: real time)
    fps: int
    peak_torque: dict[str, float] = field(default_factory=dict)
    torque_limit: dict[str, float] = field(default_factory=dict)
    frames: list[np.ndarray] = field(default_factory=list, repr=False)

    def summary(self) -> str:
        """The report as readable lines: time up, tracking errors, closures, peak torques."""
        status = f"fell at t = {self.time_up:.2f} s ({self.end})" if self.fell else "stayed up"
        lines = [
            f"{self.actuation}: {status} over a {self.duration:.2f} s reference "
            f"({self.time_up:.2f} s simulated)",
            f"  serial joints: RMS error {self.joint_rms:.4f} rad, max {self.joint_max:.4f} rad",
            f"  base position: max error {self.base_max * 100:.2f} cm;  CoM max error "
            f"{self.com_max * 100:.2f} cm;  feet RMS error {self.feet_rms * 100:.2f} cm",
            f"  closures: max violation {self.closure_pos_max * 1000:.4f} mm, "
            f"{np.degrees(self.closure_rot_max):.4f} deg",
            f"  {'actuator':<22}{'peak |tau| (Nm)':>16}{'limit':>8}",
        ]
        for name, tau in self.peak_torque.items():
            lines.append(f"  {name:<22}{tau:>16.1f}{self.torque_limit[name]:>8.1f}")
        if self.fell and not self.with_policy:
            lines.append(OPEN_LOOP_FALL)
        return "\n".join(lines)


def replay_gait(
    gait: Any,
    actuation: str,
    policy: Callable[[np.ndarray], np.ndarray] | None = None,
    config: TaskCfg | None = None,
    render: bool = False,
    width: int = 640,
    height: int = 480,
    wrap: Callable[[WalkEnv], gym.Env] | None = None,
) -> ReplayReport:
    """Play ``gait`` (path, ``ReferenceGait`` or ``None`` for the default) from its start until
    it ends or the robot falls; ``policy`` maps observations to actions (zero action if ``None``).
    ``wrap`` puts the environment behind the interface the policy acts through (a simplified
    policy on the complete robot: ``parawalk.envs.deployment.SerialPolicyOnComplete``); the
    measures are the simulated robot's. With ``render`` the frames are kept in the report."""
    cfg = config or TaskCfg()
    cfg = dataclasses.replace(
        cfg, termination=dataclasses.replace(cfg.termination, max_episode_s=np.inf)
    )
    env = WalkEnv(
        actuation=actuation,
        gait=gait,
        config=cfg,
        render_mode="rgb_array" if render else None,
        width=width,
        height=height,
    )
    acting = env if wrap is None else wrap(env)
    try:
        obs, _ = acting.reset(seed=0, options={"time": 0.0})
        m, d = env.model, env.data
        names = [m.actuator(i).name for i in range(m.nu)]
        joint_err, feet_err, base_err, com_err = [], [], [], []
        closure_pos = closure_rot = 0.0
        peak = np.zeros(m.nu)
        frames = [env.render()] if render else []
        fell = False
        while True:
            action = (
                np.zeros(acting.action_space.shape) if policy is None else np.asarray(policy(obs))
            )
            obs, _, terminated, truncated, info = acting.step(action)
            err = env.tracking_errors()
            joint_err.append(err["joints"])
            feet_err.append(err["feet"])
            base_err.append(err["base"])
            com_err.append(err["com"])
            closure_pos = max(closure_pos, info["closure_pos"])
            closure_rot = max(closure_rot, info["closure_rot"])
            peak = np.maximum(peak, np.abs(d.actuator_force))
            if render:
                frames.append(env.render())
            if terminated or truncated:
                fell = terminated
                break
        joints = np.array(joint_err)
        return ReplayReport(
            actuation=actuation,
            duration=env.reference.duration,
            time_up=float(info["time"]),
            fell=fell,
            end=info.get("termination", "") if fell else "",
            with_policy=policy is not None,
            joint_rms=float(np.sqrt(np.mean(joints**2))),
            joint_max=float(np.max(np.abs(joints))),
            base_max=float(np.max(base_err)),
            feet_rms=float(np.sqrt(np.mean(np.square(feet_err)))),
            com_max=float(np.max(com_err)),
            closure_pos_max=closure_pos,
            closure_rot_max=closure_rot,
            fps=env.metadata["render_fps"],
            peak_torque=dict(zip(names, peak.tolist(), strict=True)),
            torque_limit=dict(zip(names, env.torque_limits.tolist(), strict=True)),
            frames=frames,
        )
    finally:
        env.close()
