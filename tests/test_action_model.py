"""The Crocoddyl differential action model of closed-loop dynamics and its actuation."""

from __future__ import annotations

from functools import cache

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest
from linkages import humanoid, project, regularised_model, rel_err, spatial_four_bar

from parawalk.dynamics import BACKENDS, KinematicConstraint
from parawalk.ocp import ActuationModelJointSelection, action_model, compiled
from parawalk.robots import DEFAULT_ROBOT, load

H = 1e-5
# the two implementations of the model: every test below runs on both
IMPLEMENTATIONS = {
    "compiled": compiled.DifferentialActionModelClosedLoopFwdDynamics,
    "python": action_model.DifferentialActionModelClosedLoopFwdDynamics,
}


def force_costs(
    state: crocoddyl.StateMultibody,
    nu: int,
    x_ref: np.ndarray,
    left: str = "left_sole",
    right: str = "right_sole",
) -> crocoddyl.CostModelSum:
    """State and control regularisation plus Crocoddyl's force-based residuals on both feet."""
    model = state.pinocchio
    lf, rf = model.getFrameId(left), model.getFrameId(right)
    costs = crocoddyl.CostModelSum(state, nu)

    def add(name, residual, weight, activation=None):
        cost = (
            crocoddyl.CostModelResidual(state, residual)
            if activation is None
            else crocoddyl.CostModelResidual(state, activation, residual)
        )
        costs.addCost(name, cost, weight)

    def barrier(lb, ub):
        return crocoddyl.ActivationModelQuadraticBarrier(crocoddyl.ActivationBounds(lb, ub))

    add("x", crocoddyl.ResidualModelState(state, x_ref, nu), 1.0)
    add("u", crocoddyl.ResidualModelControl(state, nu), 1e-2)
    add("com", crocoddyl.ResidualModelCoMPosition(state, np.zeros(3), nu), 1.0)
    add(
        "f_left",
        crocoddyl.ResidualModelContactForce(state, lf, pin.Force(np.arange(6.0)), 6, nu),
        1e-3,
    )
    add(
        "f_right",
        crocoddyl.ResidualModelContactForce(state, rf, pin.Force(np.ones(6)), 3, nu),
        1e-3,
    )
    cone = crocoddyl.FrictionCone(np.eye(3), 0.7, 4, False)
    add(
        "cone",
        crocoddyl.ResidualModelContactFrictionCone(state, rf, cone, nu),
        1e-2,
        barrier(cone.lb, cone.ub),
    )
    cop = crocoddyl.CoPSupport(np.eye(3), np.array([0.1, 0.05]))
    add(
        "cop",
        crocoddyl.ResidualModelContactCoPPosition(state, lf, cop, nu),
        1e-2,
        barrier(cop.lb, cop.ub),
    )
    wrench = crocoddyl.WrenchCone(np.eye(3), 0.7, np.array([0.1, 0.05]), 4, False)
    add(
        "wrench",
        crocoddyl.ResidualModelContactWrenchCone(state, lf, wrench, nu),
        1e-2,
        barrier(wrench.lb, wrench.ub),
    )
    return costs


def random_point(state: crocoddyl.StateMultibody, q0: np.ndarray, nu: int, seed: int = 5):
    rng = np.random.default_rng(seed)
    model = state.pinocchio
    q = pin.integrate(model, q0, 0.03 * rng.standard_normal(model.nv))
    return np.concatenate([q, rng.standard_normal(model.nv)]), rng.standard_normal(nu)


def finite_differences(dam, data, x, u):
    """Central differences of xout, cost and the stacked forces in (dx, u)."""
    state = dam.state

    def evaluate(x_, u_):
        dam.calc(data, x_, u_)
        return np.concatenate([data.xout, [data.cost], data.lambda_c])

    cols_x = [
        (evaluate(state.integrate(x, H * e), u) - evaluate(state.integrate(x, -H * e), u)) / (2 * H)
        for e in np.eye(state.ndx)
    ]
    cols_u = [(evaluate(x, u + H * e) - evaluate(x, u - H * e)) / (2 * H) for e in np.eye(dam.nu)]
    return np.column_stack(cols_x), np.column_stack(cols_u)


