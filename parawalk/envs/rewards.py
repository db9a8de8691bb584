"""Reward terms, one function each. Each returns the weighted term; the reward is their sum.

Imitation terms use the kernel ``weight * exp(-err / sigma²)`` on a squared error ``err``;
regularisation terms are ``-weight * penalty``.
"""

from __future__ import annotations

import numpy as np

from parawalk.envs.config import RewardConfig


def _kernel(err: float, weight: float, sigma: float) -> float:
    return float(weight * np.exp(-err / sigma**2))


def joint_pos(q: np.ndarray, q_ref: np.ndarray, cfg: RewardConfig) -> float:
    """Serial-joint positions: mean squared error (rad²)."""
    return _kernel(float(np.mean((q - q_ref) ** 2)), cfg.joint_pos_weight, cfg.joint_pos_sigma)


def joint_vel(v: np.ndarray, v_ref: np.ndarray, cfg: RewardConfig) -> float:
    """Serial-joint velocities: mean squared error ((rad/s)²)."""
    return _kernel(float(np.mean((v - v_ref) ** 2)), cfg.joint_vel_weight, cfg.joint_vel_sigma)


def feet_pos(feet: np.ndarray, feet_ref: np.ndarray, cfg: RewardConfig) -> float:
    """Sole positions relative to the base (2 x 3): mean squared distance over the two feet (m²).

    Relative, so that the term keeps rewarding foot placement when the base is off the
    reference path (``base_position`` scores that); in the world frame it vanished beyond 0.1 m.
    """
    err = float(np.mean(np.sum((feet - feet_ref) ** 2, axis=1)))
    return _kernel(err, cfg.feet_pos_weight, cfg.feet_pos_sigma)


def com(c: np.ndarray, c_ref: np.ndarray, cfg: RewardConfig) -> float:
    """Centre of mass: squared distance (m²)."""
    return _kernel(float(np.sum((c - c_ref) ** 2)), cfg.com_weight, cfg.com_sigma)


def base_orientation(quat: np.ndarray, quat_ref: np.ndarray, cfg: RewardConfig) -> float:
    """Base orientation (MuJoCo quaternions w, x, y, z): squared rotation angle (rad²)."""
    angle = 2.0 * np.arccos(min(1.0, abs(float(np.dot(quat, quat_ref)))))
    return _kernel(angle**2, cfg.base_orientation_weight, cfg.base_orientation_sigma)


def base_height(z: float, z_ref: float, cfg: RewardConfig) -> float:
    """Base height: squared error (m²)."""
    return _kernel((z - z_ref) ** 2, cfg.base_height_weight, cfg.base_height_sigma)


def base_position(xy: np.ndarray, xy_ref: np.ndarray, cfg: RewardConfig) -> float:
    """Base horizontal position: squared distance (m²)."""
    err = float(np.sum((xy - xy_ref) ** 2))
    return _kernel(err, cfg.base_position_weight, cfg.base_position_sigma)


def base_velocity(v_xy: np.ndarray, v_ref_xy: np.ndarray, cfg: RewardConfig) -> float:
    """Base horizontal velocity in the world frame: squared error ((m/s)²)."""
    err = float(np.sum((v_xy - v_ref_xy) ** 2))
    return _kernel(err, cfg.base_velocity_weight, cfg.base_velocity_sigma)


def torque(force: np.ndarray, limits: np.ndarray, cfg: RewardConfig) -> float:
    """Actuator effort: mean of (force / limit)², in [0, 1] below the limits."""
    return -cfg.torque_weight * float(np.mean((force / limits) ** 2))


def action_rate(action: np.ndarray, previous: np.ndarray, cfg: RewardConfig) -> float:
    """Action smoothness: mean squared change of the action (at most 4 in [-1, 1])."""
    return -cfg.action_rate_weight * float(np.mean((action - previous) ** 2))
