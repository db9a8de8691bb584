"""Environments as both learners see them.

* :func:`make_env`: one Gymnasium environment of a run (:class:`~parawalk.training.config.RunCfg`:
  its ``env_id`` made with its task as ``config``).
* :class:`ObsNormalizer` and :class:`NormalizeObservation`: a *frozen* affine normalisation of the
  observations. The statistics are measured once, on rollouts of the reference gait, before any
  learning, and then never change: cloning, critic pretraining and PPO all see the same inputs
  (running statistics that drift during PPO are a known way to wreck a warm start), and the
  deployed policy embeds the same numbers.
* :func:`make_run_envs`: the normalised environments as a Gymnasium vector environment with
  same-step resets: the batched env (the registered vector entry point), or Gymnasium's vector env
  of single environments (in this process, or one process each). rsl-rl drives it through
  :class:`parawalk.training.rsl_rl_env.RslRlVecEnv`, Stable-Baselines3 through
  :class:`parawalk.training.sb3_runner.Sb3VecEnv`.
"""

from __future__ import annotations

import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from parawalk.envs.config import TaskCfg
from parawalk.envs.vector import vector_env
from parawalk.policies.networks import OBS_CLIP
from parawalk.training.config import RunCfg
from parawalk.utils.io import atomic_open

#: the observation group of ``info["observations"]`` that rsl-rl's critic reads
CRITIC_GROUP = "critic"


def make_env(run: RunCfg, task: TaskCfg | None = None, render_mode: str | None = None) -> gym.Env:
    """A fresh environment of the run: ``run.env_id`` with ``config=task`` (default the run's
    task; evaluation passes another model or noise), its time limit the task's horizon (the
    registered ``max_episode_steps`` is the default task's)."""
    task = run.task if task is None else task
    kwargs: dict[str, Any] = {"config": task, "max_episode_steps": task.max_episode_steps}
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    return gym.make(run.env_id, **kwargs)


def episode_steps(envs: gym.vector.VectorEnv) -> int:
    """Policy steps of an episode of the environments: the batched env's own
    ``max_episode_steps`` (the task's horizon, which ``gym.make_vec`` passes it while its spec
    keeps the registered one), else their Gymnasium spec's.

    Raises:
        ValueError: the environment id was registered without one.
    """
    own = getattr(envs.unwrapped, "max_episode_steps", None)
    if own is not None:
        return int(own)
    spec = envs.unwrapped.spec
    if spec is None or spec.max_episode_steps is None:
        spec = envs.get_attr("spec")[0] if hasattr(envs, "get_attr") else None
    if spec is None or spec.max_episode_steps is None:
        name = "the environment" if spec is None else spec.id
        raise ValueError(f"{name} has no max_episode_steps: register it with one")
    return int(spec.max_episode_steps)


def critic_observation(info: dict[str, Any]) -> np.ndarray | None:
    """The privileged critic observation of a step (``info["observations"]["critic"]``), if the
    environment provides one."""
    value = info.get("observations", {}).get(CRITIC_GROUP)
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
        """The normalised, clipped ``x`` (float32)."""
        return np.clip((x - self.mean) / self.std, -OBS_CLIP, OBS_CLIP).astype(np.float32)


def save_normalizers(path: str | Path, actor: ObsNormalizer, critic: ObsNormalizer | None) -> None:
    """Write the normalisers as a plain ``.npz`` (no pickle)."""
    arrays = {"actor_mean": actor.mean, "actor_std": actor.std}
    if critic is not None:
        arrays |= {"critic_mean": critic.mean, "critic_std": critic.std}
    with atomic_open(path, "wb") as f:
        np.savez(f, **arrays)


