"""Gymnasium environments: the parallel biped in MuJoCo imitating OCP gaits.

Importing this package registers ``parawalk/Walk-v0``::

    import gymnasium as gym
    import parawalk.envs  # noqa: F401  (registers the environments)

    env = gym.make("parawalk/Walk-v0", actuation="complete")

or, without the import, ``gym.make("parawalk.envs:parawalk/Walk-v0", ...)``. See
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
