"""Closed-loop constrained dynamics and its two derivative back-ends.

Every back-end is checked against central finite differences of the forward solve (q moved on
its manifold with pinocchio.integrate) and against the other back-end, on and off the constraint
manifold, with non-zero velocity. Force derivatives are checked where the constraint rows are
independent; on the redundant planar four-bar only the accelerations are unique.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pinocchio as pin
import pytest
from linkages import (
    Linkage,
    assert_derivatives_match,
    finite_differences,
    humanoid,
    planar_four_bar,
    project,
    rel_err,
    spatial_four_bar,
)

from parawalk.dynamics import (
    BACKENDS,
    ClosedLoopDynamics,
    KinematicConstraint,
    constrained_dynamics_derivatives,
)
from parawalk.robots import DEFAULT_ROBOT, load


def _biped(support: str) -> Linkage:
    robot = load(DEFAULT_ROBOT, variant="complete")
    feet = [
        KinematicConstraint.contact(robot.model, f, q=robot.q0, kd=100.0) for f in robot.feet_frames
    ]
    feet = {"double": feet, "single": feet[:1], "flight": []}[support]
    motors = [robot.model.joints[robot.model.getJointId(n)].idx_v for n in robot.motor_joints]
    return Linkage(
        robot.model,
        feet
        + [KinematicConstraint.from_rigid_constraint_model(robot.model, c) for c in robot.closures],
        robot.q0,
        motors,
    )


CASES = {
    "spatial_four_bar": (spatial_four_bar, True),
    "planar_four_bar": (planar_four_bar, False),  # redundant rows: rank 3 of 6
    "humanoid_loop_feet": (humanoid, True),
    "humanoid_loop": (lambda: humanoid(feet=False), True),
    "biped_double_support": (lambda: _biped("double"), True),
    "biped_single_support": (lambda: _biped("single"), True),
    "biped_flight": (lambda: _biped("flight"), True),
}
STATES = ("on_manifold", "off_manifold")


@cache
def linkage(case: str) -> Linkage:
    return CASES[case][0]()


@cache
def problem(case: str, state: str):
    """Dynamics, state and torques of one test point, and the finite-difference derivatives."""
    link = linkage(case)
    model = link.model
    rng = np.random.default_rng(11)
    if state == "on_manifold":
        q = link.q0
        if model.name.endswith("four_bar"):  # move away from the symmetric neutral pose
            q = project(
                model,
                link.constraints,
                pin.integrate(model, link.q0, 0.3 * rng.standard_normal(model.nv)),
            )
    else:
        q = pin.integrate(model, link.q0, 0.02 * rng.standard_normal(model.nv))
    v = rng.standard_normal(model.nv)
    tau = rng.standard_normal(model.nv)
    dyn = ClosedLoopDynamics(model, link.constraints)
    data = dyn.createData()

    return dyn, data, q, v, tau, finite_differences(dyn, data, q, v, tau)


def derivatives(case: str, state: str, backend: str):
    dyn, data, q, v, tau, _ = problem(case, state)
    dyn.forward(data, q, v, tau)
    return constrained_dynamics_derivatives(dyn, data, q, v, backend)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("state", STATES)
@pytest.mark.parametrize("case", CASES)
def test_derivatives_match_finite_differences(case: str, state: str, backend: str) -> None:
    dyn, _, _, _, _, fds = problem(case, state)
    d = derivatives(case, state, backend)
    assert_derivatives_match(d, fds, dyn.model.nv, check_lambda=CASES[case][1])


@pytest.mark.parametrize("state", STATES)
@pytest.mark.parametrize("case", CASES)
def test_backends_agree(case: str, state: str) -> None:
    a = derivatives(case, state, "analytical")
    b = derivatives(case, state, "pinocchio")
    names = ["ddq_dq", "ddq_dv", "ddq_dtau"]
    if CASES[case][1]:
        names += ["dlambda_dq", "dlambda_dv", "dlambda_dtau"]
    for name in names:
        assert rel_err(getattr(a, name), getattr(b, name)) <= 1e-8, name


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("case", CASES)
def test_ddq_dtau_is_projected_inverse_mass(case: str, backend: str) -> None:
    """d ddq / d tau = M^-1 - M^-1 J^T (J M^-1 J^T)^+ J M^-1, the top-left block of K^-1."""
    dyn, data, q, _, _, _ = problem(case, "off_manifold")
    d = derivatives(case, "off_manifold", backend)
    model = dyn.model
    minv = pin.computeMinverse(model, model.createData(), q)
    jac = pin.getConstraintsJacobian(model, data.pinocchio, dyn.rigid_models, data.constraint_datas)
    x = minv @ jac.T
    expected = minv - x @ np.linalg.pinv(jac @ x, rcond=1e-10) @ x.T
    assert rel_err(d.ddq_dtau, expected) <= 1e-8


def test_forward_satisfies_the_kkt_system() -> None:
    """M ddq + b = tau + J^T lambda and the constraint rows J ddq = -gamma hold at the solution."""
    dyn, data, q, v, tau, _ = problem("humanoid_loop_feet", "off_manifold")
    model = dyn.model
    dyn.forward(data, q, v, tau)
    check = model.createData()
    pin.computeAllTerms(model, check, q, v)
    mass = np.triu(check.M) + np.triu(check.M, 1).T
    jac = pin.getConstraintsJacobian(model, data.pinocchio, dyn.rigid_models, data.constraint_datas)
    residual = mass @ data.ddq + check.nle - tau - jac.T @ data.lambda_c
    assert np.abs(residual).max() <= 1e-9 * np.abs(tau).max()
    assert dyn.force(data, "knee_bar").shape == (6,)
    assert dyn.force(data, "right_sole").shape == (3,)


def test_redundant_rows_give_finite_solution() -> None:
    """The planar four-bar welded in 6D has rank-3 rows: the proximal solve stays finite."""
    dyn, data, q, v, tau, _ = problem("planar_four_bar", "off_manifold")
    dyn.forward(data, q, v, tau)
    jac = pin.getConstraintsJacobian(
        dyn.model, data.pinocchio, dyn.rigid_models, data.constraint_datas
    )
    assert np.linalg.matrix_rank(jac, tol=1e-9) == 3
    assert np.all(np.isfinite(data.ddq)) and np.all(np.isfinite(data.lambda_c))


# ----- bad input --------------------------------------------------------------------------------


def test_closure_on_one_joint_is_rejected() -> None:
    model = spatial_four_bar().model
    with pytest.raises(ValueError, match=r"'lock_a' and 'rod_a_body' are both on joint 'rod_a'"):
        KinematicConstraint.closure(model, "lock_a", "rod_a_body")


@pytest.mark.parametrize("frames", [("lock_a", "no_such_frame"), ("nope", "lock_b")])
def test_unknown_frames_are_rejected(frames: tuple[str, str]) -> None:
    model = spatial_four_bar().model
    missing = frames[0] if frames[0] == "nope" else frames[1]
    with pytest.raises(ValueError, match=f"unknown frame '{missing}'"):
        KinematicConstraint.closure(model, *frames)
    with pytest.raises(ValueError, match=f"unknown frame '{missing}'"):
        KinematicConstraint.contact(model, missing, q=pin.neutral(model))


@pytest.mark.parametrize("name", ["q", "v", "tau"])
def test_non_finite_inputs_are_rejected(name: str) -> None:
    link = linkage("spatial_four_bar")
    dyn = ClosedLoopDynamics(link.model, link.constraints)
    args = {"q": link.q0.copy(), "v": np.zeros(link.model.nv), "tau": np.zeros(link.model.nv)}
    args[name][1] = np.nan
    with pytest.raises(ValueError, match=rf"{name} has non-finite entries at indices \[1\]"):
        dyn.forward(dyn.createData(), **args)


def test_derivatives_are_refused_off_the_last_solved_state() -> None:
    """The derivatives read what the last solve left: another state, or none, is refused, as
    are inputs of the wrong size or not finite."""
    link = linkage("spatial_four_bar")
    dyn = ClosedLoopDynamics(link.model, link.constraints)
    data = dyn.createData()
    q, v = link.q0.copy(), np.zeros(link.model.nv)
    with pytest.raises(ValueError, match="at the last solved state"):
        constrained_dynamics_derivatives(dyn, data, q, v)  # nothing solved yet
    dyn.forward(data, q, v, np.zeros(link.model.nv))
    constrained_dynamics_derivatives(dyn, data, q, v)
    with pytest.raises(ValueError, match="at the last solved state"):
        constrained_dynamics_derivatives(dyn, data, q, v + 0.1)
    with pytest.raises(ValueError, match="v must be a vector of size"):
        constrained_dynamics_derivatives(dyn, data, q, v[:-1])
    bad = q.copy()
    bad[0] = np.nan
    with pytest.raises(ValueError, match=r"q has non-finite entries at indices \[0\]"):
        constrained_dynamics_derivatives(dyn, data, bad, v)


def test_constraint_description_errors() -> None:
    link = linkage("spatial_four_bar")
    model = link.model
    loop = link.constraints[0]
    with pytest.raises(ValueError, match="names must be unique"):
        ClosedLoopDynamics(model, [loop, loop])
    with pytest.raises(ValueError, match="kind must be one of"):
        KinematicConstraint.closure(model, "lock_a", "lock_b", kind="2D")
    with pytest.raises(ValueError, match="is not a joint of model"):
        ClosedLoopDynamics(
            model, [KinematicConstraint("far", joint1=99, placement1=pin.SE3.Identity())]
        )
    with pytest.raises(ValueError, match="kp must be finite"):
        KinematicConstraint.closure(model, "lock_a", "lock_b", kp=np.inf)
    with pytest.raises(ValueError, match="unknown derivative back-end"):
        data = ClosedLoopDynamics(model, [loop]).createData()
        constrained_dynamics_derivatives(
            ClosedLoopDynamics(model, [loop]), data, link.q0, np.zeros(model.nv), "numdiff"
        )


def test_joints_out_of_depth_first_order_are_rejected() -> None:
    model = pin.Model()
    for name, parent in (("a", 0), ("b", 0), ("c", 1)):
        model.addJoint(parent, pin.JointModelRY(), pin.SE3.Identity(), name)
    with pytest.raises(ValueError, match="not in depth-first order: joint 'c' follows 'b'"):
        ClosedLoopDynamics(model, [])


def test_rigid_constraint_model_round_trip() -> None:
    """robot.closures-style Pinocchio constraints are accepted and keep name and gains."""
    link = linkage("humanoid_loop_feet")
    rcms = [c.rigid_constraint_model(link.model) for c in link.constraints]
    back = ClosedLoopDynamics(link.model, rcms).constraints
    for orig, conv in zip(link.constraints, back, strict=True):
        assert (conv.name, conv.kind, conv.kp, conv.kd, conv.frame1) == (
            orig.name,
            orig.kind,
            orig.kp,
            orig.kd,
            orig.frame1,
        )
        assert conv.placement2.isApprox(orig.placement2)


@pytest.mark.parametrize("backend", BACKENDS)
def test_without_constraints_reduces_to_aba(backend: str) -> None:
    link = linkage("humanoid_loop")
    model = link.model
    dyn = ClosedLoopDynamics(model, [])
    data = dyn.createData()
    rng = np.random.default_rng(2)
    q, v, tau = link.q0, rng.standard_normal(model.nv), rng.standard_normal(model.nv)
    dyn.forward(data, q, v, tau)
    d = constrained_dynamics_derivatives(dyn, data, q, v, backend)
    aba = model.createData()
    pin.computeABADerivatives(model, aba, q, v, tau)
    np.testing.assert_allclose(data.ddq, pin.aba(model, model.createData(), q, v, tau), atol=1e-10)
    assert rel_err(d.ddq_dq, aba.ddq_dq) <= 1e-10
    assert rel_err(d.ddq_dv, aba.ddq_dv) <= 1e-10
    assert rel_err(d.ddq_dtau, pin.computeMinverse(model, model.createData(), q)) <= 1e-10
    assert d.dlambda_dq.shape == (0, model.nv)
