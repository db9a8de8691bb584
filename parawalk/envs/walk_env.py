"""The walking environment: a parallel biped in MuJoCo imitating an OCP gait."""

from __future__ import annotations

import dataclasses
import textwrap
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from parawalk.envs import observations
from parawalk.envs.config import TaskCfg
from parawalk.envs.reference import ReferenceState
from parawalk.envs.rendering import offscreen_renderer, tracking_frame
from parawalk.envs.task import WalkTask, reset_options
from parawalk.robots import DEFAULT_ROBOT, robot_cfg


def task_config(
    config: TaskCfg | None,
    robot: str | None = None,
    actuation: str | None = None,
    gait: Any = None,
    privileged: bool | None = None,
    randomize: bool | None = None,
    stair_height: float | None = None,
) -> TaskCfg:
    """``config`` (default ``TaskCfg()``) with the shortcut keyword arguments of the walking
    environments applied (see :class:`WalkEnv`)."""
    cfg = config if config is not None else TaskCfg()
    overrides: dict[str, Any] = {}
    if robot is not None:
        overrides["robot"] = robot
    if actuation is not None:
        overrides["actuation"] = actuation
    if isinstance(gait, str | Path):
        overrides["gait"] = str(gait)
    if privileged is not None:
        overrides["observation"] = "critic" if privileged else "policy"
    if stair_height is not None:
        overrides["stair_height"] = stair_height
    if randomize is not None:
        overrides["randomization"] = dataclasses.replace(cfg.randomization, enabled=randomize)
    return dataclasses.replace(cfg, **overrides)


def gait_object(gait: Any) -> Any:
    """The in-memory reference of a ``gait`` shortcut argument (a ``ReferenceGait`` or a
    reference motion), ``None`` for a file (``str`` or ``Path``: it goes into the task's
    configuration, :func:`task_config`) or none."""
    return None if gait is None or isinstance(gait, str | Path) else gait


