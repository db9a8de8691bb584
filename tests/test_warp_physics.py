"""WarpPhysics (MuJoCo Warp) against C MuJoCo on the complete BattoBot scene, and the batched
environment on it against the CPU one.

Skipped without the ``warp`` extra. The first run compiles MuJoCo Warp's kernels for this model,
about 95 s on 2 CPU cores (cached in ~/.cache/warp afterwards, a few seconds to load); the
module-scoped fixture compiles them once, and the checks themselves take a few seconds.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

pytest.importorskip("mujoco_warp")

from parawalk.envs.config import SimCfg
from parawalk.envs.scene import build_model
from parawalk.envs.warp_physics import WarpPhysics
from parawalk.robots import load

NWORLD = 4
NSTEP = 20
NCALL = 2

#: the sensor types of the position stage (all of them position-dependent only)
POSITION = (
    mujoco.mjtSensor.mjSENS_FRAMEPOS,
    mujoco.mjtSensor.mjSENS_FRAMEQUAT,
    mujoco.mjtSensor.mjSENS_SUBTREECOM,
)


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    """The complete scene: it has a sensor of each kind the environment reads (closure frames
    relative to each other, sole positions, contact net forces, subtree CoM, actuator forces)."""
    return build_model(load("battobot", "complete"), SimCfg())


@pytest.fixture(scope="module")
def physics(model: mujoco.MjModel) -> WarpPhysics:
    """The worlds, built once: this compiles the kernels."""
    return WarpPhysics(model, NWORLD)


def _home(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """The home keyframe's configuration and the position targets that hold it (the actuated
    joints' positions there: the keyframe's own ctrl is zero)."""
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    return data.qpos.copy(), data.actuator_length.copy()


def _start(model: mujoco.MjModel, rng: np.random.Generator):
    """The home keyframe, one per world, each base shifted by up to 1 cm and dropped from up to
    2 mm, at rest, holding its targets. The leg loops stay closed: a random joint offset would
    open them, and the stiff welds would snap them shut, a transient that magnifies the float32
    rounding."""
    home, target = _home(model)
    qpos = np.tile(home, (NWORLD, 1))
    qpos[:, :2] += rng.uniform(-0.01, 0.01, (NWORLD, 2))
    qpos[:, 2] += rng.uniform(0.0, 0.002, NWORLD)
    return qpos, np.zeros((NWORLD, model.nv)), np.tile(target, (NWORLD, 1))


def _controls(model: mujoco.MjModel, rng: np.random.Generator) -> np.ndarray:
    """(NWORLD, NSTEP, nu) position targets within 0.05 rad of those holding the home pose."""
    return _home(model)[1] + rng.uniform(-0.05, 0.05, (NWORLD, NSTEP, model.nu))


def _columns(model: mujoco.MjModel, *types: mujoco.mjtSensor) -> np.ndarray:
    """The sensordata columns of the sensors of these types."""
    return np.concatenate(
        [
            np.arange(model.sensor_adr[i], model.sensor_adr[i] + model.sensor_dim[i])
            for i in np.flatnonzero(np.isin(model.sensor_type, [int(t) for t in types]))
        ]
    )


def test_matches_c_mujoco(model: mujoco.MjModel, physics: WarpPhysics) -> None:
    """Two calls of 20 substeps from perturbed home states, against mj_step in float64.

    Tolerances: Warp runs in float32 (relative rounding 6e-8) and its Newton solver stops at a
    tolerance of 1e-6 instead of C MuJoCo's 1e-8, so the constraint forces differ at that level,
    and the stiff welds (time constant 2 ms) and the feet's contacts amplify it in the
    accelerations. Over these 40 steps of 1 ms (measured deviation in brackets) positions agree
    to 1e-4 [8e-6], velocities to 2e-2 [3e-3, of up to 2.4], position sensors to 1e-4 m
    [3e-6], actuator forces to 0.1 N m [8e-3, of up to 20] and the feet's contact forces to 2 N
    [0.2, of up to 270]: about ten times the measured deviation, well below what an
    observation or a reward would notice.
    """
    rng = np.random.default_rng(0)
    qpos, qvel, ctrl = _start(model, rng)
    physics.set_state(np.arange(NWORLD), qpos, qvel, ctrl)

    data = [mujoco.MjData(model) for _ in range(NWORLD)]
    for i, d in enumerate(data):
        d.qpos, d.qvel, d.ctrl = qpos[i], qvel[i], ctrl[i]
        mujoco.mj_forward(model, d)
    position = _columns(model, *POSITION)
    torque = _columns(model, mujoco.mjtSensor.mjSENS_ACTUATORFRC)
    contact = _columns(model, mujoco.mjtSensor.mjSENS_CONTACT)
    np.testing.assert_allclose(
        physics.sensordata[:, position],
        np.stack([d.sensordata[position] for d in data]),
        atol=1e-5,
    )

    for _ in range(NCALL):
        u = _controls(model, rng)
        substeps, unstable = physics.step(u)
        expected = np.empty_like(substeps)
        for i, d in enumerate(data):
            for k in range(NSTEP):
                d.ctrl = u[i, k]
                mujoco.mj_step(model, d)
                expected[i, k] = d.sensordata
        assert not unstable.any()
        np.testing.assert_allclose(substeps[..., position], expected[..., position], atol=1e-4)
        np.testing.assert_allclose(substeps[..., torque], expected[..., torque], atol=0.1)
        np.testing.assert_allclose(substeps[..., contact], expected[..., contact], atol=2.0)
        assert np.abs(expected[..., contact]).max() > 10.0  # the feet are on the floor
        # as in mujoco.batch.Batch, acceleration sensors keep the last substep's values
        acceleration = np.concatenate([torque, contact])
        np.testing.assert_array_equal(
            physics.sensordata[:, acceleration], substeps[:, -1, acceleration]
        )
        np.testing.assert_allclose(physics.qpos, np.stack([d.qpos for d in data]), atol=1e-4)
        np.testing.assert_allclose(physics.qvel, np.stack([d.qvel for d in data]), atol=2e-2)
        for d in data:
            mujoco.mj_fwdPosition(model, d)
            mujoco.mj_sensorPos(model, d)
        np.testing.assert_allclose(
            physics.sensordata[:, position],
            np.stack([d.sensordata[position] for d in data]),
            atol=1e-4,
        )


def test_set_state_of_some_worlds(model: mujoco.MjModel, physics: WarpPhysics) -> None:
    """Resetting worlds 1 and 3 leaves worlds 0 and 2 as they were, sensors included, and
    computes the reset worlds' forces (tolerances as in test_matches_c_mujoco)."""
    rng = np.random.default_rng(1)
    qpos, qvel, ctrl = _start(model, rng)
    physics.set_state(np.arange(NWORLD), qpos, qvel, ctrl)
    physics.step(_controls(model, rng))
    before = physics.qpos, physics.qvel, physics.sensordata

    ids = np.array([1, 3])
    physics.set_state(ids, qpos[ids], np.zeros((2, model.nv)), ctrl[ids])

    kept = np.array([0, 2])
    for now, then in zip((physics.qpos, physics.qvel, physics.sensordata), before, strict=True):
        np.testing.assert_array_equal(now[kept], then[kept])
    np.testing.assert_allclose(physics.qpos[ids], qpos[ids], atol=1e-7)
    np.testing.assert_array_equal(physics.qvel[ids], 0.0)
    # the reset worlds' forces are those of mj_forward at their new states
    for world in ids:
        data = mujoco.MjData(model)
        data.qpos, data.ctrl = qpos[world], ctrl[world]
        mujoco.mj_forward(model, data)
        for sensor, atol in (
            (mujoco.mjtSensor.mjSENS_ACTUATORFRC, 0.1),
            (mujoco.mjtSensor.mjSENS_CONTACT, 2.0),
        ):
            columns = _columns(model, sensor)
            np.testing.assert_allclose(
                physics.sensordata[world, columns], data.sensordata[columns], atol=atol
            )


