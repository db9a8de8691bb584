"""The compiled (C++) closed-loop action model and walking residuals, the OCP's default.

:class:`DifferentialActionModelClosedLoopFwdDynamics` here is the C++ counterpart of
:class:`parawalk.ocp.action_model.DifferentialActionModelClosedLoopFwdDynamics` (the same
dynamics, forces, contact data and both derivative back-ends: the paper's analytical
derivatives written in C++, or Pinocchio's ``computeConstraintDynamicsDerivatives``), and
:class:`ResidualModelCoMVelocity` / :class:`ResidualModelFlyHigh` those of
:mod:`parawalk.ocp.residuals`. They derive from Crocoddyl's Python classes, so that Crocoddyl's
integrators and solvers call them in C++, without a Python call per node (``docs/ocp.md``,
``benchmarks/bench_ocp.py``). The Python implementations stay as the readable reference; the
tests check that both give the same dynamics, derivatives and costs
(``tests/test_compiled.py``).

Unlike the Python model, the nodes share no data (each node's data owns a Pinocchio data
without the second-order tensors, about 1 MB), so Crocoddyl evaluates them on all its threads
(``ShootingProblem.nthreads``). Inside a solve a non-finite state or control gives a NaN cost,
which the line search rejects (an exception cannot leave Crocoddyl's threads); called from
Python, ``calc`` and ``calcDiff`` raise ``ValueError`` as the Python model does.

The C++ sources are in ``parawalk/ocp/native``; ``pip install`` builds them against the
headers and libraries of the ``pin`` and ``crocoddyl`` wheels (``setup.py``). The compiled
residuals read the kinematics from the collector's Pinocchio data, as Crocoddyl's own
residuals do, so they need an action model that leaves the kinematic derivatives there in
``calcDiff``: Crocoddyl's contact dynamics and the compiled closed-loop model do; the Python
closed-loop model does not (it goes with the Python residuals).

Example (as in :mod:`parawalk.ocp.action_model`, compiled)::

    from parawalk.ocp.compiled import DifferentialActionModelClosedLoopFwdDynamics
    dam = DifferentialActionModelClosedLoopFwdDynamics(
        state, actuation, feet + list(robot.closures), costs)
"""

from __future__ import annotations

from collections.abc import Sequence

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.dynamics import KinematicConstraint
from parawalk.dynamics.closed_loop_dynamics import DEFAULT_ACCURACY, DEFAULT_MAX_ITER, DEFAULT_MU
from parawalk.ocp import _native
from parawalk.ocp.action_model import check_state_control, closed_loop_parts

DifferentialActionDataClosedLoopFwdDynamics = _native.DifferentialActionDataClosedLoopFwdDynamics


