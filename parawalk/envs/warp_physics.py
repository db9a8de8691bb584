"""Batched physics on MuJoCo Warp: the GPU back-end of the walking environment's simulation.

:class:`WarpPhysics` has the interface of the CPU :class:`~parawalk.envs.physics.BatchPhysics`
(``mujoco.batch.Batch``): ``nworld`` copies of one model, stepped together, with host numpy
arrays in and out, so that the environment can take either. The worlds run in MuJoCo Warp
(``mujoco_warp``) in float32, on a CUDA device when there is one and on Warp's CPU back-end
otherwise (correct, but much slower than ``mujoco.batch``: it is there to test against C
MuJoCo without a GPU).

Each :meth:`WarpPhysics.step` copies the controls to the device and the substeps' sensor data
back, and the properties copy the state back, because the environment computes observations and
rewards in numpy. On a GPU this host copy each step is the bound to lift next, by keeping the
observations (and rewards) on the device.

MuJoCo Warp has no warning flags: the divergence that C MuJoCo reports as a bad position,
velocity or acceleration (non-finite, or larger than ``mjMAXVAL``) is checked here after each
substep, and the world is then reset to the model's defaults as C MuJoCo resets it, so that its
non-finite values do not reach the solver again.
"""

from __future__ import annotations

import mujoco
import mujoco_warp as mjw
import numpy as np
import warp as wp

#: C MuJoCo's bound on a valid position, velocity or acceleration (``mjMAXVAL``)
_MAXVAL = wp.constant(wp.float32(1.0e10))

#: most contacts of one geom pair (a box on a box: 8; a box on a plane gives 4)
_CONTACTS_PER_PAIR = 8


@wp.func
def _is_bad(x: float) -> bool:
    """C MuJoCo's ``mju_isBad``: NaN, or larger in magnitude than ``mjMAXVAL``."""
    return not (wp.abs(x) <= _MAXVAL)


@wp.func
def _world_is_bad(
    world: int, qpos: wp.array2d[float], qvel: wp.array2d[float], qacc: wp.array2d[float]
) -> bool:
    """Whether a world's position, velocity or acceleration has a bad entry."""
    for j in range(qpos.shape[1]):
        if _is_bad(qpos[world, j]):
            return True
    for j in range(qvel.shape[1]):  # noqa: SIM110 (Warp functions have no generators)
        if _is_bad(qvel[world, j]) or _is_bad(qacc[world, j]):
            return True
    return False


@wp.kernel
def _write_states(
    ids: wp.array[int],
    qpos: wp.array2d[float],
    qvel: wp.array2d[float],
    ctrl: wp.array2d[float],
    time_out: wp.array[float],
    qpos_out: wp.array2d[float],
    qvel_out: wp.array2d[float],
    ctrl_out: wp.array2d[float],
    act_out: wp.array2d[float],
    qacc_warmstart_out: wp.array2d[float],
):
    """Row ``i`` of the given states becomes world ``ids[i]``'s, at time 0, no warm start."""
    i = wp.tid()
    world = ids[i]
    time_out[world] = 0.0
    for j in range(qpos.shape[1]):
        qpos_out[world, j] = qpos[i, j]
    for j in range(qvel.shape[1]):
        qvel_out[world, j] = qvel[i, j]
        qacc_warmstart_out[world, j] = 0.0
    for j in range(ctrl.shape[1]):
        ctrl_out[world, j] = ctrl[i, j]
    for j in range(act_out.shape[1]):
        act_out[world, j] = 0.0


@wp.kernel
def _set_ctrl(ctrl: wp.array3d[float], substep: int, ctrl_out: wp.array2d[float]):
    """Every world's control of one substep of a call."""
    world, j = wp.tid()
    ctrl_out[world, j] = ctrl[world, substep, j]


@wp.kernel
def _after_substep(
    qpos0: wp.array[float],
    substep: int,
    sensordata: wp.array2d[float],
    qacc: wp.array2d[float],
    qpos_out: wp.array2d[float],
    qvel_out: wp.array2d[float],
    qacc_warmstart_out: wp.array2d[float],
    substep_sensordata_out: wp.array3d[float],
    unstable_out: wp.array[int],
):
    """Record a substep's sensor data; flag and reset a world whose state or qacc is bad."""
    world = wp.tid()
    for j in range(sensordata.shape[1]):
        substep_sensordata_out[world, substep, j] = sensordata[world, j]
    if _world_is_bad(world, qpos_out, qvel_out, qacc):
        unstable_out[world] = 1
        for j in range(qpos_out.shape[1]):
            qpos_out[world, j] = qpos0[j]
        for j in range(qvel_out.shape[1]):
            qvel_out[world, j] = 0.0
            qacc_warmstart_out[world, j] = 0.0


