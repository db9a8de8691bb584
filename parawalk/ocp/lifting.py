"""Lift a simplified-model trajectory onto the complete model (paper eq. 21).

The simplified model has fictive actuators on the serial joints; the real robot drives them
through linkages. To know the motor torques (and whether the motion is feasible at all), each
time step ``t`` solves a 1-step OCP on the complete model, from the lifted state ``x_t``:

    min_u  w_v |v_s(t+1) - v_s*(t+1)|^2 + w_q |q_s(t+1) - q_s*(t+1)|^2 + w_f sum |f - f*(t)|^2
    s.t.   x(t+1) = f_t(x_t, u)   (closed-loop dynamics with the contacts of node t)

where ``_s`` is the serial part of the state (free-flyer and the 12 serial joints) and ``*``
the simplified solution. By default only the serial velocities are weighted (1e10), as in the
authors' runs: with the same Euler scheme on both models, matching the velocities matches the
positions too. The loop part of the state and the motor torques come out of it.

:func:`lift` also reports where the lifted motion leaves the complete model's feasible set and
by how much: serial configurations the linkages cannot reach (:class:`ClosureError` from the
closed-loop inverse kinematics), the reduction ratio of the linkages with dead centres (the
robot's spec lists them: BattoBot's knee four-bar, whose ratio grows without bound toward the
singularity of the extended leg), motor torques beyond their limits, motor
positions beyond their range, and the tracking error of the lifted motion. The lifted motion
itself is a :class:`~parawalk.gaits.ReferenceGait` of the complete model
(:attr:`LiftingResult.gait`).

Example::

    lifted = lift(load("battobot", "complete"), simplified_gait)
    print(lifted.report())
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.gaits import ReferenceGait
from parawalk.gaits.feasibility import Feasibility
from parawalk.ocp.fddp import limit_blas_threads, openmp_threads
from parawalk.robots import ClosureError, Robot

FORCE_WEIGHT = 1e-3
VELOCITY_WEIGHT = 1e10
POSITION_WEIGHT = 0.0
LIFT_TH_STOP = 1e-12
LIFT_MAX_ITER = 100
#: what a lifted gait keeps of its source's metadata: the robot and the walk's timing
LIFTED_METADATA = ("robot", "speed", "dt", "n_nodes", "step_timing", "gait", "robot_cfg")
# Reduction ratio above which a linkage with dead centres counts as near its singularity.
SINGULAR_RATIO = 5.0


@dataclass(frozen=True)
class RangeViolation:
    """A node whose serial configuration a linkage cannot reach: the joint the linkage drives,
    its value there, the edge of the feasible range on the way from the last reachable node, and
    how far past it the node lies (rad)."""

    node: int
    joint: str
    value: float
    limit: float
    excess: float

    def __str__(self) -> str:
        return (
            f"node {self.node}: {self.joint} at {self.value:.3f} rad, {self.excess:.3f} rad past "
            f"the linkage's range (edge at {self.limit:.3f})"
        )


def range_violation(
    robot: Robot,
    node: int,
    reachable: np.ndarray,
    target: np.ndarray,
    q_guess: np.ndarray,
    open_closures: tuple[str, ...],
    tol: float = 1e-5,
) -> list[RangeViolation]:
    """Where a serial configuration ``target`` leaves the linkages' range: bisection on the
    segment from a reachable serial configuration, then, for each serial joint of the open
    linkages, its value at ``target``, at the edge, and the difference."""
    lo, hi, q = 0.0, 1.0, q_guess
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        try:
            q = robot.inverse_kinematics(reachable + mid * (target - reachable), q)
            lo = mid
        except ClosureError:
            hi = mid
    edge = reachable + lo * (target - reachable)
    joints = [j for c in open_closures for j in robot.linkage_joints(c)]
    out = []
    for j in dict.fromkeys(joints):
        i = robot.serial_joints.index(j)
        excess = abs(float(target[i] - edge[i]))
        if excess > 0.0:
            out.append(RangeViolation(node, j, float(target[i]), float(edge[i]), excess))
    return out


@dataclass
class LiftingResult:
    """A lifted trajectory and its feasibility on the complete model.

    Attributes:
        xs: (N+1, nx) complete-model states (up to the last lifted node).
        us: (N, nu) motor torques.
        lifted_nodes: number of intervals lifted (N if the whole trajectory was).
        n_intervals: N, the number of intervals of the simplified trajectory.
        serial_q_error, serial_v_error: (N+1,) max abs error of the serial joints (rad, rad/s).
        unreachable: nodes whose simplified serial configuration has no closed configuration
            of the linkages, with the message of the failure.
        range_violations: for each unreachable node, where the motion leaves the linkage's
            feasible range: :class:`RangeViolation` per serial joint of the open linkages.
        linkage_ratio: (N+1, L) reduction ratios of the simplified serial configurations, as
            :func:`linkage_ratios` (BattoBot: left and right knee; nan where unreachable).
        torque_ratio: (N, nu) |motor torque| / limit.
        motor_position_excess: largest excursion of a motor beyond its range (rad).
        solver_failures: intervals whose 1-step OCP did not converge.
        solve_time: wall-clock seconds.
        tolerance: serial tracking error (rad) above which the lifted motion does not count as
            reproducing the simplified one.
        range_violations: where the unreachable nodes leave the linkages' range.
        gait: the lifted motion on the complete model, with the foot wrenches of its one-step
            solutions and the simplified motion's contacts, marked with :attr:`reasons`
            (``metadata["feasibility"]``, see :mod:`parawalk.gaits.feasibility`); ``None`` when
            no interval lifted.
        linkage_names: the linkages with dead centres whose ratios ``linkage_ratio`` holds.
    """

    xs: np.ndarray
    us: np.ndarray
    lifted_nodes: int
    n_intervals: int
    serial_q_error: np.ndarray
    serial_v_error: np.ndarray
    unreachable: list[tuple[int, str]]
    linkage_ratio: np.ndarray
    torque_ratio: np.ndarray
    motor_position_excess: float
    solver_failures: list[int] = field(default_factory=list)
    solve_time: float = 0.0
    tolerance: float = 1e-3
    range_violations: list[RangeViolation] = field(default_factory=list)
    gait: ReferenceGait | None = None
    linkage_names: tuple[str, ...] = ()

    @property
    def max_tracking_error(self) -> float:
        """Largest serial tracking error over the lifted nodes (rad)."""
        return float(np.nanmax(self.serial_q_error)) if self.serial_q_error.size else 0.0

    @property
    def near_singular(self) -> bool:
        """A linkage with dead centres reached a ratio above ``SINGULAR_RATIO``."""
        ratio = self.linkage_ratio
        return bool(np.nanmax(ratio) > SINGULAR_RATIO) if ratio.size else False

    @property
    def reasons(self) -> tuple[str, ...]:
        """What keeps the lifted motion from being the complete robot's, readable (empty when
        it is feasible): unreachable nodes, intervals not lifted, tracking error over the
        tolerance, torques over a limit, motors out of range, a linkage near its singularity."""
        out = []
        if self.unreachable:
            out.append(
                f"lifting: {len(self.unreachable)} nodes out of the linkages' range (first: "
                f"node {self.unreachable[0][0]})"
            )
        if self.lifted_nodes < self.n_intervals:
            out.append(f"lifting: {self.lifted_nodes}/{self.n_intervals} intervals lifted")
        if self.max_tracking_error > self.tolerance:
            out.append(
                f"lifting: serial tracking error {self.max_tracking_error:.2g} rad > "
                f"{self.tolerance:g}"
            )
        torque = float(self.torque_ratio.max(initial=0.0))
        if torque > 1.0:
            out.append(f"lifting: motor torque {100 * torque:.0f} % of its limit")
        if self.motor_position_excess > 0.0:
            out.append(f"lifting: motor range exceeded by {self.motor_position_excess:.3f} rad")
        if self.near_singular:
            out.append(f"lifting: a linkage's reduction ratio above {SINGULAR_RATIO:g}")
        return tuple(out)

    @property
    def feasible(self) -> bool:
        """Every node reachable, tracked within tolerance, torques and motor ranges within
        limits, away from the singularity (no :attr:`reasons`)."""
        return not self.reasons

    def status(self) -> dict:
        """Plain-data summary."""
        return {
            "feasible": self.feasible,
            "lifted_nodes": self.lifted_nodes,
            "unreachable_nodes": [k for k, _ in self.unreachable],
            "range_violations": [dataclasses.asdict(r) for r in self.range_violations],
            "max_range_excess": max((r.excess for r in self.range_violations), default=0.0),
            "max_serial_q_error": self.max_tracking_error,
            "max_serial_v_error": float(np.nanmax(self.serial_v_error)),
            "max_linkage_ratio": float(np.nanmax(self.linkage_ratio)),
            "max_torque_ratio": float(self.torque_ratio.max(initial=0.0)),
            "nodes_over_torque_limit": int((self.torque_ratio.max(axis=1) > 1.0).sum()),
            "motor_position_excess": self.motor_position_excess,
            "solver_failures": len(self.solver_failures),
            "solve_time": self.solve_time,
        }

    def report(self) -> str:
        """What failed, where and by how much."""
        s = self.status()
        n = self.n_intervals
        lines = [
            f"lifting: {'feasible' if s['feasible'] else 'NOT feasible'}; "
            f"{s['lifted_nodes']}/{n} intervals lifted in {self.solve_time:.1f} s; serial "
            f"tracking error max {s['max_serial_q_error']:.2e} rad, "
            f"{s['max_serial_v_error']:.2e} rad/s"
        ]
        if self.unreachable:
            k, msg = self.unreachable[0]
            lines.append(
                f"  linkage range: {len(self.unreachable)} nodes unreachable, first at "
                f"node {k} ({msg})"
            )
            if self.range_violations:
                first = self.range_violations[0]
                worst = max(self.range_violations, key=lambda r: r.excess)
                lines.append(f"    first: {first}")
                lines.append(f"    worst: {worst}")
        lines.append(
            f"  {'/'.join(self.linkage_names)} reduction ratio up to {s['max_linkage_ratio']:.2f}"
            + (" (near the singularity)" if self.near_singular else "")
        )
        lines.append(
            f"  motor torque up to {100 * s['max_torque_ratio']:.0f} % of its limit; "
            f"{s['nodes_over_torque_limit']} nodes over a limit"
        )
        if self.motor_position_excess > 0:
            lines.append(f"  motor range exceeded by {self.motor_position_excess:.3f} rad")
        if self.solver_failures:
            lines.append(
                f"  {len(self.solver_failures)} one-step OCPs did not converge (first: "
                f"interval {self.solver_failures[0]})"
            )
        return "\n".join(lines)


def complete_state(
    robot: Robot,
    serial_q: np.ndarray,
    serial_v: np.ndarray,
    base_q: np.ndarray,
    base_v: np.ndarray,
    q_guess: np.ndarray | None = None,
) -> np.ndarray:
    """Closed complete-model state with the given base and serial joints.

    The loop joints follow from the closed-loop inverse kinematics (raises
    :class:`ClosureError` outside the linkages' range) and the loop velocities from the
    closure Jacobian (the least-squares solution of ``J v = 0`` with the base and serial
    velocities held).
    """
    model = robot.model
    guess = np.array(robot.q0 if q_guess is None else q_guess, dtype=float)
    guess[:7] = base_q
    q = robot.inverse_kinematics(serial_q, q_guess=guess)
    v = np.zeros(model.nv)
    held = np.concatenate([robot.base_v, robot.serial_v])
    free = np.setdiff1d(np.arange(model.nv), held)
    v[robot.base_v] = base_v
    v[robot.serial_v] = serial_v
    if robot.closures:
        data = robot.scratch_data
        rigid = pin.StdVec_RigidConstraintModel()
        datas = pin.StdVec_RigidConstraintData()
        for c in robot.closures:
            rigid.append(c)
            datas.append(c.createData())
        pin.computeJointJacobians(model, data, q)
        jac = pin.getConstraintsJacobian(model, data, rigid, datas)
        v[free] = np.linalg.lstsq(jac[:, free], -jac[:, held] @ v[held], rcond=1e-10)[0]
    return np.concatenate([q, v])


def linkage_ratios(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Reduction ratios dq_motor/dq_joint at a closed configuration: for each linkage with dead
    centres, its first motor over its first joint, leg by leg (BattoBot: left and right knee)."""
    T = robot.transmission_jacobian(q)
    cfg = robot.cfg
    out = []
    for link in robot.cfg.singular_linkages:
        joints = cfg.per_leg(link.joints[:1])
        motors = cfg.per_leg(link.motors[:1])
        for joint, motor in zip(joints, motors, strict=True):
            t = T[robot.serial_joints.index(joint), robot.motor_joints.index(motor)]
            out.append(1.0 / t if abs(t) > 1e-12 else np.inf)
    return np.array(out)


class _OneStep:
    """The 1-step lifting OCP for one contact set, whose targets change every step."""

    def __init__(
        self,
        robot: Robot,
        contacts: tuple[bool, bool],
        dt: float,
        weights: dict,
        kd: float,
        armature: float,
        closure_gains: tuple[float, float],
    ) -> None:
        from parawalk.dynamics import KinematicConstraint
        from parawalk.ocp.actuation import ActuationModelJointSelection
        from parawalk.ocp.compiled import DifferentialActionModelClosedLoopFwdDynamics

        model = pin.Model(robot.model)
        model.armature[robot.actuated_v] = armature
        state = crocoddyl.StateMultibody(model)
        nu = len(robot.actuated_joints)
        actuation = ActuationModelJointSelection(state, robot.actuated_v)
        data = model.createData()
        pin.framesForwardKinematics(model, data, robot.q0)
        constraints: list = [
            KinematicConstraint.contact(
                model, robot.feet_frames[i], reference=pin.SE3(data.oMf[model.getFrameId(f)]), kd=kd
            )
            for i, (on, f) in enumerate(zip(contacts, robot.feet_frames, strict=True))
            if on
        ]
        constraints += [
            dataclasses.replace(
                KinematicConstraint.from_rigid_constraint_model(model, c),
                kp=closure_gains[0],
                kd=closure_gains[1],
            )
            for c in robot.closures
        ]

        running = crocoddyl.CostModelSum(state, nu)
        self.force_residuals: dict[int, crocoddyl.ResidualModelContactForce] = {}
        for i, on in enumerate(contacts):
            if on:
                fid = model.getFrameId(robot.feet_frames[i])
                res = crocoddyl.ResidualModelContactForce(state, fid, pin.Force.Zero(), 6, nu)
                running.addCost(
                    f"force_{i}", crocoddyl.CostModelResidual(state, res), weights["force"]
                )
                self.force_residuals[i] = res
        running.addCost(
            "control",
            crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(state, nu)),
            1e-12,
        )
        nv = model.nv
        w = np.zeros(2 * nv)
        serial = np.concatenate([robot.base_v, robot.serial_v])
        w[serial] = weights["position"]
        w[nv + serial] = weights["velocity"]
        x0 = np.concatenate([robot.q0, np.zeros(nv)])
        self.target = crocoddyl.ResidualModelState(state, x0, nu)
        terminal = crocoddyl.CostModelSum(state, nu)
        terminal.addCost(
            "serial",
            crocoddyl.CostModelResidual(
                state, crocoddyl.ActivationModelWeightedQuad(w), self.target
            ),
            1.0,
        )
        run = DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, constraints, running, backend="analytical"
        )
        term = DifferentialActionModelClosedLoopFwdDynamics(
            state, actuation, constraints, terminal, backend="analytical"
        )
        self.problem = crocoddyl.ShootingProblem(
            x0,
            [crocoddyl.IntegratedActionModelEuler(run, dt)],
            crocoddyl.IntegratedActionModelEuler(term, 0.0),
        )
        # one node: Crocoddyl's threads (one per node) would only wait on each other
        self.problem.nthreads = 1
        self.solver = crocoddyl.SolverFDDP(self.problem)
        self.solver.th_stop = LIFT_TH_STOP

    def wrenches(self, feet: list[str]) -> np.ndarray:
        """Foot wrenches (LOCAL sole frame) of the solver's step, per foot (zero in swing)."""
        self.problem.calc(list(self.solver.xs), list(self.solver.us))
        contacts = self.problem.runningDatas[0].differential.multibody.contacts.contacts
        out = np.zeros((len(feet), 6))
        for i, name in enumerate(feet):
            if name in contacts.todict():
                out[i] = contacts[name].f.vector
        return out


