"""Wallaby, a fully-parallel biped (see :mod:`.description`).

:func:`generate` writes its one MJCF model into ``parawalk/assets/wallaby/wallaby_complete.xml``:
the tree, the 16 point closures (MuJoCo ``connect`` between two sites), position actuators on the
12 motors, and a ``home`` keyframe at the nominal closed configuration. Wallaby has no simplified
variant: its ankle motors drive the ankle through rods that cross the knee, so the ankle's angle
depends on the knee's and no serial chain with one actuator per joint is equivalent to it
(``docs/wallaby.md``).

Run ``python -m parawalk.robots.wallaby`` after editing the description; a test checks that the
committed file is up to date.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from parawalk.robots.assembly import draft_robot, nominal_pose, turn_to_length
from parawalk.robots.mjcf_writer import write_mjcf
from parawalk.robots.robot import Robot
from parawalk.robots.spec import Linkage, RobotCfg
from parawalk.robots.wallaby.description import (
    MOTORS,
    NOMINAL_SERIAL,
    ROBOT_NAME,
    SERIAL_JOINTS,
    Rod,
    build_robot,
)

ASSET_DIR = Path(__file__).resolve().parents[2] / "assets" / ROBOT_NAME
SIDES = ("left", "right")
VARIANT_FILES = {"complete": ASSET_DIR / f"{ROBOT_NAME}_complete.xml"}

#: Wallaby as data (see :class:`parawalk.robots.spec.RobotCfg`)
ROBOT_CFG = RobotCfg(
    name=ROBOT_NAME,
    base_body="pelvis",
    legs=SIDES,
    foot_frame="sole",
    serial_joints=SERIAL_JOINTS,
    motors=MOTORS,
    linkages=(
        Linkage("yaw", motors=("yaw_motor",), joints=("hip_yaw",)),
        Linkage("hip", motors=("hip_motor_a", "hip_motor_b"), joints=("hip_roll", "hip_pitch")),
        Linkage("knee", motors=("knee_motor",), joints=("knee",)),
        Linkage(
            "ankle",
            motors=("ankle_motor_a", "ankle_motor_b"),
            joints=("ankle_pitch", "ankle_roll"),
            crosses=("knee",),
        ),
    ),
    # hip yaw, roll, pitch, knee, ankle pitch, roll: BattoBot's importances
    ocp_joint_q=(20.0, 3.0, 1.0, 4.0, 1.0, 1.0),
    ocp_joint_v=(10.0, 3.0, 1.0, 2.0, 1.0, 1.0),
    variants=("complete",),
    no_simplified=(
        "Wallaby is fully parallel: its ankle rods cross the knee, so no serial chain with one "
        "actuator per joint is equivalent to its motors"
    ),
    title="Wallaby",
)


def generate(out_dir: Path = ASSET_DIR) -> dict[str, str]:
    """Build the MJCF text of the complete model from the description (and write it)."""
    root, closures, actuators, rods = build_robot()
    header = "Generated from parawalk/robots/wallaby/description.py: edit that file, not this one."
    robot = draft_robot(ROBOT_CFG, root, closures, actuators)
    q = nominal_pose(robot, NOMINAL_SERIAL, lambda q: close_loops(robot, q, rods))
    text = write_mjcf(
        ROBOT_NAME, root, closures, actuators, keyframe=robot.q_to_qpos(q), header_comment=header
    )
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / VARIANT_FILES["complete"].name).write_text(text)
    return {"complete": text}


def close_loops(robot: Robot, q: np.ndarray, rods: list[Rod]) -> np.ndarray:
    """Close every loop at the serial pose of ``q``: each rod's driver (a motor, or a bellcrank
    for the rods that start on one) turns, from zero, until the rod's universal centre lies one
    rod length from the point it drives (Newton; the rods are in an order where every driven
    point is already placed), then the passive joints align (projection, serial joints, motors
    and bellcranks held)."""
    from parawalk.robots import closed_loop_kinematics as clk

    model, data = robot.model, robot.model.createData()
    q = np.array(q, dtype=float)
    by_name = {c.name: c for c in robot.closures}

    for rod in rods:
        c = by_name[rod.closure.name]
        centre = robot.joint_id(rod.universal)

        def span(q: np.ndarray, c: pin.RigidConstraintModel = c, centre: int = centre) -> float:
            pin.forwardKinematics(model, data, q)
            target = (data.oMi[c.joint2_id] * c.joint2_placement).translation
            return float(np.linalg.norm(data.oMi[centre].translation - target))

        # the rod's length: its end in the frame of its universal joint (as the file wrote it)
        length = float(np.linalg.norm(c.joint1_placement.translation))
        turn_to_length(q, robot.q_index([rod.driver])[0], span, length)
    drivers = robot.v_index([rod.driver for rod in rods])
    held = np.concatenate([robot.base_v, robot.serial_v, drivers])
    return clk.project(model, robot.closures, q, held)[0]
