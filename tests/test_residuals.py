"""Analytic derivatives of the OCP's own residuals against central finite differences.

The state is moved on its manifold (``StateMultibody.integrate``), at a random velocity, on both
robot variants, with a swing foot above and below its ground height.
"""

from __future__ import annotations

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest

from parawalk.ocp.residuals import (
    ResidualModelCoMVelocity,
    ResidualModelFlyHigh,
    ResidualModelLoopClosure,
)
from parawalk.robots import VARIANTS


def _check(residual, state, x: np.ndarray, rtol: float = 1e-5) -> None:
    collector = crocoddyl.DataCollectorMultibody(state.pinocchio.createData())
    data = residual.createData(collector)
    residual.calc(data, x)
    residual.calcDiff(data, x)
    analytic = data.Rx.copy()
    numeric = np.zeros_like(analytic)
    h = 1e-6
    for i in range(state.ndx):
        dx = np.zeros(state.ndx)
        dx[i] = h
        residual.calc(data, state.integrate(x, dx))
        plus = data.r.copy()
        residual.calc(data, state.integrate(x, -dx))
        numeric[:, i] = (plus - data.r) / (2 * h)
    scale = max(1.0, np.abs(numeric).max())
    np.testing.assert_allclose(analytic, numeric, atol=rtol * scale)


@pytest.mark.parametrize("variant", VARIANTS)
def test_com_velocity_derivatives(variant: str, robots) -> None:
    robot = robots(variant)
    state = crocoddyl.StateMultibody(robot.model)
    rng = np.random.default_rng(0)
    x = np.concatenate([robot.q0, rng.normal(size=state.nv)])
    residual = ResidualModelCoMVelocity(state, np.array([0.5, 0.0, 0.0]), 12)
    _check(residual, state, x)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("ground", [0.0, 0.03])
def test_fly_high_derivatives(variant: str, ground: float, robots) -> None:
    robot = robots(variant)
    state = crocoddyl.StateMultibody(robot.model)
    rng = np.random.default_rng(1)
    x = np.concatenate([robot.q0, rng.normal(size=state.nv)])
    x[2] += 0.02  # the foot 2 cm above the floor
    residual = ResidualModelFlyHigh(state, robot.feet_frame_ids[0], 75.0, 12, ground)
    _check(residual, state, x)


def test_fly_high_value(robots) -> None:
    robot = robots("simplified")
    state = crocoddyl.StateMultibody(robot.model)
    x = np.concatenate([robot.q0, np.zeros(state.nv)])
    x[robot.model.nq] = 0.3  # base moving forward: the whole foot at 0.3 m/s
    residual = ResidualModelFlyHigh(state, robot.feet_frame_ids[1], 75.0, 12)
    data = residual.createData(crocoddyl.DataCollectorMultibody(robot.model.createData()))
    residual.calc(data, x)
    np.testing.assert_allclose(data.r, [0.3, 0.0], atol=1e-9)  # sole at z = 0: weight 1
    x[2] += 0.02
    residual.calc(data, x)
    np.testing.assert_allclose(data.r[0], 0.3 * np.exp(-75 * 0.02), rtol=1e-6)


def test_com_velocity_value(robots) -> None:
    robot = robots("simplified")
    state = crocoddyl.StateMultibody(robot.model)
    x = np.concatenate([robot.q0, np.zeros(state.nv)])
    x[robot.model.nq] = 0.4
    residual = ResidualModelCoMVelocity(state, np.array([0.5, 0.0, 0.0]), 12)
    data = residual.createData(crocoddyl.DataCollectorMultibody(robot.model.createData()))
    residual.calc(data, x)
    np.testing.assert_allclose(data.r, [-0.1, 0.0, 0.0], atol=1e-9)


def test_loop_closure_derivatives_and_value(robots) -> None:
    """Zero on the closed nominal pose; off it, the residual is the robot's closure residual and
    its Jacobian matches finite differences."""
    robot = robots("complete")
    state = crocoddyl.StateMultibody(robot.model)
    residual = ResidualModelLoopClosure(state, robot.closures, 12)
    data = residual.createData(crocoddyl.DataCollectorMultibody(robot.model.createData()))
    x = np.concatenate([robot.q0, np.zeros(state.nv)])
    residual.calc(data, x)
    assert data.r.shape == (6 * len(robot.closures),) and np.abs(data.r).max() < 1e-9
    rng = np.random.default_rng(2)
    dq = np.zeros(state.nv)
    dq[6:] = 0.05 * rng.normal(size=state.nv - 6)
    q = pin.integrate(robot.model, robot.q0, dq)  # joints moved apart: the loops open
    x = np.concatenate([q, rng.normal(size=state.nv)])
    residual.calc(data, x)
    np.testing.assert_allclose(data.r, robot.closure_residual(q), atol=1e-12)
    assert np.abs(data.r).max() > 1e-3
    _check(residual, state, x)
