"""The walking environment: a parallel biped in MuJoCo imitating an OCP gait."""

from __future__ import annotations

import dataclasses
import textwrap
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from parawalk.envs import observations, rewards
from parawalk.envs.closures import closure_violation
from parawalk.envs.config import TaskCfg
from parawalk.envs.randomization import ModelRandomizer, observation_noise
from parawalk.envs.reference import ReferenceMotion, ReferenceState, load_reference
from parawalk.envs.scene import build_model
from parawalk.robots import DEFAULT_ROBOT, load, robot_cfg


class WalkEnv(gym.Env):
    """A parallel biped imitating an optimal-control gait (``parawalk/Walk-v0``).

    The robot (``TaskCfg.robot``, a name of :data:`parawalk.robots.ROBOTS`) is simulated in
    MuJoCo with its leg-linkage loops closed by ``weld`` equality constraints (the complete
    model) or with the loops frozen (the simplified, serial model). Its actuators are MuJoCo
    ``position`` actuators (PD inside the simulator, force range = torque limits): on the motors
    for ``actuation="complete"``, on the serial joints for ``"simplified"``. Physics runs at
    1 kHz, the policy at 50 Hz (``frame_skip`` 20, ``dt`` = 0.02 s): at 500 Hz random actions
    open the loops by up to 4 mm, at 1 kHz by less than 0.75 mm (see ``docs/env.md``).

    **Task.** Everything that defines the task is one :class:`~parawalk.envs.config.TaskCfg`
    (``config``), which round-trips through :mod:`parawalk.utils.config`; the keyword arguments
    below override its fields.

    **Reference.** An OCP gait of the same model (:mod:`parawalk.envs.reference`): by default the
    robot's shipped walk of the actuation (``parawalk.gaits.reference_gait.default_gait_path``),
    else a standing reference at the nominal pose with gravity-compensation torques. Episodes
    start at a random time of the reference (reference state initialisation) on its state,
    which is closed for the complete model.

    **Action space.** ``Box(-1, 1, (nu,), float32)``, one entry per actuator, in the order of
    ``robot.cfg.actuated_names(actuation)``: leg by leg, the motors (complete) or the serial
    joints (simplified); on BattoBot hip yaw, hip roll, hip pitch, then knee motor, ankle motor
    a, ankle motor b, or knee, ankle pitch, ankle roll. Each step sets the PD targets to::

        q_target = q_ref(t + dt/2) + action_scale * clip(action, -1, 1)
        v_target = v_ref(t + dt/2)                        (velocity_targets=True, else 0)
        torque   = clip(kp (q_target - q) + kv (v_target - v) + tau_ref, ±limit)

    with ``tau_ref`` the reference feed-forward torque (``feedforward=True``), sent as a target
    offset so the torque limit holds on the total. A NaN or infinite action raises ``ValueError``.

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
    s), ``phase``, ``closure_pos`` and ``closure_rot`` (largest weld violation, m and rad),
    ``base_height``; after a step, ``unstable`` and ``termination`` (why the episode was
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
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
    ) -> None:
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
        if randomize is not None:
            overrides["randomization"] = dataclasses.replace(cfg.randomization, enabled=randomize)
        cfg = dataclasses.replace(cfg, **overrides)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        if not 0 <= cfg.randomization.max_latency_steps < cfg.sim.frame_skip:
            raise ValueError(
                f"max_latency_steps must be in [0, frame_skip={cfg.sim.frame_skip}), not "
                f"{cfg.randomization.max_latency_steps}"
            )
        observations.group_terms(cfg.observation)
        self.cfg = cfg
        self.render_mode = render_mode
        self.width, self.height = width, height
        self.robot = load(cfg.robot, cfg.actuation)
        self.model = build_model(self.robot, cfg.sim)
        self.data = mujoco.MjData(self.model)
        horizon = cfg.termination.max_episode_s
        self.reference: ReferenceMotion = load_reference(
            cfg.gait if gait is None or isinstance(gait, str | Path) else gait,
            self.robot,
            duration=horizon if np.isfinite(horizon) else 10.0,
            extend=cfg.extend_reference,
            allow_infeasible=cfg.allow_infeasible_reference,
        )
        self.frame_skip = cfg.sim.frame_skip
        self.dt = self.model.opt.timestep * self.frame_skip
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}

        m = self.model
        joints = m.actuator_trnid[:, 0]
        self._act_q = m.jnt_qposadr[joints]
        self._act_v = m.jnt_dofadr[joints]
        serial = [m.joint(n).id for n in self.robot.serial_joints]
        self._ser_q, self._ser_v = m.jnt_qposadr[serial], m.jnt_dofadr[serial]
        self._quat_adr = np.concatenate(
            [
                m.jnt_qposadr[m.jnt_type == t] + (3 if t == mujoco.mjtJoint.mjJNT_FREE else 0)
                for t in (mujoco.mjtJoint.mjJNT_FREE, mujoco.mjtJoint.mjJNT_BALL)
            ]
        ).astype(int)
        self._qpos0 = m.key_qpos[m.key("home").id].copy()
        self._kp = m.actuator_gainprm[:, 0].copy()
        self._kv = -m.actuator_biasprm[:, 2].copy()
        self.torque_limits = m.actuator_forcerange[:, 1].copy()
        self._base = m.body(self.robot.cfg.base_body).id
        self._feet_sites = [m.site(s).id for s in self.robot.feet_frames]
        self._foot_body = [m.site_bodyid[s] for s in self._feet_sites]
        self._randomizer = ModelRandomizer(m, cfg.randomization)
        self._rewards = rewards.reward_table(cfg.rewards)

        sizes = observations.counts(self.robot.cfg, self.robot.variant)
        self._layouts = {g: observations.layout(g, sizes) for g in observations.GROUPS}
        self._terms = observations.GROUPS["critic"]  # every term of every group
        noisy = [t for t in self._terms if t.noise is not None]
        self._noisy = [(t.name, t.size(sizes)) for t in noisy]
        self._noise = observation_noise(
            cfg.randomization, [(t.noise, t.size(sizes)) for t in noisy]
        )
        n_obs = max(index.stop for index in self._layouts[cfg.observation].values())
        self.action_space = gym.spaces.Box(-1.0, 1.0, (m.nu,), np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)

        self._time = 0.0
        self._elapsed = 0
        self._latency = 0
        self._action = np.zeros(m.nu)
        self._renderer: mujoco.Renderer | None = None
        self._viewer: Any = None

    # ----- layout and state ----------------------------------------------------------------
    @property
    def observation_structure(self) -> dict[str, int]:
        """Size of each term of the observation, in order (as Gymnasium's MuJoCo envs have)."""
        layout = self._layouts[self.cfg.observation]
        return {name: index.stop - index.start for name, index in layout.items()}

    def observation_index(self, name: str, group: str | None = None) -> slice:
        """Slice of the term ``name`` in the observation of ``group`` (default: the group the
        environment returns; ``"critic"`` for ``info["observations"]["critic"]``)."""
        layout = self._layouts[group or self.cfg.observation]
        if name not in layout:
            raise KeyError(
                f"no observation term {name!r} in group {group or self.cfg.observation!r}; "
                f"its terms: {', '.join(layout)}"
            )
        return layout[name]

    @property
    def actuated_qpos_index(self) -> np.ndarray:
        """``qpos`` addresses of the actuated joints, in actuator order."""
        return self._act_q

    @property
    def actuated_qvel_index(self) -> np.ndarray:
        """``qvel`` addresses of the actuated joints, in actuator order."""
        return self._act_v

    @property
    def serial_qpos_index(self) -> np.ndarray:
        """``qpos`` addresses of the serial joints (both models have them), leg by leg."""
        return self._ser_q

    @property
    def serial_qvel_index(self) -> np.ndarray:
        """``qvel`` addresses of the serial joints, leg by leg."""
        return self._ser_v

    @property
    def nominal_qpos(self) -> np.ndarray:
        """The robot's nominal pose (its ``home`` keyframe), the origin of the joint terms."""
        return self._qpos0

    @property
    def previous_action(self) -> np.ndarray:
        """The clipped action of the last step (zero after a reset)."""
        return self._action

    def base_rotation(self) -> np.ndarray:
        """Rotation matrix of the base (base frame to world)."""
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, self.data.qpos[3:7])
        return R.reshape(3, 3)

    def reference_state(self, offset: float = 0.0) -> ReferenceState:
        """The reference ``offset`` seconds after the current time (MuJoCo conventions)."""
        return self.reference.state(self._time + offset, self._quat_adr)

    # ----- episode -------------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start at a random reference time (``options={"time": t}`` fixes it)."""
        super().reset(seed=seed)
        options = options or {}
        m, d = self.model, self.data
        self._latency = self._randomizer.sample(m, self.np_random).latency_steps
        term = self.cfg.termination
        latest = max(0.0, self.reference.duration - term.min_remaining_s)
        if self.np_random.uniform() < term.reset_at_start_prob:
            latest = 0.0
        t0 = float(options.get("time", self.np_random.uniform(0.0, latest)))
        ref = self.reference.state(t0, self._quat_adr)
        mujoco.mj_resetData(m, d)
        d.qpos[:] = ref.qpos
        d.qvel[:] = ref.qvel
        if self.cfg.reset_noise_scale > 0.0:
            d.qpos[self._act_q] += self.np_random.uniform(
                -self.cfg.reset_noise_scale, self.cfg.reset_noise_scale, m.nu
            )
        if self.robot.closures:  # interpolated or perturbed: close the loops on the motors
            q = self.robot.project(self.robot.qpos_to_q(d.qpos), hold="motors")
            v = self.robot.project_velocity(q, self.robot.qvel_to_v(d.qpos, d.qvel))
            d.qpos[:] = self.robot.q_to_qpos(q)
            d.qvel[:] = self.robot.v_to_qvel(q, v)
        self._action = np.zeros(m.nu)
        d.ctrl[:] = self._targets(ref, self._action)
        mujoco.mj_forward(m, d)
        self._time, self._elapsed = t0, 0
        groups = self._observations(ref)
        return groups[self.cfg.observation], self._info(ref, {}, groups)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply ``action`` for one policy step (``frame_skip`` physics steps)."""
        action = np.asarray(action, dtype=float)
        if action.shape != self.action_space.shape:
            raise ValueError(
                f"action must have shape {self.action_space.shape}, not {action.shape}"
            )
        if not np.all(np.isfinite(action)):
            bad = "NaN" if np.any(np.isnan(action)) else "infinite"
            raise ValueError(
                f"action contains {bad} values at indices {np.flatnonzero(~np.isfinite(action))}"
            )
        action = np.clip(action, -1.0, 1.0)
        m, d = self.model, self.data
        ref_mid = self.reference.state(self._time + 0.5 * self.dt, self._quat_adr)
        bad_before = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
        if self._latency:
            mujoco.mj_step(m, d, nstep=self._latency)
        d.ctrl[:] = self._targets(ref_mid, action)
        mujoco.mj_step(m, d, nstep=self.frame_skip - self._latency)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        unstable = bool(
            d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > bad_before
            or not np.all(np.isfinite(d.qpos))
        )
        self._time += self.dt
        self._elapsed += 1
        ref = self.reference.state(self._time, self._quat_adr)
        terms = rewards.evaluate(self._rewards, self._reward_context(ref, action))
        self._action = action
        reward = float(sum(terms.values()))
        termination = self._termination(ref, unstable)
        terminated = bool(termination)
        truncated = bool(
            self._elapsed * self.dt >= self.cfg.termination.max_episode_s - 1e-9
            or self._time >= self.reference.duration - 1e-9
        )
        groups = self._observations(ref)
        info = self._info(ref, terms, groups)
        info["unstable"] = unstable
        info["termination"] = termination
        if self.render_mode == "human":
            self.render()
        return groups[self.cfg.observation], reward, terminated, truncated, info

    # ----- internals -----------------------------------------------------------------------
    def _termination(self, ref: ReferenceState, unstable: bool) -> str:
        """Why the episode ends now (``""`` if it goes on): ``"unstable"``, ``"base_height"``,
        ``"tilt"`` or ``"off_path"``, checked in that order."""
        term, d = self.cfg.termination, self.data
        if unstable:
            return "unstable"
        if d.qpos[2] < term.min_base_height:
            return "base_height"
        if np.arccos(np.clip(self.base_rotation()[2, 2], -1.0, 1.0)) > term.max_tilt:
            return "tilt"
        if np.linalg.norm(d.qpos[:2] - ref.qpos[:2]) > term.max_base_position_error:
            return "off_path"
        return ""

    def _targets(self, ref: ReferenceState, action: np.ndarray) -> np.ndarray:
        """Position-actuator controls: reference + residual, with the velocity target and the
        feed-forward torque folded in as an offset of kp."""
        target = ref.qpos[self._act_q] + self.cfg.action_scale * action
        offset = np.zeros(self.model.nu)
        if self.cfg.velocity_targets:
            offset += self._kv * ref.qvel[self._act_v]
        if self.cfg.feedforward:
            offset += np.clip(ref.tau, -self.torque_limits, self.torque_limits)
        return target + offset / self._kp

    def _feet(self) -> np.ndarray:
        return self.data.site_xpos[self._feet_sites]

    def _reward_context(self, ref: ReferenceState, action: np.ndarray) -> rewards.RewardContext:
        """What the reward terms read: the simulated and reference states, actuator forces and
        the actions of this and the previous step."""
        d = self.data
        sim = rewards.TrackedState(
            serial_q=d.qpos[self._ser_q],
            serial_v=d.qvel[self._ser_v],
            feet=self._feet(),
            com=d.subtree_com[self._base],
            base_pos=d.qpos[:3],
            base_quat=d.qpos[3:7],
            base_vel=d.qvel[:3],
        )
        target = rewards.TrackedState(
            serial_q=ref.qpos[self._ser_q],
            serial_v=ref.qvel[self._ser_v],
            feet=ref.feet,
            com=ref.com,
            base_pos=ref.qpos[:3],
            base_quat=ref.qpos[3:7],
            base_vel=ref.qvel[:3],
        )
        return rewards.RewardContext(
            sim=sim,
            ref=target,
            actuator_force=d.actuator_force,
            torque_limits=self.torque_limits,
            action=action,
            previous_action=self._action,
        )

    def _observations(self, ref: ReferenceState) -> dict[str, np.ndarray]:
        """Every observation group at the current state, the noise drawn once per term."""
        values = {t.name: t.function(self, ref) for t in self._terms}
        if self._noise.any():
            noise = self.np_random.uniform(-self._noise, self._noise)
            start = 0
            for name, n in self._noisy:
                values[name] = values[name] + noise[start : start + n]
                start += n
        return {
            group: np.concatenate([values[t.name] for t in terms]).astype(np.float32)
            for group, terms in observations.GROUPS.items()
        }

    def tracking_errors(self) -> dict[str, Any]:
        """Errors against the reference at the current time: ``joints`` (serial joints, rad),
        ``feet`` (sole distances per foot, m), ``base`` and ``com`` (position distances, m)."""
        ref = self.reference.state(self._time, self._quat_adr)
        d = self.data
        return {
            "joints": d.qpos[self._ser_q] - ref.qpos[self._ser_q],
            "feet": np.linalg.norm(self._feet() - ref.feet, axis=1),
            "base": float(np.linalg.norm(d.qpos[:3] - ref.qpos[:3])),
            "com": float(np.linalg.norm(d.subtree_com[self._base] - ref.com)),
        }

    def feet_forces(self) -> np.ndarray:
        """Contact force of the floor on each foot, world frame (feet x 3, N), leg by leg."""
        m, d = self.model, self.data
        out = np.zeros((len(self._foot_body), 3))
        wrench = np.zeros(6)
        for i in range(d.ncon):
            con = d.contact[i]
            bodies = (m.geom_bodyid[con.geom1], m.geom_bodyid[con.geom2])
            for k, foot in enumerate(self._foot_body):
                if foot in bodies:
                    mujoco.mj_contactForce(m, d, i, wrench)
                    f = con.frame.reshape(3, 3).T @ wrench[:3]
                    out[k] += f if bodies[1] == foot else -f
        return out

    def _info(
        self, ref: ReferenceState, terms: dict[str, float], groups: dict[str, np.ndarray]
    ) -> dict[str, Any]:
        pos, rot = closure_violation(self.model, self.data)
        return {
            "reward_terms": terms,
            "observations": {"critic": groups["critic"]},
            "time": self._time,
            "phase": ref.phase,
            "closure_pos": pos,
            "closure_rot": rot,
            "base_height": float(self.data.qpos[2]),
        }

    # ----- rendering -----------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        """An RGB frame (``rgb_array``) from a camera following the base, or a viewer update."""
        if self.render_mode == "rgb_array":
            if self._renderer is None:
                try:
                    self._renderer = mujoco.Renderer(self.model, self.height, self.width)
                except mujoco.FatalError as exc:
                    raise RuntimeError(
                        f"cannot render offscreen ({exc}); without a display set MUJOCO_GL=egl "
                        "or MUJOCO_GL=osmesa before MuJoCo is imported"
                    ) from exc
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
            cam.trackbodyid = self._base
            cam.distance, cam.azimuth, cam.elevation = 2.0, 120.0, -15.0
            self._renderer.update_scene(self.data, camera=cam)
            return self._renderer.render()
        if self.render_mode == "human":
            if self._viewer is None:
                from mujoco import viewer

                self._viewer = viewer.launch_passive(self.model, self.data)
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
