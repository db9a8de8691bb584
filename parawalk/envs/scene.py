"""The MuJoCo scene of a walking task: the robot's MJCF plus a floor (and stairs), a light and
sensors.

The robot file stays the one description shared with Pinocchio; :func:`build_model` adds what
the simulation needs around it, applies the physics settings of a
:class:`~parawalk.envs.config.SimCfg`, and adds the sensors the environment reads
(:class:`Sensors`). Everything the environment observes or rewards beyond ``qpos`` and ``qvel``
is a MuJoCo sensor, so it is computed inside the engine at every substep, for one world or many,
on the CPU or on MuJoCo Warp:

- ``closure_gap:<closure>`` (``framepos``) and, for a weld, ``closure_rot:<weld>``
  (``framequat``): the second closure point in the frame of the first, two sites placed where the
  weld holds them together (a connect's own two sites); the
  norm is the loop's opening, the quaternion its rotation error;
- ``foot_pos:<site>`` (``framepos``): each sole, world frame;
- ``foot_force:<body>`` (``contact``, net force): the ground's force on each foot (the floor
  and the stairs: every geom of the world body), world frame;
- ``com`` (``subtreecom``): the robot's centre of mass;
- ``base_axis:x``, ``:y``, ``:z`` (``framexaxis``...): the base frame's axes in the world, the
  columns of its rotation matrix;
- ``actuator_force:<actuator>`` (``actuatorfrc``): the servo's force, before the motor's
  back-EMF (the actuator's ``damping``, a passive force);
- ``actuator_vel:<actuator>`` (``actuatorvel``): the motor's speed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from parawalk.envs.config import SimCfg
from parawalk.robots import Robot, load

if TYPE_CHECKING:
    from parawalk.envs.reference import ReferenceMotion

#: name of the floor geom
FLOOR = "floor"
#: name prefix of the stair geoms (``stair:0`` is the lowest)
STAIR = "stair"

#: the sensors of a frame's x, y and z axes
_AXES = (
    mujoco.mjtSensor.mjSENS_FRAMEXAXIS,
    mujoco.mjtSensor.mjSENS_FRAMEYAXIS,
    mujoco.mjtSensor.mjSENS_FRAMEZAXIS,
)

#: MuJoCo ``contact`` sensor parameters (``intprm``): the data field "force", the net force
#: over the matched contacts (world frame), one output
_CONTACT_FORCE, _CONTACT_NETFORCE = 2, 3


@dataclass(frozen=True)
class Sensors:
    """Where each quantity sits in ``sensordata`` (indices into the last axis).

    Attributes:
        closure_gap: ``(nclosure, 3)``: the second point of each loop closure (weld or connect)
            in the first's frame (m).
        closure_quat: ``(nweld, 4)``: the second weld frame in the first's (w, x, y, z); a
            connect leaves the rotation free.
        foot_pos: ``(feet, 3)``: sole positions, world frame, in the order of the legs.
        foot_force: ``(feet, 3)``: floor's force on each foot, world frame.
        com: ``(3,)``: centre of mass.
        base_axes: ``(3, 3)``: the base frame's x, y and z axes, world frame (the rows of the
            transposed rotation matrix).
        actuator_force: ``(nu,)``: actuator forces, actuator order (the drive's command, before
            the back-EMF).
        actuator_vel: ``(nu,)``: actuator speeds, actuator order.
    """

    closure_gap: np.ndarray
    closure_quat: np.ndarray
    foot_pos: np.ndarray
    foot_force: np.ndarray
    com: np.ndarray
    base_axes: np.ndarray
    actuator_force: np.ndarray
    actuator_vel: np.ndarray

    @classmethod
    def of(cls, model: mujoco.MjModel, robot: Robot) -> Sensors:
        """The indices of the sensors :func:`build_model` added to ``model``."""

        def at(names: list[str], dim: int) -> np.ndarray:
            rows = [model.sensor_adr[model.sensor(n).id] + np.arange(dim) for n in names]
            return np.array(rows, dtype=int).reshape(len(names), dim)

        closures, welds = _closure_names(model), _closure_names(model, mujoco.mjtEq.mjEQ_WELD)
        feet_bodies = [
            model.body(model.site_bodyid[model.site(s).id]).name for s in robot.feet_frames
        ]
        actuators = [model.actuator(i).name for i in range(model.nu)]
        return cls(
            closure_gap=at([f"closure_gap:{c}" for c in closures], 3),
            closure_quat=at([f"closure_rot:{w}" for w in welds], 4),
            foot_pos=at([f"foot_pos:{s}" for s in robot.feet_frames], 3),
            foot_force=at([f"foot_force:{b}" for b in feet_bodies], 3),
            com=at(["com"], 3)[0],
            base_axes=at([f"base_axis:{axis}" for axis in "xyz"], 3),
            actuator_force=at([f"actuator_force:{a}" for a in actuators], 1)[:, 0],
            actuator_vel=at([f"actuator_vel:{a}" for a in actuators], 1)[:, 0],
        )

    def closure(self, sensordata: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Largest opening (m) and rotation error (rad) of the closures in each row of
        ``sensordata``: ``(n, nsensordata)`` gives two ``(n,)`` arrays, and records ``(n,
        nrecord, nsensordata)`` the largest over each world's records (zeros without
        closures)."""
        n = len(sensordata)
        if len(self.closure_gap) == 0:
            return np.zeros(n), np.zeros(n)
        rows = sensordata.reshape(n, -1, sensordata.shape[-1])
        gap = rows[:, :, self.closure_gap].reshape(n, -1, 3)
        gap2 = np.einsum("nki,nki->nk", gap, gap).max(axis=1)
        if len(self.closure_quat) == 0:
            return np.sqrt(gap2), np.zeros(n)
        w = np.abs(rows[:, :, self.closure_quat[:, 0]]).reshape(n, -1).min(axis=1)
        return np.sqrt(gap2), 2.0 * np.arccos(np.minimum(w, 1.0))


