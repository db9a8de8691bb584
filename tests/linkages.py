"""Small closed-loop models for the dynamics and OCP tests.

* :func:`spatial_four_bar`: an R-S-U-R linkage (like the biped's knee) whose rod is cut at a
  lock point and welded back by a 6D closure: 7 dofs, 6 independent rows, mobility 1.
* :func:`planar_four_bar`: a planar four-bar closed by a 6D weld: the out-of-plane rows of the
  weld are redundant (rank 3 of 6).
* :func:`humanoid`: Pinocchio's random humanoid with a 6D loop between its two knees (a virtual
  bar) and optional foot contacts (left 6D, right 3D), all holding at the returned ``q0``.

Each builder returns a :class:`Linkage` whose ``q0`` lies on the constraint manifold.
:func:`regularised_model` puts one into a Crocoddyl action model with regularisation costs (the
tiny OCPs of the tests and the dynamics benchmark); :func:`rel_err` and
:func:`assert_derivatives_match` compare derivatives with finite differences.
"""

from __future__ import annotations

from dataclasses import dataclass

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.dynamics import KinematicConstraint
from parawalk.ocp import ActuationModelJointSelection, DifferentialActionModelClosedLoopFwdDynamics

Y = np.array([0.0, 1.0, 0.0])


@dataclass
class Linkage:
    """A model, its constraints and a configuration on their manifold."""

    model: pin.Model
    constraints: list[KinematicConstraint]
    q0: np.ndarray
    actuated: list[int]  # velocity indices of the motors


def _body(
    model: pin.Model,
    parent: int,
    joint: pin.JointModel,
    placement: pin.SE3,
    name: str,
    mass: float,
    length: float,
) -> int:
    """Add a joint and a slender body of the given mass and length along its x axis."""
    jid = model.addJoint(parent, joint, placement, name)
    com = np.array([length / 2, 0.0, 0.0])
    inertia = pin.Inertia(
        mass,
        com,
        np.diag([1e-4 + mass * 1e-3, 1e-4 + mass * length**2 / 12, 1e-4 + mass * length**2 / 12]),
    )
    model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
    model.addFrame(pin.Frame(name + "_body", jid, pin.SE3.Identity(), pin.FrameType.BODY))
    return jid


def _frame_along_x(u: np.ndarray) -> np.ndarray:
    """A rotation whose x axis is the unit vector ``u``."""
    x = u / np.linalg.norm(u)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def _rot_y(angle: float) -> np.ndarray:
    return pin.utils.rotate("y", angle)


def _rot_z(angle: float) -> np.ndarray:
    return pin.utils.rotate("z", angle)


def _spatial_four_bar_geometry() -> tuple[float, float, pin.SE3, np.ndarray, float, np.ndarray]:
    """Crank and lever lengths, lever placement, crank tip, half rod length and rod frame of the
    spatial four-bar, closed at the neutral pose."""
    crank_len, lever_len = 0.05, 0.07
    lever_placement = pin.SE3(
        pin.utils.rotate("x", 0.3) @ _rot_z(0.4), np.array([0.0, 0.04, -0.18])
    )
    p_s = np.array([crank_len, 0.0, 0.0])
    rod = lever_placement.act(np.array([lever_len, 0.0, 0.0])) - p_s
    return crank_len, lever_len, lever_placement, p_s, np.linalg.norm(rod) / 2, _frame_along_x(rod)


def spatial_four_bar() -> Linkage:
    """R-S-U-R four-bar with non-parallel crank and lever axes, closed at the neutral pose."""
    model = pin.Model()
    model.name = "spatial_four_bar"
    # Joints are added depth first (each subtree contiguous), as Pinocchio's algorithms need.
    crank_len, lever_len, lever_placement, p_s, half, r_rod = _spatial_four_bar_geometry()
    r_rod_b = r_rod @ _rot_z(np.pi)
    crank = _body(model, 0, pin.JointModelRY(), pin.SE3.Identity(), "crank", 0.2, crank_len)
    rod_a = _body(model, crank, pin.JointModelSpherical(), pin.SE3(r_rod, p_s), "rod_a", 0.05, half)
    lever = _body(model, 0, pin.JointModelRY(), lever_placement, "lever", 0.3, lever_len)
    u1 = model.addJoint(
        lever,
        pin.JointModelRZ(),
        pin.SE3(lever_placement.rotation.T @ r_rod_b, np.array([lever_len, 0.0, 0.0])),
        "u_joint_z",
    )
    rod_b = _body(model, u1, pin.JointModelRY(), pin.SE3.Identity(), "rod_b", 0.05, half)
    model.addFrame(
        pin.Frame(
            "lock_a", rod_a, pin.SE3(np.eye(3), np.array([half, 0, 0])), pin.FrameType.OP_FRAME
        )
    )
    model.addFrame(
        pin.Frame(
            "lock_b", rod_b, pin.SE3(_rot_z(np.pi), np.array([half, 0, 0])), pin.FrameType.OP_FRAME
        )
    )
    loop = KinematicConstraint.closure(model, "lock_a", "lock_b", name="rod_lock")
    return Linkage(model, [loop], pin.neutral(model), [model.joints[crank].idx_v])


