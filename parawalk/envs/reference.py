"""Reference motions for imitation: loading, interpolation, gait phase, actuator targets.

A :class:`ReferenceMotion` holds an OCP gait in MuJoCo's conventions (``qpos``, ``qvel``); it
is built from a :class:`parawalk.gaits.reference_gait.ReferenceGait` (or
its ``.npz`` file) with :func:`load_reference`, or as a standing reference with :func:`standing`.

The actuated joints of the simulation (the motors of the complete model, the serial joints of
the simplified one) are joints of the reference configuration too, so their targets are read
from the reference ``qpos``; the feed-forward torques are the OCP's actuator torques, in actuator
order. A reference of the complete model is put on the closure manifold node by node (keeping
its base and serial-joint motion), so resetting the simulation onto it closes the loops.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin

from parawalk.gaits.feasibility import Feasibility, gait_feasibility
from parawalk.gaits.preparation import (
    check_feasible,
    prepared_gait,
    shipped_gait,
    shipped_library,
)
from parawalk.gaits.reference_gait import (
    ReferenceGait,
    cycle_phase,
)
from parawalk.robots import Robot
from parawalk.robots.closed_loop_kinematics import closure_jacobian


@dataclass
class ReferenceState:
    """The reference at one instant, or at one instant per world (a leading axis on every
    field); MuJoCo conventions, actuator order for ``tau``."""

    qpos: np.ndarray
    qvel: np.ndarray
    tau: np.ndarray
    feet: np.ndarray
    com: np.ndarray
    phase: float | np.ndarray


class _Lookup:
    """:meth:`state`, one instant of the ``states`` lookup of a reference."""

    def state(
        self, time: float, quat_adr: np.ndarray, speed: float | None = None
    ) -> ReferenceState:
        """The reference at ``time`` (commanded at ``speed``, if the reference takes one):
        ``states`` of one time."""
        s = self.states(  # type: ignore[attr-defined]
            np.array([time], dtype=float), quat_adr, None if speed is None else np.array([speed])
        )
        return ReferenceState(
            s.qpos[0], s.qvel[0], s.tau[0], s.feet[0], s.com[0], float(s.phase[0])
        )


@dataclass
class ReferenceMotion(_Lookup):
    """A reference trajectory on the simulation's model.

    Attributes:
        t: node times (N+1,), starting at 0.
        qpos, qvel: MuJoCo state at the nodes (N+1, nq) and (N+1, nv).
        tau: actuator torques on the intervals (N, nu), actuator order.
        feet: sole positions in the world (N+1, feet, 3), in the order of the robot's legs.
        com: centre of mass (N+1, 3).
        contacts: feet in contact (N+1, feet).
        speed: commanded forward speed (m/s), 0 for a standing reference.
        cycle: ``(start, period, walking)`` of the gait cycle in the reference's time (see
            :func:`parawalk.gaits.reference_gait.cycle_phase`): the phase is 0 at the first
            lift-off; a period of 0 (a standing reference) gives phase 0 throughout.
        variant: model variant the reference was computed for.
        step_heights: ground height under the landing foot of each step (m), the gait's
            (:attr:`parawalk.gaits.Gait.step_heights`); empty on flat ground.
    """

    t: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray
    tau: np.ndarray
    feet: np.ndarray
    com: np.ndarray
    contacts: np.ndarray
    speed: float
    cycle: tuple[float, float, float]
    variant: str
    step_heights: tuple[float, ...] = ()
    #: the interpolated fields side by side, one row per node (built on first use)
    _table: np.ndarray | None = dataclasses.field(default=None, init=False, repr=False)
    #: (nquat, 4) qpos indices of the quaternions, by the addresses given to :meth:`states`
    _quats: dict[bytes, np.ndarray] = dataclasses.field(
        default_factory=dict, init=False, repr=False
    )

    @property
    def duration(self) -> float:
        """Length of the reference (s)."""
        return float(self.t[-1])

    @property
    def speed_range(self) -> tuple[float, float]:
        """Forward speeds the reference can be commanded at: its own speed only."""
        return self.speed, self.speed

    def states(
        self, times: np.ndarray, quat_adr: np.ndarray, speeds: np.ndarray | None = None
    ) -> ReferenceState:
        """Linear interpolation at each of ``times`` (clamped to the reference), quaternions
        renormalised (``quat_adr``: qpos addresses of the quaternions); every field gets a
        leading axis of ``len(times)``. Torques are piecewise constant. ``speeds`` is ignored:
        the motion has one speed (a :class:`SpeedLibrary` blends several)."""
        times = np.asarray(times, dtype=float)
        rows, tau = self.rows(times)
        return _state(rows, tau, times, self, quat_adr)

    def rows(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The fields ``qpos, qvel, feet, com`` side by side, linearly interpolated at each of
        ``times`` (clamped to the reference), and the torques of the intervals they fall in."""
        if self._table is None:
            n = len(self.t)
            self._table = np.hstack([self.qpos, self.qvel, self.feet.reshape(n, -1), self.com])
        t = self.t
        times = np.minimum(np.maximum(times, t[0]), t[-1])
        k = np.minimum(np.maximum(np.searchsorted(t, times, side="right") - 1, 0), len(t) - 2)
        a = ((times - t[k]) / (t[k + 1] - t[k]))[:, None]
        rows = (1.0 - a) * self._table[k] + a * self._table[k + 1]
        return rows, self.tau[np.minimum(k, len(self.tau) - 1)]

    def quaternions(self, quat_adr: np.ndarray) -> np.ndarray:
        """(nquat, 4) qpos indices of the quaternions at the addresses ``quat_adr``."""
        quats = self._quats.get(quat_adr.tobytes())
        if quats is None:
            quats = self._quats[quat_adr.tobytes()] = quat_adr[:, None] + np.arange(4)
        return quats