@dataclass(frozen=True)
class Stairs:
    """A flight of steps on the floor, along the walking direction (x): tread ``i`` is a solid
    block from riser ``risers[i]`` to the next riser (the last one, the landing, ``landing``
    beyond its riser), its top at ``heights[i]``, ``width`` wide across the walk.

    Attributes:
        risers: x of the front edge of each tread (m), increasing.
        heights: height of each tread's top (m), above the floor.
        landing: length of the last tread (m).
        width: width of the treads (m), centred on the walk.
    """

    risers: tuple[float, ...]
    heights: tuple[float, ...]
    landing: float = 1.0
    width: float = 1.0

    def __post_init__(self) -> None:
        if len(self.risers) != len(self.heights) or not self.risers:
            raise ValueError(
                f"stairs need one height per riser, got {len(self.risers)} risers and "
                f"{len(self.heights)} heights"
            )
        if np.any(np.diff(self.risers) <= 0.0) or min(self.heights) <= 0.0:
            raise ValueError(
                f"stair risers must increase and treads stand above the floor: risers "
                f"{self.risers}, heights {self.heights}"
            )

    @classmethod
    def of_reference(cls, reference: ReferenceMotion) -> Stairs | None:
        """The stairs a reference climbs, ``None`` on flat ground: one tread per change of the
        ground height under its steps (``reference.step_heights``, the gait's), the riser
        halfway between the footholds on either side of it (each step's landing place, the
        first contact of its foot)."""
        heights = reference.step_heights
        if not heights or max(abs(h) for h in heights) < 1e-9:
            return None
        feet_x = reference.feet[:, :, 0]
        landings = [
            (k, i)
            for k in range(1, len(reference.contacts))
            for i in range(reference.contacts.shape[1])
            if reference.contacts[k, i] and not reference.contacts[k - 1, i]
        ]
        if len(landings) != len(heights):
            raise ValueError(
                f"the reference has {len(landings)} touchdowns for {len(heights)} step heights"
            )
        x = [float(feet_x[0].max())] + [float(feet_x[k, i]) for k, i in landings]
        ground = [0.0, *heights]
        risers, tops = [], []
        for step in range(1, len(ground)):
            if abs(ground[step] - ground[step - 1]) > 1e-9:
                risers.append(0.5 * (x[step - 1] + x[step]))
                tops.append(ground[step])
        return cls(tuple(risers), tuple(tops))

    def add_to(self, spec: mujoco.MjSpec, friction: float) -> None:
        """Add the treads to ``spec``'s world body as box geoms named ``stair:<i>``."""
        ends = [*self.risers[1:], self.risers[-1] + self.landing]
        for i, (start, end, top) in enumerate(zip(self.risers, ends, self.heights, strict=True)):
            spec.worldbody.add_geom(
                name=f"{STAIR}:{i}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.5 * (end - start), 0.5 * self.width, 0.5 * top],
                pos=[0.5 * (start + end), 0.0, 0.5 * top],
                rgba=[0.55, 0.55, 0.6, 1.0],
                contype=1,
                conaffinity=1,
                condim=3,
                friction=[friction, 0.005, 0.0001],
            )


