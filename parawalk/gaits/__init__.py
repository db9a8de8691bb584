"""Reference gait files: optimal walking trajectories the environment replays and imitates.

See :mod:`parawalk.gaits.reference_gait` (and ``docs/gait_format.md``) for the ``.npz`` layout.

Example::

    from parawalk.gaits import ReferenceGait, default_gait_path

    gait = ReferenceGait.load(default_gait_path("complete"))
"""

from parawalk.gaits.reference_gait import (
    FORMAT_VERSION,
    GaitFileError,
    ReferenceGait,
    default_gait_path,
)

__all__ = ["FORMAT_VERSION", "GaitFileError", "ReferenceGait", "default_gait_path"]
