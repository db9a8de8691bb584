"""Reading a robot file: the MJCF of one variant into a :class:`~parawalk.robots.robot.Robot`,
its Pinocchio model, its MuJoCo model and the loop closures both engines impose.

The registry (:mod:`parawalk.robots`) names the robots and their files; this module knows
nothing of them but the spec it is given, so that a robot's own package (its generator) can
read a draft of itself.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from parawalk.robots.robot import Robot
from parawalk.robots.spec import RobotCfg


def loop_closures(
    mj_model: mujoco.MjModel, model: pin.Model, source: str | Path = "the robot file"
) -> list[pin.RigidConstraintModel]:
    """The loop closures of ``model`` (Pinocchio, read from the MJCF file ``source``) that
    MuJoCo's equalities of ``mj_model`` (the same file) impose, one per equality, named after it:
    a ``weld`` gives a 6D closure (``CONTACT_6D``, ``Log(1M2) = 0``), a ``connect`` between two
    sites a 3D one (``CONTACT_3D``: the two points coincide, rotation free).

    Each closure is built from the equality as MuJoCo compiled it. A weld's ``eq_data`` holds the
    anchor in body2, the weld point in body1 and the orientation of body2 relative to body1, all
    in the *body* frames; a connect's points are its two sites. Pinocchio attaches a body to the
    last of its joints, whose frame sits where the MJCF joint is (``pos``), not at the body's
    origin; the body's frame in Pinocchio gives its placement in that joint's frame, so the
    closure points are expressed in the joint frames whatever the joints' offsets in their
    bodies, and the two joints of a closure are those of its two bodies (several closures may
    share a body). MuJoCo 4.0 pins the ``relpose`` position of a weld in body1 to its ``anchor``
    in body2, where Pinocchio's MJCF parser reads ``relpose`` as the pose of body2 in body1:
    reading the compiled weld keeps both engines closing the loop at the same point.

    Raises:
        ValueError: an equality joins a body that ``model`` does not have, or is of a kind that
            closes no loop (``source`` is named).
    """
    weld, connect = mujoco.mjtEq.mjEQ_WELD, mujoco.mjtEq.mjEQ_CONNECT
    closures = []
    for i in range(mj_model.neq):
        kind = mujoco.mjtEq(int(mj_model.eq_type[i]))
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_EQUALITY, i) or f"equality {i}"
        if kind not in (weld, connect):
            raise ValueError(
                f"malformed robot file {source}: equality {name!r} is a "
                f"{kind.name}; loops close with a weld (6D) or a connect (3D)"
            )
        ids = (mj_model.eq_obj1id[i], mj_model.eq_obj2id[i])
        on_sites = mj_model.eq_objtype[i] == mujoco.mjtObj.mjOBJ_SITE
        if kind == connect and not on_sites:
            raise ValueError(
                f"malformed robot file {source}: connect {name!r} must join two sites "
                "(site1, site2): a body-semantic connect closes at the unclosed reference pose"
            )
        bodies = [mj_model.site_bodyid[k] for k in ids] if on_sites else list(ids)
        # The body frames of the equality's bodies in their Pinocchio joints (the world: universe).
        frames = []
        for body in bodies:
            if body == 0:
                frames.append((0, pin.SE3.Identity()))
                continue
            body_name = mj_model.body(body).name
            if not model.existFrame(body_name, pin.FrameType.BODY):
                raise ValueError(
                    f"malformed robot file {source}: {name!r} joins body {body_name!r}, "
                    "which the Pinocchio model does not have"
                )
            frame = model.frames[model.getFrameId(body_name, pin.FrameType.BODY)]
            frames.append((frame.parentJoint, frame.placement))
        (joint1, body1), (joint2, body2) = frames
        if kind == connect:
            point1, point2 = (mj_model.site_pos[k].copy() for k in ids)
            closure = pin.RigidConstraintModel(
                pin.ContactType.CONTACT_3D,
                model,
                joint1,
                body1 * pin.SE3(np.eye(3), point1),
                joint2,
                body2 * pin.SE3(np.eye(3), point2),
                pin.ReferenceFrame.LOCAL,
            )
        else:
            # eq_data = (anchor in body2, point in body1, orientation of body2 in body1, scale)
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


def read_robot(path: str | Path, cfg: RobotCfg, variant: str, q0: str | None = "home") -> Robot:
    """Build a :class:`Robot` of spec ``cfg`` from an MJCF file (``q0`` names the keyframe of
    the nominal pose; ``None`` uses Pinocchio's neutral configuration)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"robot asset not found: {path}")
    try:
        mj_model = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        raise ValueError(f"malformed robot file {path}: {exc}") from exc
    model = pin.buildModelFromMJCF(str(path))
    name = cfg.name
    closures = loop_closures(mj_model, model, path)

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