def check_actions(actions: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``actions`` if of ``shape`` and finite.

    Raises:
        ValueError: naming the wrong shape, or the NaN or infinite entries.
    """
    if actions.shape != shape:
        raise ValueError(f"action must have shape {shape}, not {actions.shape}")
    if not np.all(np.isfinite(actions)):
        bad = "NaN" if np.any(np.isnan(actions)) else "infinite"
        raise ValueError(
            f"action contains {bad} values at indices {np.argwhere(~np.isfinite(actions)).tolist()}"
        )
    return actions


class WalkEnv(gym.Env):
    """A parallel biped imitating an optimal-control gait (see :data:`parawalk.envs.TASKS`):
    ``parawalk/Walk-v0`` (0.5 m/s), ``parawalk/WalkFast-v0`` (0.7 m/s),
    ``parawalk/WalkCommand-v0`` (a forward speed commanded per episode in [0.1, 0.7] m/s) and
    ``parawalk/Stairs-v0`` (up a flight of six steps, ``stair_height`` each, onto a landing).

    The robot (``TaskCfg.robot``, a name of :data:`parawalk.robots.ROBOTS`) is simulated in
    MuJoCo with its leg-linkage loops closed by ``weld`` equality constraints (the complete
    model) or with the loops frozen (the simplified, serial model). Its actuators are DC motors
    under a PD servo, both inside the simulator (:mod:`parawalk.envs.motors`): the servo's force
    clamped to the peak torque, the back-EMF as the actuator's damping (peak torque over no-load
    speed), so that each motor stays on its torque-speed envelope at every substep; on the
    motors for ``actuation="complete"``, on the serial joints for ``"simplified"`` (their limits,
    gains and back-EMF the motors' reflected through the linkages at the nominal pose, see
    ``docs/env.md``). Physics runs at
    500 Hz (MuJoCo's ``discrete`` integrator), the policy at 50 Hz (``frame_skip`` 10, ``dt`` =
    0.02 s); the loop openings are measured at every substep (see ``docs/env.md``). The task
    itself is a :class:`~parawalk.envs.task.WalkTask` of one world;
    :class:`~parawalk.envs.batched.BatchedWalkEnv` runs many worlds of it (``gym.make_vec``).

    **Task.** Everything that defines the task is one :class:`~parawalk.envs.config.TaskCfg`
    (``config``), which round-trips through :mod:`parawalk.utils.config`; the keyword arguments
    below override its fields.

    **Reference.** An OCP gait of the same model (:mod:`parawalk.envs.reference`): by default the
    robot's shipped ``TaskCfg.motion`` of the actuation (``walk``, ``walk_fast``, ``walk_slow``,
    ``walk_slowest``, or ``stairs`` of ``stair_height``,
    ``parawalk.gaits.reference_gait.default_gait_path``); without a shipped walk, a standing
    reference at the nominal pose with gravity-compensation torques. Episodes
    start at a random time of the reference (reference state initialisation) on its state,
    which is closed for the complete model.

    **Commanded speed** (``TaskCfg.command``, ``parawalk/WalkCommand-v0``). Every reset draws a
    forward speed uniformly in ``command.speed_range`` (``options={"speed": v}`` fixes it); the
    reference is then a library of OCP walks of one timing at several speeds (shipped: 0.1, 0.3,
    0.5 and 0.7 m/s), the two walks around the command blended linearly at the same time, so at
    the same gait phase (:class:`~parawalk.envs.reference.SpeedLibrary`). The command is the
    ``command_speed`` observation and ``info["speed_command"]``; every reward term then tracks
    the blended reference.

    **Stairs** (``TaskCfg.motion="stairs"``, ``parawalk/Stairs-v0``). The reference is the OCP's
    climb of stairs ``stair_height`` high (``gym.make(..., stair_height=0.05)``, a shipped
    height, or ``gait=`` a climb solved with ``parawalk gait --stair-height``), and the scene has
    its flight of steps: one box per tread, as high as the gait's step heights, the risers
    halfway between the OCP's footholds, the last tread a 1 m landing
    (:class:`~parawalk.envs.scene.Stairs`). A climb is not lengthened (its cycles do not repeat
    on the same ground): an episode ends with the reference, on the landing.

    **Action space.** ``Box(-1, 1, (nu,), float32)``, one entry per actuator, in the order of
    ``robot.cfg.actuated_names(actuation)``: leg by leg, the motors (complete) or the serial
    joints (simplified); on BattoBot hip yaw, hip roll, hip pitch, then knee motor, ankle motor
    a, ankle motor b, or knee, ankle pitch, ankle roll. Each step sets the PD targets to::

        q_target = q_ref(t + dt/2) + action_scale * clip(action, -1, 1)
        v_target = v_ref(t + dt/2)                        (velocity_targets=True, else 0)
        command  = kp (q_target - q) + kv (v_target - v) + tau_ref + b v
        torque   = clip(command, ±limit) - b v

    with ``tau_ref`` the reference feed-forward torque (``feedforward=True``), sent as a target
    offset so the torque limit holds on the total, ``b`` the motor's back-EMF damping and ``kv``
    the larger of the servo's damping gain and ``b`` (the servo leaves to the back-EMF the part
    of its damping that the back-EMF gives). A NaN or infinite action raises
    ``ValueError``.

    **Observations** (:mod:`parawalk.envs.observations`): ordered terms in two groups,
    ``policy`` (the actor's) and ``critic`` (the policy group, then privileged terms). The
    observation space is ``Box(-inf, inf, (n,), float32)`` of the group ``TaskCfg.observation``
    (``"policy"``; ``privileged=True`` selects ``"critic"``), and ``info["observations"]["critic"]``
    always holds the critic group, for asymmetric actor-critic. :meth:`observation_index` gives a
    term's slice, :attr:`observation_structure` each term's size. Sizes follow the robot; the
    indices below are the default robot's, complete model:

    {observation_table}

    The base velocity and the offset from the reference path are what a tracking policy needs
    to hold the reference's pace (on hardware they come from a state estimator and odometry,
    as in motion-tracking controllers); without them the policy cannot tell that it walks
    ahead of the reference.

    **Rewards** (:mod:`parawalk.envs.rewards`: a table of terms, weights and scales in
    :class:`~parawalk.envs.config.RewardsCfg`), each in ``info["reward_terms"]``, the reward
    being their sum: imitation ``weight exp(-err/scale²)`` of the serial joint positions
    (``joint_pos``) and velocities (``joint_vel``), sole positions relative to the base
    (``feet_pos``), centre of mass (``com``), base orientation (``base_orientation``), base height
    (``base_height``), base horizontal position (``base_position``) and velocity
    (``base_velocity``); minus ``torque`` (mean squared torque over limit) and ``action_rate``
    (mean squared action change).

    **Episode end.** Terminated when the base falls below ``min_base_height`` (0.35 m), tilts more
    than ``max_tilt`` (0.8 rad), strays more than ``max_base_position_error`` (0.5 m) from the
    reference base horizontally (the robot stopped following the motion: standing still is not
    walking), or the physics diverges (``info["unstable"]``). Truncated at the horizon
    ``max_episode_s`` (10 s; the registered ids' ``max_episode_steps`` is the default's, 500
    steps) or at the end of the reference. A walking reference shorter than the horizon is
    lengthened by repeating its steadiest gait cycle (``extend_reference``, see
    :func:`parawalk.gaits.extend.extend_gait`).

    **Info.** ``reward_terms``, ``observations`` (``{"critic": ...}``), ``time`` (reference time,
    s), ``speed_command`` (the commanded forward speed, m/s), ``phase``, ``closure_pos`` and
    ``closure_rot`` (largest weld violation, m and rad: after a step, the largest over its
    physics substeps), ``base_height``; after a step, ``envelope_excess`` (the largest excess of
    a motor's torque over its torque-speed envelope at any substep, N m: zero up to rounding,
    see :mod:`parawalk.envs.motors`), ``unstable`` and ``termination`` (why the episode was
    terminated: ``"unstable"``, ``"base_height"``, ``"tilt"``, ``"off_path"``, or ``""``).

    Args:
        config: the task (:class:`~parawalk.envs.config.TaskCfg`); default ``TaskCfg()``.
        robot: robot name (overrides ``config.robot``).
        actuation: ``"complete"`` or ``"simplified"`` (overrides ``config.actuation``).
        gait: the reference (overrides ``config.gait``): ``"standing"`` or a gait ``.npz`` path
            (recorded in ``cfg.gait``), or an in-memory ``ReferenceGait`` or
            :class:`ReferenceMotion` (used as is; ``cfg.gait`` then does not describe it).
        privileged: return the critic group as the observation (``True``) or the policy group
            (overrides ``config.observation``).
        randomize: enable domain randomisation (overrides ``config.randomization.enabled``).
        stair_height: the stair height of the stairs task (m, overrides
            ``config.stair_height``): the shipped climb of that height and its scene.
        render_mode: ``None``, ``"rgb_array"`` (offscreen; set ``MUJOCO_GL=egl`` or ``osmesa`` on
            a machine without a display) or ``"human"`` (MuJoCo's viewer).
        width, height: image size of ``rgb_array``.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}

    def __init__(
        self,
        config: TaskCfg | None = None,
        *,
        robot: str | None = None,
        actuation: str | None = None,
        gait: Any = None,
        privileged: bool | None = None,
        randomize: bool | None = None,
        stair_height: float | None = None,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        cfg = task_config(config, robot, actuation, gait, privileged, randomize, stair_height)
        self.cfg = cfg
        self.render_mode = render_mode
        self.width, self.height = width, height
        self.task = WalkTask(cfg, 1, gait=gait_object(gait))
        self.robot, self.model, self.reference = (
            self.task.robot,
            self.task.model,
            self.task.reference,
        )
        self._data = mujoco.MjData(self.model)
        self._data_current = False
        self.frame_skip, self.dt = self.task.frame_skip, self.task.dt
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}
        self.torque_limits = self.task.torque_limits
        self._base = self.task.base_body
        self.action_space = gym.spaces.Box(
            -self.cfg.action_bound, self.cfg.action_bound, (self.model.nu,), np.float32
        )
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (self.task.n_obs,), np.float32)
        self._renderer: mujoco.Renderer | None = None
        self._viewer: Any = None

    # ----- layout and state ----------------------------------------------------------------
    @property
    def data(self) -> mujoco.MjData:
        """The simulation's whole ``MjData``, current after every reset and step (copied from
        the physics when first read after one); writing its ``qpos`` or ``qvel`` between steps
        moves the robot."""
        if not self._data_current:
            self.task.physics.get_data(0, self._data)
            self._data_current = True
        return self._data

    @property
    def observation_structure(self) -> dict[str, int]:
        """Size of each term of the observation, in order (as Gymnasium's MuJoCo envs have)."""
        layout = self.task.layouts[self.cfg.observation]
        return {name: index.stop - index.start for name, index in layout.items()}

    def observation_index(self, name: str, group: str | None = None) -> slice:
        """Slice of the term ``name`` in the observation of ``group`` (default: the group the
        environment returns; ``"critic"`` for ``info["observations"]["critic"]``)."""
        layout = self.task.layouts[group or self.cfg.observation]
        if name not in layout:
            raise KeyError(
                f"no observation term {name!r} in group {group or self.cfg.observation!r}; "
                f"its terms: {', '.join(layout)}"
            )
        return layout[name]

    @property
    def actuated_qpos_index(self) -> np.ndarray:
        """``qpos`` addresses of the actuated joints, in actuator order."""
        return self.task.actuated_q

    @property
    def actuated_qvel_index(self) -> np.ndarray:
        """``qvel`` addresses of the actuated joints, in actuator order."""
        return self.task.actuated_v

    @property
    def serial_qpos_index(self) -> np.ndarray:
        """``qpos`` addresses of the serial joints (both models have them), leg by leg."""
        return self.task.serial_q

    @property
    def serial_qvel_index(self) -> np.ndarray:
        """``qvel`` addresses of the serial joints, leg by leg."""
        return self.task.serial_v

    @property
    def quat_adr(self) -> np.ndarray:
        """``qpos`` addresses of the quaternions (free and ball joints)."""
        return self.task.quat_adr

    @property
    def nominal_qpos(self) -> np.ndarray:
        """The robot's nominal pose (its ``home`` keyframe), the origin of the joint terms."""
        return self.task.nominal_qpos

    @property
    def previous_action(self) -> np.ndarray:
        """The clipped action of the last step (zero after a reset)."""
        return self.task.action[0]

    @property
    def latency_steps(self) -> int:
        """Physics substeps of this episode during which the previous targets still apply."""
        return int(self.task.latency[0])

    @property
    def speed_command(self) -> float:
        """The episode's commanded forward speed (m/s): the reference's own speed unless the
        task commands one (``TaskCfg.command``)."""
        return float(self.task.command[0])

    def base_rotation(self) -> np.ndarray:
        """Rotation matrix of the base (base frame to world)."""
        return self.task.base_rotations(slice(0, 1))[0]

    def reference_state(self, offset: float = 0.0) -> ReferenceState:
        """The reference ``offset`` seconds after the current time (MuJoCo conventions)."""
        return self.reference.state(self.task.time[0] + offset, self.quat_adr, self.task.command[0])

    # ----- episode -------------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start at a random reference time (``options={"time": t}`` fixes it) and, in a
        commanded task, at a random commanded speed (``options={"speed": v}`` fixes it).

        Raises:
            ValueError: another option, a time outside the reference or a speed outside the
                command's range.
        """
        time, speed = reset_options(options)
        super().reset(seed=seed)
        groups = self.task.reset(np.array([0]), [self.np_random], [time], [speed])
        self._data_current = False
        return groups[self.cfg.observation][0], self._info(groups)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply ``action`` for one policy step (``frame_skip`` physics steps)."""
        action = check_actions(np.asarray(action, dtype=float), self.action_space.shape)
        if self._data_current:  # the state may have been written: it is the one to step
            self.task.physics.write_state(0, self._data.qpos, self._data.qvel)
        result = self.task.step(action[None], [self.np_random])
        self._data_current = False
        info = {
            "reward_terms": {k: float(v[0]) for k, v in result.reward_terms.items()},
            "observations": {"critic": result.observations["critic"][0]},
            **_first(self.task.step_info(result)),
        }
        if self.render_mode == "human":
            self.render()
        return (
            result.observations[self.cfg.observation][0],
            float(result.reward[0]),
            bool(result.terminated[0]),
            bool(result.truncated[0]),
            info,
        )

    # ----- internals -----------------------------------------------------------------------
    def tracking_errors(self) -> dict[str, Any]:
        """Errors against the reference at the current time: ``joints`` (serial joints, rad),
        ``feet`` (sole distances per foot, m), ``base`` and ``com`` (position distances, m)."""
        ref = self.reference_state()
        d, ser = self.data, self.serial_qpos_index
        sensors = self.task.sensors
        return {
            "joints": d.qpos[ser] - ref.qpos[ser],
            "feet": np.linalg.norm(d.sensordata[sensors.foot_pos] - ref.feet, axis=1),
            "base": float(np.linalg.norm(d.qpos[:3] - ref.qpos[:3])),
            "com": float(np.linalg.norm(d.sensordata[sensors.com] - ref.com)),
        }

    def feet_forces(self) -> np.ndarray:
        """Contact force of the floor on each foot, world frame (feet x 3, N), leg by leg, of
        the last physics substep."""
        return self.data.sensordata[self.task.sensors.foot_force]

    def _info(self, groups: dict[str, np.ndarray]) -> dict[str, Any]:
        """The info of a reset."""
        return {
            "reward_terms": {},
            "observations": {"critic": groups["critic"][0]},
            **_first(self.task.reset_info(np.zeros(1, dtype=int))),
        }

    # ----- rendering -----------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        """An RGB frame (``rgb_array``) from a camera following the base, or a viewer update."""
        if self.render_mode == "rgb_array":
            if self._renderer is None:
                self._renderer = offscreen_renderer(self.model, self.height, self.width)
            return tracking_frame(self._renderer, self.data, self._base)
        if self.render_mode == "human":
            data = self.data  # brought up to date for the viewer, which holds it
            if self._viewer is None:
                from mujoco import viewer

                self._viewer = viewer.launch_passive(self.model, data)
            self._viewer.sync()
        return None

    def close(self) -> None:
        """Release the renderer and the viewer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None


WalkEnv.__doc__ = WalkEnv.__doc__.replace(
    "{observation_table}",
    textwrap.indent(
        observations.observation_table(observations.counts(robot_cfg(DEFAULT_ROBOT), "complete")),
        "    ",
    ).lstrip(),
)


def _first(entries: dict[str, np.ndarray]) -> dict[str, Any]:
    """The first world's value of each per-world info entry, as a Python scalar."""
    return {
        key: values[0].item() if hasattr(values[0], "item") else values[0]
        for key, values in entries.items()
    }
