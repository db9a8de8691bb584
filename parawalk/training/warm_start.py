"""Warm start of PPO from the reference (OCP) gait.

The walking environment's action is a residual on the reference's joint targets, so the expert
that tracks the reference is "zero plus a correction": the environment's ``reference_action()``
when it defines one (e.g. the feed-forward that makes the PD produce the reference torque), zero
otherwise. Warm-starting then does three things, each against a known cause of collapse when PPO
starts from a clone:

1. **Data on and around the reference.** Rollouts execute the expert plus Gaussian noise (so they
   drift off the reference and recover) and label every visited state with the expert's action.
2. **Frozen normalisation.** The observation statistics of these rollouts are fixed once and used
   by the clone, the critic and PPO alike (:class:`~parawalk.training.envs.ObsNormalizer`).
3. **Clone, critic and a small std.** The actor is regressed on the expert actions; the critic is
   regressed on discounted returns of the same rollouts (truncated episodes bootstrapped by the
   critic itself), so PPO's first advantages are meaningful instead of noise; the learners then
   start with a small action std (the ``"warm"`` preset's ``policy.init_log_std``, -2: about
   0.14, see :data:`parawalk.training.config.PRESETS`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from parawalk.policies.networks import mlp
from parawalk.training.config import RunCfg, TrainCfg
from parawalk.training.envs import ObsNormalizer, critic_observation, make_env


@dataclass
class Rollouts:
    """Transitions of reference-tracking episodes, concatenated.

    ``ends[k]`` is the index one past the last step of episode ``k``; ``terminated[k]`` tells a
    fall from a time limit; ``final_obs[k]``/``final_critic_obs[k]`` bootstrap truncated episodes.
    """

    obs: np.ndarray
    critic_obs: np.ndarray | None
    actions: np.ndarray
    rewards: np.ndarray
    ends: np.ndarray
    terminated: np.ndarray
    final_obs: np.ndarray
    final_critic_obs: np.ndarray | None

    def value_inputs(self, privileged: bool) -> tuple[np.ndarray, np.ndarray]:
        """Critic inputs of every step and of every episode's final state: the privileged
        observation if asked for and recorded, else the actor's."""
        if privileged and self.critic_obs is not None and self.final_critic_obs is not None:
            return self.critic_obs, self.final_critic_obs
        return self.obs, self.final_obs


def expert_action(env: gym.Env) -> np.ndarray:
    """The action that tracks the reference at the environment's current state."""
    reference = getattr(env.unwrapped, "reference_action", None)
    if callable(reference):
        return np.asarray(reference(), dtype=np.float32)
    return np.zeros(env.action_space.shape, dtype=np.float32)


def collect_reference_rollouts(
    run: RunCfg, episodes: int, action_noise: float, seed: int
) -> Rollouts:
    """Run the expert plus noise for ``episodes`` episodes of the run's environment; label
    states with the expert action."""
    env = make_env(run)
    rng = np.random.default_rng(seed)
    low, high = env.action_space.low, env.action_space.high
    obs, critic, actions, rewards, ends, terminated, final_obs, final_critic = (
        [] for _ in range(8)
    )
    for k in range(episodes):
        o, info = env.reset(seed=seed + k)
        while True:
            a = expert_action(env)
            obs.append(o)
            critic.append(critic_observation(info))
            actions.append(a)
            executed = np.clip(a + action_noise * rng.standard_normal(a.shape), low, high)
            o, r, term, trunc, info = env.step(executed.astype(np.float32))
            rewards.append(r)
            if term or trunc:
                ends.append(len(rewards))
                terminated.append(term)
                final_obs.append(o)
                final_critic.append(critic_observation(info))
                break
    env.close()
    has_critic = critic[0] is not None
    return Rollouts(
        obs=np.asarray(obs, dtype=np.float32),
        critic_obs=np.asarray(critic, dtype=np.float32) if has_critic else None,
        actions=np.asarray(actions, dtype=np.float32),
        rewards=np.asarray(rewards, dtype=np.float32),
        ends=np.asarray(ends),
        terminated=np.asarray(terminated, dtype=bool),
        final_obs=np.asarray(final_obs, dtype=np.float32),
        final_critic_obs=np.asarray(final_critic, dtype=np.float32) if has_critic else None,
    )