class DifferentialActionModelClosedLoopFwdDynamics(
    _native.DifferentialActionModelClosedLoopFwdDynamics
):
    """Constrained forward dynamics of a closed-chain robot, with costs, for Crocoddyl, in C++.

    The arguments are those of the Python model
    (:class:`parawalk.ocp.action_model.DifferentialActionModelClosedLoopFwdDynamics`):

    Args:
        state: multibody state of the (cut-open) kinematic tree.
        actuation: any Crocoddyl actuation model (the C++ ones run without Python calls).
        constraints: foot contacts and loop closures (:class:`KinematicConstraint` or Pinocchio
            ``RigidConstraintModel``); contacts whose ``frame1`` names a model frame are exposed
            to Crocoddyl's force residuals as contact data named after the constraint.
        costs: the cost sum, built for ``actuation.nu`` controls. ``calcDiff`` gives the
            model's ``Lx``, ``Lu``, ``Lxx``, ``Lxu``, ``Luu`` as Crocoddyl's ``CostModelSum``
            does, with the residuals' Gauss-Newton Hessians summed in one product: the cost
            terms' residual and activation data are set, not their own gradients and Hessians
            (the state and control terms', and those of costs that are not a plain
            ``CostModelResidual``, are). A residual written in Python must not override
            ``calcCostDiff``.
        backend: "analytical" (default) or "pinocchio", the derivative back-end.
        accuracy, mu, max_iter: proximal settings of the constrained solve.
    """

    def __init__(
        self,
        state: crocoddyl.StateMultibody,
        actuation: crocoddyl.ActuationModelAbstract,
        constraints: Sequence[KinematicConstraint | pin.RigidConstraintModel],
        costs: crocoddyl.CostModelSum,
        backend: str = "analytical",
        accuracy: float = DEFAULT_ACCURACY,
        mu: float = DEFAULT_MU,
        max_iter: int = DEFAULT_MAX_ITER,
    ) -> None:
        dynamics, contacts, exposed = closed_loop_parts(
            state, actuation, constraints, costs, backend, accuracy, mu, max_iter
        )
        super().__init__(
            state,
            actuation,
            costs,
            dynamics.rigid_models,
            [float(c.kp) for c in dynamics.constraints],
            [float(c.kd) for c in dynamics.constraints],
            contacts,
            exposed,
            backend,
            float(accuracy),
            float(mu),
            int(max_iter),
        )
        self.dynamics = dynamics

    def calc(
        self,
        data: DifferentialActionDataClosedLoopFwdDynamics,
        x: np.ndarray,
        u: np.ndarray | None = None,
    ) -> None:
        """Solve the constrained dynamics (``data.xout``, forces) and evaluate the costs; without
        ``u`` (terminal node) only the costs. Raises ValueError on a wrong or non-finite input."""
        check_state_control(self.state.nx, self.nu, x, u)
        if u is None:
            super().calc(data, x)
        else:
            super().calc(data, x, u)

    def calcDiff(
        self,
        data: DifferentialActionDataClosedLoopFwdDynamics,
        x: np.ndarray,
        u: np.ndarray | None = None,
    ) -> None:
        """Derivatives of the dynamics (Fx, Fu), of the forces and of the costs, after ``calc``
        at the same ``(x, u)``."""
        check_state_control(self.state.nx, self.nu, x, u)
        if u is None:
            super().calcDiff(data, x)
        else:
            super().calcDiff(data, x, u)

    @property
    def constraints(self) -> tuple[KinematicConstraint, ...]:
        """All constraints, in the order of the stacked forces ``lambda_c``."""
        return self.dynamics.constraints

    def force(self, data: DifferentialActionDataClosedLoopFwdDynamics, name: str) -> np.ndarray:
        """Force of constraint ``name`` in its frame F1, from the last ``calc``."""
        return data.lambda_c[self.dynamics.slices[name]]


class ResidualModelCoMVelocity(_native.ResidualModelCoMVelocity):
    """Centre-of-mass velocity minus a reference, in the world frame (3 rows), in C++.

    Args:
        state: multibody state.
        vref: reference CoM velocity (3,), world frame.
        nu: control dimension.
    """

    def __init__(self, state: crocoddyl.StateMultibody, vref: np.ndarray, nu: int) -> None:
        super().__init__(state, np.asarray(vref, dtype=float).reshape(3), int(nu))


class ResidualModelFlyHigh(_native.ResidualModelFlyHigh):
    """Horizontal foot velocity damped by the foot altitude, ``exp(-slope (z - z0)) v_xy``, in
    C++ (:class:`parawalk.ocp.residuals.ResidualModelFlyHigh` defines it).

    Args:
        state: multibody state.
        frame_id: the foot (sole) frame.
        slope: decay rate of the weight with altitude (1/m).
        nu: control dimension.
        ground_height: altitude ``z0`` of the ground under the swing foot.
    """

    def __init__(
        self,
        state: crocoddyl.StateMultibody,
        frame_id: int,
        slope: float,
        nu: int,
        ground_height: float = 0.0,
    ) -> None:
        super().__init__(state, int(frame_id), float(slope), int(nu), float(ground_height))
