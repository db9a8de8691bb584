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
  random humanoid with ``mu = 1e-6``.) It rejects models with a 3D closure between two moving
  joints: Pinocchio 4.0 gets their configuration derivatives wrong on fixed-base four-bars
  (relative error 1 to 4 against finite differences, at rest and in motion) while right on a
  floating base, a failure that cannot be told from the model (docs/dynamics.md).

A 3D closure keeps the origins of F1 and F2 together, rotation free (a spherical joint closed by
a constraint); its rows are those of
:func:`parawalk.dynamics.closed_loop_dynamics.constraint_rows` and their derivatives are in
:func:`_point_constraint_terms`.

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

from parawalk.dynamics.closed_loop_dynamics import (
    LOCAL,
    ClosedLoopDynamics,
    ClosedLoopDynamicsData,
    classical_acceleration,
    proximal_solve,
    require_finite,
    require_size,
)
from parawalk.dynamics.constraints import KinematicConstraint

BACKENDS = ("analytical", "pinocchio")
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


def constrained_dynamics_derivatives(
    dynamics: ClosedLoopDynamics,
    data: ClosedLoopDynamicsData,
    q: np.ndarray,
    v: np.ndarray,
    backend: str = "analytical",
) -> ConstrainedDynamicsDerivatives:
    """Derivatives at the last solved state (``q``, ``v``: that state), with the back-end
    ``backend``.

    "analytical" is the default: it matches Pinocchio's and its cost does not depend on the
    state, where ``computeConstraintDynamicsDerivatives``'s does (the measurements are in
    ``docs/dynamics.md``).

    Raises:
        ValueError: ``q`` or ``v`` of the wrong size or not finite, a state other than the
            last solved one (the derivatives would be another state's), or a back-end that
            cannot differentiate ``dynamics``.
    """
    require_backend(dynamics, backend)
    model = dynamics.model
    for name, value, size in (("q", q, model.nq), ("v", v, model.nv)):
        require_size(name, value, size)
        require_finite(name, value)
    if not (np.array_equal(q, data.q) and np.array_equal(v, data.v)):
        raise ValueError(
            "the derivatives are at the last solved state: call forward(data, q, v, tau) at "
            "this q and v first"
        )
    return solved_derivatives(dynamics, data, backend)


def solved_derivatives(
    dynamics: ClosedLoopDynamics, data: ClosedLoopDynamicsData, backend: str = "analytical"
) -> ConstrainedDynamicsDerivatives:
    """The derivatives at the last solve's state (``data.q``, ``data.v``), without the checks of
    :func:`constrained_dynamics_derivatives`: the OCP's per-node hot path, whose action model
    checks its back-end once and differentiates the solve it has just made."""
    if backend == "analytical":
        return analytical_derivatives(dynamics, data, data.q, data.v)
    return pinocchio_derivatives(dynamics, data)


def require_backend(dynamics: ClosedLoopDynamics, backend: str) -> None:
    """Raise ValueError unless ``backend`` exists and differentiates ``dynamics`` correctly."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown derivative back-end {backend!r}; choose one of {BACKENDS}")
    if backend == "pinocchio" and dynamics.has_3d_closures:
        names = [c.name for c in dynamics.constraints if c.size == 3 and not c.is_contact]
        raise ValueError(
            f"the 'pinocchio' derivative back-end does not support 3D closures between two "
            f"moving joints ({names}): Pinocchio's computeConstraintDynamicsDerivatives gets "
            "their configuration derivatives wrong; use backend='analytical'"
        )


def pinocchio_derivatives(
    dynamics: ClosedLoopDynamics, data: ClosedLoopDynamicsData
) -> ConstrainedDynamicsDerivatives:
    """Back-end (b): Pinocchio's ``computeConstraintDynamicsDerivatives``."""
    require_backend(dynamics, "pinocchio")
    out = pin.computeConstraintDynamicsDerivatives(
        dynamics.model, data.pinocchio, dynamics.rigid_models, data.constraint_datas, data.settings
    )
    return ConstrainedDynamicsDerivatives(*(np.array(block) for block in out))


