"""Vectorised walking environments: Gymnasium vector envs and an rsl-rl ``VecEnv`` adapter.

* :func:`make_vector_env`: ``SyncVectorEnv`` or ``AsyncVectorEnv`` (one process per env) with
  same-step auto-reset, so the observation returned with ``terminated | truncated`` is already the
  first one of the next episode (the final one is in ``info["final_obs"]``).
* :class:`RslRlVecEnv`: rsl-rl's ``VecEnv`` contract over any such vector env (wrapped walking
  environments included, in this process or one process each). Observations are a
  ``TensorDict`` with groups ``policy`` and, when the environments put it in
  ``info["critic_obs"]``, ``critic`` (81: policy + privileged); an env that ends is reset in the
  same step; ``extras["time_outs"]`` flags truncations, ``extras["log"]`` holds the mean reward
  terms of the step, the largest closure violation and the statistics of the episodes that ended.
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


CRITIC_KEY = "critic_obs"
"""Key of the privileged critic observation in the environments' ``info``."""


class RslRlVecEnv(VecEnv):
    """rsl-rl adapter over a Gymnasium vector env with ``AutoresetMode.SAME_STEP``.

    Actions are clipped to the action space (as Stable-Baselines3 does, so both learners act
    alike). Build one with :meth:`walking` for plain walking environments.

    Attributes:
        num_envs, num_actions: batch size and action dimension (12).
        max_episode_length: policy steps of an episode (given, else the spec's
            ``max_episode_steps``, else 1000).
        episode_length_buf: steps into the current episode of each env (int64 tensor).
        device: torch device of the returned tensors.
        cfg: the :class:`~parawalk.envs.config.EnvConfig` of the environments, when given.
    """

    def __init__(
        self,
        envs: gym.vector.VectorEnv,
        seed: int = 0,
        device: str | torch.device = "cpu",
        cfg: Any = None,
        max_episode_length: int | None = None,
        reward_scale: float = 1.0,
    ) -> None:
        self.envs = envs
        self.reward_scale = reward_scale
        self.num_envs = envs.num_envs
        space = envs.single_action_space
        self.num_actions = int(np.prod(space.shape))
        self._low, self._high = space.low, space.high
        self.device = torch.device(device)
        self.cfg = cfg
        steps = max_episode_length or (envs.spec.max_episode_steps if envs.spec else None)
        self.max_episode_length = int(steps) if steps else 1000
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long, device=self.device)
        self._returns = np.zeros(self.num_envs)
        obs, info = envs.reset(seed=[seed + i for i in range(self.num_envs)])
        self._obs = self._pack(obs, info)

    @classmethod
    def walking(
        cls, num_envs: int, seed: int = 0, device: str | torch.device = "cpu", **env_kwargs: Any
    ) -> RslRlVecEnv:
        """``num_envs`` :class:`WalkEnv` (same keyword arguments) stepped in this process."""
        envs = make_vector_env(num_envs, **env_kwargs)
        cfg, dt = envs.get_attr("cfg")[0], envs.get_attr("dt")[0]
        steps = round(cfg.termination.max_episode_s / dt)
        return cls(envs, seed=seed, device=device, cfg=cfg, max_episode_length=steps)

    def _pack(self, obs: np.ndarray, info: dict[str, Any]) -> TensorDict:
        groups = {"policy": torch.as_tensor(obs, dtype=torch.float32, device=self.device)}
        if CRITIC_KEY in info:
            critic = np.asarray(info[CRITIC_KEY], dtype=np.float32)
            groups["critic"] = torch.as_tensor(critic, device=self.device)
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def get_observations(self) -> TensorDict:
        return self._obs

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        acts = np.clip(actions.detach().cpu().numpy(), self._low, self._high)
        obs, rewards, terminated, truncated, info = self.envs.step(acts)
        ended = terminated | truncated
        self._returns += rewards
        self.episode_length_buf += 1
        log = self._log(info)
        if ended.any():
            lengths = self.episode_length_buf.cpu().numpy()[ended]
            log["/episode/return"] = float(np.mean(self._returns[ended]))
            log["/episode/length"] = float(np.mean(lengths))
        self._returns[ended] = 0.0
        self.episode_length_buf[torch.as_tensor(ended)] = 0
        self._obs = self._pack(obs, info)
        extras = {
            "time_outs": torch.as_tensor(truncated & ~terminated, device=self.device),
            "log": log,
        }
        rewards_t = torch.as_tensor(
            self.reward_scale * rewards, dtype=torch.float32, device=self.device
        )
        return self._obs, rewards_t, torch.as_tensor(ended, device=self.device).long(), extras

    def _log(self, info: dict[str, Any]) -> dict[str, Any]:
        """Mean reward terms and largest closure violation of this step, over the running
        episodes (``info``) and those that just ended (``info["final_info"]``)."""
        terms: dict[str, list[float]] = {}
        closure: list[float] = []
        for src in (info, info.get("final_info", {})):
            reward_terms = src.get("reward_terms", {})
            for k, values in reward_terms.items():
                if not k.startswith("_"):
                    mask = reward_terms.get(f"_{k}", np.ones(len(values), bool))
                    terms.setdefault(k, []).extend(np.asarray(values)[mask])
            if "closure_pos" in src:
                mask = src.get("_closure_pos", np.ones(self.num_envs, bool))
                closure.extend(np.asarray(src["closure_pos"])[mask])
        log: dict[str, Any] = {f"/reward/{k}": float(np.mean(v)) for k, v in terms.items() if v}
        if closure:
            log["/closure/max_position_m"] = float(np.max(closure))
        return log

    def close(self) -> None:
        self.envs.close()
