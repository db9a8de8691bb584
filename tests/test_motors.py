"""The motors as simulated: their torque-speed envelope at every physics substep, the one
impedance rule between the two BattoBot models, and a serial policy's unbounded deployment."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from parawalk.envs.config import TaskCfg
from parawalk.envs.deployment import deployment_task, deploys_through_ik
from parawalk.envs.motors import MotorEnvelope
from parawalk.envs.scene import Sensors
from parawalk.envs.walk_env import WalkEnv
from parawalk.robots import load

DOCS = Path(__file__).resolve().parents[1] / "docs"
#: N m: the envelope holds to rounding (the servo's clamp and the damping are exact in MuJoCo)
ENVELOPE_TOLERANCE = 1e-6


def _soak(env: WalkEnv, steps: int, seed: int) -> tuple[float, float]:
    """Random actions for ``steps`` steps (resetting at each end): the largest envelope excess
    and the largest share of a motor's peak torque that its servo commanded."""
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    excess, command = 0.0, 0.0
    for _ in range(steps):
        action = rng.uniform(-1.0, 1.0, env.action_space.shape)
        *_, terminated, truncated, info = env.step(action)
        excess = max(excess, info["envelope_excess"])
        force = env.data.sensordata[env.task.sensors.actuator_force]
        command = max(command, float(np.max(np.abs(force) / env.task.torque_limits)))
        if terminated or truncated:
            env.reset()
    return excess, command


@pytest.mark.parametrize(
    ("robot", "actuation"),
    [("battobot", "complete"), ("battobot", "simplified"), ("wallaby", "complete")],
)
def test_every_motor_stays_on_its_envelope_under_random_actions(robot: str, actuation: str) -> None:
    # residuals of up to 1 rad, so that the servos saturate
    env = WalkEnv(robot=robot, actuation=actuation, config=TaskCfg(action_scale=1.0))
    excess, command = _soak(env, 400, seed=3)
    assert command == pytest.approx(1.0)  # the servos saturate: the envelope's edge is visited
    assert excess <= ENVELOPE_TOLERANCE


def test_the_envelope_check_fails_without_the_back_emf() -> None:
    # the same robot with its back-EMF removed from the simulation (not from the envelope)
    env = WalkEnv(actuation="complete")
    model = env.task.model
    model.actuator_biasprm[:, 2] -= model.actuator_damping
    model.actuator_damping[:] = 0.0
    env.task.physics.set_models(model)
    excess, _ = _soak(env, 200, seed=3)
    assert excess > 1.0


def test_excess_over_the_linear_law() -> None:
    # one 88 N m, 20 rad/s motor, no simulated damping: the line tau = 88 (1 - omega / 20)
    envelope = MotorEnvelope(np.array([88.0]), np.array([20.0]), np.array([0.0]))
    sensors = Sensors(*(np.zeros(0, int) for _ in range(6)), np.array([0]), np.array([1]))
    records = np.array([[[44.0, 10.0], [-88.0, 0.0]], [[50.0, 10.0], [100.0, -20.0]]])
    # world 0: on the line, at stall; world 1: 6 N m above the line, braking beyond the peak
    # against its motion (allowed: 100 - 4.4 * 20 = 12 is inside)
    np.testing.assert_allclose(envelope.excess(records, sensors), [0.0, 6.0])


