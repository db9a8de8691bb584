"""Lifting a simplified-model trajectory onto the complete model (paper eq. 21)."""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
from ocp_cases import TINY, load_variant

from parawalk.ocp.lifting import complete_state, knee_ratio, lift
from parawalk.ocp.problem import Gait, WalkingProblem
from parawalk.ocp.solve import solve
from parawalk.robots import ClosureError


@cache
def _simplified_walk() -> dict:
    wp = WalkingProblem(load_variant("simplified"), Gait(speed=0.4, **TINY))
    result = solve(wp.problem, wp.initial_guess())
    assert result.converged
    return wp.trajectory(result.xs, result.us)


def test_lifting_reproduces_serial_motion() -> None:
    robot = load_variant("complete")
    traj = _simplified_walk()
    lifted = lift(robot, traj)
    assert lifted.lifted_nodes == traj["tau"].shape[0]
    assert not lifted.unreachable and not lifted.solver_failures
    iq = robot.q_index(robot.serial_joints)
    np.testing.assert_allclose(lifted.xs[:, iq], traj["serial_q"], atol=1e-6)
    np.testing.assert_allclose(lifted.xs[:, :3], traj["q"][:, :3], atol=1e-6)
    # Explicit Euler lets the loops drift; their Baumgarte gains keep it small.
    drift = max(np.abs(robot.closure_residual(x[: robot.model.nq])).max() for x in lifted.xs)
    assert drift < 2e-3
    assert lifted.feasible, lifted.report()
    assert np.nanmin(lifted.knee_ratio) > 1.2 and np.nanmax(lifted.knee_ratio) < 3.0
    assert "feasible" in lifted.report()


def test_unreachable_configuration_is_reported() -> None:
    robot = load_variant("complete")
    traj = {k: np.array(v, copy=True) for k, v in _simplified_walk().items() if k != "costs"}
    traj["serial_q"][8:, 3] = 0.2  # left knee straighter than the four-bar's dead centre (0.307)
    lifted = lift(robot, traj)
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


def test_complete_state_and_ratio() -> None:
    robot = load_variant("complete")
    serial = robot.q0[robot.q_index(robot.serial_joints)]
    x = complete_state(robot, serial, np.full(12, 0.1), robot.q0[:7], np.zeros(6))
    nq = robot.model.nq
    np.testing.assert_allclose(x[:nq], robot.q0, atol=1e-8)
    np.testing.assert_allclose(x[nq + robot.serial_v], 0.1)
    np.testing.assert_allclose(knee_ratio(robot, robot.q0), 1.36, atol=0.01)
    bad = serial.copy()
    bad[3] = 0.2
    with pytest.raises(ClosureError):
        complete_state(robot, bad, np.zeros(12), robot.q0[:7], np.zeros(6))


def test_lifting_needs_complete_model() -> None:
    with pytest.raises(ValueError, match="complete model"):
        lift(load_variant("simplified"), _simplified_walk())
