"""Walking optimal control with Crocoddyl on the closed-chain dynamics.

* :class:`DifferentialActionModelClosedLoopFwdDynamics`: constrained forward dynamics with foot
  contacts and loop closures, as a Crocoddyl differential action model.
* :class:`ActuationModelJointSelection`: torques on a chosen set of (motor) joints.
"""

from parawalk.ocp.action_model import (
    DifferentialActionDataClosedLoopFwdDynamics,
    DifferentialActionModelClosedLoopFwdDynamics,
)
from parawalk.ocp.actuation import ActuationModelJointSelection

__all__ = [
    "ActuationModelJointSelection",
    "DifferentialActionDataClosedLoopFwdDynamics",
    "DifferentialActionModelClosedLoopFwdDynamics",
]

from parawalk.ocp.lifting import LiftingResult, lift
from parawalk.ocp.problem import ContactSchedule, CostWeights, Gait, ModelOptions, WalkingProblem
from parawalk.ocp.residuals import ResidualModelCoMVelocity, ResidualModelFlyHigh
from parawalk.ocp.solve import SolveResult, solve, solve_gait

__all__ += [
    "ContactSchedule",
    "CostWeights",
    "Gait",
    "LiftingResult",
    "ModelOptions",
    "ResidualModelCoMVelocity",
    "ResidualModelFlyHigh",
    "SolveResult",
    "WalkingProblem",
    "lift",
    "solve",
    "solve_gait",
]
