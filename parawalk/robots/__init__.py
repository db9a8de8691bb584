"""Robots: one MJCF description per variant, read by both Pinocchio and MuJoCo.

Example::

    from parawalk.robots import load

    robot = load("battobot", variant="complete")
    robot.model, robot.closures        # Pinocchio model and its 6D loop closures
    robot.mj_model                     # MuJoCo model of the same file
    robot.q0                           # nominal closed configuration
    q = robot.forward_kinematics(motor_positions)   # closed-loop kinematics
    print(robot.summary())

Variants: ``complete`` (tree + closures, 12 motors) and ``simplified`` (loop joints frozen at the
nominal closed configuration, 12 fictive serial actuators).

This module is the registry (the robots by name, their specs and files); reading a file is
:mod:`parawalk.robots.loader`'s.
"""

from __future__ import annotations

from pathlib import Path

from parawalk.robots import battobot, wallaby
from parawalk.robots.closed_loop_kinematics import ClosureError
from parawalk.robots.loader import loop_closures, read_robot
from parawalk.robots.robot import Robot
from parawalk.robots.spec import VARIANTS, Linkage, RobotCfg, Variant

#: the robots, by name: each is a folder exporting ``ROBOT_CFG``, ``VARIANT_FILES`` and
#: ``generate`` (see ``docs/robots.md``)
ROBOTS = {"battobot": battobot, "wallaby": wallaby}
DEFAULT_ROBOT = "battobot"

__all__ = [
    "DEFAULT_ROBOT",
    "ROBOTS",
    "VARIANTS",
    "ClosureError",
    "Linkage",
    "Robot",
    "RobotCfg",
    "load",
    "load_from_file",
    "loop_closures",
    "robot_cfg",
    "Variant",
]


def robot_cfg(name: str) -> RobotCfg:
    """The spec of a registered robot (``ValueError`` listing the robots if unknown)."""
    if name not in ROBOTS:
        raise ValueError(f"unknown robot {name!r}; available robots: {', '.join(sorted(ROBOTS))}")
    return ROBOTS[name].ROBOT_CFG


def load(name: str = DEFAULT_ROBOT, variant: str = "complete") -> Robot:
    """Load a robot variant.

    Raises:
        ValueError: unknown robot or variant (the message lists the valid ones).
        FileNotFoundError: the variant's MJCF asset is missing (the message names the file).
    """
    robot_cfg(name).check_variant(variant)
    return load_from_file(ROBOTS[name].VARIANT_FILES[variant], name, variant)


def load_from_file(path: str | Path, name: str, variant: str, q0: str | None = "home") -> Robot:
    """Build a :class:`Robot` of the registered robot ``name`` from an MJCF file (``q0`` names
    the keyframe of the nominal pose; ``None`` uses Pinocchio's neutral configuration): see
    :func:`parawalk.robots.loader.read_robot`."""
    return read_robot(path, robot_cfg(name), variant, q0)
