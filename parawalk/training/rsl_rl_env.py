"""rsl-rl's ``VecEnv`` contract over a Gymnasium vector environment.

:class:`RslRlVecEnv` wraps any Gymnasium vector env with ``AutoresetMode.SAME_STEP`` (the
walking environments in this process or one process each, normalised or not). Observations are
a ``TensorDict`` with the group ``policy`` (the environments' observation) and, when the
environments give it in ``info["observations"]["critic"]``, the privileged group ``critic``; an
environment that ends is reset in the same step; ``extras["time_outs"]`` flags truncations and
``extras["log"]`` holds the mean reward terms of the step, the largest closure violation and the
statistics of the episodes that ended.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from parawalk.training.envs import critic_observation


class RslRlVecEnv(VecEnv):
    """rsl-rl adapter over a Gymnasium vector env with ``AutoresetMode.SAME_STEP``.

    Actions are clipped to the action space (as Stable-Baselines3 does, so both learners act
    alike); the rewards the learner sees are scaled by ``reward_scale``, the logged returns are
    the raw ones.

    Attributes:
        num_envs, num_actions: batch size and action dimension.
        max_episode_length: policy steps of an episode, as given (the environments' Gymnasium
            ``max_episode_steps``).
        episode_length_buf: steps into the current episode of each env (int64 tensor).
        device: torch device of the returned tensors.
        cfg: the environments' configuration (rsl-rl's loggers record it), when given.
    """

    def __init__(
        self,
        envs: gym.vector.VectorEnv,
        max_episode_length: int,
        seed: int = 0,
        device: str | torch.device = "cpu",
        cfg: object = None,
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
        self.max_episode_length = int(max_episode_length)
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long, device=self.device)
        self._returns = np.zeros(self.num_envs)
        obs, info = envs.reset(seed=[seed + i for i in range(self.num_envs)])
        self._obs = self._pack(obs, info)

    def _pack(self, obs: np.ndarray, info: dict[str, Any]) -> TensorDict:
        groups = {"policy": torch.as_tensor(obs, dtype=torch.float32, device=self.device)}
        critic = critic_observation(info)
        if critic is not None:
            groups["critic"] = torch.as_tensor(critic, device=self.device)
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def get_observations(self) -> TensorDict:
        """The current observation groups (``policy``, and ``critic`` when provided)."""
        return self._obs

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        """Step every environment; observations, scaled rewards, dones (ended this step: the
        observation is then the next episode's first) and extras."""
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
        """Close the environments."""
        self.envs.close()
