"""The compiled closed-loop action model and residuals against the Python implementation.

The C++ model (:mod:`parawalk.ocp.compiled`) and the Python one
(:mod:`parawalk.ocp.action_model`) are two implementations of the same dynamics and
derivatives; the finite-difference tests of ``tests/test_action_model.py`` run on both. Here
they are compared entry by entry, on the loop-closure humanoid, on BattoBot's OCP nodes (6D
loops) and on Wallaby (3D loops), with both derivative back-ends, and on whole walking problems.
"""

from __future__ import annotations

import subprocess
import sys

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest
from linkages import humanoid, rel_err
from test_action_model import force_costs, random_point

from parawalk.dynamics import KinematicConstraint
from parawalk.ocp import (
    ActuationModelJointSelection,
    Gait,
    ModelOptions,
    WalkingProblem,
    action_model,
    compiled,
    residuals,
)
from parawalk.robots import load

FIELDS = (
    "xout",
    "Fx",
    "Fu",
    "Lx",
    "Lu",
    "Lxx",
    "Lxu",
    "Luu",
    "lambda_c",
    "dlambda_dx",
    "dlambda_du",
)


def evaluate(dam, x, u):
    data = dam.createData()
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    out = {name: np.array(getattr(data, name)) for name in FIELDS}
    out["cost"] = np.array([data.cost])
    return out


def assert_same(ours: dict, reference: dict, tol: float = 1e-9) -> None:
    for name, ref in reference.items():
        scale = max(1.0, float(np.abs(ref).max(initial=0.0)))
        err = float(np.abs(ours[name] - ref).max(initial=0.0)) / scale
        assert err <= tol, f"{name}: {err:.2e}"


def twins(state, actuation, constraints, costs_factory, backend):
    """The Python and the compiled model of the same node (each with its own cost sum)."""
    return (
        action_model.DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, constraints, costs_factory(), backend=backend
        ),
        compiled.DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, constraints, costs_factory(), backend=backend
        ),
    )


@pytest.mark.parametrize("backend", ["analytical", "pinocchio"])
def test_humanoid_matches_python(backend: str) -> None:
    """6D and 3D feet, a 6D loop, Baumgarte gains, Crocoddyl's force residuals."""
    link = humanoid()
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, link.actuated)
    x_ref = np.concatenate([link.q0, np.zeros(state.nv)])
    python, ours = twins(
        state,
        actuation,
        link.constraints,
        lambda: force_costs(state, actuation.nu, x_ref),
        backend,
    )
    x, u = random_point(state, link.q0, actuation.nu)
    assert_same(evaluate(ours, x, u), evaluate(python, x, u))


class ResidualJointsAndControl(crocoddyl.ResidualModelAbstract):
    """r = (q of three revolute joints, the first two controls): a residual written in Python,
    on the configuration and the control only."""

    def __init__(self, state: crocoddyl.StateMultibody, nu: int) -> None:
        crocoddyl.ResidualModelAbstract.__init__(self, state, 5, nu, True, False, True)

    def calc(self, data, x, u=None) -> None:
        data.r[:3] = x[7:10]
        data.r[3:] = u[:2]

    def calcDiff(self, data, x, u=None) -> None:
        data.Rx[:3, 6:9] = np.eye(3)
        data.Ru[3:, :2] = np.eye(2)


def test_cost_derivatives_equal_crocoddyl_cost_sum() -> None:
    """The compiled model sums its costs' Gauss-Newton terms in one product: the same Lx, Lu,
    Lxx, Lxu, Luu as Crocoddyl's CostModelSum (the Python model's), with an inactive cost, a
    residual written in Python and residuals on the configuration or the control only."""
    link = humanoid()
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, link.actuated)
    x_ref = np.concatenate([link.q0, np.zeros(state.nv)])

    def costs() -> crocoddyl.CostModelSum:
        sum_ = force_costs(state, actuation.nu, x_ref)
        residual = ResidualJointsAndControl(state, actuation.nu)
        sum_.addCost("python", crocoddyl.CostModelResidual(state, residual), 0.3)
        sum_.changeCostStatus("com", False)
        return sum_

    python, ours = twins(state, actuation, link.constraints, costs, "analytical")
    x, u = random_point(state, link.q0, actuation.nu)
    out, ref = evaluate(ours, x, u), evaluate(python, x, u)
    assert np.abs(ref["Luu"]).max() > 0.0 and np.abs(ref["Lxu"]).max() > 0.0
    assert_same(out, ref)


