"""Many worlds of one MuJoCo model, stepped together: the physics under every walking env.

:class:`BatchPhysics` keeps ``nworld`` simulations in a :class:`mujoco.batch.Batch` (one
``MjData`` per world, stepped on a C thread pool without the GIL; bit-identical to a loop of
``mj_step`` over one ``MjData`` per world, whatever the thread count). A step takes a control per
world and substep, so the action latency of domain randomisation is a row of the previous
controls; it records the sensors after every substep (the loop closures are checked at each)
and then computes the position and velocity stages at the new state, so that the sensors and
kinematics describe the state the policy observes.

The environments read only ``qpos``, ``qvel`` and ``sensordata`` (see
:mod:`parawalk.envs.scene` for the sensors), so another engine with the same interface, such as
:class:`parawalk.envs.warp_physics.WarpPhysics` (MuJoCo Warp), can replace this one.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from mujoco import batch

#: warnings that mean the world's physics diverged (MuJoCo then resets that world)
_DIVERGED = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS)


class BatchPhysics:
    """``nworld`` simulations of ``model`` on ``nthread`` threads (0: one per CPU).

    Attributes:
        model: the model of every world (until :meth:`set_models` gives each its own).
        nworld: number of worlds.
        qpos, qvel: live ``(nworld, nq)`` and ``(nworld, nv)`` views of the states.
        sensordata: ``(nworld, nsensordata)``: position and velocity sensors at the current
            state, acceleration sensors (forces) of the last substep.
    """

    def __init__(self, model: mujoco.MjModel, nworld: int, nthread: int = 1) -> None:
        self.model = model
        self.nworld = nworld
        self._batch = batch.Batch(model, nworld, nthread, persistent=True)
        self.qpos = self._batch.bind("qpos")
        self.qvel = self._batch.bind("qvel")
        self._ctrl = self._batch.bind("ctrl")
        self.sensordata = self._batch.bind("sensordata")
        self._substeps: np.ndarray | None = None  # the records' buffer, reused step to step

    @property
    def nthread(self) -> int:
        """Threads that step the worlds."""
        return self._batch.nthread

    def set_models(self, models: mujoco.MjModel | Sequence[mujoco.MjModel]) -> None:
        """Run world ``i`` on ``models[i]``, or every world on one caller model (domain
        randomisation edits them in place: set them again after editing one)."""
        self._batch.set_models(models)

    def set_state(
        self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, ctrl: np.ndarray
    ) -> None:
        """Worlds ``ids`` start afresh at these states and controls (time 0, no warm start),
        their forward dynamics computed so that the sensors describe them."""
        ids = np.asarray(ids, dtype=np.int32)
        self._batch.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)
        self.qpos[ids] = qpos
        self.qvel[ids] = qvel
        self._ctrl[ids] = ctrl
        self._batch.forward(ids)

    def step(self, ctrl: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Advance every world by ``nstep`` substeps, ``ctrl[:, k]`` applied during substep ``k``.

        Args:
            ctrl: ``(nworld, nstep, nu)`` controls.

        Returns:
            ``substeps``: ``(nworld, nstep, nsensordata)``, the sensors recorded after each
            substep (as after ``mj_step``, they describe the state at the start of that
            substep, so row 0 is the state before the call); ``unstable``: ``(nworld,)``, the
            world's physics diverged during the call (MuJoCo's bad-acceleration or bad-position
            warning, or a non-finite state).
        """
        nstep = ctrl.shape[1]
        before = self._warnings()
        reuse = self._substeps is not None and self._substeps.shape[1] == nstep
        records = self._batch.rollout(
            nstep,
            control=ctrl,
            record=("sensordata",),
            out={"sensordata": self._substeps} if reuse else None,
        )
        self._substeps = records["sensordata"]
        self._batch.forward(stage=mujoco.mjtStage.mjSTAGE_VEL)
        unstable = (self._warnings() > before) | ~np.isfinite(self.qpos).all(axis=1)
        return self._substeps, unstable

    def _warnings(self) -> np.ndarray:
        """Count of divergence warnings per world."""
        return sum(self._batch.warning[:, int(w), 1] for w in _DIVERGED)

    def get_data(self, world: int, data: mujoco.MjData) -> mujoco.MjData:
        """Copy world ``world``'s whole ``MjData`` (state and derived fields) into ``data``."""
        return self._batch.get_data(world, data)
