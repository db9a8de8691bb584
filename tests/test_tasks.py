"""The task suite: the commanded walk's speed library and the stairs' scene, on both models."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from parawalk.envs import TASKS, env_id
from parawalk.envs.batched import BatchedWalkEnv
from parawalk.envs.config import CommandCfg, TaskCfg, TerminationCfg
from parawalk.envs.reference import SpeedLibrary, load_reference
from parawalk.envs.walk_env import WalkEnv
from parawalk.gaits.extend import cycle_starts
from parawalk.gaits.feasibility import gait_feasibility
from parawalk.gaits.reference_gait import (
    SHIPPED_STAIR_HEIGHTS,
    SPEED_LIBRARY,
    ReferenceGait,
    default_gait_path,
)
from parawalk.robots import VARIANTS

COMMAND = TASKS["WalkCommand"].config
STAIRS = TASKS["Stairs"].config


def _library_gaits(variant: str) -> list[ReferenceGait]:
    return [ReferenceGait.load(default_gait_path(variant, motion=m)) for m in SPEED_LIBRARY]


# ----- the commanded walk ----------------------------------------------------------------------
@pytest.mark.parametrize("variant", VARIANTS)
def test_the_speed_library_is_shipped_feasible_and_of_one_timing(variant: str) -> None:
    gaits = _library_gaits(variant)
    speeds = [g.metadata["speed"] for g in gaits]
    assert speeds == sorted(speeds) and speeds[0] <= 0.1 and speeds[-1] >= 0.7
    for g in gaits:
        assert gait_feasibility(g.metadata).feasible and g.variant == variant
        assert g.metadata["gait"] | {"speed": 0} == gaits[0].metadata["gait"] | {"speed": 0}
    low, high = COMMAND.command.speed_range
    assert speeds[0] <= low < high <= speeds[-1]


@pytest.mark.parametrize("variant", VARIANTS)
def test_the_library_gives_each_walk_at_its_speed_and_blends_in_between(variant: str) -> None:
    env = WalkEnv(COMMAND, actuation=variant)
    library, quat = env.reference, env.quat_adr
    assert isinstance(library, SpeedLibrary)
    times = np.linspace(0.0, library.duration, 97)
    for motion in library.motions:  # each walk, exactly, at its own speed
        alone = motion.states(times, quat)
        blended = library.states(times, quat, np.full(len(times), motion.speed))
        np.testing.assert_allclose(blended.qpos, alone.qpos, atol=1e-12)
        np.testing.assert_allclose(blended.tau, alone.tau, atol=1e-12)
    # halfway between two walks: the mean of their positions, at the same phase
    slow, fast = library.motions[1], library.motions[2]
    mid = library.states(times, quat, np.full(len(times), 0.5 * (slow.speed + fast.speed)))
    a, b = slow.states(times, quat), fast.states(times, quat)
    np.testing.assert_allclose(mid.qpos[:, :3], 0.5 * (a.qpos[:, :3] + b.qpos[:, :3]), atol=1e-12)
    np.testing.assert_allclose(mid.feet, 0.5 * (a.feet + b.feet), atol=1e-12)
    np.testing.assert_allclose(mid.phase, a.phase)
    quats = mid.qpos[:, env.quat_adr[:, None] + np.arange(4)]
    np.testing.assert_allclose(np.linalg.norm(quats, axis=-1), 1.0)
    # the base goes farther the faster the command, over the whole walk
    end = [library.state(library.duration, quat, v).qpos[0] for v in (0.1, 0.25, 0.4, 0.55, 0.7)]
    assert np.all(np.diff(end) > 0.0)


@pytest.mark.parametrize("variant", VARIANTS)
def test_commanded_walk_draws_a_command_per_episode_and_observes_it(variant: str) -> None:
    from gymnasium.utils.env_checker import check_env

    env = gym.make(env_id("WalkCommand"), actuation=variant)
    inner = env.unwrapped
    low, high = COMMAND.command.speed_range
    commands = []
    for seed in range(8):
        obs, info = env.reset(seed=seed)
        commands.append(info["speed_command"])
        assert low <= info["speed_command"] <= high
        assert obs[inner.observation_index("command_speed")][0] == pytest.approx(
            info["speed_command"], abs=1e-6
        )
    assert len(set(commands)) == 8
    obs, info = env.reset(seed=0, options={"speed": 0.3, "time": 0.0})
    assert info["speed_command"] == 0.3
    ref = inner.reference.state(2.0, inner.quat_adr, 0.3)
    for _ in range(5):
        obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        assert np.isfinite(obs).all() and np.isfinite(reward) and not info["unstable"]
        assert info["speed_command"] == 0.3
    np.testing.assert_allclose(inner.reference_state(2.0 - 0.1).qpos, ref.qpos)
    env.close()
    check_env(WalkEnv(COMMAND, actuation=variant), skip_render_check=True)


def test_batched_commanded_worlds_follow_the_single_env() -> None:
    """World i of a batch reset with seed s + i draws the command a single env draws with it."""
    batch = BatchedWalkEnv(4, COMMAND, actuation="simplified")
    single = WalkEnv(COMMAND, actuation="simplified")
    _, info = batch.reset(seed=3)
    actions = np.random.default_rng(0).uniform(-1, 1, (6, 4, batch.task.model.nu))
    obs_b = [batch.step(a)[0] for a in actions]
    for i in range(4):
        _, one = single.reset(seed=3 + i)
        assert one["speed_command"] == info["speed_command"][i]
        for k in range(6):
            obs, *_ = single.step(actions[k, i])
            np.testing.assert_allclose(obs, obs_b[k][i], atol=1e-5)


def test_a_command_outside_the_library_or_without_a_command_is_refused() -> None:
    with pytest.raises(ValueError, match="outside the speed library"):
        WalkEnv(TaskCfg(command=CommandCfg(speed_range=(0.05, 0.7))), actuation="simplified")
    with pytest.raises(ValueError, match="low <= high"):
        CommandCfg(speed_range=(0.5, 0.3))
    env = WalkEnv(TaskCfg(), actuation="simplified")
    with pytest.raises(ValueError, match="commands no speed"):
        env.reset(seed=0, options={"speed": 0.3})
    env = WalkEnv(COMMAND, actuation="simplified")
    with pytest.raises(ValueError, match=r"speeds in \[0.1, 0.7\]"):
        env.reset(seed=0, options={"speed": 0.9})


def test_a_library_of_walks_of_different_timings_is_refused(robots) -> None:
    robot = robots("simplified")
    walk = ReferenceGait.load(default_gait_path("simplified"))
    slower = load_reference(walk, robot, extend=False)
    other = dataclasses.replace(slower, speed=0.6, cycle=(0.2, 0.8, 3.2))
    with pytest.raises(ValueError, match="different timings"):
        SpeedLibrary([slower, other])
    with pytest.raises(ValueError, match="at least two"):
        SpeedLibrary([slower])


# ----- the stairs ------------------------------------------------------------------------------
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("height", SHIPPED_STAIR_HEIGHTS)
def test_the_stairs_scene_is_the_gaits_climb(variant: str, height: float) -> None:
    """One tread per stair of the gait, each as high as the gait's step heights, each foothold of
    the OCP on the tread of its step's height, the risers between footholds."""
    env = WalkEnv(STAIRS, actuation=variant, stair_height=height)
    gait = ReferenceGait.load(default_gait_path(variant, motion="stairs", stair_height=height))
    heights = gait.metadata["gait"]["step_heights"]
    stairs, model = env.task.stairs, env.model
    assert stairs is not None and stairs.heights == tuple(sorted(set(heights)))
    assert stairs.heights[0] == pytest.approx(height)
    assert env.reference.duration == pytest.approx(gait.duration)  # a climb is not extended
    tops = {}
    for i in range(len(stairs.heights)):
        geom = model.geom(f"stair:{i}")
        top = geom.pos[2] + geom.size[2]
        assert top == pytest.approx(stairs.heights[i]) and geom.pos[2] == pytest.approx(top / 2)
        tops[i] = (geom.pos[0] - geom.size[0], geom.pos[0] + geom.size[0], top)
    landings = [
        (k, f)
        for k in range(1, gait.n_intervals + 1)
        for f in range(2)
        if gait.contacts[k, f] and not gait.contacts[k - 1, f]
    ]
    assert len(landings) == len(heights)
    for (k, f), h in zip(landings, heights, strict=True):
        x = gait.feet[k, f, 0]
        start, end, top = next(t for t in tops.values() if t[0] <= x <= t[1])
        assert top == pytest.approx(h) and min(x - start, end - x) > 0.05
    # the reference's feet go over the risers and onto the treads, into them by at most 1 cm
    data = mujoco.MjData(model)
    for qpos in env.reference.qpos:
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        assert min([c.dist for c in data.contact[: data.ncon]], default=0.0) > -0.01


