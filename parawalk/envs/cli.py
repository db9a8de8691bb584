"""``parawalk replay``: a reference gait in MuJoCo.

``parawalk replay GAIT.npz`` plays the gait with feed-forward torque and PD tracking (zero
residual) and reports how long the robot stays up, tracking errors, closure violation and peak
actuator torques; ``--video`` also writes an MP4 (``parawalk play``, which also plays policies,
is the training layer's command line).

It takes the whole task configuration (``--task.no-feedforward``, ``--task.sim.timestep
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
    pass


def task_for(task: TaskCfg, given: str | None, gait: Path | None) -> TaskCfg:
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
        task = task_for(self.cfg, self.actuation, self.gait)
        report = replay_gait(task.gait, task.actuation, config=task, render=self.video is not None)
        print(report.summary())
        if self.video:
            print(f"wrote {write_mp4(report.frames, self.video, fps=report.fps)}")
        return 0


COMMANDS = {"replay": Replay}
