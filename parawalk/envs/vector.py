"""Vectorised walking environments: Gymnasium vector envs and an rsl-rl ``VecEnv`` adapter.

* :func:`make_vector_env`: ``SyncVectorEnv`` or ``AsyncVectorEnv`` (one process per env) with
  same-step auto-reset, so the observation returned with ``terminated | truncated`` is already the
  first one of the next episode (the final one is in ``info["final_obs"]``).
* :class:`RslRlVecEnv`: rsl-rl's ``VecEnv`` contract over :class:`~parawalk.envs.walk_env.WalkEnv`
  instances stepped in this process. Observations are a ``TensorDict`` with groups ``policy``
  (45) and ``critic`` (79: policy + privileged); each env resets itself in the step that ends its
  episode; ``extras["time_outs"]`` flags truncations, ``extras["log"]`` holds the mean reward
  terms of the step and the episode statistics of the episodes that ended.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from parawalk.envs.walk_env import WalkEnv


def make_vector_env(
    num_envs: int, asynchronous: bool = False, seed: int | None = None, **env_kwargs: Any
) -> gym.vector.VectorEnv:
    """``num_envs`` walking environments (``env_kwargs`` as for :class:`WalkEnv`) in a Gymnasium
    vector env with ``AutoresetMode.SAME_STEP``; seeded with ``seed + i`` if ``seed`` is given."""
    fns = [lambda: WalkEnv(**env_kwargs) for _ in range(num_envs)]
    cls = gym.vector.AsyncVectorEnv if asynchronous else gym.vector.SyncVectorEnv
    envs = cls(fns, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)
    if seed is not None:
        envs.reset(seed=[seed + i for i in range(num_envs)])
    return envs


class RslRlVecEnv(VecEnv):
    """rsl-rl adapter over ``num_envs`` :class:`WalkEnv` (same keyword arguments).

    Attributes:
        num_envs, num_actions: batch size and action dimension (12).
        max_episode_length: policy steps of ``max_episode_s``.
        episode_length_buf: steps into the current episode of each env (int64 tensor).
        device: torch device of the returned tensors.
        cfg: the :class:`~parawalk.envs.config.EnvConfig` of the environments.
    """

    def __init__(
        self, num_envs: int, seed: int = 0, device: str | torch.device = "cpu", **env_kwargs: Any
    ) -> None:
        env_kwargs = {k: v for k, v in env_kwargs.items() if k != "privileged"}
        self.envs = [WalkEnv(**env_kwargs) for _ in range(num_envs)]
        first = self.envs[0]
        self.num_envs = num_envs
        self.num_actions = int(first.action_space.shape[0])
        self.max_episode_length = int(round(first.cfg.termination.max_episode_s / first.dt))
        self.device = torch.device(device)
        self.cfg = first.cfg
        self.episode_length_buf = torch.zeros(num_envs, dtype=torch.long, device=self.device)
        self._returns = np.zeros(num_envs)
        resets = [env.reset(seed=seed + i) for i, env in enumerate(self.envs)]
        self._obs = np.array([obs for obs, _ in resets], np.float32)
        self._critic = np.array([info["critic_obs"] for _, info in resets], np.float32)

    def _pack(self) -> TensorDict:
        return TensorDict(
            {
                "policy": torch.as_tensor(self._obs, device=self.device).clone(),
                "critic": torch.as_tensor(self._critic, device=self.device).clone(),
            },
            batch_size=[self.num_envs],
            device=self.device,
        )

    def get_observations(self) -> TensorDict:
        return self._pack()

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        acts = actions.detach().cpu().numpy().astype(float)
        rewards = np.zeros(self.num_envs, np.float32)
        dones = np.zeros(self.num_envs, bool)
        time_outs = np.zeros(self.num_envs, bool)
        terms: dict[str, float] = {}
        ended_returns, ended_lengths = [], []
        closure = 0.0
        for i, env in enumerate(self.envs):
            obs, rew, term, trunc, info = env.step(acts[i])
            rewards[i] = rew
            self._returns[i] += rew
            for k, val in info["reward_terms"].items():
                terms[k] = terms.get(k, 0.0) + val / self.num_envs
            closure = max(closure, info["closure_pos"])
            self.episode_length_buf[i] += 1
            if term or trunc:
                dones[i], time_outs[i] = True, trunc and not term
                ended_returns.append(self._returns[i])
                ended_lengths.append(int(self.episode_length_buf[i]))
                self._returns[i] = 0.0
                self.episode_length_buf[i] = 0
                obs, info = env.reset()
            self._obs[i], self._critic[i] = obs, info["critic_obs"]
        log: dict[str, Any] = {f"/reward/{k}": v for k, v in terms.items()}
        log["/closure/max_position_m"] = closure
        if ended_returns:
            log["/episode/return"] = float(np.mean(ended_returns))
            log["/episode/length"] = float(np.mean(ended_lengths))
        extras = {"time_outs": torch.as_tensor(time_outs, device=self.device), "log": log}
        return (
            self._pack(),
            torch.as_tensor(rewards, device=self.device),
            torch.as_tensor(dones, device=self.device),
            extras,
        )

    def close(self) -> None:
        for env in self.envs:
            env.close()
