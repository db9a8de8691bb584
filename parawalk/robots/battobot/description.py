"""BattoBot, the reference serial-parallel biped: the one parametric description of the robot.

Every number below was measured on the reference model, ``robots/battobot_6d`` of
Gepetto/example-parallel-robots (its URDF and ``robot.yaml``), by
``tests/data/battobot_reference/measure_urdf.py``, which writes what it measured beside itself
(``geometry.json``, and the reduction-ratio curves the tests compare this model with).

Each leg has 6 motors. Hip yaw (z), hip roll (x) and hip pitch (y) are serial motors. The knee (y)
is driven by a motor coaxial with the hip pitch through a spatial R-S-U-R four-bar: a 0.050 m
crank, a 0.1873 m rod with a spherical joint at the crank end and a universal joint on a 0.0721 m
lever of the shin. The 2-DoF ankle (pitch y, roll x) is driven by two motors on the shin, 0.199 m
and 0.118 m above the ankle-pitch axis, through two R-U-S rods (0.030 m cranks; rods 0.245 m and
0.165 m) ending on spherical joints on the foot, 0.036 m to either side of the ankle centre. Every
rod is split at the reference's lock point into two halves, one hanging from each side of the tree;
a 6D weld closes the loop there (6 closures, 36 full-rank rows).

Frames and conventions: x forward, y left, z up. All hinge axes point the same way on both legs
(+x, +y or +z): positive hip pitch swings the leg backward, positive knee flexes it, positive
ankle pitch lifts the toes. Every serial joint is zero with the leg straight and the foot flat; the
knee angle is the geometric flexion (0 = straight leg). The reference URDF's knee zero is already
flexed: for its left leg, flexion = 0.7834 - q_knee_left, and for its right leg
flexion = 0.7834 + q_knee_right (see ``docs/robot.md`` for every joint's mapping). The linkage
motors are zero where the reference URDF's are (the crank as the CAD drew it).

The knee four-bar is a full-turn crank stopped by two dead centres, at flexions 0.307 and 2.102
rad: the leg can never straighten past 17.6 degrees. Its ratio dq_motor/dq_knee is 1.36 at the
nominal flexion 1.272 rad (the robot walks crouched), at its smallest (1.34) near 1.45, and grows
toward both dead centres (2.45 at 0.47, 2.0 at 2.03).

Inertias: every body's mass, centre of mass and full inertia tensor are the reference's, except
the rod halves and the universal-joint crosses (0.21 kg per leg in all), which keep the reference's
masses but are modelled as thin rods along the closed rod's axis (the URDF gives their inertia in
the unclosed pose of its CAD), each universal joint's 5 g cross taken from its rod half.

Actuator classes (peak torque, no-load speed), sized for the crouched walk of this robot:

- hip yaw, hip roll: 48 Nm, 23 rad/s (small loads in walking);
- hip pitch and knee motor: 88 Nm, 20 rad/s. The crouched posture loads the knee: standing in
  double support at the nominal pose takes 15.6 Nm at the knee, 11.5 Nm of knee motor through the
  1.36 ratio, about twice that on one leg, and the complete 0.5 m/s walking OCP asks up to 47 Nm of
  the knee motor; an 88 Nm class keeps the walk within limits with margin for the dynamics;
- ankle motors: 36 Nm, 25 rad/s (two per ankle, each through a 1.2 to 1.6 rod reduction).

The PD gains of the position actuators (kp, kd) are the simulator's defaults; environments may
override them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from parawalk.robots.mjcf_writer import Actuator, Body, Geom, Inertial, Joint, Site, Weld

ROBOT_NAME = "battobot"

Vec3 = tuple[float, float, float]
RGBA = tuple[float, float, float, float]
Tensor = tuple[Vec3, Vec3, Vec3]

# Colours of the visual geoms.
_BODY = (0.75, 0.75, 0.78, 1.0)
_LINK = (0.85, 0.45, 0.15, 1.0)
_MOTOR = (0.2, 0.2, 0.22, 1.0)
_FOOT = (0.3, 0.35, 0.4, 1.0)


@dataclass(frozen=True)
class MassProperties:
    """Mass (kg), centre of mass (m) and inertia about it (kg m^2), in the body frame with the
    leg straight (frames aligned with the pelvis), for the left leg."""

    mass: float
    com: Vec3
    inertia: Tensor

    def inertial(self, sy: float) -> Inertial:
        """The body's inertial, mirrored through the sagittal plane for the right leg."""
        S = np.diag([1.0, sy, 1.0])
        com = tuple(float(c) for c in S @ np.asarray(self.com))
        full = S @ np.asarray(self.inertia) @ S
        return Inertial.full(self.mass, com, full)


