"""``parawalk train`` / ``eval`` / ``export`` / ``bench`` / ``play``: PPO on the walking
environment, and its policies rendered.

Every field of the run's configuration tree (:class:`~parawalk.training.config.RunCfg`) is an
option, by its path: ``--task.*`` for the environment (:class:`~parawalk.envs.config.TaskCfg`),
``--train.*`` for the learner (:class:`~parawalk.training.config.TrainCfg`)::

    parawalk train --preset warm --task.actuation complete --train.algo rsl-rl --train.steps 300000
    parawalk train --config runs/a/config.json --train.seed 1      # a run's tree, another seed
    parawalk train --run-dir runs/rsl-rl-complete-warm-s0 --resume  # after Ctrl-C or a kill
    parawalk eval runs/rsl-rl-complete-warm-s0 --seeds 5            # on the complete robot
    parawalk export runs/rsl-rl-complete-warm-s0 -o walk.onnx
    parawalk bench rl --steps 100000 --seeds 2
    parawalk play -o walk.mp4                                       # the shipped policy

``--preset`` picks the learner's starting values (``scratch``, the default, or ``warm``: see
:data:`parawalk.training.config.PRESETS`). Torch and the learning libraries are imported inside
the commands, so the rest of the command line starts fast and works without the ``train`` extra.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, ClassVar, Literal

import tyro

from parawalk.envs.cli import task_for
from parawalk.envs.config import TaskCfg
from parawalk.robots import Variant
from parawalk.training.bench import BenchCfg
from parawalk.training.checkpoints import chosen_policy
from parawalk.training.config import Init, RunCfg, preset

if TYPE_CHECKING:
    from parawalk.gaits.reference_gait import ReferenceGait


@dataclass
class Train:
    """Train a walking policy with PPO (--preset warm: warm-started from the OCP reference)."""

    cfg: Annotated[RunCfg, tyro.conf.arg(name="")] = field(default_factory=RunCfg)
    """the run: task and learner"""
    run_dir: Path | None = None
    """run directory (default: runs/<algo>-<actuation>-<init>-s<seed>)"""
    resume: bool = False
    """continue the run in --run-dir from its last checkpoint, with its own config.json"""
    steps: int | None = None
    """with --resume: the run's new total of environment steps (to extend a finished run)"""

    PRESETS: ClassVar[dict[str, Train]]

    def run(self) -> int:
        """Train, or resume; prints the run directory (exit 130 on Ctrl-C)."""
        from parawalk.training.run import train

        try:
            if self.resume:
                if self.run_dir is None:
                    raise ValueError("--resume needs --run-dir")
                run = train(run_dir=self.run_dir, resume=True, steps=self.steps)
            else:
                if self.steps is not None:
                    raise ValueError("--steps extends a resumed run; a new run takes --train.steps")
                t = self.cfg.train
                default = f"runs/{t.algo}-{self.cfg.task.actuation}-{t.init}-s{t.seed}"
                run = train(self.cfg, self.run_dir or default)
        except KeyboardInterrupt:  # train has said how to resume
            return 130
        print(f"run directory: {run} (TensorBoard: tensorboard --logdir {Path(run) / 'tb'})")
        return 0


Train.PRESETS = {init: Train(cfg=RunCfg(train=preset(init))) for init in typing.get_args(Init)}


@dataclass
class Eval:
    """Evaluate a trained policy on the robot, from the start of the reference."""

    run_dir: tyro.conf.Positional[Path]
    """run directory"""
    robot: Variant = "complete"
    """model the policy walks on (a simplified policy walks the complete one through closed-loop
    inverse kinematics)"""
    seeds: int = 5
    """episodes, one seed each"""
    reset_noise: float = 0.02
    """joint noise at reset (rad)"""
    randomize: bool = False
    """domain randomisation on"""
    video: bool = True
    """write an MP4 of the first episode"""
    final: bool = False
    """evaluate the last policy, not the best one kept during training (<run>/best)"""

    def run(self) -> int:
        """Evaluate and print the summary."""
        from parawalk.training.evaluate import evaluate, format_summary

        result = evaluate(
            self.run_dir,
            robot=self.robot,
            seeds=self.seeds,
            reset_noise=self.reset_noise,
            randomize=self.randomize,
            video=self.video,
            which="final" if self.final else "best",
        )
        print(format_summary(result))
        return 0


@dataclass
class Export:
    """Export a policy to ONNX, checked against torch with onnxruntime."""

    source: tyro.conf.Positional[Path]
    """a run directory (its best policy), <run>/best or a policy.pt"""
    output: Annotated[Path | None, tyro.conf.arg(aliases=("-o",))] = None
    """ONNX file to write (default: <run>/policy.onnx)"""
    final: bool = False
    """export a run's last policy, not its best"""

    def run(self) -> int:
        """Export and report the largest difference to torch."""
        from parawalk.policies import export_onnx
        from parawalk.utils.io import check_output_path

        # a run directory: its best policy (as eval takes it), or its last with --final
        source, chosen = chosen_policy(self.source, "final" if self.final else "best")
        out = check_output_path(
            self.output or self.source / "policy.onnx", ".onnx", "ONNX policy", "an ONNX file"
        )
        error = export_onnx(source, out)
        print(f"wrote {out} from the {chosen} policy (max |onnxruntime - torch| = {error:.2e})")
        return 0


@dataclass
class Bench:
    """Benchmarks: `bench rl` compares PPO set-ups (controls x starts x seeds)."""

    what: tyro.conf.Positional[Literal["rl"]]
    """the benchmark"""
    cfg: Annotated[BenchCfg, tyro.conf.arg(name="")] = field(default_factory=BenchCfg)
    """the cells: learner, budget, seeds, task and the two starts' training configurations"""
    out: Path = Path("results/bench_rl")
    """results folder (resumable: finished cells are kept)"""
    report_only: bool = False
    """train nothing: the report of the cells recorded so far"""

    def run(self) -> int:
        """Run the missing cells (none with --report-only) and print the table."""
        from parawalk.training.bench import format_table, run_bench

        try:
            result = run_bench(self.cfg, self.out, report_only=self.report_only)
        except KeyboardInterrupt:
            print(f"interrupted: the cells are kept in {self.out}; the same command resumes")
            raise
        print(format_table(result))
        print(f"results in {self.out}")
        return 0


@dataclass
class Play:
    """Render the shipped policy walking, another policy, or a reference gait, to MP4 or MuJoCo's
    viewer."""

    gait: Path | None = None
    """gait file (default: the task's, else the shipped walk); with a gait and no --policy,
    the reference itself is played"""
    policy: Path | None = None
    """policy: a run directory (its best policy, as eval and export take it), policy.pt or
    .onnx (parawalk.policies.load_policy); default: the policy shipped for the task's robot,
    walking its shipped gait"""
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
        if self.policy is not None:  # a run directory plays its best policy
            return chosen_policy(self.policy)[0]
        if self.gait is not None:
            return None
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
        from parawalk.envs.rendering import (
            check_frames_path,
            check_video_path,
            view,
            write_frame_strip,
            write_mp4,
        )
        from parawalk.envs.replay import replay_gait
        from parawalk.envs.walk_env import WalkEnv

        if not self.human:
            check_video_path(self.output)
        if self.frames is not None:
            check_frames_path(self.frames)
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
        task = task_for(self.cfg, actuation, self.gait if gait is None else None)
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


COMMANDS = {
    "train": Train,
    "eval": Eval,
    "export": Export,
    "bench": Bench,
    "play": Play,
}