@wp.kernel
def _zero_columns(columns: wp.array[int], sensordata_out: wp.array2d[float]):
    """Zero the given sensordata columns of every world."""
    world, j = wp.tid()
    sensordata_out[world, columns[j]] = 0.0


@wp.kernel
def _copy_columns(
    columns: wp.array[int], keep: wp.array[int], src: wp.array2d[float], dst: wp.array2d[float]
):
    """Copy the given sensordata columns of the worlds whose ``keep`` is set."""
    world, j = wp.tid()
    if keep[world]:
        dst[world, columns[j]] = src[world, columns[j]]


def _contact_capacity(model: mujoco.MjModel) -> int:
    """An upper bound on the contacts of one world: the pairs that can collide times 8.

    A pair can collide when its geoms are on different bodies and one's contype meets the
    other's conaffinity (the parent-child filter would only lower the bound), or when it is an
    explicit ``<pair>``.
    """
    ngeom = model.ngeom
    first, second = np.triu_indices(ngeom, k=1)
    compatible = (model.geom_contype[first] & model.geom_conaffinity[second]) | (
        model.geom_contype[second] & model.geom_conaffinity[first]
    )
    separate = model.geom_bodyid[first] != model.geom_bodyid[second]
    npair = int(np.count_nonzero((compatible != 0) & separate)) + model.npair
    return max(1, npair) * _CONTACTS_PER_PAIR


def _constraint_capacity(model: mujoco.MjModel, ncontact: int) -> int:
    """An upper bound on the constraint rows of one world with at most ``ncontact`` contacts.

    An equality has at most 6 rows (a weld), a limited joint or tendon and a dof or tendon with
    friction loss one each, and a contact ``2 (condim - 1)`` with a pyramidal cone, ``condim``
    with an elliptic one.
    """
    condim = int(max(model.geom_condim.max(initial=1), model.pair_dim.max(initial=1)))
    if model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL:
        rows_per_contact = max(1, 2 * (condim - 1))
    else:
        rows_per_contact = condim
    return (
        6 * model.neq
        + int(np.count_nonzero(model.jnt_limited))
        + int(np.count_nonzero(model.tendon_limited))
        + int(np.count_nonzero(model.dof_frictionloss))
        + int(np.count_nonzero(model.tendon_frictionloss))
        + ncontact * rows_per_contact
    )