def planar_four_bar() -> Linkage:
    """Planar four-bar in the vertical xz plane closed by a 6D weld (redundant rows)."""
    model = pin.Model()
    model.name = "planar_four_bar"
    crank_len, lever_len = 0.1, 0.2
    b_pos, beta = np.array([0.3, 0.0, 0.0]), -1.2
    lever_placement = pin.SE3(_rot_y(beta), b_pos)
    p_c = np.array([crank_len, 0.0, 0.0])
    p_d = lever_placement.act(np.array([lever_len, 0.0, 0.0]))
    rod = p_d - p_c
    half = np.linalg.norm(rod) / 2
    gamma = np.arctan2(-rod[2], rod[0])
    crank = _body(model, 0, pin.JointModelRY(), pin.SE3.Identity(), "crank", 0.3, crank_len)
    coupler_a = _body(
        model, crank, pin.JointModelRY(), pin.SE3(_rot_y(gamma), p_c), "coupler_a", 0.1, half
    )
    lever = _body(model, 0, pin.JointModelRY(), lever_placement, "lever", 0.4, lever_len)
    coupler_b = _body(
        model,
        lever,
        pin.JointModelRY(),
        pin.SE3(_rot_y(gamma + np.pi - beta), np.array([lever_len, 0.0, 0.0])),
        "coupler_b",
        0.1,
        half,
    )
    model.addFrame(
        pin.Frame(
            "lock_a", coupler_a, pin.SE3(np.eye(3), np.array([half, 0, 0])), pin.FrameType.OP_FRAME
        )
    )
    model.addFrame(
        pin.Frame(
            "lock_b",
            coupler_b,
            pin.SE3(_rot_y(np.pi), np.array([half, 0, 0])),
            pin.FrameType.OP_FRAME,
        )
    )
    loop = KinematicConstraint.closure(model, "lock_a", "lock_b", name="coupler_lock")
    return Linkage(model, [loop], pin.neutral(model), [model.joints[crank].idx_v])


def humanoid(feet: bool = True, gains: tuple[float, float] = (3.0, 5.0)) -> Linkage:
    """Random humanoid, knees linked by a 6D loop, feet (left 6D, right 3D) on the ground.

    ``gains`` are the Baumgarte (Kp, Kd) of every constraint.
    """
    pin.seed(7)
    model = pin.buildSampleModelHumanoidRandom()
    model.name = "random_humanoid"
    names = {
        "left_sole": ("lleg6_joint", pin.SE3(np.eye(3), np.array([0.01, 0.0, -0.05]))),
        "right_sole": ("rleg6_joint", pin.SE3(np.eye(3), np.array([0.0, -0.01, -0.05]))),
        "left_knee_lock": (
            "lleg4_joint",
            pin.SE3(pin.utils.rotate("x", 0.4), np.array([0.02, 0.03, -0.1])),
        ),
        "right_knee_lock": ("rleg4_joint", pin.SE3(np.eye(3), np.zeros(3))),
    }
    for frame, (joint, placement) in names.items():
        model.addFrame(pin.Frame(frame, model.getJointId(joint), placement, pin.FrameType.OP_FRAME))
    rng = np.random.default_rng(3)
    q0 = pin.integrate(model, pin.neutral(model), 0.3 * rng.standard_normal(model.nv))
    kp, kd = gains
    constraints = [
        KinematicConstraint.closure(
            model, "left_knee_lock", "right_knee_lock", closed_at=q0, kp=kp, kd=kd, name="knee_bar"
        )
    ]
    if feet:
        constraints += [
            KinematicConstraint.contact(model, "left_sole", q=q0, kp=kp, kd=kd),
            KinematicConstraint.contact(model, "right_sole", q=q0, kind="3D", kp=kp, kd=kd),
        ]
    actuated = list(range(6, model.nv))
    return Linkage(model, constraints, q0, actuated)


def constraint_residual(
    model: pin.Model, constraints: list[KinematicConstraint], q: np.ndarray
) -> np.ndarray:
    """Stacked placement errors log6(1M2) (or 1p2 for 3D constraints) at ``q``."""
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    out = []
    for c in constraints:
        m12 = (data.oMi[c.joint1] * c.placement1).actInv(data.oMi[c.joint2] * c.placement2)
        out.append(pin.log6(m12).vector if c.size == 6 else m12.translation)
    return np.concatenate(out)


