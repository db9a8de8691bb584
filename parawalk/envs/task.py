"""The walking task over many worlds at once: resets, actions, observations, rewards, ends.

:class:`WalkTask` is the whole task of :class:`~parawalk.envs.walk_env.WalkEnv` for ``nworld``
worlds that share a model and a reference: the single environment is a task of one world, the
batched one (:class:`~parawalk.envs.batched.BatchedWalkEnv`) a task of many, so both compute
the same observations, rewards and ends with the same code. Physics is a
:class:`~parawalk.envs.physics.BatchPhysics` (CPU threads; for one world a
:class:`~parawalk.envs.physics.WorldPhysics`, the same to the bit) or, with ``backend="warp"``,
a :class:`~parawalk.envs.warp_physics.WarpPhysics` (MuJoCo Warp); observations and rewards are
numpy over the worlds, from ``qpos``, ``qvel`` and the scene's sensors
(:mod:`parawalk.envs.scene`).

Each world draws from its own random generator, in the order a single environment does, so
world ``i`` of a task reset with seed ``s + i`` follows the same trajectory as a single
environment reset with that seed, under the same actions.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from parawalk.envs import observations, rewards
from parawalk.envs.config import TaskCfg
from parawalk.envs.lookahead import ReferenceLookahead
from parawalk.envs.motors import MotorEnvelope
from parawalk.envs.physics import BatchPhysics, WorldPhysics
from parawalk.envs.randomization import ModelRandomizer, observation_noise
from parawalk.envs.reference import (
    ReferenceMotion,
    ReferenceState,
    SpeedLibrary,
    load_library,
    load_reference,
)
from parawalk.envs.scene import Sensors, Stairs, build_model
from parawalk.robots import Robot, load

#: the physics engines a task can run on
BACKENDS = ("cpu", "warp")

#: why an episode ended, in the order the checks are made ("" while it goes on)
TERMINATIONS = ("unstable", "base_height", "tilt", "off_path")
_REASONS = np.array(("", *TERMINATIONS), dtype=object)


@dataclass
class StepResult:
    """What one step of every world gives (one row per world).

    Attributes:
        observations: every observation group at the new state, ``(n, size)`` each.
        phase: the reference's gait phase at the new time.
        reward: the sum of the terms, ``(n,)``.
        reward_terms: each weighted term, ``(n,)`` each.
        terminated, truncated: the episode ended by a fall (or diverged physics), or at the
            horizon or the end of the reference.
        termination: why it was terminated (a name of :data:`TERMINATIONS`, or ``""``; an
            object array of ``str``).
        unstable: the physics diverged in this step.
        closure_pos, closure_rot: largest opening (m) and rotation error (rad) of the loop
            closures over the substeps of the step.
        envelope_excess: largest excess of a motor's torque over its torque-speed envelope
            over the substeps of the step (N m, :class:`~parawalk.envs.motors.MotorEnvelope`).
    """

    observations: dict[str, np.ndarray]
    phase: np.ndarray
    reward: np.ndarray
    reward_terms: dict[str, np.ndarray]
    terminated: np.ndarray
    truncated: np.ndarray
    termination: np.ndarray
    unstable: np.ndarray
    closure_pos: np.ndarray
    closure_rot: np.ndarray
    envelope_excess: np.ndarray


#: the options a reset takes: a reference time (s) and a commanded speed (m/s)
RESET_OPTIONS = ("time", "speed")


def reset_options(options: dict[str, Any] | None) -> tuple[float | None, float | None]:
    """The reference time and the commanded speed of a reset's ``options`` (``None`` where not
    given).

    Raises:
        ValueError: an option other than :data:`RESET_OPTIONS` (a misspelt one would be
            ignored otherwise).
    """
    options = options or {}
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise ValueError(
            f"unknown reset option(s) {', '.join(map(repr, unknown))}; the options: "
            f"{', '.join(RESET_OPTIONS)}"
        )
    return options.get("time"), options.get("speed")


#: the info entries of a step that a reset does not give (:meth:`WalkTask.step_info`)
STEP_ONLY_INFO = ("envelope_excess", "unstable", "termination")


def task_reference(cfg: TaskCfg, robot: Robot, gait: Any = None) -> ReferenceMotion | SpeedLibrary:
    """The reference of the task ``cfg`` on ``robot``, as long as its horizon: the speed library
    of a commanded task (``cfg.command.gaits``, or the walks ``gait``), else its gait (or
    ``gait``, an in-memory one).

    Raises:
        ValueError: a command range outside the library's speeds, and whatever
            :func:`~parawalk.envs.reference.load_reference` refuses.
    """
    horizon = cfg.termination.max_episode_s
    duration = horizon if np.isfinite(horizon) else 10.0
    speed_range = cfg.command.speed_range
    if speed_range is None or isinstance(gait, SpeedLibrary):
        reference = load_reference(
            cfg.gait if gait is None else gait,
            robot,
            duration=duration,
            extend=cfg.extend_reference,
            allow_infeasible=cfg.allow_infeasible_reference,
            motion=cfg.motion,
            stair_height=cfg.stair_height,
        )
    else:
        reference = load_library(
            cfg.command.gaits if gait is None else tuple(gait),
            robot,
            duration=duration,
            allow_infeasible=cfg.allow_infeasible_reference,
        )
    if speed_range is not None:
        low, high = reference.speed_range
        if not low - 1e-9 <= speed_range[0] <= speed_range[1] <= high + 1e-9:
            raise ValueError(
                f"command speed_range {speed_range} m/s is outside the speed library's "
                f"[{low}, {high}] m/s"
            )
    return reference


class WalkTask:
    """The walking task of ``cfg`` in ``nworld`` worlds (see :class:`WalkEnv` for the task).

    Args:
        cfg: the task.
        nworld: number of worlds.
        gait: an in-memory reference (``ReferenceGait``, :class:`ReferenceMotion` or, for a
            commanded speed, :class:`SpeedLibrary`) used instead of ``cfg.gait`` (or
            ``cfg.command.gaits``), or ``None``.
        backend: ``"cpu"`` (MuJoCo, ``nthread`` threads) or ``"warp"`` (MuJoCo Warp, the
            ``warp`` extra; no domain randomisation of the model).
        nthread: CPU threads stepping the worlds (``backend="cpu"``).
    """

    def __init__(
        self,
        cfg: TaskCfg,
        nworld: int = 1,
        gait: Any = None,
        backend: str = "cpu",
        nthread: int = 1,
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(
                f"unknown physics backend {backend!r}; backends: {', '.join(BACKENDS)}"
            )
        if nworld < 1:
            raise ValueError(f"a task needs at least one world, not {nworld}")
        if backend == "warp" and cfg.randomization.enabled:
            raise ValueError(
                "domain randomisation of the model runs on the CPU backend only; "
                "use backend='cpu' or disable TaskCfg.randomization"
            )
        self.cfg = cfg
        self.nworld = nworld
        self.robot = load(cfg.robot, cfg.actuation)
        self.reference = task_reference(cfg, self.robot, gait)
        #: the stairs the reference climbs, built into the scene (``None`` on flat ground)
        self.stairs = (
            Stairs.of_reference(self.reference)
            if isinstance(self.reference, ReferenceMotion)
            else None
        )
        self.model = build_model(self.robot, cfg.sim, self.stairs)
        self.frame_skip = cfg.sim.frame_skip
        self.dt = self.model.opt.timestep * self.frame_skip

        m = self.model
        joints = m.actuator_trnid[:, 0]
        self.actuated_q = m.jnt_qposadr[joints]
        self.actuated_v = m.jnt_dofadr[joints]
        serial = [m.joint(n).id for n in self.robot.serial_joints]
        self.serial_q, self.serial_v = m.jnt_qposadr[serial], m.jnt_dofadr[serial]
        self.quat_adr = np.concatenate(
            [
                m.jnt_qposadr[m.jnt_type == t] + (3 if t == mujoco.mjtJoint.mjJNT_FREE else 0)
                for t in (mujoco.mjtJoint.mjJNT_FREE, mujoco.mjtJoint.mjJNT_BALL)
            ]
        ).astype(int)
        self.nominal_qpos = m.key_qpos[m.key("home").id].copy()
        self._kp = m.actuator_gainprm[:, 0].copy()
        # the motor's damping gain: the servo's velocity gain and the back-EMF together
        self._kv = -m.actuator_biasprm[:, 2] + m.actuator_damping
        self.torque_limits = m.actuator_forcerange[:, 1].copy()
        self.base_body = m.body(self.robot.cfg.base_body).id
        self.sensors = Sensors.of(m, self.robot)
        self.envelope = MotorEnvelope.of(m, self.robot.torque_limits, self.robot.velocity_limits)
        self._rewards = rewards.reward_table(cfg.rewards)

        sizes = observations.counts(self.robot.cfg, self.robot.variant)
        self.layouts = {g: observations.layout(g, sizes) for g in observations.GROUPS}
        self._terms = observations.GROUPS["critic"]  # every term of every group
        self._group_stops = {
            group: max(index.stop for index in self.layouts[group].values())
            for group in observations.GROUPS
        }
        noisy = [t for t in self._terms if t.noise is not None]
        self._noisy = [(t.name, t.size(sizes)) for t in noisy]
        self._noise = observation_noise(
            cfg.randomization, [(t.noise, t.size(sizes)) for t in noisy]
        )
        self.n_obs = max(index.stop for index in self.layouts[cfg.observation].values())

        # one model per world when randomised (each world draws its own), else one for all
        self.models = [m] + (
            [copy.copy(m) for _ in range(nworld - 1)] if cfg.randomization.enabled else []
        )
        self._randomizer = ModelRandomizer(m, cfg.randomization)
        if backend == "warp":
            from parawalk.envs.warp_physics import WarpPhysics

            self.physics = WarpPhysics(m, nworld)
        else:
            self.physics = WorldPhysics(m) if nworld == 1 else BatchPhysics(m, nworld, nthread)
            self._set_models()

        self.time = np.zeros(nworld)
        #: the reference mid-step (the targets) and at the end of each world's coming steps
        self._lookahead = ReferenceLookahead(
            self.reference, self.quat_adr, self.dt, (0.5 * self.dt, self.dt), nworld
        )
        #: each world's commanded forward speed (m/s): the reference's own without a command
        self.command = np.full(nworld, self.reference.speed)
        self.elapsed = np.zeros(nworld, dtype=int)
        self.latency = np.zeros(nworld, dtype=int)
        #: (nworld, frame_skip, 1): the substeps of each world that apply the new targets
        self._late = np.ones((nworld, self.frame_skip, 1), dtype=bool)
        self.action = np.zeros((nworld, m.nu))
        self.ctrl = np.zeros((nworld, m.nu))
        self.sensordata = np.zeros((nworld, m.nsensordata))

    # ----- state -------------------------------------------------------------------------------
    def base_rotations(self, ids: np.ndarray | slice = slice(None)) -> np.ndarray:
        """Rotation matrices of the bases of worlds ``ids``, base frame to world (n, 3, 3)."""
        return self.sensordata[ids][:, self.sensors.base_axes].transpose(0, 2, 1)

    def world_state(self, ids: np.ndarray | slice = slice(None)) -> observations.WorldState:
        """The observation terms' view of worlds ``ids`` at their current state."""
        sensordata = self.sensordata[ids]
        return observations.WorldState(
            qpos=self.physics.qpos[ids],
            qvel=self.physics.qvel[ids],
            base_rot=self.base_rotations(ids),
            feet_force=sensordata[:, self.sensors.foot_force],
            previous_action=self.action[ids],
            speed=self.command[ids],
            nominal_qpos=self.nominal_qpos,
            actuated_q=self.actuated_q,
            actuated_v=self.actuated_v,
            serial_q=self.serial_q,
            serial_v=self.serial_v,
        )

    def reference_states(
        self, offset: float = 0.0, ids: np.ndarray | slice = slice(None)
    ) -> ReferenceState:
        """The reference ``offset`` seconds after each world's current time."""
        return self.reference.states(self.time[ids] + offset, self.quat_adr, self.command[ids])

    def observe(
        self,
        ids: np.ndarray | slice,
        rngs: list[np.random.Generator],
        ref: ReferenceState | None = None,
    ) -> dict[str, np.ndarray]:
        """Every observation group of worlds ``ids`` at their current state (``ref``: the
        reference at their current times, if already at hand), the noise of each world drawn
        from its generator (``rngs``, one per world of ``ids``) once per term."""
        state = self.world_state(ids)
        ref = self.reference_states(ids=ids) if ref is None else ref
        values = {t.name: t.function(state, ref) for t in self._terms}
        if self._noise.any():
            noise = np.stack([rng.uniform(-self._noise, self._noise) for rng in rngs])
            start = 0
            for name, n in self._noisy:
                values[name] = values[name] + noise[:, start : start + n]
                start += n
        # every group is the critic group or a prefix of it (observations.GROUPS)
        critic = np.concatenate([values[t.name] for t in self._terms], axis=1).astype(np.float32)
        return {group: critic[:, :stop] for group, stop in self._group_stops.items()}

    # ----- episodes ----------------------------------------------------------------------------
    def reset(
        self,
        ids: np.ndarray,
        rngs: list[np.random.Generator],
        times: list[float | None] | None = None,
        speeds: list[float | None] | None = None,
    ) -> dict[str, np.ndarray]:
        """Start a new episode in worlds ``ids``, each at a random reference time drawn from its
        generator (``rngs``, one per world of ``ids``) unless ``times`` gives it, and, with a
        commanded speed (``cfg.command``), at a random command unless ``speeds`` gives it;
        returns their observation groups.

        Raises:
            ValueError: a speed given without a command, or outside the command's range; a time
                outside the reference, [0, duration).
        """
        ids = np.asarray(ids, dtype=int)
        times = [None] * len(ids) if times is None else times
        speeds = [None] * len(ids) if speeds is None else speeds
        speed_range = self.cfg.command.speed_range
        for time in times:
            if time is not None and not 0.0 <= time < self.reference.duration:
                raise ValueError(
                    f"reset time {time} s is outside the reference, [0, "
                    f"{self.reference.duration:g}) s"
                )
        for speed in speeds:
            if speed is not None and (
                speed_range is None or not speed_range[0] <= speed <= speed_range[1]
            ):
                raise ValueError(
                    f"commanded speed {speed} m/s: the task commands "
                    + (f"speeds in {list(speed_range)} m/s" if speed_range else "no speed")
                )
        term = self.cfg.termination
        qpos = np.empty((len(ids), self.model.nq))
        qvel = np.empty((len(ids), self.model.nv))
        for row, (world, rng, time, speed) in enumerate(zip(ids, rngs, times, speeds, strict=True)):
            model = self.models[world] if len(self.models) > 1 else self.models[0]
            self.latency[world] = self._randomizer.sample(model, rng).latency_steps
            self._late[world, :, 0] = np.arange(self.frame_skip) >= self.latency[world]
            if speed_range is not None:  # drawn even when given: the same stream either way
                drawn = rng.uniform(*speed_range)
                self.command[world] = drawn if speed is None else speed
            latest = max(0.0, self.reference.duration - term.min_remaining_s)
            if rng.uniform() < term.reset_at_start_prob:
                latest = 0.0
            t0 = float(time if time is not None else rng.uniform(0.0, latest))
            ref = self.reference.state(t0, self.quat_adr, self.command[world])
            qpos[row], qvel[row] = ref.qpos, ref.qvel
            if self.cfg.reset_noise_scale > 0.0:
                qpos[row, self.actuated_q] += rng.uniform(
                    -self.cfg.reset_noise_scale, self.cfg.reset_noise_scale, self.model.nu
                )
            if self.robot.closures:  # interpolated or perturbed: close the loops on the motors
                q = self.robot.project(self.robot.qpos_to_q(qpos[row]), hold="motors")
                v = self.robot.project_velocity(q, self.robot.qvel_to_v(qpos[row], qvel[row]))
                qpos[row], qvel[row] = self.robot.q_to_qpos(q), self.robot.v_to_qvel(q, v)
            self.time[world], self.elapsed[world] = t0, 0
        self._lookahead.restart(ids)
        if self.cfg.randomization.enabled:  # the worlds' models were edited
            self._set_models()
        self.action[ids] = 0.0
        self.ctrl[ids] = self._targets(self.reference_states(ids=ids), self.action[ids])
        self.physics.set_state(ids, qpos, qvel, self.ctrl[ids])
        self.sensordata[ids] = self.physics.sensordata[ids]
        return self.observe(ids, rngs)

    def step(self, actions: np.ndarray, rngs: list[np.random.Generator]) -> StepResult:
        """One policy step of every world (``frame_skip`` physics substeps): ``actions``
        ``(nworld, nu)``, finite; ``rngs`` the worlds' generators (observation noise)."""
        actions = np.clip(actions, -self.cfg.action_bound, self.cfg.action_bound)
        ref_mid, ref = self._lookahead.next(self.time, self.command)
        target = self._targets(ref_mid, actions)
        # the previous targets hold for the first `latency` substeps of each world
        ctrl = np.where(self._late, target[:, None, :], self.ctrl[:, None, :])
        self.ctrl = target
        substeps, unstable = self.physics.step(ctrl)
        self.sensordata = self.physics.sensordata.copy()
        # (each record's forces and speeds are of one state, before row 0 is replaced)
        envelope_excess = self.envelope.excess(substeps, self.sensors)
        # the records describe the states the substeps started from: the step's own states are
        # records 1.. and the new state
        substeps[:, 0] = self.sensordata
        closure_pos, closure_rot = self.sensors.closure(substeps)
        self.time += self.dt
        self.elapsed += 1
        terms = rewards.evaluate(self._rewards, self._reward_context(ref, actions))
        self.action = actions
        termination = self._termination(ref, unstable)
        truncated = (self.elapsed * self.dt >= self.cfg.termination.max_episode_s - 1e-9) | (
            self.time >= self.reference.duration - 1e-9
        )
        return StepResult(
            observations=self.observe(slice(None), rngs, ref),
            phase=np.asarray(ref.phase),
            reward=sum(terms.values()),
            reward_terms=terms,
            terminated=termination.astype(bool),
            truncated=truncated,
            termination=termination,
            unstable=unstable,
            closure_pos=closure_pos,
            closure_rot=closure_rot,
            envelope_excess=envelope_excess,
        )

    # ----- infos ---------------------------------------------------------------------------
    def step_info(self, result: StepResult) -> dict[str, np.ndarray]:
        """The per-world entries of a step's info, every world (beside ``reward_terms`` and
        ``observations``): the entries of :meth:`reset_info` at the new state, then
        :data:`STEP_ONLY_INFO`."""
        return {
            **self._state_info(slice(None), result.phase, result.closure_pos, result.closure_rot),
            "envelope_excess": result.envelope_excess,
            "unstable": result.unstable,
            "termination": result.termination,
        }

    def reset_info(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """The per-world entries of the info of worlds ``ids`` just reset: reference time,
        commanded speed, gait phase, loop opening and rotation error, base height."""
        pos, rot = self.sensors.closure(self.sensordata[ids])
        return self._state_info(ids, self.reference_states(ids=ids).phase, pos, rot)

    def _state_info(
        self, ids: np.ndarray | slice, phase: np.ndarray, pos: np.ndarray, rot: np.ndarray
    ) -> dict[str, np.ndarray]:
        return {
            "time": self.time[ids].copy(),
            "speed_command": self.command[ids].copy(),
            "phase": np.array(phase, dtype=float, copy=True),
            "closure_pos": pos,
            "closure_rot": rot,
            "base_height": self.physics.qpos[ids, 2].copy(),
        }

    # ----- internals ---------------------------------------------------------------------------
    def _set_models(self) -> None:
        """Give the CPU physics the task's models (again, after a randomised reset edited them)."""
        self.physics.set_models(self.models if len(self.models) == self.nworld else self.models[0])

    def _termination(self, ref: ReferenceState, unstable: np.ndarray) -> np.ndarray:
        """Why each world's episode ends now (``""`` if it goes on), the first of
        :data:`TERMINATIONS` that holds."""
        term, qpos = self.cfg.termination, self.physics.qpos
        up = self.sensordata[:, self.sensors.base_axes[2, 2]]  # the base z axis' height
        tilt = np.arccos(np.minimum(np.maximum(up, -1.0), 1.0))
        offset = qpos[:, :2] - ref.qpos[:, :2]
        conditions = (
            unstable,
            qpos[:, 2] < term.min_base_height,
            tilt > term.max_tilt,
            np.einsum("ni,ni->n", offset, offset) > term.max_base_position_error**2,
        )
        reason = np.zeros(len(qpos), dtype=int)
        for code in range(len(conditions), 0, -1):  # the first that holds wins
            reason[conditions[code - 1]] = code
        return _REASONS[reason]

    def _targets(self, ref: ReferenceState, action: np.ndarray) -> np.ndarray:
        """Position-actuator controls: reference + residual, with the velocity target and the
        feed-forward torque folded in as an offset of kp."""
        target = ref.qpos[:, self.actuated_q] + self.cfg.action_scale * action
        offset = np.zeros_like(target)
        if self.cfg.velocity_targets:
            offset += self._kv * ref.qvel[:, self.actuated_v]
        if self.cfg.feedforward:
            offset += np.clip(ref.tau, -self.torque_limits, self.torque_limits)
        return target + offset / self._kp

    def _reward_context(self, ref: ReferenceState, action: np.ndarray) -> rewards.RewardContext:
        """What the reward terms read: the simulated and reference states, actuator forces and
        the actions of this and the previous step."""
        qpos, qvel, s = self.physics.qpos, self.physics.qvel, self.sensors
        sim = rewards.TrackedState(
            serial_q=qpos[:, self.serial_q],
            serial_v=qvel[:, self.serial_v],
            feet=self.sensordata[:, s.foot_pos],
            com=self.sensordata[:, s.com],
            base_pos=qpos[:, :3],
            base_quat=qpos[:, 3:7],
            base_vel=qvel[:, :3],
        )
        target = rewards.TrackedState(
            serial_q=ref.qpos[:, self.serial_q],
            serial_v=ref.qvel[:, self.serial_v],
            feet=ref.feet,
            com=ref.com,
            base_pos=ref.qpos[:, :3],
            base_quat=ref.qpos[:, 3:7],
            base_vel=ref.qvel[:, :3],
        )
        return rewards.RewardContext(
            sim=sim,
            ref=target,
            actuator_force=self.sensordata[:, s.actuator_force],
            torque_limits=self.torque_limits,
            action=action,
            previous_action=self.action,
        )