# ----- equivalence with Crocoddyl on contacts only -----------------------------------------------


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
@pytest.mark.parametrize("backend", BACKENDS)
def test_matches_crocoddyl_contact_dynamics(backend: str, implementation: str) -> None:
    """Feet only (6D left, 3D right, Kp and Kd): same results as Crocoddyl's own DAM."""
    link = humanoid()
    feet = link.constraints[1:]
    state = crocoddyl.StateMultibody(link.model)
    actuation = crocoddyl.ActuationModelFloatingBase(state)
    nu = actuation.nu
    x_ref = np.concatenate([link.q0, np.zeros(state.nv)])
    contacts = crocoddyl.ContactModelMultiple(state, nu)
    for c in feet:
        fid = link.model.getFrameId(c.frame1)
        gains = np.array([c.kp, c.kd])
        contacts.addContact(
            c.name,
            crocoddyl.ContactModel6D(state, fid, c.placement2, pin.ReferenceFrame.LOCAL, nu, gains)
            if c.size == 6
            else crocoddyl.ContactModel3D(
                state, fid, c.placement2.translation, pin.ReferenceFrame.LOCAL, nu, gains
            ),
        )
    reference = crocoddyl.DifferentialActionModelContactFwdDynamics(
        state, actuation, contacts, force_costs(state, nu, x_ref), 0.0, True
    )
    dam = IMPLEMENTATIONS[implementation](
        state, actuation, feet, force_costs(state, nu, x_ref), backend=backend
    )
    x, u = random_point(state, link.q0, nu)
    ref_data, data = reference.createData(), dam.createData()
    for model, d in ((reference, ref_data), (dam, data)):
        model.calc(d, x, u)
        model.calcDiff(d, x, u)
    for name in ("xout", "Fx", "Fu", "Lx", "Lu", "Lxx", "Lxu", "Luu"):
        ours, theirs = getattr(data, name), getattr(ref_data, name)
        np.testing.assert_allclose(
            ours, theirs, rtol=0, atol=1e-10 * max(1, np.abs(theirs).max()), err_msg=name
        )
    assert data.cost == pytest.approx(ref_data.cost, rel=1e-10)
    for c in feet:
        ours, theirs = data.contacts.contacts[c.name], ref_data.multibody.contacts.contacts[c.name]
        for name in ("df_dx", "df_du"):
            a, b = getattr(ours, name), getattr(theirs, name)
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(b).max(), err_msg=name)
        np.testing.assert_allclose(
            ours.f.vector, theirs.f.vector, rtol=0, atol=1e-10 * np.abs(theirs.f.vector).max()
        )
        np.testing.assert_allclose(dam.force(data, c.name), ours.f.vector[: c.size])


# ----- derivatives of the model with loops ------------------------------------------------------


@cache
def biped_model(support: str, backend: str, implementation: str = "compiled"):
    robot = load(DEFAULT_ROBOT, variant="complete")
    model = robot.model
    state = crocoddyl.StateMultibody(model)
    motors = [model.getJointId(n) for n in robot.motor_joints]
    actuation = ActuationModelJointSelection.from_joints(state, motors)
    feet = [KinematicConstraint.contact(model, f, q=robot.q0, kd=100.0) for f in robot.feet_frames][
        : {"double": 2, "single": 1}[support]
    ]
    x_ref = np.concatenate([robot.q0, np.zeros(state.nv)])
    costs = crocoddyl.CostModelSum(state, actuation.nu)
    costs.addCost(
        "x",
        crocoddyl.CostModelResidual(
            state, crocoddyl.ResidualModelState(state, x_ref, actuation.nu)
        ),
        1.0,
    )
    costs.addCost(
        "f",
        crocoddyl.CostModelResidual(
            state,
            crocoddyl.ResidualModelContactForce(
                state,
                model.getFrameId(robot.feet_frames[0]),
                pin.Force(np.ones(6)),
                6,
                actuation.nu,
            ),
        ),
        1e-4,
    )
    dam = IMPLEMENTATIONS[implementation](
        state, actuation, feet + robot.closures, costs, backend=backend
    )
    return dam, robot.q0


def humanoid_model(backend: str, implementation: str = "compiled"):
    link = humanoid()
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, link.actuated)
    x_ref = np.concatenate([link.q0, np.zeros(state.nv)])
    dam = IMPLEMENTATIONS[implementation](
        state, actuation, link.constraints, force_costs(state, actuation.nu, x_ref), backend=backend
    )
    return dam, link.q0


