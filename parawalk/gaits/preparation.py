"""A task's reference gait, resolved, read, checked and lengthened: everything about the gait
that precedes its conversion to a simulator's coordinates.

- :func:`shipped_gait` and :func:`shipped_library`: the one choice of a robot's default gait
  for a motion (the shipped file, or none: a standing reference) and of its speed library;
- :func:`check_feasible`: the refusal of a gait its OCP marked infeasible;
- :func:`prepared_gait`: a gait checked and, if it walks and is short, lengthened to a
  duration by steady gait cycles (:func:`parawalk.gaits.extend.extend_gait`).
"""

from __future__ import annotations

from pathlib import Path

from parawalk.gaits.extend import cycle_starts, extend_gait
from parawalk.gaits.feasibility import Feasibility, InfeasibleGaitError, gait_feasibility
from parawalk.gaits.reference_gait import SPEED_LIBRARY, ReferenceGait, default_gait_path
from parawalk.robots import Robot


def shipped_gait(
    variant: str, robot: str, motion: str = "walk", stair_height: float = 0.05
) -> Path | None:
    """The gait file shipped for ``robot``'s ``variant`` and ``motion`` (the climb of
    ``stair_height`` for ``"stairs"``); ``None`` for a robot that ships no walk, whose default
    reference is standing.

    Raises:
        FileNotFoundError: no shipped climb of that height, or no shipped ``motion`` other than
            the walk (the message says how to make one or give a file).
    """
    path = default_gait_path(variant, robot, motion, stair_height)
    if path.is_file():
        return path
    if motion == "stairs":
        raise FileNotFoundError(
            f"no shipped climb of {stair_height} m stairs for the {robot} {variant} model "
            f"({path.name}); solve one with `parawalk gait --robot {robot} --variant {variant} "
            f"--stair-height {stair_height} --gait.n-steps 6 -o stairs.npz` and give it as the "
            "gait"
        )
    if motion != "walk":
        raise FileNotFoundError(
            f"no shipped {motion!r} reference for the {robot} {variant} model ({path.name}): "
            "give a gait file"
        )
    return None


def shipped_library(variant: str, robot: str) -> tuple[Path, ...]:
    """The walks of ``robot``'s ``variant`` that make its default speed library, one per speed
    of :data:`~parawalk.gaits.reference_gait.SPEED_LIBRARY` (some may be missing)."""
    return tuple(default_gait_path(variant, robot, motion) for motion in SPEED_LIBRARY)


def check_feasible(verdict: Feasibility, source: str = "the gait") -> None:
    """Refuse a gait (read from ``source``) whose verdict is infeasible: its mark, or, for a file
    written before the mark, its solver status and checks
    (:func:`parawalk.gaits.feasibility.gait_feasibility`).

    Raises:
        InfeasibleGaitError: naming ``source``, the reasons and how to use it anyway.
    """
    if not verdict.feasible:
        raise InfeasibleGaitError(
            f"{source} is marked infeasible: {'; '.join(verdict.reasons)}; to imitate it anyway "
            "set TaskCfg.allow_infeasible_reference (--task.allow-infeasible-reference)"
        )


def prepared_gait(
    gait: ReferenceGait,
    robot: Robot,
    duration: float,
    extend: bool = True,
    allow_infeasible: bool = False,
    source: str = "the gait",
) -> ReferenceGait:
    """``gait`` checked (:func:`check_feasible`, unless ``allow_infeasible``) and, with
    ``extend``, a walking gait of ``robot``'s model (one whose metadata gives its step timing,
    as the OCP writes it) shorter than ``duration`` lengthened by steady gait cycles; any other
    gait as it is.

    Raises:
        InfeasibleGaitError: the gait is marked infeasible and ``allow_infeasible`` is false.
    """
    if not allow_infeasible:
        check_feasible(gait_feasibility(gait.metadata), source)
    if extend and (gait.variant or robot.variant) == robot.variant and cycle_starts(gait):
        return extend_gait(gait, robot, duration)  # unchanged when already long enough
    return gait
