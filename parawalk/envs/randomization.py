"""Domain randomisation of the MuJoCo model, resampled at every reset.

:class:`ModelRandomizer` keeps the nominal values of the randomised fields and writes a fresh
sample into the model: sliding friction of the collision geoms (feet and floor), per-body mass and
inertia, per-actuator strength (PD gains and torque limit scaled together, so a feed-forward
torque sent as a target offset is scaled alike). Observation noise and action latency are applied
by the environment with the magnitudes given here (:func:`observation_noise`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from parawalk.envs.config import RandomizationCfg


@dataclass
class Sample:
    """One draw: what was written into the model, and the latency for the episode."""

    friction: float
    mass_scale: np.ndarray
    motor_strength: np.ndarray
    latency_steps: int


class ModelRandomizer:
    """Writes randomised physical parameters into ``model`` (restoring the nominal ones first)."""

    def __init__(self, model: mujoco.MjModel, cfg: RandomizationCfg) -> None:
        self.cfg = cfg
        self.collision_geoms = np.flatnonzero(model.geom_contype | model.geom_conaffinity)
        self._friction = model.geom_friction[:, 0].copy()
        self._mass = model.body_mass.copy()
        self._inertia = model.body_inertia.copy()
        self._gain = model.actuator_gainprm[:, 0].copy()
        self._bias = model.actuator_biasprm[:, 1:3].copy()
        self._force = model.actuator_forcerange.copy()

    def nominal(self, model: mujoco.MjModel) -> None:
        """Restore the nominal parameters."""
        model.geom_friction[:, 0] = self._friction
        model.body_mass[:] = self._mass
        model.body_inertia[:] = self._inertia
        model.actuator_gainprm[:, 0] = self._gain
        model.actuator_biasprm[:, 1:3] = self._bias
        model.actuator_forcerange[:] = self._force

    def sample(self, model: mujoco.MjModel, rng: np.random.Generator) -> Sample:
        """Draw and apply a sample (nominal values if randomisation is disabled)."""
        self.nominal(model)
        nu = model.nu
        if not self.cfg.enabled:
            return Sample(
                float(self._friction[self.collision_geoms].max()),
                np.ones(model.nbody),
                np.ones(nu),
                0,
            )
        c = self.cfg
        friction = float(rng.uniform(*c.friction_range))
        mass_scale = rng.uniform(*c.mass_scale_range, size=model.nbody)
        strength = rng.uniform(*c.motor_strength_range, size=nu)
        latency = int(rng.integers(0, c.max_latency_steps + 1))
        model.geom_friction[self.collision_geoms, 0] = friction
        model.body_mass[:] = self._mass * mass_scale
        model.body_inertia[:] = self._inertia * mass_scale[:, None]
        model.actuator_gainprm[:, 0] = self._gain * strength
        model.actuator_biasprm[:, 1:3] = self._bias * strength[:, None]
        model.actuator_forcerange[:] = self._force * strength[:, None]
        return Sample(friction, mass_scale, strength, latency)


def observation_noise(cfg: RandomizationCfg, terms: list[tuple[str, int]]) -> np.ndarray:
    """Half-widths of the uniform noise on the noisy observation terms, given as (field of
    ``cfg`` holding the term's half-width, size) in observation order; zero when disabled."""
    scale = cfg.obs_noise_scale if cfg.enabled else 0.0
    return scale * np.concatenate([np.full(n, getattr(cfg, name)) for name, n in terms])