@pytest.mark.parametrize("backend", ["analytical", "pinocchio"])
@pytest.mark.parametrize("node", [0, 20, 39, 66])
def test_battobot_ocp_nodes_match_python(node: int, backend: str) -> None:
    """Nodes of a 2-step walk (double support, single support, the touchdowns 39 and 66 with
    their foot velocity costs), compiled model and residuals against the Python ones, off the
    guess."""
    robot = load("battobot", "complete")
    gait = Gait(speed=0.5, n_steps=2)
    python_problem = WalkingProblem(robot, gait, options=ModelOptions(compiled=False))
    compiled_problem = WalkingProblem(
        robot, gait, options=ModelOptions(compiled=True, backend=backend)
    )
    xs, us = python_problem.initial_guess()
    rng = np.random.default_rng(node)
    x = xs[node].copy()
    x[robot.model.nq :] = 0.2 * rng.standard_normal(robot.model.nv)
    u = us[node] + rng.standard_normal(len(us[node]))
    python = python_problem.running_models[node].differential
    ours = compiled_problem.running_models[node].differential
    assert isinstance(ours, compiled.DifferentialActionModelClosedLoopFwdDynamics)
    assert set(ours.costs.costs.todict()) == set(python.costs.costs.todict())
    assert_same(evaluate(ours, x, u), evaluate(python, x, u))


def test_wallaby_3d_loops_match_python() -> None:
    """16 3D closures between moving joints and both feet: the analytical back-end in C++."""
    robot = load("wallaby")
    model = robot.model
    state = crocoddyl.StateMultibody(model)
    actuation = ActuationModelJointSelection.from_joints(
        state, [model.getJointId(n) for n in robot.motor_joints]
    )
    feet = [KinematicConstraint.contact(model, f, q=robot.q0, kd=100.0) for f in robot.feet_frames]
    x_ref = np.concatenate([robot.q0, np.zeros(state.nv)])
    nu = actuation.nu

    def costs() -> crocoddyl.CostModelSum:
        out = crocoddyl.CostModelSum(state, nu)
        out.addCost(
            "x",
            crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelState(state, x_ref, nu)),
            1.0,
        )
        force = crocoddyl.ResidualModelContactForce(
            state, robot.feet_frame_ids[0], pin.Force(np.ones(6)), 6, nu
        )
        out.addCost("f", crocoddyl.CostModelResidual(state, force), 1e-4)
        return out

    python, ours = twins(state, actuation, feet + robot.closures, costs, "analytical")
    x, u = random_point(state, robot.q0, actuation.nu, seed=3)
    assert_same(evaluate(ours, x, u), evaluate(python, x, u))
    with pytest.raises(ValueError, match="3D closures"):
        compiled.DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, feet + robot.closures, python.costs, backend="pinocchio"
        )


def compiled_humanoid():
    """The compiled model of the loop-closure humanoid with force costs, and its linkage."""
    link = humanoid()
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, link.actuated)
    x_ref = np.concatenate([link.q0, np.zeros(state.nv)])
    dam = compiled.DifferentialActionModelClosedLoopFwdDynamics(
        state, actuation, link.constraints, force_costs(state, actuation.nu, x_ref)
    )
    return dam, link


def test_nodes_own_their_data_and_run_on_threads() -> None:
    """No data is shared: evaluating another node in between changes nothing, and a problem of
    compiled nodes solved on 2 threads gives the 1-thread solution."""
    dam, link = compiled_humanoid()
    state, actuation = dam.state, dam.actuation
    xa, ua = random_point(state, link.q0, actuation.nu, seed=1)
    xb, ub = random_point(state, link.q0, actuation.nu, seed=2)
    alone = evaluate(dam, xa, ua)
    da, db = dam.createData(), dam.createData()
    dam.calc(da, xa, ua)
    dam.calc(db, xb, ub)
    dam.calcDiff(db, xb, ub)
    dam.calcDiff(da, xa, ua)
    assert_same(
        {name: np.array(getattr(da, name)) for name in FIELDS}, {k: alone[k] for k in FIELDS}, 0.0
    )
    # In a fresh process: once a Python-derived Crocoddyl model exists (this test session
    # builds many), Crocoddyl keeps every problem on one thread.
    script = """
import crocoddyl
from parawalk.ocp import Gait, WalkingProblem
from parawalk.robots import load
robot = load("battobot", "complete")
for threads in (1, 2):
    wp = WalkingProblem(robot, Gait(speed=0.5, n_steps=2))
    wp.problem.nthreads = threads
    assert wp.problem.nthreads == threads, wp.problem.nthreads
    solver = crocoddyl.SolverFDDP(wp.problem)
    solver.solve(*wp.initial_guess(), 2)
    print(repr(solver.cost))
"""
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    one, two = (float(line) for line in run.stdout.split())
    assert two == pytest.approx(one, rel=1e-12)


