"""BattoBot-like serial-parallel biped: the one parametric description of the robot.

Each leg has 6 motors. Hip yaw (z), hip roll (x) and hip pitch (y) are serial motors. The knee (y)
is driven by a motor on the thigh through a spatial R-S-U-R four-bar: a 0.05 m crank, a 0.182 m
rod with a spherical joint at the crank end and a universal joint on a 0.072 m lever of the shin.
The 2-DoF ankle (pitch y, roll x) is driven by two motors on the shin through two R-U-S rods
(0.245 m and 0.165 m, 0.03 m cranks) ending on spherical joints on the foot, 0.036 m to either
side of the ankle centre. Every rod is split at its middle ("lock") into two halves, one hanging
from each side of the tree; a 6D weld closes the loop there (6 closures, 36 full-rank rows).

Frames: x forward, y left, z up. All hinge axes point the same way on both legs: positive hip
pitch swings the leg backward, positive knee flexes it, positive ankle pitch lifts the toes down.
The knee geometry was chosen so that the knee reduction ratio dq_motor/dq_knee is about 1.46 at
the nominal knee flexion (0.49 rad), rises to about 2.5 near full extension and diverges at the
crank/rod dead centre just beyond it (-0.12 rad), as on the reference robot.

Actuator classes (peak torque, no-load speed), sized for a 25.7 kg biped after commercial
quasi-direct-drive actuators of Unitree G1/H1 class robots:

- hip yaw, hip roll: 48 Nm, 23 rad/s (a 48 Nm class QDD; these joints see small loads in walking);
- hip pitch and knee motor: 88 Nm, 20 rad/s (the 88 Nm class used on G1 hips and knees: walking
  at 0.5 m/s asks 40 to 85 Nm of these);
- ankle motors: 36 Nm, 25 rad/s (two per ankle, each through a 1.3 to 1.5 rod reduction, so up to
  about 100 Nm of ankle pitch torque together).

The PD gains of the position actuators (kp, kd) are the simulator's defaults; environments may
override them.
"""

from __future__ import annotations

from dataclasses import dataclass

from parawalk.robots.mjcf_writer import Actuator, Body, Geom, Inertial, Joint, Site, Weld

ROBOT_NAME = "battobot"

# Colours of the visual geoms.
_BODY = (0.75, 0.75, 0.78, 1.0)
_LINK = (0.85, 0.45, 0.15, 1.0)
_MOTOR = (0.2, 0.2, 0.22, 1.0)
_FOOT = (0.3, 0.35, 0.4, 1.0)


@dataclass(frozen=True)
class LegGeometry:
    """Lengths (m) and masses (kg) of one leg; the defaults are the reference robot's."""

    hip_lateral: float = 0.125
    pelvis_to_hip_yaw: float = 0.051
    hip_yaw_to_roll: float = 0.052
    hip_roll_to_pitch: float = 0.030
    thigh_length: float = 0.170
    shin_length: float = 0.250
    ankle_pitch_to_roll: float = 0.020
    roll_to_sole: float = 0.015
    foot_size: tuple[float, float, float] = (0.20, 0.10, 0.015)
    foot_forward: float = 0.02

    # Knee four-bar, in the thigh's sagittal plane, relative to the knee axis.
    knee_motor_pos: tuple[float, float] = (-0.02, 0.15)
    knee_crank: float = 0.05
    knee_rod: float = 0.1820
    knee_lever: tuple[float, float] = (0.0624, 0.0360)
    knee_rod_lateral: float = 0.045

    # Ankle rods: foot attachment (x, z) in the foot frame, lateral offset, rod lengths.
    ankle_attach: tuple[float, float] = (-0.04, -0.01)
    ankle_lateral: float = 0.036
    ankle_crank: float = 0.03
    ankle_rods: tuple[float, float] = (0.245, 0.165)

    pelvis_mass: float = 8.163
    hip_yaw_mass: float = 2.641
    hip_roll_mass: float = 2.251
    thigh_mass: float = 1.660
    shin_mass: float = 1.450
    ankle_mass: float = 0.070
    foot_mass: float = 0.303
    knee_crank_mass: float = 0.135
    knee_rod_half_mass: float = 0.035
    ankle_crank_mass: float = 0.030
    ankle_rod_half_masses: tuple[float, float] = (0.025, 0.020)
    cross_mass: float = 0.005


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

