"""Assembling a robot from its description: the draft model, and its nominal closed pose.

A robot folder's ``generate`` writes its description as MJCF once without a keyframe
(:func:`draft_robot`), finds the closed configuration at its nominal serial pose standing on its
soles (:func:`nominal_pose`, with the folder's own way of closing its loops, which turns each
driver with :func:`turn_to_length` and then projects), and writes the files with that keyframe.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import pinocchio as pin

from parawalk.robots.loader import read_robot
from parawalk.robots.mjcf_writer import Actuator, Body, Closure, write_mjcf
from parawalk.robots.robot import Robot
from parawalk.robots.spec import RobotCfg


def draft_robot(
    cfg: RobotCfg, root: Body, closures: list[Closure], actuators: list[Actuator]
) -> Robot:
    """The complete model of a description, read from a draft MJCF without keyframe (its
    ``q0`` is Pinocchio's neutral configuration)."""
    with tempfile.TemporaryDirectory() as tmp:
        draft = Path(tmp) / "draft.xml"
        draft.write_text(write_mjcf(cfg.name, root, closures, actuators))
        return read_robot(draft, cfg, "complete", q0=None)


def nominal_pose(
    robot: Robot,
    serial: Mapping[str, float],
    close: Callable[[np.ndarray], np.ndarray],
) -> np.ndarray:
    """The closed configuration with the leg-local ``serial`` values on every leg, closed by
    ``close``, the base at the height that puts the lowest sole on the ground (z = 0)."""
    q = pin.neutral(robot.model)
    for leg in robot.cfg.legs:
        for joint, value in serial.items():
            q[robot.q_index([f"{leg}_{joint}"])] = value
    q = close(q)
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    q[2] = -min(data.oMf[f].translation[2] for f in robot.feet_frame_ids)
    return q


def turn_to_length(
    q: np.ndarray, index: int, distance: Callable[[np.ndarray], float], length: float
) -> None:
    """Turn the joint at configuration index ``index`` of ``q`` (in place), by Newton from zero
    with finite-difference slopes and steps of at most 0.2 rad, until ``distance(q)`` (the span
    of a rod's two ends) equals ``length``."""
    angle, h = 0.0, 1e-7

    def gap(a: float) -> float:
        q[index] = a
        return distance(q) - length

    for _ in range(60):
        g = gap(angle)
        if abs(g) < 1e-14:
            break
        angle -= float(np.clip(g * h / (gap(angle + h) - g), -0.2, 0.2))
    q[index] = angle