def project(
    model: pin.Model,
    constraints: list[KinematicConstraint],
    q: np.ndarray,
    tol: float = 1e-13,
    max_iter: int = 50,
) -> np.ndarray:
    """Gauss-Newton projection of ``q`` onto the constraint manifold.

    The Jacobian of the residual is taken by finite differences: this is test scaffolding.
    """
    q = q.copy()
    eps = 1e-7
    for _ in range(max_iter):
        r = constraint_residual(model, constraints, q)
        if np.abs(r).max() < tol:
            return q
        jac = np.column_stack(
            [
                (constraint_residual(model, constraints, pin.integrate(model, q, eps * e)) - r)
                / eps
                for e in np.eye(model.nv)
            ]
        )
        q = pin.integrate(model, q, -np.linalg.lstsq(jac, r, rcond=1e-10)[0])
    raise RuntimeError("projection onto the constraint manifold did not converge")


def spatial_four_bar_3d() -> Linkage:
    """The R-S-U-R of :func:`spatial_four_bar` with its spherical joint replaced by a 3D closure.

    The crank carries the frame ``crank_tip`` at the centre of the former spherical joint; the
    rod is one body hung from the lever's universal joint (the two halves of
    :func:`spatial_four_bar` welded together, same masses and inertias) with the frame
    ``rod_tip`` at its free end. The 3D closure ``ball`` keeps the two origins together: 4 dofs,
    3 independent rows, mobility 1. ``q0`` (neutral) is the pose of :func:`spatial_four_bar`'s
    neutral configuration.
    """
    model = pin.Model()
    model.name = "spatial_four_bar_3d"
    crank_len, lever_len, lever_placement, p_s, half, r_rod = _spatial_four_bar_geometry()
    crank = _body(model, 0, pin.JointModelRY(), pin.SE3.Identity(), "crank", 0.2, crank_len)
    lever = _body(model, 0, pin.JointModelRY(), lever_placement, "lever", 0.3, lever_len)
    u1 = model.addJoint(
        lever,
        pin.JointModelRZ(),
        pin.SE3(
            lever_placement.rotation.T @ r_rod @ _rot_z(np.pi), np.array([lever_len, 0.0, 0.0])
        ),
        "u_joint_z",
    )
    rod_b = _body(model, u1, pin.JointModelRY(), pin.SE3.Identity(), "rod", 0.05, half)
    # the crank-side half, placed where the 6D weld of spatial_four_bar holds it
    b_m_a = (
        pin.SE3(_rot_z(np.pi), np.array([half, 0.0, 0.0]))
        * pin.SE3(np.eye(3), np.array([half, 0.0, 0.0])).inverse()
    )
    half_a = pin.Inertia(
        0.05,
        np.array([half / 2, 0.0, 0.0]),
        np.diag([1e-4 + 0.05e-3, 1e-4 + 0.05 * half**2 / 12, 1e-4 + 0.05 * half**2 / 12]),
    )
    model.appendBodyToJoint(rod_b, b_m_a.act(half_a), pin.SE3.Identity())
    model.addFrame(pin.Frame("crank_tip", crank, pin.SE3(r_rod, p_s), pin.FrameType.OP_FRAME))
    model.addFrame(
        pin.Frame(
            "rod_tip", rod_b, pin.SE3(np.eye(3), np.array([2 * half, 0, 0])), pin.FrameType.OP_FRAME
        )
    )
    ball = KinematicConstraint.closure(model, "crank_tip", "rod_tip", kind="3D", name="ball")
    return Linkage(model, [ball], pin.neutral(model), [model.joints[crank].idx_v])


H_Q = 1e-5  # ddq is nonlinear in q: step balancing truncation and solver round-off
H_VTAU = 1e-2  # ddq is exactly quadratic in v and linear in tau: central differences are exact


def finite_differences(dyn, data, q: np.ndarray, v: np.ndarray, tau: np.ndarray):
    """Central differences of (ddq, lambda) in q (on the manifold, through pin.integrate), v and
    tau; ``data`` is left solved at (q, v, tau)."""
    model = dyn.model

    def solve(q_: np.ndarray, v_: np.ndarray, tau_: np.ndarray) -> np.ndarray:
        dyn.forward(data, q_, v_, tau_)
        return np.concatenate([data.ddq, data.lambda_c])

    eye = np.eye(model.nv)
    fd_q = np.column_stack(
        [
            (
                solve(pin.integrate(model, q, H_Q * e), v, tau)
                - solve(pin.integrate(model, q, -H_Q * e), v, tau)
            )
            / (2 * H_Q)
            for e in eye
        ]
    )
    fd_v = np.column_stack(
        [
            (solve(q, v + H_VTAU * e, tau) - solve(q, v - H_VTAU * e, tau)) / (2 * H_VTAU)
            for e in eye
        ]
    )
    fd_tau = np.column_stack(
        [
            (solve(q, v, tau + H_VTAU * e) - solve(q, v, tau - H_VTAU * e)) / (2 * H_VTAU)
            for e in eye
        ]
    )
    dyn.forward(data, q, v, tau)
    return fd_q, fd_v, fd_tau


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    """Relative error of ``a`` against ``b``."""
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-12))


