"""Reference gaits: a solved or lifted walking motion, self-describing, stored as plain ``.npz``.

A :class:`ReferenceGait` is the one trajectory type of the package: the walking OCP's solution
(:func:`parawalk.ocp.export.solution_gait`), a lifted simplified motion
(:attr:`parawalk.ocp.LiftingResult.gait`) and a lengthened walk
(:func:`parawalk.gaits.extend.extend_gait`) are all one. It holds N intervals (N+1 nodes, time step
``dt``) of one robot variant; its :class:`GaitLayout` names every column and states the
conventions. Every array is plain numbers (no pickled objects; load with ``allow_pickle=False``):

=============  ==============  =========================================================
key            shape           content
=============  ==============  =========================================================
``t``          (N+1,)          time of each node (s), ``t[0] = 0``
``q``          (N+1, nq)       configuration, Pinocchio convention (base xyz, quat xyzw)
``v``          (N+1, nv)       velocity, Pinocchio convention (base twist in base frame)
``tau``        (N, nu)         actuator torques in control order (``layout.actuated``: the
                               motors for ``complete``, the serial joints for
                               ``simplified``), held over each interval
``forces``     (N, F, 6)       foot wrenches on the robot (``layout.feet``), LOCAL sole frame,
                               (fx, fy, fz, tx, ty, tz); zero in swing
``contacts``   (N+1, F)        bool, each foot in contact
``feet``       (N+1, F, 7)     sole placements in the world: xyz + quaternion xyzw
``com``        (N+1, 3)        centre of mass in the world
``serial_q``   (N+1, ns)       serial joint positions (``layout.serial``), the same for both
                               variants
``serial_v``   (N+1, ns)       serial joint velocities
``metadata``   () str          JSON: format_version, layout, robot, variant, speed, gait
                               timing, dt, the OCP's configuration (``ocp_cfg``) and the
                               robot's spec (``robot_cfg``), solver status, cost, metrics,
                               package version, created_at, command
=============  ==============  =========================================================

:class:`ReferenceGait` reads, checks and writes these files; ``docs/gait_format.md`` documents
the same layout for the environment that replays them. ``q`` and ``v`` are the Pinocchio view
(``xs`` stacks them into Crocoddyl states); :meth:`ReferenceGait.to_mujoco` gives MuJoCo's.

Example::

    gait = ReferenceGait.load("battobot_simplified_walk.npz")
    qpos, qvel = gait.to_mujoco(load("battobot", gait.variant))
    k = gait.node(0.7); gait.phase(0.7)
"""

from __future__ import annotations

import json
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, get_args

import numpy as np
import pinocchio as pin

from parawalk.robots import DEFAULT_ROBOT, ROBOTS, VARIANTS, Robot, robot_cfg
from parawalk.utils.config import from_dict, to_dict
from parawalk.utils.io import atomic_open

FORMAT_VERSION = 1
ARRAY_KEYS = ("t", "q", "v", "tau", "forces", "contacts", "feet", "com", "serial_q", "serial_v")
#: the first bytes of a ``.npz`` file (a zip archive's first local header)
_ZIP_MAGIC = b"PK\x03\x04"
ASSETS = Path(__file__).resolve().parent.parent / "assets" / "gaits"
#: names of the coordinates of Pinocchio's multi-coordinate joints (configuration, velocity)
_COORDINATES = {
    "JointModelFreeFlyer": (
        ("x", "y", "z", "qx", "qy", "qz", "qw"),
        ("vx", "vy", "vz", "wx", "wy", "wz"),
    ),
    "JointModelSpherical": (("qx", "qy", "qz", "qw"), ("wx", "wy", "wz")),
}


class GaitFileError(ValueError):
    """A gait file is missing, malformed or of another format version."""


#: the reference motions shipped per robot and variant (``<robot>_<variant>_<motion>.npz``): the
#: walk at 0.5 m/s; the fast walk at 0.7 m/s, where the paper's simplified solution stops being
#: liftable onto the complete model; the slow walks at 0.3 and 0.1 m/s, which with the other two
#: make the speed library of the commanded walk (:data:`SPEED_LIBRARY`); the stair climbs, one
#: file per stair height (``<robot>_<variant>_stairs_<mm>mm.npz``, see :func:`default_gait_path`)
Motion = Literal["walk", "walk_fast", "walk_slow", "walk_slowest", "stairs"]
MOTIONS: tuple[str, ...] = get_args(Motion)
#: the shipped walks a commanded forward speed is blended from, slowest first (one gait timing:
#: the reference's, 8 steps)
SPEED_LIBRARY: tuple[str, ...] = ("walk_slowest", "walk_slow", "walk", "walk_fast")
#: the stair heights (m) whose climbs (at 0.3 m/s) are shipped for both variants
SHIPPED_STAIR_HEIGHTS: tuple[float, ...] = (0.05, 0.08)


