"""How far the simulated loop closures are open: the metric of the weld constraints.

MuJoCo's welds are soft, so a moving linkage opens slightly; :func:`closure_violation` measures
the largest opening, reported by the environment every step (``info["closure_pos"]``,
``info["closure_rot"]``).
"""

from __future__ import annotations

import mujoco
import numpy as np


def _quat_to_mat(quat: np.ndarray) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of unit quaternions (n, 4), MuJoCo order (w, x, y, z)."""
    w, x, y, z = quat.T
    return np.stack(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    ).transpose(2, 0, 1)


def closure_violation(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
    """Largest position (m) and rotation (rad) error of the weld closures at the current
    kinematics (``data.xpos``, ``data.xmat``); zeros for a model without welds."""
    welds = np.flatnonzero(model.eq_type == mujoco.mjtEq.mjEQ_WELD)
    if welds.size == 0:
        return 0.0, 0.0
    b1, b2 = model.eq_obj1id[welds], model.eq_obj2id[welds]
    R1, R2 = data.xmat[b1].reshape(-1, 3, 3), data.xmat[b2].reshape(-1, 3, 3)
    eq = model.eq_data[welds]
    p1 = data.xpos[b1] + np.einsum("nij,nj->ni", R1, eq[:, 3:6])
    p2 = data.xpos[b2] + np.einsum("nij,nj->ni", R2, eq[:, 0:3])
    err = np.einsum("nji,njk->nik", R1 @ _quat_to_mat(eq[:, 6:10]), R2)
    cos = (np.trace(err, axis1=1, axis2=2) - 1.0) / 2.0
    return (
        float(np.max(np.linalg.norm(p1 - p2, axis=1))),
        float(np.max(np.arccos(np.clip(cos, -1.0, 1.0)))),
    )
