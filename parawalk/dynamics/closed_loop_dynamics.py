"""Forward dynamics of a kinematic tree closed by bilateral constraints (paper eq. 4).

Given the state ``(q, v)`` and the joint torques ``tau``, :class:`ClosedLoopDynamics` solves

    [ M   J^T ] [ ddq     ]   [ tau - b        ]
    [ J   0   ] [ -lambda ] = [ -a_0 - Baumgarte ]

for the accelerations ``ddq`` and the constraint forces ``lambda`` (stacked in constraint
order), with ``J`` the constraint Jacobian and ``a_0`` the acceleration drift of every
constraint (see :mod:`parawalk.dynamics.constraints` for the conventions). The system is solved
by proximal iterations on the system regularised by ``mu`` until the fixed point: it gives the
exact solution when the constraint rows are independent and the least-squares one when they are
redundant (a planar four-bar closed by a 6D weld), where a plain KKT solve returns NaN. The
fixed point does not depend on ``mu``; ``mu`` only trades conditioning for iterations.

The solve is Pinocchio's (``pinocchio.constraintDynamics``), 6D and 3D loops alike.
:meth:`ClosedLoopDynamics.kkt_solve` solves the same system with this module's own rows
(:func:`constraint_rows`), the definition the analytical derivatives differentiate: the two
agree to 1e-10 on 3D loops with Baumgarte gains, on and off the closure manifold
(``tests/test_closures_3d.py``), so the fast solve and the project's derivatives describe one
dynamics. (Pinocchio 4.0 solves 3D loops between two moving joints correctly but differentiates
them wrongly, docs/dynamics.md: only its derivatives are refused for them.)

Example::

    dyn = ClosedLoopDynamics(model, [foot, knee_loop])
    data = dyn.createData()
    ddq = dyn.forward(data, q, v, tau)
    f_knee = dyn.force(data, "knee_loop")
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from parawalk.dynamics.constraints import KinematicConstraint, as_constraint

DEFAULT_ACCURACY = 1e-12
DEFAULT_MU = 1e-6
DEFAULT_MAX_ITER = 50
LOCAL = pin.ReferenceFrame.LOCAL


def require_finite(name: str, value: np.ndarray) -> None:
    """Raise ValueError naming ``name`` and the offending indices when ``value`` is not finite."""
    bad = np.flatnonzero(~np.isfinite(value))
    if bad.size:
        raise ValueError(f"{name} has non-finite entries at indices {bad.tolist()}")


def require_size(name: str, value: np.ndarray, size: int) -> None:
    """Raise ValueError when the vector ``value`` does not have ``size`` entries."""
    if np.shape(value) != (size,):
        raise ValueError(f"{name} must be a vector of size {size}, got shape {np.shape(value)}")


def proximal_solve(
    G: np.ndarray, rhs: np.ndarray, mu: float, accuracy: float, max_iter: int
) -> np.ndarray:
    """Solve ``G y = rhs`` (G symmetric positive semi-definite) by proximal iterations.

    ``y <- y + (G + mu I)^{-1} (rhs - G y)`` from ``y = 0``: this converges to the exact solution
    for an invertible ``G`` and to the minimum-norm one for a consistent singular ``G``, as
    Pinocchio's proximal resolution does for the forward problem. ``(G + mu I)^{-1}`` is formed
    once from its Cholesky factor, so that each iteration is two small matrix products.
    """
    from scipy.linalg import lapack  # here, not at the top: the compiled OCP never imports SciPy

    n = G.shape[0]
    factor, info = lapack.dpotrf(G + mu * np.eye(n))
    if info:
        raise np.linalg.LinAlgError(f"Cholesky factorisation of G + mu I failed (info = {info})")
    inverse, _ = lapack.dpotrs(factor, np.eye(n))
    y = inverse @ rhs
    for _ in range(max_iter):
        step = inverse @ (rhs - G @ y)
        y += step
        if np.abs(step).max() <= accuracy * max(1.0, np.abs(y).max()):
            break
    return y


def classical_acceleration(nu: pin.Motion, a: pin.Motion) -> np.ndarray:
    """Acceleration of a frame origin, ``a_lin + w x v_lin``, from its spatial velocity and
    acceleration in that frame (the linear part of a spatial acceleration lacks ``w x v``)."""
    return a.linear + np.cross(nu.angular, nu.linear)


def constraint_rows(
    model: pin.Model, kin: pin.Data, c: KinematicConstraint
) -> tuple[np.ndarray, np.ndarray, pin.SE3]:
    """Jacobian ``J``, drift ``a_0`` (Baumgarte terms included) and ``1M2`` of constraint ``c``.

    ``kin`` must hold the placements, the frame velocities, the accelerations at ``ddq = 0`` and
    the joint Jacobians of the current state (``computeAllTerms``). A world contact is the case
    ``joint2 = 0``, whose frame has zero velocity, acceleration and Jacobian.

    * 6D (eqs. 8-9): ``J = 1J_1 - 1X2 2J_2``,
      ``a_0 = 1a_1 - 1X2 2a_2 + [1nu_1]x 1nu_2 + Kd nu_c - Kp log6(1M2)``.
    * 3D: the gap ``d = o_p1 - o_p2`` between the two origins, expressed in F1:
      ``J = 1J_1,lin - 1R2 2J_2,lin``, ``a_0 = A_1 - 1R2 A_2 + Kd (v_1 - 1R2 v_2) - Kp 1p2``
      with ``A_i`` the classical acceleration of the origin of F_i in F_i. The constraint rows
      are ``1R_o (d'' + Kd d' + Kp d) = 0``: the error dynamics in the world are exactly those
      of a damped spring, and a constrained motion keeps the origins coincident.
    """
    o1 = kin.oMi[c.joint1] * c.placement1
    m12 = o1.actInv(kin.oMi[c.joint2] * c.placement2)
    j1 = pin.getFrameJacobian(model, kin, c.joint1, c.placement1, LOCAL)
    j2 = pin.getFrameJacobian(model, kin, c.joint2, c.placement2, LOCAL)
    nu1, a1 = c.placement1.actInv(kin.v[c.joint1]), c.placement1.actInv(kin.a[c.joint1])
    nu2, a2 = c.placement2.actInv(kin.v[c.joint2]), c.placement2.actInv(kin.a[c.joint2])
    if c.size == 6:
        nu2_1 = m12.act(nu2)
        jac = j1 - m12.action @ j2
        drift = (a1 - m12.act(a2) + nu1.cross(nu2_1)).vector
        drift += c.kd * (nu1 - nu2_1).vector - c.kp * pin.log6(m12).vector
        return jac, drift, m12
    r12 = m12.rotation
    jac = j1[:3] - r12 @ j2[:3]
    drift = classical_acceleration(nu1, a1) - r12 @ classical_acceleration(nu2, a2)
    drift += c.kd * (nu1.linear - r12 @ nu2.linear) - c.kp * m12.translation
    return jac, drift, m12


def _check_depth_first(model: pin.Model) -> None:
    """Raise ValueError unless the joints of ``model`` are numbered depth first.

    Pinocchio's derivative algorithms assume every subtree occupies a contiguous range of
    joints; a model built by hand in another order gives silently wrong derivatives.
    """
    for i in range(2, model.njoints):
        if model.parents[i] not in model.supports[i - 1]:
            raise ValueError(
                f"joints of model {model.name!r} are not in depth-first order: joint "
                f"{model.names[i]!r} follows {model.names[i - 1]!r} but its parent is "
                f"{model.names[model.parents[i]]!r}; add the joints of each subtree together"
            )


class ClosedLoopDynamicsData:
    """Workspace of :class:`ClosedLoopDynamics`: one per thread / shooting node.

    Attributes:
        pinocchio: Pinocchio data used by ``constraintDynamics`` (and by the "pinocchio"
            derivative back-end, which reads what the forward pass left in it).
        kinematics: Pinocchio data used by the analytical derivative back-end.
        fext: per-joint constraint forces, workspace of the analytical back-end.
        constraint_datas: Pinocchio constraint datas, one per constraint.
        settings: proximal settings; after a Pinocchio solve, ``settings.iter`` is the
            iteration count.
        ddq: accelerations of the last solve.
        lambda_c: stacked constraint forces of the last solve.
        q, v: the state of the last solve (NaN before the first), where the derivatives are.
    """

    def __init__(self, dynamics: ClosedLoopDynamics) -> None:
        model = dynamics.model
        self.pinocchio = model.createData()
        self.kinematics = model.createData()
        self.fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            self.fext.append(pin.Force.Zero())
        self.constraint_datas = pin.StdVec_RigidConstraintData()
        for rcm in dynamics.rigid_models:
            self.constraint_datas.append(rcm.createData())
        pin.initConstraintDynamics(
            model, self.pinocchio, dynamics.rigid_models, self.constraint_datas
        )
        self.settings = pin.ProximalSettings(dynamics.accuracy, dynamics.mu, dynamics.max_iter)
        self.ddq = np.zeros(model.nv)
        self.lambda_c = np.zeros(dynamics.nc)
        self.q = np.full(model.nq, np.nan)
        self.v = np.full(model.nv, np.nan)


class ClosedLoopDynamics:
    """Constrained forward dynamics of ``model`` under foot contacts and loop closures.

    Args:
        model: the kinematic tree (loops cut open).
        constraints: contacts and closures, as :class:`KinematicConstraint` or Pinocchio
            ``RigidConstraintModel`` (LOCAL). Names must be unique.
        accuracy: stopping tolerance of the proximal iterations.
        mu: proximal regularisation; about 1e-6 handles redundant rows in a few iterations.
        max_iter: iteration cap of the proximal solver.
    """

    def __init__(
        self,
        model: pin.Model,
        constraints: Sequence[KinematicConstraint | pin.RigidConstraintModel],
        accuracy: float = DEFAULT_ACCURACY,
        mu: float = DEFAULT_MU,
        max_iter: int = DEFAULT_MAX_ITER,
    ) -> None:
        if not mu > 0.0:
            raise ValueError(f"mu must be > 0, got {mu}")
        _check_depth_first(model)
        self.model = model
        self.constraints = tuple(as_constraint(model, c) for c in constraints)
        names = [c.name for c in self.constraints]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"constraint names must be unique, repeated: {duplicates}")
        self.has_3d_closures = any(c.size == 3 and not c.is_contact for c in self.constraints)
        self.accuracy = accuracy
        self.mu = mu
        self.max_iter = max_iter
        self.rigid_models = pin.StdVec_RigidConstraintModel()
        for c in self.constraints:
            self.rigid_models.append(c.rigid_constraint_model(model))
        offsets = np.cumsum([0] + [c.size for c in self.constraints])
        self.slices = {
            c.name: slice(int(offsets[i]), int(offsets[i + 1]))
            for i, c in enumerate(self.constraints)
        }
        self.nc = int(offsets[-1])
        self.constrained_joints = sorted(
            {j for c in self.constraints for j in (c.joint1, c.joint2) if j > 0}
        )

    def createData(self) -> ClosedLoopDynamicsData:
        """Allocate a workspace for this model."""
        return ClosedLoopDynamicsData(self)

    def forward(
        self, data: ClosedLoopDynamicsData, q: np.ndarray, v: np.ndarray, tau: np.ndarray
    ) -> np.ndarray:
        """Check the inputs, then solve the constrained dynamics; returns ``data.ddq``."""
        model = self.model
        for name, value, size in (("q", q, model.nq), ("v", v, model.nv), ("tau", tau, model.nv)):
            require_size(name, value, size)
            require_finite(name, value)
        return self.solve(data, q, v, tau)

    def solve(
        self, data: ClosedLoopDynamicsData, q: np.ndarray, v: np.ndarray, tau: np.ndarray
    ) -> np.ndarray:
        """Solve the constrained dynamics without input checks (hot path of the OCP), with
        Pinocchio's ``constraintDynamics``, for every model (the same solution as
        :meth:`kkt_solve`, several times faster: ``docs/dynamics.md``)."""
        data.q[:], data.v[:] = q, v
        data.ddq[:] = pin.constraintDynamics(
            self.model,
            data.pinocchio,
            q,
            v,
            tau,
            self.rigid_models,
            data.constraint_datas,
            data.settings,
        )
        data.lambda_c[:] = data.pinocchio.lambda_c
        return data.ddq

    def kkt_solve(
        self, data: ClosedLoopDynamicsData, q: np.ndarray, v: np.ndarray, tau: np.ndarray
    ) -> np.ndarray:
        """Solve eq. 4 with the rows of :func:`constraint_rows`, without input checks.

        Elimination through the Delassus matrix: with ``X = M^{-1} J^T`` and the free
        acceleration ``ddq_f = M^{-1} (tau - b)``, ``G lambda = -(a_0 + J ddq_f)`` with
        ``G = J X`` is solved by the same proximal iterations as Pinocchio's (``mu``,
        ``accuracy``, ``max_iter`` of this model), then ``ddq = ddq_f + X lambda``. The relative
        placements ``1M2`` are left in ``data.constraint_datas[k].c1Mc2`` for the analytical
        derivatives.
        """
        from scipy.linalg import lapack  # see proximal_solve

        model, kin = self.model, data.pinocchio
        data.q[:], data.v[:] = q, v
        pin.computeAllTerms(model, kin, q, v)
        jac = np.empty((self.nc, model.nv))
        drift = np.empty(self.nc)
        for c, cdata in zip(self.constraints, data.constraint_datas, strict=True):
            rows = self.slices[c.name]
            jac[rows], drift[rows], cdata.c1Mc2 = constraint_rows(model, kin, c)
        factor, info = lapack.dpotrf(kin.M)  # upper triangle, as computeAllTerms fills it
        if info:
            raise np.linalg.LinAlgError(f"Cholesky factorisation of M failed (info = {info})")
        free, _ = lapack.dpotrs(factor, tau - kin.nle)
        x, _ = lapack.dpotrs(factor, jac.T)
        lam = proximal_solve(jac @ x, -(drift + jac @ free), self.mu, self.accuracy, self.max_iter)
        data.lambda_c[:] = lam
        data.ddq[:] = free + x @ lam
        return data.ddq

    def force(self, data: ClosedLoopDynamicsData, name: str) -> np.ndarray:
        """Force of constraint ``name`` (6 or 3 entries, expressed in its frame F1)."""
        return data.lambda_c[self.slices[name]]
