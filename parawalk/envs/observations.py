"""Observation terms as tables: ordered entries ``(name, size, function)`` per group.

Each :class:`ObsTerm` reads one quantity from the environment at the current state and the
reference at the same time. Its size comes from the robot (``width`` per actuator, serial joint,
foot or once), so every size, index and the observation table of
:class:`~parawalk.envs.walk_env.WalkEnv`'s docstring derive from the lists below.

Groups (:data:`GROUPS`): ``policy``, the actor's observation, and ``critic``, the policy group
followed by the privileged terms (asymmetric actor-critic). The environment returns one group as
its observation (``TaskCfg.observation``) and the critic group in ``info["observations"]``, the
convention of Isaac Lab and rsl-rl's ``extras["observations"]``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from parawalk.robots import RobotCfg

if TYPE_CHECKING:
    from parawalk.envs.reference import ReferenceState


@dataclass(frozen=True)
class WorldState:
    """What the observation terms read, one row per world (leading axis ``n``): the simulated
    state after a step, and the addresses and constants of the task.

    Attributes:
        qpos, qvel: MuJoCo state (n, nq), (n, nv).
        base_rot: base rotation matrices, base frame to world (n, 3, 3).
        feet_force: contact force of the floor on each foot, world frame (n, feet, 3).
        previous_action: the action of the step that led here (n, nu); zero after a reset.
        speed: each world's commanded forward speed (n,): its reference's speed, or the
            episode's command in a commanded task.
        nominal_qpos: the nominal pose (nq,), the origin of the joint terms.
        actuated_q, actuated_v: ``qpos``/``qvel`` addresses of the actuated joints.
        serial_q, serial_v: ``qpos``/``qvel`` addresses of the serial joints.
    """

    qpos: np.ndarray
    qvel: np.ndarray
    base_rot: np.ndarray
    feet_force: np.ndarray
    previous_action: np.ndarray
    speed: np.ndarray
    nominal_qpos: np.ndarray
    actuated_q: np.ndarray
    actuated_v: np.ndarray
    serial_q: np.ndarray
    serial_v: np.ndarray


@dataclass(frozen=True)
class ObsTerm:
    """One observation term.

    Attributes:
        name: the term's name (``WalkEnv.observation_index(name)``).
        width: entries per counted item (see ``per``).
        per: what is counted: ``""`` (once), ``"actuator"``, ``"serial_joint"`` or ``"foot"``.
        function: ``(world state, reference state) -> (n, size)`` array, one row per world.
        description: what the term is, for the observation table.
        noise: the :class:`~parawalk.envs.config.RandomizationCfg` field holding the half-width
            of its uniform noise, ``None`` for a term observed without noise.
    """

    name: str
    width: int
    per: str
    function: Callable[[WorldState, ReferenceState], np.ndarray]
    description: str
    noise: str | None = None

    def size(self, counts: dict[str, int]) -> int:
        """Entries of the term for a robot's ``counts`` (see :func:`counts`)."""
        return self.width * (counts[self.per] if self.per else 1)


def counts(cfg: RobotCfg, variant: str) -> dict[str, int]:
    """What the term sizes count on a robot variant: actuators, serial joints, feet."""
    return {
        "actuator": len(cfg.actuated_names(variant)),
        "serial_joint": len(cfg.serial_joint_names),
        "foot": len(cfg.feet_frames),
    }