def _constraint_forces_on_joints(
    dynamics: ClosedLoopDynamics, data: ClosedLoopDynamicsData
) -> pin.StdVec_Force:
    """External forces of the constraints on the joints, in the joint frames (eq. 18).

    Constraint ``k`` applies ``lambda_k`` (expressed in F1) on joint1 and its opposite on
    joint2: ``phi_1 = j1X*c1 lambda`` and ``phi_2 = -j2X*c2 c2X*c1(q) lambda``. A 3D constraint
    applies a pure force at each origin, the reaction ``-2R1 lambda`` at the origin of F2, as
    its Jacobian ``1J_1,lin - 1R2 2J_2,lin`` prescribes.
    """
    fext = data.fext
    for joint in dynamics.constrained_joints:
        fext[joint] = pin.Force.Zero()
    zero = np.zeros(3)
    for c, cdata in zip(dynamics.constraints, data.constraint_datas, strict=True):
        lam = data.lambda_c[dynamics.slices[c.name]]
        if c.size == 6:
            f = pin.Force(lam)
            fext[c.joint1] += c.placement1.act(f)
            if not c.is_contact:
                fext[c.joint2] -= (c.placement2 * cdata.c1Mc2.inverse()).act(f)
            continue
        fext[c.joint1] += c.placement1.act(pin.Force(lam, zero))
        if not c.is_contact:
            fext[c.joint2] -= c.placement2.act(pin.Force(cdata.c1Mc2.rotation.T @ lam, zero))
    return fext


def analytical_derivatives(
    dynamics: ClosedLoopDynamics, data: ClosedLoopDynamicsData, q: np.ndarray, v: np.ndarray
) -> ConstrainedDynamicsDerivatives:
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
    pin.computeRNEADerivatives(
        model, kin, q, v, data.ddq, _constraint_forces_on_joints(dynamics, data)
    )
    d_id = np.hstack([kin.dtau_dq, kin.dtau_dv])
    jac = np.empty((dynamics.nc, nv))
    da_dx = np.empty((dynamics.nc, 2 * nv))
    for c, cdata in zip(dynamics.constraints, data.constraint_datas, strict=True):
        rows = dynamics.slices[c.name]
        v1_dq, a1_dq, a1_dv, j1 = pin.getFrameAccelerationDerivatives(
            model, kin, c.joint1, c.placement1, LOCAL
        )
        nu1 = c.placement1.actInv(kin.v[c.joint1])
        m12 = cdata.c1Mc2
        if c.size == 3:
            _point_constraint_terms(
                dynamics,
                kin,
                c,
                m12,
                data.lambda_c[rows],
                nu1,
                (v1_dq, a1_dq, a1_dv, j1),
                jac[rows],
                da_dx[rows],
                d_id,
            )
            continue
        jc, da_dq, da_dv = jac[rows], da_dx[rows, :nv], da_dx[rows, nv:]
        jc[:] = j1
        da_dq[:] = a1_dq  # gamma_1, eq. 11
        da_dv[:] = a1_dv
        dnu_dq = v1_dq
        x21 = m12.inverse().action
        if not c.is_contact:
            v2_dq, a2_dq, a2_dv, j2 = pin.getFrameAccelerationDerivatives(
                model, kin, c.joint2, c.placement2, LOCAL
            )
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


