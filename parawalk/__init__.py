"""parawalk: closed-chain dynamics, optimal control and RL for walkers with parallel actuation.

The package follows the data flow of the project:

``robots`` (one description, read by Pinocchio and MuJoCo) -> ``dynamics`` (constrained dynamics of
closed kinematic chains and their analytical derivatives) -> ``ocp`` (walking optimal control with
Crocoddyl) -> ``gaits`` (reference gait files) -> ``envs`` (Gymnasium/MuJoCo environment) ->
``policies`` and ``training`` (PPO, warm-started from the OCP).
"""

__version__ = "0.1.0"

from parawalk.envs import register_envs  # noqa: E402  (registers parawalk/Walk-v0 with Gymnasium)

register_envs()
