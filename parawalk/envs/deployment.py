"""A policy of the simplified (serial) model deployed on the complete robot.

:class:`SerialPolicyOnComplete` is the complete walking environment seen through the
simplified model's interface. The policy observes serial joint positions and velocities (the
complete simulation has them; on hardware they come from the motors by forward kinematics) and
outputs serial residuals; each step, the serial targets are turned into motor targets by
closed-loop inverse kinematics (``robot.inverse_kinematics``), which become the complete
environment's motor residuals. Serial targets no linkage configuration reaches (an untrained
policy asks for them) keep the last reachable motor targets, and the step's info says so
(``unreachable_target``).

A motor moves 1.4 to 2.5 times its joint, so a serial residual within the policy's bound can
need a motor residual beyond the complete environment's: :func:`deployment_task` lifts that
bound (``TaskCfg.action_bound``), and only the motors' own range and torque-speed envelope then
limit the targets, as on the robot. :func:`deploys_through_ik` is the one rule of which
policy plays on which robot.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import gymnasium as gym
import numpy as np

from parawalk.envs.config import TaskCfg
from parawalk.robots import ClosureError, Robot


def deploys_through_ik(trained: str, robot: str) -> bool:
    """Whether a policy trained on the ``trained`` model plays on the ``robot`` model through
    closed-loop inverse kinematics (a simplified policy on the complete robot), rather than
    directly (the same model).

    Raises:
        ValueError: no deployment exists (a complete policy on the simplified robot).
    """
    if trained == robot:
        return False
    if (trained, robot) == ("simplified", "complete"):
        return True
    raise ValueError(
        f"a {trained} policy cannot play on the {robot} robot (a simplified policy plays on "
        "the complete one, through closed-loop inverse kinematics)"
    )


def deployment_task(task: TaskCfg, action_bound: float = math.inf) -> TaskCfg:
    """The complete robot's task for a deployed serial policy: ``task`` with no bound on the
    motor residuals (:class:`SerialPolicyOnComplete` clips its serial actions itself), or
    ``action_bound`` (1.0, the complete policies' own bound, clips a motor's residual to what
    a complete policy may ask: an ablation of the deployment)."""
    return dataclasses.replace(task, action_bound=action_bound)


#: the simplified model's observation terms that are the actuators' (its serial joints'), and the
#: complete environment's critic-group terms that hold their values; every other term of the
#: policy group is the same on both models
SERIAL_TERMS = {"joint_pos": "serial_joint_pos", "joint_vel": "serial_joint_vel"}


class SerialPolicyOnComplete(gym.Wrapper):
    """A complete-robot walking environment driven by a policy of the simplified model.

    Observation and action spaces are those of the simplified environment: its policy group,
    term by term, with the serial joints' positions and velocities (read from the complete
    environment's critic group) for the actuators' and the serial action for the previous one.
    The wrapped environment must simulate the complete robot on a reference that moves the
    serial joints as the policy's simplified reference does
    (:func:`parawalk.gaits.conversion.complete_gait_from_serial`); its action bound is the
    motor residuals' (none in :func:`deployment_task`).
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        walk = env.unwrapped
        if walk.cfg.actuation != "complete":
            raise ValueError("SerialPolicyOnComplete wraps a complete-actuation environment")
        self.robot: Robot = walk.robot
        self._motor_q = self.robot.q_index(self.robot.motor_joints)
        self._scale = walk.cfg.action_scale
        n = len(self.robot.serial_joints)
        self._serial_action = np.zeros(n)
        self._q = self.robot.q0.copy()
        # (source, slice) per term of the simplified policy group, in order
        self._terms: list[tuple[str, slice]] = []
        for name in walk.observation_structure:
            if name in SERIAL_TERMS:
                self._terms.append(("critic", walk.observation_index(SERIAL_TERMS[name], "critic")))
            elif name == "last_action":
                self._terms.append(("action", slice(0, n)))
            else:
                self._terms.append(("obs", walk.observation_index(name)))
        size = sum(index.stop - index.start for _, index in self._terms)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (size,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n,), np.float32)

    def _observation(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        sources = {
            "obs": obs,
            "critic": info["observations"]["critic"],
            "action": self._serial_action,
        }
        return np.concatenate([sources[src][index] for src, index in self._terms]).astype(
            np.float32
        )

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset the complete environment; the simplified model's first observation."""
        obs, info = self.env.reset(**kwargs)
        self._serial_action = np.zeros(len(self._serial_action))
        self._q = self.robot.qpos_to_q(self.env.unwrapped.data.qpos)
        return self._observation(obs, info), info

    def motor_action(self, serial_action: np.ndarray) -> tuple[np.ndarray, bool]:
        """The complete environment's motor residual realising a serial residual (closed-loop IK
        at the reference time the step targets; within the environment's action bound), and
        whether the serial target was out of the linkages' reach (the last reachable
        configuration's motors are then kept)."""
        walk = self.env.unwrapped
        ref = walk.reference_state(0.5 * walk.dt)
        serial_target = ref.qpos[walk.serial_qpos_index] + self._scale * np.clip(
            serial_action, -1.0, 1.0
        )
        try:
            self._q = self.robot.inverse_kinematics(serial_target, q_guess=self._q)
            unreachable = False
        except ClosureError:
            unreachable = True
        motor_target = self._q[self._motor_q]
        residual = (motor_target - ref.qpos[walk.actuated_qpos_index]) / self._scale
        bound = self.env.action_space
        return np.clip(residual, bound.low, bound.high), unreachable

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Step the complete robot with the motor residual of the serial ``action``."""
        motor, unreachable = self.motor_action(np.asarray(action, dtype=float))
        obs, reward, terminated, truncated, info = self.env.step(motor.astype(np.float32))
        info["unreachable_target"] = unreachable
        self._serial_action = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        return self._observation(obs, info), reward, terminated, truncated, info
