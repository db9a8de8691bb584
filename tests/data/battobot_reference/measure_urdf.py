"""Measure the reference BattoBot URDF: the numbers behind ``parawalk/robots/battobot``.

Usage::

    python tests/data/battobot_reference/measure_urdf.py PATH/TO/robots/battobot_6d/robot.urdf

The reference model is ``robots/battobot_6d`` of Gepetto/example-parallel-robots (its URDF and
``robot.yaml``, which lists the six 6D closures). It is not a dependency of parawalk: this script
reads it once and writes, beside itself,

- ``knee_ratio.csv``: knee reduction ratio dq_knee_motor/dq_knee against geometric knee flexion
  (0 = straight leg) and the two dead centres of the four-bar;
- ``ankle_ratios.csv``: both ankle motors' ratios over ankle pitch (roll held at 0) and ankle roll
  (pitch held at the nominal value);
- ``geometry.json``: joint centres and axes of the left leg with the leg straight and the foot
  flat, rod lengths, body masses, the authors' nominal pose in parawalk's convention.

The URDF's rods end in joints that its loader turns into spherical and universal joints, so each
rod is a distance constraint between its two joint centres; the rod length is that distance with
the rod's two halves welded at the lock (closedloop_*_A = closedloop_*_B). For a given leg pose the
motor angle closing a rod is solved by Newton's method from the previous solution (continuation
along the sweep, so one assembly branch is followed); the ratios are central differences of it.

parawalk's convention: x forward, y left, z up; every hinge of the left leg turns about +x, +y or
+z; zero is the straight leg with the foot flat. The URDF's own axes of the left leg are
hip roll -x, knee -y, ankle roll -x, ankle motor 1 -y, knee motor -y, so those values change sign.
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.optimize import brentq, least_squares, minimize_scalar

OUT = Path(__file__).resolve().parent
SIDE = "left"
#: the URDF names the left leg's sole frame "foot_right" (and the right one "foot_left")
SOLE = "foot_right"
LEG = [
    f"hipz_{SIDE}",
    f"hipx_{SIDE}",
    f"hipy_{SIDE}",
    f"knee_{SIDE}",
    f"ankley_{SIDE}",
    f"anklex_{SIDE}",
]
RODS = {  # rod: (joint at the motor side, joint at the driven side, lock frames)
    "knee": (
        f"transmission_knee_{SIDE}",
        f"free_knee_{SIDE}",
        (f"closedloop_knee_{SIDE}_A", f"closedloop_knee_{SIDE}_B"),
    ),
    "ankle_a": (
        f"{SIDE}_spherical_ankle_1",
        f"{SIDE}_spherical_foot_1",
        (f"closedloop_ankle_{SIDE}_1A", f"closedloop_ankle_{SIDE}_1B"),
    ),
    "ankle_b": (
        f"{SIDE}_spherical_ankle_2",
        f"{SIDE}_spherical_foot_2",
        (f"closedloop_ankle_{SIDE}_2A", f"closedloop_ankle_{SIDE}_2B"),
    ),
}
MOTORS = {
    "knee": f"motor_knee_{SIDE}",
    "ankle_a": f"motor_ankle1_{SIDE}",
    "ankle_b": f"motor_ankle2_{SIDE}",
}
#: sign that turns a URDF joint value of the left leg into parawalk's convention
SIGN = {
    f"hipz_{SIDE}": 1,
    f"hipx_{SIDE}": -1,
    f"hipy_{SIDE}": 1,
    f"knee_{SIDE}": -1,
    f"ankley_{SIDE}": 1,
    f"anklex_{SIDE}": -1,
    MOTORS["knee"]: -1,
    MOTORS["ankle_a"]: -1,
    MOTORS["ankle_b"]: 1,
}
#: the authors' initial configuration for the 0.575 m walk, in the URDF's joint values
NOMINAL_URDF = {
    f"hipz_{SIDE}": 0.0,
    f"hipx_{SIDE}": 0.0003,
    f"hipy_{SIDE}": -0.2391,
    f"knee_{SIDE}": -0.489,
    f"ankley_{SIDE}": -0.2617,
    f"anklex_{SIDE}": -0.0003,
}


class Leg:
    """The URDF's kinematics, as Pinocchio reads them (every URDF joint a revolute)."""

    def __init__(self, urdf: str) -> None:
        self.model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self.rod_length = {k: self._rod_length(*v[2]) for k, v in RODS.items()}

    def idx(self, joint: str) -> int:
        return self.model.joints[self.model.getJointId(joint)].idx_q

    def place(self, q: np.ndarray, joint: str) -> pin.SE3:
        pin.forwardKinematics(self.model, self.data, q)
        return self.data.oMi[self.model.getJointId(joint)]

    def sole(self, q: np.ndarray) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.model.getFrameId(SOLE)]

    def _rod_length(self, lock_a: str, lock_b: str) -> float:
        """Distance between a rod's two joint centres once its halves are welded at the lock."""
        ends = [
            self.model.frames[self.model.getFrameId(f)].placement.inverse().translation
            for f in (lock_a, lock_b)
        ]
        return float(np.linalg.norm(ends[0] - ends[1]))

    def gap(self, q: np.ndarray, rod: str) -> float:
        a, b, _ = RODS[rod]
        return float(
            np.linalg.norm(self.place(q, a).translation - self.place(q, b).translation)
            - self.rod_length[rod]
        )

    def close(self, q: np.ndarray, rod: str, guess: float) -> float:
        """Motor angle (URDF value) that closes ``rod`` at the leg pose ``q`` (Newton)."""
        i, h = self.idx(MOTORS[rod]), 1e-7
        x = guess
        for _ in range(60):
            q[i] = x
            g = self.gap(q, rod)
            if abs(g) < 1e-13:
                return x
            q[i] = x + h
            dg = (self.gap(q, rod) - g) / h
            if abs(dg) < 1e-12:
                break
            x -= float(np.clip(g / dg, -0.2, 0.2))
        raise RuntimeError(f"{rod} does not close at this pose")


