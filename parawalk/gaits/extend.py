"""Longer walks from a solved one: repeat a steady gait cycle of a reference gait.

An OCP walk starts and ends in double support, so its length is fixed by the number of steps
solved for (3.6 s for the 8-step reference walk). Solving a 10 s walk would take three times the
nodes, memory and time. In the middle of the walk the motion is almost periodic: one gait cycle
(two steps, one per foot) ends close to where it started, moved forward by one stride.
:func:`extend_gait` inserts copies of the most periodic cycle, each moved by one more stride,
between the walk's start and its end; the seams are closed exactly by spreading the cycle's small
periodicity error linearly over the inserted copies. The start (from rest) and the stop of the
OCP are kept.

Example::

    gait = ReferenceGait.load(default_gait_path("complete"))
    long = extend_gait(gait, load("battobot", "complete"), duration=12.0)
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pinocchio as pin

from parawalk.gaits.reference_gait import GaitFileError, ReferenceGait
from parawalk.robots import Robot


def cycle_starts(gait: ReferenceGait) -> list[int]:
    """First node of every complete gait cycle (two steps) of a walking gait, from the step
    timing of its metadata; empty when the gait holds fewer than two steps or no timing, or
    climbs (a cycle of a climb does not repeat on the same ground)."""
    timing = gait.metadata.get("gait", {})
    if any(abs(h) > 1e-9 for h in timing.get("step_heights", ())):
        return []
    step = int(timing.get("single_support_nodes", 0)) + int(timing.get("double_support_nodes", 0))
    n_steps = int(timing.get("n_steps", 0))
    first = int(timing.get("initial_nodes", 0))
    if step <= 0 or n_steps < 2:
        return []
    return [first + 2 * c * step for c in range(n_steps // 2)]


def periodicity_error(gait: ReferenceGait, start: int, nodes: int) -> float:
    """How far the cycle of ``nodes`` nodes from node ``start`` is from periodic: the largest
    change, end against start, of the serial joint positions (rad), serial joint velocities
    (rad/s, scaled by 0.1), base height and base orientation (quaternion components)."""
    end = start + nodes
    parts = [
        gait.serial_q[end] - gait.serial_q[start],
        0.1 * (gait.serial_v[end] - gait.serial_v[start]),
        gait.q[end, 2:7] - gait.q[start, 2:7],
    ]
    return float(max(np.abs(p).max() for p in parts))


def extend_gait(gait: ReferenceGait, robot: Robot, duration: float) -> ReferenceGait:
    """A gait at least ``duration`` seconds long: ``gait`` with its most periodic cycle repeated.

    Args:
        gait: a walking gait whose metadata holds its step timing (as written by the OCP).
        robot: the :class:`parawalk.robots.Robot` of the gait's variant (for configuration
            arithmetic on the free base and ball joints).
        duration: the length wanted (s); a gait already as long is returned unchanged.

    Returns:
        A new gait; ``metadata["extension"]`` records the source length, the repeated cycle
        (first node, nodes), the number of copies, the stride and the periodicity error.

    Raises:
        GaitFileError: the gait has no complete cycle to repeat, or does not fit ``robot``.
    """
    if gait.duration >= duration - 1e-9:
        return gait
    if robot.model.nq != gait.q.shape[1] or robot.model.nv != gait.v.shape[1]:
        raise GaitFileError(
            f"gait of variant {gait.variant!r} (nq {gait.q.shape[1]}) does not fit "
            f"robot {robot.name}/{robot.variant} (nq {robot.model.nq})"
        )
    starts = cycle_starts(gait)
    timing = gait.metadata.get("gait", {})
    nodes = 2 * sum(int(timing.get(k, 0)) for k in ("single_support_nodes", "double_support_nodes"))
    if not starts or starts[-1] + nodes > gait.n_intervals:
        raise GaitFileError(
            f"cannot extend a gait without a complete two-step cycle (n_steps "
            f"{timing.get('n_steps')!r}): solve a walk of at least 2 steps"
        )
    errors = {k: periodicity_error(gait, k, nodes) for k in starts}
    k0 = min(errors, key=errors.get)
    repeats = math.ceil((duration - gait.duration) / (nodes * gait.dt) - 1e-9)

    stride = np.zeros(3)
    stride[:2] = gait.q[k0 + nodes, :2] - gait.q[k0, :2]

    def offset(key: str, times: int) -> np.ndarray:
        """What moving by ``times`` strides adds to one node of array ``key``."""
        shape = getattr(gait, key).shape[1:]
        out = np.zeros(shape)
        if key in ("q", "com"):
            out[:3] = times * stride
        elif key == "feet":
            out[:, :3] = times * stride
        return out

    def cycle(key: str) -> np.ndarray:
        """Nodes 0..P-1 of the repeated cycle of ``key``, the end-to-start error (after one
        stride) spread linearly over the cycle so that consecutive copies join exactly."""
        a = getattr(gait, key)[k0 : k0 + nodes + 1].astype(float)
        error = a[0] + offset(key, 1) - a[-1]
        if key == "feet":
            error[:, 3:] = 0.0  # flat feet: keep the orientations as solved
        ramp = (np.arange(nodes) / nodes).reshape((-1,) + (1,) * (a.ndim - 1))
        return a[:-1] + ramp * error

    # the configuration holds the free base and ball joints: correct it in the tangent space
    q_end = gait.q[k0] + offset("q", 1)
    dq = pin.difference(robot.model, gait.q[k0 + nodes], q_end)
    cycles = {
        "q": np.array(
            [pin.integrate(robot.model, gait.q[k0 + i], (i / nodes) * dq) for i in range(nodes)]
        ),
        **{key: cycle(key) for key in ("v", "feet", "com", "serial_q", "serial_v")},
        "contacts": gait.contacts[k0 : k0 + nodes],
    }
    arrays = {}
    for key, one in cycles.items():
        full = getattr(gait, key)
        copies = [one + offset(key, j) if key != "contacts" else one for j in range(repeats)]
        tail = full[k0:] + offset(key, repeats) if key != "contacts" else full[k0:]
        arrays[key] = np.concatenate([full[:k0], *copies, tail])
    for key in ("tau", "forces"):  # interval quantities: no position to move
        full = getattr(gait, key)
        arrays[key] = np.concatenate([full[:k0], *[full[k0 : k0 + nodes]] * repeats, full[k0:]])
    n1 = arrays["q"].shape[0]
    arrays["t"] = gait.t[0] + gait.dt * np.arange(n1)

    meta = copy.deepcopy(gait.metadata)
    meta.setdefault("gait", {})["n_steps"] = int(timing.get("n_steps", 0)) + 2 * repeats
    meta["n_nodes"] = n1 - 1
    if "step_timing" in meta:
        meta["step_timing"]["n_steps"] = meta["gait"]["n_steps"]
    meta["extension"] = {
        "source_duration": gait.duration,
        "source_n_steps": int(timing.get("n_steps", 0)),
        "cycle_start_node": int(k0),
        "cycle_nodes": int(nodes),
        "repeats": int(repeats),
        "stride": stride[:2].tolist(),
        "periodicity_error": errors[k0],
    }
    return ReferenceGait(**arrays, metadata=meta, layout=gait.layout)