@pytest.mark.parametrize("variant", VARIANTS)
def test_stairs_task_runs_and_the_feet_stand_on_the_treads(variant: str) -> None:
    from gymnasium.utils.env_checker import check_env

    env = gym.make(env_id("Stairs"), actuation=variant)
    inner = env.unwrapped
    obs, info = env.reset(seed=0, options={"time": inner.reference.duration - 0.2})
    assert inner.data.qpos[2] > 0.2 + 0.5  # the base above the top tread
    for _ in range(3):
        obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        assert np.isfinite(obs).all() and not info["unstable"]
    weight = inner.robot.mass * 9.81
    assert inner.feet_forces()[:, 2].sum() == pytest.approx(weight, rel=0.5)
    env.close()
    check_env(WalkEnv(STAIRS, actuation=variant), skip_render_check=True)


def test_a_stair_height_without_a_shipped_climb_names_the_command() -> None:
    with pytest.raises(
        FileNotFoundError, match="parawalk gait --robot battobot --variant simplified --stair-h"
    ):
        gym.make(env_id("Stairs"), actuation="simplified", stair_height=0.037)


@pytest.mark.parametrize("height", [-0.1, 0.0, 0.33])
def test_a_stair_height_no_gait_can_climb_is_refused_naming_the_range(height: float) -> None:
    with pytest.raises(ValueError, match=r"task.stair_height must be in \(0, 0.2\] m"):
        gym.make(env_id("Stairs"), stair_height=height)


def test_a_climb_is_not_extended_into_a_walk() -> None:
    gait = ReferenceGait.load(default_gait_path("simplified", motion="stairs", stair_height=0.05))
    assert cycle_starts(gait) == []


def test_a_commanded_task_is_evaluated_over_its_whole_range() -> None:
    """Evaluation and selection command speeds spread from the slowest to the fastest, so that
    every policy is judged on the same commands; a task without a command keeps its own."""
    pytest.importorskip("torch")
    from parawalk.training.evaluate import commands, run_episode

    assert commands(COMMAND, 5) == pytest.approx([0.1, 0.25, 0.4, 0.55, 0.7])
    assert commands(COMMAND, 1) == [0.1] and commands(TASKS["Walk"].config, 2) == [None, None]
    env = gym.make(
        env_id("WalkCommand"),
        actuation="simplified",
        config=dataclasses.replace(COMMAND, termination=TerminationCfg(max_episode_s=0.2)),
    )
    episode = run_episode(env, lambda obs: np.zeros(env.action_space.shape), 0, speed=0.55)
    assert episode["nominal_speed_mps"] == 0.55 and episode["duration_s"] == pytest.approx(0.2)