def _state(
    rows: np.ndarray,
    tau: np.ndarray,
    times: np.ndarray,
    motion: ReferenceMotion,
    quat_adr: np.ndarray,
) -> ReferenceState:
    """Interpolated rows of ``motion``'s fields (:meth:`ReferenceMotion.rows`) as a
    :class:`ReferenceState`, quaternions renormalised."""
    nq, nv = motion.qpos.shape[1], motion.qvel.shape[1]
    qpos = rows[:, :nq]
    quats = motion.quaternions(quat_adr)
    q = qpos[:, quats]
    qpos[:, quats] = q / np.sqrt(np.einsum("nqi,nqi->nq", q, q))[..., None]
    feet = rows[:, nq + nv : nq + nv + motion.feet[0].size].reshape(
        len(times), *motion.feet.shape[1:]
    )
    return ReferenceState(
        qpos=qpos,
        qvel=rows[:, nq : nq + nv],
        tau=tau,
        feet=feet,
        com=rows[:, -3:],
        phase=cycle_phase(times, *motion.cycle),
    )


@dataclass
class SpeedLibrary(_Lookup):
    """Reference motions of one gait timing at several forward speeds, commanded at any speed
    between the slowest and the fastest: the motions at the two nearest speeds are blended
    linearly in speed at the same time, hence at the same gait phase (they share their node
    times and cycle), as the velocity-command tasks of motion-imitation benchmarks use a library
    of clips.

    Attributes:
        motions: the motions, by increasing speed (at least two).
    """

    motions: list[ReferenceMotion]

    def __post_init__(self) -> None:
        self.motions = sorted(self.motions, key=lambda m: m.speed)
        if len(self.motions) < 2:
            raise ValueError(f"a speed library needs at least two motions, got {len(self.motions)}")
        first = self.motions[0]
        for m in self.motions[1:]:
            if m.variant != first.variant:
                raise ValueError(
                    f"the speed library mixes {first.variant!r} and {m.variant!r} motions"
                )
            if (
                m.cycle != first.cycle
                or m.t.shape != first.t.shape
                or not np.allclose(m.t, first.t)
            ):
                raise ValueError(
                    f"the motions at {first.speed} and {m.speed} m/s have different timings "
                    f"(cycles {first.cycle} and {m.cycle}, {len(first.t)} and {len(m.t)} nodes): "
                    "a speed library blends motions of one gait timing"
                )
        self.speeds = np.array([m.speed for m in self.motions])
        if np.any(np.diff(self.speeds) <= 0.0):
            raise ValueError(f"the speed library has two motions at one speed: {self.speeds}")

    @property
    def t(self) -> np.ndarray:
        """Node times, shared by the motions."""
        return self.motions[0].t

    @property
    def duration(self) -> float:
        """Length of the motions (s)."""
        return self.motions[0].duration

    @property
    def cycle(self) -> tuple[float, float, float]:
        """The shared gait cycle (see :attr:`ReferenceMotion.cycle`)."""
        return self.motions[0].cycle

    @property
    def variant(self) -> str:
        """Model variant the motions were computed for."""
        return self.motions[0].variant

    @property
    def speed_range(self) -> tuple[float, float]:
        """Slowest and fastest speeds of the library (m/s)."""
        return float(self.speeds[0]), float(self.speeds[-1])

    @property
    def speed(self) -> float:
        """The middle of :attr:`speed_range`: the command before any is drawn."""
        return 0.5 * sum(self.speed_range)

    def states(
        self, times: np.ndarray, quat_adr: np.ndarray, speeds: np.ndarray | None = None
    ) -> ReferenceState:
        """The blended reference at each of ``times``, the i-th commanded at ``speeds[i]``
        (clamped to :attr:`speed_range`; ``None``: :attr:`speed`): the two motions around the
        speed interpolated in time, then linearly in speed; quaternions renormalised."""
        times = np.asarray(times, dtype=float)
        speeds = np.full(len(times), self.speed) if speeds is None else np.asarray(speeds, float)
        speeds = np.minimum(np.maximum(speeds, self.speeds[0]), self.speeds[-1])
        j = np.minimum(np.searchsorted(self.speeds, speeds, side="right") - 1, len(self.speeds) - 2)
        w = (speeds - self.speeds[j]) / (self.speeds[j + 1] - self.speeds[j])
        rows: Any = 0.0
        tau: Any = 0.0
        for i in np.unique(np.concatenate([j, j + 1])):  # only the motions some world needs
            weight = (np.where(j == i, 1.0 - w, 0.0) + np.where(j + 1 == i, w, 0.0))[:, None]
            r, u = self.motions[i].rows(times)
            rows, tau = rows + weight * r, tau + weight * u
        return _state(rows, tau, times, self.motions[0], quat_adr)