MODELS = {
    "humanoid_loop_feet": humanoid_model,
    "biped_double_support": lambda b, i="compiled": biped_model("double", b, i),
    "biped_single_support": lambda b, i="compiled": biped_model("single", b, i),
}


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", MODELS)
def test_dam_derivatives_match_finite_differences(
    name: str, backend: str, implementation: str
) -> None:
    """Fx, Fu, Lx, Lu (force costs included) and the force derivatives against FD."""
    dam, q0 = MODELS[name](backend, implementation)
    data = dam.createData()
    x, u = random_point(dam.state, q0, dam.nu)
    fd_x, fd_u = finite_differences(dam, data, x, u)
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    nv = dam.state.nv
    assert rel_err(data.Fx, fd_x[:nv]) <= 1e-6
    assert rel_err(data.Fu, fd_u[:nv]) <= 1e-6
    assert rel_err(data.Lx, fd_x[nv]) <= 1e-6
    assert rel_err(data.Lu, fd_u[nv]) <= 1e-6
    assert rel_err(data.dlambda_dx, fd_x[nv + 1 :]) <= 1e-6
    assert rel_err(data.dlambda_du, fd_u[nv + 1 :]) <= 1e-6


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_contact_force_residual_on_closed_loop_model(implementation: str) -> None:
    """Crocoddyl's ResidualModelContactForce reads the forces solved with the loop closed."""
    link = humanoid()
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, link.actuated)
    fref = pin.Force(np.array([1.0, -2.0, 30.0, 0.1, 0.2, 0.3]))
    costs = crocoddyl.CostModelSum(state, actuation.nu)
    residual = crocoddyl.ResidualModelContactForce(
        state, link.model.getFrameId("left_sole"), fref, 6, actuation.nu
    )
    costs.addCost("f", crocoddyl.CostModelResidual(state, residual), 2.0)
    dam = IMPLEMENTATIONS[implementation](state, actuation, link.constraints, costs)
    data = dam.createData()
    x, u = random_point(state, link.q0, actuation.nu)
    dam.calc(data, x, u)
    force = dam.force(data, "left_sole")
    assert data.cost == pytest.approx(np.sum((force - fref.vector) ** 2), rel=1e-12)
    fd_x, fd_u = finite_differences(dam, data, x, u)
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    assert rel_err(data.Lx, fd_x[state.nv]) <= 1e-6
    assert rel_err(data.Lu, fd_u[state.nv]) <= 1e-6


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_terminal_node_evaluates_costs_only(implementation: str) -> None:
    dam, q0 = humanoid_model("analytical", implementation)
    data = dam.createData()
    x, u = random_point(dam.state, q0, dam.nu)
    dam.calc(data, x)
    dam.calcDiff(data, x)
    state_cost = data.costs.costs["x"].cost
    assert state_cost > 0.0
    assert np.all(data.xout == 0.0)
    assert np.linalg.norm(data.Lx) > 0.0


# ----- a tiny optimal control problem ------------------------------------------------------------


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
@pytest.mark.parametrize("backend", BACKENDS)
def test_tiny_ocp_holds_the_four_bar(backend: str, implementation: str) -> None:
    """FDDP finds the crank torque that holds the spatial four-bar against gravity."""
    link = spatial_four_bar()
    model = link.model
    q_hold = project(
        model, link.constraints, pin.integrate(model, link.q0, 0.2 * np.ones(model.nv))
    )
    x_hold = np.concatenate([q_hold, np.zeros(model.nv)])

    def node(weight_u: float, dt: float) -> crocoddyl.IntegratedActionModelEuler:
        dam = regularised_model(
            model,
            link.actuated,
            link.constraints,
            x_hold,
            10.0,
            weight_u,
            backend,
            IMPLEMENTATIONS[implementation],
        )
        return crocoddyl.IntegratedActionModelEuler(dam, dt)

    horizon = 10
    problem = crocoddyl.ShootingProblem(x_hold, [node(1e-4, 0.02)] * horizon, node(0.0, 0.0))
    solver = crocoddyl.SolverFDDP(problem)
    xs = [x_hold] * (horizon + 1)
    us = [np.zeros(len(link.actuated))] * horizon
    initial_cost = problem.calc(problem.rollout(us), us)
    assert solver.solve(xs, us, 50)
    assert solver.cost < 1e-2 * initial_cost
    # the optimal first torque is close to the quasi-static one
    quasi_static = problem.quasiStatic([x_hold] * horizon)  # keep the returned vector alive
    assert solver.us[0] == pytest.approx(np.array(quasi_static[0]), rel=0.1)


