"""Many walking worlds in one object: the vector entry point of the walking environments.

:class:`BatchedWalkEnv` is a Gymnasium ``VectorEnv`` of ``num_envs`` worlds of one task, stepped
together by MuJoCo's C thread pool (:class:`~parawalk.envs.physics.BatchPhysics`) or by MuJoCo
Warp (``backend="warp"``), with observations and rewards computed once for all worlds in numpy.
It is what ``gym.make_vec`` builds for the registered ids::

    envs = gym.make_vec("parawalk:parawalk/Walk-v0", num_envs=16,
                        vectorization_mode="vector_entry_point", actuation="complete")

Its worlds are the single environment's (:class:`~parawalk.envs.walk_env.WalkEnv`, the same
:class:`~parawalk.envs.task.WalkTask`): reset with seeds ``s, s+1, ...`` and given the same
actions, world ``i`` follows the trajectory of a ``WalkEnv`` reset with seed ``s+i``, step for
step, as in a ``SyncVectorEnv`` of them with same-step resets.

**Autoreset.** ``AutoresetMode.SAME_STEP``: a world that ends is reset in the same step; the
observation returned is the new episode's first, the last one is in ``info["final_obs"]`` and the
step's info in ``info["final_info"]`` (with the ``_final_obs``/``_final_info`` masks), as
Gymnasium's vector envs give them.

**Info.** Every key of the single environment's info, batched (one entry per world, each with its
``_key`` mask); ``reward_terms`` and ``observations`` are dicts of batched arrays.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding

from parawalk.envs.config import TaskCfg
from parawalk.envs.task import STEP_ONLY_INFO, StepResult, WalkTask, reset_options
from parawalk.envs.walk_env import check_actions, gait_object, task_config


class BatchedWalkEnv(gym.vector.VectorEnv):
    """``num_envs`` worlds of the walking task (see :class:`~parawalk.envs.walk_env.WalkEnv` for
    the task, its arguments and spaces).

    Args:
        num_envs: number of worlds.
        config, robot, actuation, gait, privileged, randomize, stair_height: as for ``WalkEnv``.
        backend: ``"cpu"`` (MuJoCo's thread pool) or ``"warp"`` (MuJoCo Warp, ``pip install
            parawalk[warp]``).
        num_threads: CPU threads stepping the worlds (``backend="cpu"``); 0: one per core.
        max_episode_steps: truncate episodes after this many steps, as ``gym.make``'s
            ``TimeLimit`` does for a single environment (``gym.make_vec`` passes the registered
            value); the task also truncates at its own horizon
            (``TaskCfg.termination.max_episode_s``).
    """

    metadata = {"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        config: TaskCfg | None = None,
        *,
        robot: str | None = None,
        actuation: str | None = None,
        gait: Any = None,
        privileged: bool | None = None,
        randomize: bool | None = None,
        stair_height: float | None = None,
        backend: str = "cpu",
        num_threads: int = 0,
        max_episode_steps: int | None = None,
    ) -> None:
        cfg = task_config(config, robot, actuation, gait, privileged, randomize, stair_height)
        self.cfg = cfg
        self.task = WalkTask(
            cfg,
            num_envs,
            gait=gait_object(gait),
            backend=backend,
            nthread=num_threads,
        )
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        nu = self.task.model.nu
        bound = self.task.cfg.action_bound
        self.single_action_space = gym.spaces.Box(-bound, bound, (nu,), np.float32)
        self.single_observation_space = gym.spaces.Box(
            -np.inf, np.inf, (self.task.n_obs,), np.float32
        )
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self._rngs = [seeding.np_random()[0] for _ in range(num_envs)]
        self._all = np.arange(num_envs)
        self._obs = np.zeros((num_envs, self.task.n_obs), np.float32)

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every world (``seed``: one int for ``seed + i``, or one seed per world;
        ``options={"time": t}`` starts every world at reference time ``t``, ``{"speed": v}``
        commands every world forward speed ``v`` in a commanded task; another option, a time
        outside the reference or a speed outside the command's range is a ``ValueError``)."""
        seeds = (
            seed
            if isinstance(seed, list)
            else (
                [None] * self.num_envs if seed is None else [seed + i for i in range(self.num_envs)]
            )
        )
        if len(seeds) != self.num_envs:
            raise ValueError(f"{len(seeds)} seeds for {self.num_envs} worlds")
        for i, s in enumerate(seeds):
            if s is not None:
                self._rngs[i] = seeding.np_random(s)[0]
        time, speed = reset_options(options)
        n = self.num_envs
        groups = self.task.reset(self._all, self._rngs, [time] * n, [speed] * n)
        self._obs = groups[self.cfg.observation]
        return self._obs.copy(), self._info(self._all, groups, {})

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step every world; the worlds that end are reset in the same step."""
        actions = check_actions(np.asarray(actions, dtype=float), self.action_space.shape)
        result = self.task.step(actions, self._rngs)
        if self.max_episode_steps is not None:
            result.truncated |= self.task.elapsed >= self.max_episode_steps
        obs = result.observations[self.cfg.observation]
        info = self._step_info(result)
        ended = np.flatnonzero(result.terminated | result.truncated)
        if ended.size:
            mask = np.zeros(self.num_envs, bool)
            mask[ended] = True
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in ended:
                final_obs[i] = obs[i].copy()
            info["final_obs"], info["_final_obs"] = final_obs, mask
            info["final_info"] = _masked(info, mask)
            info["_final_info"] = mask
            rngs = [self._rngs[i] for i in ended]
            groups = self.task.reset(ended, rngs)
            obs = obs.copy()
            obs[ended] = groups[self.cfg.observation]
            info.update(self._info(ended, groups, info, keep_step=True))
        self._obs = obs
        return (
            obs,
            result.reward.astype(np.float64),
            result.terminated.copy(),
            result.truncated.copy(),
            info,
        )

    # ----- infos ---------------------------------------------------------------------------
    def _step_info(self, r: StepResult) -> dict[str, Any]:
        """The batched info of a step, every world."""
        all_ = np.ones(self.num_envs, bool)
        info: dict[str, Any] = {
            "reward_terms": {**r.reward_terms, **{f"_{k}": all_ for k in r.reward_terms}},
            "observations": {"critic": r.observations["critic"], "_critic": all_},
            "_reward_terms": all_,
            "_observations": all_,
        }
        for key, values in self.task.step_info(r).items():
            info[key], info[f"_{key}"] = values, all_
        return info

    def _info(
        self,
        ids: np.ndarray,
        groups: dict[str, np.ndarray],
        info: dict[str, Any],
        keep_step: bool = False,
    ) -> dict[str, Any]:
        """The batched info after resetting worlds ``ids`` (``info``: the step's, updated in
        the reset worlds as a vector env's autoreset does: the reset info replaces the step's,
        whose keys the reset does not give stay unmasked there)."""
        n = self.num_envs
        reset = self.task.reset_info(ids)
        if not keep_step:
            critic = np.zeros((n, groups["critic"].shape[1]), np.float32)
            info = {"reward_terms": {}, "observations": {"critic": critic}}
            info |= {key: np.zeros(n, values.dtype) for key, values in reset.items()}
        info["observations"]["critic"] = info["observations"]["critic"].copy()
        info["observations"]["critic"][ids] = groups["critic"]
        info["observations"]["_critic"] = np.ones(n, bool)
        # every world's info holds both dicts (a reset's reward_terms empty), as in a vector env
        info["_observations"] = info["_reward_terms"] = np.ones(n, bool)
        for key, values in reset.items():
            info[key] = info[key].copy()
            info[key][ids] = values
            info[f"_{key}"] = np.ones(n, bool)
        # the reset worlds' info has no step entries
        stepped = np.ones(n, bool)
        stepped[ids] = False
        for key in STEP_ONLY_INFO:
            if key in info:
                info[f"_{key}"] = info[f"_{key}"] & stepped
        terms = info["reward_terms"]
        for k in [k for k in terms if not k.startswith("_")]:
            terms[f"_{k}"] = terms[f"_{k}"] & stepped
        return info

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release: the worlds live in this process."""


def _masked(info: dict[str, Any], mask: np.ndarray) -> dict[str, Any]:
    """A copy of a batched ``info`` whose masks are restricted to ``mask`` (the
    ``final_info`` of the worlds that ended)."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        if key in ("final_obs", "_final_obs"):
            continue
        if isinstance(value, dict):
            out[key] = _masked(value, mask)
        elif key.startswith("_"):
            out[key] = value & mask
        else:
            out[key] = value.copy() if isinstance(value, np.ndarray) else value
    return out
