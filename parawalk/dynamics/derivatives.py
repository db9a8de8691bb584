"""Derivatives of the closed-loop constrained dynamics: d(ddq, lambda)/d(q, v, tau).

Two back-ends, both called right after :meth:`ClosedLoopDynamics.forward` at the same state:

* ``"analytical"`` (:func:`analytical_derivatives`): the paper's derivation (Sec. III), written
  out here. Differentiating ``M ddq + b - J^T lambda = tau`` and ``a(q, v, ddq) = 0`` at the
  solution gives (paper eq. 5)

      [ M  -J^T ] [ d ddq    ]   [ d tau - dID/dz ]
      [ J   0   ] [ d lambda ] = [ -da/dz         ]

  where ``ID(q, v, ddq, lambda) = M ddq + b - J^T lambda`` (eq. 6, 16) and ``a`` is the
  constraint acceleration with its Baumgarte terms, both differentiated with ``ddq`` and
  ``lambda`` held fixed. For a closure between two moving joints, ``a`` is the sum of the terms
  gamma_1 - gamma_2 + gamma_3 of eq. 9, whose derivatives are eqs. 11, 13 and 15, and the
  derivative of ``ID`` includes the change of the closure force seen by the second joint,
  eqs. 18-19. Pinocchio supplies the rigid-body building blocks only (RNEA derivatives with
  external forces, frame velocity/acceleration derivatives, frame Jacobians, M^{-1}). The
  block system is solved through the Delassus matrix ``G = J M^{-1} J^T`` with the same proximal
  iterations as the forward solve, so redundant rows are handled and the result carries no
  bias from ``mu``.
* ``"pinocchio"`` (:func:`pinocchio_derivatives`):
  ``pinocchio.computeConstraintDynamicsDerivatives``, given the proximal settings of the forward
  solve so that it iterates to the same fixed point. (With its default settings, ``mu = 0`` and
  a single iteration, it differentiates the system regularised by the ``mu`` of the forward
  pass instead, an error of about ``mu / sigma_min(G)``: 1e-5 relative was measured on the
  random humanoid with ``mu = 1e-6``.)

Example::

    dyn = ClosedLoopDynamics(model, constraints)
    data = dyn.createData()
    dyn.forward(data, q, v, tau)
    d = constrained_dynamics_derivatives(dyn, data, q, v, backend="analytical")
    d.ddq_dq, d.dlambda_dtau
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.linalg import lapack

from parawalk.dynamics.closed_loop_dynamics import ClosedLoopDynamics, ClosedLoopDynamicsData
from parawalk.dynamics.constraints import KinematicConstraint

BACKENDS = ("analytical", "pinocchio")
LOCAL = pin.ReferenceFrame.LOCAL
# Proximal parameter of the derivative solve, relative to the largest diagonal entry of G: small
# enough for 2 to 4 iterations to reach 1e-12 even when G is ill-conditioned (the forward mu is
# absolute and may need ten), large enough for a stable Cholesky factorisation of G + mu I.
DERIVATIVE_MU_RELATIVE = 1e-10


@dataclass
class ConstrainedDynamicsDerivatives:
    """Partial derivatives of the accelerations and the stacked constraint forces."""

    ddq_dq: np.ndarray
    ddq_dv: np.ndarray
    ddq_dtau: np.ndarray
    dlambda_dq: np.ndarray
    dlambda_dv: np.ndarray
    dlambda_dtau: np.ndarray


def force_cross_matrix(f: np.ndarray) -> np.ndarray:
    """The matrix [f]x* of paper eq. 20 (Pinocchio's linear-then-angular order).

    It satisfies ``force_cross_matrix(f) @ xi == -(xi x* f)`` for any twist ``xi``.
    """
    lin, ang = pin.skew(f[:3]), pin.skew(f[3:])
    out = np.zeros((6, 6))
    out[:3, 3:] = lin
    out[3:, :3] = lin
    out[3:, 3:] = ang
    return out


def proximal_solve(G: np.ndarray, rhs: np.ndarray, mu: float, accuracy: float,
                   max_iter: int) -> np.ndarray:
    """Solve ``G y = rhs`` (G symmetric positive semi-definite) by proximal iterations.

    ``y <- y + (G + mu I)^{-1} (rhs - G y)`` from ``y = 0``: this converges to the exact solution
    for an invertible ``G`` and to the minimum-norm one for a consistent singular ``G``, as
    Pinocchio's proximal resolution does for the forward problem. ``(G + mu I)^{-1}`` is formed
    once from its Cholesky factor, so that each iteration is two small matrix products.
    """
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


def constrained_dynamics_derivatives(dynamics: ClosedLoopDynamics, data: ClosedLoopDynamicsData,
                                     q: np.ndarray, v: np.ndarray,
                                     backend: str = "pinocchio") -> ConstrainedDynamicsDerivatives:
    """Derivatives at the last solved state, with the back-end ``backend``.

    "pinocchio" is the default: its C++ implementation is faster (1.4 to 2 times on the biped's
    calcDiff) and matches the analytical back-end to 1e-12 (docs/dynamics.md).
    """
    if backend == "analytical":
        return analytical_derivatives(dynamics, data, q, v)
    if backend == "pinocchio":
        return pinocchio_derivatives(dynamics, data)
    raise ValueError(f"unknown derivative back-end {backend!r}; choose one of {BACKENDS}")


def pinocchio_derivatives(dynamics: ClosedLoopDynamics,
                          data: ClosedLoopDynamicsData) -> ConstrainedDynamicsDerivatives:
    """Back-end (b): Pinocchio's ``computeConstraintDynamicsDerivatives``."""
    out = pin.computeConstraintDynamicsDerivatives(dynamics.model, data.pinocchio,
                                                   dynamics.rigid_models, data.constraint_datas,
                                                   data.settings)
    return ConstrainedDynamicsDerivatives(*(np.array(block) for block in out))


def _constraint_forces_on_joints(dynamics: ClosedLoopDynamics,
                                 data: ClosedLoopDynamicsData) -> pin.StdVec_Force:
    """External forces of the constraints on the joints, in the joint frames (eq. 18).

    Constraint ``k`` applies ``lambda_k`` (expressed in F1) on joint1 and its opposite on
    joint2: ``phi_1 = j1X*c1 lambda`` and ``phi_2 = -j2X*c2 c2X*c1(q) lambda``.
    """
    fext = data.fext
    for joint in dynamics.constrained_joints:
        fext[joint] = pin.Force.Zero()
    for c, cdata in zip(dynamics.constraints, data.constraint_datas, strict=True):
        lam = data.lambda_c[dynamics.slices[c.name]]
        f = pin.Force(lam) if c.size == 6 else pin.Force(lam, np.zeros(3))
        fext[c.joint1] += c.placement1.act(f)
        if not c.is_contact:
            fext[c.joint2] -= (c.placement2 * cdata.c1Mc2.inverse()).act(f)
    return fext


def analytical_derivatives(dynamics: ClosedLoopDynamics, data: ClosedLoopDynamicsData,
                           q: np.ndarray, v: np.ndarray) -> ConstrainedDynamicsDerivatives:
    """Back-end (a): the paper's analytical derivatives (eqs. 5, 9-20).

    Notation of the paper: F1, F2 the constraint frames, ``1X2`` the action matrix of the
    relative placement ``1M2``, ``1nu_1`` / ``2nu_2`` and ``1a_1`` / ``2a_2`` the spatial velocities
    and accelerations of F1 / F2 in their own frames, ``1J_1`` / ``2J_2`` their LOCAL Jacobians.
    """
    model = dynamics.model
    kin = data.kinematics
    nv = model.nv
    minv = pin.computeMinverse(model, kin, q).copy()
    # RNEA derivatives with the constraint forces held fixed in the joint frames: the first
    # two terms of eq. 17. They also fill the kinematic derivatives used below.
    pin.computeRNEADerivatives(model, kin, q, v, data.ddq,
                               _constraint_forces_on_joints(dynamics, data))
    d_id = np.hstack([kin.dtau_dq, kin.dtau_dv])
    jac = np.empty((dynamics.nc, nv))
    da_dx = np.empty((dynamics.nc, 2 * nv))
    for c, cdata in zip(dynamics.constraints, data.constraint_datas, strict=True):
        rows = dynamics.slices[c.name]
        v1_dq, a1_dq, a1_dv, j1 = pin.getFrameAccelerationDerivatives(
            model, kin, c.joint1, c.placement1, LOCAL)
        nu1 = c.placement1.actInv(kin.v[c.joint1])
        m12 = cdata.c1Mc2
        if c.size == 3:
            _contact_3d_terms(c, m12, nu1, v1_dq, a1_dq, a1_dv, j1, jac[rows], da_dx[rows])
            continue
        jc, da_dq, da_dv = jac[rows], da_dx[rows, :nv], da_dx[rows, nv:]
        jc[:] = j1
        da_dq[:] = a1_dq  # gamma_1, eq. 11
        da_dv[:] = a1_dv
        dnu_dq = v1_dq
        x21 = m12.inverse().action
        if not c.is_contact:
            v2_dq, a2_dq, a2_dv, j2 = pin.getFrameAccelerationDerivatives(
                model, kin, c.joint2, c.placement2, LOCAL)
            x12 = m12.action
            j2_1 = x12 @ j2  # 1J_2
            x12_v2_dq = x12 @ v2_dq
            nu2_1 = m12.act(c.placement2.actInv(kin.v[c.joint2]))  # 1nu_2 = 1X2 2nu_2
            a2_1 = m12.act(c.placement2.actInv(kin.a[c.joint2]))  # 1X2 2a_2
            jc -= j2_1  # eq. 8: J = 1J_1 - 1X2 2J_2
            ad_nu1, ad_nu2 = nu1.action, nu2_1.action
            nu2_jc = ad_nu2 @ jc
            # -d gamma_2 / dq, eq. 13 (with 1J_2 - 1J_1 = -J)
            da_dq -= x12 @ a2_dq + a2_1.action @ jc
            # d gamma_3 / dq, eq. 15
            da_dq += ad_nu1 @ (nu2_jc + x12_v2_dq) - ad_nu2 @ v1_dq
            # velocity derivatives: 1X2 does not depend on v
            da_dv += ad_nu1 @ j2_1 - ad_nu2 @ j1 - x12 @ a2_dv
            dnu_dq = v1_dq - nu2_jc - x12_v2_dq
            # eq. 19: d phi_2 / dq, the closure force re-expressed on the second joint
            f2 = m12.actInv(pin.Force(data.lambda_c[rows])).vector  # 2X*1 lambda
            d_id[:, :nv] -= j2.T @ (force_cross_matrix(f2) @ (x21 @ jc))
        if c.kd:
            da_dq += c.kd * dnu_dq
            da_dv += c.kd * jc
        if c.kp:  # e = -log6(1M2): de/dq = Jlog6(1M2) 2X1 J
            da_dq += c.kp * (pin.Jlog6(m12) @ (x21 @ jc))
    return _solve_kkt_derivatives(dynamics, minv, jac, da_dx, d_id)


def _contact_3d_terms(c: KinematicConstraint, m12: pin.SE3, nu1: pin.Motion,
                      v1_dq: np.ndarray, a1_dq: np.ndarray, a1_dv: np.ndarray, j1: np.ndarray,
                      jac: np.ndarray, da_dx: np.ndarray) -> None:
    """Fill the Jacobian and acceleration derivative rows of a 3D point contact with the world.

    The constraint acceleration is the classical acceleration of the point,
    ``a_lin + w x v_lin`` in F1, plus ``Kd v_lin + Kp e`` with ``e = -1p2``.
    """
    nv = j1.shape[1]
    w, vl = pin.skew(nu1.angular), pin.skew(nu1.linear)
    jac[:] = j1[:3]
    da_dx[:, :nv] = a1_dq[:3] + w @ v1_dq[:3] - vl @ v1_dq[3:]
    da_dx[:, nv:] = a1_dv[:3] + w @ j1[:3] - vl @ j1[3:]
    if c.kd:
        da_dx[:, :nv] += c.kd * v1_dq[:3]
        da_dx[:, nv:] += c.kd * j1[:3]
    if c.kp:
        da_dx[:, :nv] += c.kp * (j1[:3] + pin.skew(-m12.translation) @ j1[3:])


def _solve_kkt_derivatives(dynamics: ClosedLoopDynamics, minv: np.ndarray, jac: np.ndarray,
                           da_dx: np.ndarray, d_id: np.ndarray) -> ConstrainedDynamicsDerivatives:
    """Apply K^{-1} (eq. 5) by elimination through the Delassus matrix G = J M^{-1} J^T.

    With ``X = M^{-1} J^T``: ``d lambda = -G^+ (da + X^T r)`` and ``d ddq = M^{-1} r + X d lambda``,
    where ``r = d tau - dID`` is the right-hand side of the dynamics rows.
    """
    nv = dynamics.model.nv
    if dynamics.nc == 0:
        dx = -minv @ d_id
        return ConstrainedDynamicsDerivatives(dx[:, :nv], dx[:, nv:], minv,
                                              np.zeros((0, nv)), np.zeros((0, nv)),
                                              np.zeros((0, nv)))
    x = minv @ jac.T
    rhs = np.hstack([da_dx - x.T @ d_id, x.T])
    delassus = jac @ x
    mu = DERIVATIVE_MU_RELATIVE * delassus.diagonal().max()
    y = proximal_solve(delassus, rhs, mu, dynamics.accuracy, dynamics.max_iter)
    dlam = -y
    dddq = np.hstack([-minv @ d_id, minv]) + x @ dlam
    return ConstrainedDynamicsDerivatives(dddq[:, :nv], dddq[:, nv:2 * nv], dddq[:, 2 * nv:],
                                          dlam[:, :nv], dlam[:, nv:2 * nv], dlam[:, 2 * nv:])
