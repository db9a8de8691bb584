"""Configuration of a walking task: one :class:`TaskCfg` tree of documented dataclasses.

A :class:`TaskCfg` is the whole task: the robot, its actuation, the reference gait, the action
and observation conventions, the reward weights, the physics, the episode rules and the domain
randomisation. It holds plain values only, so it round-trips through
:mod:`parawalk.utils.config` (``from_dict(TaskCfg, to_dict(cfg)) == cfg``) and the environment it
builds is the same. Override fields from ``gym.make`` through the ``config`` argument, e.g.
``gym.make("parawalk/Walk-v0", config=TaskCfg(action_scale=0.1))``, or through the shortcut
keyword arguments of :class:`parawalk.envs.walk_env.WalkEnv`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from parawalk.envs.observations import group_terms
from parawalk.envs.rewards import RewardsCfg
from parawalk.gaits.pattern import MAX_STAIR_HEIGHT
from parawalk.gaits.preparation import shipped_gait, shipped_library
from parawalk.gaits.reference_gait import Motion
from parawalk.robots import DEFAULT_ROBOT, Variant, robot_cfg
from parawalk.utils.checks import (
    check_finite,
    check_interval,
    check_nonnegative,
    check_positive,
    check_range,
)

#: MuJoCo integrators a task can run on, by their MJCF names
Integrator = Literal["discrete", "implicitfast", "implicit", "euler", "rk4"]
#: MuJoCo constraint Jacobian layouts
Jacobian = Literal["sparse", "dense", "auto"]


@dataclass(frozen=True)
class SimCfg:
    """Physics settings (they override the robot file's ``<option>``; the actuators are the
    robot file's, but for the ablation ``serial_impedance``).

    Chosen from the largest loop opening at every substep over random-action steps of the
    complete robot, the physics cost and the zero-residual replay of both models (the
    measurements are in ``docs/env.md``): MuJoCo's ``discrete`` integrator solves the
    constraints with the actuators' stiffness and damping in its metric, so the PD's damping
    does not work against the welds as under ``implicitfast``.
    """

    #: physics time step (s)
    timestep: float = 0.002
    #: physics steps per policy step; 10 at 500 Hz gives a 50 Hz policy
    frame_skip: int = 10
    #: MuJoCo integrator (``discrete`` is new in MuJoCo 4.0)
    integrator: Integrator = "discrete"
    #: constraint Jacobian layout (``sparse`` is the cheaper one on these models)
    jacobian: Jacobian = "sparse"
    #: time constant and damping ratio of the loop-closure welds (MuJoCo ``solref``): critically
    #: damped, half a time step. Under ``discrete`` equality rows are kept as authored (the
    #: other integrators clamp the time constant to two steps), and a time constant towards 0
    #: tends to the rigid constraint rather than to instability
    closure_solref: tuple[float, float] = (0.001, 1.0)
    #: impedance of the welds (MuJoCo ``solimp``: dmin, dmax, width)
    closure_solimp: tuple[float, float, float] = (0.99, 0.999, 1e-4)
    #: sliding friction of the floor (the feet boxes have 1.0 and priority, see randomization)
    floor_friction: float = 1.0
    #: the simplified robot's serial actuators' stiffness and damping: ``"reflected"``, the
    #: robot file's (the motors' reflected through the transmission at the nominal pose, the
    #: complete robot's joint-space impedance), or ``"motor"``, the gains of the motor that
    #: drives each joint put on the joint as they are (the rule before, an ablation; the
    #: back-EMF and the torque limits stay the file's). The complete robot ignores it
    serial_impedance: Literal["reflected", "motor"] = "reflected"

    def __post_init__(self) -> None:
        check_positive("sim", timestep=self.timestep, frame_skip=self.frame_skip)
        if not isinstance(self.frame_skip, int):
            raise ValueError(f"sim.frame_skip must be a whole number, not {self.frame_skip!r}")
        check_nonnegative("sim", floor_friction=self.floor_friction)
        check_finite("sim", closure_solref=self.closure_solref, closure_solimp=self.closure_solimp)

    @property
    def dt(self) -> float:
        """Policy step (s): ``timestep * frame_skip``."""
        return self.timestep * self.frame_skip


@dataclass(frozen=True)
class TerminationCfg:
    """Early termination (a fall) and truncation (the horizon)."""

    #: terminate when the base is lower than this (m), well below a walk's base heights
    min_base_height: float = 0.35
    #: terminate when the base z axis tilts more than this from the vertical (rad)
    max_tilt: float = 0.8
    #: terminate when the base is farther than this from the reference base horizontally (m)
    max_base_position_error: float = 0.5
    #: the horizon: truncate after this many seconds (also truncated when the reference ends)
    max_episode_s: float = 10.0
    #: reset times are drawn in [0, reference duration - min_remaining_s] (reference state
    #: initialisation)
    min_remaining_s: float = 1.0
    #: share of the resets made at the start of the reference (t = 0) rather than at a uniform
    #: time: the start from rest is where evaluation begins, and a policy trained with uniform
    #: resets alone lost it (docs/training.md)
    reset_at_start_prob: float = 0.2

    def __post_init__(self) -> None:
        check_finite("termination", min_base_height=self.min_base_height)
        check_nonnegative(
            "termination",
            max_tilt=self.max_tilt,
            max_base_position_error=self.max_base_position_error,
            min_remaining_s=self.min_remaining_s,
        )
        if not self.max_episode_s > 0:  # inf: no horizon (the reference's end still truncates)
            raise ValueError(
                f"termination.max_episode_s must be positive, not {self.max_episode_s!r}"
            )
        check_range("termination", "reset_at_start_prob", self.reset_at_start_prob, 0.0, 1.0)


@dataclass(frozen=True)
class RandomizationCfg:
    """Domain randomisation, resampled at every reset. Everything is off by default."""

    #: turn the randomisation on (the ranges below are then used)
    enabled: bool = False
    #: sliding friction of the feet and floor, uniform in this range
    friction_range: tuple[float, float] = (0.4, 1.0)
    #: per-body mass and inertia scale, uniform in this range
    mass_scale_range: tuple[float, float] = (0.9, 1.1)
    #: per-actuator strength scale (PD gains and torque limit), uniform in this range
    motor_strength_range: tuple[float, float] = (0.9, 1.1)
    #: observation noise multiplier (0 = none) of the per-quantity half-widths below (uniform)
    obs_noise_scale: float = 0.0
    #: half-width of the noise on the gravity direction (unit vector)
    obs_noise_gravity: float = 0.05
    #: half-width of the noise on the base angular velocity (rad/s)
    obs_noise_ang_vel: float = 0.2
    #: half-width of the noise on the actuated joint positions (rad)
    obs_noise_joint_pos: float = 0.01
    #: half-width of the noise on the actuated joint velocities (rad/s)
    obs_noise_joint_vel: float = 1.5
    #: action latency: physics steps (0..max) during which the previous target is still applied
    max_latency_steps: int = 0

    def __post_init__(self) -> None:
        check_interval("randomization", "friction_range", self.friction_range, 0.0, math.inf)
        for name in ("mass_scale_range", "motor_strength_range"):
            check_interval("randomization", name, getattr(self, name), 0.0, math.inf)
            check_positive("randomization", **{f"{name}[0]": getattr(self, name)[0]})
        check_nonnegative(
            "randomization",
            obs_noise_scale=self.obs_noise_scale,
            obs_noise_gravity=self.obs_noise_gravity,
            obs_noise_ang_vel=self.obs_noise_ang_vel,
            obs_noise_joint_pos=self.obs_noise_joint_pos,
            obs_noise_joint_vel=self.obs_noise_joint_vel,
        )


@dataclass(frozen=True)
class CommandCfg:
    """A forward speed commanded per episode (``parawalk/WalkCommand-v0``): the reference is a
    library of OCP walks at several speeds blended at the commanded one
    (:class:`parawalk.envs.reference.SpeedLibrary`), and the command is the ``speed``
    observation term."""

    #: the commanded forward speed (m/s) is drawn uniformly in this range at every reset (within
    #: the library's speeds); ``None``: no command, the reference's own speed
    speed_range: tuple[float, float] | None = None
    #: gait files of the speed library (one gait timing, two or more speeds); empty: the robot's
    #: shipped walks of :data:`parawalk.gaits.reference_gait.SPEED_LIBRARY` (0.1 to 0.7 m/s)
    gaits: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.speed_range is not None:
            low, high = self.speed_range
            if not 0.0 <= low <= high:
                raise ValueError(
                    f"command speed_range must be (low, high) with 0 <= low <= high, got "
                    f"{self.speed_range}"
                )


@dataclass(frozen=True)
class TaskCfg:
    """The whole walking task: robot, reference, actions, observations, rewards, physics,
    episodes and randomisation."""

    #: robot name in :data:`parawalk.robots.ROBOTS` (loaded with ``load(robot, actuation)``)
    robot: str = DEFAULT_ROBOT
    #: the model simulated, a variant of :data:`parawalk.robots.VARIANTS`: ``"complete"``
    #: (motors through the linkages) or ``"simplified"`` (serial joints)
    actuation: Variant = "complete"
    #: reference gait file (``.npz``); ``None``: the robot's shipped ``motion`` of the actuation
    #: (a shipped walk missing: standing); ``"standing"``: a standing reference at the nominal
    #: pose
    gait: str | None = None
    #: the shipped reference imitated when ``gait`` is ``None``, one of
    #: :data:`parawalk.gaits.reference_gait.MOTIONS`: ``"walk"`` (0.5 m/s, ``parawalk/Walk-v0``),
    #: ``"walk_fast"`` (0.7 m/s, ``parawalk/WalkFast-v0``), ``"walk_slow"`` (0.3 m/s) or
    #: ``"walk_slowest"`` (0.1 m/s), or ``"stairs"`` (a climb of ``stair_height``)
    motion: Motion = "walk"
    #: the stair height (m) of the ``"stairs"`` motion (``parawalk/Stairs-v0``): the shipped
    #: climb of that height, whose steps the scene builds as box geoms
    stair_height: float = 0.05
    #: a commanded forward speed per episode (``command.speed_range``): the reference is then a
    #: speed library (``command.gaits``) and ``gait`` and ``motion`` are not used
    command: CommandCfg = field(default_factory=CommandCfg)
    #: imitate a reference gait marked infeasible (not converged, over a torque limit, out of
    #: the friction cone or the sole, loops open: :mod:`parawalk.gaits.feasibility`); refused
    #: by default, since such a motion is not one the robot can make
    allow_infeasible_reference: bool = False
    #: target = reference + action_scale * action (rad), per actuated joint
    action_scale: float = 0.25
    #: actions are clipped to +-action_bound (the action space's box); ``inf`` for a serial
    #: policy deployed on the complete robot, whose motor targets only the motors' range and
    #: envelope limit (:func:`parawalk.envs.deployment.deployment_task`)
    action_bound: float = 1.0
    #: add the reference's feed-forward torque to the PD (within the torque limits)
    feedforward: bool = True
    #: use the reference joint velocities as the PD velocity targets (else zero)
    velocity_targets: bool = True
    #: the observation group the environment returns (see
    #: :data:`parawalk.envs.observations.GROUPS`): ``"policy"`` (the actor's) or ``"critic"``
    #: (policy + privileged); the critic group is also in ``info["observations"]``
    observation: str = "policy"
    #: repeat a steady gait cycle of a walking reference shorter than the horizon until it
    #: lasts that long (the start and the stop of the OCP walk are kept); see
    #: :func:`parawalk.gaits.extend.extend_gait`
    extend_reference: bool = True
    #: half-width of a uniform noise added to the actuated joints at reset (rad), then projected
    #: onto the closure manifold; 0 = start exactly on the reference
    reset_noise_scale: float = 0.0
    #: weights and widths of the reward terms
    rewards: RewardsCfg = field(default_factory=RewardsCfg)
    #: physics
    sim: SimCfg = field(default_factory=SimCfg)
    #: episode end; ``termination.max_episode_s`` is the horizon
    termination: TerminationCfg = field(default_factory=TerminationCfg)
    #: domain randomisation
    randomization: RandomizationCfg = field(default_factory=RandomizationCfg)

    def __post_init__(self) -> None:
        """Refuse a task no environment could run, naming the field, before one is built."""
        robot_cfg(self.robot).check_variant(self.actuation)
        group_terms(self.observation)
        if not self.action_bound > 0.0:
            raise ValueError(f"action_bound must be positive, not {self.action_bound}")
        check_nonnegative(
            "task", action_scale=self.action_scale, reset_noise_scale=self.reset_noise_scale
        )
        if not 0.0 < self.stair_height <= MAX_STAIR_HEIGHT:
            raise ValueError(
                f"task.stair_height must be in (0, {MAX_STAIR_HEIGHT}] m, the climbs a gait "
                f"can be solved for, not {self.stair_height!r}"
            )
        if not 0 <= self.randomization.max_latency_steps < self.sim.frame_skip:
            raise ValueError(
                f"max_latency_steps must be in [0, frame_skip={self.sim.frame_skip}), not "
                f"{self.randomization.max_latency_steps}"
            )

    def gait_files(self, variant: str | None = None) -> tuple[str, ...]:
        """The gait files the task's reference is made of on ``variant`` (default: the
        actuation): ``command.gaits``, else the robot's shipped speed library, for a commanded
        speed; ``gait``, else the robot's shipped ``motion`` (the climb of ``stair_height`` for
        the stairs), otherwise; empty for the standing reference, which a robot that ships no
        walk also has (:func:`parawalk.gaits.preparation.shipped_gait`, whose
        ``FileNotFoundError`` a missing shipped climb or motion raises)."""
        variant = variant or self.actuation
        if self.command.speed_range is not None:
            if self.command.gaits:
                return self.command.gaits
            return tuple(str(path) for path in shipped_library(variant, self.robot))
        if self.gait == "standing":
            return ()
        if self.gait is not None:
            return (self.gait,)
        shipped = shipped_gait(variant, self.robot, self.motion, self.stair_height)
        return () if shipped is None else (str(shipped),)

    @property
    def max_episode_steps(self) -> int | None:
        """Policy steps of the horizon (``None`` for an infinite one): Gymnasium's
        ``max_episode_steps`` of the registered ids."""
        horizon = self.termination.max_episode_s
        return round(horizon / self.sim.dt) if horizon != float("inf") else None
