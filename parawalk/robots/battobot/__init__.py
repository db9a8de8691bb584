"""BattoBot-like serial-parallel biped (see :mod:`.description`).

:func:`generate` writes the two MJCF variants into ``parawalk/assets/battobot/``:

- ``battobot_complete.xml``: the tree, the six welds, position actuators on the 12 motors, and a
  ``home`` keyframe at the nominal closed configuration (computed by projection);
- ``battobot_simplified.xml``: the same tree with every loop joint frozen at that closed
  configuration, no closures, fictive actuators on the 12 serial joints.

Run ``python -m parawalk.robots.battobot`` after editing the description; a test checks that the
committed files are up to date.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from parawalk.robots.assembly import draft_robot, nominal_pose, turn_to_length
from parawalk.robots.battobot.description import (
    KNEE_DEAD_CENTRES,
    MOTORS,
    NOMINAL_SERIAL,
    ROBOT_NAME,
    SERIAL_JOINTS,
    build_robot,
    linkage_rods,
)
from parawalk.robots.mjcf_writer import Actuator, write_mjcf
from parawalk.robots.robot import Robot
from parawalk.robots.spec import VARIANTS, Linkage, RobotCfg

ASSET_DIR = Path(__file__).resolve().parents[2] / "assets" / ROBOT_NAME
SIDES = ("left", "right")
VARIANT_FILES = {v: ASSET_DIR / f"{ROBOT_NAME}_{v}.xml" for v in VARIANTS}

#: BattoBot as data (see :class:`parawalk.robots.spec.RobotCfg`)
ROBOT_CFG = RobotCfg(
    name=ROBOT_NAME,
    base_body="pelvis",
    legs=SIDES,
    foot_frame="sole",
    serial_joints=SERIAL_JOINTS,
    motors=MOTORS,
    linkages=(
        Linkage("knee", motors=("knee_motor",), joints=("knee",), dead_centres=KNEE_DEAD_CENTRES),
        Linkage(
            "ankle", motors=("ankle_motor_a", "ankle_motor_b"), joints=("ankle_pitch", "ankle_roll")
        ),
    ),
    # hip yaw, roll, pitch, knee, ankle pitch, roll: the reference OCP's importances
    ocp_joint_q=(20.0, 3.0, 1.0, 4.0, 1.0, 1.0),
    ocp_joint_v=(10.0, 3.0, 1.0, 2.0, 1.0, 1.0),
    title="BattoBot",
)


def generate(out_dir: Path = ASSET_DIR) -> dict[str, str]:
    """Build both variants' MJCF text from the description (and write them to ``out_dir``)."""
    root, welds, actuators = build_robot()
    header = "Generated from parawalk/robots/battobot/description.py: edit that file, not this one."
    robot = draft_robot(ROBOT_CFG, root, welds, actuators)
    q = nominal_pose(robot, NOMINAL_SERIAL, lambda q: close_loops(robot, q))
    qpos = robot.q_to_qpos(q)

    complete = write_mjcf(ROBOT_NAME, root, welds, actuators, keyframe=qpos, header_comment=header)
    frozen = {}
    for body in root.walk():
        j = body.joint
        if j is None or j.role in ("serial", "base"):
            continue
        jid = robot.joint_id(j.name)
        iq, nq = robot.model.joints[jid].idx_q, robot.model.joints[jid].nq
        frozen[j.name] = qpos[iq] if nq == 1 else qpos[iq : iq + 4]
    serial_actuators = _fictive_actuators(robot, q, actuators)
    serial_qpos = np.concatenate([qpos[:7], qpos[robot.q_index(robot.serial_joints)]])
    simplified = write_mjcf(
        ROBOT_NAME,
        root,
        welds,
        serial_actuators,
        frozen=frozen,
        keyframe=serial_qpos,
        header_comment=header,
    )
    texts = {"complete": complete, "simplified": simplified}
    out_dir.mkdir(parents=True, exist_ok=True)
    for variant, text in texts.items():
        (out_dir / VARIANT_FILES[variant].name).write_text(text)
    return texts


def close_loops(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Close every loop at the serial pose of ``q``: each motor first turns its crank until the
    rod's two end joints lie one rod length apart (Newton from the motor's zero, the reference
    CAD's crank), then the passive joints align the rod halves (projection, serial joints and
    motors held)."""
    from parawalk.robots import closed_loop_kinematics as clk

    model, data = robot.model, robot.model.createData()
    q = np.array(q, dtype=float)
    for motor, end_a, end_b, length in linkage_rods():
        ia, ib = robot.joint_id(end_a), robot.joint_id(end_b)

        def span(q: np.ndarray, ia: int = ia, ib: int = ib) -> float:
            pin.forwardKinematics(model, data, q)
            return float(np.linalg.norm(data.oMi[ia].translation - data.oMi[ib].translation))

        turn_to_length(q, robot.q_index([motor])[0], span, length)
    held = np.concatenate([robot.base_v, robot.serial_v, robot.motor_v])
    return clk.project(model, robot.closures, q, held)[0]


def _fictive_actuators(robot: Robot, q: np.ndarray, motors: list[Actuator]) -> list[Actuator]:
    """Serial-joint actuators of the simplified variant: the motors as the serial joints feel
    them at the nominal configuration, one rule for every quantity.

    With ``T = d(serial)/d(motor)`` the transmission Jacobian at ``q``, a joint-space torque is
    ``tau_serial = T^-T tau_motor`` and a joint-space impedance ``T^-T K_motor T^-1``:

    - torque limit: the largest torque the motors produce on that joint alone,
      ``|T^-T| tau_motor``;
    - PD gains and back-EMF damping: the diagonal of the motors' stiffness, damping and
      back-EMF ``tau_motor / omega_motor`` reflected, so that both robots have the same
      joint-space impedance at the nominal pose (the knee's ``kp`` is the knee motor's times
      the squared ratio 1.36: 277 instead of 150), each motor's damping the larger of its
      ``kd`` and its back-EMF (:class:`~parawalk.robots.mjcf_writer.Actuator`);
    - no-load speed: where the reflected back-EMF cancels the torque limit (torque limit over
      back-EMF damping; on a one-motor linkage, the motor's over the ratio), so that the joint's
      torque-speed envelope is the motors' line seen through the transmission.
    """
    T_inv = np.linalg.inv(robot.transmission_jacobian(q))
    by_joint = {a.joint: a for a in motors}
    ordered = [by_joint[m] for m in robot.motor_joints]
    tau_m = np.array([a.torque_limit for a in ordered])
    vel_m = np.array([a.velocity_limit for a in ordered])

    def reflected(gains: np.ndarray) -> np.ndarray:
        return np.diag(T_inv.T @ np.diag(gains) @ T_inv)

    tau_s = np.abs(T_inv.T) @ tau_m
    vel_s = tau_s / reflected(tau_m / vel_m)
    kp_s = reflected(np.array([a.kp for a in ordered]))
    kd_s = reflected(np.array([max(a.kd, a.back_emf) for a in ordered]))
    return [
        Actuator(
            name,
            name,
            round(float(tau_s[i]), 1),
            round(float(vel_s[i]), 1),
            round(float(kp_s[i]), 1),
            round(float(kd_s[i]), 2),
        )
        for i, name in enumerate(robot.serial_joints)
    ]