@dataclass(frozen=True)
class Rod:
    """A rod of the linkages: its length between the two joint centres, the share of it on the
    motor side of the lock, and the masses of its two halves (motor side, driven side)."""

    length: float
    motor_side: float
    masses: tuple[float, float]


@dataclass(frozen=True)
class LegGeometry:
    """Positions (m, left leg, leg straight: frames aligned with the pelvis) and masses (kg).

    Each serial joint centre is given from the previous one; linkage points are given in the
    body that carries them, from that body's joint centre.
    """

    pelvis_to_hip_yaw: Vec3 = (0.0, 0.125, -0.05125)
    hip_yaw_to_roll: Vec3 = (-0.048, 0.0, -0.1385)
    hip_roll_to_pitch: Vec3 = (0.0775, 0.010, 0.0)
    hip_pitch_to_knee: Vec3 = (0.0, 0.0065, -0.170)
    knee_to_ankle_pitch: Vec3 = (0.0, 0.0, -0.250)
    ankle_pitch_to_roll: Vec3 = (0.0165, -0.0165, -0.020)
    #: the sole frame (the contact frame of the OCP) from the ankle-roll centre
    roll_to_sole: Vec3 = (-0.015, 0.0, -0.023)
    #: contact box of the foot: size and centre from the sole frame (the foot mesh's bounds)
    foot_size: Vec3 = (0.140, 0.096, 0.020)
    foot_centre: Vec3 = (-0.0061, 0.0, 0.010)

    # Knee four-bar: motor axis on the thigh (coaxial with the hip pitch), the crank end (spherical
    # joint) from the motor axis at motor zero, the lever end (universal joint) from the knee axis.
    knee_motor: Vec3 = (0.0, -0.051, 0.0)
    knee_crank_end: Vec3 = (0.042409, 0.038, 0.026485)
    knee_lever_end: Vec3 = (0.039998, -0.030, 0.060)
    knee_rod: Rod = Rod(0.187285, 0.4160, (0.042984, 0.056571))

    # Ankle rods a (long, outer) and b (short, inner): motor axes on the shin from the knee axis,
    # crank ends (universal joints) from the motor axes at motor zero, foot ends (spherical
    # joints) from the ankle-roll centre.
    ankle_motors: tuple[Vec3, Vec3] = ((0.0, 0.001, -0.051), (0.0, -0.034, -0.131946))
    ankle_crank_ends: tuple[Vec3, Vec3] = (
        (-0.029551, 0.024, 0.00517),
        (-0.027027, -0.024, -0.013021),
    )
    ankle_foot_ends: tuple[Vec3, Vec3] = ((-0.083643, 0.036, -0.010), (-0.083643, -0.036, -0.010))
    ankle_rods: tuple[Rod, Rod] = (
        Rod(0.24499, 0.5, (0.025932, 0.025932)),
        Rod(0.16499, 0.5, (0.01745, 0.01745)),
    )
    cross_mass: float = 0.005

    pelvis: MassProperties = MassProperties(
        8.162824,
        (-6e-06, 0.000161, 0.083143),
        (
            (0.10446963, 1e-07, 2.72e-06),
            (1e-07, 0.0507058, 0.0001622),
            (2.72e-06, 0.0001622, 0.06394393),
        ),
    )
    hip_yaw: MassProperties = MassProperties(
        2.640798,
        (-0.091206, 6e-05, -0.131236),
        (
            (0.00463022, -7.98e-06, -0.00127198),
            (-7.98e-06, 0.00571727, -2.974e-05),
            (-0.00127198, -2.974e-05, 0.00364993),
        ),
    )
    hip_roll: MassProperties = MassProperties(
        2.251209,
        (0.074705, 0.053389, 4.1e-05),
        (
            (0.00286994, -0.00033416, 5e-07),
            (-0.00033416, 0.00238824, 5.3e-06),
            (5e-07, 5.3e-06, 0.00319869),
        ),
    )
    thigh: MassProperties = MassProperties(
        1.65953,
        (-0.000473, -0.060279, -0.015623),
        (
            (0.00429054, 3.04e-05, -3.997e-05),
            (3.04e-05, 0.00400607, 0.00103469),
            (-3.997e-05, 0.00103469, 0.00115859),
        ),
    )
    shin: MassProperties = MassProperties(
        1.45034,
        (0.002787, -0.016265, -0.089602),
        (
            (0.00738657, -9.05e-06, -0.00054652),
            (-9.05e-06, 0.0075066, -7.784e-05),
            (-0.00054652, -7.784e-05, 0.00055592),
        ),
    )
    ankle: MassProperties = MassProperties(
        0.070022,
        (-0.001604, -0.018104, -0.01),
        (
            (1.559e-05, 1.8e-07, -1.12e-06),
            (1.8e-07, 1.559e-05, 1.12e-06),
            (-1.12e-06, 1.12e-06, 1.151e-05),
        ),
    )
    foot: MassProperties = MassProperties(
        0.30331,
        (-0.035241, 0.0, -0.011915),
        ((0.00018808, 0.0, -1.181e-05), (0.0, 0.00039207, 0.0), (-1.181e-05, 0.0, 0.0005294)),
    )
    knee_crank: MassProperties = MassProperties(
        0.135043,
        (0.016977, 0.010903, 0.010351),
        (
            (0.00016635, -2.993e-05, -3.721e-05),
            (-2.993e-05, 0.00032076, -1.847e-05),
            (-3.721e-05, -1.847e-05, 0.00020443),
        ),
    )
    ankle_cranks: tuple[MassProperties, MassProperties] = (
        MassProperties(
            0.030021,
            (-0.008851, 0.008493, 0.001541),
            (
                (2.59e-06, 1.59e-06, 8.5e-07),
                (1.59e-06, 7.43e-06, -2.8e-07),
                (8.5e-07, -2.8e-07, 7.28e-06),
            ),
        ),
        MassProperties(
            0.030021,
            (-0.008097, -0.008493, -0.003893),
            (
                (3.39e-06, -1.46e-06, -1.95e-06),
                (-1.46e-06, 7.43e-06, -7e-07),
                (-1.95e-06, -7e-07, 6.49e-06),
            ),
        ),
    )


