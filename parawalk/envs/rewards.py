"""Reward terms: one error function per term, and one entry per term in :class:`RewardsCfg`.

Each term function computes a raw error or penalty from a :class:`RewardContext` (the
simulation's and the reference's :class:`TrackedState` and the actuator quantities), without
weights. A term's entry, a :class:`RewardTermCfg`, holds all of it in one place: the function,
its kernel (:func:`imitation`, ``weight * exp(-err / scale²)`` on a squared error, in
[0, weight], or :func:`penalty`, ``-weight * penalty``), its weight and its scale.
:class:`RewardsCfg` is the table, a field per term in order; :func:`reward_table` checks it and
:func:`evaluate` gives every weighted term of a step, the reward being their sum.

Imitation terms use the serial joints for both models, so the two are scored alike.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from parawalk.utils.config import CODE


@dataclass(frozen=True)
class TrackedState:
    """What the imitation terms compare, of the simulation or of the reference (world frame).
    Every field may carry leading axes (one row per world); the terms reduce the last ones.

    Attributes:
        serial_q, serial_v: serial joint positions (rad) and velocities (rad/s).
        feet: sole positions (feet x 3, m), in the order of the robot's legs.
        com: centre of mass (3, m).
        base_pos: base position (3, m).
        base_quat: base orientation, MuJoCo quaternion (w, x, y, z).
        base_vel: base linear velocity (3, m/s).
    """

    serial_q: np.ndarray
    serial_v: np.ndarray
    feet: np.ndarray
    com: np.ndarray
    base_pos: np.ndarray
    base_quat: np.ndarray
    base_vel: np.ndarray


@dataclass(frozen=True)
class RewardContext:
    """Everything the reward terms read at the end of a step (leading axes as in
    :class:`TrackedState`).

    Attributes:
        sim, ref: the simulated and the reference state at the same time.
        actuator_force: actuator forces of the last physics step (N m).
        torque_limits: the actuators' torque limits (N m).
        action, previous_action: this step's and the previous step's clipped actions.
    """

    sim: TrackedState
    ref: TrackedState
    actuator_force: np.ndarray
    torque_limits: np.ndarray
    action: np.ndarray
    previous_action: np.ndarray


# ----- kernels ---------------------------------------------------------------------------------
def imitation(err: np.ndarray, weight: float, scale: float | None) -> np.ndarray:
    """``weight * exp(-err / scale²)``: ``weight`` at no error, towards 0 as it grows."""
    return weight * np.exp(-err / scale**2)


def penalty(err: np.ndarray, weight: float, scale: float | None) -> np.ndarray:
    """``-weight * err`` (``scale`` unused): 0 at no penalty, ``-weight`` at a penalty of 1."""
    return -weight * err


# ----- terms: raw errors and penalties, reducing the last axes ---------------------------------
def _mean_square(x: np.ndarray) -> np.ndarray:
    """Mean of ``x²`` over the last axis."""
    return np.einsum("...i,...i->...", x, x) / x.shape[-1]


def _square(x: np.ndarray) -> np.ndarray:
    """Sum of ``x²`` over the last axis."""
    return np.einsum("...i,...i->...", x, x)


def joint_pos(c: RewardContext) -> np.ndarray:
    """Serial-joint positions: mean squared error (rad²)."""
    return _mean_square(c.sim.serial_q - c.ref.serial_q)


def joint_vel(c: RewardContext) -> np.ndarray:
    """Serial-joint velocities: mean squared error ((rad/s)²)."""
    return _mean_square(c.sim.serial_v - c.ref.serial_v)


def feet_pos(c: RewardContext) -> np.ndarray:
    """Sole positions relative to the base: mean squared distance over the feet (m²).

    Relative, so that the term keeps rewarding foot placement when the base is off the
    reference path (``base_position`` scores that); in the world frame it vanished beyond 0.1 m.
    """
    feet = c.sim.feet - c.sim.base_pos[..., None, :]
    feet_ref = c.ref.feet - c.ref.base_pos[..., None, :]
    return _square(feet - feet_ref).sum(axis=-1) / feet.shape[-2]


def com(c: RewardContext) -> np.ndarray:
    """Centre of mass: squared distance (m²)."""
    return _square(c.sim.com - c.ref.com)


def base_orientation(c: RewardContext) -> np.ndarray:
    """Base orientation: squared rotation angle between the base and the reference's (rad²)."""
    dot = np.abs((c.sim.base_quat * c.ref.base_quat).sum(axis=-1))
    return (2.0 * np.arccos(np.minimum(1.0, dot))) ** 2


def base_height(c: RewardContext) -> np.ndarray:
    """Base height: squared error (m²)."""
    return (c.sim.base_pos[..., 2] - c.ref.base_pos[..., 2]) ** 2


def base_position(c: RewardContext) -> np.ndarray:
    """Base horizontal position: squared distance (m²)."""
    return _square(c.sim.base_pos[..., :2] - c.ref.base_pos[..., :2])


def base_velocity(c: RewardContext) -> np.ndarray:
    """Base horizontal velocity in the world frame: squared error ((m/s)²)."""
    return _square(c.sim.base_vel[..., :2] - c.ref.base_vel[..., :2])


