"""Whole-body model-predictive control of the complete closed-loop robot, in MuJoCo.

- :mod:`.controller`: :class:`RecedingHorizon`, FDDP on a moving window of a walking problem,
  warm-started from its previous solution, and the :class:`Plan` a tick gives (first control
  and Riccati gain);
- :mod:`.simulation`: :class:`TorqueSim`, the environments' robot in MuJoCo driven by motor
  torques through the same DC motors.

It sits above both :mod:`parawalk.ocp` (the closed-loop OCP) and :mod:`parawalk.envs` (the
MuJoCo robot).
"""

from parawalk.mpc.controller import MpcCfg, Plan, RecedingHorizon
from parawalk.mpc.simulation import TorqueSim

__all__ = ["MpcCfg", "Plan", "RecedingHorizon", "TorqueSim"]