def from_gait(gait: ReferenceGait, robot: Robot) -> ReferenceMotion:
    """Convert a gait computed for ``robot``'s variant into a :class:`ReferenceMotion`.

    Raises:
        ValueError: the gait was computed for another robot or variant, or its arrays do not fit
            the model.
    """
    if gait.robot and gait.robot != robot.name:
        raise ValueError(
            f"the gait is of the {gait.robot!r} robot, the environment simulates {robot.name!r}"
        )
    variant = gait.variant or robot.variant
    if variant != robot.variant:
        raise ValueError(
            f"the gait was computed for the {variant!r} model, the environment simulates the "
            f"{robot.variant!r} one: use actuation={variant!r} or a {robot.variant} gait"
        )
    tau = np.asarray(gait.tau, float)
    if tau.shape[1] != len(robot.actuated_joints):
        raise ValueError(
            f"gait torques have {tau.shape[1]} columns, expected {len(robot.actuated_joints)} "
            "actuators"
        )
    if robot.closures:
        q, v = close_trajectory(robot, np.asarray(gait.q, float), np.asarray(gait.v, float))
        gait = dataclasses.replace(gait, q=q, v=v)
    qpos, qvel = gait.to_mujoco(robot)
    t0 = float(gait.t[0])
    return ReferenceMotion(
        t=np.asarray(gait.t, float) - t0,
        qpos=qpos,
        qvel=qvel,
        tau=tau,
        feet=np.asarray(gait.feet, float)[:, :, :3],
        com=np.asarray(gait.com, float),
        contacts=np.asarray(gait.contacts, bool),
        speed=float(gait.metadata.get("speed", 0.0)),
        cycle=_shifted(gait.phase_timing(), t0),
        variant=robot.variant,
        step_heights=tuple(float(h) for h in gait.metadata.get("gait", {}).get("step_heights", ())),
    )