def _classical_acceleration_derivatives(
    nu: pin.Motion, v_dq: np.ndarray, a_dq: np.ndarray, a_dv: np.ndarray, jac: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """d/dq and d/dv of ``a_lin + w x v_lin``, from a frame's LOCAL velocity/acceleration
    derivatives (``d(w x v) = w x dv - v x dw``)."""
    w, vl = pin.skew(nu.angular), pin.skew(nu.linear)
    return (a_dq[:3] + w @ v_dq[:3] - vl @ v_dq[3:], a_dv[:3] + w @ jac[:3] - vl @ jac[3:])


def _point_constraint_terms(
    dynamics: ClosedLoopDynamics,
    kin: pin.Data,
    c: KinematicConstraint,
    m12: pin.SE3,
    lam: np.ndarray,
    nu1: pin.Motion,
    frame1: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    jac: np.ndarray,
    da_dx: np.ndarray,
    d_id: np.ndarray,
) -> None:
    """Jacobian and acceleration derivative rows of a 3D constraint; its share of dID/dq.

    The constraint acceleration is ``a = A_1 - 1R2 A_2 + Kd (v_1 - 1R2 v_2) + Kp e`` with
    ``A_i`` the classical acceleration of the origin of F_i in F_i and ``e = -1p2`` (frame-2
    terms vanish for a world contact). With ``1J_i,ang`` the angular LOCAL Jacobian of F_i, a
    vector ``x`` fixed in F2 varies in F1 as

        d(1R2 x)/dq = 1R2 dx/dq - 1R2 [x]x 2J_2,ang + [1R2 x]x 1J_1,ang,

    ``de/dq = J - [1p2]x 1J_1,ang``, and the reaction ``-2R1 lambda`` on the second joint adds
    ``-2J_2,lin^T (2R1 [lambda]x 1J_1,ang - [2R1 lambda]x 2J_2,ang)`` to dID/dq (the
    counterpart of eq. 19).
    """
    model = dynamics.model
    nv = model.nv
    v1_dq, a1_dq, a1_dv, j1 = frame1
    da_dq, da_dv = da_dx[:, :nv], da_dx[:, nv:]
    jac[:] = j1[:3]
    da_dq[:], da_dv[:] = _classical_acceleration_derivatives(nu1, v1_dq, a1_dq, a1_dv, j1)
    dvel_dq = v1_dq[:3].copy()
    if not c.is_contact:
        v2_dq, a2_dq, a2_dv, j2 = pin.getFrameAccelerationDerivatives(
            model, kin, c.joint2, c.placement2, LOCAL
        )
        nu2 = c.placement2.actInv(kin.v[c.joint2])
        acc2 = classical_acceleration(nu2, c.placement2.actInv(kin.a[c.joint2]))
        acc2_dq, acc2_dv = _classical_acceleration_derivatives(nu2, v2_dq, a2_dq, a2_dv, j2)
        r12, w1, w2 = m12.rotation, j1[3:], j2[3:]
        jac -= r12 @ j2[:3]
        da_dq -= r12 @ (acc2_dq - pin.skew(acc2) @ w2) + pin.skew(r12 @ acc2) @ w1
        da_dv -= r12 @ acc2_dv
        dvel_dq -= r12 @ (v2_dq[:3] - pin.skew(nu2.linear) @ w2) + pin.skew(r12 @ nu2.linear) @ w1
        d_id[:, :nv] -= j2[:3].T @ (r12.T @ pin.skew(lam) @ w1 - pin.skew(r12.T @ lam) @ w2)
    if c.kd:
        da_dq += c.kd * dvel_dq
        da_dv += c.kd * jac
    if c.kp:
        da_dq += c.kp * (jac - pin.skew(m12.translation) @ j1[3:])


def _solve_kkt_derivatives(
    dynamics: ClosedLoopDynamics,
    minv: np.ndarray,
    jac: np.ndarray,
    da_dx: np.ndarray,
    d_id: np.ndarray,
) -> ConstrainedDynamicsDerivatives:
    """Apply K^{-1} (eq. 5) by elimination through the Delassus matrix G = J M^{-1} J^T.

    With ``X = M^{-1} J^T``: ``d lambda = -G^+ (da + X^T r)`` and ``d ddq = M^{-1} r + X d lambda``,
    where ``r = d tau - dID`` is the right-hand side of the dynamics rows.
    """
    nv = dynamics.model.nv
    if dynamics.nc == 0:
        dx = -minv @ d_id
        return ConstrainedDynamicsDerivatives(
            dx[:, :nv], dx[:, nv:], minv, np.zeros((0, nv)), np.zeros((0, nv)), np.zeros((0, nv))
        )
    x = minv @ jac.T
    rhs = np.hstack([da_dx - x.T @ d_id, x.T])
    delassus = jac @ x
    mu = DERIVATIVE_MU_RELATIVE * delassus.diagonal().max()
    y = proximal_solve(delassus, rhs, mu, dynamics.accuracy, dynamics.max_iter)
    dlam = -y
    dddq = np.hstack([-minv @ d_id, minv]) + x @ dlam
    return ConstrainedDynamicsDerivatives(
        dddq[:, :nv],
        dddq[:, nv : 2 * nv],
        dddq[:, 2 * nv :],
        dlam[:, :nv],
        dlam[:, nv : 2 * nv],
        dlam[:, 2 * nv :],
    )
