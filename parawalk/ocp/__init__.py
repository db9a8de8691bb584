"""Walking optimal control with Crocoddyl on the closed-chain dynamics.

* :class:`DifferentialActionModelClosedLoopFwdDynamics`: constrained forward dynamics with foot
  contacts and loop closures, as a Crocoddyl differential action model, compiled
  (:mod:`~parawalk.ocp.compiled`; the Python reference implementation is
  :mod:`~parawalk.ocp.action_model`'s);
* :class:`ActuationModelJointSelection`: torques on a chosen set of (motor) joints;
* :class:`ResidualModelCoMVelocity`, :class:`ResidualModelFlyHigh`: the walking residuals that
  Crocoddyl lacks, compiled (their Python references are in :mod:`~parawalk.ocp.residuals`).
* :class:`OcpCfg` (:mod:`~parawalk.ocp.config`): one walking OCP as data, with its
  :class:`CostWeights` and :class:`ModelOptions` (:mod:`~parawalk.ocp.weights`);
* :class:`WalkingProblem` (:mod:`~parawalk.ocp.problem`): the shooting problem and its initial
  guess; :func:`solve` (FDDP, :mod:`~parawalk.ocp.fddp`) and :func:`solve_gait` (the walk of an
  ``OcpCfg`` as a gait, :mod:`~parawalk.ocp.solve`); the solution as a reference gait
  (:mod:`~parawalk.ocp.export`);
* :func:`lift` (:mod:`~parawalk.ocp.lifting`): a simplified motion on the complete model.

``Gait`` and ``ContactSchedule`` live in :mod:`parawalk.gaits` and are re-exported here.
"""

from parawalk.gaits.pattern import ContactSchedule, Gait
from parawalk.ocp.actuation import ActuationModelJointSelection
from parawalk.ocp.compiled import (
    DifferentialActionDataClosedLoopFwdDynamics,
    DifferentialActionModelClosedLoopFwdDynamics,
    ResidualModelCoMVelocity,
    ResidualModelFlyHigh,
)
from parawalk.ocp.config import OcpCfg
from parawalk.ocp.export import solution_gait
from parawalk.ocp.fddp import SolveResult, solve
from parawalk.ocp.lifting import LiftingResult, lift
from parawalk.ocp.problem import WalkingProblem
from parawalk.ocp.solve import solve_gait
from parawalk.ocp.weights import CostWeights, ModelOptions

__all__ = [
    "ActuationModelJointSelection",
    "ContactSchedule",
    "CostWeights",
    "DifferentialActionDataClosedLoopFwdDynamics",
    "DifferentialActionModelClosedLoopFwdDynamics",
    "Gait",
    "LiftingResult",
    "ModelOptions",
    "OcpCfg",
    "ResidualModelCoMVelocity",
    "ResidualModelFlyHigh",
    "SolveResult",
    "WalkingProblem",
    "lift",
    "solution_gait",
    "solve",
    "solve_gait",
]
