"""Lengthening a walk by repeating its steadiest gait cycle (parawalk.gaits.extend)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from parawalk.envs.config import TaskCfg
from parawalk.envs.walk_env import WalkEnv
from parawalk.gaits import GaitFileError, ReferenceGait, default_gait_path
from parawalk.gaits.extend import cycle_starts, extend_gait
from parawalk.robots import DEFAULT_ROBOT, load


@pytest.fixture(scope="module")
def simplified() -> ReferenceGait:
    return ReferenceGait.load(default_gait_path("simplified"))


def _largest_jump(a: np.ndarray) -> float:
    return float(np.abs(np.diff(a, axis=0)).max())


def test_extended_walk_is_long_continuous_and_periodic(simplified: ReferenceGait) -> None:
    robot = load(DEFAULT_ROBOT, "simplified")
    long = extend_gait(simplified, robot, 10.0)
    ext = long.metadata["extension"]
    nodes, repeats, k0 = ext["cycle_nodes"], ext["repeats"], ext["cycle_start_node"]
    assert k0 in cycle_starts(simplified)
    assert 10.0 <= long.duration < 10.0 + nodes * long.dt
    assert long.n_intervals == simplified.n_intervals + repeats * nodes
    assert long.metadata["gait"]["n_steps"] == simplified.metadata["gait"]["n_steps"] + 2 * repeats
    np.testing.assert_allclose(np.diff(long.t), simplified.dt)
    # the start and the stop of the OCP walk are kept, the stop moved by the inserted strides
    np.testing.assert_array_equal(long.q[:k0], simplified.q[:k0])
    shift = repeats * np.array([*ext["stride"], 0.0])
    np.testing.assert_allclose(long.q[-1, :3], simplified.q[-1, :3] + shift, atol=1e-12)
    np.testing.assert_array_equal(long.tau[-10:], simplified.tau[-10:])
    np.testing.assert_array_equal(long.contacts[-nodes:], simplified.contacts[-nodes:])
    # the seams are no larger than the solved motion's own node-to-node changes
    for key in ("serial_q", "serial_v", "com", "v"):
        assert _largest_jump(getattr(long, key)) <= 1.05 * _largest_jump(getattr(simplified, key))
    # every inserted copy is the cycle, one stride further; the contact pattern repeats
    a, b = k0 + nodes, k0 + 2 * nodes
    np.testing.assert_allclose(long.com[b : b + nodes], long.com[a : a + nodes] + shift / repeats)
    np.testing.assert_array_equal(long.contacts[a : a + nodes], long.contacts[b : b + nodes])
    assert long.phase(long.t[a] + 0.1) == pytest.approx(long.phase(long.t[b] + 0.1))
    assert np.linalg.norm(long.q[:, 3:7], axis=1) == pytest.approx(1.0)
    assert ext["periodicity_error"] < 0.1  # rad: the middle of the walk is nearly periodic


def test_long_enough_or_unextendable(simplified: ReferenceGait) -> None:
    robot = load(DEFAULT_ROBOT, "simplified")
    assert extend_gait(simplified, robot, 2.0) is simplified
    timing = {**simplified.metadata["gait"], "n_steps": 1}
    short = dataclasses.replace(simplified, metadata={**simplified.metadata, "gait": timing})
    with pytest.raises(GaitFileError, match="two-step cycle"):
        extend_gait(short, robot, 10.0)
    with pytest.raises(GaitFileError, match="does not fit"):
        extend_gait(simplified, load(DEFAULT_ROBOT, "complete"), 10.0)


def test_env_walks_an_extended_complete_reference() -> None:
    env = WalkEnv(actuation="complete")
    assert env.reference.duration >= env.cfg.termination.max_episode_s
    _, info = env.reset(seed=0, options={"time": 8.0})  # in an inserted cycle
    assert info["closure_pos"] < 1e-6
    reference_base = env.reference.state(8.0, env.quat_adr).qpos[2]
    assert abs(info["base_height"] - reference_base) < 0.02
    short = WalkEnv(actuation="complete", config=TaskCfg(extend_reference=False))
    assert short.reference.duration == pytest.approx(3.63)
