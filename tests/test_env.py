"""The walking environment: API checks, rewards, determinism, closures, reference tracking."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import gymnasium as gym
import imageio.v3 as imageio
import mujoco
import numpy as np
import pinocchio as pin
import pytest

from parawalk.envs import ENV_ID, TASKS, env_id, observations, rewards
from parawalk.envs.config import RandomizationCfg, SimCfg, TaskCfg, TerminationCfg
from parawalk.envs.reference import standing
from parawalk.envs.rewards import RewardsCfg, RewardTermCfg
from parawalk.envs.walk_env import WalkEnv
from parawalk.gaits.feasibility import InfeasibleGaitError, gait_feasibility
from parawalk.gaits.reference_gait import ReferenceGait, default_gait_path
from parawalk.robots import DEFAULT_ROBOT, ROBOTS, VARIANTS, robot_cfg
from parawalk.utils.config import from_dict, to_dict

ACTUATIONS = VARIANTS
DOCS = Path(__file__).resolve().parents[1] / "docs"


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


def weld_openings(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
    """Largest position (m) and rotation (rad) error of the welds, from the bodies' poses and the
    welds' data (the independent check of the scene's closure sensors)."""
    welds = np.flatnonzero(model.eq_type == mujoco.mjtEq.mjEQ_WELD)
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


def _zero(env: WalkEnv) -> np.ndarray:
    return np.zeros(env.action_space.shape)


def _random_rollout(env: WalkEnv, seed: int, steps: int) -> tuple[list, list]:
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            obs, _ = env.reset()
            observations.append(obs)
    return observations, rewards


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_make_spaces_and_timing(actuation: str) -> None:
    env = gym.make(ENV_ID, actuation=actuation)
    inner = env.unwrapped
    nu = len(inner.robot.cfg.actuated_names(actuation))
    assert env.action_space.shape == (nu,) and inner.model.nu == nu
    assert env.observation_space.shape == (sum(inner.observation_structure.values()),)
    assert inner.dt == pytest.approx(inner.model.opt.timestep * inner.frame_skip)
    assert inner.dt == pytest.approx(0.02)
    assert np.allclose(inner.model.actuator_forcerange[:, 1], inner.robot.torque_limits)
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    critic = info["observations"]["critic"]
    assert critic.shape == (inner.observation_index("feet_contact_forces", "critic").stop,)
    assert np.array_equal(critic[: obs.size], obs)  # the critic group starts with the policy's
    env.close()


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_observation_terms_have_their_declared_sizes(actuation: str) -> None:
    env = WalkEnv(actuation=actuation)
    env.reset(seed=0)
    sizes = observations.counts(env.robot.cfg, actuation)
    assert sizes["actuator"] == env.model.nu
    assert sizes["foot"] == len(env.robot.feet_frames)
    state, ref = env.task.world_state(), env.task.reference_states()
    for term in observations.GROUPS["critic"]:
        value = term.function(state, ref)
        assert value.shape == (1, term.size(sizes)), term.name
        index = env.observation_index(term.name, "critic")
        assert index.stop - index.start == term.size(sizes)
    with pytest.raises(KeyError, match="base_height"):
        env.observation_index("base_height")  # a critic term, not in the policy group


def test_every_observation_group_is_a_prefix_of_the_critic_group() -> None:
    """The environment computes the critic group once and slices the others from it."""
    critic = observations.GROUPS["critic"]
    for terms in observations.GROUPS.values():
        assert critic[: len(terms)] == terms
    env = WalkEnv(actuation="simplified", privileged=False)
    obs, info = env.reset(seed=0)
    assert np.array_equal(obs, info["observations"]["critic"][: obs.size])


def test_observation_table_is_the_documented_one() -> None:
    table = observations.observation_table(
        observations.counts(robot_cfg(DEFAULT_ROBOT), "complete")
    )
    assert table.splitlines()[2] in WalkEnv.__doc__
    assert table in (DOCS / "env.md").read_text()


def test_registered_ids_and_horizon() -> None:
    ids = {env_id(task) for task in TASKS} | {env_id(t, r) for t in TASKS for r in ROBOTS}
    assert ENV_ID in ids and len(ids) == len(TASKS) * (len(ROBOTS) + 1)
    for id_ in ids:
        try:
            env = gym.make(id_, gait="standing")
        except FileNotFoundError as error:
            # a task whose shipped references a robot lacks (Wallaby's speed library) says so
            assert "Wallaby" in id_ and "wallaby complete model has no shipped" in str(error)
            continue
        assert env.spec.max_episode_steps == 500 == TaskCfg().max_episode_steps
        env.close()
    for robot in ROBOTS:
        env = gym.make(env_id("Walk", robot), gait="standing")
        assert env.unwrapped.cfg.robot == robot
        env.close()


@pytest.mark.parametrize(
    "task", [name for name, task in TASKS.items() if task.config.command.speed_range is None]
)
@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_every_task_imitates_its_shipped_motion(task: str, actuation: str) -> None:
    """Each registered task of one reference (the commanded walk's library: ``test_tasks``), on
    both models: its shipped reference (feasible, of the task's speed), reset, a few steps, and
    Gymnasium's checks."""
    from gymnasium.utils.env_checker import check_env

    env = gym.make(env_id(task), actuation=actuation)
    inner = env.unwrapped
    cfg = TASKS[task].config
    assert inner.cfg.motion == cfg.motion
    gait = ReferenceGait.load(
        default_gait_path(actuation, inner.cfg.robot, cfg.motion, cfg.stair_height)
    )
    assert gait_feasibility(gait.metadata).feasible and gait.variant == actuation
    assert inner.reference.speed == pytest.approx(gait.metadata["speed"])
    obs, _ = env.reset(seed=0)
    assert obs[inner.observation_index("command_speed")] == pytest.approx(inner.reference.speed)
    for _ in range(5):
        obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        assert np.isfinite(obs).all() and np.isfinite(reward) and not info["unstable"]
    env.close()
    check_env(WalkEnv(TASKS[task].config, actuation=actuation), skip_render_check=True)


def test_an_unknown_or_missing_motion_is_refused() -> None:
    with pytest.raises(ValueError, match="walk_fast"):
        WalkEnv(TaskCfg(motion="run"))


def test_the_env_and_the_time_limit_truncate_at_the_same_step() -> None:
    env = gym.make(ENV_ID, actuation="simplified", gait="standing")
    env.reset(seed=0, options={"time": 0.0})
    inner = env.unwrapped
    for step in range(1, 501):
        _, _, terminated, truncated, _ = env.step(_zero(inner))
        assert not terminated
        assert truncated == (step == 500)
    env.close()


def test_task_config_round_trip_builds_the_same_env() -> None:
    cfg = TaskCfg(
        actuation="simplified",
        gait="standing",
        action_scale=0.2,
        observation="critic",
        reset_noise_scale=0.02,
        rewards=dataclasses.replace(
            RewardsCfg(), com=RewardTermCfg(rewards.com, "imitation", 0.2, 0.1)
        ),
        termination=TerminationCfg(max_episode_s=2.0),
        randomization=RandomizationCfg(enabled=True, obs_noise_scale=0.5, max_latency_steps=2),
    )
    back = from_dict(TaskCfg, json.loads(json.dumps(to_dict(cfg))))
    assert back == cfg
    first, second = _random_rollout(WalkEnv(cfg), 5, 30), _random_rollout(WalkEnv(back), 5, 30)
    assert all(np.array_equal(a, b) for a, b in zip(first[0], second[0], strict=True))
    assert first[1] == second[1]


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_gymnasium_check_env(actuation: str) -> None:
    from gymnasium.utils.env_checker import check_env

    check_env(WalkEnv(actuation=actuation), skip_render_check=True)


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_sb3_check_env(actuation: str) -> None:
    from stable_baselines3.common.env_checker import check_env

    check_env(WalkEnv(actuation=actuation, privileged=True), warn=True)


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_reward_is_the_sum_of_its_terms(actuation: str) -> None:
    env = WalkEnv(actuation=actuation)
    env.reset(seed=1)
    env.action_space.seed(1)
    names = set()
    for _ in range(40):
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        names |= info["reward_terms"].keys()
        assert reward == pytest.approx(sum(info["reward_terms"].values()), abs=1e-12)
        if terminated or truncated:
            env.reset()
    assert (
        names
        == {f.name for f in dataclasses.fields(RewardsCfg)}
        == {
            "joint_pos",
            "joint_vel",
            "feet_pos",
            "com",
            "base_orientation",
            "base_height",
            "base_position",
            "base_velocity",
            "torque",
            "action_rate",
        }
    )


def test_same_seed_same_episode() -> None:
    cfg = TaskCfg(randomization=RandomizationCfg(enabled=True, obs_noise_scale=1.0))
    first = _random_rollout(WalkEnv(config=cfg), seed=7, steps=60)
    second = _random_rollout(WalkEnv(config=cfg), seed=7, steps=60)
    other = _random_rollout(WalkEnv(config=cfg), seed=8, steps=60)
    assert all(np.array_equal(a, b) for a, b in zip(first[0], second[0], strict=True))
    assert first[1] == second[1]
    assert not np.array_equal(first[0][0], other[0][0])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action_raises(bad: float) -> None:
    env = WalkEnv()
    env.reset(seed=0)
    action = _zero(env)
    action[3] = bad
    with pytest.raises(ValueError, match="NaN|infinite"):
        env.step(action)
    with pytest.raises(ValueError, match="shape"):
        env.step(action[1:])


def test_closure_violation_stays_below_a_millimetre_under_random_actions() -> None:
    env = WalkEnv(actuation="complete")
    env.reset(seed=3)
    env.action_space.seed(3)
    worst_pos = worst_rot = 0.0
    for _ in range(3000):
        obs, _, terminated, truncated, info = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs)) and not info["unstable"]
        worst_pos = max(worst_pos, info["closure_pos"])
        worst_rot = max(worst_rot, info["closure_rot"])
        if terminated or truncated:
            env.reset()
    assert worst_pos < 1e-3
    assert worst_rot < 0.02