def straight_pose(leg: Leg) -> np.ndarray:
    """URDF configuration with the left leg straight (thigh and shin vertical), the foot flat."""

    def residual(x):
        q = pin.neutral(leg.model)
        for j, v in zip(LEG[2:], x, strict=True):
            q[leg.idx(j)] = v
        hip, knee, ankle = (leg.place(q, j).translation for j in LEG[2:5])
        R = leg.sole(q).rotation
        return [knee[0] - hip[0], ankle[0] - knee[0], R[2, 0], R[2, 1]]

    x = least_squares(residual, np.zeros(4), xtol=1e-15, ftol=1e-15, gtol=1e-15).x
    q = pin.neutral(leg.model)
    for j, v in zip(LEG[2:], x, strict=True):
        q[leg.idx(j)] = v
    return q


def knee_curve(leg: Leg, q_straight: np.ndarray, flexions: np.ndarray):
    """Knee-motor angle and ratio over flexion, by continuation from the nominal flexion."""
    ik = leg.idx(LEG[3])
    sgn = SIGN[MOTORS["knee"]]  # the flexion is parawalk's already; the motor changes sign

    def motor(f: float, guess: float) -> float:
        q = q_straight.copy()
        q[ik] = q_straight[ik] + SIGN[LEG[3]] * f
        return leg.close(q, "knee", guess)

    nominal = SIGN[LEG[3]] * (NOMINAL_URDF[LEG[3]] - q_straight[ik])
    order = np.argsort(np.abs(flexions - nominal))
    guess, ratios, h = {}, np.full(len(flexions), np.nan), 1e-5
    g0 = 0.0
    for i in order:
        f = flexions[i]
        near = min(guess, key=lambda a: abs(a - f), default=None)
        g = motor(f, g0 if near is None else guess[near])
        guess[f] = g
        ratios[i] = sgn * (motor(f + h, g) - motor(f - h, g)) / (2 * h)
    return ratios