def default_gait_path(
    variant: str, robot: str = DEFAULT_ROBOT, motion: str = "walk", stair_height: float = 0.05
) -> Path:
    """Path of a reference motion (:data:`MOTIONS`) shipped with the package for a robot
    variant; for ``"stairs"``, the climb of stairs ``stair_height`` high (m, a whole number of
    millimetres).

    Raises:
        ValueError: an unknown motion (the message lists them), or a stair height that is not a
            positive whole number of millimetres.
    """
    if motion not in MOTIONS:
        raise ValueError(f"unknown reference motion {motion!r}; motions: {', '.join(MOTIONS)}")
    if motion == "stairs":
        mm = round(stair_height * 1000.0)
        if mm <= 0 or abs(stair_height * 1000.0 - mm) > 1e-6:
            raise ValueError(
                f"stair height {stair_height} m: the shipped climbs are named by whole "
                "millimetres (e.g. 0.05)"
            )
        return ASSETS / f"{robot}_{variant}_stairs_{mm}mm.npz"
    return ASSETS / f"{robot}_{variant}_{motion}.npz"


def cycle_phase(
    t: float | np.ndarray, start: float, period: float, walking: float
) -> float | np.ndarray:
    """Gait-cycle phase in [0, 1) at time ``t`` (a float, or an array of times for an array of
    phases): 0 at the first lift-off (``start``), one cycle (``period``) is two steps (both feet
    once). Before the first lift-off and after the last touchdown (``walking`` after ``start``)
    the phase is that of the nearest walking instant; 0 without steps (``period`` 0)."""
    t = np.asarray(t, dtype=float)
    if period <= 0.0:
        phase = np.zeros_like(t)
    else:
        phase = (np.minimum(np.maximum(t - start, 0.0), max(walking - 1e-9, 0.0)) / period) % 1.0
    return float(phase) if phase.ndim == 0 else phase


@dataclass(frozen=True)
class GaitLayout:
    """The names behind a gait's columns, and its conventions.

    Attributes:
        q: name of each configuration coordinate, in model order: a one-coordinate joint by
            its name, a free-flyer or ball joint as ``joint:x`` ... ``joint:qw``.
        v: name of each velocity coordinate (``joint:vx`` ... ``joint:wz`` for a free-flyer).
        actuated: the actuated joints in control order (the columns of ``tau``).
        serial: the serial joints (the columns of ``serial_q`` and ``serial_v``).
        feet: the sole frames (axis 1 of ``forces``, ``contacts`` and ``feet``).
        quaternion: component order of every quaternion (Pinocchio's ``xyzw``).
        base_velocity: frame of the base velocity in ``v`` (``local``: linear and angular
            velocity in the base frame, Pinocchio's free-flyer convention).
    """

    q: tuple[str, ...]
    v: tuple[str, ...]
    actuated: tuple[str, ...]
    serial: tuple[str, ...]
    feet: tuple[str, ...]
    quaternion: str = "xyzw"
    base_velocity: str = "local"

    @classmethod
    def of(cls, robot: Robot) -> GaitLayout:
        """The layout of a gait of ``robot`` (its variant's model, actuators, legs)."""
        q: list[str] = []
        v: list[str] = []
        for joint in robot.model.joints[1:]:
            name = robot.model.names[joint.id]
            if joint.nq == 1:
                q.append(name)
                v.append(name)
                continue
            cq, cv = _COORDINATES.get(joint.shortname(), (range(joint.nq), range(joint.nv)))
            q += [f"{name}:{c}" for c in cq]
            v += [f"{name}:{c}" for c in cv]
        return cls(
            q=tuple(q),
            v=tuple(v),
            actuated=tuple(robot.actuated_joints),
            serial=tuple(robot.serial_joints),
            feet=tuple(robot.feet_frames),
        )