def test_closure_sensors_measure_the_welds() -> None:
    """The scene's closure sensors give the weld openings computed from the bodies' poses."""
    env = WalkEnv(actuation="complete")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(20):
        env.step(rng.uniform(-1.0, 1.0, env.action_space.shape))
        d = env.data
        mujoco.mj_kinematics(env.model, d)
        gap, rot = (float(x[0]) for x in env.task.sensors.closure(d.sensordata[None]))
        assert (gap, rot) == pytest.approx(weld_openings(env.model, d), rel=1e-6, abs=1e-9)
        assert gap > 0.0


def test_reset_is_on_the_closure_manifold() -> None:
    env = WalkEnv(actuation="complete", config=TaskCfg(reset_noise_scale=0.05))
    for seed in range(3):
        env.reset(seed=seed)
        q = env.robot.qpos_to_q(env.data.qpos)
        assert np.max(np.abs(env.robot.closure_residual(q))) < 1e-9
        assert weld_openings(env.model, env.data)[0] < 1e-9


def test_reference_state_initialisation() -> None:
    env = WalkEnv()
    times = {env.reset(seed=s)[1]["time"] for s in range(5)}
    assert len(times) == 5
    latest = env.reference.duration - env.cfg.termination.min_remaining_s
    assert all(0.0 <= t <= latest for t in times)
    _, info = env.reset(seed=0, options={"time": 0.5})
    assert info["time"] == 0.5
    ref = env.reference.state(0.5, env.quat_adr)
    # The interpolated reference is put back on the closure manifold: close to it, and closed.
    assert np.allclose(env.data.qpos, ref.qpos, atol=2e-3)
    q = env.robot.qpos_to_q(env.data.qpos)
    assert np.max(np.abs(env.robot.closure_residual(q))) < 1e-9


