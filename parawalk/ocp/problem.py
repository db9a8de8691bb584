"""The walking optimal control problem, for the complete or the simplified biped.

The gait is data: a :class:`~parawalk.gaits.Gait` (speed, phase durations, number of steps,
ground height under each step) expands into a :class:`~parawalk.gaits.ContactSchedule` (which
foot touches the ground at each node, where the feet land), and :class:`WalkingProblem` turns
both into a ``crocoddyl.ShootingProblem`` with the reference OCP's costs
(:class:`~parawalk.ocp.CostWeights`; see ``docs/ocp.md`` for the table of weights), and gives
its quasi-static initial guess. The robot's legs, feet, joints and per-joint importances come
from its spec (``robot.cfg``):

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
    gait = solution_gait(wp, result.xs, result.us)  # parawalk.ocp.export
"""

from __future__ import annotations

import dataclasses

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.dynamics.closed_loop_dynamics import constraint_rows
from parawalk.dynamics.constraints import as_constraint
from parawalk.gaits.pattern import Gait
from parawalk.ocp.config import OcpCfg
from parawalk.ocp.weights import CostWeights, ModelOptions
from parawalk.robots import VARIANTS, Robot, load

GRAVITY = 9.81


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
        if robot.variant not in VARIANTS:
            raise ValueError(
                f"unknown variant {robot.variant!r}; available variants: {', '.join(VARIANTS)}"
            )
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
        self._workspace = None
        self.running_models = [self._node_model(k) for k in range(self.schedule.n_nodes)]
        self.terminal_model = self._terminal_model()
        self.problem = crocoddyl.ShootingProblem(self.x0, self.running_models, self.terminal_model)

    @classmethod
    def from_cfg(cls, cfg: OcpCfg, robot: Robot | None = None) -> WalkingProblem:
        """The problem of a configuration (``robot``: the loaded robot of ``cfg``, to skip
        loading it again)."""
        if robot is None:
            robot = load(cfg.robot, cfg.variant)
        elif (robot.name, robot.variant) != (cfg.robot, cfg.variant):
            raise ValueError(
                f"the configuration is for {cfg.robot}/{cfg.variant}, the robot is "
                f"{robot.name}/{robot.variant}"
            )
        return cls(robot, cfg.gait, cfg.weights, cfg.options)

    # ----- weights ----------------------------------------------------------------------------
    def state_weights(self) -> np.ndarray:
        """Activation weights (squared importances) of the state residual; loop joints 0."""
        w = self.weights
        nv = self.model.nv
        wq, wv = np.zeros(nv), np.zeros(nv)
        wq[:6], wv[:6] = w.base_q, w.base_v
        cfg = self.robot.cfg
        serial_v = self.robot.serial_v  # leg by leg, as cfg.serial_joint_names
        wq[serial_v] = np.tile(cfg.ocp_joint_q, len(cfg.legs))
        wv[serial_v] = np.tile(cfg.ocp_joint_v, len(cfg.legs))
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
        from parawalk.ocp import action_model, compiled
        from parawalk.ocp.actuation import ActuationModelJointSelection

        if self.options.compiled:  # each node owns its data (about 1 MB)
            dam_class = compiled.DifferentialActionModelClosedLoopFwdDynamics
            shared = {}
        else:  # the Python model's nodes share one set of Pinocchio datas
            dam_class = action_model.DifferentialActionModelClosedLoopFwdDynamics
            if self._workspace is None:
                self._workspace = action_model.ClosedLoopWorkspace(self.model)
            shared = {"workspace": self._workspace}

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
        return dam_class(
            self.state,
            actuation,
            constraints,
            costs,
            backend=self.options.backend,
            **shared,
        )

    # ----- costs ------------------------------------------------------------------------------
    def _add(
        self,
        costs: crocoddyl.CostModelSum,
        name: str,
        residual: crocoddyl.ResidualModelAbstract,
        weight: float,
        activation: crocoddyl.ActivationModelAbstract | None = None,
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
        from parawalk.ocp import compiled, residuals
        from parawalk.ocp.residuals import ResidualModelLoopClosure

        walking = compiled if self.options.compiled else residuals  # the residuals' module

        if self.robot.closures:
            self._add(
                costs, "closure", ResidualModelLoopClosure(st, self.robot.closures, nu), w.closure
            )

        self._add(
            costs,
            "com_velocity",
            walking.ResidualModelCoMVelocity(st, np.array([self.gait.speed, 0.0, 0.0]), nu),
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
            foot, fid = self.robot.cfg.legs[i], self.feet_ids[i]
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
                    walking.ResidualModelFlyHigh(st, fid, w.fly_high_slope, nu, swing_ground),
                    w.fly_high,
                )
        if touchdown is not None:
            i, height = touchdown
            foot, fid = self.robot.cfg.legs[i], self.feet_ids[i]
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
        return self.state_terminal_model(self.terminal_reference())

    def state_terminal_model(self, reference: np.ndarray) -> crocoddyl.IntegratedActionModelEuler:
        """A terminal node in double support whose cost pulls the state toward ``reference``
        (the terminal-state weight, the state cost's importances): the problem's own end, or the
        end of a receding horizon, whose reference moves with it (its residual is
        ``differential.costs.costs["terminal_state"].cost.residual``)."""
        st, nu = self.state, self.nu
        costs = crocoddyl.CostModelSum(st, nu)
        self._add(
            costs,
            "terminal_state",
            crocoddyl.ResidualModelState(st, np.asarray(reference, dtype=float), nu),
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
        controls and the contact and closure forces (exact in double support). The constraint
        Jacobian is the dynamics' own (:func:`constraint_rows`), 3D closures included."""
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
        pin.computeAllTerms(model, data, q, np.zeros(model.nv))
        jac = np.vstack([constraint_rows(model, data, as_constraint(model, r))[0] for r in rigid])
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
