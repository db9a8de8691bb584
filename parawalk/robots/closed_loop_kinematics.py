"""Kinematics of closed chains: closure residuals, projection onto the closure manifold,
forward/inverse closed-loop kinematics and the transmission Jacobian.

A closure is a Pinocchio ``RigidConstraintModel`` (LOCAL) between frame c1 (on ``joint1``) and
frame c2 (on ``joint2``). A 6D one (``CONTACT_6D``, a weld) has the paper's eq. (7) as residual,
``Log(1M2)``, and as Jacobian the right-trivialised derivative ``Jlog6(1M2) (J_c2 - 2X1 J_c1)``;
a 3D one (``CONTACT_3D``, a spherical joint closed by a constraint) the position ``1p2`` of c2's
origin in c1 (3 rows), whose Jacobian is ``1R2`` times the linear rows of ``J_c2 - 2X1 J_c1``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin


class ClosureError(RuntimeError):
    """No closed configuration exists for the request (outside the linkage's range).

    ``open_closures`` names the closures that stayed open (empty when unknown)."""

    def __init__(self, message: str, open_closures: Sequence[str] = ()) -> None:
        super().__init__(message)
        self.open_closures = tuple(open_closures)


def closure_residual(
    model: pin.Model, data: pin.Data, closures: Sequence[pin.RigidConstraintModel], q: np.ndarray
) -> np.ndarray:
    """Stacked residuals of every closure at ``q``: ``Log(1M2)`` (6 rows) for a 6D closure,
    ``1p2`` (3 rows) for a 3D one."""
    pin.forwardKinematics(model, data, q)
    return (
        np.concatenate([_relative_placement(data, c)[1] for c in closures])
        if closures
        else (np.zeros(0))
    )


def _relative_placement(data: pin.Data, c: pin.RigidConstraintModel) -> tuple[pin.SE3, np.ndarray]:
    oMc1 = data.oMi[c.joint1_id] * c.joint1_placement
    oMc2 = data.oMi[c.joint2_id] * c.joint2_placement
    c1Mc2 = oMc1.actInv(oMc2)
    if c.type == pin.ContactType.CONTACT_3D:
        return c1Mc2, c1Mc2.translation.copy()
    return c1Mc2, pin.log6(c1Mc2).vector


def closure_rows(closures: Sequence[pin.RigidConstraintModel]) -> list[slice]:
    """The rows of each closure in the stacked residual (6 for a 6D closure, 3 for a 3D one)."""
    out, start = [], 0
    for c in closures:
        n = 3 if c.type == pin.ContactType.CONTACT_3D else 6
        out.append(slice(start, start + n))
        start += n
    return out


def closure_jacobian(
    model: pin.Model, data: pin.Data, closures: Sequence[pin.RigidConstraintModel], q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Residual and its exact Jacobian with respect to the configuration tangent (rows x nv)."""
    pin.computeJointJacobians(model, data, q)
    res, jac = [], []
    for c in closures:
        c1Mc2, err = _relative_placement(data, c)
        J1 = c.joint1_placement.toActionMatrixInverse() @ pin.getJointJacobian(
            model, data, c.joint1_id, pin.LOCAL
        )
        J2 = c.joint2_placement.toActionMatrixInverse() @ pin.getJointJacobian(
            model, data, c.joint2_id, pin.LOCAL
        )
        relative = J2 - c1Mc2.toActionMatrixInverse() @ J1  # twist of c2 from c1, in c2
        if c.type == pin.ContactType.CONTACT_3D:
            jac.append(c1Mc2.rotation @ relative[:3])
        else:
            jac.append(pin.Jlog6(c1Mc2) @ relative)
        res.append(err)
    if not closures:
        return np.zeros(0), np.zeros((0, model.nv))
    return np.concatenate(res), np.vstack(jac)


def project(
    model: pin.Model,
    closures: Sequence[pin.RigidConstraintModel],
    q: np.ndarray,
    fixed_dofs: Sequence[int] = (),
    tol: float = 1e-12,
    max_iter: int = 50,
    max_step: float = 0.5,
    data: pin.Data | None = None,
) -> tuple[np.ndarray, int]:
    """Project ``q`` onto the closure manifold, holding the velocity indices ``fixed_dofs``.

    Gauss-Newton with a least-norm step on the free dofs (so the free joints move as little as
    possible), each step shortened to at most ``max_step`` (rad or m) on any dof. Returns the
    closed configuration and the number of iterations. ``data``: a data of ``model`` to work
    in (default a new one).

    Raises:
        ClosureError: if the residual does not fall below ``tol`` (the fixed joints ask for a
            configuration outside the linkage's range, or the linkage is singular there).
    """
    data = model.createData() if data is None else data
    free = np.setdiff1d(np.arange(model.nv), np.asarray(fixed_dofs, dtype=int))
    q = np.array(q, dtype=float)
    err = np.inf
    for it in range(max_iter + 1):
        res, jac = closure_jacobian(model, data, closures, q)
        err = float(np.max(np.abs(res))) if res.size else 0.0
        if err < tol:
            return q, it
        if not np.isfinite(err) or it == max_iter:
            break
        dq = np.zeros(model.nv)
        dq[free] = -np.linalg.lstsq(jac[:, free], res, rcond=1e-10)[0]
        # a step of at most max_step rad per joint: a full Gauss-Newton step far from the
        # manifold can wind a passive joint round onto another branch of the linkage
        dq *= min(1.0, max_step / max(float(np.abs(dq).max()), 1e-300))
        q = pin.integrate(model, q, dq)
    res = closure_residual(model, data, closures, q)
    still_open = [
        c.name
        for c, rows in zip(closures, closure_rows(closures), strict=True)
        if not np.all(np.abs(res[rows]) < tol)
    ]
    raise ClosureError(
        f"no closed configuration found: closure residual {err:.3g} after {max_iter} iterations "
        f"(the fixed joints are outside the linkage's range, or at a singularity; open: "
        f"{', '.join(still_open)})",
        still_open,
    )


def transmission_jacobian(
    model: pin.Model,
    closures: Sequence[pin.RigidConstraintModel],
    q: np.ndarray,
    input_dofs: Sequence[int],
    output_dofs: Sequence[int],
    held_dofs: Sequence[int] = (),
    data: pin.Data | None = None,
) -> np.ndarray:
    """d(output velocities)/d(input velocities) on the closure manifold at ``q``.

    Every dof that is neither an input nor held fixed (``held_dofs``, e.g. the floating base)
    adjusts to keep the closures satisfied. Inputs are typically the motors and outputs the serial
    joints (or the reverse). ``data``: a data of ``model`` to work in (default a new one).
    Raises :class:`ClosureError` at a singularity of the linkage.
    """
    data = model.createData() if data is None else data
    _, jac = closure_jacobian(model, data, closures, q)
    inputs = np.asarray(input_dofs, dtype=int)
    dependent = np.setdiff1d(
        np.arange(model.nv), np.concatenate([inputs, np.asarray(held_dofs, int)])
    )
    Jd = jac[:, dependent]
    if np.linalg.matrix_rank(Jd, tol=1e-9) < min(Jd.shape):
        raise ClosureError("the linkage is singular at this configuration")
    sol = -np.linalg.lstsq(Jd, jac[:, inputs], rcond=None)[0]
    full = np.zeros((model.nv, len(inputs)))
    full[dependent] = sol
    full[inputs] = np.eye(len(inputs))
    return full[np.asarray(output_dofs, dtype=int)]