def test_privileged_observation_layout() -> None:
    # Standing still, the feet carry the robot's weight (a walking reference has impacts).
    env = WalkEnv(actuation="complete", privileged=True, gait="standing")
    obs, info = env.reset(seed=0)
    assert obs.shape == env.observation_space.shape
    assert np.array_equal(obs, info["observations"]["critic"])
    index = env.observation_index
    assert obs[index("base_height")] == pytest.approx(env.data.qpos[2], abs=1e-6)
    assert np.allclose(obs[index("projected_gravity")], [0.0, 0.0, -1.0], atol=0.1)
    assert np.allclose(np.sum(obs[index("gait_phase")] ** 2), 1.0, atol=1e-6)
    # The crouched robot settles with a slow bounce: over it, the mean normal force is the weight.
    normal = []
    for _ in range(30):
        obs, *_ = env.step(_zero(env))
        normal.append(obs[index("feet_contact_forces")].reshape(-1, 3)[:, 2].sum())
    weight = env.robot.mass * 9.81
    assert np.mean(normal[5:]) == pytest.approx(weight, rel=0.03)


def test_base_velocity_and_path_offset_observed() -> None:
    # The base velocity in the base frame, and the base's offset from the reference base in the
    # reference's heading frame, which tells a policy walking ahead.
    env = WalkEnv(actuation="simplified")
    offset, velocity = env.observation_index("path_offset"), env.observation_index("base_lin_vel")
    obs, _ = env.reset(seed=0, options={"time": 1.0})
    assert np.allclose(obs[offset], 0.0, atol=2e-3)
    for _ in range(25):
        obs, *_ = env.step(np.full(env.action_space.shape, 0.3))
    d = env.data
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, d.qpos[3:7])
    assert np.allclose(obs[velocity], R.reshape(3, 3).T @ d.qvel[:3], atol=1e-5)
    ref = env.reference_state()
    ref_rot = pin.Quaternion(*ref.qpos[3:7]).matrix()  # Eigen order: w, x, y, z
    heading = np.arctan2(ref_rot[1, 0], ref_rot[0, 0])
    c, s = np.cos(heading), np.sin(heading)
    world = np.array([[c, -s], [s, c]]) @ obs[offset]
    assert np.linalg.norm(world) > 0.01  # the robot left the path, by a known amount
    assert np.allclose(world, d.qpos[:2] - ref.qpos[:2], atol=1e-5)


