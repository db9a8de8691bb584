"""Configuration of the walking environment: dataclasses with documented defaults.

Every field can be overridden from ``gym.make`` through the environment's ``config`` argument, e.g.
``gym.make("parawalk/Walk-v0", config=EnvConfig(action_scale=0.1))``, or through the shortcut
keyword arguments listed in :class:`parawalk.envs.walk_env.WalkEnv`.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class RewardConfig:
    """Weights and kernel widths of the reward terms (see :mod:`parawalk.envs.rewards`).

    Imitation terms are ``weight * exp(-err² / sigma²)`` in [0, weight]; regularisation terms are
    ``-weight * penalty`` with a penalty normalised to be about 1 at its worst.
    """

    #: serial-joint positions against the reference (mean squared error, rad²)
    joint_pos_weight: float = 0.3
    joint_pos_sigma: float = 0.15
    #: serial-joint velocities (mean squared error, (rad/s)²)
    joint_vel_weight: float = 0.1
    joint_vel_sigma: float = 2.0
    #: sole positions relative to the base (mean squared distance over both feet, m²)
    feet_pos_weight: float = 0.2
    feet_pos_sigma: float = 0.05
    #: centre of mass position (squared distance, m²)
    com_weight: float = 0.1
    com_sigma: float = 0.05
    #: base orientation (squared rotation angle between base and reference base, rad²)
    base_orientation_weight: float = 0.15
    base_orientation_sigma: float = 0.3
    #: base height (squared error, m²)
    base_height_weight: float = 0.15
    base_height_sigma: float = 0.05
    #: base horizontal position (squared distance, m²): the integral of the speed error, so the
    #: term that holds the walking speed over a whole episode. sigma 0.25 m still reaches the
    #: off-path termination (0.5 m, where the term is 2 % of its weight). With sigma 0.5 m and
    #: weight 0.2, being 0.2 m behind cost 0.03 per step, and a policy 3 % slower than the
    #: reference ended 0.5 m behind after 9 to 10 s
    base_position_weight: float = 0.3
    base_position_sigma: float = 0.25
    #: base horizontal velocity, world frame (squared error, (m/s)²): the speed within the gait
    #: cycle, which the position term sees only once it has accumulated
    base_velocity_weight: float = 0.1
    base_velocity_sigma: float = 0.25
    #: actuator effort: mean of (actuator force / torque limit)²
    torque_weight: float = 0.05
    #: action smoothness: mean of (a_t - a_{t-1})² over the 12 actions
    action_rate_weight: float = 0.05


@dataclass
class SimConfig:
    """Physics settings; the robot file fixes the integrator (``implicitfast``) and actuators."""

    #: physics time step (s); 1 kHz: over random-action rollouts the loops open by up to 4 mm
    #: at 500 Hz (solref 0.004 1), 0.95 mm at 1 kHz (0.002 1) and 0.49 mm at 1 kHz (0.002 0.5)
    timestep: float = 0.001
    #: physics steps per policy step; 20 gives a 50 Hz policy
    frame_skip: int = 20
    #: time constant and damping ratio of the six loop-closure welds (MuJoCo ``solref``). The
    #: time constant is two time steps, the smallest MuJoCo accepts; the damping ratio 0.5 makes
    #: the weld 4x stiffer at the same damping (MuJoCo drops the centripetal term of the
    #: constraint acceleration, so the steady violation is that term over the stiffness);
    #: 0.3 diverged (tried at 500 Hz)
    closure_solref: tuple[float, float] = (0.002, 0.5)
    #: impedance of the welds (MuJoCo ``solimp``: dmin, dmax, width)
    closure_solimp: tuple[float, float, float] = (0.99, 0.999, 1e-4)
    #: sliding friction of the floor (the feet boxes have 1.0 and priority, see randomization)
    floor_friction: float = 1.0


@dataclass
class TerminationConfig:
    """Early termination (a fall) and truncation (episode time)."""

    #: terminate when the base is lower than this (m); nominal 0.5725, walking 0.56 to 0.63
    min_base_height: float = 0.35
    #: terminate when the base z axis tilts more than this from the vertical (rad)
    max_tilt: float = 0.8
    #: terminate when the base is farther than this from the reference base horizontally (m)
    max_base_position_error: float = 0.5
    #: truncate after this many seconds (also truncated when the reference ends)
    max_episode_s: float = 10.0
    #: reset times are drawn in [0, reference duration - min_remaining_s] (reference state
    #: initialisation)
    min_remaining_s: float = 1.0
    #: share of the resets made at the start of the reference (t = 0) rather than at a uniform
    #: time: the start from rest is where evaluation begins and, in a 10 s reference, only the
    #: first 2 s of it (a policy trained with uniform resets fell there)
    reset_at_start_prob: float = 0.2


@dataclass
class RandomizationConfig:
    """Domain randomisation, resampled at every reset. Everything is off by default."""

    enabled: bool = False
    #: sliding friction of the feet and floor, uniform in this range
    friction_range: tuple[float, float] = (0.4, 1.0)
    #: per-body mass and inertia scale, uniform in this range
    mass_scale_range: tuple[float, float] = (0.9, 1.1)
    #: per-actuator strength scale (PD gains and torque limit), uniform in this range
    motor_strength_range: tuple[float, float] = (0.9, 1.1)
    #: observation noise multiplier (0 = none); per-quantity magnitudes below, uniform noise
    obs_noise_scale: float = 0.0
    obs_noise_gravity: float = 0.05
    obs_noise_ang_vel: float = 0.2
    obs_noise_joint_pos: float = 0.01
    obs_noise_joint_vel: float = 1.5
    #: action latency: physics steps (0..max) during which the previous target is still applied
    max_latency_steps: int = 0


@dataclass
class EnvConfig:
    """Everything that defines an environment instance besides the reference gait."""

    #: ``"complete"`` (12 motors through the linkages) or ``"simplified"`` (12 serial joints)
    actuation: str = "complete"
    #: target = reference + action_scale * action (rad), per actuated joint
    action_scale: float = 0.25
    #: add the reference's feed-forward torque to the PD (within the torque limits)
    feedforward: bool = True
    #: use the reference joint velocities as the PD velocity targets (else zero)
    velocity_targets: bool = True
    #: append the privileged group (critic) to the observation vector
    privileged: bool = False
    #: repeat a steady gait cycle of a walking reference shorter than ``max_episode_s`` until
    #: it lasts that long (the start and the stop of the OCP walk are kept); see
    #: :func:`parawalk.gaits.extend.extend_gait`
    extend_reference: bool = True
    #: std of a uniform noise added to the actuated joints at reset (rad), then projected
    #: onto the closure manifold; 0 = start exactly on the reference
    reset_noise_scale: float = 0.0
    reward: RewardConfig = field(default_factory=RewardConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    termination: TerminationConfig = field(default_factory=TerminationConfig)
    randomization: RandomizationConfig = field(default_factory=RandomizationConfig)
