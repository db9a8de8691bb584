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
from typing import TYPE_CHECKING, Annotated

import tyro

from parawalk.envs.config import TaskCfg
from parawalk.robots import Variant

if TYPE_CHECKING:
    from parawalk.gaits.reference_gait import ReferenceGait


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
        from parawalk.envs.rendering import check_video_path, write_mp4
        from parawalk.envs.replay import replay_gait

        if self.video:
            check_video_path(self.video)
        task = _actuation(self.cfg, self.actuation, self.gait)
        report = replay_gait(task.gait, task.actuation, config=task, render=self.video is not None)
        print(report.summary())
        if self.video:
            print(f"wrote {write_mp4(report.frames, self.video, fps=report.fps)}")
        return 0


@dataclass
class Play:
    """Render the shipped policy walking, another policy, or a reference gait, to MP4 or MuJoCo's
    viewer."""

    gait: Path | None = None
    """gait file (default: the task's, else the shipped walk); with a gait and no --policy,
    the reference itself is played"""
    policy: Path | None = None
    """policy: a run directory, policy.pt or .onnx (parawalk.policies.load_policy); default:
    the policy shipped for the task's robot, walking its shipped gait"""
    reference_only: bool = False
    """play the reference gait itself (zero residual action), not a policy"""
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
    frames: Path | None = None
    """also write six frames of the rollout, evenly spaced, side by side (PNG)"""
    cfg: Annotated[TaskCfg, tyro.conf.arg(name="task")] = field(default_factory=TaskCfg)
    """the task (feed-forward, PD targets, simulation settings)"""

    def policy_path(self) -> Path | None:
        """The policy to play: the given one; with no gait either, the shipped one of the task's
        robot and motion if it has one; ``None`` with ``--reference-only``."""
        if self.reference_only:
            if self.policy is not None:
                raise ValueError("--reference-only plays no policy: leave out --policy")
            return None
        if self.policy is not None or self.gait is not None:
            return self.policy
        from parawalk.policies import default_policy_path

        shipped = default_policy_path(self.cfg.robot, self.cfg.motion)
        return shipped if (shipped / "policy.pt").is_file() else None

    def run(self) -> int:
        """Roll out from the start of the reference and render it.

        Raises:
            ValueError: an output that cannot be written (checked before anything is rendered),
                or a policy on a model it was not trained for: as ``parawalk eval``, a policy
                plays on its own model, and a simplified one also on the complete robot (through
                closed-loop inverse kinematics, on the complete version of its reference).
        """
        from parawalk.envs.deployment import (
            SerialPolicyOnComplete,
            deployment_task,
            deploys_through_ik,
        )
        from parawalk.envs.rendering import check_video_path, view, write_frame_strip, write_mp4
        from parawalk.envs.replay import replay_gait
        from parawalk.envs.walk_env import WalkEnv

        if not self.human:
            check_video_path(self.output)
        if self.frames is not None and self.frames.suffix != ".png":
            raise ValueError(f"--frames {self.frames}: the strip of frames is a .png file")
        policy, wrap, gait = None, None, None
        actuation = self.actuation
        policy_path = self.policy_path()
        if policy_path is not None:
            from parawalk.policies import load_policy

            print(f"policy: {policy_path}")
            policy = load_policy(policy_path)
            trained = policy.metadata.get("actuation")
            actuation = actuation or trained
            if trained is not None:
                try:
                    through_ik = deploys_through_ik(trained, actuation)
                except ValueError as exc:
                    raise ValueError(f"--policy {policy_path}: {exc}") from None
                if through_ik:
                    gait = _complete_reference(self.gait, self.cfg, policy.metadata)
                    wrap = SerialPolicyOnComplete
        task = _actuation(self.cfg, actuation, self.gait if gait is None else None)
        if wrap is not None:
            task = deployment_task(task)
        if self.human:
            env = WalkEnv(config=task, gait=gait, render_mode="human")
            try:
                view(env if wrap is None else wrap(env), policy)
            finally:
                env.close()
            return 0
        report = replay_gait(
            task.gait if gait is None else gait,
            task.actuation,
            policy=policy,
            config=task,
            render=True,
            width=self.width,
            height=self.height,
            wrap=wrap,
        )
        print(report.summary())
        print(f"wrote {write_mp4(report.frames, self.output, fps=report.fps)}")
        if self.frames is not None:
            print(f"wrote {write_frame_strip(report.frames, self.frames)}")
        return 0


def _complete_reference(gait: Path | None, task: TaskCfg, policy: dict) -> ReferenceGait:
    """The complete robot's version of a simplified policy's reference (the given gait, else
    the task's, else the policy's own, else the robot's shipped simplified walk): the serial
    motion by closed-loop inverse kinematics, as ``parawalk eval`` runs it."""
    from parawalk.gaits.conversion import complete_gait_from_serial
    from parawalk.gaits.reference_gait import ReferenceGait
    from parawalk.robots import load

    source = gait or task.gait or policy.get("reference")
    path = Path(source) if source else Path(task.gait_files("simplified")[0])
    serial = ReferenceGait.load(path)
    if serial.variant == "complete":
        return serial
    return complete_gait_from_serial(serial, load(task.robot, "complete"))


COMMANDS = {"replay": Replay, "play": Play}