def test_unstable_worlds_are_flagged(model: mujoco.MjModel, physics: WarpPhysics) -> None:
    """A huge velocity and a NaN position diverge; the two other worlds do not."""
    rng = np.random.default_rng(2)
    qpos, qvel, ctrl = _start(model, rng)
    qvel[1, 6:] = 1.0e12
    qpos[2, 9] = np.nan
    physics.set_state(np.arange(NWORLD), qpos, qvel, ctrl)
    _, unstable = physics.step(_controls(model, rng))
    np.testing.assert_array_equal(unstable, [False, True, True, False])
    assert np.isfinite(physics.qpos).all() and np.isfinite(physics.qvel).all()
    _, unstable = physics.step(_controls(model, rng))
    assert not unstable.any()  # the flag is per call, and a diverged world was reset


def test_batched_env_on_warp_matches_the_cpu_one() -> None:
    """The batched environment on MuJoCo Warp gives the CPU one's observations and rewards.

    Same seeds and actions, 3 worlds, 20 policy steps (400 substeps). Measured: positions stay
    within 4 mm and 4 mrad of the CPU's, without drift, and the rewards (at most 1.4 per step)
    within 0.006; the motors' velocities differ by up to 1.4 rad/s from step to step, since the
    stiff welds (2 ms time constant) turn the float32 rounding and Warp's looser solver
    tolerance into fast velocity fluctuations of the linkages, which average out in the
    positions. Tolerances: about twice those.
    """
    from parawalk.envs.batched import BatchedWalkEnv

    cpu = BatchedWalkEnv(3, actuation="complete")
    warp = BatchedWalkEnv(3, actuation="complete", backend="warp")
    layout = cpu.task.layouts["policy"]
    tolerance = {"joint_vel": 3.0, "base_ang_vel": 0.1, "base_lin_vel": 0.02}
    obs_cpu, _ = cpu.reset(seed=0)
    obs_warp, _ = warp.reset(seed=0)
    np.testing.assert_allclose(obs_warp, obs_cpu, atol=1e-5)
    rng = np.random.default_rng(0)
    for _ in range(20):
        actions = 0.2 * rng.uniform(-1.0, 1.0, (3, cpu.single_action_space.shape[0]))
        c, w = cpu.step(actions), warp.step(actions)
        for term, index in layout.items():
            np.testing.assert_allclose(
                w[0][:, index], c[0][:, index], atol=tolerance.get(term, 0.01), err_msg=term
            )
        np.testing.assert_allclose(warp.task.physics.qpos, cpu.task.physics.qpos, atol=0.01)
        np.testing.assert_allclose(w[1], c[1], atol=0.015)
        np.testing.assert_array_equal(w[2], c[2])
        np.testing.assert_array_equal(w[3], c[3])
        np.testing.assert_allclose(w[4]["closure_pos"], c[4]["closure_pos"], atol=2e-4)