def test_bad_input_is_refused() -> None:
    dam, link = compiled_humanoid()
    state, actuation = dam.state, dam.actuation
    data = dam.createData()
    x, u = random_point(state, link.q0, actuation.nu)
    with pytest.raises(ValueError, match="state x must be a vector of size"):
        dam.calc(data, x[:-1], u)
    with pytest.raises(ValueError, match="control u must be a vector of size"):
        dam.calc(data, x, u[:-1])
    x[3] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        dam.calc(data, x, u)
    with pytest.raises(ValueError, match="unknown derivative back-end"):
        compiled.DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, link.constraints, dam.costs, backend="autodiff"
        )
    with pytest.raises(ValueError, match="costs are built for nu"):
        compiled.DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, link.constraints, crocoddyl.CostModelSum(state, actuation.nu + 1)
        )
    solver_x = x.copy()  # inside a solve a NaN state gives a NaN cost, not an exception
    _native_calc = super(compiled.DifferentialActionModelClosedLoopFwdDynamics, dam).calc
    _native_calc(data, solver_x, u)
    assert np.isnan(data.cost)


@pytest.mark.parametrize("which", ["com_velocity", "fly_high"])
def test_residuals_match_python_and_finite_differences(which: str) -> None:
    """Under Crocoddyl's free and contact dynamics (the simplified model's), the compiled
    residuals equal the Python ones, and their cost gradients match central differences."""
    robot = load("battobot", "simplified")
    model = robot.model
    state = crocoddyl.StateMultibody(model)
    actuation = crocoddyl.ActuationModelFloatingBase(state)
    nu = actuation.nu
    fid = model.getFrameId(robot.feet_frames[0])
    rng = np.random.default_rng(4)
    q = pin.integrate(model, robot.q0, 0.1 * rng.standard_normal(model.nv))
    x = np.concatenate([q, rng.standard_normal(model.nv)])
    u = rng.standard_normal(nu)

    def residual(module):
        if which == "com_velocity":
            return module.ResidualModelCoMVelocity(state, np.array([0.5, 0.1, 0.0]), nu)
        return module.ResidualModelFlyHigh(state, fid, 75.0, nu, -0.03)

    contacts = crocoddyl.ContactModelMultiple(state, nu)
    right = model.getFrameId(robot.feet_frames[1])
    contacts.addContact(
        "right",
        crocoddyl.ContactModel6D(
            state, right, pin.SE3.Identity(), pin.ReferenceFrame.LOCAL, nu, np.array([0.0, 50.0])
        ),
    )
    for dynamics in ("free", "contact"):
        out = {}
        for module in (residuals, compiled):
            costs = crocoddyl.CostModelSum(state, nu)
            costs.addCost("r", crocoddyl.CostModelResidual(state, residual(module)), 1.0)
            dam = (
                crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs)
                if dynamics == "free"
                else crocoddyl.DifferentialActionModelContactFwdDynamics(
                    state, actuation, contacts, costs, 0.0, True
                )
            )
            data = dam.createData()
            dam.calc(data, x, u)
            dam.calcDiff(data, x, u)
            out[module.__name__] = (
                data.cost,
                data.Lx.copy(),
                np.array(data.costs.costs["r"].residual.r),
            )
            h = 1e-6

            def cost(x_, dam=dam, data=data):
                dam.calc(data, x_, u)
                return data.cost

            fd = np.array(
                [
                    (cost(state.integrate(x, h * e)) - cost(state.integrate(x, -h * e))) / (2 * h)
                    for e in np.eye(state.ndx)
                ]
            )
            assert rel_err(out[module.__name__][1], fd) <= 1e-6, (dynamics, module.__name__)
        python, ours = out[residuals.__name__], out[compiled.__name__]
        assert ours[0] == pytest.approx(python[0], rel=1e-12)
        np.testing.assert_allclose(ours[2], python[2], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(ours[1], python[1], rtol=0, atol=1e-9 * np.abs(python[1]).max())


@pytest.mark.parametrize("variant", ["simplified", "complete"])
def test_walking_problem_compiled_equals_python(variant: str) -> None:
    """A whole 2-step walking problem: the same costs and derivatives at every node, and the
    same first FDDP iterations, compiled or in Python."""
    robot = load("battobot", variant)
    gait = Gait(speed=0.5, n_steps=2)
    problems = [
        WalkingProblem(robot, gait, options=ModelOptions(compiled=c)) for c in (False, True)
    ]
    xs, us = problems[0].initial_guess()
    rng = np.random.default_rng(7)
    xs = [x.copy() for x in xs]
    for x in xs:
        x[robot.model.nq :] += 0.05 * rng.standard_normal(robot.model.nv)
    totals, gradients = [], []
    for wp in problems:
        totals.append(wp.problem.calc(xs, us))
        wp.problem.calcDiff(xs, us)
        gradients.append(
            np.concatenate(
                [d.Lx for d in wp.problem.runningDatas]
                + [d.Fx.ravel() for d in wp.problem.runningDatas]
            )
        )
    assert totals[1] == pytest.approx(totals[0], rel=1e-12)
    assert rel_err(gradients[1], gradients[0]) <= 1e-10
    costs = []
    for wp in problems:
        solver = crocoddyl.SolverFDDP(wp.problem)
        solver.solve(*wp.initial_guess(), 3)
        costs.append(solver.cost)
    assert costs[1] == pytest.approx(costs[0], rel=1e-8)