def test_domain_randomisation_changes_the_model() -> None:
    cfg = TaskCfg(randomization=RandomizationCfg(enabled=True, max_latency_steps=4))
    env = WalkEnv(config=cfg)
    nominal = WalkEnv()
    env.reset(seed=0)
    mass, gain = env.model.body_mass.copy(), env.model.actuator_gainprm[:, 0].copy()
    assert not np.allclose(mass, nominal.model.body_mass)
    assert not np.allclose(gain, nominal.model.actuator_gainprm[:, 0])
    env.reset(seed=1)
    assert not np.allclose(env.model.body_mass, mass)
    lo, hi = cfg.randomization.friction_range
    assert lo <= env.model.geom_friction[env.model.geom("floor").id, 0] <= hi
    assert nominal.model.geom_friction[nominal.model.geom("floor").id, 0] == 1.0
    assert 0 <= env.latency_steps <= 4
    obs, *_ = env.step(_zero(env))
    assert np.all(np.isfinite(obs))


def test_unknown_observation_group_or_robot_is_refused() -> None:
    with pytest.raises(ValueError, match="policy, critic"):
        WalkEnv(TaskCfg(observation="actor"))
    with pytest.raises(ValueError, match="available robots"):
        WalkEnv(robot="no_such_robot")


def test_a_task_refuses_itself_before_any_env_is_built() -> None:
    with pytest.raises(ValueError, match="max_latency_steps"):
        TaskCfg(randomization=RandomizationCfg(enabled=True, max_latency_steps=20))
    with pytest.raises(ValueError, match="unknown observation group 'actor'"):
        TaskCfg(observation="actor")
    with pytest.raises(ValueError, match="unknown robot 'cassie'"):
        TaskCfg(robot="cassie")
    with pytest.raises(ValueError, match="has no simplified model"):
        TaskCfg(robot="wallaby", actuation="simplified")


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: SimCfg(timestep=0.0), "sim.timestep must be positive"),
        (lambda: SimCfg(timestep=-1.0), "sim.timestep must be positive"),
        (lambda: SimCfg(timestep=float("nan")), "sim.timestep must be positive"),
        (lambda: SimCfg(frame_skip=0), "sim.frame_skip must be positive"),
        (lambda: SimCfg(closure_solref=(float("inf"), 1.0)), "sim.closure_solref must be finite"),
        (lambda: TaskCfg(action_scale=float("nan")), "task.action_scale must be finite"),
        (lambda: TaskCfg(action_scale=-1.0), "task.action_scale must be finite and >= 0"),
        (lambda: TaskCfg(reset_noise_scale=-1.0), "task.reset_noise_scale"),
        (lambda: TerminationCfg(max_episode_s=-1.0), "termination.max_episode_s"),
        (
            lambda: TerminationCfg(reset_at_start_prob=5.0),
            r"reset_at_start_prob must be in \[0, 1\]",
        ),
        (lambda: TerminationCfg(min_base_height=float("nan")), "termination.min_base_height"),
        (lambda: RandomizationCfg(friction_range=(1.0, 0.2)), "randomization.friction_range"),
        (lambda: RandomizationCfg(mass_scale_range=(0.0, 1.0)), "mass_scale_range"),
        (lambda: RandomizationCfg(obs_noise_scale=-0.5), "randomization.obs_noise_scale"),
    ],
)
def test_a_nonsensical_setting_is_refused_naming_its_field(make, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make()


def test_no_horizon_is_a_setting() -> None:
    """An infinite horizon (the replay's) is not refused: the reference's end truncates."""
    cfg = TaskCfg(actuation="simplified", termination=TerminationCfg(max_episode_s=float("inf")))
    env = WalkEnv(gait=standing(WalkEnv(actuation="simplified").robot, duration=0.5), config=cfg)
    env.reset(seed=0, options={"time": 0.0})
    steps = int(np.ceil(env.reference.duration / env.dt - 1e-9))  # the first step at its end
    truncated = [env.step(_zero(env))[3] for _ in range(steps)]
    assert truncated == [False] * (steps - 1) + [True] and steps > 20


def test_standing_reference_is_held() -> None:
    env = WalkEnv(actuation="complete", gait=standing(WalkEnv().robot, duration=2.0))
    env.reset(seed=0, options={"time": 0.0})
    for _ in range(100):
        _, _, terminated, _, info = env.step(_zero(env))
        assert not terminated
    assert abs(info["base_height"] - env.reference.qpos[0, 2]) < 0.01


def _standing_gait(robot, nodes: int = 20):
    from parawalk.gaits.reference_gait import ReferenceGait

    ref = standing(robot, duration=nodes * 0.015)
    feet = np.concatenate([ref.feet, np.tile([0.0, 0.0, 0.0, 1.0], (nodes + 1, 2, 1))], axis=2)
    serial = robot.q0[robot.q_index(robot.serial_joints)]
    return ReferenceGait(
        t=ref.t,
        q=np.tile(robot.q0, (nodes + 1, 1)),
        v=np.zeros((nodes + 1, robot.model.nv)),
        tau=ref.tau,
        forces=np.zeros((nodes, 2, 6)),
        contacts=ref.contacts,
        feet=feet,
        com=ref.com,
        serial_q=np.tile(serial, (nodes + 1, 1)),
        serial_v=np.zeros((nodes + 1, len(robot.serial_joints))),
        metadata={"robot": robot.name, "variant": robot.variant, "speed": 0.0, "dt": 0.015},
    )


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_gait_file_round_trip(actuation: str, tmp_path) -> None:
    robot = WalkEnv(actuation=actuation, gait="standing").robot
    path = _standing_gait(robot).save(tmp_path / f"{actuation}.npz")
    env = WalkEnv(actuation=actuation, gait=path)
    assert env.reference.duration == pytest.approx(20 * 0.015)
    assert np.allclose(env.reference.qpos[0], robot.q_to_qpos(robot.q0))
    obs, _ = env.reset(seed=0)
    obs, reward, *_ = env.step(_zero(env))
    assert np.all(np.isfinite(obs)) and reward > 0.5


def test_gait_of_another_variant_is_refused() -> None:
    path = default_gait_path("simplified")
    if not path.is_file():
        pytest.skip("no shipped simplified gait")
    with pytest.raises(ValueError, match="simplified"):
        WalkEnv(actuation="complete", gait=path)


def test_gait_of_another_robot_is_refused() -> None:
    from parawalk.gaits import ReferenceGait

    gait = ReferenceGait.load(default_gait_path("simplified"))
    other = dataclasses.replace(gait, metadata={**gait.metadata, "robot": "kangaroo"})
    with pytest.raises(ValueError, match="'kangaroo' robot"):
        WalkEnv(actuation="simplified", gait=other)


@pytest.mark.parametrize("actuation", ACTUATIONS)
def test_zero_residual_tracks_the_reference_for_a_gait_cycle(actuation: str) -> None:
    path = default_gait_path(actuation)
    if not path.is_file():
        pytest.skip(f"no shipped {actuation} gait yet")
    from parawalk.envs.replay import replay_gait

    report = replay_gait(path, actuation)
    cycle = 2 * (26 + 1) * 0.015
    first_liftoff = 13 * 0.015
    assert report.time_up >= first_liftoff + cycle
    assert report.joint_rms < 0.1  # rad: tracking, not merely standing up
    if actuation == "complete":
        assert report.closure_pos_max < 1e-3


def test_episode_is_truncated_by_time() -> None:
    cfg = TaskCfg(termination=dataclasses.replace(TerminationCfg(), max_episode_s=0.1))
    env = WalkEnv(gait="standing", config=cfg)
    env.reset(seed=0)
    results = [env.step(_zero(env))[3] for _ in range(5)]
    assert results == [False] * 4 + [True]


def test_rgb_array_rendering() -> None:
    env = WalkEnv(render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    try:
        frame = env.render()
    except RuntimeError as exc:
        pytest.skip(f"no offscreen OpenGL here: {exc}")
    finally:
        env.close()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame.std() > 0


def test_replay_command(capsys: pytest.CaptureFixture[str]) -> None:
    from parawalk.cli import main

    path = default_gait_path("simplified")
    if not path.is_file():
        pytest.skip("no shipped simplified gait")
    assert main(["replay", str(path)]) == 0
    out = capsys.readouterr().out
    assert "closures: max violation" in out and "peak |tau|" in out
    # the reference alone falls, and the report says why that is expected
    assert "fell at" in out and "expected: without a policy" in out


def test_play_command_writes_an_mp4(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    import os

    from parawalk.cli import main

    if not os.environ.get("MUJOCO_GL"):
        pytest.skip("set MUJOCO_GL=egl or osmesa for offscreen rendering")
    robot = WalkEnv(actuation="complete", gait="standing").robot
    gait = _standing_gait(robot).save(tmp_path / "stand.npz")
    out = tmp_path / "stand.mp4"
    args = ["play", "--gait", str(gait), "-o", str(out), "--width", "64", "--height", "48"]
    assert main([*args, "--frames", str(tmp_path / "stand.png")]) == 0
    assert out.stat().st_size > 0
    text = capsys.readouterr().out
    assert "stayed up" in text and "policy:" not in text  # a gait alone plays the reference
    strip = imageio.imread(tmp_path / "stand.png")
    assert strip.shape == (48, 6 * 64, 3)
    assert main([*args, "--frames", str(tmp_path / "stand.jpg")]) == 2
    # a strip that cannot be written is refused before anything is rendered or written
    (tmp_path / "file").write_text("")
    again = tmp_path / "again.mp4"
    frames = ["--frames", str(tmp_path / "file" / "strip.png")]
    assert main([*args[:3], "-o", str(again), *args[5:], *frames]) == 2
    assert "cannot write the strip of frames" in capsys.readouterr().err and not again.exists()
    assert main([*args, "--reference-only", "--policy", str(tmp_path)]) == 2


def test_straying_from_the_reference_path_ends_the_episode() -> None:
    env = WalkEnv(actuation="simplified")
    env.reset(seed=0, options={"time": 1.0})
    *_, terminated, _, info = env.step(_zero(env))
    assert not terminated and info["termination"] == ""
    env.data.qpos[1] += 0.6  # sideways, upright: only the path check can end the episode
    *_, terminated, _, info = env.step(_zero(env))
    assert terminated and info["termination"] == "off_path"


def test_a_fall_is_named_in_info() -> None:
    # the walking base (about 0.57 m) is below a 1 m limit
    high = TaskCfg(termination=TerminationCfg(min_base_height=1.0))
    env = WalkEnv(actuation="simplified", config=high)
    env.reset(seed=0, options={"time": 1.0})
    *_, terminated, _, info = env.step(_zero(env))
    assert terminated and info["termination"] == "base_height"


def test_share_of_resets_at_the_start() -> None:
    always = TaskCfg(termination=TerminationCfg(reset_at_start_prob=1.0))
    env = WalkEnv(actuation="simplified", config=always)
    assert all(env.reset(seed=s)[1]["time"] == 0.0 for s in range(5))
    never = TaskCfg(termination=TerminationCfg(reset_at_start_prob=0.0))
    env = WalkEnv(actuation="simplified", config=never)
    assert all(env.reset(seed=s)[1]["time"] > 0.0 for s in range(5))


# ----- reward terms: known inputs, known values ------------------------------------------------
def _tracked(**values: np.ndarray) -> rewards.TrackedState:
    state = {
        "serial_q": np.zeros(4),
        "serial_v": np.zeros(4),
        "feet": np.zeros((2, 3)),
        "com": np.zeros(3),
        "base_pos": np.zeros(3),
        "base_quat": np.array([1.0, 0.0, 0.0, 0.0]),
        "base_vel": np.zeros(3),
    }
    return rewards.TrackedState(**{**state, **{k: np.asarray(v, float) for k, v in values.items()}})


def _context(
    sim: rewards.TrackedState | None = None, **values: np.ndarray
) -> rewards.RewardContext:
    context = {
        "actuator_force": np.zeros(2),
        "torque_limits": np.array([10.0, 20.0]),
        "action": np.zeros(2),
        "previous_action": np.zeros(2),
    }
    context.update({k: np.asarray(v, float) for k, v in values.items()})
    return rewards.RewardContext(sim=sim or _tracked(), ref=_tracked(), **context)


def test_kernels_reach_the_weight_and_zero() -> None:
    assert rewards.imitation(0.0, 0.3, 0.15) == pytest.approx(0.3)
    assert rewards.imitation(0.15**2, 0.3, 0.15) == pytest.approx(0.3 / np.e)
    assert rewards.imitation(1e3, 0.3, 0.15) == pytest.approx(0.0)
    assert rewards.penalty(0.0, 0.05, None) == 0.0
    assert rewards.penalty(1.0, 0.05, None) == pytest.approx(-0.05)


@pytest.mark.parametrize(
    ("term", "context", "expected"),
    [
        ("joint_pos", _context(_tracked(serial_q=[0.1, -0.1, 0.0, 0.0])), 0.005),
        ("joint_vel", _context(_tracked(serial_v=[2.0, 0.0, 0.0, 0.0])), 1.0),
        ("feet_pos", _context(_tracked(feet=[[0.1, 0.0, 0.0], [0.0, 0.0, 0.0]])), 0.005),
        # the feet move with the base: no error, the term is relative to the base
        ("feet_pos", _context(_tracked(feet=[[0.3, 0.1, 0.0]] * 2, base_pos=[0.3, 0.1, 0.0])), 0.0),
        ("com", _context(_tracked(com=[0.03, 0.04, 0.0])), 0.0025),
        # a rotation of 0.2 rad about z; the quaternion's sign does not matter
        ("base_orientation", _context(_tracked(base_quat=[np.cos(0.1), 0, 0, np.sin(0.1)])), 0.04),
        ("base_orientation", _context(_tracked(base_quat=[-1.0, 0.0, 0.0, 0.0])), 0.0),
        ("base_height", _context(_tracked(base_pos=[0.5, 0.5, 0.1])), 0.01),
        ("base_position", _context(_tracked(base_pos=[0.3, 0.4, 0.2])), 0.25),
        ("base_velocity", _context(_tracked(base_vel=[1.0, 2.0, 5.0])), 5.0),
        ("torque", _context(actuator_force=[5.0, -10.0]), 0.25),
        ("action_rate", _context(action=[1.0, 1.0], previous_action=[-1.0, -1.0]), 4.0),
    ],
)
def test_reward_term(term: str, context: rewards.RewardContext, expected: float) -> None:
    assert getattr(rewards, term)(context) == pytest.approx(expected, abs=1e-12)


def test_reward_table_uses_the_config() -> None:
    cfg = dataclasses.replace(RewardsCfg(), com=RewardTermCfg(rewards.com, "imitation", 0.7, 0.1))
    table = rewards.reward_table(cfg)
    assert [name for name, _ in table] == [f.name for f in dataclasses.fields(RewardsCfg)]
    com = dict(table)["com"]
    assert (com.func, com.kernel, com.weight, com.scale) == (rewards.com, "imitation", 0.7, 0.1)
    assert com(_context()) == pytest.approx(0.7)  # no error: the full weight
    terms = rewards.evaluate(table, _context(action=[1.0, 1.0]))
    assert terms["action_rate"] == pytest.approx(-cfg.action_rate.weight)
    with pytest.raises(ValueError, match="scale"):
        rewards.reward_table(
            dataclasses.replace(cfg, com=RewardTermCfg(rewards.com, "imitation", 0.1))
        )
    with pytest.raises(ValueError, match="unknown kernel 'gauss'"):
        rewards.reward_table(dataclasses.replace(cfg, com=RewardTermCfg(rewards.com, "gauss", 0.1)))


def test_a_reward_term_read_from_a_file_keeps_its_function() -> None:
    """A configuration file holds a term's kernel, weight and scale, not its function: read
    back, the term is the default's function with the file's numbers, and a term given only
    its weight keeps the rest of its default."""
    from parawalk.utils.config import from_dict, to_dict

    cfg = TaskCfg(
        rewards=dataclasses.replace(
            RewardsCfg(), com=dataclasses.replace(RewardsCfg().com, weight=0.7)
        )
    )
    data = to_dict(cfg)
    assert data["rewards"]["com"] == {"kernel": "imitation", "weight": 0.7, "scale": 0.05}
    assert from_dict(TaskCfg, data) == cfg
    partial = from_dict(TaskCfg, {"rewards": {"joint_pos": {"weight": 0.5}}})
    assert partial.rewards.joint_pos == dataclasses.replace(RewardsCfg().joint_pos, weight=0.5)


def test_a_gait_marked_infeasible_is_refused_unless_allowed(tmp_path) -> None:
    """A marked file, an unmarked one whose solver did not converge (written before the mark)
    and an in-memory gait are refused naming the source and why; the task may allow them."""
    robot = WalkEnv(actuation="simplified", gait="standing").robot
    marked = _standing_gait(robot)
    marked.metadata["feasibility"] = {"feasible": False, "reasons": ["peak torque 168 %"]}
    old = _standing_gait(robot)
    old.metadata["solver"] = {"converged": False, "stop": 0.7, "iterations": 200}
    for gait, words in (
        (marked.save(tmp_path / "marked.npz"), ("marked.npz", "peak torque 168 %")),
        (old.save(tmp_path / "old.npz"), ("old.npz", "did not converge")),
        (marked, ("the gait", "peak torque 168 %")),
    ):
        with pytest.raises(InfeasibleGaitError) as err:
            WalkEnv(actuation="simplified", gait=gait)
        message = str(err.value)
        assert "\n" not in message and "allow_infeasible_reference" in message
        assert all(w in message for w in words), message
        env = WalkEnv(
            config=TaskCfg(actuation="simplified", allow_infeasible_reference=True), gait=gait
        )
        assert env.reference.duration == pytest.approx(20 * 0.015)
    with pytest.raises(InfeasibleGaitError, match="marked.npz"):
        gym.make(ENV_ID, actuation="simplified", gait=str(tmp_path / "marked.npz"))


def test_a_robot_without_a_shipped_walk_says_its_reference_stands(monkeypatch) -> None:
    """Not a silent fallback: training a "walk" of a robot that ships none would train a
    stand."""
    from parawalk.envs import reference

    monkeypatch.setattr(reference, "shipped_gait", lambda *args, **kwargs: None)
    robot = WalkEnv(actuation="simplified", gait="standing").robot
    with pytest.warns(UserWarning, match="ships no simplified walk: the reference is standing"):
        ref = reference.load_reference(None, robot, duration=1.0)
    assert ref.speed == 0.0
