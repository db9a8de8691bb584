"""Walking data: gait patterns and reference gait files (solved or lifted walking motions).

* :class:`Gait` / :class:`ContactSchedule` (:mod:`parawalk.gaits.pattern`): how a biped walks,
  node by node;
* :class:`ReferenceGait` / :class:`GaitLayout` (:mod:`parawalk.gaits.reference_gait`, and
  ``docs/gait_format.md`` for the ``.npz`` layout): a walking motion with the names of its
  columns, that the environment replays and imitates;
* :func:`parawalk.gaits.extend.extend_gait`: a longer walk by repeating a steady cycle;
* :func:`gait_feasibility` (:mod:`parawalk.gaits.feasibility`): whether a solved or lifted walk
  can be used as a reference, and why not.

Example::

    from parawalk.gaits import ReferenceGait, default_gait_path

    gait = ReferenceGait.load(default_gait_path("complete"))
"""

from parawalk.gaits.feasibility import Feasibility, InfeasibleGaitError, gait_feasibility
from parawalk.gaits.pattern import ContactSchedule, Gait
from parawalk.gaits.reference_gait import (
    FORMAT_VERSION,
    GaitFileError,
    GaitLayout,
    ReferenceGait,
    default_gait_path,
)

__all__ = [
    "FORMAT_VERSION",
    "ContactSchedule",
    "Feasibility",
    "Gait",
    "GaitFileError",
    "GaitLayout",
    "InfeasibleGaitError",
    "ReferenceGait",
    "default_gait_path",
    "gait_feasibility",
]