_CLOSURES = (mujoco.mjtEq.mjEQ_WELD, mujoco.mjtEq.mjEQ_CONNECT)


def _closure_names(model: mujoco.MjModel, *kinds: mujoco.mjtEq) -> list[str]:
    """Names of the loop-closure equalities (welds and connects, or those of ``kinds``), in
    model order."""
    kinds = kinds or _CLOSURES
    return [
        model.equality(i).name or f"closure{i}"
        for i in range(model.neq)
        if mujoco.mjtEq(int(model.eq_type[i])) in kinds
    ]


def build_model(robot: Robot, sim: SimCfg, stairs: Stairs | None = None) -> mujoco.MjModel:
    """The robot's MJCF plus a floor, ``stairs`` if given, a light and the :class:`Sensors`,
    with the physics settings of ``sim``.

    The loop closures (welds and connects) get the stiffness of ``sim`` (their points come from
    the robot file, the same closures as Pinocchio's). Actuator control ranges are lifted (the
    joint ranges still apply) so that a feed-forward torque can be sent as a target offset; the
    force range stays the motors' torque limits.
    """
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    spec.option.timestep = sim.timestep
    spec.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{sim.integrator.upper()}")
    spec.option.jacobian = getattr(mujoco.mjtJacobian, f"mjJAC_{sim.jacobian.upper()}")
    spec.worldbody.add_geom(
        name=FLOOR,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        material="grid" if any(m.name == "grid" for m in spec.materials) else "",
        contype=1,
        conaffinity=1,
        condim=3,
        friction=[sim.floor_friction, 0.005, 0.0001],
    )
    if stairs is not None:
        stairs.add_to(spec, sim.floor_friction)
    spec.worldbody.add_light(
        pos=[0, 0, 3],
        dir=[0, 0, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.7, 0.7, 0.7],
    )
    for act in spec.actuators:
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    if sim.serial_impedance == "motor" and robot.variant == "simplified":
        serial_motor_gains(spec, robot)
    for eq in spec.equalities:
        if eq.type not in _CLOSURES:
            continue
        eq.solref = list(sim.closure_solref)
        eq.solimp = [*sim.closure_solimp, 0.5, 2.0]
    _add_sensors(spec, spec.compile(), robot)
    return spec.compile()


def serial_motor_gains(spec: mujoco.MjSpec, robot: Robot) -> None:
    """Give the serial actuators of ``spec`` (the simplified ``robot``'s) the PD gains of the
    motor that drives each joint (its own, or its linkage's first motor), as they are on the
    motor: stiffness ``kp``, and damping the motor's in all (its ``kd`` or its back-EMF); the
    serial actuator keeps its back-EMF, the servo's velocity gain being what it leaves of
    that damping (:class:`~parawalk.robots.mjcf_writer.Actuator`)."""
    cfg = robot.cfg
    complete = load(robot.name, "complete").mj_model
    for act in spec.actuators:
        leg, joint = act.name.split("_", 1)
        motor = joint if joint in cfg.motors else cfg.linkage_of(joint).motors[0]
        m = complete.actuator(f"{leg}_{motor}")
        kp, kd = m.gainprm[0], complete.actuator_damping[m.id] - m.biasprm[2]
        act.gainprm[0], act.biasprm[1] = kp, -kp
        act.biasprm[2] = -max(kd - act.damping[0], 0.0)


