"""Stable-Baselines3 PPO on the walking environment.

SB3 steps the run's vector env (:func:`parawalk.training.envs.make_run_envs`: the batched
worlds by default, or Gymnasium's vector env of single environments) through
:class:`~parawalk.training.sb3_vec_env.Sb3VecEnv`; observations go through the run's frozen
normalisation. Checkpoints hold the policy and
optimiser ``state_dict``\\ s and the counters, not SB3's zip (whose data part is unpickled on load).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from parawalk.policies.networks import ACTIVATIONS, copy_linear_weights, linear_layers, mlp
from parawalk.training.config import RunCfg
from parawalk.training.envs import ObsNormalizer, make_run_envs


class Sb3Runner:
    """PPO from ``stable_baselines3`` driven by a :class:`~parawalk.training.config.RunCfg` (the
    SB3 critic sees the actor's observation: SB3's ``MlpPolicy`` has no privileged critic
    input, and its one optimiser has no critic rate of its own)."""

    def __init__(
        self,
        run: RunCfg,
        run_dir: Path,
        actor_norm: ObsNormalizer,
        critic_norm: ObsNormalizer | None,
    ) -> None:
        from stable_baselines3 import PPO

        from parawalk.training.sb3_vec_env import Sb3VecEnv

        self.cfg = cfg = run.train
        ppo, policy = cfg.ppo, cfg.policy
        venv = Sb3VecEnv(make_run_envs(run, actor_norm), ppo.reward_scale)
        venv.seed(cfg.seed)
        self.action_space = venv.action_space
        policy_kwargs = {
            "net_arch": {"pi": list(policy.hidden), "vf": list(policy.hidden)},
            "activation_fn": ACTIVATIONS[policy.activation],
            "log_std_init": policy.init_log_std,
        }
        self.model = PPO(
            "MlpPolicy",
            venv,
            learning_rate=ppo.lr,
            n_steps=ppo.n_steps,
            batch_size=max(1, cfg.batch_size // ppo.num_mini_batches),
            n_epochs=ppo.n_epochs,
            gamma=ppo.gamma,
            gae_lambda=ppo.gae_lambda,
            clip_range=ppo.clip_range,
            ent_coef=ppo.entropy_coef,
            target_kl=ppo.desired_kl,
            policy_kwargs=policy_kwargs,
            tensorboard_log=str(run_dir / "tb"),
            seed=cfg.seed,
            device=cfg.device,
            verbose=0,
        )
        self.iterations = 0

    @property
    def env_steps(self) -> int:
        """Environment steps taken so far."""
        return int(self.model.num_timesteps)

    def _critic_layers(self) -> list[nn.Linear]:
        policy = self.model.policy
        return [*linear_layers(policy.mlp_extractor.value_net), policy.value_net]

    def actor_layers(self) -> list[nn.Linear]:
        """Linear layers of the actor's mean, in forward order."""
        policy = self.model.policy
        return [*linear_layers(policy.mlp_extractor.policy_net), policy.action_net]

    def warm_start(self, actor: dict[str, torch.Tensor], critic: dict[str, torch.Tensor]) -> None:
        """Copy a cloned actor MLP and a pretrained critic MLP into SB3's policy."""
        obs_dim = self.model.observation_space.shape[0]
        act_dim = self.action_space.shape[0]
        for sd, dst, out in (
            (actor, self.actor_layers(), act_dim),
            (critic, self._critic_layers(), 1),
        ):
            src = mlp(obs_dim, self.cfg.policy.hidden, out, self.cfg.policy.activation)
            src.load_state_dict(sd)
            copy_linear_weights(linear_layers(src), dst)

    def state(self) -> dict[str, Any]:
        """Policy, optimiser and counters, for a checkpoint."""
        return {
            "policy": self.model.policy.state_dict(),
            "optimizer": self.model.policy.optimizer.state_dict(),
            "num_timesteps": self.env_steps,
            "n_updates": int(self.model._n_updates),
            "iterations": self.iterations,
        }

    def load_state(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state`."""
        self.model.policy.load_state_dict(state["policy"])
        self.model.policy.optimizer.load_state_dict(state["optimizer"])
        self.model.num_timesteps = int(state["num_timesteps"])
        self.model._n_updates = int(state["n_updates"])
        self.iterations = int(state["iterations"])

    def episode_stats(self) -> tuple[float, float]:
        """Mean raw return and length of the recent training episodes (NaN if none ended)."""
        episodes = list(self.model.ep_info_buffer or [])
        if not episodes:
            return math.nan, math.nan
        return float(np.mean([e["r"] for e in episodes])), float(
            np.mean([e["l"] for e in episodes])
        )

    def learn(self, on_checkpoint: Callable[[], None], progress: Any) -> None:
        """Train to ``steps``; ``on_checkpoint()`` every ``checkpoint_every`` iterations and at
        the end."""
        from stable_baselines3.common.callbacks import BaseCallback

        runner = self

        class Checkpointing(BaseCallback):
            """Counts iterations; checkpoints after every ``checkpoint_every``-th update."""

            first = True

            def _on_step(self) -> bool:
                return True

            def _on_rollout_start(self) -> None:
                # Called after the previous iteration's update, when the state is consistent.
                if not self.first:
                    runner.iterations += 1
                    if runner.iterations % runner.cfg.checkpoint_every == 0:
                        on_checkpoint()
                self.first = False
                progress.n = min(runner.env_steps, runner.cfg.trained_steps)
                progress.refresh()

        remaining = self.cfg.steps - self.env_steps
        if remaining > 0:
            self.model.learn(
                total_timesteps=remaining,
                callback=Checkpointing(),
                reset_num_timesteps=False,
                tb_log_name="sb3",
            )
            self.iterations += 1
        on_checkpoint()
        progress.n = min(self.env_steps, self.cfg.trained_steps)
        progress.refresh()

    def close(self) -> None:
        """Close the environments."""
        self.model.get_env().close()
