"""The batched walking environment: many worlds in one object, the same task as the single env.

The physics of the batched worlds is bit-identical to single environments (``mujoco.batch``
runs the same ``mj_step`` on one ``MjData`` per world). Observations and rewards are numpy over
the worlds, whose SIMD kernels (exp, arccos, sin) may round the last bit differently for arrays
of other lengths: they are compared to 1e-12.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import parawalk  # noqa: F401  (registers the environments)
from parawalk.envs import ENV_ID
from parawalk.envs.batched import BatchedWalkEnv
from parawalk.envs.config import RandomizationCfg, TaskCfg, TerminationCfg
from parawalk.envs.vector import make_vector_env
from parawalk.envs.walk_env import WalkEnv

ACTUATIONS = ["complete", "simplified"]
N = 3


def close(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal to the last bits numpy's kernels may round differently."""
    return bool(np.allclose(np.asarray(a, float), np.asarray(b, float), rtol=1e-12, atol=1e-12))


def same_info(a: dict, b: dict) -> None:
    """Two batched infos agree on their masks and on every masked entry."""
    for key, value in a.items():
        if key in ("final_obs", "_final_obs") or key.startswith("_"):
            continue
        mask = a[f"_{key}"]
        assert np.array_equal(mask, b[f"_{key}"]), key
        if isinstance(value, dict):
            same_info(value, b[key])
            continue
        if value.dtype == object:
            assert list(value[mask]) == list(b[key][mask]), key
        else:
            assert close(value[mask], b[key][mask]), key


def randomised() -> TaskCfg:
    """A short task with every randomisation on: per-world models, latency, observation noise."""
    return TaskCfg(
        randomization=RandomizationCfg(enabled=True, obs_noise_scale=1.0, max_latency_steps=3),
        termination=TerminationCfg(max_episode_s=0.5),
    )


@pytest.mark.parametrize(
    ("actuation", "config"),
    [("complete", TaskCfg()), ("simplified", TaskCfg()), ("complete", randomised())],
    ids=["complete", "simplified", "complete-randomised"],
)
def test_batched_worlds_follow_single_environments(actuation: str, config: TaskCfg) -> None:
    """Same seeds and actions: the batched env gives a SyncVectorEnv of WalkEnvs' trajectories,
    episode ends and same-step resets included."""
    single = make_vector_env(N, actuation=actuation, config=config)
    batched = BatchedWalkEnv(N, config, actuation=actuation, num_threads=2)
    obs_s, info_s = single.reset(seed=7)
    obs_b, info_b = batched.reset(seed=7)
    assert close(obs_s, obs_b)
    same_info(info_s, info_b)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(80):
        actions = 0.5 * rng.uniform(-1.0, 1.0, (N, batched.single_action_space.shape[0]))
        s, b = single.step(actions), batched.step(actions)
        assert close(s[0], b[0]) and close(s[1], b[1])
        assert np.array_equal(s[2], b[2]) and np.array_equal(s[3], b[3])
        same_info(s[4], b[4])
        if "final_obs" in s[4]:
            assert np.array_equal(s[4]["_final_obs"], b[4]["_final_obs"])
            for i in np.flatnonzero(s[4]["_final_obs"]):
                assert close(s[4]["final_obs"][i], b[4]["final_obs"][i])
        ends += int((s[2] | s[3]).sum())
    assert ends > 0  # the comparison went through resets
    single.close()


def test_make_vec_builds_the_batched_env() -> None:
    envs = gym.make_vec("parawalk/Walk-v0", num_envs=2, actuation="simplified")
    assert isinstance(envs.unwrapped, BatchedWalkEnv)
    assert envs.metadata["autoreset_mode"] == gym.vector.AutoresetMode.SAME_STEP
    assert envs.unwrapped.spec.max_episode_steps == 500
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (2, envs.single_observation_space.shape[0]) and obs.dtype == np.float32
    assert envs.action_space.shape == (2, envs.single_action_space.shape[0])
    named = gym.make_vec("parawalk/Walk-BattoBot-v0", num_envs=2)
    assert isinstance(named.unwrapped, BatchedWalkEnv)


def test_batched_env_truncates_at_max_episode_steps() -> None:
    envs = BatchedWalkEnv(2, actuation="simplified", max_episode_steps=3)
    envs.reset(seed=0, options={"time": 0.0})
    zeros = np.zeros((2, envs.single_action_space.shape[0]))
    for _ in range(2):
        assert not envs.step(zeros)[3].any()
    obs, _, terminated, truncated, info = envs.step(zeros)
    assert truncated.all() and not terminated.any()
    assert info["_final_obs"].all() and envs.task.elapsed.tolist() == [0, 0]


