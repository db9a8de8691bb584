"""The walking environment: a parallel biped in MuJoCo imitating an OCP gait."""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from parawalk.envs import rewards
from parawalk.envs.config import EnvConfig
from parawalk.envs.randomization import ModelRandomizer, observation_noise
from parawalk.envs.reference import ReferenceMotion, ReferenceState, load_reference
from parawalk.robots import Robot, load

#: sizes of the observation groups (12 actuated joints)
POLICY_OBS = 50
PRIVILEGED_OBS = 31


def build_model(robot: Robot, cfg: EnvConfig) -> mujoco.MjModel:
    """The robot's MJCF plus a floor and a light, with the simulation settings of ``cfg``.

    The loop-closure welds get the stiffness of ``cfg.sim`` (their weld points come from the robot
    file, the same closures as Pinocchio's). Actuator control ranges are lifted (the joint ranges
    still apply) so that a feed-forward torque can be sent as a target offset; the force range
    stays the motors' torque limits.
    """
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    spec.option.timestep = cfg.sim.timestep
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        material="grid" if any(m.name == "grid" for m in spec.materials) else "",
        contype=1,
        conaffinity=1,
        condim=3,
        friction=[cfg.sim.floor_friction, 0.005, 0.0001],
    )
    spec.worldbody.add_light(
        pos=[0, 0, 3],
        dir=[0, 0, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.7, 0.7, 0.7],
    )
    for act in spec.actuators:
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    for eq in spec.equalities:
        if eq.type != mujoco.mjtEq.mjEQ_WELD:
            continue
        eq.solref = list(cfg.sim.closure_solref)
        eq.solimp = [*cfg.sim.closure_solimp, 0.5, 2.0]
    return spec.compile()


