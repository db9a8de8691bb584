"""From the simplified (serial) model's gait to the complete model's, as a serial policy is
deployed.

:func:`complete_gait_from_serial` gives the complete model's version of a serial reference
gait, by closed-loop inverse kinematics at every node (serial joints -> motors and loop joints)
and virtual power for the torques, ``tau_motor = J^T tau_serial`` with
``J = d q_serial / d q_motor`` the transmission Jacobian. The complete robot then tracks the
*same* motion as the simplified one, so policies trained on either model are compared on the
same task; :func:`complete_gait_path` converts a file once.

:func:`serial_states_from_complete` goes the other way: it projects a complete-model motion onto
the serial model (the serial joints kept, the motor torques mapped by the same virtual power),
for instance to start the simplified OCP from the complete model's solution.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from parawalk.gaits.reference_gait import GaitLayout, ReferenceGait
from parawalk.robots import ClosureError, Robot, load


def complete_gait_from_serial(gait: ReferenceGait, robot: Robot) -> ReferenceGait:
    """The gait of ``robot`` (its complete model) that moves the serial joints as ``gait`` does.

    A node whose serial configuration the linkages cannot reach (a simplified walk can leave
    their range) gets the closest closed configuration, every joint moving by the least change
    (``robot.project(..., hold="base")``): the complete robot's reference then departs from the
    simplified motion there, and the metadata says where and by how much
    (``unreachable_nodes``, ``unreachable_serial_error_max``).

    Raises:
        ValueError: ``gait`` is not a serial (simplified) gait.
        parawalk.robots.ClosureError: a node is too far outside the linkages' range for any
            closed configuration near it.
    """
    if gait.variant != "simplified":
        raise ValueError(f"expected a simplified-model gait, got variant {gait.variant!r}")
    if robot.variant != "complete":
        raise ValueError(f"expected a complete model, got variant {robot.variant!r}")
    q = np.empty((len(gait.t), robot.model.nq))
    guess = robot.q0.copy()
    serial_q = robot.q_index(robot.serial_joints)
    unreachable, error = [], 0.0
    for k, serial in enumerate(gait.serial_q):
        guess[:7] = gait.q[k, :7]
        try:
            q[k] = guess = robot.inverse_kinematics(serial, q_guess=guess)
        except ClosureError:
            target = guess.copy()
            target[serial_q] = serial
            q[k] = guess = robot.project(target, hold="base")
            unreachable.append(k)
            error = max(error, float(np.abs(q[k, serial_q] - serial).max()))
    v = np.empty((len(gait.t), robot.model.nv))
    for k in range(len(gait.t) - 1):
        v[k] = pin.difference(robot.model, q[k], q[k + 1]) / (gait.t[k + 1] - gait.t[k])
    v[-1] = v[-2]
    tau = np.array(
        [robot.transmission_jacobian(q[k]).T @ gait.tau[k] for k in range(len(gait.tau))]
    )
    metadata = {
        **gait.metadata,
        "variant": "complete",
        "converted_from": "simplified gait by closed-loop inverse kinematics",
    }
    if unreachable:
        metadata["unreachable_nodes"] = unreachable
        metadata["unreachable_serial_error_max"] = error
    return ReferenceGait(
        t=gait.t.copy(),
        q=q,
        v=v,
        tau=tau,
        forces=gait.forces.copy(),
        contacts=gait.contacts.copy(),
        feet=gait.feet.copy(),
        com=gait.com.copy(),
        serial_q=gait.serial_q.copy(),
        serial_v=gait.serial_v.copy(),
        metadata=metadata,
        layout=GaitLayout.of(robot),
    )


def complete_gait_path(serial_gait: str | Path, out_dir: str | Path, robot: str) -> Path:
    """Convert ``serial_gait`` once into ``out_dir`` for ``robot``'s complete model (reused when
    already there); its path."""
    out = Path(out_dir) / f"{Path(serial_gait).stem}_as_complete.npz"
    if not out.is_file():
        gait = ReferenceGait.load(serial_gait)
        complete_gait_from_serial(gait, load(robot, "complete")).save(out)
    return out


def serial_states_from_complete(
    gait: ReferenceGait, serial: Robot, complete: Robot
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The states and torques of the serial model ``serial`` that ``gait`` (a motion of the
    complete model ``complete``) projects onto: the base and the serial joints as they are, the
    loop joints and motors dropped, and the serial torques that do the motors' virtual work,
    ``tau_serial = J^-T tau_motor`` (least squares where ``J`` is near singular).

    Raises:
        ValueError: ``gait`` is not a complete-model gait, or the robots are not the serial and
            complete models of one robot.
    """
    if gait.variant != "complete":
        raise ValueError(f"expected a complete-model gait, got variant {gait.variant!r}")
    if serial.variant != "simplified" or complete.variant != "complete":
        raise ValueError(
            f"expected the simplified and complete models, got {serial.variant!r} and "
            f"{complete.variant!r}"
        )
    if serial.serial_joints != complete.serial_joints:
        raise ValueError(f"{serial.name} and {complete.name} do not share their serial joints")
    nq, nv = serial.model.nq, serial.model.nv
    q_index, v_index = serial.q_index(serial.serial_joints), serial.serial_v
    xs = []
    for k in range(len(gait.t)):
        x = np.zeros(nq + nv)
        x[:7], x[nq : nq + 6] = gait.q[k, :7], gait.v[k, :6]
        x[q_index], x[nq + v_index] = gait.serial_q[k], gait.serial_v[k]
        xs.append(x)
    motors = [complete.actuated_joints.index(m) for m in complete.motor_joints]
    to_actuators = [complete.serial_joints.index(j) for j in serial.actuated_joints]
    us = []
    for k in range(len(gait.tau)):
        jac = complete.transmission_jacobian(gait.q[k])
        tau_serial = np.linalg.lstsq(jac.T, gait.tau[k][motors], rcond=1e-8)[0]
        us.append(tau_serial[to_actuators])
    return xs, us