def test_batched_env_refuses_bad_actions_and_arguments() -> None:
    envs = BatchedWalkEnv(2, actuation="simplified")
    envs.reset(seed=0)
    nu = envs.single_action_space.shape[0]
    bad = np.zeros((2, nu))
    bad[1, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        envs.step(bad)
    with pytest.raises(ValueError, match="shape"):
        envs.step(np.zeros((3, nu)))
    with pytest.raises(ValueError, match="seeds"):
        envs.reset(seed=[0, 1, 2])
    with pytest.raises(ValueError, match="backend"):
        BatchedWalkEnv(2, backend="gpu")
    with pytest.raises(ValueError, match="at least one world"):
        BatchedWalkEnv(0)


@pytest.mark.parametrize(
    "make", [lambda: WalkEnv(), lambda: BatchedWalkEnv(2)], ids=["single", "batched"]
)
def test_a_bad_reset_option_is_refused_naming_it(make) -> None:
    env = make()
    duration = env.task.reference.duration
    with pytest.raises(ValueError, match="unknown reset option.*'tme'.*time, speed"):
        env.reset(seed=0, options={"tme": 1.0})
    for time in (-5.0, duration, float("nan")):
        with pytest.raises(ValueError, match=r"reset time .* is outside the reference, \[0, "):
            env.reset(seed=0, options={"time": time})
    _, info = env.reset(seed=0, options={"time": 1.0})
    assert np.all(np.asarray(info["time"]) == 1.0)


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_step_reports_the_largest_closure_gap_over_its_substeps(actuation: str) -> None:
    """``info["closure_pos"]`` is the largest weld opening over the step's substeps, as a loop of
    single ``mj_step`` calls on a copy of the state measures it."""
    env = WalkEnv(actuation=actuation)
    env.reset(seed=2)
    env.step(env.action_space.sample())
    rng = np.random.default_rng(1)
    for _ in range(5):
        action = rng.uniform(-1.0, 1.0, env.action_space.shape)
        m, d = env.model, mujoco.MjData(env.model)
        mujoco.mj_copyData(d, m, env.data)
        ctrl = env.task._targets(env.task.reference_states(0.5 * env.dt), action[None])[0]
        gaps = []
        for _ in range(env.frame_skip):
            d.ctrl[:] = ctrl
            mujoco.mj_step(m, d)
            mujoco.mj_forward(m, d)
            gaps.append(float(env.task.sensors.closure(d.sensordata[None])[0][0]))
        _, _, _, _, info = env.step(action)
        assert info["closure_pos"] == pytest.approx(max(gaps), rel=1e-9, abs=1e-15)
        assert np.array_equal(env.data.qpos, d.qpos)
        assert (max(gaps) > 0.0) == (actuation == "complete")


def test_batched_rewards_are_the_sum_of_their_terms() -> None:
    envs = BatchedWalkEnv(3, actuation="complete")
    envs.reset(seed=0)
    _, rewards, _, _, info = envs.step(np.zeros((3, envs.single_action_space.shape[0])))
    terms = {k: v for k, v in info["reward_terms"].items() if not k.startswith("_")}
    assert np.allclose(rewards, sum(terms.values()), rtol=0, atol=1e-12)
    assert set(terms) == {f.name for f in dataclasses.fields(TaskCfg().rewards)}


def test_sb3_and_rsl_rl_step_the_batched_env() -> None:
    """Both learners' adapters drive the batched env: SB3's PPO learns a few steps, rsl-rl's
    VecEnv gives the policy and critic groups and flags the time-outs."""
    torch = pytest.importorskip("torch")
    from stable_baselines3 import PPO

    from parawalk.training.rsl_rl_env import RslRlVecEnv
    from parawalk.training.sb3_vec_env import Sb3VecEnv

    short = TaskCfg(termination=TerminationCfg(max_episode_s=0.1))  # 5 policy steps
    vec = Sb3VecEnv(BatchedWalkEnv(2, short, actuation="simplified"), reward_scale=0.1)
    vec.seed(0)
    obs = vec.reset()
    assert obs.shape == (2, vec.observation_space.shape[0])
    for _ in range(5):
        obs, rewards, dones, infos = vec.step(np.zeros((2, vec.action_space.shape[0])))
    assert dones.all() and infos[0]["TimeLimit.truncated"]
    assert infos[0]["episode"]["l"] == 5 and infos[0]["terminal_observation"].shape == obs[0].shape
    PPO("MlpPolicy", vec, n_steps=8, batch_size=16, n_epochs=1, seed=0).learn(16)

    envs = RslRlVecEnv(BatchedWalkEnv(2, short, actuation="simplified", privileged=False), 5)
    groups = envs.get_observations()
    assert set(groups.keys()) == {"policy", "critic"}
    for _ in range(5):
        _, rewards, dones, extras = envs.step(torch.zeros(2, envs.num_actions))
    assert dones.all() and extras["time_outs"].all()


def test_both_envs_take_a_gait_file_as_str_or_path() -> None:
    from parawalk.gaits.reference_gait import default_gait_path

    path = default_gait_path("complete", "battobot", "walk")
    for gait in (str(path), Path(path)):
        single = gym.make(ENV_ID, gait=gait).unwrapped
        batched = gym.make_vec(
            ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", gait=gait
        ).unwrapped
        assert single.cfg.gait == batched.cfg.gait == str(path)
