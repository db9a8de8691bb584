"""The walking optimal control problem, for the complete or the simplified biped.

The gait is data: a :class:`Gait` (speed, phase durations, number of steps, ground height under
each step) expands into a :class:`ContactSchedule` (which foot touches the ground at each node,
where the feet land), and :class:`WalkingProblem` turns both into a ``crocoddyl.ShootingProblem``
with the reference OCP's costs (see ``docs/ocp.md`` for the table of weights):

* state regularisation toward the nominal pose (per-joint importances, loop joints weight 0);
* control regularisation;
* CoM velocity (forward component) toward the commanded speed, CoM height toward its initial
  value (the weight the paper sweeps);
* per contact foot: wrench toward a weight-sharing profile, centre of pressure inside the sole,
  friction cone;
* per swing foot: fly-high; at touchdown, foot altitude, flat foot and zero foot velocity;
* terminal state: the nominal pose shifted by the expected displacement.

Dynamics: the feet are 6D contacts with Baumgarte gains Kp = 0, Kd = 100. The simplified model
uses Crocoddyl's ``DifferentialActionModelContactFwdDynamics`` with fictive actuators on the
12 serial joints; the complete model uses
:class:`~parawalk.ocp.DifferentialActionModelClosedLoopFwdDynamics` with the 6 loop closures
and the 12 motors. Both get an armature on their actuated joints and explicit Euler steps.

Example::

    from parawalk.ocp import Gait, WalkingProblem, solve

    wp = WalkingProblem(load("battobot", "simplified"), Gait(speed=0.5, n_steps=8))
    result = solve(wp.problem, wp.initial_guess())
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.robots import Robot

FEET = ("left", "right")
GRAVITY = 9.81
# Fastest commanded walk accepted: beyond it the foot would have to travel more than a leg length
# per step at the reference timing.
MAX_SPEED = 1.5


@dataclass(frozen=True)
class Gait:
    """A walking pattern: double support, ``n_steps`` x (single support, double support), double
    support. The reference walk (8 steps) has 13 + 8 x 27 + 13 = 242 running nodes, 3.63 s.

    Attributes:
        speed: commanded forward CoM speed (m/s).
        n_steps: number of single-support phases (steps), alternating feet.
        single_support_nodes: nodes per single-support phase (26 x 15 ms = 0.39 s).
        double_support_nodes: nodes per double-support phase between steps.
        initial_nodes, final_nodes: nodes of double support at the start and at the end.
        dt: integration step (s).
        first_swing: the foot that moves first ("left" or "right").
        step_heights: ground height under the landing foot of each step (m); empty is flat
            ground. Stairs: see :meth:`stairs`.
    """

    speed: float = 0.5
    n_steps: int = 8
    single_support_nodes: int = 26
    double_support_nodes: int = 1
    initial_nodes: int = 13
    final_nodes: int = 13
    dt: float = 0.015
    first_swing: str = "right"
    step_heights: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not 0.0 <= self.speed <= MAX_SPEED:
            raise ValueError(f"commanded speed {self.speed} m/s is outside [0, {MAX_SPEED}] m/s")
        if self.n_steps < 0:
            raise ValueError(f"n_steps must be >= 0, got {self.n_steps}")
        for name in (
            "single_support_nodes",
            "double_support_nodes",
            "initial_nodes",
            "final_nodes",
        ):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if not self.dt > 0.0:
            raise ValueError(f"dt must be > 0, got {self.dt}")
        if self.first_swing not in FEET:
            raise ValueError(f"first_swing must be 'left' or 'right', got {self.first_swing!r}")
        if self.step_heights and len(self.step_heights) != self.n_steps:
            raise ValueError(
                f"step_heights has {len(self.step_heights)} entries for {self.n_steps} steps"
            )

    @classmethod
    def stairs(cls, height: float, n_steps: int = 6, **kwargs) -> Gait:
        """A stair climb: every step lands one stair higher, the last one joins the other foot.

        Uses the stair timing of the reference (single support 0.5 s, double support 0.1 s)
        unless overridden.
        """
        heights = [height * (i + 1) for i in range(n_steps)]
        if n_steps > 1:
            heights[-1] = heights[-2]
        kwargs.setdefault("single_support_nodes", 33)
        kwargs.setdefault("double_support_nodes", 7)
        return cls(n_steps=n_steps, step_heights=tuple(heights), **kwargs)

    @property
    def n_nodes(self) -> int:
        """Number of running nodes (the shooting problem has one more, terminal)."""
        return (
            self.initial_nodes
            + self.final_nodes
            + self.n_steps * (self.single_support_nodes + self.double_support_nodes)
        )

    @property
    def duration(self) -> float:
        """Horizon length (s)."""
        return self.n_nodes * self.dt

    @property
    def step_period(self) -> float:
        """Time from one touchdown to the next (s)."""
        return (self.single_support_nodes + self.double_support_nodes) * self.dt

    @property
    def step_length(self) -> float:
        """Expected forward distance between consecutive footprints at the commanded speed:
        each foot moves twice per stride, the body once per step."""
        return 2.0 * self.speed * self.step_period

    @property
    def walking_time(self) -> float:
        """Time from the first lift-off to the last touchdown (s)."""
        return (
            self.n_steps * self.single_support_nodes
            + max(self.n_steps - 1, 0) * self.double_support_nodes
        ) * self.dt

    @property
    def final_height(self) -> float:
        """Ground height under both feet at the end."""
        return self.step_heights[-1] if self.step_heights else 0.0

    def as_dict(self) -> dict:
        """Plain-data view, for metadata."""
        return dataclasses.asdict(self)

    def schedule(self) -> ContactSchedule:
        """Expand the gait into per-node contacts and touchdown events."""
        contacts: list[tuple[bool, bool]] = [(True, True)] * self.initial_nodes
        ground = [0.0, 0.0]
        swing_ground: list[float] = [0.0] * self.initial_nodes
        touchdowns: list[tuple[int, int, float]] = []
        support_ground: list[float] = [0.0] * self.initial_nodes
        swing = FEET.index(self.first_swing)
        for k in range(self.n_steps):
            height = self.step_heights[k] if self.step_heights else 0.0
            stance = [True, True]
            stance[swing] = False
            contacts += [tuple(stance)] * self.single_support_nodes
            swing_ground += [height] * self.single_support_nodes
            support_ground += [ground[1 - swing]] * self.single_support_nodes
            ground[swing] = height
            touchdowns.append((len(contacts), swing, height))
            contacts += [(True, True)] * self.double_support_nodes
            swing_ground += [0.0] * self.double_support_nodes
            support_ground += [0.5 * (ground[0] + ground[1])] * self.double_support_nodes
            swing = 1 - swing
        contacts += [(True, True)] * self.final_nodes
        swing_ground += [0.0] * self.final_nodes
        support_ground += [0.5 * (ground[0] + ground[1])] * self.final_nodes
        contacts.append((True, True))
        support_ground.append(0.5 * (ground[0] + ground[1]))
        return ContactSchedule(
            contacts=np.array(contacts, dtype=bool),
            touchdowns=touchdowns,
            swing_ground=np.array(swing_ground),
            support_ground=np.array(support_ground),
        )


@dataclass
class ContactSchedule:
    """Per-node contact pattern of a :class:`Gait`.

    Attributes:
        contacts: (N+1, 2) bool, left and right foot in contact at node k (the terminal node
            is in double support).
        touchdowns: (node, foot index, ground height) of every landing: node is the first node
            with that foot back in contact.
        swing_ground: (N,) ground height under the swing foot's landing place (0 in double
            support).
        support_ground: (N+1,) mean ground height under the supporting feet.
    """

    contacts: np.ndarray
    touchdowns: list[tuple[int, int, float]]
    swing_ground: np.ndarray
    support_ground: np.ndarray

    @property
    def n_nodes(self) -> int:
        return int(self.contacts.shape[0] - 1)


def _default_leg_q() -> tuple[float, ...]:
    return (20.0, 3.0, 1.0, 4.0, 1.0, 1.0)


def _default_leg_v() -> tuple[float, ...]:
    return (10.0, 3.0, 1.0, 2.0, 1.0, 1.0)


@dataclass(frozen=True)
class CostWeights:
    """Weights of the walking OCP (reference values of the paper's runs).

    The per-joint importances are squared into the activation weights of the state residual.
    Impact weights are divided by ``dt`` when used, since running costs are multiplied by it.

    The centre-of-pressure and friction-cone barriers weigh 1000 here, against 10 and 0 in the
    paper's runs: their residuals are forces and moments (N, N m), so a weak barrier lets a
    lightly loaded foot leave the cone or tip over its edge (at weight 10 the complete walk
    reached a friction ratio of 0.715 against mu 0.7 and a CoP 186 mm from the sole centre on a
    foot carrying 1 to 5 N). The cone is also tightened by ``friction_margin``: the OCP asks
    for ``(1 - friction_margin) * friction_mu`` so that the soft barrier keeps the true
    ``friction_mu``.

    The base's lateral position and yaw get importances 5 and 50 (0 and 0 in the paper's
    runs): with nothing to hold them, the 8-step walk turned by 29 degrees and drifted 0.12 m
    sideways, the feet nearly crossing at mid-walk; a reference that a longer walk repeats
    (:func:`parawalk.gaits.extend.extend_gait`) must go straight.
    """

    state: float = 0.15
    control: float = 0.02
    com_velocity: float = 1000.0
    com_height: float = 1000.0
    cop: float = 1000.0
    force: float = 1.0  # times 1 / (m g)^2
    impact_altitude: float = 1e4
    impact_rotation: float = 1e4
    impact_velocity: float = 1e4
    fly_high: float = 100.0
    fly_high_slope: float = 75.0
    friction: float = 1000.0
    friction_mu: float = 0.7
    friction_margin: float = 0.1
    cop_half_size: float = 0.05
    terminal_state: float = 100.0
    base_q: tuple[float, ...] = (0.0, 5.0, 0.0, 50.0, 50.0, 50.0)
    base_v: tuple[float, ...] = (0.0, 0.0, 0.0, 3.0, 3.0, 1.0)
    leg_q: tuple[float, ...] = field(default_factory=_default_leg_q)
    leg_v: tuple[float, ...] = field(default_factory=_default_leg_v)

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class ModelOptions:
    """Dynamics settings of the OCP.

    Attributes:
        contact_kd: Baumgarte velocity gain of the foot contacts (Kp is 0).
        armature: rotor inertia added on the actuated joints.
        backend: derivative back-end of the closed-loop model ("analytical" or "pinocchio").
        closure_kp, closure_kd: Baumgarte gains of the loop closures, default (100, 20). The
            reference OCP has none (0, 0); explicit Euler then lets the loops drift open, by
            about 0.1 (log6 norm) over the 3.6 s reference walk, and FDDP stalls (stop 0.1
            after 200 iterations on the 8-step walk); with the gains the drift stays below 6e-3
            and the same walk converges in 45 iterations.
    """

    contact_kd: float = 100.0
    armature: float = 1e-3
    backend: str = "analytical"
    closure_kp: float = 100.0
    closure_kd: float = 20.0


class WalkingProblem:
    """Build the walking ``crocoddyl.ShootingProblem`` of a robot variant.

    Args:
        robot: the robot (complete or simplified variant).
        gait: the walking pattern.
        weights: cost weights.
        options: dynamics settings.
        x0: initial state; default the nominal pose at rest.

    Attributes:
        problem: the shooting problem (N running nodes + terminal).
        schedule: the expanded contact schedule.
        running_models / terminal_model: the integrated action models, node by node.
    """

    def __init__(
        self,
        robot: Robot,
        gait: Gait | None = None,
        weights: CostWeights | None = None,
        options: ModelOptions | None = None,
        x0: np.ndarray | None = None,
    ) -> None:
        if robot.variant not in ("complete", "simplified"):
            raise ValueError(f"unknown variant {robot.variant!r}; expected complete or simplified")
        self.robot = robot
        self.gait = gait or Gait()
        self.weights = weights or CostWeights()
        self.options = options or ModelOptions()
        self.model = pin.Model(robot.model)
        self.model.armature[robot.actuated_v] = self.options.armature
        self.state = crocoddyl.StateMultibody(self.model)
        self.nu = len(robot.actuated_joints)
        self.feet_ids = [self.model.getFrameId(f) for f in robot.feet_frames]
        nq = self.model.nq
        if x0 is None:
            x0 = np.concatenate([robot.q0, np.zeros(self.model.nv)])
        self.x0 = np.asarray(x0, dtype=float).copy()
        data = self.model.createData()
        self.com0 = pin.centerOfMass(self.model, data, self.x0[:nq]).copy()
        pin.framesForwardKinematics(self.model, data, self.x0[:nq])
        self.feet0 = [pin.SE3(data.oMf[f]) for f in self.feet_ids]
        self.schedule = self.gait.schedule()
        self._cache: dict[tuple, crocoddyl.IntegratedActionModelEuler] = {}
        self.running_models = [self._node_model(k) for k in range(self.schedule.n_nodes)]
        self.terminal_model = self._terminal_model()
        self.problem = crocoddyl.ShootingProblem(self.x0, self.running_models, self.terminal_model)

    # ----- weights ----------------------------------------------------------------------------
    def state_weights(self) -> np.ndarray:
        """Activation weights (squared importances) of the state residual; loop joints 0."""
        w = self.weights
        nv = self.model.nv
        wq, wv = np.zeros(nv), np.zeros(nv)
        wq[:6], wv[:6] = w.base_q, w.base_v
        serial_v = self.robot.serial_v
        wq[serial_v] = np.tile(w.leg_q, 2)
        wv[serial_v] = np.tile(w.leg_v, 2)
        return np.concatenate([wq, wv]) ** 2

    @property
    def expected_displacement(self) -> float:
        """Forward displacement of the body over the horizon at the commanded speed."""
        return self.gait.speed * self.gait.walking_time

    def terminal_reference(self) -> np.ndarray:
        """The terminal state target: x0 moved forward (and up the stairs)."""
        x = self.x0.copy()
        x[0] += self.expected_displacement
        x[2] += self.gait.final_height
        x[self.model.nq :] = 0.0
        return x

    # ----- dynamics ---------------------------------------------------------------------------
    def _dam(
        self, contacts: tuple[bool, bool], costs: crocoddyl.CostModelSum
    ) -> crocoddyl.DifferentialActionModelAbstract:
        kd = self.options.contact_kd
        if self.robot.variant == "simplified":
            actuation = crocoddyl.ActuationModelFloatingBase(self.state)
            multiple = crocoddyl.ContactModelMultiple(self.state, self.nu)
            for i, on in enumerate(contacts):
                if on:
                    contact = crocoddyl.ContactModel6D(
                        self.state,
                        self.feet_ids[i],
                        self.feet0[i],
                        pin.ReferenceFrame.LOCAL,
                        self.nu,
                        np.array([0.0, kd]),
                    )
                    multiple.addContact(self.robot.feet_frames[i], contact)
            return crocoddyl.DifferentialActionModelContactFwdDynamics(
                self.state, actuation, multiple, costs, 0.0, True
            )
        from parawalk.dynamics import KinematicConstraint
        from parawalk.ocp.action_model import DifferentialActionModelClosedLoopFwdDynamics
        from parawalk.ocp.actuation import ActuationModelJointSelection

        actuation = ActuationModelJointSelection(self.state, self.robot.actuated_v)
        constraints: list = [
            KinematicConstraint.contact(
                self.model, self.robot.feet_frames[i], reference=self.feet0[i], kd=kd
            )
            for i, on in enumerate(contacts)
            if on
        ]
        constraints += [
            dataclasses.replace(
                KinematicConstraint.from_rigid_constraint_model(self.model, c),
                kp=self.options.closure_kp,
                kd=self.options.closure_kd,
            )
            for c in self.robot.closures
        ]
        return DifferentialActionModelClosedLoopFwdDynamics(
            self.state, actuation, constraints, costs, backend=self.options.backend
        )

    # ----- costs ------------------------------------------------------------------------------
    def _add(
        self, costs: crocoddyl.CostModelSum, name: str, residual, weight: float, activation=None
    ) -> None:
        if weight == 0.0:
            return
        cost = (
            crocoddyl.CostModelResidual(self.state, residual)
            if activation is None
            else crocoddyl.CostModelResidual(self.state, activation, residual)
        )
        costs.addCost(name, cost, weight)

    def _node_model(self, k: int) -> crocoddyl.IntegratedActionModelEuler:
        sched = self.schedule
        contacts = tuple(bool(c) for c in sched.contacts[k])
        touchdown = next(((foot, h) for node, foot, h in sched.touchdowns if node == k), None)
        key = (contacts, touchdown, float(sched.swing_ground[k]), float(sched.support_ground[k]))
        if key not in self._cache:
            dam = self._dam(
                contacts,
                self._running_costs(
                    contacts,
                    touchdown,
                    float(sched.swing_ground[k]),
                    float(sched.support_ground[k]),
                ),
            )
            self._cache[key] = crocoddyl.IntegratedActionModelEuler(dam, self.gait.dt)
        return self._cache[key]

    def _running_costs(
        self,
        contacts: tuple[bool, bool],
        touchdown: tuple[int, float] | None,
        swing_ground: float,
        support_ground: float,
    ) -> crocoddyl.CostModelSum:
        w, nu, st = self.weights, self.nu, self.state
        costs = crocoddyl.CostModelSum(st, nu)
        self._add(
            costs,
            "state",
            crocoddyl.ResidualModelState(st, self.x0, nu),
            w.state,
            crocoddyl.ActivationModelWeightedQuad(self.state_weights()),
        )
        self._add(costs, "control", crocoddyl.ResidualModelControl(st, nu), w.control)
        from parawalk.ocp.residuals import ResidualModelCoMVelocity, ResidualModelFlyHigh

        self._add(
            costs,
            "com_velocity",
            ResidualModelCoMVelocity(st, np.array([self.gait.speed, 0.0, 0.0]), nu),
            w.com_velocity,
            crocoddyl.ActivationModelWeightedQuad(np.array([1.0, 0, 0])),
        )
        com_ref = self.com0.copy()
        com_ref[2] += support_ground
        self._add(
            costs,
            "com_height",
            crocoddyl.ResidualModelCoMPosition(st, com_ref, nu),
            w.com_height,
            crocoddyl.ActivationModelWeightedQuad(np.array([0.0, 0, 1])),
        )
        mg = self.robot.mass * GRAVITY
        share = 1.0 / sum(contacts)
        for i, on in enumerate(contacts):
            foot, fid = FEET[i], self.feet_ids[i]
            if on:
                fref = pin.Force(np.array([0.0, 0.0, share * mg]), np.zeros(3))
                self._add(
                    costs,
                    f"{foot}_force",
                    crocoddyl.ResidualModelContactForce(st, fid, fref, 6, nu),
                    w.force / mg**2,
                )
                size = 2.0 * w.cop_half_size
                cop = crocoddyl.ResidualModelContactCoPPosition(
                    st, fid, crocoddyl.CoPSupport(np.eye(3), np.array([size, size])), nu
                )
                self._add(
                    costs,
                    f"{foot}_cop",
                    cop,
                    w.cop,
                    crocoddyl.ActivationModelQuadraticBarrier(
                        crocoddyl.ActivationBounds(np.full(4, -np.inf), np.zeros(4))
                    ),
                )
                cone = crocoddyl.FrictionCone(
                    np.eye(3), (1.0 - w.friction_margin) * w.friction_mu, 4, True
                )
                self._add(
                    costs,
                    f"{foot}_friction",
                    crocoddyl.ResidualModelContactFrictionCone(st, fid, cone, nu),
                    w.friction,
                    crocoddyl.ActivationModelQuadraticBarrier(
                        crocoddyl.ActivationBounds(cone.lb, cone.ub)
                    ),
                )
            else:
                self._add(
                    costs,
                    f"{foot}_fly_high",
                    ResidualModelFlyHigh(st, fid, w.fly_high_slope, nu, swing_ground),
                    w.fly_high,
                )
        if touchdown is not None:
            i, height = touchdown
            foot, fid = FEET[i], self.feet_ids[i]
            dt = self.gait.dt
            target = np.array([0.0, 0.0, height])
            self._add(
                costs,
                f"{foot}_impact_altitude",
                crocoddyl.ResidualModelFrameTranslation(st, fid, target, nu),
                w.impact_altitude / dt,
                crocoddyl.ActivationModelWeightedQuad(np.array([0.0, 0, 1])),
            )
            self._add(
                costs,
                f"{foot}_impact_rotation",
                crocoddyl.ResidualModelFrameRotation(st, fid, np.eye(3), nu),
                w.impact_rotation / dt,
                crocoddyl.ActivationModelWeightedQuad(np.array([1.0, 1, 0])),
            )
            self._add(
                costs,
                f"{foot}_impact_velocity",
                crocoddyl.ResidualModelFrameVelocity(
                    st, fid, pin.Motion.Zero(), pin.ReferenceFrame.LOCAL, nu
                ),
                w.impact_velocity / dt,
            )
        return costs

    def _terminal_model(self) -> crocoddyl.IntegratedActionModelEuler:
        st, nu = self.state, self.nu
        costs = crocoddyl.CostModelSum(st, nu)
        self._add(
            costs,
            "terminal_state",
            crocoddyl.ResidualModelState(st, self.terminal_reference(), nu),
            self.weights.terminal_state,
            crocoddyl.ActivationModelWeightedQuad(self.state_weights()),
        )
        return crocoddyl.IntegratedActionModelEuler(self._dam((True, True), costs), 0.0)

    # ----- guesses ----------------------------------------------------------------------------
    def quasi_static_controls(
        self, contacts: tuple[bool, bool], q: np.ndarray | None = None
    ) -> np.ndarray:
        """Controls that best hold configuration ``q`` (default ``x0``) at rest with the given
        feet on the ground: the least-squares solution of ``g(q) = B u + J^T lambda`` over the
        controls and the contact and closure forces (exact in double support)."""
        model = self.model
        q = self.x0[: model.nq] if q is None else q
        data = model.createData()
        pin.framesForwardKinematics(model, data, q)
        rigid = pin.StdVec_RigidConstraintModel()
        for i, on in enumerate(contacts):
            if on:
                frame = model.frames[self.feet_ids[i]]
                rigid.append(
                    pin.RigidConstraintModel(
                        pin.ContactType.CONTACT_6D,
                        model,
                        frame.parentJoint,
                        frame.placement,
                        0,
                        data.oMf[self.feet_ids[i]],
                        pin.ReferenceFrame.LOCAL,
                    )
                )
        for closure in self.robot.closures:
            rigid.append(closure)
        datas = pin.StdVec_RigidConstraintData()
        for r in rigid:
            datas.append(r.createData())
        pin.computeJointJacobians(model, data, q)
        jac = pin.getConstraintsJacobian(model, data, rigid, datas)
        gravity = pin.computeGeneralizedGravity(model, data, q)
        system = np.hstack([self.robot.actuation_matrix, jac.T])
        solution = np.linalg.lstsq(system, gravity, rcond=1e-10)[0]
        return solution[: self.nu].copy()

    def initial_guess(self) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """The quasi-static guess: x0 at every node, the controls that hold it there with the
        feet of that node on the ground."""
        xs = [self.x0.copy() for _ in range(self.schedule.n_nodes + 1)]
        held = {
            c: self.quasi_static_controls(c) for c in {(True, True), (True, False), (False, True)}
        }
        us = [
            held[tuple(bool(c) for c in self.schedule.contacts[k])]
            for k in range(self.schedule.n_nodes)
        ]
        return xs, [u.copy() for u in us]

    # ----- evaluation -------------------------------------------------------------------------
    def trajectory(self, xs: np.ndarray, us: np.ndarray) -> dict[str, np.ndarray]:
        """Arrays of a solution in the reference-gait layout (see :mod:`parawalk.gaits`), and
        ``costs``, the total of each cost term (already multiplied by ``dt``)."""
        xs, us = np.asarray(xs), np.asarray(us)
        self.problem.calc(list(xs), list(us))
        model, data = self.model, self.model.createData()
        nq, n = model.nq, us.shape[0]
        forces = np.zeros((n, 2, 6))
        costs: dict[str, float] = {}
        for k, d in enumerate(self.problem.runningDatas):
            contacts = d.differential.multibody.contacts.contacts
            for i, name in enumerate(self.robot.feet_frames):
                if name in contacts.todict():
                    forces[k, i] = contacts[name].f.vector
            weights = self.running_models[k].differential.costs.costs
            for name, c in d.differential.costs.costs.todict().items():
                costs[name] = costs.get(name, 0.0) + weights[name].weight * c.cost * self.gait.dt
        weights = self.terminal_model.differential.costs.costs
        for name, c in self.problem.terminalData.differential.costs.costs.todict().items():
            costs[name] = costs.get(name, 0.0) + weights[name].weight * c.cost
        feet = np.zeros((n + 1, 2, 7))
        com = np.zeros((n + 1, 3))
        for k, x in enumerate(xs):
            pin.framesForwardKinematics(model, data, x[:nq])
            com[k] = pin.centerOfMass(model, data, x[:nq])
            for i, fid in enumerate(self.feet_ids):
                feet[k, i] = pin.SE3ToXYZQUAT(data.oMf[fid])
        iq = self.robot.q_index(self.robot.serial_joints)
        return {
            "t": np.arange(n + 1) * self.gait.dt,
            "q": xs[:, :nq].copy(),
            "v": xs[:, nq:].copy(),
            "tau": us.copy(),
            "forces": forces,
            "contacts": self.schedule.contacts.copy(),
            "feet": feet,
            "com": com,
            "serial_q": xs[:, iq].copy(),
            "serial_v": xs[:, nq + self.robot.serial_v].copy(),
            "costs": costs,
        }

    def metadata(self) -> dict:
        """Description of this problem for result files: robot, gait, weights, options."""
        g = self.gait
        return {
            "robot": self.robot.name,
            "variant": self.robot.variant,
            "speed": g.speed,
            "dt": g.dt,
            "n_nodes": g.n_nodes,
            "step_timing": {
                "single_support_s": g.single_support_nodes * g.dt,
                "double_support_s": g.double_support_nodes * g.dt,
                "initial_s": g.initial_nodes * g.dt,
                "final_s": g.final_nodes * g.dt,
                "n_steps": g.n_steps,
                "first_swing": g.first_swing,
            },
            "gait": g.as_dict(),
            "weights": self.weights.as_dict(),
            "options": dataclasses.asdict(self.options),
        }
