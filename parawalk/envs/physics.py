"""The physics under every walking env: worlds of one MuJoCo model, stepped together.

:class:`BatchPhysics` keeps ``nworld`` simulations in a :class:`mujoco.batch.Batch` (one
``MjData`` per world, stepped on a C thread pool without the GIL; bit-identical to a loop of
``mj_step`` over one ``MjData`` per world, whatever the thread count). A step takes a control per
world and substep, so the action latency of domain randomisation is a row of the previous
controls; it records the sensors after every substep (the loop closures are checked at each)
and then computes the position and velocity stages at the new state, so that the sensors and
kinematics describe the state the policy observes.

:class:`WorldPhysics` is the same for one world, the single environment's: one ``MjData``
stepped by :mod:`mujoco.rollout` in the calling thread, which spares one world the batch's
calls; its states, records and sensors are those of :class:`BatchPhysics` to the bit.

The environments read only ``qpos``, ``qvel`` and ``sensordata`` (see
:mod:`parawalk.envs.scene` for the sensors), so another engine with the same interface, such as
:class:`parawalk.envs.warp_physics.WarpPhysics` (MuJoCo Warp), can replace these.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from mujoco import batch, rollout

#: warnings that mean the world's physics diverged (MuJoCo then resets that world)
_DIVERGED = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS)
_DIVERGED_INDEX = np.array([int(w) for w in _DIVERGED])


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


class WorldPhysics:
    """One simulation of ``model`` on one ``MjData``: :class:`BatchPhysics` of one world, with its
    interface and its results to the bit, stepped by :mod:`mujoco.rollout` in the calling thread
    from the state and warm start it holds.

    As a :class:`mujoco.batch.Batch` rollout does, a step whose warning counters rise stops at
    the substep where they rose, its remaining records repeating that one: such a step is run
    again from its start, one ``mj_step`` at a time.

    Attributes:
        model: the world's model.
        nworld: 1.
        qpos, qvel: live ``(1, nq)`` and ``(1, nv)`` views of the state.
        sensordata: ``(1, nsensordata)``, as :attr:`BatchPhysics.sensordata`.
    """

    nworld = 1

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self._data = mujoco.MjData(model)
        self.qpos = self._data.qpos[None]
        self.qvel = self._data.qvel[None]
        self.sensordata = self._data.sensordata[None]
        self._rollout = rollout.Rollout(nthread=0)
        self._spec = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._start = np.empty((1, mujoco.mj_stateSize(model, self._spec)))
        self._warmstart = np.empty((1, model.nv))
        self._substeps: np.ndarray | None = None

    def set_models(self, models: mujoco.MjModel | Sequence[mujoco.MjModel]) -> None:
        """Run on ``models`` (one model, or a sequence of one)."""
        self.model = models if isinstance(models, mujoco.MjModel) else models[0]

    def set_state(
        self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, ctrl: np.ndarray
    ) -> None:
        """Start afresh at this state and control (``ids``: ``[0]``), as
        :meth:`BatchPhysics.set_state`."""
        m, d = self.model, self._data
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:], d.ctrl[:] = qpos[0], qvel[0], ctrl[0]
        mujoco.mj_forward(m, d)

    def write_state(self, world: int, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Move to ``qpos``, ``qvel``, the warm start and time kept."""
        self._data.qpos[:], self._data.qvel[:] = qpos, qvel

    def step(self, ctrl: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Advance by ``nstep`` substeps, ``ctrl[0, k]`` applied during substep ``k``; returns the
        records and ``unstable`` as :meth:`BatchPhysics.step`."""
        m, d = self.model, self._data
        nstep = ctrl.shape[1]
        if self._substeps is None or self._substeps.shape[1] != nstep:
            self._substeps = np.empty((1, nstep, m.nsensordata))
        counts = d.warning.number.copy()
        mujoco.mj_getState(m, d, self._start[0], self._spec)
        self._warmstart[0] = d.qacc_warmstart
        self._rollout.rollout(
            [m],
            [d],
            self._start,
            np.ascontiguousarray(ctrl, dtype=float),
            skip_checks=True,
            nstep=nstep,
            initial_warmstart=self._warmstart,
            sensordata=self._substeps,
        )
        if (d.warning.number != counts).any():
            self._step_to_warning(ctrl, counts)
        mujoco.mj_fwdPosition(m, d)  # the new state's stages, as Batch.forward computes them
        mujoco.mj_sensorPos(m, d)
        mujoco.mj_fwdVelocity(m, d)
        mujoco.mj_sensorVel(m, d)
        diverged = (d.warning.number - counts)[_DIVERGED_INDEX].sum() > 0
        unstable = diverged or not np.isfinite(d.qpos).all()
        return self._substeps, np.array([unstable])

    def _step_to_warning(self, ctrl: np.ndarray, counts: np.ndarray) -> None:
        """Run the step again from its start, stopping after the substep whose warnings rise."""
        m, d = self.model, self._data
        mujoco.mj_setState(m, d, self._start[0], self._spec)
        d.qacc_warmstart[:] = self._warmstart[0]
        d.warning.number[:] = counts
        records = self._substeps[0]
        for k in range(ctrl.shape[1]):
            d.ctrl[:] = ctrl[0, k]
            mujoco.mj_step(m, d)
            records[k] = d.sensordata
            if (d.warning.number != counts).any():
                records[k + 1 :] = records[k]
                return

    def get_data(self, world: int, data: mujoco.MjData) -> mujoco.MjData:
        """Copy the whole ``MjData`` (state and derived fields) into ``data``."""
        mujoco.mj_copyData(data, self.model, self._data)
        return data