def torque(c: RewardContext) -> np.ndarray:
    """Actuator effort: mean of (force / limit)², in [0, 1] below the limits."""
    return _mean_square(c.actuator_force / c.torque_limits)


def action_rate(c: RewardContext) -> np.ndarray:
    """Action smoothness: mean squared change of the action (at most 4 in [-1, 1])."""
    return _mean_square(c.action - c.previous_action)


#: a kernel: (error, weight, scale) -> weighted term
Kernel = Callable[[np.ndarray, float, float | None], np.ndarray]
#: the kernels by name
KERNELS: dict[str, Kernel] = {"imitation": imitation, "penalty": penalty}


@dataclass(frozen=True)
class RewardTermCfg:
    """One reward term: its error function, its kernel, its weight and its kernel width. An
    imitation term is ``weight * exp(-err / scale²)`` in [0, weight], a regularisation term
    ``-weight * penalty`` and has no scale. The function is code, not data: a configuration
    file holds the rest, and the function comes back from the default term."""

    #: the error or penalty of a step, one value per world
    func: Callable[[RewardContext], np.ndarray] = field(metadata=CODE)
    #: how the error is scored: ``"imitation"`` or ``"penalty"`` (:data:`KERNELS`)
    kernel: Literal["imitation", "penalty"]
    #: largest contribution of the term to the reward per step
    weight: float
    #: error at which an imitation term has fallen to ``weight / e`` (unit of the error's root);
    #: ``None`` for a regularisation term
    scale: float | None = None

    def __call__(self, c: RewardContext) -> np.ndarray:
        """The weighted term (one value per world)."""
        return KERNELS[self.kernel](self.func(c), self.weight, self.scale)


@dataclass(frozen=True)
class RewardsCfg:
    """The reward terms, in order: one field per term, its entry holding the error function,
    the kernel, the weight and the width, each with what it measures and why its values."""

    #: serial-joint positions against the reference (mean squared error, rad²): the imitated
    #: motion, with the base position the largest weight
    joint_pos: RewardTermCfg = RewardTermCfg(joint_pos, "imitation", 0.3, 0.15)
    #: serial-joint velocities (mean squared error, (rad/s)²): the motion's timing, a third of
    #: the position weight
    joint_vel: RewardTermCfg = RewardTermCfg(joint_vel, "imitation", 0.1, 2.0)
    #: sole positions relative to the base (mean squared distance over the feet, m²): foot
    #: placement; relative, so that it still scores the feet when the base is off the path
    feet_pos: RewardTermCfg = RewardTermCfg(feet_pos, "imitation", 0.2, 0.05)
    #: centre of mass position (squared distance, m²)
    com: RewardTermCfg = RewardTermCfg(com, "imitation", 0.1, 0.05)
    #: base orientation (squared rotation angle between base and reference base, rad²)
    base_orientation: RewardTermCfg = RewardTermCfg(base_orientation, "imitation", 0.15, 0.3)
    #: base height (squared error, m²)
    base_height: RewardTermCfg = RewardTermCfg(base_height, "imitation", 0.15, 0.05)
    #: base horizontal position (squared distance, m²): the integral of the speed error, so the
    #: term that holds the walking speed over a whole episode. Its scale is half the default
    #: off-path distance, so the term still grades a base near that termination; a wider,
    #: lighter term let slightly slow policies fall behind (docs/training.md)
    base_position: RewardTermCfg = RewardTermCfg(base_position, "imitation", 0.3, 0.25)
    #: base horizontal velocity, world frame (squared error, (m/s)²): the speed within the gait
    #: cycle, which the position term sees only once it has accumulated
    base_velocity: RewardTermCfg = RewardTermCfg(base_velocity, "imitation", 0.1, 0.25)
    #: actuator effort: mean of (actuator force / torque limit)², about 1 at the limits
    torque: RewardTermCfg = RewardTermCfg(torque, "penalty", 0.05)
    #: action smoothness: mean of (a_t - a_{t-1})² over the actions, at most 4
    action_rate: RewardTermCfg = RewardTermCfg(action_rate, "penalty", 0.05)


def reward_table(cfg: RewardsCfg) -> list[tuple[str, RewardTermCfg]]:
    """The terms of ``cfg`` by name, in order.

    Raises:
        ValueError: an unknown kernel, or an imitation term without a scale.
    """
    table = []
    for f in dataclasses.fields(cfg):
        term = getattr(cfg, f.name)
        if term.kernel not in KERNELS:
            raise ValueError(
                f"reward term {f.name!r}: unknown kernel {term.kernel!r}; the kernels: "
                f"{', '.join(KERNELS)}"
            )
        if term.kernel == "imitation" and not term.scale:
            raise ValueError(f"reward term {f.name!r} is an imitation term: give it a scale > 0")
        table.append((f.name, term))
    return table


def evaluate(table: list[tuple[str, RewardTermCfg]], c: RewardContext) -> dict[str, np.ndarray]:
    """Every weighted term of ``table`` on ``c``, by name (the reward is their sum)."""
    return {name: term(c) for name, term in table}
