"""The robot object returned by :func:`parawalk.robots.load`.

One MJCF file per variant is the source that both engines read: MuJoCo directly, Pinocchio's
kinematic tree through its MJCF parser. The loop closures are not the parser's: each of MuJoCo's
compiled welds becomes a 6D ``RigidConstraintModel`` between the Pinocchio joints of its two
bodies, each connect a 3D one (:func:`parawalk.robots.loader.loop_closures`). The file's ``home``
keyframe is the nominal closed configuration.

Conventions between the engines: Pinocchio stores quaternions (x, y, z, w), MuJoCo (w, x, y, z);
Pinocchio's free-flyer velocity is (linear, angular) in the base frame, MuJoCo's is linear in the
world frame and angular in the base frame. :meth:`Robot.q_to_qpos` and friends convert.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from parawalk.robots import closed_loop_kinematics as clk
from parawalk.robots.spec import RobotCfg


@dataclass
class Robot:
    """A robot variant as seen by Pinocchio and MuJoCo, with its names, indices and limits.

    Attributes:
        cfg: the robot's spec (legs, joints, linkages), from its folder.
        name: robot name (``cfg.name``).
        variant: ``"complete"`` (tree + closures, actuated on the motors) or ``"simplified"``
            (serial chain, loop joints frozen, fictive actuators on the serial joints).
        mjcf_path: the MJCF file both engines were built from.
        model: Pinocchio model (free-flyer base).
        closures: loop closures (``RigidConstraintModel``, LOCAL), one per MJCF weld (6D) or
            connect (3D), named after it and built from MuJoCo's compiled equality
            (:func:`parawalk.robots.loader.loop_closures`).
        mj_model: MuJoCo model.
        actuated_joints: names of the joints that carry actuators (the 12 motors for
            ``complete``, the 12 serial joints for ``simplified``), in actuator order.
        serial_joints: the serial joints, leg by leg (``cfg.serial_joint_names``).
        motor_joints: the physical motors, leg by leg (empty for ``simplified``); a motor may
            also be a serial joint (BattoBot's hip motors).
        loop_joints: joints that are neither serial nor base (linkage motors, passive joints).
        feet_frames: sole frames, left then right.
        torque_limits, velocity_limits: per actuated joint.
        q0: nominal closed configuration (Pinocchio convention).
    """

    cfg: RobotCfg
    name: str
    variant: str
    mjcf_path: Path
    model: pin.Model
    closures: list[pin.RigidConstraintModel]
    mj_model: mujoco.MjModel
    actuated_joints: list[str]
    serial_joints: list[str]
    motor_joints: list[str]
    loop_joints: list[str]
    feet_frames: list[str]
    torque_limits: np.ndarray
    velocity_limits: np.ndarray
    q0: np.ndarray = field(repr=False)

    # ----- indices -------------------------------------------------------------------------
    def joint_id(self, name: str) -> int:
        """Pinocchio joint id of a joint name (KeyError naming it if absent)."""
        if not self.model.existJointName(name):
            raise KeyError(f"no joint {name!r} in {self.name}/{self.variant}")
        return self.model.getJointId(name)

    def v_index(self, names: list[str]) -> np.ndarray:
        """Velocity indices (Pinocchio) of 1-dof joints."""
        return np.array([self.model.joints[self.joint_id(n)].idx_v for n in names], dtype=int)

    def q_index(self, names: list[str]) -> np.ndarray:
        """Configuration indices (Pinocchio) of 1-dof joints."""
        return np.array([self.model.joints[self.joint_id(n)].idx_q for n in names], dtype=int)

    @cached_property
    def actuated_v(self) -> np.ndarray:
        """Velocity indices of the actuated joints, in actuator order."""
        return self.v_index(self.actuated_joints)

    @cached_property
    def serial_v(self) -> np.ndarray:
        """Velocity indices of the serial joints, leg by leg."""
        return self.v_index(self.serial_joints)

    @cached_property
    def motor_v(self) -> np.ndarray:
        """Velocity indices of the motors, leg by leg (empty for ``simplified``)."""
        return self.v_index(self.motor_joints)

    @cached_property
    def feet_frame_ids(self) -> list[int]:
        """Pinocchio frame ids of the soles, leg by leg."""
        return [self.model.getFrameId(f) for f in self.feet_frames]

    @property
    def base_v(self) -> np.ndarray:
        """Velocity indices of the floating base (the first six)."""
        return np.arange(6)

    @cached_property
    def scratch_data(self) -> pin.Data:
        """A Pinocchio data of :attr:`model` that the kinematic methods below work in, one
        call at a time (creating one per call was the largest part of lifting a walk's
        states)."""
        return self.model.createData()

    @cached_property
    def mass(self) -> float:
        """Total mass (kg)."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @cached_property
    def actuation_matrix(self) -> np.ndarray:
        """``nv x nu`` selection of the actuated joints: tau = B u."""
        B = np.zeros((self.model.nv, len(self.actuated_joints)))
        B[self.actuated_v, np.arange(len(self.actuated_joints))] = 1.0
        return B

    @cached_property
    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper limits of the actuated joints."""
        iq = self.q_index(self.actuated_joints)
        return self.model.lowerPositionLimit[iq].copy(), self.model.upperPositionLimit[iq].copy()

    # ----- closed-loop kinematics ------------------------------------------------------------
    def closure_residual(self, q: np.ndarray) -> np.ndarray:
        """Stacked residuals of all closures: ``Log(1M2)`` of a 6D one, ``1p2`` of a 3D one
        (empty for the simplified variant)."""
        return clk.closure_residual(self.model, self.scratch_data, self.closures, q)

    def project(self, q: np.ndarray, hold: str = "motors", **kwargs) -> np.ndarray:
        """Closest closed configuration to ``q`` holding the base and the ``"motors"`` or the
        ``"serial"`` joints fixed, or the base alone (``"base"``: every joint moves, by the
        least change; a closed configuration exists near any ``q`` the linkages nearly reach).
        Raises :class:`ClosureError` outside the linkage's range."""
        fixed = {"motors": self.motor_v, "serial": self.serial_v, "base": np.zeros(0, int)}
        if hold not in fixed:
            raise ValueError(f"hold must be 'motors', 'serial' or 'base', not {hold!r}")
        return clk.project(
            self.model,
            self.closures,
            q,
            np.concatenate([self.base_v, fixed[hold]]),
            data=self.scratch_data,
            **kwargs,
        )[0]

    def project_velocity(self, q: np.ndarray, v: np.ndarray, hold: str = "motors") -> np.ndarray:
        """Velocity tangent to the closure manifold at a closed ``q``: the base and the held
        (``"motors"`` or ``"serial"``) velocities are kept, the others follow the closures."""
        fixed = {"motors": self.motor_v, "serial": self.serial_v}
        if hold not in fixed:
            raise ValueError(f"hold must be 'motors' or 'serial', not {hold!r}")
        v = np.array(v, dtype=float)
        if not self.closures:
            return v
        _, J = clk.closure_jacobian(self.model, self.scratch_data, self.closures, q)
        held = np.concatenate([self.base_v, fixed[hold]])
        free = np.setdiff1d(np.arange(self.model.nv), held)
        v[free] = -np.linalg.lstsq(J[:, free], J[:, held] @ v[held], rcond=None)[0]
        return v

    def forward_kinematics(
        self, motor_positions: np.ndarray, q_guess: np.ndarray | None = None
    ) -> np.ndarray:
        """Closed configuration for given motor positions (the serial joints follow)."""
        q = np.array(self.q0 if q_guess is None else q_guess, dtype=float)
        q[self.q_index(self.motor_joints)] = motor_positions
        return self.project(q, hold="motors")

    def inverse_kinematics(
        self, serial_positions: np.ndarray, q_guess: np.ndarray | None = None
    ) -> np.ndarray:
        """Closed configuration for given serial-joint positions (the motors follow)."""
        q = np.array(self.q0 if q_guess is None else q_guess, dtype=float)
        q[self.q_index(self.serial_joints)] = serial_positions
        return self.project(q, hold="serial")

    def linkage_joints(self, closure: str) -> list[str]:
        """Serial joints that a closure's linkage drives: those on the kinematic path between the
        closure's two joints (for a knee four-bar, the knee; for an ankle rod, ankle pitch and
        roll)."""
        match = [c for c in self.closures if c.name == closure]
        if not match:
            raise KeyError(f"no closure {closure!r} in {self.name}/{self.variant}")
        c = match[0]
        a, b = set(self.model.supports[c.joint1_id]), set(self.model.supports[c.joint2_id])
        path = a ^ b
        return [n for n in self.serial_joints if self.joint_id(n) in path]

    def transmission_jacobian(self, q: np.ndarray) -> np.ndarray:
        """d(serial-joint velocities)/d(motor velocities) at a closed configuration (12 x 12)."""
        return clk.transmission_jacobian(
            self.model,
            self.closures,
            q,
            self.motor_v,
            self.serial_v,
            held_dofs=self.base_v,
            data=self.scratch_data,
        )

    def reduction_ratios(
        self, joint: str, angles: np.ndarray, leg: str | None = None
    ) -> tuple[np.ndarray, list[str]]:
        """Reduction ratios dq_motor/dq_joint along a sweep of one leg-local serial joint.

        ``joint`` is a joint that a linkage of :attr:`cfg` drives (BattoBot: ``"knee"``, one
        ratio, or ``"ankle_pitch"`` / ``"ankle_roll"``, one per ankle motor, the other ankle
        joint held); ``leg`` defaults to the first leg. The other serial joints stay at their
        nominal values; the sweep follows the closure manifold by continuation from the nominal
        pose; angles where the linkage cannot close (past a dead centre) get NaN.

        Returns the ratios (len(angles) x n motors of the linkage) and the motor names.
        """
        if not self.closures:
            raise ValueError("reduction ratios need the complete variant (closures)")
        driven = [j for link in self.cfg.linkages for j in link.joints]
        if joint not in driven:
            raise ValueError(f"unknown linkage joint {joint!r}; choose from {sorted(driven)}")
        leg = leg or self.cfg.legs[0]
        if leg not in self.cfg.legs:
            raise ValueError(f"unknown leg {leg!r}; the legs: {', '.join(self.cfg.legs)}")
        link = self.cfg.linkage_of(joint)
        target = f"{leg}_{joint}"
        motors = [f"{leg}_{m}" for m in link.motors]
        row = self.serial_joints.index(target)
        cols = [self.motor_joints.index(m) for m in motors]
        block_rows = [self.serial_joints.index(f"{leg}_{j}") for j in link.joints]
        serial = self.q0[self.q_index(self.serial_joints)].copy()
        order = np.argsort(np.abs(np.asarray(angles) - serial[row]))
        ratios = np.full((len(angles), len(motors)), np.nan)
        guesses = {}
        for i in order:
            s = serial.copy()
            s[row] = angles[i]
            nearest = min(guesses, key=lambda a: abs(a - angles[i]), default=None)
            try:
                q = self.inverse_kinematics(s, None if nearest is None else guesses[nearest])
            except clk.ClosureError:
                continue  # outside the linkage's range: the ratio stays NaN
            guesses[angles[i]] = q
            T = self.transmission_jacobian(q)
            block = np.linalg.inv(T[np.ix_(block_rows, cols)])  # d motor / d serial
            ratios[i] = block[:, block_rows.index(row)]
        return ratios, motors

    # ----- conversions between Pinocchio and MuJoCo ------------------------------------------
    def q_to_qpos(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio configuration -> MuJoCo ``qpos`` (quaternions xyzw -> wxyz)."""
        qpos = np.array(q, dtype=float)
        for idx in self._quat_q_indices:
            qpos[idx : idx + 4] = np.roll(q[idx : idx + 4], 1)
        return qpos

    def qpos_to_q(self, qpos: np.ndarray) -> np.ndarray:
        """MuJoCo ``qpos`` -> Pinocchio configuration."""
        q = np.array(qpos, dtype=float)
        for idx in self._quat_q_indices:
            q[idx : idx + 4] = np.roll(qpos[idx : idx + 4], -1)
        return q

    def v_to_qvel(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Pinocchio velocity -> MuJoCo ``qvel`` (base linear velocity to the world frame)."""
        qvel = np.array(v, dtype=float)
        R = pin.Quaternion(np.asarray(q[3:7])).toRotationMatrix()
        qvel[0:3] = R @ v[0:3]
        return qvel

    def qvel_to_v(self, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """MuJoCo ``qvel`` -> Pinocchio velocity."""
        v = np.array(qvel, dtype=float)
        R = pin.Quaternion(*qpos[3:7]).toRotationMatrix()
        v[0:3] = R.T @ qvel[0:3]
        return v

    @cached_property
    def _quat_q_indices(self) -> list[int]:
        out = []
        for j in self.model.joints[1:]:
            short = j.shortname()
            if short == "JointModelFreeFlyer":
                out.append(j.idx_q + 3)
            elif short == "JointModelSpherical":
                out.append(j.idx_q)
        return out

    @cached_property
    def closure_rank(self) -> int:
        """Rank of the closure Jacobian at the nominal pose: the independent closure rows (a
        planar four-bar's 6D weld has 3, its 3D connect 2)."""
        if not self.closures:
            return 0
        _, J = clk.closure_jacobian(self.model, self.model.createData(), self.closures, self.q0)
        return int(np.linalg.matrix_rank(J, tol=1e-9))

    @property
    def mobility(self) -> int:
        """Degrees of freedom of the closed mechanism: nv minus the closure rank (6 for the base
        plus one per actuated joint on a fully actuated robot)."""
        return self.model.nv - self.closure_rank

    def summary(self) -> str:
        """Human-readable description: sizes, masses, closures, actuators and limits."""
        rows = clk.closure_rows(self.closures)[-1].stop if self.closures else 0
        lines = [
            f"{self.name} / {self.variant}  ({self.mjcf_path.name})",
            f"  total mass {self.mass:.3f} kg, nq {self.model.nq}, nv {self.model.nv}, "
            f"closures {len(self.closures)} ({rows} rows, rank "
            f"{self.closure_rank}), actuators {len(self.actuated_joints)}",
            f"  mobility {self.mobility} (6 base + {self.mobility - 6} joint dofs)",
        ]
        data = self.model.createData()
        com = pin.centerOfMass(self.model, data, self.q0)
        lines.append(f"  nominal base height {self.q0[2]:.4f} m, CoM {np.round(com, 4).tolist()}")
        if self.closures:
            lines.append(
                f"  nominal closure residual {np.max(np.abs(self.closure_residual(self.q0))):.2e}"
            )
            lines.append("  closures: " + ", ".join(c.name for c in self.closures))
        lo, hi = self.position_limits
        lines.append(
            f"  {'actuated joint':<26}{'range (rad)':>20}{'torque (Nm)':>13}{'speed (rad/s)':>15}"
        )
        for n, a, b, t, s in zip(
            self.actuated_joints, lo, hi, self.torque_limits, self.velocity_limits, strict=True
        ):
            lines.append(f"  {n:<26}{f'[{a:+.2f}, {b:+.2f}]':>20}{t:>13.1f}{s:>15.1f}")
        lines.append("  feet frames: " + ", ".join(self.feet_frames))
        return "\n".join(lines)