#: Nominal serial configuration (rad): knees flexed, feet flat, base at 0.575 m.
NOMINAL_SERIAL = {
    "hip_yaw": 0.0,
    "hip_roll": 0.0,
    "hip_pitch": -0.24,
    "knee": 0.49,
    "ankle_pitch": -0.25,
    "ankle_roll": 0.0,
}

SERIAL_RANGES = {
    "hip_yaw": (-0.6, 0.6),
    "hip_roll": (-0.4, 0.5),
    "hip_pitch": (-1.6, 0.8),
    "knee": (0.0, 1.8),
    "ankle_pitch": (-0.7, 0.4),
    "ankle_roll": (-0.3, 0.3),
}

#: Ranges of the linkage motors (rad), covering the serial ranges above through the linkages.
MOTOR_RANGES = {"knee_motor": (-1.55, 0.9), "ankle_motor": (-1.35, 1.2)}

SERIAL_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
MOTORS = ("hip_yaw", "hip_roll", "hip_pitch", "knee_motor", "ankle_motor_a", "ankle_motor_b")


def _box(name: str, size, pos=(0.0, 0.0, 0.0), rgba=_BODY) -> Geom:
    return Geom(name, "box", tuple(0.5 * s for s in size), pos=pos, rgba=rgba)


def _capsule(name: str, p0, p1, radius: float, rgba=_BODY) -> Geom:
    return Geom(name, "capsule", (radius,), fromto=(*p0, *p1), rgba=rgba)


def _rod_half(name: str, half: float, mass: float, downward: bool, joint: Joint) -> Body:
    """A rod half whose frame sits at its joint; the rod runs along -z (upper) or +z (lower)."""
    s = -1.0 if downward else 1.0
    com = (0.0, 0.0, s * 0.5 * half)
    return Body(
        name,
        (0.0, 0.0, 0.0),
        Inertial.rod(mass, half, 0.006, com),
        joint=joint,
        geoms=[_capsule(f"{name}_geom", (0, 0, 0), (0, 0, s * half), 0.006, _LINK)],
    )


def _universal(prefix: str, pos, mass: float, rod: Body) -> Body:
    """Universal joint: a small cross on a hinge about y, then the rod on a hinge about x."""
    rod.joint = Joint(f"{prefix}_u2", "hinge", "passive", axis=(1, 0, 0), armature=PASSIVE_ARMATURE)
    return Body(
        f"{prefix}_cross",
        pos,
        Inertial.box(mass, (0.015, 0.015, 0.015)),
        joint=Joint(f"{prefix}_u1", "hinge", "passive", axis=(0, 1, 0), armature=PASSIVE_ARMATURE),
        children=[rod],
    )


