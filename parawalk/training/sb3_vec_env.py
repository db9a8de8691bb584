"""Stable-Baselines3's ``VecEnv`` contract over a Gymnasium vector environment.

:class:`Sb3VecEnv` lets SB3's PPO step any Gymnasium vector env with ``AutoresetMode.SAME_STEP``
(the batched walking env above all), as its ``DummyVecEnv`` steps single environments: it
scales the rewards the learner sees, and gives each world's info the keys SB3 reads, the raw
``episode`` return and length when an episode ends (as SB3's ``Monitor`` does), the
``terminal_observation`` and ``TimeLimit.truncated`` (for bootstrapping at the horizon).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv


class Sb3VecEnv(VecEnv):
    """SB3 adapter over a Gymnasium vector env with same-step resets.

    Args:
        envs: the vector env (its observations already normalised, if they are to be).
        reward_scale: factor of the rewards the learner sees; ``episode`` returns stay raw.
    """

    def __init__(self, envs: gym.vector.VectorEnv, reward_scale: float = 1.0) -> None:
        self.envs = envs  # before the base class, which asks it for its render mode
        super().__init__(envs.num_envs, envs.single_observation_space, envs.single_action_space)
        self.reward_scale = reward_scale
        self._actions: np.ndarray | None = None
        self._returns = np.zeros(self.num_envs)
        self._lengths = np.zeros(self.num_envs, dtype=int)
        self._start = time.time()

    def reset(self) -> np.ndarray:
        """Reset every world, with the seeds given to :meth:`seed` if any (then forgotten)."""
        seeds = list(self._seeds) if any(s is not None for s in self._seeds) else None
        obs, _ = self.envs.reset(seed=seeds)
        self._reset_seeds()
        self._returns[:] = 0.0
        self._lengths[:] = 0
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Keep the actions for :meth:`step_wait`."""
        self._actions = np.asarray(actions)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """Step every world: observations, scaled rewards, dones and one info per world."""
        obs, rewards, terminated, truncated, info = self.envs.step(self._actions)
        self._returns += rewards
        self._lengths += 1
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i] = {
                "episode": {
                    "r": float(self._returns[i]),
                    "l": int(self._lengths[i]),
                    "t": round(time.time() - self._start, 6),
                },
                "terminal_observation": info["final_obs"][i],
                "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
            }
        self._returns[dones] = 0.0
        self._lengths[dones] = 0
        return obs, (self.reward_scale * rewards).astype(np.float32), dones, infos

    def close(self) -> None:
        """Close the vector env."""
        self.envs.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The vector env's attribute, once per requested world."""
        return [getattr(self.envs, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Not supported: the worlds share one object."""
        raise NotImplementedError("the batched worlds share their attributes")

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> list:
        """Not supported: the worlds share one object."""
        raise NotImplementedError("the batched worlds share their methods")

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> Sequence[bool]:
        """No world is wrapped by a Gymnasium wrapper (SB3 asks for ``Monitor``)."""
        return [False] * len(self._get_indices(indices))
