"""A fully-parallel robot through the stack: Wallaby's 3D closures simulated in the environment,
and every request for the simplified model it does not have refused in one line that says why."""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from parawalk.envs.config import TaskCfg
from parawalk.experiments.paper_comparison import run_comparison
from parawalk.training.bench import BenchCfg
from parawalk.training.config import RunCfg


@pytest.fixture(scope="module")
def env():
    env = gym.make("parawalk:parawalk/Walk-v0", robot="wallaby")
    yield env
    env.close()


def test_the_environment_simulates_the_connects_and_reports_their_gaps(env):
    base = env.unwrapped
    model = base.task.model
    kinds = [mujoco.mjtEq(int(k)) for k in model.eq_type]
    assert kinds == [mujoco.mjtEq.mjEQ_CONNECT] * 16
    assert base.action_space.shape == (12,)  # the motors
    obs, info = env.reset(seed=0)
    assert np.all(np.isfinite(obs))
    gaps = []
    for _ in range(50):
        obs, reward, terminated, truncated, info = env.step(np.zeros(12))
        gaps.append(info["closure_pos"])
        assert not terminated
    # the loops stay closed (sub-millimetre) and a connect has no rotation error to report
    assert 0.0 < max(gaps) < 1e-3
    assert info["closure_rot"] == 0.0


def test_the_gym_id_of_the_robot_exists():
    assert "parawalk/Walk-Wallaby-v0" in gym.registry


@pytest.mark.parametrize(
    "make",
    [
        lambda: gym.make("parawalk:parawalk/Walk-v0", robot="wallaby", actuation="simplified"),
        lambda: RunCfg(task=TaskCfg(robot="wallaby", actuation="simplified")),
        lambda: BenchCfg(task=TaskCfg(robot="wallaby")),
    ],
    ids=["env", "train", "bench"],
)
def test_a_simplified_model_is_refused_with_the_reason(make):
    with pytest.raises(ValueError, match="has no simplified model.*fully parallel"):
        make()


def test_the_bench_of_a_fully_parallel_robot_is_its_complete_model(tmp_path):
    cfg = BenchCfg(task=TaskCfg(robot="wallaby"), controls=("complete",))
    assert cfg.cell("complete", "warm", 0, tmp_path).task.actuation == "complete"
    with pytest.raises(ValueError, match="has no simplified model"):
        BenchCfg(task=TaskCfg(robot="wallaby"), controls=("complete_on_simplified_reference",))


def test_the_comparison_refuses_a_robot_without_a_simplified_model(tmp_path):
    with pytest.raises(ValueError, match="robot 'wallaby' has no simplified model"):
        run_comparison(tmp_path / "compare", quick=True, robot="wallaby")
    assert not (tmp_path / "compare").exists()  # refused before anything is written


@pytest.mark.parametrize(("motion", "speed"), [("walk_slow", 0.3), ("walk", 0.5)])
def test_the_shipped_walks_are_converged_and_within_every_limit(motion, speed):
    """Wallaby's OCP walks at 0.3 and 0.5 m/s (complete model, 8 steps): converged, marked
    feasible, and within the motors' torque, speed and range limits, with their loops closed."""
    from parawalk.gaits import ReferenceGait, default_gait_path
    from parawalk.robots import load

    robot = load("wallaby")
    gait = ReferenceGait.load(default_gait_path("complete", "wallaby", motion))
    assert gait.robot == "wallaby" and gait.variant == "complete"
    assert gait.metadata["solver"]["converged"] and gait.metadata["feasibility"]["feasible"]
    assert gait.metadata["ocp_cfg"]["gait"]["speed"] == speed
    assert (np.abs(gait.tau) <= robot.torque_limits).all()
    assert (np.abs(gait.v[:, robot.actuated_v]) <= robot.velocity_limits).all()
    iq = robot.q_index(robot.actuated_joints)
    lo, hi = robot.model.lowerPositionLimit[iq], robot.model.upperPositionLimit[iq]
    assert ((gait.q[:, iq] >= lo) & (gait.q[:, iq] <= hi)).all()
    assert max(np.abs(robot.closure_residual(q)).max() for q in gait.q[::10]) < 1e-3
    walked = gait.com[-1, 0] - gait.com[0, 0]
    assert walked == pytest.approx(speed * 3.3, rel=0.1)  # over the walk's 3.3 s of steps


@pytest.mark.parametrize("motion", ["walk_slow", "walk"])
def test_the_shipped_policies_walk_their_walks_for_ten_seconds(motion):
    """Wallaby's shipped policies (warm-started from its 0.3 and 0.5 m/s walks, trained on its
    motors) walk their walk for 10 s, within the torque limits."""
    pytest.importorskip("torch")
    from parawalk.policies import default_policy_path, load_policy
    from parawalk.training.evaluate import run_episode

    policy = load_policy(default_policy_path("wallaby", motion))
    assert policy.metadata["actuation"] == "complete" and policy.metadata["robot"] == "wallaby"
    cfg = TaskCfg(robot="wallaby", motion=motion, reset_noise_scale=0.02)
    env = gym.make("parawalk/Walk-v0", config=cfg)
    try:
        result = run_episode(env, policy, seed=0)
    finally:
        env.close()
    assert result["success"] and result["duration_s"] == pytest.approx(10.0)
    assert abs(result["speed_mps"] - result["reference_speed_mps"]) < 0.05
    assert result["peak_torque_ratio"] <= 1.0 and result["closure_pos_m"] < 1e-3
