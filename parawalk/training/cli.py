"""``parawalk train`` / ``eval`` / ``export`` / ``bench``: PPO on the walking environment.

Every field of the run's configuration tree (:class:`~parawalk.training.config.RunCfg`) is an
option, by its path: ``--task.*`` for the environment (:class:`~parawalk.envs.config.TaskCfg`),
``--train.*`` for the learner (:class:`~parawalk.training.config.TrainCfg`)::

    parawalk train --preset warm --task.actuation complete --train.algo rsl-rl --train.steps 300000
    parawalk train --config runs/a/config.json --train.seed 1      # a run's tree, another seed
    parawalk train --run-dir runs/rsl-rl-complete-warm-s0 --resume  # after Ctrl-C or a kill
    parawalk eval runs/rsl-rl-complete-warm-s0 --seeds 5            # on the complete robot
    parawalk export runs/rsl-rl-complete-warm-s0 -o walk.onnx
    parawalk bench rl --steps 100000 --seeds 2

``--preset`` picks the learner's starting values (``scratch``, the default, or ``warm``: see
:data:`parawalk.training.config.PRESETS`). Torch and the learning libraries are imported inside
the commands, so the rest of the command line starts fast and works without the ``train`` extra.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, ClassVar, Literal

import tyro

from parawalk.robots import Variant
from parawalk.training.bench import BenchCfg
from parawalk.training.config import Init, RunCfg, preset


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
        except KeyboardInterrupt:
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
        from parawalk.training.checkpoints import CONFIG, policy_dir

        source, chosen = self.source, "given"
        if (source / CONFIG).is_file():  # a run directory: its best policy, as eval takes it
            source, chosen = policy_dir(source, "final" if self.final else "best")
        out = self.output or self.source / "policy.onnx"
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

    def run(self) -> int:
        """Run the missing cells and print the table."""
        from parawalk.training.bench import format_table, run_bench

        result = run_bench(self.cfg, self.out)
        print(format_table(result))
        print(f"results in {self.out}")
        return 0


COMMANDS = {"train": Train, "eval": Eval, "export": Export, "bench": Bench}
