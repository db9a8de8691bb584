"""Whole-body MPC: the torque plant puts the commanded torques on the motors, the receding
horizon shifts its warm start by one node, and a short-horizon MPC keeps the complete robot
standing through a push."""

from __future__ import annotations

import numpy as np
import pytest

from parawalk.gaits.pattern import Gait
from parawalk.mpc import MpcCfg, RecedingHorizon, TorqueSim
from parawalk.mpc.run import MpcRunCfg, PushCfg
from parawalk.ocp.problem import WalkingProblem
from parawalk.robots import load


@pytest.fixture(scope="module")
def complete():
    return load("battobot", "complete")


@pytest.fixture(scope="module")
def standing(complete):
    problem = WalkingProblem(complete, Gait(speed=0.0, n_steps=0))
    xs, us = problem.initial_guess()
    return problem, xs, us


def test_the_torque_plant_applies_the_commanded_torques(complete) -> None:
    sim = TorqueSim(complete, 0.002)
    x = np.concatenate([complete.q0, np.zeros(complete.model.nv)])
    sim.reset(x)
    rng = np.random.default_rng(0)
    sim.data.qvel[sim._motor_v] = rng.uniform(-5.0, 5.0, len(sim._motor_v))  # moving motors
    inside = rng.uniform(-0.5, 0.5, complete.mj_model.nu) * complete.torque_limits
    sim.apply(inside)
    np.testing.assert_allclose(sim.applied_torque(), inside, atol=1e-9)
    # beyond the envelope the motor gives its edge: the peak torque less the back-EMF
    sim.apply(2.0 * complete.torque_limits)
    edge = complete.torque_limits - sim.envelope.damping * sim.motor_speed
    np.testing.assert_allclose(sim.applied_torque(), edge, atol=1e-9)


def test_the_warm_start_is_the_previous_solution_shifted(standing) -> None:
    problem, xs, us = standing
    mpc = RecedingHorizon(problem, xs, us, MpcCfg(horizon=6))
    mpc.tick(xs[0])
    previous_xs, previous_us = [x.copy() for x in mpc.xs], [u.copy() for u in mpc.us]
    mpc.shift()
    for a, b in zip(mpc.xs[:-1], previous_xs[1:], strict=True):
        np.testing.assert_array_equal(a, b)
    for a, b in zip(mpc.us[:-1], previous_us[1:], strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(mpc.xs[-1], previous_xs[-1])  # the last one held
    assert mpc.problem.T == 6 and mpc.node == 1


def test_a_short_horizon_mpc_keeps_the_robot_standing_through_a_push(complete, standing) -> None:
    problem, xs, us = standing
    cfg = MpcCfg(horizon=10, max_iter=1, substeps=8)
    mpc = RecedingHorizon(problem, xs, us, cfg)
    dt = problem.gait.dt
    sim = TorqueSim(complete, dt / cfg.substeps)
    sim.reset(xs[0])
    worst = 0.0
    for node in range(round(2.0 / dt)):
        if node == round(0.5 / dt):
            sim.push(np.array([0.0, 60.0, 0.0]), 0.1)  # 6 N s sideways, 0.23 m/s of the base
        plan = mpc.tick(sim.state())
        for s in range(cfg.substeps):
            sim.apply(plan.control(sim.state(), s / cfg.substeps))
            sim.step()
        mpc.shift()
        worst = max(worst, sim.tilt)
    assert 0.03 < worst < 0.3  # the push tilted it, and it did not fall
    assert sim.tilt < 0.02 and abs(sim.base_height - xs[0][2]) < 0.02  # back upright
    assert sim.loop_opening() < 1e-3


def test_an_mpc_episode_refuses_what_it_cannot_run() -> None:
    from parawalk.envs import TASKS
    from parawalk.envs.config import TaskCfg

    with pytest.raises(ValueError, match="commanded-speed task"):
        MpcRunCfg(task=TASKS["WalkCommand"].config)
    with pytest.raises(ValueError, match="no motors to drive on the simplified robot"):
        MpcRunCfg(task=TaskCfg(actuation="complete"), plant="simplified")
    with pytest.raises(ValueError, match="push.force must be finite"):
        PushCfg(force=(float("nan"), 0.0, 0.0))
    with pytest.raises(ValueError, match="push.duration must be positive"):
        PushCfg(duration=-1.0)
    with pytest.raises(ValueError, match="push.start must be finite and >= 0"):
        PushCfg(start=-1.0)
    with pytest.raises(ValueError, match="after the episode's end.*never happen"):
        MpcRunCfg(duration=0.5, push=PushCfg(force=(0.0, 60.0, 0.0), start=1.0))
    assert MpcRunCfg(duration=0.5).push.start == 1.0  # no force: no push to miss


def test_a_simplified_controller_drives_the_complete_robot_through_the_transmission() -> None:
    from parawalk.envs.config import TaskCfg
    from parawalk.mpc.run import run_mpc

    cfg = MpcRunCfg(
        task=TaskCfg(actuation="simplified"), duration=0.3, mpc=MpcCfg(horizon=6, max_iter=1)
    )
    result = run_mpc(cfg)
    assert not result.fell and result.duration_s == pytest.approx(0.3, abs=0.02)
    assert result.closure_pos_m < 1e-3 and result.envelope_excess_nm < 1e-6


def test_the_mpc_command_walks_and_writes_its_scores(tmp_path) -> None:
    import json

    from parawalk.cli import main

    out = tmp_path / "mpc.json"
    code = main(
        ["mpc", "--duration", "0.3", "--mpc.horizon", "6", "--mpc.max-iter", "1", "-o", str(out)]
    )
    assert code == 0
    record = json.loads(out.read_text())
    result = record["result"]
    assert result["duration_s"] == pytest.approx(0.3, abs=0.02) and not result["fell"]
    assert result["envelope_excess_nm"] < 1e-6 and result["closure_pos_m"] < 1e-3
    assert record["config"]["mpc"]["horizon"] == 6 and "mujoco" in record["versions"]
    assert "commit" in record
    # an output that cannot be written is refused before the episode runs
    (tmp_path / "file").write_text("")
    assert main(["mpc", "--duration", "0.3", "-o", str(tmp_path / "file" / "m.json")]) == 2


def test_the_reference_is_lengthened_by_whole_cycles(complete) -> None:
    from parawalk.envs.config import TaskCfg
    from parawalk.mpc.run import reference

    problem, xs, us, gait = reference(TaskCfg(), complete, 6.0)
    n = problem.schedule.n_nodes
    assert len(xs) == n + 1 and len(us) == n and n * problem.gait.dt >= 6.0
    np.testing.assert_array_equal(problem.schedule.contacts, gait.contacts[: n + 1])
