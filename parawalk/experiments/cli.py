"""``parawalk compare``: the paper's comparison of the complete and simplified models."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import tyro

from parawalk.experiments.paper_comparison.cases import SETUPS, STUDIES, Setup, Study
from parawalk.robots import DEFAULT_ROBOT


@dataclass
class Compare:
    """Complete vs simplified model: reference walk, CoM-weight, speed and stair sweeps."""

    output: Annotated[Path, tyro.conf.arg(aliases=("-o",))] = Path("results/compare")
    """output folder (figures, results.json, summary.md, one record per case)"""
    quick: bool = False
    """a reduced set: 4-step walks, the CoM weight 0, 2 speeds, 1 stair height"""
    jobs: int | None = None
    """parallel processes (default: the cores); with --ray local, the local Ray's CPUs"""
    ray: str | None = None
    """run the cases on Ray (pip install 'parawalk[ray]'): ``local`` starts one on this machine,
    ``auto`` or ``ray://HEAD:10001`` joins a cluster (parawalk installed on every node, the
    output folder shared)"""
    redo: bool = False
    """solve every case again (default: keep the cases an earlier run into the same folder
    finished, so an interrupted comparison resumes)"""
    robot: str = DEFAULT_ROBOT
    """robot to compare (parawalk.robots.ROBOTS)"""
    studies: tuple[Study, ...] = STUDIES
    """the studies to run; the reference walks of both models are always solved"""
    n_steps: int | None = None
    """steps of every walk (default: 8, or 4 with --quick)"""
    setups: tuple[Setup, ...] = SETUPS
    """the cost set-ups: the project's weights, the paper's runs' weights (and stair climb)"""

    def run(self) -> int:
        """Solve the cases and write the report."""
        from parawalk.experiments.paper_comparison import run_comparison
        from parawalk.utils.io import check_output_dir

        if self.jobs is not None and self.jobs < 1:
            raise ValueError(f"--jobs {self.jobs}: give at least one process")
        check_output_dir(self.output, "comparison")
        run_comparison(
            self.output,
            quick=self.quick,
            jobs=self.jobs,
            redo=self.redo,
            robot=self.robot,
            studies=self.studies,
            n_steps=self.n_steps,
            ray=self.ray,
            setups=self.setups,
        )
        return 0


COMMANDS = {"compare": Compare}
