"""``parawalk demo``: the main job of the README, end to end on the embedded robot and defaults.

1. the robot and its linkages' reduction ratios (``parawalk model --plot``);
2. a short walking OCP of both models in the paper's cost set-up, the simplified solution lifted
   onto the complete robot, and the side-by-side table of the paper's comparison (``parawalk
   compare --quick --studies reference --n-steps 2 --setups paper``);
3. the shipped policy walking the complete robot in MuJoCo (``parawalk play``), as a video.

Everything is written under ``--out`` (default ``results/demo``); the paths are printed, then
the commands of the full comparison and of a training, with the time each step took.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import tyro

NEXT_STEPS = """\
Next (their times on two cores: docs/ocp.md and docs/training.md):
  parawalk compare -o results/compare              the paper's whole comparison
  parawalk train --preset warm --task.actuation complete --train.algo rsl-rl --train.steps 600000
                                                   a warm-started PPO run
  parawalk COMMAND --help                          every option of a command, with its default"""


@dataclass
class Demo:
    """The README's main job: the robot, a short OCP of both models, the shipped policy walking."""

    out: Annotated[Path, tyro.conf.arg(aliases=("-o",))] = Path("results/demo")
    """folder of every result"""

    def steps(self) -> list[list[str]]:
        """The ``parawalk`` commands of the demo, in order."""
        out = self.out
        return [
            ["model", "--variant", "complete", "--plot", str(out / "reduction_ratios.png")],
            [
                "compare",
                "--quick",
                "--studies",
                "reference",
                "--n-steps",
                "2",
                "--setups",
                "paper",
                "-o",
                str(out / "compare"),
            ],
            ["play", "-o", str(out / "walk.mp4"), "--width", "480", "--height", "360"],
        ]

    def run(self) -> int:
        """Run the steps in turn; stop at the first that fails."""
        from parawalk.cli import main

        start = time.perf_counter()
        self.out.mkdir(parents=True, exist_ok=True)
        for argv in self.steps():
            print(f"\n$ parawalk {' '.join(argv)}", flush=True)
            step_start = time.perf_counter()
            status = main(argv)
            if status:
                return status
            print(f"({time.perf_counter() - step_start:.0f} s)", flush=True)
        print(f"\nDemo done in {time.perf_counter() - start:.0f} s; results in {self.out}:")
        for path in sorted(self.out.rglob("*")):
            if path.suffix in {".png", ".md", ".mp4"}:
                print(f"  {path}")
        print(NEXT_STEPS)
        return 0


COMMANDS = {"demo": Demo}
