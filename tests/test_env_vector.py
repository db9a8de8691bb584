"""Vectorised walking environments: Gymnasium vector envs, SB3 VecEnvs and the rsl-rl adapter."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from parawalk.envs.config import EnvConfig, TerminationConfig
from parawalk.envs.vector import RslRlVecEnv, make_vector_env
from parawalk.envs.walk_env import POLICY_OBS, PRIVILEGED_OBS, WalkEnv

SHORT = EnvConfig(termination=TerminationConfig(max_episode_s=0.1))  # 5 policy steps


@pytest.mark.parametrize("asynchronous", [False, True])
def test_gymnasium_vector_env_resets_in_the_same_step(asynchronous: bool) -> None:
    envs = make_vector_env(2, asynchronous=asynchronous, seed=0, gait="standing", config=SHORT)
    try:
        obs, _ = envs.reset(seed=0)
        assert obs.shape == (2, POLICY_OBS)
        for _ in range(4):
            *_, terminated, truncated, _ = envs.step(np.zeros((2, 12)))
            assert not (terminated | truncated).any()
        obs, rewards, terminated, truncated, info = envs.step(np.zeros((2, 12)))
        assert rewards.shape == (2,)
        assert truncated.all() and not terminated.any()
        assert "final_obs" in info and info["final_obs"][0].shape == (POLICY_OBS,)
        assert np.allclose(obs[:, 30:42], 0.0)  # a fresh episode: previous action is zero
        obs, *_ = envs.step(np.zeros((2, 12)))
        assert np.all(np.isfinite(obs))
    finally:
        envs.close()


def test_sb3_vec_env_and_ppo_step() -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    vec = make_vec_env(lambda: WalkEnv(actuation="simplified", gait="standing"), n_envs=2, seed=0)
    obs = vec.reset()
    assert obs.shape == (2, POLICY_OBS)
    obs, rewards, dones, infos = vec.step(np.zeros((2, 12)))
    assert rewards.shape == (2,) and "reward_terms" in infos[0]
    PPO("MlpPolicy", vec, n_steps=16, batch_size=32, n_epochs=1, seed=0).learn(32)
    vec.close()


def test_rsl_rl_adapter_contract() -> None:
    from rsl_rl.env import VecEnv

    env = RslRlVecEnv.walking(3, seed=0, gait="standing", config=SHORT)
    assert isinstance(env, VecEnv)
    assert env.num_envs == 3 and env.num_actions == 12 and env.max_episode_length == 5
    assert env.device == torch.device("cpu") and env.cfg is not None
    obs = env.get_observations()
    assert obs["policy"].shape == (3, POLICY_OBS)
    assert obs["critic"].shape == (3, POLICY_OBS + PRIVILEGED_OBS)
    assert torch.equal(obs["critic"][:, :POLICY_OBS], obs["policy"])
    for step in range(5):
        obs, rewards, dones, extras = env.step(torch.zeros(3, 12))
        assert rewards.shape == (3,) and dones.shape == (3,)
        assert env.episode_length_buf.tolist() == ([step + 1] * 3 if step < 4 else [0] * 3)
    assert dones.all() and extras["time_outs"].all()
    assert extras["log"]["/episode/length"] == 5.0
    assert "/reward/joint_pos" in extras["log"] and "/closure/max_position_m" in extras["log"]
    assert torch.allclose(obs["policy"][:, 30:42], torch.zeros(3, 12))
    env.close()


def test_rsl_rl_adapter_scales_the_learners_rewards_only() -> None:
    raw = RslRlVecEnv(make_vector_env(2, gait="standing", config=SHORT), seed=0)
    scaled = RslRlVecEnv(
        make_vector_env(2, gait="standing", config=SHORT), seed=0, reward_scale=0.1
    )
    for _ in range(5):
        _, r_raw, _, log_raw = raw.step(torch.zeros(2, 12))
        _, r_scaled, _, log_scaled = scaled.step(torch.zeros(2, 12))
        assert torch.allclose(r_scaled, 0.1 * r_raw, atol=1e-6)
    returns = log_raw["log"]["/episode/return"], log_scaled["log"]["/episode/return"]
    assert returns[0] == pytest.approx(returns[1]) and returns[0] > 1.0  # logged raw
    raw.close()
    scaled.close()
