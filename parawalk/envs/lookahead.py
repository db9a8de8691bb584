"""The reference along each world's coming policy steps, looked up a block of steps at a time.

A policy step reads the reference at fixed offsets after the step's start (half a step for the
targets, a whole step for the rewards and observations). One lookup of a reference is tens of
numpy calls whatever the number of times it interpolates, so looking it up at every step costs
one world as much as a block of steps: :class:`ReferenceLookahead` interpolates
``block`` steps of a world at once and then hands out one row per step. The times are those a
step-by-step lookup uses (each step's start is the previous start plus ``dt``, accumulated in the
same order), so the states are the same to the bit.
"""

from __future__ import annotations

import numpy as np

from parawalk.envs.reference import ReferenceMotion, ReferenceState, SpeedLibrary

#: steps a lookup interpolates for each world, by default
BLOCK = 32
#: world-steps the blocks of all worlds hold at most, by default (a few megabytes)
MAX_ROWS = 2048


class ReferenceLookahead:
    """The reference at ``offsets`` after the start of each world's coming policy steps.

    Args:
        reference: the task's reference.
        quat_adr: ``qpos`` addresses of the quaternions (renormalised after interpolation).
        dt: the policy step (s).
        offsets: times after a step's start at which the step reads the reference (s).
        nworld: number of worlds.
        block: steps interpolated per lookup of a world (default :data:`BLOCK`, fewer when
            the worlds are many, so that the blocks of all worlds hold at most
            :data:`MAX_ROWS` world-steps: many worlds already share one lookup's cost).
    """

    def __init__(
        self,
        reference: ReferenceMotion | SpeedLibrary,
        quat_adr: np.ndarray,
        dt: float,
        offsets: tuple[float, ...],
        nworld: int,
        block: int | None = None,
    ) -> None:
        block = max(1, min(BLOCK, MAX_ROWS // nworld)) if block is None else block
        if block < 1:
            raise ValueError(f"a lookahead block needs at least one step, not {block}")
        self.reference = reference
        self.quat_adr = quat_adr
        self.dt = dt
        self.offsets = np.asarray(offsets, dtype=float)
        self.block = block
        motion = reference.motions[0] if isinstance(reference, SpeedLibrary) else reference
        self._nq, self._nv = motion.qpos.shape[1], motion.qvel.shape[1]
        self._nu = motion.tau.shape[1]
        self._feet = motion.feet.shape[1:]
        width = self._nq + self._nv + self._nu + int(np.prod(self._feet)) + 3 + 1
        #: the rows of each world's block: (nworld, block, offsets, packed state)
        self._rows = np.empty((nworld, block, len(self.offsets), width))
        #: each world's next row; ``block`` means none is left
        self._cursor = np.full(nworld, block)
        self._worlds = np.arange(nworld)

    def restart(self, ids: np.ndarray) -> None:
        """Worlds ``ids`` start a new episode: their next step looks the reference up afresh."""
        self._cursor[ids] = self.block

    def next(self, time: np.ndarray, speed: np.ndarray) -> list[ReferenceState]:
        """The reference at each offset after the current step of every world (``time``: each
        world's current time, ``speed``: its command), one :class:`ReferenceState` per offset;
        each world then moves on by one step."""
        empty = np.flatnonzero(self._cursor >= self.block)
        if len(empty):
            self._fill(empty, time[empty], speed[empty])
        rows = self._rows[self._worlds, self._cursor]
        self._cursor += 1
        return [self._state(rows[:, j]) for j in range(len(self.offsets))]

    def _fill(self, ids: np.ndarray, time: np.ndarray, speed: np.ndarray) -> None:
        """Interpolate the next ``block`` steps of worlds ``ids`` from their current times."""
        starts = np.empty((len(ids), self.block))
        starts[:, 0] = time
        starts[:, 1:] = self.dt
        starts = np.add.accumulate(starts, axis=1)  # as the step-by-step ``time += dt``
        times = (starts[:, :, None] + self.offsets).ravel()
        speeds = np.repeat(speed, self.block * len(self.offsets))
        s = self.reference.states(times, self.quat_adr, speeds)
        packed = np.concatenate(
            [s.qpos, s.qvel, s.tau, s.feet.reshape(len(times), -1), s.com, s.phase[:, None]],
            axis=1,
        )
        self._rows[ids] = packed.reshape(len(ids), self.block, len(self.offsets), -1)
        self._cursor[ids] = 0

    def _state(self, rows: np.ndarray) -> ReferenceState:
        """The packed ``rows`` (n, width) as a reference state of views."""
        nq, nv, nu = self._nq, self._nv, self._nu
        feet = nq + nv + nu
        return ReferenceState(
            qpos=rows[:, :nq],
            qvel=rows[:, nq : nq + nv],
            tau=rows[:, nq + nv : feet],
            feet=rows[:, feet:-4].reshape(len(rows), *self._feet),
            com=rows[:, -4:-1],
            phase=rows[:, -1],
        )