# ----- term functions: one row per world ------------------------------------------------------
def projected_gravity(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Gravity direction in the base frame, ``R^T (0, 0, -1)``."""
    return -s.base_rot[:, 2, :]


def base_ang_vel(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Base angular velocity in the base frame (MuJoCo's free-joint velocity)."""
    return s.qvel[:, 3:6]


def joint_pos(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Actuated joint positions minus the nominal pose."""
    return s.qpos[:, s.actuated_q] - s.nominal_qpos[s.actuated_q]


def joint_vel(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Actuated joint velocities."""
    return s.qvel[:, s.actuated_v]


def last_action(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """The action of the step that led here (clipped; zero after a reset)."""
    return s.previous_action


def gait_phase(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Gait phase of the reference as ``sin(2 pi phase), cos(2 pi phase)``."""
    phase = 2.0 * np.pi * np.asarray(ref.phase)
    return np.stack([np.sin(phase), np.cos(phase)], axis=-1)


def command_speed(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """The commanded forward speed: the reference's, or the episode's command."""
    return s.speed[:, None]


def base_lin_vel(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Base linear velocity in the base frame."""
    return np.einsum("nji,nj->ni", s.base_rot, s.qvel[:, 0:3])


def path_offset(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Base horizontal position minus the reference's, in the reference's heading frame: where
    the robot is along and across the reference path."""
    w, x, y, z = ref.qpos[:, 3:7].T
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    dx, dy = (s.qpos[:, :2] - ref.qpos[:, :2]).T
    c, sn = np.cos(yaw), np.sin(yaw)
    return np.stack([c * dx + sn * dy, -sn * dx + c * dy], axis=-1)


def base_height(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Base height above the floor."""
    return s.qpos[:, 2:3]


def serial_joint_pos(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Serial joint positions minus the nominal pose (both models have the serial joints)."""
    return s.qpos[:, s.serial_q] - s.nominal_qpos[s.serial_q]


def serial_joint_vel(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Serial joint velocities."""
    return s.qvel[:, s.serial_v]


def feet_contact_forces(s: WorldState, ref: ReferenceState) -> np.ndarray:
    """Contact force of the floor on each foot, world frame, feet in the order of the legs."""
    return s.feet_force.reshape(len(s.feet_force), -1)


# ----- the tables ------------------------------------------------------------------------------
#: the actor's observation, in order
POLICY: tuple[ObsTerm, ...] = (
    ObsTerm(
        "projected_gravity",
        3,
        "",
        projected_gravity,
        "gravity direction in the base frame (unit vector)",
        "obs_noise_gravity",
    ),
    ObsTerm(
        "base_ang_vel",
        3,
        "",
        base_ang_vel,
        "base angular velocity, base frame (rad/s)",
        "obs_noise_ang_vel",
    ),
    ObsTerm(
        "joint_pos",
        1,
        "actuator",
        joint_pos,
        "actuated joint positions minus the nominal pose (rad)",
        "obs_noise_joint_pos",
    ),
    ObsTerm(
        "joint_vel",
        1,
        "actuator",
        joint_vel,
        "actuated joint velocities (rad/s)",
        "obs_noise_joint_vel",
    ),
    ObsTerm("last_action", 1, "actuator", last_action, "previous action"),
    ObsTerm("gait_phase", 2, "", gait_phase, "gait phase: sin(2 pi phase), cos(2 pi phase)"),
    ObsTerm(
        "command_speed",
        1,
        "",
        command_speed,
        "commanded forward speed (m/s): the reference's or the episode's command",
    ),
    ObsTerm("base_lin_vel", 3, "", base_lin_vel, "base linear velocity, base frame (m/s)"),
    ObsTerm(
        "path_offset",
        2,
        "",
        path_offset,
        "base horizontal position minus the reference's, in the reference's heading frame (m): "
        "along and across the reference path",
    ),
)

#: what the critic sees besides the policy group: the state a robot does not measure directly
PRIVILEGED: tuple[ObsTerm, ...] = (
    ObsTerm("base_height", 1, "", base_height, "base height (m)"),
    ObsTerm(
        "serial_joint_pos",
        1,
        "serial_joint",
        serial_joint_pos,
        "serial joint positions minus the nominal pose (rad)",
    ),
    ObsTerm(
        "serial_joint_vel", 1, "serial_joint", serial_joint_vel, "serial joint velocities (rad/s)"
    ),
    ObsTerm(
        "feet_contact_forces",
        3,
        "foot",
        feet_contact_forces,
        "contact force on each foot, world frame (N), feet in the order of the legs",
    ),
)

#: the observation groups, by name; each is a prefix of the critic group, which the environment
#: computes once and slices
GROUPS: dict[str, tuple[ObsTerm, ...]] = {"policy": POLICY, "critic": POLICY + PRIVILEGED}


def layout(group: str, sizes: dict[str, int]) -> dict[str, slice]:
    """Index slice of each term of ``group``, in order, for a robot's ``sizes`` (see
    :func:`counts`)."""
    out, start = {}, 0
    for term in group_terms(group):
        n = term.size(sizes)
        out[term.name] = slice(start, start + n)
        start += n
    return out


def group_terms(group: str) -> tuple[ObsTerm, ...]:
    """The terms of ``group`` (``ValueError`` listing the groups if unknown)."""
    if group not in GROUPS:
        raise ValueError(f"unknown observation group {group!r}; groups: {', '.join(GROUPS)}")
    return GROUPS[group]


def observation_table(sizes: dict[str, int]) -> str:
    """The critic group as a table (index, term, size, quantity); the policy group is its first
    rows. Generated into the environment's docstring and ``docs/env.md``."""
    policy = {t.name for t in POLICY}
    rows = [
        "| index | term | size | quantity |",
        "|---|---|---|---|",
    ]
    for term, index in zip(GROUPS["critic"], layout("critic", sizes).values(), strict=True):
        first, last = index.start, index.stop - 1
        span = str(first) if first == last else f"{first}-{last}"
        n = term.size(sizes)
        size = str(n) if not term.per else f"{n} ({term.width} per {term.per.replace('_', ' ')})"
        where = "" if term.name in policy else "*critic*: "
        rows.append(f"| {span} | `{term.name}` | {size} | {where}{term.description} |")
    return "\n".join(rows)