@dataclass(frozen=True)
class ActuatorClass:
    """Peak torque (Nm) and no-load speed (rad/s) of a motor class."""

    torque: float
    speed: float


HIP_SMALL = ActuatorClass(48.0, 23.0)
HIP_PITCH_KNEE = ActuatorClass(88.0, 20.0)
ANKLE = ActuatorClass(36.0, 25.0)

MOTOR_ARMATURE = 1e-3
PASSIVE_ARMATURE = 1e-5
PD_GAINS = {"hip": (150.0, 4.0), "knee": (150.0, 4.0), "ankle": (60.0, 2.0)}

#: Nominal serial configuration (rad): the reference's initial pose of its 0.575 m walk, left leg
#: (0, 0.0003, -0.2391, -0.489, -0.2617, -0.0003) in its URDF's values. Its hip pitch and knee are
#: kept; hip and ankle roll are zero and the ankle pitch keeps the foot flat (the reference's
#: values leave the sole 4e-5 rad pitched and 3e-4 rad rolled).
NOMINAL_SERIAL = {
    "hip_yaw": 0.0,
    "hip_roll": 0.0,
    "hip_pitch": -0.684929,
    "knee": 1.272419,
    "ankle_pitch": -0.587490,
    "ankle_roll": 0.0,
}

#: Serial joint ranges (rad). Hip roll, the backward swing of the hip pitch and the knee's
#: extension are the reference URDF's own limits; it gives none for the hip yaw and the ankle, and
#: its hip-pitch forward limit (-0.795) and knee flexion limit (1.132) exclude the reference's own
#: walk and nominal pose (flexion 1.272), so those sides are widened. The ankle ranges lie inside
#: what the rods reach. The knee range knows nothing of the four-bar's dead centres (0.307 and
#: 2.102): the simplified model may go past them.
SERIAL_RANGES = {
    "hip_yaw": (-0.6, 0.6),
    "hip_roll": (-0.5236, 0.5236),
    "hip_pitch": (-1.6, 1.4742),
    "knee": (-0.3510, 2.3),
    "ankle_pitch": (-1.3, 0.35),
    "ankle_roll": (-0.4, 0.4),
}