def test_a_saturated_motor_runs_at_its_no_load_speed() -> None:
    # a knee motor's actuator alone on a free spinning hinge, its target far ahead
    complete = load("battobot", "complete").mj_model
    act = complete.actuator("left_knee_motor")
    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body()
    body.add_joint(name="j", type=mujoco.mjtJoint.mjJNT_HINGE, armature=0.01)
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=1.0)
    motor = spec.add_actuator(name="m", target="j", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    motor.gaintype, motor.biastype = mujoco.mjtGain.mjGAIN_FIXED, mujoco.mjtBias.mjBIAS_AFFINE
    motor.gainprm[0], motor.biasprm[:3] = act.gainprm[0], act.biasprm[:3]
    motor.damping[0], motor.forcerange = complete.actuator_damping[act.id], act.forcerange
    motor.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[0] = 1e4
    mujoco.mj_step(model, data, nstep=2000)
    no_load = load("battobot", "complete").velocity_limits[
        load("battobot", "complete").actuated_joints.index("left_knee_motor")
    ]
    assert data.qvel[0] == pytest.approx(no_load, rel=1e-6)


def _joint_space(robot_name: str = "battobot") -> dict[str, np.ndarray]:
    """The complete robot's motor stiffness, damping (servo and back-EMF together) and
    back-EMF, in joint space at the nominal pose (diagonal of T^-T K T^-1, T = d serial / d
    motor), per serial joint."""
    robot = load(robot_name, "complete")
    m = robot.mj_model
    T_inv = np.linalg.inv(robot.transmission_jacobian(robot.q0))
    ids = [m.actuator(name).id for name in robot.motor_joints]
    gains = {
        "kp": m.actuator_gainprm[ids, 0],
        "kd": m.actuator_damping[ids] - m.actuator_biasprm[ids, 2],
        "back_emf": m.actuator_damping[ids],
    }
    return {k: np.diag(T_inv.T @ np.diag(g) @ T_inv) for k, g in gains.items()}


def test_both_models_have_one_joint_space_impedance() -> None:
    expected = _joint_space()
    simplified = load("battobot", "simplified")
    m = simplified.mj_model
    ids = [m.actuator(name).id for name in simplified.serial_joints]
    kp = m.actuator_gainprm[ids, 0]
    kd = m.actuator_damping[ids] - m.actuator_biasprm[ids, 2]
    np.testing.assert_allclose(kp, expected["kp"], atol=0.05)
    np.testing.assert_allclose(kd, expected["kd"], rtol=0.01)
    np.testing.assert_allclose(m.actuator_damping[ids], expected["back_emf"], rtol=0.01)
    # the knee's stiffness is the knee motor's times the squared nominal ratio
    assert kp[simplified.serial_joints.index("left_knee")] == pytest.approx(276.7, abs=0.1)


def test_the_motor_gains_ablation_puts_each_motors_gains_on_its_joint() -> None:
    """``SimCfg.serial_impedance="motor"``: the simplified robot's serial actuators get the PD
    gains of the motors that drive them (the knee the knee motor's 150, the ankle joints the
    first ankle motor's), keep their back-EMF and torque limits; the complete robot ignores
    it."""
    import dataclasses

    from parawalk.envs.config import SimCfg

    sim = SimCfg(serial_impedance="motor")
    edited = WalkEnv(config=TaskCfg(actuation="simplified", sim=sim)).model
    shipped = WalkEnv(config=TaskCfg(actuation="simplified")).model
    complete = load("battobot", "complete").mj_model
    serial = load("battobot", "simplified")
    for joint, motor in (
        ("left_knee", "left_knee_motor"),
        ("left_ankle_pitch", "left_ankle_motor_a"),
        ("right_hip_pitch", "right_hip_pitch"),
    ):
        a, s, m = edited.actuator(joint), shipped.actuator(joint), complete.actuator(motor)
        assert a.gainprm[0] == m.gainprm[0] == -a.biasprm[1]
        total = complete.actuator_damping[m.id] - m.biasprm[2]
        assert edited.actuator_damping[a.id] - a.biasprm[2] == pytest.approx(
            max(total, edited.actuator_damping[a.id])
        )
        assert edited.actuator_damping[a.id] == shipped.actuator_damping[s.id]
        np.testing.assert_array_equal(a.forcerange, s.forcerange)
    assert edited.actuator("left_knee").gainprm[0] == 150.0
    assert shipped.actuator("left_knee").gainprm[0] == pytest.approx(276.7, abs=0.1)
    on_complete = WalkEnv(config=TaskCfg(actuation="complete", sim=sim)).model
    np.testing.assert_array_equal(on_complete.actuator_gainprm, complete.actuator_gainprm)
    assert len(serial.serial_joints) == edited.nu
    assert dataclasses.replace(sim, serial_impedance="reflected") == SimCfg()


def test_the_documented_impedance_table_is_the_models() -> None:
    text = (DOCS / "env.md").read_text()
    rows = dict(re.findall(r"^\| (knee|ankle pitch|ankle roll) \| (.+) \|$", text, re.M))
    expected = _joint_space()
    simplified = load("battobot", "simplified")
    m = simplified.mj_model
    for joint, cells in rows.items():
        i = simplified.serial_joints.index("left_" + joint.replace(" ", "_"))
        act = m.actuator(simplified.serial_joints[i])
        documented = [float(c) for c in cells.split(" | ")]
        model_values = [
            expected["kp"][i],
            act.gainprm[0],
            expected["kd"][i],
            m.actuator_damping[act.id] - act.biasprm[2],
            expected["back_emf"][i],
            m.actuator_damping[act.id],
        ]
        np.testing.assert_allclose(documented, model_values, atol=0.051)
    assert set(rows) == {"knee", "ankle pitch", "ankle roll"}


def test_a_serial_policy_deploys_without_the_residual_bound() -> None:
    assert deploys_through_ik("simplified", "complete")
    assert not deploys_through_ik("complete", "complete")
    with pytest.raises(ValueError, match="cannot play on the simplified robot"):
        deploys_through_ik("complete", "simplified")
    task = deployment_task(TaskCfg(actuation="complete"))
    env = WalkEnv(config=task)
    assert np.isinf(env.action_space.high).all()
    env.reset(seed=0, options={"time": 1.0})
    target = np.zeros(env.action_space.shape)
    target[3] = 3.0  # a knee-motor residual three times the policy's bound
    env.step(target)
    ctrl = env.data.ctrl[3]
    env.reset(seed=0, options={"time": 1.0})
    env.step(np.where(np.arange(len(target)) == 3, 1.0, 0.0))
    assert ctrl - env.data.ctrl[3] == pytest.approx(2.0 * env.cfg.action_scale)


def test_a_nonpositive_action_bound_is_refused() -> None:
    with pytest.raises(ValueError, match="action_bound must be positive"):
        TaskCfg(action_bound=0.0)