def _shifted(timing: tuple[float, float, float], t0: float) -> tuple[float, float, float]:
    """A gait's cycle timing (its own clock) in the reference's clock, which starts at ``t0``."""
    start, period, walking = timing
    return start - t0, period, walking


def close_trajectory(robot: Robot, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Put every node of a complete-model trajectory on the closure manifold, keeping its base
    and serial-joint motion (the motion the environment imitates): an optimal-control solution
    integrated without closure stabilisation drifts off the manifold."""
    q_closed, v_closed = np.empty_like(q), np.empty_like(v)
    guess = q[0]
    for k, (qk, vk) in enumerate(zip(q, v, strict=True)):
        start = guess.copy()
        start[:7] = qk[:7]
        serial = robot.q_index(robot.serial_joints)
        start[serial] = qk[serial]
        q_closed[k] = guess = robot.project(start, hold="serial")
        v_closed[k] = robot.project_velocity(guess, vk, hold="serial")
    return q_closed, v_closed


def standing_torques(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Smallest actuator torques holding ``q`` still in double support: the gravity forces not
    taken by the feet contacts and the loop closures (least squares, Pinocchio)."""
    model, data = robot.model, robot.model.createData()
    g = pin.computeGeneralizedGravity(model, data, q)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    rows = [pin.getFrameJacobian(model, data, f, pin.LOCAL) for f in robot.feet_frame_ids]
    if robot.closures:
        rows.append(closure_jacobian(model, model.createData(), robot.closures, q)[1])
    A = np.vstack(rows).T  # nv x (contact + closure rows)
    u, s, _ = np.linalg.svd(A)
    left_null = u[:, int(np.sum(s > 1e-9 * s[0])) :]
    B = robot.actuation_matrix
    return np.linalg.lstsq(left_null.T @ B, left_null.T @ g, rcond=None)[0]


def standing(robot: Robot, duration: float = 10.0, dt: float = 0.015) -> ReferenceMotion:
    """A constant reference at the nominal closed pose, with gravity-compensation torques."""
    n = int(np.ceil(duration / dt))
    qpos0 = robot.q_to_qpos(robot.q0)
    m = robot.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = qpos0
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    feet = np.array([d.site(s).xpos.copy() for s in robot.feet_frames])
    com = d.subtree_com[m.body(robot.cfg.base_body).id].copy()
    return ReferenceMotion(
        t=np.arange(n + 1) * dt,
        qpos=np.tile(qpos0, (n + 1, 1)),
        qvel=np.zeros((n + 1, m.nv)),
        tau=np.tile(standing_torques(robot, robot.q0), (n, 1)),
        feet=np.tile(feet, (n + 1, 1, 1)),
        com=np.tile(com, (n + 1, 1)),
        contacts=np.ones((n + 1, len(feet)), bool),
        speed=0.0,
        cycle=(0.0, 0.0, 0.0),
        variant=robot.variant,
    )


#: references read from files, with the verdict on their gait
_FILE_REFERENCES: dict[tuple, tuple[Feasibility, ReferenceMotion]] = {}


def load_reference(
    source: Any,
    robot: Robot,
    duration: float = 10.0,
    extend: bool = True,
    allow_infeasible: bool = False,
    motion: str = "walk",
    stair_height: float = 0.05,
) -> ReferenceMotion | SpeedLibrary:
    """A :class:`ReferenceMotion` from ``source``: ``None`` (the shipped ``motion`` of the
    variant, the climb of ``stair_height`` for ``"stairs"``; without a shipped walk,
    :func:`standing`), ``"standing"``, a gait file path, a gait
    object, or a :class:`ReferenceMotion` or :class:`SpeedLibrary` (returned as is).

    ``duration`` is the length wanted (s): the standing reference lasts that long, and with
    ``extend`` a shorter walking gait (one whose metadata gives its step timing, as the OCP
    writes it) gets steady gait cycles inserted until it is that long
    (:func:`parawalk.gaits.extend.extend_gait`); any other gait is used as it is.

    A gait marked infeasible (:func:`check_feasible`) is refused unless ``allow_infeasible``.

    A reference read from a file is kept for the life of the process (keyed by the file, its
    modification time, the model and the arguments): putting a long complete-model walk on the
    closure manifold takes about a second, and vector environments in one process share it.

    Raises:
        FileNotFoundError: no gait file at ``source``, or no shipped ``motion`` other than the
            walk for the robot.
        InfeasibleGaitError: the gait is marked infeasible and ``allow_infeasible`` is false.
    """
    if isinstance(source, ReferenceMotion | SpeedLibrary):
        return source
    if source is None:
        source = shipped_gait(robot.variant, robot.name, motion, stair_height)
        if source is None:  # a robot that ships no walk: said, so no one trains it to stand
            warnings.warn(
                f"robot {robot.name!r} ships no {robot.variant} walk: the reference is standing "
                "(give a gait file to imitate a walk)",
                stacklevel=2,
            )
            source = "standing"
    if isinstance(source, str) and source == "standing":
        return standing(robot, duration)
    if isinstance(source, str | Path):
        path = Path(source).resolve()
        if not path.is_file():
            raise FileNotFoundError(f"gait file not found: {source}")
        key = (str(path), path.stat().st_mtime_ns, robot.name, robot.variant, duration, extend)
        if key in _FILE_REFERENCES:
            verdict, motion = _FILE_REFERENCES[key]
        else:
            gait = ReferenceGait.load(path)
            verdict, motion = gait_feasibility(gait.metadata), None
        if not allow_infeasible:  # before the conversion of a new file
            check_feasible(verdict, f"gait file {source}")
        if motion is None:
            motion = load_reference(gait, robot, duration, extend, allow_infeasible=True)
            _FILE_REFERENCES[key] = verdict, motion
        return motion
    return from_gait(prepared_gait(source, robot, duration, extend, allow_infeasible), robot)


def load_library(
    sources: tuple[Any, ...],
    robot: Robot,
    duration: float = 10.0,
    allow_infeasible: bool = False,
) -> SpeedLibrary:
    """A :class:`SpeedLibrary` of the walks ``sources`` (gait files or gait objects, as
    :func:`load_reference` takes them; empty: the robot's shipped walks of
    :data:`~parawalk.gaits.reference_gait.SPEED_LIBRARY`), each lengthened to ``duration``.

    Raises:
        FileNotFoundError: a gait file, or a shipped walk of the library, is missing.
        ValueError: fewer than two walks, or walks of different timings.
        InfeasibleGaitError: a walk is marked infeasible and ``allow_infeasible`` is false.
    """
    if not sources:
        sources = shipped_library(robot.variant, robot.name)
        missing = [p.name for p in sources if not p.is_file()]
        if missing:
            raise FileNotFoundError(
                f"the {robot.name} {robot.variant} model has no shipped speed library "
                f"(missing {', '.join(missing)}): give the walks as command.gaits"
            )
    motions = [load_reference(s, robot, duration, True, allow_infeasible) for s in sources]
    if any(isinstance(m, SpeedLibrary) for m in motions):
        raise ValueError("a speed library is made of single walks, not of libraries")
    return SpeedLibrary(motions)  # type: ignore[arg-type]