def _add_sensors(spec: mujoco.MjSpec, model: mujoco.MjModel, robot: Robot) -> None:
    """Add the :class:`Sensors` to ``spec``; ``model`` (its compilation) gives the weld points
    as MuJoCo resolved them."""
    site, body = mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_BODY
    kinds = [mujoco.mjtEq(int(t)) for t in model.eq_type]
    connects = [i for i, k in enumerate(kinds) if k == mujoco.mjtEq.mjEQ_CONNECT]
    for i, name in zip(connects, _closure_names(model, mujoco.mjtEq.mjEQ_CONNECT), strict=True):
        # a connect between two sites: the second site in the first's frame
        spec.add_sensor(
            name=f"closure_gap:{name}",
            type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
            objtype=site,
            objname=model.site(model.eq_obj2id[i]).name,
            reftype=site,
            refname=model.site(model.eq_obj1id[i]).name,
        )
    welds = [i for i, k in enumerate(kinds) if k == mujoco.mjtEq.mjEQ_WELD]
    for i, name in zip(welds, _closure_names(model, mujoco.mjtEq.mjEQ_WELD), strict=True):
        # eq_data: the anchor on body2, then body2's pose relative to body1 (MuJoCo's weld)
        data = model.eq_data[i]
        first = spec.body(model.body(model.eq_obj1id[i]).name)
        second = spec.body(model.body(model.eq_obj2id[i]).name)
        first.add_site(name=f"closure_a:{name}", pos=data[3:6], quat=data[6:10], group=5)
        second.add_site(name=f"closure_b:{name}", pos=data[0:3], group=5)
        for kind, sensor in (
            ("gap", mujoco.mjtSensor.mjSENS_FRAMEPOS),
            ("rot", mujoco.mjtSensor.mjSENS_FRAMEQUAT),
        ):
            spec.add_sensor(
                name=f"closure_{kind}:{name}",
                type=sensor,
                objtype=site,
                objname=f"closure_b:{name}",
                reftype=site,
                refname=f"closure_a:{name}",
            )
    for frame in robot.feet_frames:
        spec.add_sensor(
            name=f"foot_pos:{frame}",
            type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
            objtype=site,
            objname=frame,
        )
        foot = model.body(model.site_bodyid[model.site(frame).id]).name
        sensor = spec.add_sensor(
            name=f"foot_force:{foot}",
            type=mujoco.mjtSensor.mjSENS_CONTACT,
            objtype=body,
            objname="world",
            reftype=body,
            refname=foot,
        )
        sensor.intprm[0], sensor.intprm[1], sensor.intprm[2] = _CONTACT_FORCE, _CONTACT_NETFORCE, 1
    spec.add_sensor(
        name="com",
        type=mujoco.mjtSensor.mjSENS_SUBTREECOM,
        objtype=body,
        objname=robot.cfg.base_body,
    )
    for axis, sensor in zip("xyz", _AXES, strict=True):
        spec.add_sensor(
            name=f"base_axis:{axis}",
            type=sensor,
            objtype=mujoco.mjtObj.mjOBJ_XBODY,
            objname=robot.cfg.base_body,
        )
    for i in range(model.nu):
        name = model.actuator(i).name
        spec.add_sensor(
            name=f"actuator_force:{name}",
            type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
            objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
            objname=name,
        )
        spec.add_sensor(
            name=f"actuator_vel:{name}",
            type=mujoco.mjtSensor.mjSENS_ACTUATORVEL,
            objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
            objname=name,
        )