def _quat_to_mat(quat: np.ndarray) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of unit quaternions (n, 4), MuJoCo order (w, x, y, z)."""
    w, x, y, z = quat.T
    return np.stack(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    ).transpose(2, 0, 1)


def closure_violation(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
    """Largest position (m) and rotation (rad) error of the weld closures at the current
    kinematics (``data.xpos``, ``data.xmat``)."""
    welds = np.flatnonzero(model.eq_type == mujoco.mjtEq.mjEQ_WELD)
    if welds.size == 0:
        return 0.0, 0.0
    b1, b2 = model.eq_obj1id[welds], model.eq_obj2id[welds]
    R1, R2 = data.xmat[b1].reshape(-1, 3, 3), data.xmat[b2].reshape(-1, 3, 3)
    eq = model.eq_data[welds]
    p1 = data.xpos[b1] + np.einsum("nij,nj->ni", R1, eq[:, 3:6])
    p2 = data.xpos[b2] + np.einsum("nij,nj->ni", R2, eq[:, 0:3])
    err = np.einsum("nji,njk->nik", R1 @ _quat_to_mat(eq[:, 6:10]), R2)
    cos = (np.trace(err, axis1=1, axis2=2) - 1.0) / 2.0
    return (
        float(np.max(np.linalg.norm(p1 - p2, axis=1))),
        float(np.max(np.arccos(np.clip(cos, -1.0, 1.0)))),
    )


class WalkEnv(gym.Env):
    """BattoBot parallel biped imitating an optimal-control gait (``parawalk/Walk-v0``).

    The robot is simulated in MuJoCo with its six leg-linkage loops closed by ``weld`` equality
    constraints (the complete model) or with the loops frozen (the simplified, serial model).
    Its 12 actuators are MuJoCo ``position`` actuators (PD inside the simulator, force range =
    torque limits): on the 12 motors for ``actuation="complete"``, on the 12 serial joints (hip
    yaw/roll/pitch, knee, ankle pitch/roll) for ``"simplified"``. Physics runs at 1 kHz, the
    policy at 50 Hz (``frame_skip`` 20, ``dt`` = 0.02 s): at 500 Hz random actions open the
    loops by up to 4 mm, at 1 kHz by less than 0.75 mm (see ``docs/env.md``).

    **Reference.** An OCP gait of the same model (:mod:`parawalk.envs.reference`): by default the
    shipped ``battobot_<actuation>_walk.npz``, else a standing reference at the nominal pose with
    gravity-compensation torques. Episodes start at a random time of the reference (reference
    state initialisation) on its state, which is closed for the complete model.

    **Action space.** ``Box(-1, 1, (12,), float32)``, actuator order (left leg then right leg:
    hip yaw, hip roll, hip pitch, then knee motor, ankle motor a, ankle motor b for ``complete`` or
    knee, ankle pitch, ankle roll for ``simplified``). Each step sets the PD targets to::

        q_target = q_ref(t + dt/2) + action_scale * clip(action, -1, 1)
        v_target = v_ref(t + dt/2)                        (velocity_targets=True, else 0)
        torque   = clip(kp (q_target - q) + kv (v_target - v) + tau_ref, ±limit)

    with ``tau_ref`` the reference feed-forward torque (``feedforward=True``), sent as a target
    offset so the torque limit holds on the total. A NaN or infinite action raises ``ValueError``.

    **Observation space.** ``Box(-inf, inf, (50,), float32)`` (81 with ``privileged=True``):

    =======  ==================================================================
    index    quantity
    =======  ==================================================================
    0-2      gravity direction in the base frame (unit vector)
    3-5      base angular velocity, base frame (rad/s)
    6-17     actuated joint positions minus the nominal pose (rad)
    18-29    actuated joint velocities (rad/s)
    30-41    previous action
    42-43    gait phase: sin(2 pi phase), cos(2 pi phase)
    44       commanded forward speed (m/s), from the reference
    45-47    base linear velocity, base frame (m/s)
    48-49    base horizontal position minus the reference's, in the reference's heading
             frame (m): where the robot is along (48) and across (49) the reference path
    ---      privileged group (critic), with ``privileged=True``:
    50       base height (m)
    51-62    serial joint positions minus the nominal pose (rad)
    63-74    serial joint velocities (rad/s)
    75-80    contact force on the left then right foot, world frame (N)
    =======  ==================================================================

    The base velocity and the offset from the reference path are what a tracking policy needs
    to hold the reference's pace (on hardware they come from a state estimator and odometry,
    as in motion-tracking controllers); without them the policy cannot tell that it walks
    ahead of the reference. :meth:`privileged_observation` always returns indices 50-80, for
    asymmetric actor-critic.

    **Rewards** (:mod:`parawalk.envs.rewards`, weights and widths in
    :class:`~parawalk.envs.config.RewardConfig`), each in ``info["reward_terms"]``, the reward
    being their sum: imitation ``w exp(-err/sigma²)`` of the serial joint positions
    (``joint_pos``) and velocities (``joint_vel``), sole positions relative to the base
    (``feet_pos``), centre of mass (``com``), base orientation (``base_orientation``), base height
    (``base_height``), base horizontal position (``base_position``) and velocity
    (``base_velocity``); minus
    ``torque`` (mean squared torque over limit) and ``action_rate`` (mean squared action change).

    **Episode end.** Terminated when the base falls below ``min_base_height`` (0.35 m), tilts more
    than ``max_tilt`` (0.8 rad), strays more than ``max_base_position_error`` (0.5 m) from the
    reference base horizontally (the robot stopped following the motion: standing still is not
    walking), or the physics diverges (``info["unstable"]``). Truncated after
    ``max_episode_s`` (10 s) or at the end of the reference. A walking reference shorter than
    ``max_episode_s`` is lengthened by repeating its steadiest gait cycle
    (``extend_reference``, see :func:`parawalk.gaits.extend.extend_gait`).

    **Info.** ``reward_terms``, ``critic_obs`` (the 81-dim observation with the privileged
    group), ``time`` (reference time, s), ``phase``, ``closure_pos`` and ``closure_rot`` (largest
    weld violation, m and rad), ``base_height``; after a step, ``unstable`` and ``termination``
    (why the episode was terminated: ``"unstable"``, ``"base_height"``, ``"tilt"``,
    ``"off_path"``, or ``""``).

    Args:
        actuation: ``"complete"`` or ``"simplified"`` (overrides ``config.actuation``).
        gait: the reference: ``None`` (default file of the variant, else standing), ``"standing"``,
            a gait ``.npz`` path, a ``ReferenceGait`` or a :class:`ReferenceMotion`.
        config: :class:`~parawalk.envs.config.EnvConfig` (rewards, sim, termination,
            randomisation).
        privileged: append the privileged group to the observation (overrides the config).
        randomize: enable domain randomisation (overrides ``config.randomization.enabled``).
        render_mode: ``None``, ``"rgb_array"`` (offscreen; set ``MUJOCO_GL=egl`` or ``osmesa`` on
            a machine without a display) or ``"human"`` (MuJoCo's viewer).
        width, height: image size of ``rgb_array``.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}

    def __init__(
        self,
        actuation: str | None = None,
        gait: Any = None,
        config: EnvConfig | None = None,
        privileged: bool | None = None,
        randomize: bool | None = None,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
    ) -> None:
        cfg = dataclasses.replace(config) if config is not None else EnvConfig()
        if actuation is not None:
            cfg.actuation = actuation
        if privileged is not None:
            cfg.privileged = privileged
        if randomize is not None:
            cfg.randomization = dataclasses.replace(cfg.randomization, enabled=randomize)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        if not 0 <= cfg.randomization.max_latency_steps < cfg.sim.frame_skip:
            raise ValueError(
                f"max_latency_steps must be in [0, frame_skip={cfg.sim.frame_skip}), not "
                f"{cfg.randomization.max_latency_steps}"
            )
        self.cfg = cfg
        self.render_mode = render_mode
        self.width, self.height = width, height
        self.robot = load("battobot", variant=cfg.actuation)
        self.model = build_model(self.robot, cfg)
        self.data = mujoco.MjData(self.model)
        horizon = cfg.termination.max_episode_s
        self.reference: ReferenceMotion = load_reference(
            gait,
            self.robot,
            duration=horizon if np.isfinite(horizon) else 10.0,
            extend=cfg.extend_reference,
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
        self._pelvis = m.body("pelvis").id
        self._feet_sites = [m.site(s).id for s in self.robot.feet_frames]
        self._foot_body = [m.site_bodyid[s] for s in self._feet_sites]
        self._floor = m.geom("floor").id
        self._randomizer = ModelRandomizer(m, cfg.randomization)
        self._noise = observation_noise(cfg.randomization, m.nu)

        n_obs = POLICY_OBS + (PRIVILEGED_OBS if cfg.privileged else 0)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (m.nu,), np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)

        self._time = 0.0
        self._elapsed = 0
        self._latency = 0
        self._action = np.zeros(m.nu)
        self._renderer: mujoco.Renderer | None = None
        self._viewer: Any = None

    # ----- episode -------------------------------------------------------------------------
    @property
    def actuated_qpos_index(self) -> np.ndarray:
        """``qpos`` addresses of the actuated joints, in actuator order."""
        return self._act_q

    @property
    def serial_qpos_index(self) -> np.ndarray:
        """``qpos`` addresses of the 12 serial joints (both models have them)."""
        return self._ser_q

    def reference_state(self, offset: float = 0.0) -> ReferenceState:
        """The reference ``offset`` seconds after the current time (MuJoCo conventions)."""
        return self.reference.state(self._time + offset, self._quat_adr)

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
        obs = self._observation(ref)
        return obs, self._info(ref, {}, obs)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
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
        terms = self._reward_terms(ref, action)
        self._action = action
        reward = float(sum(terms.values()))
        termination = self._termination(ref, unstable)
        terminated = bool(termination)
        truncated = bool(
            self._elapsed * self.dt >= self.cfg.termination.max_episode_s - 1e-9
            or self._time >= self.reference.duration - 1e-9
        )
        obs = self._observation(ref)
        info = self._info(ref, terms, obs)
        info["unstable"] = unstable
        info["termination"] = termination
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    # ----- internals -----------------------------------------------------------------------
    def _termination(self, ref: ReferenceState, unstable: bool) -> str:
        """Why the episode ends now (``""`` if it goes on): ``"unstable"``, ``"base_height"``,
        ``"tilt"`` or ``"off_path"``, checked in that order."""
        term, d = self.cfg.termination, self.data
        if unstable:
            return "unstable"
        if d.qpos[2] < term.min_base_height:
            return "base_height"
        if np.arccos(np.clip(self._rotation()[2, 2], -1.0, 1.0)) > term.max_tilt:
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

    def _rotation(self) -> np.ndarray:
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, self.data.qpos[3:7])
        return R.reshape(3, 3)

    def _feet(self) -> np.ndarray:
        return self.data.site_xpos[self._feet_sites]

    def _reward_terms(self, ref: ReferenceState, action: np.ndarray) -> dict[str, float]:
        c, d = self.cfg.reward, self.data
        return {
            "joint_pos": rewards.joint_pos(d.qpos[self._ser_q], ref.qpos[self._ser_q], c),
            "joint_vel": rewards.joint_vel(d.qvel[self._ser_v], ref.qvel[self._ser_v], c),
            "feet_pos": rewards.feet_pos(self._feet() - d.qpos[:3], ref.feet - ref.qpos[:3], c),
            "com": rewards.com(d.subtree_com[self._pelvis], ref.com, c),
            "base_orientation": rewards.base_orientation(d.qpos[3:7], ref.qpos[3:7], c),
            "base_height": rewards.base_height(float(d.qpos[2]), float(ref.qpos[2]), c),
            "base_position": rewards.base_position(d.qpos[:2], ref.qpos[:2], c),
            "base_velocity": rewards.base_velocity(d.qvel[:2], ref.qvel[:2], c),
            "torque": rewards.torque(d.actuator_force, self.torque_limits, c),
            "action_rate": rewards.action_rate(action, self._action, c),
        }

    def _observation(self, ref: ReferenceState) -> np.ndarray:
        d = self.data
        R = self._rotation()
        proprio = np.concatenate(
            [
                -R[2],  # R^T @ (0, 0, -1)
                d.qvel[3:6],
                d.qpos[self._act_q] - self._qpos0[self._act_q],
                d.qvel[self._act_v],
            ]
        )
        if self._noise.any():
            proprio += self.np_random.uniform(-self._noise, self._noise)
        phase = 2.0 * np.pi * ref.phase
        obs = [
            proprio,
            self._action,
            [np.sin(phase), np.cos(phase), self.reference.speed],
            R.T @ d.qvel[0:3],
            self._path_offset(ref),
        ]
        if self.cfg.privileged:
            obs.append(self.privileged_observation())
        return np.concatenate(obs).astype(np.float32)

    def _path_offset(self, ref: ReferenceState) -> np.ndarray:
        """Base horizontal position minus the reference's, in the reference's heading frame."""
        w, x, y, z = ref.qpos[3:7]
        yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        dx, dy = self.data.qpos[:2] - ref.qpos[:2]
        c, s = np.cos(yaw), np.sin(yaw)
        return np.array([c * dx + s * dy, -s * dx + c * dy])

    def privileged_observation(self) -> np.ndarray:
        """Base height, serial joint state (relative to the nominal pose) and feet contact
        forces (world frame): observation indices 50-80."""
        d = self.data
        return np.concatenate(
            [
                [d.qpos[2]],
                d.qpos[self._ser_q] - self._qpos0[self._ser_q],
                d.qvel[self._ser_v],
                self.feet_forces().ravel(),
            ]
        ).astype(np.float32)

    def tracking_errors(self) -> dict[str, Any]:
        """Errors against the reference at the current time: ``joints`` (serial joints, 12, rad),
        ``feet`` (sole distances, 2, m), ``base`` and ``com`` (position distances, m)."""
        ref = self.reference.state(self._time, self._quat_adr)
        d = self.data
        return {
            "joints": d.qpos[self._ser_q] - ref.qpos[self._ser_q],
            "feet": np.linalg.norm(self._feet() - ref.feet, axis=1),
            "base": float(np.linalg.norm(d.qpos[:3] - ref.qpos[:3])),
            "com": float(np.linalg.norm(d.subtree_com[self._pelvis] - ref.com)),
        }

    def feet_forces(self) -> np.ndarray:
        """Contact force of the floor on each foot, world frame (2 x 3, N)."""
        m, d = self.model, self.data
        out = np.zeros((2, 3))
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
        self, ref: ReferenceState, terms: dict[str, float], obs: np.ndarray
    ) -> dict[str, Any]:
        pos, rot = closure_violation(self.model, self.data)
        critic = (
            obs if self.cfg.privileged else np.concatenate([obs, self.privileged_observation()])
        )
        return {
            "reward_terms": terms,
            "critic_obs": critic,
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
            cam.trackbodyid = self._pelvis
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
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
