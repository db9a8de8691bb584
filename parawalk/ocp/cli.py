"""``parawalk gait``: one walking OCP from the command line.

Every field of :class:`~parawalk.ocp.config.OcpCfg` is an option, by its path in the tree::

    parawalk gait --variant complete --gait.speed 0.5 --gait.n-steps 8 -o walk.npz
    parawalk gait --variant simplified --stair-height 0.05 --gait.n-steps 6 -o stairs.npz
    parawalk gait --weights.com-height 500 --options.closure-kp 0 --options.closure-kd 0 -o g.npz
    parawalk gait --config cfg.json -o walk.npz       # an OcpCfg file; the options override it
    parawalk gait --stair-height 0.05 --gait.n-steps 6 --warm-start stairs_2cm.npz -o s.npz

The solution is written as a reference gait (:mod:`parawalk.gaits.reference_gait`) whose
metadata holds the whole configuration, the command that reproduces it and its mark
(``feasibility``: not converged, over a torque limit, out of the friction cone or the sole, loops
open), which the environment, ``parawalk replay`` and ``parawalk play`` refuse unless told
``--task.allow-infeasible-reference``. The command exits 1 on a gait marked infeasible.
"""

from __future__ import annotations

import dataclasses
import shlex
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import tyro

from parawalk.ocp.config import OcpCfg
from parawalk.utils.config import to_dict, to_flags

if TYPE_CHECKING:
    from parawalk.gaits.pattern import Gait as GaitPattern

#: the gait's timing that ``--stair-height`` sets unless given (the reference's stair timing,
#: :meth:`parawalk.gaits.pattern.Gait.stairs`)
STAIR_TIMING = ("single_support_nodes", "double_support_nodes")


def climb(gait: GaitPattern, height: float) -> GaitPattern:
    """``gait`` up stairs of ``height`` (``--stair-height``): one stair up per step, with the
    stair timing of :meth:`~parawalk.gaits.pattern.Gait.stairs` unless ``gait`` has a timing of
    its own (one other than the flat walk's default).

    Raises:
        ValueError: ``gait`` with step heights of its own, or a height out of range, naming
            the option.
    """
    from parawalk.gaits.pattern import Gait as GaitPattern

    if gait.step_heights:
        raise ValueError(
            "--stair-height sets the step heights (one stair up per step): leave out "
            "--gait.step-heights, or give the heights without --stair-height"
        )
    flat = GaitPattern()
    kept = {
        k: v
        for k, v in to_dict(gait).items()
        if k != "step_heights" and (k not in STAIR_TIMING or v != getattr(flat, k))
    }
    try:
        return GaitPattern.stairs(height, **kept)
    except ValueError as exc:
        raise ValueError(f"--stair-height {height}: {exc}") from None


@dataclass
class Gait:
    """Solve a walking OCP with FDDP (from `--initial-guess` or `--warm-start`) and write a gait
    file (.npz)."""

    output: Annotated[Path, tyro.conf.arg(aliases=("-o",))]
    """gait file to write"""
    cfg: Annotated[OcpCfg, tyro.conf.arg(name="")] = field(default_factory=OcpCfg)
    """the OCP: robot, variant, gait, weights, dynamics and solver settings"""
    stair_height: float = 0.0
    """climb stairs of this height (m, at most 0.2), every step one stair up, with the stair
    timing of the reference (single support 0.5 s, double support 0.1 s) unless
    --gait.single-support-nodes or --gait.double-support-nodes is given; 0 is flat ground"""
    warm_start: Path | None = None
    """a gait file whose solution starts FDDP instead of ``--initial-guess``: a solved walk of
    the same robot, variant and number of nodes (continuation from a neighbouring speed or
    stair height)"""
    quiet: bool = False
    """no per-iteration progress"""

    def run(self) -> int:
        """Solve, write the gait, print its summary; exit 1 if the gait is marked infeasible
        (FDDP did not converge, or a physical check failed: see
        :mod:`parawalk.gaits.feasibility`).

        Raises:
            ValueError: a walk without steps or stairs out of range, or a warm start of another
                robot, variant or length (naming the option), before anything is solved.
        """
        from parawalk.ocp.solve import solve_gait
        from parawalk.robots import load
        from parawalk.utils.io import check_output_path

        check_output_path(self.output, ".npz", "gait", "a .npz file")  # before the solve
        cfg = self.cfg
        if cfg.gait.n_steps < 1:
            raise ValueError(
                f"--gait.n-steps {cfg.gait.n_steps}: a walk takes at least one step (the "
                "environment's standing reference is --task.gait standing)"
            )
        if self.stair_height:
            cfg = dataclasses.replace(cfg, gait=climb(cfg.gait, self.stair_height))
        robot = load(cfg.robot, cfg.variant)
        gait = cfg.gait
        init = self._warm_start(robot.name, robot.variant, gait.n_nodes)
        print(
            f"{robot.name}/{robot.variant}: {gait.n_steps} steps at {gait.speed} m/s, "
            f"{gait.n_nodes} nodes ({gait.duration:.2f} s)",
            flush=True,
        )
        argv = ["parawalk", "gait", *to_flags(self.cfg, OcpCfg())]
        if self.stair_height:
            argv += ["--stair-height", repr(self.stair_height)]
        if self.warm_start is not None:
            argv += ["--warm-start", str(self.warm_start)]
        command = shlex.join([*argv, "-o", str(self.output)])
        gait_file, _, summary = solve_gait(
            cfg, robot, verbose=not self.quiet, command=command, init=init
        )
        path = gait_file.save(self.output)
        print(summary)
        print(f"wrote {path}")
        return 0 if gait_file.metadata["feasibility"]["feasible"] else 1

    def _warm_start(self, robot: str, variant: str, n_nodes: int) -> tuple[list, list] | None:
        """The states and controls of the ``--warm-start`` gait, checked against the OCP."""
        if self.warm_start is None:
            return None
        from parawalk.gaits.reference_gait import ReferenceGait

        ref = ReferenceGait.load(self.warm_start)
        if (ref.robot, ref.variant) != (robot, variant) or ref.n_intervals != n_nodes:
            raise ValueError(
                f"--warm-start {self.warm_start}: a {ref.robot}/{ref.variant} gait of "
                f"{ref.n_intervals} nodes, the OCP is {robot}/{variant} with {n_nodes} nodes"
            )
        return list(ref.xs), list(ref.tau)


COMMANDS = {"gait": Gait}
