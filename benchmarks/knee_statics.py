"""Standing knee effort against knee flexion, simplified model against complete model.

For each flexion the hip is put over the ankle (thigh 0.170 m, shin 0.250 m), the loops are
closed by inverse kinematics and the feet set on the ground; ``standing_torques`` gives the
least-squares torques holding that pose in double support. The table prints the knee ratio,
the simplified model's knee torque and the complete model's knee-motor torque (left leg), the
numbers behind the "measured reasons" of ``docs/ocp.md``.

Run: ``python benchmarks/knee_statics.py``
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.optimize import brentq

from parawalk.envs.reference import standing_torques
from parawalk.robots import DEFAULT_ROBOT, load

FLEXIONS = (1.272, 1.0, 0.8, 0.6, 0.5, 0.4, 0.35)
THIGH, SHIN = 0.170, 0.250


def main() -> None:
    complete, simplified = load(DEFAULT_ROBOT, "complete"), load(DEFAULT_ROBOT, "simplified")
    cfg = complete.cfg
    hip, knee, ankle = (cfg.serial_columns(j) for j in ("hip_pitch", "knee", "ankle_pitch"))
    left_knee = simplified.actuated_joints.index(cfg.per_leg(["knee"])[0])
    left_motor = complete.actuated_joints.index(cfg.per_leg(cfg.linkage("knee").motors)[0])
    iq_c = complete.q_index(complete.serial_joints)
    iq_s = simplified.q_index(simplified.serial_joints)
    print(f"{'flexion':>8} {'knee ratio':>11} {'simplified knee Nm':>19} {'complete motor Nm':>18}")
    q = complete.q0
    for f in FLEXIONS:
        lean = brentq(lambda a, f=f: THIGH * np.sin(a) - SHIN * np.sin(f - a), 0.0, f)
        serial = complete.q0[iq_c].copy()
        serial[hip], serial[knee], serial[ankle] = -lean, f, -(f - lean)
        q = complete.inverse_kinematics(serial, q)
        data = complete.model.createData()
        pin.framesForwardKinematics(complete.model, data, q)
        q[2] -= min(data.oMf[i].translation[2] for i in complete.feet_frame_ids)
        q_s = simplified.q0.copy()
        q_s[iq_s], q_s[:7] = serial, q[:7]
        tau_c, tau_s = standing_torques(complete, q), standing_torques(simplified, q_s)
        ratio = complete.reduction_ratios("knee", np.array([f]))[0][0, 0]
        print(
            f"{f:8.3f} {ratio:11.2f} {abs(tau_s[left_knee]):19.2f} {abs(tau_c[left_motor]):18.2f}"
        )


if __name__ == "__main__":
    main()
