"""Reference gait files: an optimal walking trajectory, stored as plain arrays in ``.npz``.

A file holds one trajectory of N intervals (N+1 nodes, time step ``dt``) of one robot variant.
Every entry is a plain numeric array (no pickled objects; load with ``allow_pickle=False``):

=============  ==============  =========================================================
key            shape           content
=============  ==============  =========================================================
``t``          (N+1,)          time of each node (s), ``t[0] = 0``
``q``          (N+1, nq)       configuration, Pinocchio convention (base xyz, quat xyzw)
``v``          (N+1, nv)       velocity, Pinocchio convention (base twist in base frame)
``tau``        (N, 12)         actuator torques, actuator order (motors for ``complete``,
                               serial joints for ``simplified``), held over each interval
``forces``     (N, 2, 6)       foot wrenches on the robot (left, right), LOCAL sole frame,
                               (fx, fy, fz, tx, ty, tz); zero in swing
``contacts``   (N+1, 2)        bool, left / right foot in contact
``feet``       (N+1, 2, 7)     sole placements in the world: xyz + quaternion xyzw
``com``        (N+1, 3)        centre of mass in the world
``serial_q``   (N+1, 12)       serial joint positions (hip yaw, roll, pitch, knee, ankle
                               pitch, roll; left then right), same for both variants
``serial_v``   (N+1, 12)       serial joint velocities
``metadata``   () str          JSON: format_version, robot, variant, speed, step timing,
                               dt, weights, solver status, iterations, cost, package
                               version, created_at, command
=============  ==============  =========================================================

:class:`ReferenceGait` reads, checks and writes these files; ``docs/gait_format.md`` documents
the same layout for the environment that replays them.

Example::

    gait = ReferenceGait.load("battobot_simplified_walk.npz")
    qpos, qvel = gait.to_mujoco(load("battobot", gait.variant))
    k = gait.node(0.7); gait.phase(0.7)
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from parawalk.utils.io import atomic_open

FORMAT_VERSION = 1
ARRAY_KEYS = ("t", "q", "v", "tau", "forces", "contacts", "feet", "com", "serial_q", "serial_v")
N_ACTUATORS = 12
N_SERIAL = 12
ASSETS = Path(__file__).resolve().parent.parent / "assets" / "gaits"


class GaitFileError(ValueError):
    """A gait file is missing, malformed or of another format version."""


def default_gait_path(variant: str, robot: str = "battobot") -> Path:
    """Path of the reference walk shipped with the package for a robot variant."""
    return ASSETS / f"{robot}_{variant}_walk.npz"


@dataclass
class ReferenceGait:
    """One reference trajectory (see the module docstring for the meaning of each array)."""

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
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.validate()

    # ----- properties -------------------------------------------------------------------------
    @property
    def n_intervals(self) -> int:
        return int(self.tau.shape[0])

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0

    @property
    def duration(self) -> float:
        """Length of the trajectory (s)."""
        return float(self.t[-1] - self.t[0])

    @property
    def variant(self) -> str:
        return str(self.metadata.get("variant", ""))

    @property
    def robot(self) -> str:
        return str(self.metadata.get("robot", ""))

    def node(self, t: float) -> int:
        """Index of the node at or just before time ``t`` (clipped to the trajectory)."""
        k = int(np.searchsorted(self.t, t, side="right")) - 1
        return int(np.clip(k, 0, self.t.size - 1))

    def phase(self, t: float) -> float:
        """Gait-cycle phase in [0, 1) at time ``t``: 0 at the first lift-off, one cycle is two
        steps (both feet once). Before the first lift-off and after the last touchdown the
        phase is that of the nearest walking instant."""
        timing = self.metadata.get("gait", {})
        dt = float(timing.get("dt", self.dt))
        start = timing.get("initial_nodes", 0) * dt
        period = (
            2 * (timing.get("single_support_nodes", 0) + timing.get("double_support_nodes", 0)) * dt
        )
        if period <= 0.0:
            return 0.0
        walking = timing.get("n_steps", 0) * period / 2
        tau = float(np.clip(t - start, 0.0, max(walking - 1e-9, 0.0)))
        return float((tau / period) % 1.0)

    # ----- checks -----------------------------------------------------------------------------
    def validate(self, source: str = "gait") -> None:
        """Raise :class:`GaitFileError` naming ``source`` when shapes are inconsistent."""
        n1 = self.t.shape[0] if self.t.ndim == 1 else -1
        if n1 < 2:
            raise GaitFileError(
                f"{source}: 't' must be a vector of at least 2 times, got shape {self.t.shape}"
            )
        n = n1 - 1
        nq = self.q.shape[1] if self.q.ndim == 2 else -1
        nv = self.v.shape[1] if self.v.ndim == 2 else -1
        expected = {
            "q": (n1, nq),
            "v": (n1, nv),
            "tau": (n, N_ACTUATORS),
            "forces": (n, 2, 6),
            "contacts": (n1, 2),
            "feet": (n1, 2, 7),
            "com": (n1, 3),
            "serial_q": (n1, N_SERIAL),
            "serial_v": (n1, N_SERIAL),
        }
        for key, shape in expected.items():
            value = getattr(self, key)
            if value.shape != shape or -1 in shape:
                raise GaitFileError(
                    f"{source}: array {key!r} has shape {value.shape}, expected "
                    f"{tuple('nq' if s == -1 else s for s in shape)} for "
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
            GaitFileError: not a gait file, a missing key, a wrong shape or another format
                version (the message names the file and the problem).
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"gait file not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as npz:
                content = {k: npz[k] for k in npz.files}
        except (OSError, ValueError) as exc:
            raise GaitFileError(f"{path}: not a readable .npz gait file ({exc})") from exc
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
        try:
            return cls(**arrays, metadata=meta)
        except GaitFileError as exc:
            raise GaitFileError(str(exc).replace("gait:", f"{path}:", 1)) from None

    # ----- conversions ------------------------------------------------------------------------
    def to_mujoco(self, robot) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo ``qpos`` (N+1, nq) and ``qvel`` (N+1, nv) of the trajectory for ``robot``
        (a :class:`parawalk.robots.Robot` of the gait's variant)."""
        if robot.model.nq != self.q.shape[1] or robot.model.nv != self.v.shape[1]:
            raise ValueError(
                f"gait of variant {self.variant!r} (nq {self.q.shape[1]}) does not "
                f"match robot {robot.name}/{robot.variant} (nq {robot.model.nq})"
            )
        qpos = np.array([robot.q_to_qpos(q) for q in self.q])
        qvel = np.array([robot.v_to_qvel(q, v) for q, v in zip(self.q, self.v, strict=True)])
        return qpos, qvel
