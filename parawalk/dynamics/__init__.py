"""Constrained dynamics of closed kinematic chains and their analytical derivatives.

* :mod:`~parawalk.dynamics.constraints`: :class:`KinematicConstraint`, foot contacts and loop
  closures (6D, ``Log(1M2) = 0``, paper eq. 7, or 3D point closures) with Baumgarte gains.
* :mod:`~parawalk.dynamics.closed_loop_dynamics`: :class:`ClosedLoopDynamics`, the KKT forward
  dynamics (eq. 4) by proximal resolution.
* :mod:`~parawalk.dynamics.derivatives`: d(ddq, lambda)/d(q, v, tau), either the paper's
  analytical derivation (eqs. 5, 9-20) or Pinocchio's ``computeConstraintDynamicsDerivatives``.

Example::

    from parawalk.dynamics import (ClosedLoopDynamics, KinematicConstraint,
                                   constrained_dynamics_derivatives)

    loop = KinematicConstraint.closure(model, "lock_a", "lock_b")
    foot = KinematicConstraint.contact(model, "left_sole", q=q0, kd=100.0)
    dyn = ClosedLoopDynamics(model, [foot, loop])
    data = dyn.createData()
    ddq = dyn.forward(data, q, v, tau)
    d = constrained_dynamics_derivatives(dyn, data, q, v)  # d.ddq_dq, d.dlambda_dv, ...
"""

from parawalk.dynamics.closed_loop_dynamics import ClosedLoopDynamics, ClosedLoopDynamicsData
from parawalk.dynamics.constraints import KinematicConstraint
from parawalk.dynamics.derivatives import (
    BACKENDS,
    ConstrainedDynamicsDerivatives,
    analytical_derivatives,
    constrained_dynamics_derivatives,
    pinocchio_derivatives,
)

__all__ = [
    "BACKENDS",
    "ClosedLoopDynamics",
    "ClosedLoopDynamicsData",
    "ConstrainedDynamicsDerivatives",
    "KinematicConstraint",
    "analytical_derivatives",
    "constrained_dynamics_derivatives",
    "pinocchio_derivatives",
]
