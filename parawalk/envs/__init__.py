"""Gymnasium environments: the parallel biped in MuJoCo imitating OCP gaits.

Importing ``parawalk`` registers ``parawalk/Walk-v0``::

    import gymnasium as gym
    import parawalk  # noqa: F401  (registers the environments)

    env = gym.make("parawalk/Walk-v0", actuation="complete")

or, with no import at all, ``gym.make("parawalk:parawalk/Walk-v0", ...)`` (Gymnasium imports the
module named before the colon; Gymnasium 1.x no longer loads plugins from entry points). See
:class:`parawalk.envs.walk_env.WalkEnv` for the spaces, rewards and arguments,
:mod:`parawalk.envs.vector` for the rsl-rl adapter.
"""

from __future__ import annotations

import gymnasium as gym

ENV_ID = "parawalk/Walk-v0"


def register_envs() -> None:
    """Register ``parawalk/Walk-v0`` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="parawalk.envs.walk_env:WalkEnv")


register_envs()

__all__ = ["ENV_ID", "register_envs"]
