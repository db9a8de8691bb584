"""The policy that ships: it walks the shipped gait for 10 s on the complete robot.

It must be retrained whenever the robot or the environment changes (see docs/training.md, "The
shipped policy"); this test is what says so.
"""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("torch")

from parawalk.envs.config import TaskCfg
from parawalk.policies import default_policy_path, load_policy
from parawalk.robots import DEFAULT_ROBOT
from parawalk.training.config import RunCfg
from parawalk.training.evaluate import run_episode
from parawalk.utils.config import load

FOLDER = default_policy_path(DEFAULT_ROBOT)


def test_shipped_policy_files_describe_it() -> None:
    for name in ("policy.pt", "policy.json", "policy.onnx", "config.json", "evaluation.json"):
        assert (FOLDER / name).is_file(), name
    run = load(RunCfg, FOLDER / "config.json")
    assert run.task.actuation == "complete" and run.task.gait is None  # the shipped walk
    assert run.train.init == "warm"
    scores = json.loads((FOLDER / "evaluation.json").read_text())
    assert scores["summary"]["success_rate"] == 1.0


@pytest.mark.parametrize("seed", [0, 1])
def test_shipped_policy_walks_the_shipped_gait_for_ten_seconds(seed: int) -> None:
    policy = load_policy(FOLDER)
    assert policy.metadata["actuation"] == "complete"
    env = gym.make("parawalk/Walk-v0", config=TaskCfg(actuation="complete", reset_noise_scale=0.02))
    try:
        result = run_episode(env, policy, seed=seed)
    finally:
        env.close()
    assert result["success"], result["end"]
    assert result["duration_s"] == pytest.approx(10.0)
    assert abs(result["speed_mps"] - result["reference_speed_mps"]) < 0.05
    assert result["base_error_m"] < 0.5 and result["peak_torque_ratio"] <= 1.0
    assert np.isfinite(result["joint_rms_rad"]) and result["joint_rms_rad"] < 0.1


def test_shipped_onnx_matches_the_torch_policy() -> None:
    torch_policy, onnx_policy = load_policy(FOLDER), load_policy(FOLDER / "policy.onnx")
    obs_dim = torch_policy.metadata["architecture"]["obs_dim"]
    obs = np.random.default_rng(0).normal(size=(8, obs_dim)).astype(np.float32)
    np.testing.assert_allclose(onnx_policy(obs), torch_policy(obs), atol=1e-5)


def test_play_with_no_arguments_renders_the_shipped_policy_walking(
    tmp_path, capsys: pytest.CaptureFixture
) -> None:
    import os

    from parawalk.cli import main

    if not os.environ.get("MUJOCO_GL"):
        pytest.skip("set MUJOCO_GL=egl or osmesa for offscreen rendering")
    out = tmp_path / "walk.mp4"
    assert main(["play", "-o", str(out), "--width", "64", "--height", "48"]) == 0
    text = capsys.readouterr().out
    assert f"policy: {FOLDER}" in text and "stayed up" in text
    assert out.stat().st_size > 0