def build_leg(side: str, g: LegGeometry) -> tuple[Body, list[Weld], list[Actuator]]:
    """The tree of one leg (from hip yaw down), its three closures and its six motors."""
    sy = 1.0 if side == "left" else -1.0
    p = f"{side}_"

    def serial(name: str, axis) -> Joint:
        return Joint(
            p + name,
            "hinge",
            "serial",
            axis=axis,
            range=SERIAL_RANGES[name],
            armature=MOTOR_ARMATURE if name.startswith("hip") else 0.0,
        )

    # --- foot and the lower rod halves of the ankle (spherical joints on the foot) ---
    ax, az = g.ankle_attach
    ankle_welds, ankle_motors, ankle_cranks = [], [], []
    foot_children = []
    for k, (letter, rod_len, half_mass) in enumerate(
        zip("ab", g.ankle_rods, g.ankle_rod_half_masses, strict=True)
    ):
        lat = g.ankle_lateral * (1.0 if k == 0 else -1.0) * sy
        half = 0.5 * rod_len
        lower = _rod_half(
            f"{p}ankle_rod_{letter}_lower",
            half,
            half_mass,
            downward=False,
            joint=Joint(
                f"{p}ankle_rod_{letter}_ball", "ball", "passive", armature=PASSIVE_ARMATURE
            ),
        )
        lower.pos = (ax, lat, az)
        foot_children.append(lower)
        # Upper half on a universal joint at the crank end; motor on the shin.
        upper = _rod_half(
            f"{p}ankle_rod_{letter}_upper", half, half_mass, downward=True, joint=None
        )
        cross = _universal(
            f"{p}ankle_rod_{letter}", (-g.ankle_crank, 0.0, 0.0), g.cross_mass, upper
        )
        motor_z = rod_len - g.ankle_pitch_to_roll + az
        crank = Body(
            f"{p}ankle_crank_{letter}",
            (ax + g.ankle_crank, lat, motor_z - g.shin_length),
            Inertial.box(
                g.ankle_crank_mass, (g.ankle_crank, 0.01, 0.01), com=(-0.5 * g.ankle_crank, 0, 0)
            ),
            joint=Joint(
                f"{p}ankle_motor_{letter}",
                "hinge",
                "motor",
                axis=(0, 1, 0),
                range=MOTOR_RANGES["ankle_motor"],
                armature=MOTOR_ARMATURE,
            ),
            geoms=[
                _capsule(
                    f"{p}ankle_crank_{letter}_geom", (0, 0, 0), (-g.ankle_crank, 0, 0), 0.008, _LINK
                ),
                Geom(
                    f"{p}ankle_motor_{letter}_geom",
                    "cylinder",
                    (0.022,),
                    fromto=(0, -0.015, 0, 0, 0.015, 0),
                    rgba=_MOTOR,
                ),
            ],
            children=[cross],
        )
        ankle_cranks.append(crank)
        ankle_welds.append(
            Weld(
                f"{p}ankle_rod_{letter}_lock",
                upper.name,
                lower.name,
                point1=(0.0, 0.0, -half),
                point2=(0.0, 0.0, half),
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

    fx, fy, fz = g.foot_size
    foot = Body(
        f"{p}foot",
        (0.0, 0.0, -g.ankle_pitch_to_roll),
        Inertial.box(
            g.foot_mass, g.foot_size, com=(g.foot_forward, 0.0, -g.roll_to_sole + 0.5 * fz)
        ),
        joint=serial("ankle_roll", (1, 0, 0)),
        geoms=[
            Geom(
                f"{p}foot_geom",
                "box",
                (0.5 * fx, 0.5 * fy, 0.5 * fz),
                pos=(g.foot_forward, 0.0, -g.roll_to_sole + 0.5 * fz),
                rgba=_FOOT,
                collide=True,
            )
        ],
        sites=[Site(f"{p}sole", (g.foot_forward, 0.0, -g.roll_to_sole))],
        children=foot_children,
    )
    ankle = Body(
        f"{p}ankle",
        (0.0, 0.0, -g.shin_length),
        Inertial.box(g.ankle_mass, (0.03, 0.03, 0.02)),
        joint=serial("ankle_pitch", (0, 1, 0)),
        children=[foot],
    )

    # --- knee four-bar: lower half on a universal joint on the shin lever ---
    lx, lz = g.knee_lever
    klat = g.knee_rod_lateral * sy
    khalf = 0.5 * g.knee_rod
    k_lower = _rod_half(
        f"{p}knee_rod_lower", khalf, g.knee_rod_half_mass, downward=False, joint=None
    )
    k_cross = _universal(f"{p}knee_rod", (lx, klat, lz), g.cross_mass, k_lower)
    shin = Body(
        f"{p}shin",
        (0.0, 0.0, -g.thigh_length),
        Inertial.box(g.shin_mass, (0.06, 0.08, g.shin_length), com=(0.0, 0.0, -0.08)),
        joint=serial("knee", (0, 1, 0)),
        geoms=[
            _capsule(f"{p}shin_geom", (0, 0, 0), (0, 0, -g.shin_length), 0.03),
            _capsule(f"{p}knee_lever_geom", (0, klat, 0), (lx, klat, lz), 0.008, _LINK),
        ],
        children=[ankle, k_cross, *ankle_cranks],
    )
    mx, mz = g.knee_motor_pos
    k_upper = _rod_half(
        f"{p}knee_rod_upper",
        khalf,
        g.knee_rod_half_mass,
        downward=True,
        joint=Joint(f"{p}knee_rod_ball", "ball", "passive", armature=PASSIVE_ARMATURE),
    )
    k_upper.pos = (g.knee_crank, 0.0, 0.0)
    knee_crank = Body(
        f"{p}knee_crank",
        (mx, klat, mz - g.thigh_length),
        Inertial.box(
            g.knee_crank_mass, (g.knee_crank, 0.015, 0.015), com=(0.5 * g.knee_crank, 0, 0)
        ),
        joint=Joint(
            f"{p}knee_motor",
            "hinge",
            "motor",
            axis=(0, 1, 0),
            range=MOTOR_RANGES["knee_motor"],
            armature=MOTOR_ARMATURE,
        ),
        geoms=[_capsule(f"{p}knee_crank_geom", (0, 0, 0), (g.knee_crank, 0, 0), 0.01, _LINK)],
        children=[k_upper],
    )
    thigh = Body(
        f"{p}thigh",
        (0.0, 0.0, -g.hip_roll_to_pitch),
        Inertial.box(g.thigh_mass, (0.07, 0.08, g.thigh_length), com=(0.0, 0.0, -0.06)),
        joint=serial("hip_pitch", (0, 1, 0)),
        geoms=[
            _capsule(f"{p}thigh_geom", (0, 0, 0), (0, 0, -g.thigh_length), 0.035),
            Geom(
                f"{p}knee_motor_geom",
                "cylinder",
                (0.035,),
                fromto=(mx, klat - 0.02, mz - g.thigh_length, mx, klat + 0.02, mz - g.thigh_length),
                rgba=_MOTOR,
            ),
        ],
        children=[shin, knee_crank],
    )
    hip_roll = Body(
        f"{p}hip_roll_link",
        (0.0, 0.0, -g.hip_yaw_to_roll),
        Inertial.box(g.hip_roll_mass, (0.09, 0.08, 0.08), com=(0.0, 0.0, -0.02)),
        joint=serial("hip_roll", (1, 0, 0)),
        geoms=[_box(f"{p}hip_roll_geom", (0.09, 0.08, 0.07), (0, 0, -0.015), _MOTOR)],
        children=[thigh],
    )
    hip_yaw = Body(
        f"{p}hip_yaw_link",
        (0.0, sy * g.hip_lateral, -g.pelvis_to_hip_yaw),
        Inertial.box(g.hip_yaw_mass, (0.08, 0.08, 0.06), com=(0.0, 0.0, -0.03)),
        joint=serial("hip_yaw", (0, 0, 1)),
        geoms=[_box(f"{p}hip_yaw_geom", (0.08, 0.07, 0.05), (0, 0, -0.025), _MOTOR)],
        children=[hip_roll],
    )
    welds = [
        Weld(
            f"{p}knee_rod_lock",
            k_upper.name,
            k_lower.name,
            point1=(0.0, 0.0, -khalf),
            point2=(0.0, 0.0, khalf),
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
        Inertial.box(g.pelvis_mass, (0.16, 0.30, 0.14), com=(0.0, 0.0, 0.05)),
        joint=Joint("root_joint", "free", "base"),
        geoms=[_box("pelvis_geom", (0.14, 0.32, 0.12), (0.0, 0.0, 0.04))],
        children=[leg[0] for leg in legs],
    )
    welds = [w for leg in legs for w in leg[1]]
    motors = [a for leg in legs for a in leg[2]]
    return pelvis, welds, motors
