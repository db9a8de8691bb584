"""Reward terms as a table: one error function per term, one kernel per entry.

Each term function computes a raw error or penalty from a :class:`RewardContext` (the
simulation's and the reference's :class:`TrackedState` and the actuator quantities), without
weights. :data:`TERMS` lists the terms in order with their kernel: :func:`imitation`
(``weight * exp(-err / scale²)`` on a squared error, in [0, weight]) or :func:`penalty`
(``-weight * penalty``). :func:`reward_table` pairs each term with its weight and scale from a
:class:`~parawalk.envs.config.RewardsCfg` (a field per term, same name), and :func:`evaluate`
gives every weighted term of a step, the reward being their sum.

Imitation terms use the serial joints for both models, so the two are scored alike.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from parawalk.envs.config import RewardsCfg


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

#: the reward terms, in order: name (also the :class:`RewardsCfg` field), error function, kernel
TERMS: tuple[tuple[str, Callable[[RewardContext], np.ndarray], Kernel], ...] = (
    ("joint_pos", joint_pos, imitation),
    ("joint_vel", joint_vel, imitation),
    ("feet_pos", feet_pos, imitation),
    ("com", com, imitation),
    ("base_orientation", base_orientation, imitation),
    ("base_height", base_height, imitation),
    ("base_position", base_position, imitation),
    ("base_velocity", base_velocity, imitation),
    ("torque", torque, penalty),
    ("action_rate", action_rate, penalty),
)


@dataclass(frozen=True)
class RewardEntry:
    """One row of the reward table: a term, its kernel and its weight and scale."""

    name: str
    function: Callable[[RewardContext], np.ndarray]
    kernel: Kernel
    weight: float
    scale: float | None

    def __call__(self, c: RewardContext) -> np.ndarray:
        """The weighted term (one value per world)."""
        return self.kernel(self.function(c), self.weight, self.scale)


def reward_table(cfg: RewardsCfg) -> list[RewardEntry]:
    """The entries of :data:`TERMS` with the weights and scales of ``cfg``.

    Raises:
        ValueError: an imitation term without a scale.
    """
    table = []
    for name, function, kernel in TERMS:
        term = getattr(cfg, name)
        if kernel is imitation and not term.scale:
            raise ValueError(f"reward term {name!r} is an imitation term: give it a scale > 0")
        table.append(RewardEntry(name, function, kernel, term.weight, term.scale))
    return table


def evaluate(table: list[RewardEntry], c: RewardContext) -> dict[str, np.ndarray]:
    """Every weighted term of ``table`` on ``c``, by name (the reward is their sum)."""
    return {entry.name: entry(c) for entry in table}