def four_bar_model(backend: str, implementation: str = "compiled"):
    link = spatial_four_bar()
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, link.actuated)
    dam = IMPLEMENTATIONS[implementation](
        state,
        actuation,
        link.constraints,
        crocoddyl.CostModelSum(state, actuation.nu),
        backend=backend,
    )
    return dam, link.q0


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", ["four_bar", "biped_double_support"])
def test_quasi_static_control_cancels_accelerations(
    name: str, backend: str, implementation: str
) -> None:
    """Also on the over-actuated biped in double support (internal-force controls exist): the
    controls are the minimum-norm ones, with nothing along the controls that only load the
    loops (the null space of ``Fu``)."""
    builder = four_bar_model if name == "four_bar" else MODELS[name]
    dam, q0 = builder(backend, implementation)
    data = dam.createData()
    x = np.concatenate([q0, np.zeros(dam.state.nv)])
    u = dam.quasiStatic(data, x)
    dam.calc(data, x, u)
    assert np.abs(data.xout).max() < 1e-8
    dam.calcDiff(data, x, u)
    fu = np.reshape(data.Fu, (dam.state.nv, dam.nu))
    _, sv, vt = np.linalg.svd(fu)
    rank = int((sv > 1e-8 * sv[0]).sum())
    internal = vt[rank:]  # controls that move nothing: none on the four-bar, some on the biped
    assert (len(internal) > 0) == (name == "biped_double_support")
    assert np.abs(internal @ u).max(initial=0.0) < 1e-6 * max(1.0, np.abs(u).max())


# ----- bad input and actuation --------------------------------------------------------------------


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_bad_inputs_are_rejected(implementation: str) -> None:
    dam, q0 = humanoid_model("analytical", implementation)
    data = dam.createData()
    x, u = random_point(dam.state, q0, dam.nu)
    bad_x, bad_u = x.copy(), u.copy()
    bad_x[3], bad_u[0] = np.inf, np.nan
    with pytest.raises(ValueError, match=r"state x has non-finite entries at indices \[3\]"):
        dam.calc(data, bad_x, u)
    with pytest.raises(ValueError, match=r"control u has non-finite entries at indices \[0\]"):
        dam.calc(data, x, bad_u)
    with pytest.raises(ValueError, match="control u must be a vector of size"):
        dam.calc(data, x, u[:-1])
    state, actuation = dam.state, dam.actuation
    with pytest.raises(ValueError, match="unknown derivative back-end"):
        IMPLEMENTATIONS[implementation](state, actuation, [], dam.costs, backend="numdiff")
    with pytest.raises(ValueError, match="costs are built for nu"):
        IMPLEMENTATIONS[implementation](state, actuation, [], crocoddyl.CostModelSum(state, 3))


def test_joint_selection_actuation() -> None:
    link = humanoid(feet=False)
    state = crocoddyl.StateMultibody(link.model)
    actuation = ActuationModelJointSelection(state, [7, 6, 20])
    data = actuation.createData()
    x = np.zeros(state.nx)
    actuation.calc(data, x, np.array([1.0, 2.0, 3.0]))
    expected = np.zeros(state.nv)
    expected[[7, 6, 20]] = [1.0, 2.0, 3.0]
    np.testing.assert_array_equal(data.tau, expected)
    actuation.calcDiff(data, x, np.zeros(3))
    np.testing.assert_array_equal(data.dtau_du @ np.array([1.0, 2.0, 3.0]), expected)
    np.testing.assert_array_equal(data.dtau_dx, 0.0)
    actuation.commands(data, x, expected)
    np.testing.assert_array_equal(data.u, [1.0, 2.0, 3.0])
    by_joint = ActuationModelJointSelection.from_joints(
        state, [link.model.getJointId("lleg2_joint"), link.model.getJointId("rleg1_joint")]
    )
    assert by_joint.v_indices.tolist() == [7, 12]
    with pytest.raises(ValueError, match="must lie in"):
        ActuationModelJointSelection(state, [state.nv])
    with pytest.raises(ValueError, match="repeated"):
        ActuationModelJointSelection(state, [6, 6])
    with pytest.raises(ValueError, match="not a moving joint"):
        ActuationModelJointSelection.from_joints(state, [0])
