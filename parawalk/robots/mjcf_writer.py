"""A small kinematic-tree description and its MJCF writer.

A robot is described once as a tree of :class:`Body` objects (with explicit inertials, joints,
geoms and sites) plus a list of loop closures: :class:`Weld` (6D, the two halves of a rod locked
together) or :class:`Connect` (3D, a point of one body on a point of another: a spherical joint
closed by a constraint). :func:`write_mjcf` turns that description into MJCF, the one file format
that both MuJoCo and Pinocchio's MJCF parser read.

Freezing joints (``frozen``) bakes their value into the body placement and drops the joint: this
is how the simplified (serial) variant is made from the complete one, with the loop joints held at
the closed nominal configuration.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

import numpy as np

Vec3 = tuple[float, float, float]


@dataclass
class Inertial:
    """Mass, centre of mass (body frame) and inertia about the centre of mass: ``diaginertia``
    (principal axes aligned with the body frame) or, when given, the full tensor ``fullinertia``
    (body frame, as MJCF orders it: ixx iyy izz ixy ixz iyz)."""

    mass: float
    com: Vec3
    diaginertia: Vec3
    fullinertia: tuple[float, float, float, float, float, float] | None = None

    @staticmethod
    def full(mass: float, com: Vec3, inertia: np.ndarray) -> Inertial:
        """Inertial from a full 3x3 tensor about the centre of mass (body frame)."""
        t = np.asarray(inertia, dtype=float)
        six = (t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2])
        return Inertial(mass, com, (t[0, 0], t[1, 1], t[2, 2]), tuple(float(x) for x in six))

    @staticmethod
    def box(mass: float, size: Vec3, com: Vec3 = (0.0, 0.0, 0.0)) -> Inertial:
        """Inertial of a solid box of full edge lengths ``size`` centred at ``com``."""
        a, b, c = size
        k = mass / 12.0
        return Inertial(mass, com, (k * (b * b + c * c), k * (a * a + c * c), k * (a * a + b * b)))

    @staticmethod
    def rod(mass: float, length: float, radius: float, com: Vec3, axis: str = "z") -> Inertial:
        """Inertial of a solid cylinder along a body axis."""
        axial = 0.5 * mass * radius**2
        transverse = mass * (3 * radius**2 + length**2) / 12.0
        inertia = {"x": (axial, transverse, transverse), "y": (transverse, axial, transverse)}
        return Inertial(mass, com, inertia.get(axis, (transverse, transverse, axial)))


@dataclass
class Joint:
    """A joint at the origin of its body: ``hinge`` (about ``axis``), ``ball`` or ``free``.

    ``role`` tags the joint for the loader: ``"serial"``, ``"motor"``, ``"passive"`` or ``"base"``.
    """

    name: str
    kind: str
    role: str
    axis: Vec3 = (0.0, 0.0, 1.0)
    range: tuple[float, float] | None = None
    armature: float = 0.0
    damping: float = 0.0


@dataclass
class Geom:
    """A geom; ``collide`` geoms touch the ground, the others are visual only."""

    name: str
    kind: str
    size: tuple[float, ...]
    pos: Vec3 = (0.0, 0.0, 0.0)
    fromto: tuple[float, ...] | None = None
    rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.65, 1.0)
    collide: bool = False


@dataclass
class Site:
    """A named point frame (feet soles, closure points)."""

    name: str
    pos: Vec3 = (0.0, 0.0, 0.0)


@dataclass
class Body:
    """A rigid body: placement in its parent at zero joint values, inertial, joint and children."""

    name: str
    pos: Vec3
    inertial: Inertial
    joint: Joint | None = None
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    geoms: list[Geom] = field(default_factory=list)
    sites: list[Site] = field(default_factory=list)
    children: list[Body] = field(default_factory=list)

    def walk(self) -> Iterator[Body]:
        """Yield this body and its descendants depth-first (MuJoCo's and Pinocchio's order)."""
        yield self
        for child in self.children:
            yield from child.walk()


@dataclass
class Weld:
    """A 6D loop closure between two rod halves.

    The weld point (the lock) is ``point1`` in ``body1``'s frame and ``point2`` in ``body2``'s
    frame; when closed, both frames have the same orientation. It is written as MuJoCo 4.0 reads
    it: ``relpose`` position = the lock in body1, ``anchor`` = the lock in body2. (Pinocchio's MJCF
    parser reads ``relpose`` as the pose of body2 in body1 instead, so the loader builds the
    Pinocchio closures from the compiled MuJoCo weld data.)
    """

    name: str
    body1: str
    body2: str
    point1: Vec3
    point2: Vec3


@dataclass
class Connect:
    """A 3D loop closure: ``point1`` of ``body1`` held on ``point2`` of ``body2`` (body frames),
    rotation free, as a spherical joint at the end of a rod.

    It is written as MuJoCo's ``<connect>`` between two sites placed at the two points
    (``closure:<name>:1`` and ``closure:<name>:2``): with site semantics MuJoCo keeps both points
    as given, where a body-semantic connect would compute the second one from the unclosed
    reference configuration.
    """

    name: str
    body1: str
    body2: str
    point1: Vec3
    point2: Vec3

    def site_names(self) -> tuple[str, str]:
        """The two sites the connect joins."""
        return f"closure:{self.name}:1", f"closure:{self.name}:2"


#: a loop closure of the description
Closure = Weld | Connect


@dataclass
class Actuator:
    """A motor: a position servo (PD gains ``kp``, ``kd``) on a DC motor of peak torque
    ``torque_limit`` and no-load speed ``velocity_limit``.

    The motor follows the DC motor's linear law, ``tau = tau_peak (u - omega / omega_0)`` with
    the drive's command ``|u| <= 1``: its torque-speed envelope is
    ``|tau + b omega| <= tau_peak`` with the back-EMF damping ``b = tau_peak / omega_0``
    (:attr:`back_emf`). MuJoCo integrates the back-EMF implicitly, as the actuator's
    ``damping``; the drive's command is the servo's force, clamped to ``forcerange``. The servo's
    own velocity gain is what the back-EMF leaves of ``kd`` (:attr:`servo_kd`), so that below
    saturation the motor's torque is the PD law ``kp (q* - q) + kd (v* - v)``; a motor whose
    back-EMF exceeds ``kd`` is damped by its back-EMF alone (MuJoCo reads a positive bias
    velocity term as a damping ratio, and a voltage drive does not undo its motor's back-EMF).
    """

    name: str
    joint: str
    torque_limit: float
    velocity_limit: float
    kp: float
    kd: float

    @property
    def back_emf(self) -> float:
        """The back-EMF damping ``tau_peak / omega_0`` (N m s / rad)."""
        return self.torque_limit / self.velocity_limit

    @property
    def servo_kd(self) -> float:
        """The servo's velocity gain beside the back-EMF: ``max(kd - b, 0)``."""
        return max(self.kd - self.back_emf, 0.0)


def _fmt(values: Iterable[float], digits: int = 10) -> str:
    return " ".join(f"{float(v):.{digits}g}" for v in values)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def frozen_quat(body: Body, value: np.ndarray) -> np.ndarray:
    """Body orientation with its joint frozen at ``value`` (hinge angle or ball quaternion wxyz)."""
    q = np.asarray(body.quat, dtype=float)
    if body.joint.kind == "hinge":
        axis = np.asarray(body.joint.axis, dtype=float)
        axis = axis / np.linalg.norm(axis)
        half = 0.5 * float(value)
        rot = np.concatenate([[np.cos(half)], np.sin(half) * axis])
    elif body.joint.kind == "ball":
        rot = np.asarray(value, dtype=float)
    else:
        raise ValueError(f"cannot freeze joint {body.joint.name!r} of kind {body.joint.kind!r}")
    out = _quat_mul(q, rot)
    return out / np.linalg.norm(out)


def write_mjcf(
    model_name: str,
    root: Body,
    closures: list[Closure],
    actuators: list[Actuator],
    frozen: dict[str, np.ndarray] | None = None,
    keyframe: np.ndarray | None = None,
    header_comment: str = "",
    timestep: float = 0.002,
) -> str:
    """Write the MJCF text of a robot.

    Args:
        model_name: MJCF model name.
        root: the floating base body (its joint must be ``free``).
        closures: loop closures, written as ``<equality><weld>`` or ``<connect>`` (with their two
            sites); dropped when one of their bodies is frozen.
        actuators: motors; those on frozen joints are dropped.
        frozen: joint name -> value at which the joint is frozen (removed from the tree).
        keyframe: optional MuJoCo ``qpos`` of a ``home`` keyframe.
        header_comment: comment placed at the top of the file.
        timestep: simulation time step.
    """
    frozen = frozen or {}
    mj = ET.Element("mujoco", model=model_name)
    ET.SubElement(mj, "compiler", angle="radian", autolimits="true")
    ET.SubElement(mj, "option", timestep=f"{timestep:g}", integrator="implicitfast")
    default = ET.SubElement(mj, "default")
    ET.SubElement(default, "geom", contype="0", conaffinity="0", group="1", density="0")
    collide = ET.SubElement(default, "default", **{"class": "collision"})
    ET.SubElement(
        collide,
        "geom",
        contype="1",
        conaffinity="1",
        group="0",
        friction="1.0 0.02 0.001",
        condim="6",
        priority="1",
        solref="0.005 1",
    )
    asset = ET.SubElement(mj, "asset")
    ET.SubElement(
        asset,
        "texture",
        name="grid",
        type="2d",
        builtin="checker",
        width="512",
        height="512",
        rgb1="0.25 0.3 0.35",
        rgb2="0.35 0.4 0.45",
    )
    ET.SubElement(asset, "material", name="grid", texture="grid", texrepeat="8 8")
    frozen_bodies = {b.name for b in root.walk() if b.joint is not None and b.joint.name in frozen}
    kept = [c for c in closures if c.body1 not in frozen_bodies and c.body2 not in frozen_bodies]
    closure_sites: dict[str, list[Site]] = {}
    for c in kept:
        if isinstance(c, Connect):
            ends = zip((c.body1, c.body2), c.site_names(), (c.point1, c.point2), strict=True)
            for body, name, point in ends:
                closure_sites.setdefault(body, []).append(Site(name, point))
    world = ET.SubElement(mj, "worldbody")
    _write_body(world, root, frozen, closure_sites)

    equality = ET.SubElement(mj, "equality")
    for closure in kept:
        if isinstance(closure, Connect):
            site1, site2 = closure.site_names()
            ET.SubElement(
                equality,
                "connect",
                name=closure.name,
                site1=site1,
                site2=site2,
                solref="0.004 1",
                solimp="0.99 0.999 0.0001",
            )
            continue
        ET.SubElement(
            equality,
            "weld",
            name=closure.name,
            body1=closure.body1,
            body2=closure.body2,
            anchor=_fmt(closure.point2),
            relpose=_fmt((*closure.point1, 1, 0, 0, 0)),
            solref="0.004 1",
            solimp="0.99 0.999 0.0001",
        )
    if len(equality) == 0:
        mj.remove(equality)

    act = ET.SubElement(mj, "actuator")
    for a in actuators:
        if a.joint in frozen:
            continue
        ET.SubElement(
            act,
            "general",
            name=a.name,
            joint=a.joint,
            gainprm=f"{a.kp:g}",
            biastype="affine",
            biasprm=_fmt((0.0, -a.kp, -a.servo_kd)),
            damping=f"{a.back_emf:.10g}",
            forcerange=_fmt((-a.torque_limit, a.torque_limit)),
        )
    custom = ET.SubElement(mj, "custom")
    for a in actuators:
        if a.joint not in frozen:
            ET.SubElement(
                custom, "numeric", name=f"velocity_limit:{a.name}", data=f"{a.velocity_limit:g}"
            )
    sensor = ET.SubElement(mj, "sensor")
    for body in root.walk():
        for site in body.sites:
            if site.name.endswith("_sole"):
                ET.SubElement(
                    sensor, "framepos", name=f"{site.name}_pos", objtype="site", objname=site.name
                )
    if keyframe is not None:
        kf = ET.SubElement(mj, "keyframe")
        ET.SubElement(kf, "key", name="home", qpos=_fmt(keyframe, digits=17))
    ET.indent(mj, space="  ")
    text = ET.tostring(mj, encoding="unicode")
    comment = f"<!-- {header_comment} -->\n" if header_comment else ""
    return comment + text + "\n"


def _write_body(
    parent: ET.Element,
    body: Body,
    frozen: dict[str, np.ndarray],
    closure_sites: dict[str, list[Site]],
) -> None:
    quat = np.asarray(body.quat, dtype=float)
    joint = body.joint
    if joint is not None and joint.name in frozen:
        quat = frozen_quat(body, frozen[joint.name])
        joint = None
    attrs = {"name": body.name, "pos": _fmt(body.pos)}
    if not np.allclose(quat, (1, 0, 0, 0)):
        attrs["quat"] = _fmt(quat)
    el = ET.SubElement(parent, "body", **attrs)
    ine = body.inertial
    inertia = (
        {"fullinertia": _fmt(ine.fullinertia)}
        if ine.fullinertia is not None
        else {"diaginertia": _fmt(ine.diaginertia)}
    )
    ET.SubElement(el, "inertial", pos=_fmt(ine.com), mass=f"{ine.mass:.10g}", **inertia)
    if joint is not None:
        if joint.kind == "free":
            ET.SubElement(el, "freejoint", name=joint.name)
        else:
            jattrs = {"name": joint.name, "type": joint.kind}
            if joint.kind == "hinge":
                jattrs["axis"] = _fmt(joint.axis)
            if joint.range is not None:
                jattrs["range"] = _fmt(joint.range)
            if joint.armature:
                jattrs["armature"] = f"{joint.armature:g}"
            if joint.damping:
                jattrs["damping"] = f"{joint.damping:g}"
            ET.SubElement(el, "joint", **jattrs)
    for g in body.geoms:
        gattrs = {"name": g.name, "type": g.kind, "size": _fmt(g.size), "rgba": _fmt(g.rgba)}
        if g.fromto is not None:
            gattrs["fromto"] = _fmt(g.fromto)
        else:
            gattrs["pos"] = _fmt(g.pos)
        if g.collide:
            gattrs["class"] = "collision"
        ET.SubElement(el, "geom", **gattrs)
    for s in body.sites:
        ET.SubElement(el, "site", name=s.name, pos=_fmt(s.pos), size="0.01")
    for s in closure_sites.get(body.name, []):
        ET.SubElement(el, "site", name=s.name, pos=_fmt(s.pos), size="0.004", group="4")
    for child in body.children:
        _write_body(el, child, frozen, closure_sites)