@openmp_threads(1)  # one-node OCPs: a second thread in Eigen's products would only spin
def lift(
    robot: Robot,
    trajectory: ReferenceGait,
    velocity_weight: float = VELOCITY_WEIGHT,
    position_weight: float = POSITION_WEIGHT,
    force_weight: float = FORCE_WEIGHT,
    kd: float = 100.0,
    armature: float = 1e-3,
    tolerance: float = 1e-3,
    max_iter: int = LIFT_MAX_ITER,
    closure_gains: tuple[float, float] = (100.0, 20.0),
) -> LiftingResult:
    """Lift a simplified-model trajectory onto the complete model ``robot``.

    Args:
        robot: the complete variant.
        trajectory: the simplified motion (its ``t``, ``q``, ``v``, ``tau``, ``forces``,
            ``contacts``, ``serial_q`` and ``serial_v`` are used).
        velocity_weight, position_weight: weights of the serial velocity / position targets.
        force_weight: regularisation of the contact forces toward the simplified ones.
        kd, armature, closure_gains: contact gain, motor armature and loop Baumgarte gains
            (Kp, Kd), as in the walking OCP.
        tolerance: serial tracking error (rad) above which the lifted motion is not counted
            as reproducing the simplified one.
        max_iter: FDDP iterations per step.

    The lifting stops at the first node whose target configuration the linkages cannot reach,
    or whose step diverges (non-finite state); the result says where.
    """
    import time

    if robot.variant != "complete" or not robot.closures:
        raise ValueError(f"lifting needs the complete model, got {robot.name}/{robot.variant}")
    limit_blas_threads(1)
    qs, vs = trajectory.q, trajectory.v
    forces, contacts = trajectory.forces, trajectory.contacts
    sq, sv, tau_s = trajectory.serial_q, trajectory.serial_v, trajectory.tau
    n = forces.shape[0]
    dt = trajectory.dt
    start = time.perf_counter()

    # Reachability and reduction ratio of every simplified configuration.
    unreachable: list[tuple[int, str]] = []
    n_ratios = len(robot.cfg.legs) * len(robot.cfg.singular_linkages)
    ratio = np.full((n + 1, n_ratios), np.nan)
    violations: list[RangeViolation] = []
    q_guess, last_reachable = robot.q0.copy(), robot.q0[robot.q_index(robot.serial_joints)]
    for k in range(n + 1):
        try:
            x = complete_state(robot, sq[k], sv[k], qs[k, :7], vs[k, :6], q_guess)
        except ClosureError as exc:
            unreachable.append((k, str(exc)))
            violations += range_violation(
                robot, k, last_reachable, sq[k], q_guess, exc.open_closures
            )
            continue
        q_guess, last_reachable = x[: robot.model.nq], sq[k]
        ratio[k] = linkage_ratios(robot, q_guess)

    weights = {"force": force_weight, "velocity": velocity_weight, "position": position_weight}
    steps: dict[tuple[bool, bool], _OneStep] = {}
    nq, nv = robot.model.nq, robot.model.nv
    xs = np.full((n + 1, nq + nv), np.nan)
    us = np.zeros((n, len(robot.actuated_joints)))
    wrenches = np.zeros_like(forces)
    failures: list[int] = []
    lifted = 0
    first_bad = unreachable[0][0] if unreachable else n + 1
    if first_bad > 0:
        xs[0] = complete_state(robot, sq[0], sv[0], qs[0, :7], vs[0, :6])
        u_prev = None
        for k in range(min(n, first_bad - 1)):
            key = tuple(bool(c) for c in contacts[k])
            if key not in steps:
                steps[key] = _OneStep(robot, key, dt, weights, kd, armature, closure_gains)
            step = steps[key]
            for i, res in step.force_residuals.items():
                res.reference = pin.Force(forces[k, i])
            target = xs[k].copy()
            target[:7] = qs[k + 1, :7]
            target[robot.q_index(robot.serial_joints)] = sq[k + 1]
            target[nq : nq + 6] = vs[k + 1, :6]
            target[nq + robot.serial_v] = sv[k + 1]
            step.target.reference = target
            step.problem.x0 = xs[k]
            # First guess: the simplified torques seen through the transmission (virtual work:
            # tau_motor = T^T tau_serial).
            u0 = (
                u_prev
                if u_prev is not None
                else robot.transmission_jacobian(xs[k, :nq]).T @ tau_s[k]
            )
            step.solver.solve([xs[k], xs[k]], [u0], max_iter, False)
            x_next, u = np.array(step.solver.xs[1]), np.array(step.solver.us[0])
            if not np.all(np.isfinite(x_next)):
                failures.append(k)
                break
            if step.solver.stop > 1e-6 and step.solver.iter >= max_iter:
                failures.append(k)
            xs[k + 1], us[k], u_prev = x_next, u, u
            wrenches[k] = step.wrenches(robot.feet_frames)
            lifted = k + 1

    iq = robot.q_index(robot.serial_joints)
    q_err = np.full(n + 1, np.nan)
    v_err = np.full(n + 1, np.nan)
    for k in range(lifted + 1):
        q_err[k] = np.abs(xs[k, iq] - sq[k]).max()
        v_err[k] = np.abs(xs[k, nq + robot.serial_v] - sv[k]).max()
    torque_ratio = np.abs(us[:lifted]) / robot.torque_limits
    lo, hi = robot.position_limits
    motors = xs[: lifted + 1][:, robot.q_index(robot.actuated_joints)]
    excess = float(max(0.0, (lo - motors).max(initial=0.0), (motors - hi).max(initial=0.0)))
    gait = None
    if lifted:
        gait = ReferenceGait.from_states(
            robot,
            xs[: lifted + 1],
            us[:lifted],
            contacts[: lifted + 1],
            wrenches[:lifted],
            dt,
            metadata={
                **{k: trajectory.metadata[k] for k in LIFTED_METADATA if k in trajectory.metadata},
                "variant": robot.variant,
                "lifted_from": trajectory.variant,
            },
        )
    result = LiftingResult(
        xs=xs[: lifted + 1],
        us=us[:lifted],
        lifted_nodes=lifted,
        n_intervals=n,
        serial_q_error=q_err,
        serial_v_error=v_err,
        unreachable=unreachable,
        linkage_ratio=ratio,
        torque_ratio=torque_ratio,
        motor_position_excess=excess,
        solver_failures=failures,
        solve_time=time.perf_counter() - start,
        tolerance=tolerance,
        range_violations=violations,
        gait=gait,
        linkage_names=tuple(link.name for link in robot.cfg.singular_linkages),
    )
    if gait is not None:  # the lifted gait carries the verdict (see parawalk.gaits.feasibility)
        gait.metadata["feasibility"] = Feasibility(result.reasons).to_metadata()
    return result
