"""Robots: one MJCF description per variant, read by both Pinocchio and MuJoCo.

Example::

    from parawalk.robots import load

    robot = load("battobot", variant="complete")
    robot.model, robot.closures        # Pinocchio model and its 6D loop closures
    robot.mj_model                     # MuJoCo model of the same file
    robot.q0                           # nominal closed configuration
    q = robot.forward_kinematics(motor_positions)   # closed-loop kinematics
    print(robot.summary())

Variants: ``complete`` (tree + closures, 12 motors) and ``simplified`` (loop joints frozen at the
nominal closed configuration, 12 fictive serial actuators).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from parawalk.robots import battobot
from parawalk.robots.closed_loop_kinematics import ClosureError
from parawalk.robots.robot import Robot
from parawalk.robots.spec import VARIANTS, Linkage, RobotCfg, Variant

#: the robots, by name: each is a folder exporting ``ROBOT_CFG``, ``VARIANT_FILES`` and
#: ``generate`` (see ``docs/robots.md``)
ROBOTS = {"battobot": battobot}
DEFAULT_ROBOT = "battobot"

__all__ = [
    "DEFAULT_ROBOT",
    "ROBOTS",
    "VARIANTS",
    "ClosureError",
    "Linkage",
    "Robot",
    "RobotCfg",
    "load",
    "load_from_file",
    "robot_cfg",
    "Variant",
]


def robot_cfg(name: str) -> RobotCfg:
    """The spec of a registered robot (``ValueError`` listing the robots if unknown)."""
    if name not in ROBOTS:
        raise ValueError(f"unknown robot {name!r}; available robots: {', '.join(sorted(ROBOTS))}")
    return ROBOTS[name].ROBOT_CFG


def load(name: str = DEFAULT_ROBOT, variant: str = "complete") -> Robot:
    """Load a robot variant.

    Raises:
        ValueError: unknown robot or variant (the message lists the valid ones).
        FileNotFoundError: the variant's MJCF asset is missing (the message names the file).
    """
    robot_cfg(name)
    if variant not in VARIANTS:
        raise ValueError(f"unknown variant {variant!r}; available variants: {', '.join(VARIANTS)}")
    return load_from_file(ROBOTS[name].VARIANT_FILES[variant], name, variant)


def load_from_file(path: str | Path, name: str, variant: str, q0: str | None = "home") -> Robot:
    """Build a :class:`Robot` from an MJCF file (``q0`` names the keyframe of the nominal pose;
    ``None`` uses Pinocchio's neutral configuration)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"robot asset not found: {path}")
    try:
        mj_model = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        raise ValueError(f"malformed robot file {path}: {exc}") from exc
    model, constraints = pin.buildModelAndLegacyConstraintsFromMJCF(str(path))
    cfg = robot_cfg(name)

    closures = []
    for i in range(mj_model.neq):
        if mj_model.eq_type[i] != mujoco.mjtEq.mjEQ_WELD:
            continue
        body1 = mj_model.eq_obj1id[i]
        joint1 = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.body_jntadr[body1])
        match = [c for c in constraints if model.names[c.joint1_id] == joint1]
        if len(match) != 1:
            raise ValueError(f"malformed robot file {path}: weld {i} has no matching closure")
        closure = match[0]
        closure.name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_EQUALITY, i)
        # The weld point as MuJoCo simulates it: eq_data = (anchor in body2, point in body1,
        # orientation of body2 relative to body1, torquescale).
        eq = mj_model.eq_data[i]
        rel = pin.Quaternion(eq[6], eq[7], eq[8], eq[9]).toRotationMatrix()
        closure.joint1_placement = pin.SE3(rel, eq[3:6].copy())
        closure.joint2_placement = pin.SE3(np.eye(3), eq[0:3].copy())
        closures.append(closure)

    actuated = [
        mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.actuator_trnid[a, 0])
        for a in range(mj_model.nu)
    ]
    act_names = [
        mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in range(mj_model.nu)
    ]
    torque = np.abs(mj_model.actuator_forcerange[:, 1]).copy()
    velocity = np.array([mj_model.numeric(f"velocity_limit:{n}").data[0] for n in act_names])
    serial = cfg.serial_joint_names
    motors = [j for j in cfg.motor_names if model.existJointName(j)]
    loop = [
        n
        for n in model.names[1:]
        if n not in serial
        and model.joints[model.getJointId(n)].shortname() != "JointModelFreeFlyer"
    ]
    for joint_name, tau, vel in zip(actuated, torque, velocity, strict=True):
        j = model.joints[model.getJointId(joint_name)]
        model.upperEffortLimit[j.idx_v] = tau
        model.upperVelocityLimit[j.idx_v] = vel
    model.lowerEffortLimit = -model.upperEffortLimit
    model.lowerVelocityLimit = -model.upperVelocityLimit

    robot = Robot(
        cfg=cfg,
        name=name,
        variant=variant,
        mjcf_path=path,
        model=model,
        closures=closures,
        mj_model=mj_model,
        actuated_joints=actuated,
        serial_joints=serial,
        motor_joints=motors if variant == "complete" else [],
        loop_joints=loop,
        feet_frames=cfg.feet_frames,
        torque_limits=torque,
        velocity_limits=velocity,
        q0=pin.neutral(model),
    )
    if q0 is not None:
        key = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_KEY, q0)
        if key < 0:
            raise ValueError(f"malformed robot file {path}: no keyframe {q0!r}")
        robot.q0 = robot.qpos_to_q(mj_model.key_qpos[key])
    return robot
