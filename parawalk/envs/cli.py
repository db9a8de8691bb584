"""``parawalk replay`` and ``parawalk play``: reference gaits and policies in MuJoCo.

- ``parawalk replay GAIT.npz``: play the gait with feed-forward torque and PD tracking (zero
  residual) and report how long the robot stays up, tracking errors, closure violation and peak
  actuator torques; ``--video`` also writes an MP4.
- ``parawalk play [--gait FILE] [--policy PATH] -o out.mp4``: render the reference (zero
  residual) or a policy rollout to MP4, or to MuJoCo's viewer with ``--human``.

Both take the whole task configuration (``--task.no-feedforward``, ``--task.sim.timestep
0.0005``..., or ``--config task.json``). Without a display, set ``MUJOCO_GL=egl`` (or
``osmesa``) for the MP4s.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import tyro

from parawalk.envs.config import TaskCfg
from parawalk.robots import Variant


def _actuation(task: TaskCfg, given: str | None, gait: Path | None) -> TaskCfg:
    """The task on the given actuation, else on the gait file's variant, else the task's own."""
    if given is None and gait is not None:
        from parawalk.gaits.reference_gait import ReferenceGait

        if not gait.is_file():
            raise FileNotFoundError(f"gait file not found: {gait}")
        given = ReferenceGait.load(gait).variant or None
    task = dataclasses.replace(task, actuation=given or task.actuation)
    return task if gait is None else dataclasses.replace(task, gait=str(gait))


@dataclass
class Replay:
    """Replay a reference gait in MuJoCo and report tracking, closures and torques."""

    gait: tyro.conf.Positional[Path]
    """gait file (.npz, see parawalk.gaits.reference_gait)"""
    actuation: Variant | None = None
    """model to simulate (default: the gait's variant)"""
    video: Path | None = None
    """also write an MP4 of the replay"""
    cfg: Annotated[TaskCfg, tyro.conf.arg(name="task")] = field(default_factory=TaskCfg)
    """the task (feed-forward, PD targets, simulation settings)"""

    def run(self) -> int:
        """Replay from the gait's start until it ends or the robot falls."""
        from parawalk.envs.rendering import write_mp4
        from parawalk.envs.replay import replay_gait

        task = _actuation(self.cfg, self.actuation, self.gait)
        report = replay_gait(task.gait, task.actuation, config=task, render=self.video is not None)
        print(report.summary())
        if self.video:
            print(f"wrote {write_mp4(report.frames, self.video, fps=report.fps)}")
        return 0


@dataclass
class Play:
    """Render a reference gait or a policy rollout to MP4 (or MuJoCo's viewer)."""

    gait: Path | None = None
    """gait file (default: the task's, else the shipped walk)"""
    policy: Path | None = None
    """policy: a run directory, policy.pt or .onnx (parawalk.policies.load_policy)"""
    actuation: Variant | None = None
    """model to simulate (default: the policy's, else the gait's variant)"""
    output: Annotated[Path, tyro.conf.arg(aliases=("-o",))] = Path("play.mp4")
    """MP4 to write"""
    width: int = 640
    """image width (pixels)"""
    height: int = 480
    """image height (pixels)"""
    human: bool = False
    """MuJoCo's viewer instead of a file"""
    cfg: Annotated[TaskCfg, tyro.conf.arg(name="task")] = field(default_factory=TaskCfg)
    """the task (feed-forward, PD targets, simulation settings)"""

    def run(self) -> int:
        """Roll out from the start of the reference and render it."""
        policy = None
        actuation = self.actuation
        if self.policy is not None:
            from parawalk.policies import load_policy

            policy = load_policy(self.policy)
            actuation = actuation or policy.metadata.get("actuation")
        task = _actuation(self.cfg, actuation, self.gait)
        if self.human:
            from parawalk.envs.rendering import view
            from parawalk.envs.walk_env import WalkEnv

            env = WalkEnv(config=task, render_mode="human")
            try:
                view(env, policy)
            finally:
                env.close()
            return 0
        from parawalk.envs.rendering import write_mp4
        from parawalk.envs.replay import replay_gait

        report = replay_gait(
            task.gait,
            task.actuation,
            policy=policy,
            config=task,
            render=True,
            width=self.width,
            height=self.height,
        )
        print(report.summary())
        print(f"wrote {write_mp4(report.frames, self.output, fps=report.fps)}")
        return 0


COMMANDS = {"replay": Replay, "play": Play}