def dead_centres(leg: Leg, q_straight: np.ndarray) -> list[float]:
    """Flexions where the crank and the rod align and the knee loop stops closing.

    Below the lower dead centre the rod is too long for every crank angle, above the upper one
    too short: the dead centres are where the smallest (largest) gap over a full crank turn
    crosses zero.
    """
    ik, im = leg.idx(LEG[3]), leg.idx(MOTORS["knee"])
    angles = np.linspace(-np.pi, np.pi, 721)

    def extreme_gap(f: float, sign: float) -> float:
        q = q_straight.copy()
        q[ik] = q_straight[ik] + SIGN[LEG[3]] * f

        def gap(a: float) -> float:
            q[im] = a
            return sign * leg.gap(q, "knee")

        k = int(np.argmin([gap(a) for a in angles]))
        best = minimize_scalar(
            gap, bracket=(angles[k] - 0.01, angles[k], angles[k] + 0.01), tol=1e-12
        )
        return sign * float(best.fun)

    out = []
    grid = np.linspace(0.0, 2.6, 53)
    for sign in (1.0, -1.0):
        vals = [extreme_gap(f, sign) for f in grid]
        for k in range(len(grid) - 1):
            if np.sign(vals[k]) != np.sign(vals[k + 1]):
                out.append(
                    brentq(lambda f, s=sign: extreme_gap(f, s), grid[k], grid[k + 1], xtol=1e-10)
                )
    return sorted(out)


def ankle_curves(leg: Leg, q_straight: np.ndarray, nominal_pitch: float, pitches, rolls):
    """Both ankle motors' ratios over pitch (roll 0) and over roll (pitch nominal)."""
    ip, ir = leg.idx(LEG[4]), leg.idx(LEG[5])
    rods = ("ankle_a", "ankle_b")

    def motors(pitch: float, roll: float, guess) -> list[float]:
        q = q_straight.copy()
        q[ip] = q_straight[ip] + SIGN[LEG[4]] * pitch
        q[ir] = q_straight[ir] + SIGN[LEG[5]] * roll
        return [leg.close(q, r, g) for r, g in zip(rods, guess, strict=True)]

    def sweep(values, at):
        order = np.argsort(np.abs(np.asarray(values) - (nominal_pitch if at == "pitch" else 0)))
        out, guesses, h = np.full((len(values), 2), np.nan), {}, 1e-5
        for i in order:
            v = values[i]
            near = min(guesses, key=lambda a: abs(a - v), default=None)
            g = [0.0, 0.0] if near is None else guesses[near]
            pose = (lambda x: (x, 0.0)) if at == "pitch" else (lambda x: (nominal_pitch, x))
            g = motors(*pose(v), g)
            guesses[v] = g
            hi, lo = motors(*pose(v + h), g), motors(*pose(v - h), g)
            jac = (np.array(hi) - np.array(lo)) / (2 * h)
            out[i] = jac * np.array([SIGN[MOTORS[r]] for r in rods])
        return out

    return sweep(pitches, "pitch"), sweep(rolls, "roll")


def inertia_in(leg: Leg, q: np.ndarray, joint: str, origin: np.ndarray, R: np.ndarray):
    """Mass, CoM and inertia (about the CoM) of a URDF body in a frame (origin, R) of the world."""
    j = leg.model.getJointId(joint)
    oMi = leg.place(q, joint)
    body = leg.model.inertias[j]
    com_w = oMi.act(body.lever)
    Ic_w = oMi.rotation @ body.inertia @ oMi.rotation.T
    return body.mass, R.T @ (com_w - origin), R.T @ Ic_w @ R


