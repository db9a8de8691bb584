"""Vectorised walking environments: Gymnasium vector envs, SB3 VecEnvs and the rsl-rl adapter."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from parawalk.envs.config import TaskCfg, TerminationCfg
from parawalk.envs.vector import make_vector_env
from parawalk.envs.walk_env import WalkEnv

SHORT = TaskCfg(termination=TerminationCfg(max_episode_s=0.1))  # 5 policy steps


def sizes(env: WalkEnv) -> tuple[int, int, int]:
    """Actions, policy and critic observation sizes of a walking environment."""
    critic = env.observation_index("feet_contact_forces", "critic").stop
    return env.action_space.shape[0], env.observation_space.shape[0], critic


_ENV = WalkEnv(gait="standing", config=SHORT)
NU, POLICY, CRITIC = sizes(_ENV)
LAST_ACTION = _ENV.observation_index("last_action")
_ENV.close()


@pytest.mark.parametrize("asynchronous", [False, True])
def test_gymnasium_vector_env_resets_in_the_same_step(asynchronous: bool) -> None:
    envs = make_vector_env(2, asynchronous=asynchronous, seed=0, gait="standing", config=SHORT)
    try:
        obs, _ = envs.reset(seed=0)
        assert obs.shape == (2, POLICY)
        for _ in range(4):
            *_, terminated, truncated, _ = envs.step(np.zeros((2, NU)))
            assert not (terminated | truncated).any()
        obs, rewards, terminated, truncated, info = envs.step(np.zeros((2, NU)))
        assert rewards.shape == (2,)
        assert truncated.all() and not terminated.any()
        assert "final_obs" in info and info["final_obs"][0].shape == (POLICY,)
        assert np.allclose(obs[:, LAST_ACTION], 0.0)  # a fresh episode: previous action is zero
        obs, *_ = envs.step(np.zeros((2, NU)))
        assert np.all(np.isfinite(obs))
    finally:
        envs.close()


def test_sb3_vec_env_and_ppo_step() -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    vec = make_vec_env(lambda: WalkEnv(actuation="simplified", gait="standing"), n_envs=2, seed=0)
    obs = vec.reset()
    assert obs.shape == (2, POLICY)
    obs, rewards, dones, infos = vec.step(np.zeros((2, NU)))
    assert rewards.shape == (2,) and "reward_terms" in infos[0]
    PPO("MlpPolicy", vec, n_steps=16, batch_size=32, n_epochs=1, seed=0).learn(32)
    vec.close()


def test_rsl_rl_adapter_contract() -> None:
    from rsl_rl.env import VecEnv

    from parawalk.training.rsl_rl_env import RslRlVecEnv

    envs = make_vector_env(3, gait="standing", config=SHORT)
    env = RslRlVecEnv(envs, SHORT.max_episode_steps, seed=0, cfg=SHORT)
    assert isinstance(env, VecEnv)
    assert env.num_envs == 3 and env.num_actions == NU and env.max_episode_length == 5
    assert env.device == torch.device("cpu") and env.cfg is SHORT
    obs = env.get_observations()
    assert obs["policy"].shape == (3, POLICY)
    assert obs["critic"].shape == (3, CRITIC)
    assert torch.equal(obs["critic"][:, :POLICY], obs["policy"])
    for step in range(5):
        obs, rewards, dones, extras = env.step(torch.zeros(3, NU))
        assert rewards.shape == (3,) and dones.shape == (3,)
        assert env.episode_length_buf.tolist() == ([step + 1] * 3 if step < 4 else [0] * 3)
    assert dones.all() and extras["time_outs"].all()
    assert extras["log"]["/episode/length"] == 5.0
    assert "/reward/joint_pos" in extras["log"] and "/closure/max_position_m" in extras["log"]
    assert torch.allclose(obs["policy"][:, LAST_ACTION], torch.zeros(3, NU))
    env.close()


def test_rsl_rl_adapter_scales_the_learners_rewards_only() -> None:
    from parawalk.training.rsl_rl_env import RslRlVecEnv

    steps = SHORT.max_episode_steps
    raw = RslRlVecEnv(make_vector_env(2, gait="standing", config=SHORT), steps, seed=0)
    scaled = RslRlVecEnv(
        make_vector_env(2, gait="standing", config=SHORT), steps, seed=0, reward_scale=0.1
    )
    for _ in range(5):
        _, r_raw, _, log_raw = raw.step(torch.zeros(2, NU))
        _, r_scaled, _, log_scaled = scaled.step(torch.zeros(2, NU))
        assert torch.allclose(r_scaled, 0.1 * r_raw, atol=1e-6)
    returns = log_raw["log"]["/episode/return"], log_scaled["log"]["/episode/return"]
    assert returns[0] == pytest.approx(returns[1]) and returns[0] > 1.0  # logged raw
    raw.close()
    scaled.close()


def test_training_envs_take_their_time_limit_from_the_task() -> None:
    """A run's environments are cut at its task's horizon, which rsl-rl is told."""
    from parawalk.training.config import RunCfg
    from parawalk.training.envs import episode_steps, make_env

    run = RunCfg(task=TaskCfg(gait="standing", termination=TerminationCfg(max_episode_s=20.0)))
    env = make_env(run)
    assert env.spec.max_episode_steps == 1000
    env.close()
    envs = make_vector_env(1, gait="standing")  # WalkEnv itself: no Gymnasium spec
    with pytest.raises(ValueError, match="max_episode_steps"):
        episode_steps(envs)
    envs.close()
    # the batched env: its own horizon, not its spec's registered one (500)
    from parawalk.training.envs import ObsNormalizer, make_run_envs

    for kind in ("batched", "sync"):
        short = dataclasses.replace(run.train, num_envs=2, vector_env=kind)
        short_run = dataclasses.replace(run, task=SHORT, train=short)
        size = _ENV.observation_space.shape[0]
        norm = ObsNormalizer(np.zeros(size, np.float32), np.ones(size, np.float32))
        envs = make_run_envs(short_run, norm)
        assert episode_steps(envs) == SHORT.max_episode_steps == 5, kind
        envs.close()