def fit_normalizers(rollouts: Rollouts) -> tuple[ObsNormalizer, ObsNormalizer | None]:
    """Frozen actor and critic normalisations from the reference rollouts."""
    critic = None if rollouts.critic_obs is None else ObsNormalizer.fit(rollouts.critic_obs)
    return ObsNormalizer.fit(rollouts.obs), critic


def _regress(
    net: nn.Module, x: np.ndarray, y: np.ndarray, epochs: int, batch: int, lr: float, seed: int
) -> float:
    """Minibatch Adam on the mean squared error; returns the final full-batch loss."""
    gen = torch.Generator().manual_seed(seed)
    xt, yt = torch.as_tensor(x), torch.as_tensor(y)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    for _ in range(epochs):
        for idx in torch.randperm(len(xt), generator=gen).split(batch):
            loss = ((net(xt[idx]) - yt[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        return float(((net(xt) - yt) ** 2).mean())


def behaviour_clone(
    rollouts: Rollouts, norm: ObsNormalizer, cfg: TrainCfg
) -> tuple[nn.Sequential, float]:
    """An actor MLP (normalised observation -> action) fitted to the expert; and its final MSE."""
    torch.manual_seed(cfg.seed)
    obs_dim, act_dim = rollouts.obs.shape[1], rollouts.actions.shape[1]
    net = mlp(obs_dim, cfg.policy.hidden, act_dim, cfg.policy.activation)
    w = cfg.warm
    loss = _regress(
        net, norm(rollouts.obs), rollouts.actions, w.bc_epochs, w.batch_size, w.lr, cfg.seed
    )
    return net, loss


def discounted_returns(rollouts: Rollouts, gamma: float, tail_values: np.ndarray) -> np.ndarray:
    """Per-step discounted returns; a truncated episode ``k`` continues with ``tail_values[k]``."""
    returns = np.zeros_like(rollouts.rewards)
    start = 0
    for k, end in enumerate(rollouts.ends):
        g = 0.0 if rollouts.terminated[k] else float(tail_values[k])
        for t in range(end - 1, start - 1, -1):
            g = float(rollouts.rewards[t]) + gamma * g
            returns[t] = g
        start = end
    return returns


def pretrain_critic(
    rollouts: Rollouts, norm: ObsNormalizer, cfg: TrainCfg, privileged: bool
) -> tuple[nn.Sequential, float]:
    """A critic MLP fitted to the discounted returns of the reference rollouts (rewards scaled
    by ``cfg.ppo.reward_scale``, as the learner sees them); and its MSE.

    Truncated episodes first continue with the stationary value ``mean reward / (1 - gamma)``,
    then with the fitted critic's value of their final state (one refit). ``privileged``: the
    critic reads the privileged observation (``norm`` must then be its normaliser).
    """
    torch.manual_seed(cfg.seed + 1)
    ppo = cfg.ppo
    rollouts = dataclasses.replace(rollouts, rewards=ppo.reward_scale * rollouts.rewards)
    x, x_final = (norm(v) for v in rollouts.value_inputs(privileged))
    net = mlp(x.shape[1], cfg.policy.hidden, 1, cfg.policy.activation)
    w = cfg.warm
    tail = np.full(len(rollouts.ends), rollouts.rewards.mean() / (1.0 - ppo.gamma))
    loss = 0.0
    for round_ in range(2):
        targets = discounted_returns(rollouts, ppo.gamma, tail)[:, None]
        epochs = w.critic_epochs if round_ == 0 else max(1, w.critic_epochs // 2)
        loss = _regress(net, x, targets, epochs, w.batch_size, w.lr, cfg.seed + round_)
        with torch.no_grad():
            tail = net(torch.as_tensor(x_final))[:, 0].numpy()
    return net, loss