def main(urdf: str) -> None:
    leg = Leg(urdf)
    qs = straight_pose(leg)
    straight = {j: float(qs[leg.idx(j)]) for j in LEG}
    nominal = {j: SIGN[j] * (NOMINAL_URDF[j] - straight[j]) for j in LEG}

    flex = np.round(np.arange(0.40, 2.0001, 0.02), 4)
    knee = knee_curve(leg, qs, flex)
    dead = dead_centres(leg, qs)
    with open(OUT / "knee_ratio.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        fh.write("# knee reduction ratio dq_knee_motor/dq_knee of the reference BattoBot URDF\n")
        fh.write(f"# dead centres (flexion, rad): {dead[0]:.5f} {dead[-1]:.5f}\n")
        w.writerow(["flexion_rad", "ratio"])
        for f, r in zip(flex, knee, strict=True):
            w.writerow([f"{f:.4f}", f"{r:.6f}"])

    pitches = np.round(np.arange(-1.00, -0.1999, 0.02), 4)
    rolls = np.round(np.arange(-0.30, 0.3001, 0.02), 4)
    # roll sweeps hold the ankle pitch that keeps the foot flat in the nominal pose
    ankle_pitch = -(nominal[LEG[2]] + nominal[LEG[3]])
    pitch_r, roll_r = ankle_curves(leg, qs, ankle_pitch, pitches, rolls)
    with open(OUT / "ankle_ratios.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        fh.write("# ankle motor ratios dq_motor/dq_joint of the reference BattoBot URDF\n")
        fh.write(f"# pitch sweeps hold roll at 0; roll sweeps hold pitch at {ankle_pitch:.5f}\n")
        w.writerow(["joint", "angle_rad", "ratio_motor_a", "ratio_motor_b"])
        for a, r in zip(pitches, pitch_r, strict=True):
            w.writerow(["ankle_pitch", f"{a:.4f}", f"{r[0]:.6f}", f"{r[1]:.6f}"])
        for a, r in zip(rolls, roll_r, strict=True):
            w.writerow(["ankle_roll", f"{a:.4f}", f"{r[0]:.6f}", f"{r[1]:.6f}"])

    joints = LEG + list(MOTORS.values()) + [j for v in RODS.values() for j in v[:2]]
    centres = {j: leg.place(qs, j).translation.round(6).tolist() for j in joints}
    axes = {j: leg.place(qs, j).rotation[:, 2].round(6).tolist() for j in joints}
    masses = {
        leg.model.names[j]: round(leg.model.inertias[j].mass, 6)
        for j in range(1, leg.model.njoints)
    }
    eye = np.eye(3)
    bodies = {}
    for j in LEG + ["root_joint"] + list(MOTORS.values()):
        origin = leg.place(qs, j).translation
        m, c, inertia = inertia_in(leg, qs, j, origin, eye)
        bodies[j] = {
            "mass": round(m, 6),
            "com": c.round(6).tolist(),
            "inertia": inertia.round(8).tolist(),
        }
    geometry = {
        "source": "Gepetto/example-parallel-robots robots/battobot_6d/robot.urdf",
        "convention": "left leg straight, foot flat; world frame x forward, y left, z up",
        "straight_urdf_values": straight,
        "nominal_parawalk": nominal,
        "sole": leg.sole(qs).translation.round(6).tolist(),
        "joint_centres": centres,
        "joint_axes": axes,
        "rod_lengths": leg.rod_length,
        "knee_dead_centres": dead,
        "masses": masses,
        "total_mass": float(sum(i.mass for i in leg.model.inertias)),
        "bodies_world_axes": bodies,
    }
    (OUT / "geometry.json").write_text(json.dumps(geometry, indent=1) + "\n")
    print(
        json.dumps(
            {
                k: geometry[k]
                for k in (
                    "straight_urdf_values",
                    "nominal_parawalk",
                    "rod_lengths",
                    "knee_dead_centres",
                )
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
