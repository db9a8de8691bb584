"""Environments as both learners see them.

* :func:`make_env`: one Gymnasium environment of a :class:`~parawalk.training.config.TrainConfig`.
* :class:`ObsNormalizer` and :class:`NormalizeObservation`: a *frozen* affine normalisation of the
  observations. The statistics are measured once, on rollouts of the reference gait, before any
  learning, and then never change: cloning, critic pretraining and PPO all see the same inputs
  (running statistics that drift during PPO are a known way to wreck a warm start), and the
  deployed policy embeds the same numbers.
* :func:`make_vector_env` and :class:`RslVecEnv`: the rsl-rl ``VecEnv`` contract over a
  Gymnasium vector environment (in one process, or one process per environment) with same-step
  resets, exposing the privileged critic observation as the ``critic`` group when the
  environment provides one.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from parawalk.policies.networks import OBS_CLIP
from parawalk.training.config import TrainConfig

CRITIC_KEY = "critic_obs"
"""Key of the privileged critic observation in the environments' ``info``."""


def make_env(cfg: TrainConfig, render_mode: str | None = None, **overrides: Any) -> gym.Env:
    """A fresh environment of the run (``overrides`` replace keyword arguments, e.g. actuation)."""
    if cfg.env_id.startswith("parawalk/"):
        import parawalk.envs  # noqa: F401  (registers the parawalk environments)
    kwargs = {**cfg.make_env_kwargs(), **overrides}
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    return gym.make(cfg.env_id, **kwargs)


def critic_observation(info: dict[str, Any]) -> np.ndarray | None:
    """The privileged critic observation of one step, if the environment provides one."""
    value = info.get(CRITIC_KEY)
    return None if value is None else np.asarray(value, dtype=np.float32)


@dataclass
class ObsNormalizer:
    """Frozen per-dimension affine normalisation ``clip((x - mean) / std, +-OBS_CLIP)``."""

    mean: np.ndarray
    std: np.ndarray

    @classmethod
    def fit(cls, samples: np.ndarray, min_std: float = 1e-2) -> ObsNormalizer:
        """Statistics of ``samples`` (n x dim); near-constant dimensions get ``min_std``."""
        samples = np.asarray(samples, dtype=np.float64)
        return cls(
            samples.mean(0).astype(np.float32),
            np.maximum(samples.std(0), min_std).astype(np.float32),
        )

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.clip((x - self.mean) / self.std, -OBS_CLIP, OBS_CLIP).astype(np.float32)


def save_normalizers(path: str | Path, actor: ObsNormalizer, critic: ObsNormalizer | None) -> None:
    """Write the normalisers as a plain ``.npz`` (no pickle)."""
    from parawalk.training.checkpoints import atomic_open

    arrays = {"actor_mean": actor.mean, "actor_std": actor.std}
    if critic is not None:
        arrays |= {"critic_mean": critic.mean, "critic_std": critic.std}
    with atomic_open(path, "wb") as f:
        np.savez(f, **arrays)


def load_normalizers(path: str | Path) -> tuple[ObsNormalizer, ObsNormalizer | None]:
    with np.load(path, allow_pickle=False) as data:
        actor = ObsNormalizer(data["actor_mean"], data["actor_std"])
        critic = (
            ObsNormalizer(data["critic_mean"], data["critic_std"])
            if "critic_mean" in data
            else None
        )
    return actor, critic


class NormalizeObservation(gym.ObservationWrapper):
    """Apply a frozen :class:`ObsNormalizer` to the observations (and to ``info``'s critic one)."""

    def __init__(
        self, env: gym.Env, actor: ObsNormalizer, critic: ObsNormalizer | None = None
    ) -> None:
        super().__init__(env)
        self.actor_norm, self.critic_norm = actor, critic
        shape = env.observation_space.shape
        self.observation_space = gym.spaces.Box(-OBS_CLIP, OBS_CLIP, shape, np.float32)

    def observation(self, observation: np.ndarray) -> np.ndarray:
        return self.actor_norm(observation)

    def _critic(self, info: dict[str, Any]) -> dict[str, Any]:
        value = critic_observation(info)
        if value is not None and self.critic_norm is not None:
            info = {**info, CRITIC_KEY: self.critic_norm(value)}
        return info

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = super().reset(**kwargs)
        return obs, self._critic(info)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, reward, terminated, truncated, self._critic(info)


def make_vector_env(
    cfg: TrainConfig, actor: ObsNormalizer, critic: ObsNormalizer | None = None
) -> gym.vector.VectorEnv:
    """``cfg.num_envs`` normalised environments with same-step resets, in this process or, with
    ``cfg.vector_env == "async"``, one process each (for machines with many cores)."""
    fns = [lambda: NormalizeObservation(make_env(cfg), actor, critic)] * cfg.num_envs
    cls = gym.vector.AsyncVectorEnv if cfg.vector_env == "async" else gym.vector.SyncVectorEnv
    return cls(fns, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)


class RslVecEnv:
    """rsl-rl ``VecEnv`` over a Gymnasium vector environment with same-step resets.

    Observations come as a TensorDict with the group ``policy`` and, when the environments put a
    privileged observation in ``info["critic_obs"]``, the group ``critic``. An environment that
    ends is reset in the same step (rsl-rl expects the new episode's observation at once), and
    truncations are reported in ``extras["time_outs"]`` so that PPO bootstraps them. Actions are
    clipped to the action space, as Stable-Baselines3 does, so both learners act alike.
    """

    def __init__(self, envs: gym.vector.VectorEnv, seed: int, device: str = "cpu") -> None:
        import torch

        self.envs = envs
        self.num_envs = envs.num_envs
        self.device = device
        self.cfg: dict[str, Any] = {}
        space = envs.single_action_space
        self.num_actions = int(np.prod(space.shape))
        self._low, self._high = space.low, space.high
        spec = envs.spec
        steps = spec.max_episode_steps if spec is not None else None
        self.max_episode_length = int(steps) if steps else 1000
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long, device=device)
        obs, info = envs.reset(seed=[seed + i for i in range(self.num_envs)])
        self._obs = self._pack(obs, info)

    def _pack(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        import torch
        from tensordict import TensorDict

        groups = {"policy": torch.as_tensor(obs, dtype=torch.float32, device=self.device)}
        if CRITIC_KEY in info:
            critic = np.asarray(info[CRITIC_KEY], dtype=np.float32)
            groups["critic"] = torch.as_tensor(critic, device=self.device)
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def get_observations(self) -> Any:
        return self._obs

    def step(self, actions: Any) -> tuple[Any, Any, Any, dict[str, Any]]:
        import torch

        acts = np.clip(actions.detach().cpu().numpy(), self._low, self._high)
        obs, rewards, terminated, truncated, info = self.envs.step(acts)
        dones = torch.as_tensor(terminated | truncated, device=self.device)
        self.episode_length_buf += 1
        self.episode_length_buf[dones] = 0
        self._obs = self._pack(obs, info)
        time_outs = torch.as_tensor(truncated & ~terminated, device=self.device)
        rewards_t = torch.as_tensor(rewards, dtype=torch.float32, device=self.device)
        return self._obs, rewards_t, dones.long(), {"time_outs": time_outs, "log": {}}

    def close(self) -> None:
        self.envs.close()
