"""Gymnasium environments: parallel bipeds in MuJoCo imitating OCP gaits.

Importing ``parawalk`` registers one id per task, ``parawalk/<Task>-v0`` (the default robot;
``robot=`` selects another), and one per task and robot of :data:`parawalk.robots.ROBOTS`,
``parawalk/<Task>-<Robot>-v0``, both generated from :data:`TASKS` and the robot registry::

    import gymnasium as gym
    import parawalk  # noqa: F401  (registers the environments)

    env = gym.make("parawalk/Walk-v0", actuation="complete")
    env = gym.make("parawalk/Walk-BattoBot-v0")  # the same task, the robot named in the id
    envs = gym.make_vec("parawalk/Walk-v0", num_envs=16, vectorization_mode="vector_entry_point")

or, with no import at all, ``gym.make("parawalk:parawalk/Walk-v0", ...)`` (Gymnasium imports the
module named before the colon; Gymnasium 1.x no longer loads plugins from entry points). Every id
has ``max_episode_steps`` = the default configuration's horizon in policy steps (500); the
environment truncates itself at its own configuration's horizon too. See
:class:`parawalk.envs.walk_env.WalkEnv` for the spaces, rewards and arguments,
:mod:`parawalk.envs.batched` for many worlds in one object (the vector entry point) and
:mod:`parawalk.envs.vector` for Gymnasium's vector envs of single environments.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym

from parawalk.envs.config import CommandCfg, TaskCfg
from parawalk.robots import ROBOTS, robot_cfg


@dataclass(frozen=True)
class Task:
    """A registered task: the environment classes that run it and its configuration type."""

    #: Gymnasium entry point (``module:Class``) of the environment
    entry_point: str
    #: Gymnasium vector entry point: many worlds of the task in one object (``gym.make_vec``
    #: with ``vectorization_mode="vector_entry_point"``)
    vector_entry_point: str
    #: the task's configuration (the environment's default ``config``); it gives
    #: ``max_episode_steps``
    config: TaskCfg


#: the tasks, by the name their Gymnasium ids start with
TASKS: dict[str, Task] = {
    # the reference walk, 0.5 m/s on flat ground
    "Walk": Task(
        "parawalk.envs.walk_env:WalkEnv", "parawalk.envs.batched:BatchedWalkEnv", TaskCfg()
    ),
    # the fast walk, 0.7 m/s: the paper's simplified solution is no longer liftable there
    "WalkFast": Task(
        "parawalk.envs.walk_env:WalkEnv",
        "parawalk.envs.batched:BatchedWalkEnv",
        TaskCfg(motion="walk_fast"),
    ),
    # a forward speed commanded per episode in [0.1, 0.7] m/s, the reference blended from the
    # OCP walks at 0.1, 0.3, 0.5 and 0.7 m/s
    "WalkCommand": Task(
        "parawalk.envs.walk_env:WalkEnv",
        "parawalk.envs.batched:BatchedWalkEnv",
        TaskCfg(command=CommandCfg(speed_range=(0.1, 0.7))),
    ),
    # a flight of stairs (box geoms as the OCP's climb: up six steps, then on a landing), the
    # stair height a keyword (``stair_height=``, the shipped climbs' heights)
    "Stairs": Task(
        "parawalk.envs.walk_env:WalkEnv",
        "parawalk.envs.batched:BatchedWalkEnv",
        TaskCfg(motion="stairs"),
    ),
}


def env_id(task: str, robot: str | None = None) -> str:
    """Gymnasium id of ``task`` on the default robot (``robot=None``) or on ``robot``:
    ``parawalk/Walk-v0``, ``parawalk/Walk-BattoBot-v0``."""
    if robot is None:
        return f"parawalk/{task}-v0"
    return f"parawalk/{task}-{robot_cfg(robot).display_name}-v0"


#: the id of the default task on the default robot
ENV_ID = env_id("Walk")


def register_envs() -> None:
    """Register every task, on the default robot and on each robot (idempotent)."""
    for name, task in TASKS.items():
        steps = task.config.max_episode_steps
        base = {"config": task.config}
        ids = {env_id(name): base} | {
            env_id(name, robot): base | {"robot": robot} for robot in ROBOTS
        }
        for id_, kwargs in ids.items():
            if id_ not in gym.registry:
                gym.register(
                    id=id_,
                    entry_point=task.entry_point,
                    vector_entry_point=task.vector_entry_point,
                    max_episode_steps=steps,
                    kwargs=kwargs,
                )


register_envs()

__all__ = ["ENV_ID", "TASKS", "Task", "env_id", "register_envs"]