class WarpPhysics:
    """``nworld`` copies of a MuJoCo model stepped together on MuJoCo Warp.

    The interface of :class:`~parawalk.envs.physics.BatchPhysics`: host float64 arrays in and
    out; after :meth:`step` ``sensordata`` has the position and velocity sensors of the new
    state and the acceleration sensors (actuator and contact forces) of the last substep, as a
    persistent ``mujoco.batch.Batch`` has them; after :meth:`set_state` all of them describe
    the new state. The worlds start at the model's defaults (``qpos0``, at rest).

    The first instance in a process compiles MuJoCo Warp's kernels for the model's features
    (about 95 s on 2 CPU cores; Warp caches them in ``~/.cache/warp`` for later processes).
    """

    def __init__(self, model: mujoco.MjModel, nworld: int, device: str | None = None) -> None:
        """Put ``model`` and ``nworld`` worlds on ``device`` (Warp's preferred one by default).

        The contact and constraint buffers are sized from the model's bounds (see
        :func:`_contact_capacity`) rather than MuJoCo Warp's guess, whose constraint default
        is below what the welded leg loops and two feet in contact need.
        """
        wp.init()
        self.model = model
        self.nworld = nworld
        self._device = wp.get_device(device)
        ncontact = _contact_capacity(model)
        acc_stage = model.sensor_needstage == mujoco.mjtStage.mjSTAGE_ACC
        acc_columns = np.concatenate(
            [
                np.arange(adr, adr + dim)
                for adr, dim in zip(
                    model.sensor_adr[acc_stage], model.sensor_dim[acc_stage], strict=True
                )
            ]
            + [np.zeros(0, dtype=np.int64)]
        )
        with wp.ScopedDevice(self._device):
            self._m = mjw.put_model(model)
            self._d = mjw.make_data(
                model,
                nworld=nworld,
                nconmax=ncontact,
                njmax=_constraint_capacity(model, ncontact),
            )
            self._qpos0 = wp.array(model.qpos0, dtype=float)
            self._acc_columns = wp.array(acc_columns.astype(np.int32), dtype=int)
            self._sensordata_before = wp.zeros_like(self._d.sensordata)
            self._every_world = wp.ones(nworld, dtype=int)
            self._unstable = wp.zeros(nworld, dtype=int)
            mjw.forward(self._m, self._d)

    @property
    def qpos(self) -> np.ndarray:
        """Generalized positions, (nworld, nq)."""
        return self._d.qpos.numpy().astype(np.float64)

    @property
    def qvel(self) -> np.ndarray:
        """Generalized velocities, (nworld, nv)."""
        return self._d.qvel.numpy().astype(np.float64)

    @property
    def sensordata(self) -> np.ndarray:
        """Sensor data, (nworld, nsensordata): position and velocity sensors at the state."""
        return self._d.sensordata.numpy().astype(np.float64)

    def set_state(
        self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, ctrl: np.ndarray
    ) -> None:
        """Worlds ``ids`` get these states (n x nq, n x nv, n x nu), time 0, no warm start.

        Then their forward dynamics is computed (``mj_forward``, as ``BatchPhysics`` does), so
        that all their sensors describe the new state; the other worlds keep their state and
        sensor data.
        """
        ids = np.asarray(ids, dtype=np.int32)
        if ids.size == 0:
            return
        d = self._d
        with wp.ScopedDevice(self._device):
            wp.launch(
                _write_states,
                dim=ids.size,
                inputs=[
                    wp.array(ids, dtype=int),
                    wp.array(np.asarray(qpos, dtype=np.float32)),
                    wp.array(np.asarray(qvel, dtype=np.float32)),
                    wp.array(np.asarray(ctrl, dtype=np.float32)),
                ],
                outputs=[d.time, d.qpos, d.qvel, d.ctrl, d.act, d.qacc_warmstart],
            )
            keep = np.ones(self.nworld, dtype=np.int32)
            keep[ids] = 0
            wp.copy(self._sensordata_before, d.sensordata)
            mjw.forward(self._m, d)
            self._restore_acceleration_sensors(wp.array(keep, dtype=int))

    def step(self, ctrl: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Run ``nstep`` mj_step's; before substep ``k`` every world's ctrl is ``ctrl[:, k]``.

        ``ctrl`` is (nworld, nstep, nu). Returns the sensor data recorded after each substep,
        (nworld, nstep, nsensordata), which as after ``mj_step`` describes the state before
        that substep, and which worlds diverged during the call, (nworld,) bool. Afterwards the
        position and velocity stages are computed at the new state.

        A substep is MuJoCo Warp's ``step2`` then ``step1``: the state before the first
        substep already has its position and velocity stages, as a persistent
        ``mujoco.batch.Batch`` has them after ``step(stage=mjSTAGE_VEL)``.
        """
        ctrl = np.asarray(ctrl, dtype=np.float32)
        nstep = ctrl.shape[1]
        d = self._d
        with wp.ScopedDevice(self._device):
            ctrl_device = wp.array(ctrl)
            substep_sensordata = wp.empty((self.nworld, nstep, self.model.nsensordata))
            self._unstable.zero_()
            if self._acc_columns.size:
                # the acceleration sensors restart from zero, as after step1 (touch sensors sum)
                wp.launch(
                    _zero_columns,
                    dim=(self.nworld, self._acc_columns.size),
                    inputs=[self._acc_columns],
                    outputs=[d.sensordata],
                )
            for k in range(nstep):
                wp.launch(
                    _set_ctrl, dim=(self.nworld, self.model.nu), inputs=[ctrl_device, k, d.ctrl]
                )
                mjw.step2(self._m, d)
                wp.launch(
                    _after_substep,
                    dim=self.nworld,
                    inputs=[self._qpos0, k, d.sensordata, d.qacc],
                    outputs=[d.qpos, d.qvel, d.qacc_warmstart, substep_sensordata, self._unstable],
                )
                if k < nstep - 1:
                    mjw.step1(self._m, d)
            wp.copy(self._sensordata_before, d.sensordata)
            mjw.step1(self._m, d)
            self._restore_acceleration_sensors(self._every_world)
            return (
                substep_sensordata.numpy().astype(np.float64),
                self._unstable.numpy().astype(bool),
            )

    def _restore_acceleration_sensors(self, keep: wp.array) -> None:
        """The acceleration sensors of the worlds ``keep`` marks get back the values of
        ``_sensordata_before``: MuJoCo Warp's ``step1`` and ``forward`` clear all of the
        sensor data, and these worlds' acceleration sensors must keep their last substep's."""
        if self._acc_columns.size:
            wp.launch(
                _copy_columns,
                dim=(self.nworld, self._acc_columns.size),
                inputs=[self._acc_columns, keep, self._sensordata_before],
                outputs=[self._d.sensordata],
            )
