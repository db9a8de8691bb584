"""Lifting a simplified-model trajectory onto the complete model (paper eq. 21)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from parawalk.gaits import Gait, GaitLayout, ReferenceGait
from parawalk.ocp import WalkingProblem, lift, solution_gait
from parawalk.ocp.fddp import solve
from parawalk.ocp.lifting import complete_state, linkage_ratios
from parawalk.robots import ClosureError


@pytest.fixture(scope="module")
def simplified_walk(robots, tiny_gait: Gait) -> ReferenceGait:
    wp = WalkingProblem(robots("simplified"), dataclasses.replace(tiny_gait, speed=0.4))
    result = solve(wp.problem, wp.initial_guess())
    assert result.converged
    return solution_gait(wp, result.xs, result.us)


def test_lifting_reproduces_serial_motion(robots, simplified_walk: ReferenceGait) -> None:
    robot = robots("complete")
    traj = simplified_walk
    lifted = lift(robot, traj)
    assert lifted.lifted_nodes == traj.n_intervals
    assert not lifted.unreachable and not lifted.solver_failures
    iq = robot.q_index(robot.serial_joints)
    np.testing.assert_allclose(lifted.xs[:, iq], traj.serial_q, atol=1e-6)
    np.testing.assert_allclose(lifted.xs[:, :3], traj.q[:, :3], atol=1e-6)
    # the lifted motion is a gait of the complete model, feet loaded as in the simplified one
    gait = lifted.gait
    assert gait.layout == GaitLayout.of(robot) and gait.metadata["variant"] == "complete"
    np.testing.assert_array_equal(gait.xs, lifted.xs)
    np.testing.assert_array_equal(gait.contacts, traj.contacts)
    assert not gait.forces[~gait.contacts[:-1]].any()
    np.testing.assert_allclose(gait.forces[..., 2], traj.forces[..., 2], rtol=0.05, atol=2.0)
    # Explicit Euler lets the loops drift; their Baumgarte gains keep it small.
    drift = max(np.abs(robot.closure_residual(x[: robot.model.nq])).max() for x in lifted.xs)
    assert drift < 2e-3
    assert lifted.feasible, lifted.report()
    assert np.nanmin(lifted.linkage_ratio) > 1.2 and np.nanmax(lifted.linkage_ratio) < 3.0
    assert lifted.linkage_names == ("knee",)
    assert "feasible" in lifted.report()


def test_unreachable_configuration_is_reported(robots, simplified_walk: ReferenceGait) -> None:
    robot = robots("complete")
    serial_q = simplified_walk.serial_q.copy()
    left_knee = robot.cfg.serial_columns("knee")[0]
    serial_q[8:, left_knee] = 0.2  # straighter than the four-bar's dead centre (0.307)
    lifted = lift(robot, dataclasses.replace(simplified_walk, serial_q=serial_q))
    assert lifted.unreachable and lifted.unreachable[0][0] == 8
    assert lifted.lifted_nodes == 7 and lifted.n_intervals == 32 and not lifted.feasible
    assert "7/32 intervals lifted" in lifted.report()
    assert "unreachable, first at node 8" in lifted.report()
    # Where the motion leaves the linkage's range: which node, which joint, by how much.
    first = lifted.range_violations[0]
    assert (first.node, first.joint, first.value) == (8, "left_knee", pytest.approx(0.2))
    assert first.limit == pytest.approx(0.307, abs=0.005)
    assert first.excess == pytest.approx(first.limit - 0.2, abs=1e-6)
    assert {r.joint for r in lifted.range_violations} == {"left_knee"}
    assert [r.node for r in lifted.range_violations] == list(range(8, 33))
    assert "node 8: left_knee at 0.200 rad" in lifted.report()
    assert lifted.status()["max_range_excess"] == pytest.approx(first.excess, abs=1e-3)


def test_complete_state_and_ratio(robots) -> None:
    robot = robots("complete")
    serial = robot.q0[robot.q_index(robot.serial_joints)]
    x = complete_state(robot, serial, np.full(12, 0.1), robot.q0[:7], np.zeros(6))
    nq = robot.model.nq
    np.testing.assert_allclose(x[:nq], robot.q0, atol=1e-8)
    np.testing.assert_allclose(x[nq + robot.serial_v], 0.1)
    np.testing.assert_allclose(linkage_ratios(robot, robot.q0), 1.36, atol=0.01)
    bad = serial.copy()
    bad[robot.cfg.serial_columns("knee")[0]] = 0.2
    with pytest.raises(ClosureError):
        complete_state(robot, bad, np.zeros(12), robot.q0[:7], np.zeros(6))


def test_lifting_needs_complete_model(robots, simplified_walk: ReferenceGait) -> None:
    with pytest.raises(ValueError, match="complete model"):
        lift(robots("simplified"), simplified_walk)


def test_a_serial_walk_out_of_the_linkages_range_converts_to_the_nearest_closed_motion() -> None:
    """The shipped fast simplified walk leaves the ankle rods' range at one node: converted for
    the complete robot (as a simplified policy is deployed), that node gets the closest closed
    configuration and the metadata names it; every other node moves the serial joints as the
    simplified walk does."""
    from parawalk.gaits import default_gait_path
    from parawalk.gaits.conversion import complete_gait_from_serial
    from parawalk.robots import load

    robot = load("battobot", "complete")
    serial = ReferenceGait.load(default_gait_path("simplified", motion="walk_fast"))
    gait = complete_gait_from_serial(serial, robot)
    assert gait.metadata["unreachable_nodes"] == [200]
    assert 0.0 < gait.metadata["unreachable_serial_error_max"] < 0.1
    assert max(np.abs(robot.closure_residual(q)).max() for q in gait.q) < 1e-9
    index = robot.q_index(robot.serial_joints)
    reached = np.delete(np.arange(len(gait.t)), 200)
    np.testing.assert_allclose(gait.q[reached][:, index], serial.serial_q[reached], atol=1e-8)


def test_a_complete_walk_projects_onto_the_serial_model_it_came_from(robots) -> None:
    """The projection onto the serial model (a start of the simplified OCP) inverts the
    conversion by closed-loop inverse kinematics: the simplified walk converted to the complete
    model and projected back is the simplified walk, states and torques (the serial torques
    do the motors' virtual work at the same configuration)."""
    from parawalk.gaits import default_gait_path
    from parawalk.gaits.conversion import complete_gait_from_serial, serial_states_from_complete

    complete, serial = robots("complete"), robots("simplified")
    walk = ReferenceGait.load(default_gait_path("simplified"))
    xs, us = serial_states_from_complete(
        complete_gait_from_serial(walk, complete), serial, complete
    )
    index = serial.q_index(serial.serial_joints)
    np.testing.assert_allclose(np.array(xs)[:, index], walk.serial_q, atol=1e-12)
    np.testing.assert_allclose(np.array(xs)[:, :7], walk.q[:, :7], atol=1e-12)
    np.testing.assert_allclose(np.array(us), walk.tau, atol=1e-6)
    with pytest.raises(ValueError, match="complete-model gait"):
        serial_states_from_complete(walk, serial, complete)