#: Ranges of the linkage motors (rad). The knee motor's covers the four-bar's whole range between
#: its dead centres (-1.40 to 1.97). The URDF limits the ankle motors to [-110, 30] degrees (in its
#: own axes), which the reference's own nominal pose already leaves (motor a at 43.7 degrees): both
#: sides get the URDF's 110 degrees, which covers the ankle's serial ranges below.
MOTOR_RANGES = {
    "knee_motor": (-1.6, 2.2),
    "ankle_motor_a": (-1.9199, 1.9199),
    "ankle_motor_b": (-1.9199, 1.9199),
}

#: knee flexions (rad) of the four-bar's dead centres: the leg cannot straighten or fold further
KNEE_DEAD_CENTRES = (0.307, 2.102)

SERIAL_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
MOTORS = ("hip_yaw", "hip_roll", "hip_pitch", "knee_motor", "ankle_motor_a", "ankle_motor_b")


def _mirror(p: Vec3, sy: float) -> Vec3:
    return (p[0], sy * p[1], p[2])


def _add(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _box(name: str, size: Vec3, pos: Vec3 = (0.0, 0.0, 0.0), rgba: RGBA = _BODY) -> Geom:
    return Geom(name, "box", tuple(0.5 * s for s in size), pos=pos, rgba=rgba)


def _capsule(name: str, p0: Vec3, p1: Vec3, radius: float, rgba: RGBA = _BODY) -> Geom:
    return Geom(name, "capsule", (radius,), fromto=(*p0, *p1), rgba=rgba)


def _rod_half(name: str, length: float, mass: float, downward: bool, joint: Joint | None) -> Body:
    """A rod half whose frame sits at its joint; the rod runs along -z (upper) or +z (lower)."""
    s = -1.0 if downward else 1.0
    com = (0.0, 0.0, s * 0.5 * length)
    return Body(
        name,
        (0.0, 0.0, 0.0),
        Inertial.rod(mass, length, 0.006, com),
        joint=joint,
        geoms=[_capsule(f"{name}_geom", (0, 0, 0), (0, 0, s * length), 0.006, _LINK)],
    )


def _universal(prefix: str, pos: Vec3, mass: float, rod: Body) -> Body:
    """Universal joint: a small cross on a hinge about y, then the rod on a hinge about x."""
    rod.joint = Joint(f"{prefix}_u2", "hinge", "passive", axis=(1, 0, 0), armature=PASSIVE_ARMATURE)
    return Body(
        f"{prefix}_cross",
        pos,
        Inertial.box(mass, (0.015, 0.015, 0.015)),
        joint=Joint(f"{prefix}_u1", "hinge", "passive", axis=(0, 1, 0), armature=PASSIVE_ARMATURE),
        children=[rod],
    )


def _ball(name: str) -> Joint:
    return Joint(name, "ball", "passive", armature=PASSIVE_ARMATURE)


def _motor_joint(name: str, kind: str) -> Joint:
    return Joint(
        name, "hinge", "motor", axis=(0, 1, 0), range=MOTOR_RANGES[kind], armature=MOTOR_ARMATURE
    )


def _crank(
    name: str, pos: Vec3, end: Vec3, mass: MassProperties, sy: float, joint: Joint, child: Body
) -> Body:
    """A motor's crank: the motor housing and an arm to the rod's joint at ``end``."""
    return Body(
        name,
        pos,
        mass.inertial(sy),
        joint=joint,
        geoms=[
            _capsule(f"{name}_geom", (0, 0, 0), end, 0.008, _LINK),
            Geom(
                f"{name}_motor_geom",
                "cylinder",
                (0.022,),
                fromto=(0, -0.015, 0, 0, 0.015, 0),
                rgba=_MOTOR,
            ),
        ],
        children=[child],
    )


def build_leg(side: str, g: LegGeometry) -> tuple[Body, list[Weld], list[Actuator]]:
    """The tree of one leg (from hip yaw down), its three closures and its six motors."""
    sy = 1.0 if side == "left" else -1.0
    p = f"{side}_"

    def serial(name: str, axis: Vec3) -> Joint:
        return Joint(
            p + name,
            "hinge",
            "serial",
            axis=axis,
            range=SERIAL_RANGES[name],
            armature=MOTOR_ARMATURE if name.startswith("hip") else 0.0,
        )

    # --- foot, and the ankle rods: the driven halves on spherical joints on the foot, the motor
    # halves on universal joints at the crank ends, the motors on the shin ---
    ankle_welds, ankle_motors, ankle_cranks, foot_children = [], [], [], []
    for k, letter in enumerate("ab"):
        rod = g.ankle_rods[k]
        upper_len, lower_len = rod.motor_side * rod.length, (1 - rod.motor_side) * rod.length
        lower = _rod_half(
            f"{p}ankle_rod_{letter}_lower",
            lower_len,
            rod.masses[1],
            downward=False,
            joint=_ball(f"{p}ankle_rod_{letter}_ball"),
        )
        lower.pos = _mirror(g.ankle_foot_ends[k], sy)
        foot_children.append(lower)
        upper = _rod_half(
            f"{p}ankle_rod_{letter}_upper",
            upper_len,
            rod.masses[0] - g.cross_mass,
            downward=True,
            joint=None,
        )
        end = _mirror(g.ankle_crank_ends[k], sy)
        cross = _universal(f"{p}ankle_rod_{letter}", end, g.cross_mass, upper)
        ankle_cranks.append(
            _crank(
                f"{p}ankle_crank_{letter}",
                _mirror(g.ankle_motors[k], sy),
                end,
                g.ankle_cranks[k],
                sy,
                _motor_joint(f"{p}ankle_motor_{letter}", f"ankle_motor_{letter}"),
                cross,
            )
        )
        ankle_welds.append(
            Weld(
                f"{p}ankle_rod_{letter}_lock",
                upper.name,
                lower.name,
                point1=(0.0, 0.0, -upper_len),
                point2=(0.0, 0.0, lower_len),
            )
        )
        ankle_motors.append(
            Actuator(
                f"{p}ankle_motor_{letter}",
                f"{p}ankle_motor_{letter}",
                ANKLE.torque,
                ANKLE.speed,
                *PD_GAINS["ankle"],
            )
        )

    sole = g.roll_to_sole
    foot_box = _add(sole, g.foot_centre)
    foot = Body(
        f"{p}foot",
        _mirror(g.ankle_pitch_to_roll, sy),
        g.foot.inertial(sy),
        joint=serial("ankle_roll", (1, 0, 0)),
        geoms=[
            Geom(
                f"{p}foot_geom",
                "box",
                tuple(0.5 * s for s in g.foot_size),
                pos=foot_box,
                rgba=_FOOT,
                collide=True,
            )
        ],
        sites=[Site(f"{p}sole", sole)],
        children=foot_children,
    )
    ankle = Body(
        f"{p}ankle",
        _mirror(g.knee_to_ankle_pitch, sy),
        g.ankle.inertial(sy),
        joint=serial("ankle_pitch", (0, 1, 0)),
        children=[foot],
    )

    # --- knee four-bar: the driven half on a universal joint on the shin lever, the motor half on
    # a spherical joint at the crank end, the motor on the thigh ---
    kr = g.knee_rod
    k_upper_len, k_lower_len = kr.motor_side * kr.length, (1 - kr.motor_side) * kr.length
    k_lower = _rod_half(
        f"{p}knee_rod_lower", k_lower_len, kr.masses[1] - g.cross_mass, downward=False, joint=None
    )
    lever = _mirror(g.knee_lever_end, sy)
    k_cross = _universal(f"{p}knee_rod", lever, g.cross_mass, k_lower)
    shin = Body(
        f"{p}shin",
        _mirror(g.hip_pitch_to_knee, sy),
        g.shin.inertial(sy),
        joint=serial("knee", (0, 1, 0)),
        geoms=[
            _capsule(f"{p}shin_geom", (0, 0, 0), _mirror(g.knee_to_ankle_pitch, sy), 0.03),
            _capsule(f"{p}knee_lever_geom", (0, lever[1], 0), lever, 0.008, _LINK),
        ],
        children=[ankle, k_cross, *ankle_cranks],
    )
    k_upper = _rod_half(
        f"{p}knee_rod_upper",
        k_upper_len,
        kr.masses[0],
        downward=True,
        joint=_ball(f"{p}knee_rod_ball"),
    )
    crank_end = _mirror(g.knee_crank_end, sy)
    k_upper.pos = crank_end
    knee_crank = _crank(
        f"{p}knee_crank",
        _mirror(g.knee_motor, sy),
        crank_end,
        g.knee_crank,
        sy,
        _motor_joint(f"{p}knee_motor", "knee_motor"),
        k_upper,
    )
    thigh = Body(
        f"{p}thigh",
        _mirror(g.hip_roll_to_pitch, sy),
        g.thigh.inertial(sy),
        joint=serial("hip_pitch", (0, 1, 0)),
        geoms=[_capsule(f"{p}thigh_geom", (0, 0, 0), _mirror(g.hip_pitch_to_knee, sy), 0.035)],
        children=[shin, knee_crank],
    )
    hip_roll = Body(
        f"{p}hip_roll_link",
        _mirror(g.hip_yaw_to_roll, sy),
        g.hip_roll.inertial(sy),
        joint=serial("hip_roll", (1, 0, 0)),
        geoms=[_box(f"{p}hip_roll_geom", (0.09, 0.08, 0.07), (0.04, 0.0, 0.0), _MOTOR)],
        children=[thigh],
    )
    hip_yaw = Body(
        f"{p}hip_yaw_link",
        _mirror(g.pelvis_to_hip_yaw, sy),
        g.hip_yaw.inertial(sy),
        joint=serial("hip_yaw", (0, 0, 1)),
        geoms=[_box(f"{p}hip_yaw_geom", (0.08, 0.07, 0.05), (0, 0, -0.025), _MOTOR)],
        children=[hip_roll],
    )
    welds = [
        Weld(
            f"{p}knee_rod_lock",
            k_upper.name,
            k_lower.name,
            point1=(0.0, 0.0, -k_upper_len),
            point2=(0.0, 0.0, k_lower_len),
        ),
        *ankle_welds,
    ]
    motors = [
        Actuator(p + "hip_yaw", p + "hip_yaw", HIP_SMALL.torque, HIP_SMALL.speed, *PD_GAINS["hip"]),
        Actuator(
            p + "hip_roll", p + "hip_roll", HIP_SMALL.torque, HIP_SMALL.speed, *PD_GAINS["hip"]
        ),
        Actuator(
            p + "hip_pitch",
            p + "hip_pitch",
            HIP_PITCH_KNEE.torque,
            HIP_PITCH_KNEE.speed,
            *PD_GAINS["hip"],
        ),
        Actuator(
            p + "knee_motor",
            p + "knee_motor",
            HIP_PITCH_KNEE.torque,
            HIP_PITCH_KNEE.speed,
            *PD_GAINS["knee"],
        ),
        *ankle_motors,
    ]
    return hip_yaw, welds, motors


def build_robot(g: LegGeometry | None = None) -> tuple[Body, list[Weld], list[Actuator]]:
    """The whole biped: pelvis with a free joint, two legs, six closures, twelve motors."""
    g = g or LegGeometry()
    legs = [build_leg(side, g) for side in ("left", "right")]
    pelvis = Body(
        "pelvis",
        (0.0, 0.0, 0.0),
        g.pelvis.inertial(1.0),
        joint=Joint("root_joint", "free", "base"),
        geoms=[_box("pelvis_geom", (0.16, 0.30, 0.16), (0.0, 0.0, 0.08))],
        children=[leg[0] for leg in legs],
    )
    welds = [w for leg in legs for w in leg[1]]
    motors = [a for leg in legs for a in leg[2]]
    return pelvis, welds, motors


def linkage_rods(g: LegGeometry | None = None) -> list[tuple[str, str, str, float]]:
    """Each rod of both legs: (motor joint, joint at the crank end, joint at the driven end, rod
    length). A rod closes when its two end joints lie one rod length apart."""
    g = g or LegGeometry()
    out = []
    for side in ("left", "right"):
        p = f"{side}_"
        out.append((p + "knee_motor", p + "knee_rod_ball", p + "knee_rod_u1", g.knee_rod.length))
        for k, letter in enumerate("ab"):
            out.append(
                (
                    f"{p}ankle_motor_{letter}",
                    f"{p}ankle_rod_{letter}_u1",
                    f"{p}ankle_rod_{letter}_ball",
                    g.ankle_rods[k].length,
                )
            )
    return out
