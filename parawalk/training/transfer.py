"""From the simplified (serial) model to the complete robot, as a serial policy is deployed.

* :func:`complete_gait_from_serial`: the complete model's version of a serial reference gait,
  by closed-loop inverse kinematics at every node (serial joints -> motors and loop joints) and
  virtual power for the torques, ``tau_motor = J^T tau_serial`` with ``J = d q_serial / d q_motor``
  the transmission Jacobian. The complete robot then tracks the *same* motion as the simplified
  one, so policies trained on either model are compared on the same task.
* :class:`SerialPolicyOnComplete`: the complete walking environment seen through the simplified
  model's interface. The policy observes serial joint positions and velocities (the complete
  simulation has them; on hardware they come from the motors by forward kinematics) and outputs
  serial residuals; each step, the serial targets are turned into motor targets by closed-loop
  inverse kinematics (``robot.inverse_kinematics``), which become the complete environment's
  motor residuals. Serial targets no linkage configuration reaches (an untrained policy asks
  for them) keep the last reachable motor targets, and the step's info says so
  (``unreachable_target``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pinocchio as pin

from parawalk.gaits.reference_gait import GaitLayout, ReferenceGait
from parawalk.robots import ClosureError, Robot, load

#: the simplified model's observation terms that are the actuators' (its serial joints'), and the
#: complete environment's critic-group terms that hold their values; every other term of the
#: policy group is the same on both models
SERIAL_TERMS = {"joint_pos": "serial_joint_pos", "joint_vel": "serial_joint_vel"}


def complete_gait_from_serial(gait: ReferenceGait, robot: Robot) -> ReferenceGait:
    """The gait of ``robot`` (its complete model) that moves the serial joints as ``gait`` does.

    A node whose serial configuration the linkages cannot reach (a simplified walk can leave
    their range) gets the closest closed configuration, every joint moving by the least change
    (``robot.project(..., hold="base")``): the complete robot's reference then departs from the
    simplified motion there, and the metadata says where and by how much
    (``unreachable_nodes``, ``unreachable_serial_error_max``).

    Raises:
        ValueError: ``gait`` is not a serial (simplified) gait.
        parawalk.robots.ClosureError: a node is too far outside the linkages' range for any
            closed configuration near it.
    """
    if gait.variant != "simplified":
        raise ValueError(f"expected a simplified-model gait, got variant {gait.variant!r}")
    if robot.variant != "complete":
        raise ValueError(f"expected a complete model, got variant {robot.variant!r}")
    q = np.empty((len(gait.t), robot.model.nq))
    guess = robot.q0.copy()
    serial_q = robot.q_index(robot.serial_joints)
    unreachable, error = [], 0.0
    for k, serial in enumerate(gait.serial_q):
        guess[:7] = gait.q[k, :7]
        try:
            q[k] = guess = robot.inverse_kinematics(serial, q_guess=guess)
        except ClosureError:
            target = guess.copy()
            target[serial_q] = serial
            q[k] = guess = robot.project(target, hold="base")
            unreachable.append(k)
            error = max(error, float(np.abs(q[k, serial_q] - serial).max()))
    v = np.empty((len(gait.t), robot.model.nv))
    for k in range(len(gait.t) - 1):
        v[k] = pin.difference(robot.model, q[k], q[k + 1]) / (gait.t[k + 1] - gait.t[k])
    v[-1] = v[-2]
    tau = np.array(
        [robot.transmission_jacobian(q[k]).T @ gait.tau[k] for k in range(len(gait.tau))]
    )
    metadata = {
        **gait.metadata,
        "variant": "complete",
        "converted_from": "simplified gait by closed-loop inverse kinematics",
    }
    if unreachable:
        metadata["unreachable_nodes"] = unreachable
        metadata["unreachable_serial_error_max"] = error
    return ReferenceGait(
        t=gait.t.copy(),
        q=q,
        v=v,
        tau=tau,
        forces=gait.forces.copy(),
        contacts=gait.contacts.copy(),
        feet=gait.feet.copy(),
        com=gait.com.copy(),
        serial_q=gait.serial_q.copy(),
        serial_v=gait.serial_v.copy(),
        metadata=metadata,
        layout=GaitLayout.of(robot),
    )


def complete_gait_path(serial_gait: str | Path, out_dir: str | Path, robot: str) -> Path:
    """Convert ``serial_gait`` once into ``out_dir`` for ``robot``'s complete model (reused when
    already there); its path."""
    out = Path(out_dir) / f"{Path(serial_gait).stem}_as_complete.npz"
    if not out.is_file():
        gait = ReferenceGait.load(serial_gait)
        complete_gait_from_serial(gait, load(robot, "complete")).save(out)
    return out


class SerialPolicyOnComplete(gym.Wrapper):
    """A complete-robot walking environment driven by a policy of the simplified model.

    Observation and action spaces are those of the simplified environment: its policy group,
    term by term, with the serial joints' positions and velocities (read from the complete
    environment's critic group) for the actuators' and the serial action for the previous one.
    The wrapped environment must simulate the complete robot on a reference that moves the
    serial joints as the policy's simplified reference does (:func:`complete_gait_from_serial`).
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
        at the reference time the step targets), and whether the serial target was out of the
        linkages' reach (the last reachable configuration's motors are then kept)."""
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
        return np.clip(residual, -1.0, 1.0), unreachable

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Step the complete robot with the motor residual of the serial ``action``."""
        motor, unreachable = self.motor_action(np.asarray(action, dtype=float))
        obs, reward, terminated, truncated, info = self.env.step(motor.astype(np.float32))
        info["unreachable_target"] = unreachable
        self._serial_action = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        return self._observation(obs, info), reward, terminated, truncated, info