def load_normalizers(path: str | Path) -> tuple[ObsNormalizer, ObsNormalizer | None]:
    """The actor's and (if saved) the critic's normalisers written by :func:`save_normalizers`.

    Raises:
        FileNotFoundError: no file at ``path``.
        ValueError: an empty, truncated or damaged file (the message names it).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no observation normalisation at {path}")
    try:
        with np.load(path, allow_pickle=False) as data:
            actor = ObsNormalizer(data["actor_mean"], data["actor_std"])
            critic = (
                ObsNormalizer(data["critic_mean"], data["critic_std"])
                if "critic_mean" in data
                else None
            )
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
        reason = str(exc) or type(exc).__name__
        raise ValueError(
            f"{path}: truncated or damaged observation normalisation ({reason})"
        ) from exc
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
        """The normalised actor observation."""
        return self.actor_norm(observation)

    def _critic(self, info: dict[str, Any]) -> dict[str, Any]:
        value = critic_observation(info)
        if value is not None and self.critic_norm is not None:
            groups = {**info["observations"], CRITIC_GROUP: self.critic_norm(value)}
            info = {**info, "observations": groups}
        return info

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset; the observation and ``info``'s critic group normalised."""
        obs, info = super().reset(**kwargs)
        return obs, self._critic(info)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Step; the observation and ``info``'s critic group normalised."""
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, reward, terminated, truncated, self._critic(info)


class NormalizeVectorObservation(gym.vector.VectorWrapper):
    """Apply frozen :class:`ObsNormalizer` s to a vector env's observations: the returned ones,
    ``info``'s critic group and, for the worlds that ended, ``final_obs`` and ``final_info``'s."""

    def __init__(
        self,
        envs: gym.vector.VectorEnv,
        actor: ObsNormalizer,
        critic: ObsNormalizer | None = None,
    ) -> None:
        super().__init__(envs)
        self.actor_norm, self.critic_norm = actor, critic
        shape = envs.single_observation_space.shape
        self.single_observation_space = gym.spaces.Box(-OBS_CLIP, OBS_CLIP, shape, np.float32)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, envs.num_envs
        )

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        value = critic_observation(info)
        if value is not None and self.critic_norm is not None:
            info = {
                **info,
                "observations": {**info["observations"], CRITIC_GROUP: self.critic_norm(value)},
            }
        if "final_obs" in info:
            final = info["final_obs"].copy()
            for i in np.flatnonzero(info["_final_obs"]):
                final[i] = self.actor_norm(final[i])
            info = {**info, "final_obs": final, "final_info": self._info(info["final_info"])}
        return info

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset; observations normalised."""
        obs, info = self.env.reset(**kwargs)
        return self.actor_norm(obs), self._info(info)

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step; observations normalised."""
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        return self.actor_norm(obs), rewards, terminated, truncated, self._info(info)


def make_run_envs(
    run: RunCfg, actor: ObsNormalizer, critic: ObsNormalizer | None = None
) -> gym.vector.VectorEnv:
    """``run.train.num_envs`` normalised environments with same-step resets: with
    ``vector_env == "batched"`` the registered vector entry point (every world in one object,
    physics on ``physics_threads`` threads), else Gymnasium's vector env of single environments,
    in this process (``"sync"``) or one process each (``"async"``).

    Raises:
        ValueError: ``"batched"`` for an id registered without a vector entry point.
    """
    train, task = run.train, run.task
    if train.vector_env == "batched":
        if gym.spec(run.env_id).vector_entry_point is None:
            raise ValueError(
                f"{run.env_id} has no batched vector entry point: set train.vector_env to "
                "'sync' or 'async'"
            )
        envs = gym.make_vec(
            run.env_id,
            num_envs=train.num_envs,
            vectorization_mode="vector_entry_point",
            config=task,
            max_episode_steps=task.max_episode_steps,
            num_threads=train.physics_threads,
        )
        return NormalizeVectorObservation(envs, actor, critic)
    fns = [lambda: NormalizeObservation(make_env(run), actor, critic)] * train.num_envs
    return vector_env(fns, asynchronous=train.vector_env == "async")
