"""A robot in MuJoCo driven by its actuators' torques: the model-based controllers' plant.

It is the environments' robot (the complete one, or the simplified one, whose fictive
actuators are its serial joints) (:func:`parawalk.envs.scene.build_model`: the same robot
file, welds, floor and sensors) with one change: each motor's position servo becomes a torque
command on the same DC motor (:mod:`parawalk.envs.motors`). The drive's command is clamped to
the peak torque and the back-EMF ``b = tau_peak / omega_0`` stays the actuator's damping, which
MuJoCo integrates implicitly; :meth:`TorqueSim.apply` adds ``b omega`` to the commanded torque,
as a drive compensates its motor's back-EMF, so that inside the torque-speed envelope the motor
applies exactly the commanded torque, and outside it the envelope's edge.

:meth:`TorqueSim.state` reads the MuJoCo state as the OCP's (Pinocchio's ``x = [q; v]``, loop
joints included); :meth:`TorqueSim.push` applies a force on the base for a while.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from parawalk.envs.config import SimCfg
from parawalk.envs.motors import MotorEnvelope
from parawalk.envs.scene import Sensors, Stairs, build_model
from parawalk.robots import Robot


class TorqueSim:
    """One MuJoCo world of ``robot`` actuated by its actuators' torques.

    Args:
        robot: the robot model (complete: the motors; simplified: the serial joints).
        timestep: the physics step (s).
        stairs: the stairs of the scene, if any.

    Attributes:
        model, data: MuJoCo's.
        envelope: the motors' torque-speed envelope (the robot file's limits).
        sensors: the scene's sensors (loop openings, feet, base axes).
    """

    def __init__(self, robot: Robot, timestep: float, stairs: Stairs | None = None) -> None:
        self.robot = robot
        sim = dataclasses.replace(SimCfg(), timestep=timestep, frame_skip=1)
        model = build_model(robot, sim, stairs)
        # the servo's position and velocity gains off: the control is the drive's torque
        model.actuator_gainprm[:, 0] = 1.0
        model.actuator_biasprm[:, :3] = 0.0
        self.model = model
        self.data = mujoco.MjData(model)
        self.envelope = MotorEnvelope.of(model, robot.torque_limits, robot.velocity_limits)
        self.sensors = Sensors.of(model, robot)
        self._motor_v = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        self._base = model.body(robot.cfg.base_body).id
        self._push = np.zeros(6)
        self._push_until = -1.0

    def reset(self, x: np.ndarray) -> None:
        """Start at the OCP state ``x`` (time 0, no push)."""
        nq = self.robot.model.nq
        q, v = x[:nq], x[nq:]
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self.robot.q_to_qpos(q)
        self.data.qvel[:] = self.robot.v_to_qvel(q, v)
        self._push_until = -1.0
        mujoco.mj_forward(self.model, self.data)

    def state(self) -> np.ndarray:
        """The current state as the OCP's ``x = [q; v]``."""
        q = self.robot.qpos_to_q(self.data.qpos)
        return np.concatenate([q, self.robot.qvel_to_v(self.data.qpos, self.data.qvel)])

    @property
    def motor_speed(self) -> np.ndarray:
        """The motors' speeds (rad/s), actuator order."""
        return self.data.qvel[self._motor_v]

    def apply(self, torque: np.ndarray) -> None:
        """Command the motor torques ``torque`` (actuator order) for the next step: the drive's
        command is ``torque + b omega``, clamped by the motor to its peak torque."""
        self.data.ctrl[:] = torque + self.envelope.damping * self.motor_speed

    def applied_torque(self) -> np.ndarray:
        """The torque each motor applies now: the drive's clamped command less the back-EMF."""
        mujoco.mj_forward(self.model, self.data)
        return self.envelope.torque(self.data.actuator_force, self.motor_speed)

    def push(self, force: np.ndarray, duration: float) -> None:
        """Apply ``force`` (N, world frame, at the base's centre of mass) for ``duration`` s
        from now."""
        self._push = np.concatenate([np.asarray(force, dtype=float), np.zeros(3)])
        self._push_until = self.data.time + duration

    def step(self) -> None:
        """One physics step."""
        on = self.data.time < self._push_until - 1e-12
        self.data.xfrc_applied[self._base] = self._push if on else 0.0
        mujoco.mj_step(self.model, self.data)

    @property
    def base_height(self) -> float:
        """Height of the base (m)."""
        return float(self.data.qpos[2])

    @property
    def tilt(self) -> float:
        """Angle between the base's z axis and the vertical (rad)."""
        return float(np.arccos(np.clip(self.data.xmat[self._base][8], -1.0, 1.0)))

    def loop_opening(self) -> float:
        """Largest loop opening now (m)."""
        return float(self.sensors.closure(self.data.sensordata[None])[0][0])
