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
    "weld_closures",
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


def weld_closures(
    mj_model: mujoco.MjModel, model: pin.Model, source: str | Path = "the robot file"
) -> list[pin.RigidConstraintModel]:
    """The 6D loop closures of ``model`` (Pinocchio, read from the MJCF file ``source``) that
    MuJoCo's welds of ``mj_model`` (the same file) impose, one per weld, named after it.

    Each closure is built from the weld as MuJoCo compiled it: ``eq_data`` holds the anchor in
    body2, the weld point in body1 and the orientation of body2 relative to body1, all in the
    *body* frames. Pinocchio attaches a body to the last of its joints, whose frame sits where
    the MJCF joint is (``pos``), not at the body's origin; the body's frame in Pinocchio gives its
    placement in that joint's frame, so the closure points are expressed in the joint frames
    whatever the joints' offsets in their bodies, and the two joints of a closure are those of
    the weld's two bodies (several welds may share a body). MuJoCo 4.0 pins the ``relpose``
    position of a weld in body1 to its ``anchor`` in body2, where Pinocchio's MJCF parser reads
    ``relpose`` as the pose of body2 in body1: reading the compiled weld keeps both engines
    closing the loop at the same point.

    Raises:
        ValueError: a weld joins a body that ``model`` does not have (``source`` is named).
    """
    closures = []
    for i in range(mj_model.neq):
        if mj_model.eq_type[i] != mujoco.mjtEq.mjEQ_WELD:
            continue
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_EQUALITY, i) or f"weld {i}"
        # The body frames of the weld's bodies in their Pinocchio joints (the world: universe).
        frames = []
        for body in (mj_model.eq_obj1id[i], mj_model.eq_obj2id[i]):
            if body == 0:
                frames.append((0, pin.SE3.Identity()))
                continue
            body_name = mj_model.body(body).name
            if not model.existFrame(body_name, pin.FrameType.BODY):
                raise ValueError(
                    f"malformed robot file {source}: weld {name!r} joins body {body_name!r}, "
                    "which the Pinocchio model does not have"
                )
            frame = model.frames[model.getFrameId(body_name, pin.FrameType.BODY)]
            frames.append((frame.parentJoint, frame.placement))
        (joint1, body1), (joint2, body2) = frames
        # eq_data = (anchor in body2, point in body1, orientation of body2 in body1, torquescale)
        eq = mj_model.eq_data[i]
        rel = pin.Quaternion(eq[6], eq[7], eq[8], eq[9]).toRotationMatrix()
        closure = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_6D,
            model,
            joint1,
            body1 * pin.SE3(rel, eq[3:6].copy()),
            joint2,
            body2 * pin.SE3(np.eye(3), eq[0:3].copy()),
            pin.ReferenceFrame.LOCAL,
        )
        closure.name = name
        closures.append(closure)
    return closures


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
    model = pin.buildModelFromMJCF(str(path))
    cfg = robot_cfg(name)
    closures = weld_closures(mj_model, model, path)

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
