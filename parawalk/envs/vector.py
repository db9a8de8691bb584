"""Vectorised walking environments: Gymnasium vector envs with same-step resets.

:func:`vector_env` is the one construction of a vector env of single environments (the
training's normalised ones included): ``SyncVectorEnv`` or ``AsyncVectorEnv`` (one process per
env) with same-step auto-reset, so the observation returned with ``terminated | truncated`` is
already the first one of the next episode (the final one is in ``info["final_obs"]``). The
asynchronous one starts its workers with ``spawn``, not ``fork``: a fork copies the parent's
threads' locks (MuJoCo's batch thread pool, torch's and BLAS's pools) in whatever state they
hold, and a worker that inherits a held one waits forever. :func:`make_vector_env` makes one of
walking environments. The learners' adapters (rsl-rl's ``VecEnv``) are the training layer's:
:mod:`parawalk.training.rsl_rl_env`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym

from parawalk.envs.walk_env import WalkEnv


def vector_env(
    fns: Sequence[Callable[[], gym.Env]], asynchronous: bool = False
) -> gym.vector.VectorEnv:
    """The one construction of a Gymnasium vector env of single environments: ``fns`` in this
    process or one process each (``asynchronous``, started with ``spawn``), with
    ``AutoresetMode.SAME_STEP``."""
    mode = gym.vector.AutoresetMode.SAME_STEP
    if asynchronous:
        return gym.vector.AsyncVectorEnv(list(fns), autoreset_mode=mode, context="spawn")
    return gym.vector.SyncVectorEnv(list(fns), autoreset_mode=mode)


def make_vector_env(
    num_envs: int, asynchronous: bool = False, seed: int | None = None, **env_kwargs: Any
) -> gym.vector.VectorEnv:
    """``num_envs`` walking environments (``env_kwargs`` as for :class:`WalkEnv`) in a
    :func:`vector_env`; seeded with ``seed + i`` if ``seed`` is given."""
    envs = vector_env([lambda: WalkEnv(**env_kwargs)] * num_envs, asynchronous)
    if seed is not None:
        envs.reset(seed=[seed + i for i in range(num_envs)])
    return envs
