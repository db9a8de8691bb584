"""The motors' torque-speed envelope, measured on the simulation.

Every actuator of a robot file is a DC motor (:class:`parawalk.robots.mjcf_writer.Actuator`):
peak torque ``tau_peak`` (its ``forcerange``) and no-load speed ``omega_0`` (the file's
``velocity_limit:<actuator>``), on the DC motor's linear law, whose envelope is

    ``|tau + (tau_peak / omega_0) omega| <= tau_peak``

(the drive's command saturates, the back-EMF takes ``tau_peak / omega_0`` per rad/s off the
torque in the direction of motion; a motor braking against its motion may exceed ``tau_peak``,
as the linear law allows). MuJoCo simulates it as the servo's clamped force and the actuator's
``damping`` (the back-EMF, integrated implicitly). :class:`MotorEnvelope` measures, from the
sensors recorded at each physics substep, the motor torque that MuJoCo applied (the servo's
force less its damping times the speed) and how far it leaves the envelope stated by the
robot's limits: an independent check that the simulated motor is the specified one.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from parawalk.envs.scene import Sensors


@dataclass(frozen=True)
class MotorEnvelope:
    """Each actuator's envelope (actuator order) and the model's back-EMF damping.

    Attributes:
        peak_torque: ``tau_peak`` per actuator (N m), the robot's torque limits.
        no_load_speed: ``omega_0`` per actuator (rad/s), the robot's velocity limits.
        damping: the back-EMF damping MuJoCo applies: the model's own ``actuator_damping``
            (N m s/rad), not a copy, so that the measure follows an edited model.
    """

    peak_torque: np.ndarray
    no_load_speed: np.ndarray
    damping: np.ndarray

    @classmethod
    def of(
        cls, model: mujoco.MjModel, torque_limits: np.ndarray, velocity_limits: np.ndarray
    ) -> MotorEnvelope:
        """The envelope of the robot's limits, with ``model``'s damping (a view)."""
        return cls(
            peak_torque=np.asarray(torque_limits, dtype=float),
            no_load_speed=np.asarray(velocity_limits, dtype=float),
            damping=model.actuator_damping,
        )

    def torque(self, force: np.ndarray, speed: np.ndarray) -> np.ndarray:
        """The motor torque applied: the servo's force less the back-EMF, ``(..., nu)``."""
        return force - self.damping * speed

    def excess(self, records: np.ndarray, sensors: Sensors) -> np.ndarray:
        """The largest excess over the envelope (N m), over the actuators and the records of
        each world: ``records`` ``(n, nrecord, nsensordata)`` gives ``(n,)``."""
        force = records[:, :, sensors.actuator_force]
        speed = records[:, :, sensors.actuator_vel]
        back_emf = self.peak_torque / self.no_load_speed
        over = np.abs(self.torque(force, speed) + back_emf * speed) - self.peak_torque
        return np.maximum(over.max(axis=(1, 2)), 0.0)
