"""``parawalk demo``: the main job of the README, on the embedded robot and defaults.

1. the robot summary and its linkages' reduction ratios (``parawalk model --plot``);
2. the quick version of the paper's comparison (``parawalk compare --quick``): walking OCPs on
   the complete and the simplified model, lifting, figures and a Markdown table.

Everything is written under ``--out`` (default ``results/demo``), and the paths are printed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import tyro


@dataclass
class Demo:
    """The README's main job: robot summary, reduction ratios, quick OCP comparison."""

    out: Annotated[Path, tyro.conf.arg(aliases=("-o",))] = Path("results/demo")
    """folder of every result"""

    def run(self) -> int:
        """Run the steps in turn; stop at the first that fails."""
        from parawalk.cli import main

        out = self.out
        out.mkdir(parents=True, exist_ok=True)
        steps = [
            ["model", "--variant", "complete", "--plot", str(out / "reduction_ratios.png")],
            ["compare", "--quick", "-o", str(out / "compare")],
        ]
        for argv in steps:
            print(f"\n$ parawalk {' '.join(argv)}", flush=True)
            status = main(argv)
            if status:
                return status
        print(f"\nDemo results are in {out.resolve()}:")
        for path in sorted(out.rglob("*")):
            if path.suffix in {".png", ".md", ".mp4"}:
                print(f"  {path}")
        return 0


COMMANDS = {"demo": Demo}