@dataclass
class ReferenceGait:
    """One solved or lifted motion (see the module docstring for the meaning of each array).

    Attributes:
        t, q, v, tau, forces, contacts, feet, com, serial_q, serial_v: the arrays.
        metadata: what produced the motion (JSON data: robot, variant, gait timing, the OCP's
            configuration, solver status, metrics, ...).
        layout: the names of the columns; ``None`` for files written before layouts were
            stored (the shipped BattoBot walks: their layout is ``GaitLayout.of(robot)``).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    forces: np.ndarray
    contacts: np.ndarray
    feet: np.ndarray
    com: np.ndarray
    serial_q: np.ndarray
    serial_v: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)
    layout: GaitLayout | None = None

    def __post_init__(self) -> None:
        self.validate()

    @classmethod
    def from_states(
        cls,
        robot: Robot,
        xs: np.ndarray,
        tau: np.ndarray,
        contacts: np.ndarray,
        forces: np.ndarray,
        dt: float,
        metadata: dict[str, Any] | None = None,
    ) -> ReferenceGait:
        """The motion of ``robot`` through the Pinocchio states ``xs`` (N+1, nq + nv) under the
        torques ``tau`` (N, nu), with its feet, CoM and serial joints computed from the states
        and its layout from the robot."""
        xs = np.asarray(xs, dtype=float)
        model, data = robot.model, robot.model.createData()
        nq, n1 = model.nq, xs.shape[0]
        feet = np.zeros((n1, len(robot.feet_frames), 7))
        com = np.zeros((n1, 3))
        for k, x in enumerate(xs):
            pin.framesForwardKinematics(model, data, x[:nq])
            com[k] = pin.centerOfMass(model, data, x[:nq])
            for i, fid in enumerate(robot.feet_frame_ids):
                feet[k, i] = pin.SE3ToXYZQUAT(data.oMf[fid])
        return cls(
            t=np.arange(n1) * dt,
            q=xs[:, :nq].copy(),
            v=xs[:, nq:].copy(),
            tau=np.array(tau, dtype=float),
            forces=np.array(forces, dtype=float),
            contacts=np.array(contacts, dtype=bool),
            feet=feet,
            com=com,
            serial_q=xs[:, robot.q_index(robot.serial_joints)].copy(),
            serial_v=xs[:, nq + robot.serial_v].copy(),
            metadata=dict(metadata or {}),
            layout=GaitLayout.of(robot),
        )

    # ----- properties -------------------------------------------------------------------------
    @property
    def n_intervals(self) -> int:
        """Number of intervals N."""
        return int(self.tau.shape[0])

    @property
    def dt(self) -> float:
        """Time step between nodes (s)."""
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0

    @property
    def xs(self) -> np.ndarray:
        """The Pinocchio (Crocoddyl) states ``[q, v]`` at the nodes, (N+1, nq + nv)."""
        return np.hstack([self.q, self.v])

    @property
    def duration(self) -> float:
        """Length of the trajectory (s)."""
        return float(self.t[-1] - self.t[0])

    @property
    def variant(self) -> str:
        """The robot variant the motion is of (``""`` when the metadata does not say)."""
        return str(self.metadata.get("variant", ""))

    @property
    def robot(self) -> str:
        """The robot the motion is of (``""`` when the metadata does not say)."""
        return str(self.metadata.get("robot", ""))

    def node(self, t: float) -> int:
        """Index of the node at or just before time ``t`` (clipped to the trajectory)."""
        k = int(np.searchsorted(self.t, t, side="right")) - 1
        return int(np.clip(k, 0, self.t.size - 1))

    def phase_timing(self) -> tuple[float, float, float]:
        """``(start, period, walking)`` of :func:`cycle_phase`: the first lift-off, the cycle
        and the walking time (s), from the gait timing in the metadata (``period`` 0 for a
        motion without steps)."""
        timing = self.metadata.get("gait", {})
        dt = float(timing.get("dt", self.dt))
        start = timing.get("initial_nodes", 0) * dt
        period = (
            2 * (timing.get("single_support_nodes", 0) + timing.get("double_support_nodes", 0)) * dt
        )
        return float(start), float(period), float(timing.get("n_steps", 0) * period / 2)

    def phase(self, t: float | np.ndarray) -> float | np.ndarray:
        """Gait-cycle phase in [0, 1) at time ``t`` (a float, or an array of times for an array of
        phases): :func:`cycle_phase` of the gait's :meth:`phase_timing`."""
        return cycle_phase(t, *self.phase_timing())

    # ----- checks -----------------------------------------------------------------------------
    def validate(self, source: str = "gait") -> None:
        """Raise :class:`GaitFileError` naming ``source`` when shapes are inconsistent."""
        n1 = self.t.shape[0] if self.t.ndim == 1 else -1
        if n1 < 2:
            raise GaitFileError(
                f"{source}: 't' must be a vector of at least 2 times, got shape {self.t.shape}"
            )
        n = n1 - 1

        def width(a: np.ndarray, axis: int = 1) -> int:
            return a.shape[axis] if a.ndim > axis else -1

        layout = self.layout
        nq = len(layout.q) if layout else width(self.q)
        nv = len(layout.v) if layout else width(self.v)
        if layout:
            nu, ns, nf = len(layout.actuated), len(layout.serial), len(layout.feet)
        elif self.robot in ROBOTS and self.variant in VARIANTS:  # a file without its layout
            cfg = robot_cfg(self.robot)
            nu = len(cfg.actuated_names(self.variant))
            ns, nf = len(cfg.serial_joint_names), len(cfg.legs)
        else:
            nu, ns, nf = width(self.tau), width(self.serial_q), width(self.contacts)
        expected = {
            "q": (n1, nq),
            "v": (n1, nv),
            "tau": (n, nu),
            "forces": (n, nf, 6),
            "contacts": (n1, nf),
            "feet": (n1, nf, 7),
            "com": (n1, 3),
            "serial_q": (n1, ns),
            "serial_v": (n1, ns),
        }
        for key, shape in expected.items():
            value = getattr(self, key)
            if value.shape != shape or -1 in shape:
                raise GaitFileError(
                    f"{source}: array {key!r} has shape {value.shape}, expected "
                    f"{tuple('?' if s == -1 else s for s in shape)} for "
                    f"{n1} nodes"
                )
        if self.contacts.dtype != bool:
            raise GaitFileError(f"{source}: 'contacts' must be boolean, got {self.contacts.dtype}")
        for key in ARRAY_KEYS:
            value = getattr(self, key)
            if key != "contacts" and not np.all(np.isfinite(value)):
                raise GaitFileError(f"{source}: array {key!r} has non-finite entries")
        if np.any(np.diff(self.t) <= 0.0):
            raise GaitFileError(f"{source}: times 't' must increase strictly")

    # ----- input / output ---------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        """Write the gait to ``path`` (``.npz``), atomically: a temporary file in the same
        folder is renamed over the target, so a reader never sees a half-written file."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = dict(self.metadata)
        meta["format_version"] = FORMAT_VERSION
        if self.layout is not None:
            meta["layout"] = to_dict(self.layout)
        arrays = {k: np.ascontiguousarray(getattr(self, k)) for k in ARRAY_KEYS}
        arrays["metadata"] = np.array(json.dumps(meta, sort_keys=True))
        with atomic_open(path, "wb") as f:
            np.savez_compressed(f, **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> ReferenceGait:
        """Read and check a gait file.

        Raises:
            FileNotFoundError: no file at ``path``.
            GaitFileError: an empty, truncated or damaged file, a file that is no ``.npz``
                archive, a missing key, a wrong shape or another format version (the message
                names the file and the problem).
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"gait file not found: {path}")
        with path.open("rb") as f:
            head = f.read(len(_ZIP_MAGIC))
        if not head:
            raise GaitFileError(f"{path}: empty file, not a gait file")
        if head != _ZIP_MAGIC:  # NumPy would take it for a pickle and suggest allow_pickle
            raise GaitFileError(f"{path}: not a gait file (not a .npz archive)")
        try:
            with np.load(path, allow_pickle=False) as npz:
                content = {k: npz[k] for k in npz.files}
        except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error) as exc:
            raise GaitFileError(
                f"{path}: truncated or damaged .npz gait file ({type(exc).__name__}: {exc})"
            ) from exc
        missing = [k for k in (*ARRAY_KEYS, "metadata") if k not in content]
        if missing:
            raise GaitFileError(f"{path}: missing arrays {missing}")
        try:
            meta = json.loads(str(content["metadata"]))
        except json.JSONDecodeError as exc:
            raise GaitFileError(f"{path}: 'metadata' is not valid JSON ({exc})") from exc
        version = meta.get("format_version")
        if version != FORMAT_VERSION:
            raise GaitFileError(
                f"{path}: gait format version {version!r}, this package reads "
                f"version {FORMAT_VERSION}"
            )
        arrays = {k: np.asarray(content[k]) for k in ARRAY_KEYS}
        layout = meta.pop("layout", None)
        try:
            layout = None if layout is None else from_dict(GaitLayout, layout)
        except ValueError as exc:
            raise GaitFileError(f"{path}: malformed 'layout' in the metadata ({exc})") from exc
        try:
            return cls(**arrays, metadata=meta, layout=layout)
        except GaitFileError as exc:
            raise GaitFileError(str(exc).replace("gait:", f"{path}:", 1)) from None

    # ----- conversions ------------------------------------------------------------------------
    def to_mujoco(self, robot: Robot) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo ``qpos`` (N+1, nq) and ``qvel`` (N+1, nv) of the trajectory for ``robot``
        (a :class:`parawalk.robots.Robot` of the gait's variant): quaternions (w, x, y, z), base
        linear velocity in the world frame."""
        if (
            robot.model.nq != self.q.shape[1]
            or robot.model.nv != self.v.shape[1]
            or (self.layout is not None and self.layout != GaitLayout.of(robot))
        ):
            raise ValueError(
                f"gait of variant {self.variant!r} (nq {self.q.shape[1]}) does not "
                f"match robot {robot.name}/{robot.variant} (nq {robot.model.nq})"
            )
        qpos = np.array([robot.q_to_qpos(q) for q in self.q])
        qvel = np.array([robot.v_to_qvel(q, v) for q, v in zip(self.q, self.v, strict=True)])
        return qpos, qvel
