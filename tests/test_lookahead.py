"""The reference lookahead: a block of steps looked up at once gives, to the bit, the states that a
lookup at every step gives, across block ends, restarts and worlds at other times and speeds."""

from __future__ import annotations

import numpy as np
import pytest

from parawalk.envs.config import CommandCfg, TaskCfg
from parawalk.envs.lookahead import ReferenceLookahead
from parawalk.envs.reference import ReferenceState
from parawalk.envs.task import WalkTask

FIELDS = ("qpos", "qvel", "tau", "feet", "com", "phase")


def assert_same(a: ReferenceState, b: ReferenceState) -> None:
    """Every field of two reference states equal to the bit."""
    for name in FIELDS:
        assert np.array_equal(np.asarray(getattr(a, name)), np.asarray(getattr(b, name))), name


@pytest.mark.parametrize(
    "cfg",
    [TaskCfg(), TaskCfg(command=CommandCfg(speed_range=(0.1, 0.7)))],
    ids=["motion", "speed_library"],
)
def test_lookahead_states_are_the_step_by_step_lookups(cfg: TaskCfg) -> None:
    task = WalkTask(cfg, nworld=1)
    reference, dt = task.reference, task.dt
    offsets = (0.5 * dt, dt)
    lookahead = ReferenceLookahead(reference, task.quat_adr, dt, offsets, nworld=3, block=5)
    time = np.array([0.0, 1.2345, 7.5])
    speed = np.array([0.2, 0.45, 0.7]) if cfg.command.speed_range else np.full(3, reference.speed)
    for step in range(13):  # past two block ends
        if step == 7:  # world 1 starts a new episode mid-block
            time[1], speed[1] = 3.21, speed[1] * 0.9
            lookahead.restart(np.array([1]))
        states = lookahead.next(time, speed)
        for offset, state in zip(offsets, states, strict=True):
            assert_same(state, reference.states(time + offset, task.quat_adr, speed))
        time += dt


def test_a_lookahead_block_needs_a_step() -> None:
    task = WalkTask(TaskCfg(), nworld=1)
    with pytest.raises(ValueError, match="at least one step"):
        ReferenceLookahead(task.reference, task.quat_adr, task.dt, (task.dt,), nworld=1, block=0)


def test_many_worlds_look_fewer_steps_ahead() -> None:
    task = WalkTask(TaskCfg(), nworld=1)
    for nworld, block in ((1, 32), (64, 32), (256, 8), (4096, 1)):
        lookahead = ReferenceLookahead(task.reference, task.quat_adr, task.dt, (task.dt,), nworld)
        assert lookahead.block == block
