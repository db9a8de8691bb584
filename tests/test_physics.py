"""The CPU physics: one world on one ``MjData`` (the single env's) against one world of the batch
(the batched env's), which must agree to the bit, through diverging steps and edited models; and
a state written into the single env's data is the one it steps."""

from __future__ import annotations

import copy

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import parawalk  # noqa: F401  (registers the environments)
from parawalk.envs import ENV_ID
from parawalk.envs.physics import BatchPhysics, WorldPhysics

WORLD = np.zeros(1, dtype=int)


@pytest.fixture(scope="module")
def start() -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The complete robot's model and a state of its walk."""
    env = gym.make(ENV_ID, actuation="complete")
    env.reset(seed=0)
    return env.unwrapped.model, copy.copy(env.unwrapped.data)


def same(a: BatchPhysics, b: WorldPhysics, ra: np.ndarray, rb: np.ndarray) -> bool:
    """Both physics at the same state, sensors and records, to the bit."""
    return all(
        np.array_equal(x, y, equal_nan=True)
        for x, y in ((a.qpos, b.qpos), (a.qvel, b.qvel), (a.sensordata, b.sensordata), (ra, rb))
    )


@pytest.mark.parametrize("burst", [1e3, 1e7], ids=["diverges_late", "diverges_at_once"])
def test_one_world_is_one_world_of_the_batch(start, burst: float) -> None:
    model, data = start
    batch, world = BatchPhysics(model, 1), WorldPhysics(model)
    for physics in (batch, world):
        physics.set_state(WORLD, data.qpos[None], data.qvel[None], data.ctrl[None])
    rng = np.random.default_rng(0)
    unstable_steps = 0
    for step in range(60):
        ctrl = data.ctrl + rng.uniform(-0.5, 0.5, (1, 10, model.nu))  # a control per substep
        if step == 30:  # the joints thrown: the physics diverges, then goes on from its reset
            for physics in (batch, world):
                physics.qvel[0, 6:] = burst
        records_a, unstable_a = batch.step(ctrl)
        records_b, unstable_b = world.step(ctrl)
        assert same(batch, world, records_a, records_b), step
        assert unstable_a[0] == unstable_b[0]
        unstable_steps += int(unstable_a[0])
    assert unstable_steps >= 1


def test_one_world_runs_on_its_edited_model(start) -> None:
    model, data = start
    heavy = copy.copy(model)
    heavy.body_mass[1] *= 1.5
    batch, world = BatchPhysics(model, 1), WorldPhysics(model)
    for physics in (batch, world):
        physics.set_models([heavy])
        physics.set_state(WORLD, data.qpos[None], data.qvel[None], data.ctrl[None])
    for _ in range(5):
        ctrl = np.broadcast_to(data.ctrl, (1, 10, model.nu))
        assert same(batch, world, batch.step(ctrl)[0], world.step(ctrl)[0])
    plain = WorldPhysics(model)
    plain.set_state(WORLD, data.qpos[None], data.qvel[None], data.ctrl[None])
    for _ in range(5):
        plain.step(np.broadcast_to(data.ctrl, (1, 10, model.nu)))
    assert not np.array_equal(plain.qpos, world.qpos)


def test_a_state_written_into_the_env_data_is_the_one_stepped() -> None:
    env = gym.make(ENV_ID, actuation="complete")
    env.reset(seed=0)
    inner = env.unwrapped
    inner.data.qpos[2] += 0.05  # lifted 5 cm
    lifted = inner.data.qpos[2]
    env.step(np.zeros(env.action_space.shape))
    assert inner.data.qpos[2] > lifted - 0.01  # a 20 ms step does not fall back 5 cm