def assert_derivatives_match(d, fds, nv: int, check_lambda: bool = True) -> None:
    """The derivatives ``d`` (of ``constrained_dynamics_derivatives``) within 1e-6 of the finite
    differences ``fds`` (of :func:`finite_differences`), block by block."""
    blocks = {
        "q": (d.ddq_dq, d.dlambda_dq),
        "v": (d.ddq_dv, d.dlambda_dv),
        "tau": (d.ddq_dtau, d.dlambda_dtau),
    }
    for (wrt, (dddq, dlam)), fd in zip(blocks.items(), fds, strict=True):
        assert rel_err(dddq, fd[:nv]) <= 1e-6, f"d ddq / d {wrt}"
        if check_lambda:
            assert rel_err(dlam, fd[nv:]) <= 1e-6, f"d lambda / d {wrt}"


def regularised_model(
    model: pin.Model,
    actuated: list[int],
    constraints: list,
    x_ref: np.ndarray,
    weight_x: float = 1.0,
    weight_u: float = 0.0,
    backend: str = "analytical",
    implementation: type = DifferentialActionModelClosedLoopFwdDynamics,
) -> DifferentialActionModelClosedLoopFwdDynamics:
    """The closed-loop action model of ``model`` with its ``constraints``, torques on the
    ``actuated`` velocity indices, and costs: the state toward ``x_ref`` (``weight_x``) and,
    when ``weight_u`` is not 0, the controls toward 0 (``implementation``: the model class,
    compiled by default)."""
    state = crocoddyl.StateMultibody(model)
    actuation = ActuationModelJointSelection(state, actuated)
    nu = actuation.nu
    costs = crocoddyl.CostModelSum(state, nu)
    costs.addCost(
        "x",
        crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelState(state, x_ref, nu)),
        weight_x,
    )
    if weight_u:
        costs.addCost(
            "u",
            crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(state, nu)),
            weight_u,
        )
    return implementation(state, actuation, constraints, costs, backend=backend)


def assert_action_model_matches_finite_differences(dam, x: np.ndarray, u: np.ndarray) -> None:
    """``calcDiff`` of a closed-loop action model within 1e-6 of central differences (step
    1e-5) of its ``calc`` at ``(x, u)``: Fx, Fu, Lx, Lu and the forces' derivatives."""
    state, nu, data = dam.state, dam.nu, dam.createData()

    def evaluate(x_: np.ndarray, u_: np.ndarray) -> np.ndarray:
        dam.calc(data, x_, u_)
        return np.concatenate([data.xout, [data.cost], data.lambda_c])

    h = 1e-5
    fd_x = np.column_stack(
        [
            (evaluate(state.integrate(x, h * e), u) - evaluate(state.integrate(x, -h * e), u))
            / (2 * h)
            for e in np.eye(state.ndx)
        ]
    )
    fd_u = np.column_stack(
        [(evaluate(x, u + h * e) - evaluate(x, u - h * e)) / (2 * h) for e in np.eye(nu)]
    )
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    nv = state.nv
    assert rel_err(data.Fx, fd_x[:nv]) <= 1e-6
    assert rel_err(np.reshape(data.Fu, (nv, nu)), fd_u[:nv]) <= 1e-6
    assert rel_err(data.Lx, fd_x[nv]) <= 1e-6
    assert rel_err(data.Lu, fd_u[nv]) <= 1e-6
    assert rel_err(data.dlambda_dx, fd_x[nv + 1 :]) <= 1e-6
    assert rel_err(data.dlambda_du, fd_u[nv + 1 :]) <= 1e-6


def transmission_finite_differences(robot, q: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """d(serial positions)/d(motor positions) at the closed ``q`` by central differences of the
    robot's closed-loop forward kinematics."""
    iq_s, iq_m = robot.q_index(robot.serial_joints), robot.q_index(robot.motor_joints)
    columns = []
    for k in range(len(iq_m)):
        motors = q[iq_m].copy()
        motors[k] += eps
        plus = robot.forward_kinematics(motors, q)[iq_s]
        motors[k] -= 2 * eps
        minus = robot.forward_kinematics(motors, q)[iq_s]
        columns.append((plus - minus) / (2 * eps))
    return np.column_stack(columns)
