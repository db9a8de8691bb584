"""Crocoddyl differential action model of closed-chain dynamics under contacts.

:class:`DifferentialActionModelClosedLoopFwdDynamics` is the counterpart, for robots with
kinematic loops, of Crocoddyl's ``DifferentialActionModelContactFwdDynamics``: its dynamics is
the KKT system of :class:`parawalk.dynamics.ClosedLoopDynamics` (paper eq. 4) with foot contacts
and 6D or 3D loop closures, and its derivatives come from either back-end of
:mod:`parawalk.dynamics.derivatives`: "analytical" (the default: the paper's derivation written
out, steady in time and the only one for 3D loops) or "pinocchio"
(``computeConstraintDynamicsDerivatives``); they agree to 1e-12 (see docs/dynamics.md). With a
3D loop the "pinocchio" back-end is refused: Pinocchio differentiates such loops wrongly.

Its data is a ``crocoddyl.DataCollectorJointActMultibodyInContact`` (which is a
``DataCollectorMultibodyInContact``) whose contact data are those of Crocoddyl
``ContactModel6D`` / ``ContactModel3D`` for the feet, filled with the solved forces ``f`` and
their derivatives ``df_dx`` / ``df_du``: Crocoddyl's force-based residuals
(``ResidualModelContactForce``, ``ResidualModelContactCoPPosition``,
``ResidualModelContactFrictionCone``, ``ResidualModelContactWrenchCone``) work unchanged on it.
The forces of all constraints, closures included, are in ``data.lambda_c``
(:meth:`DifferentialActionModelClosedLoopFwdDynamics.force` slices one out).

Memory: a Pinocchio ``Data`` holds the second-order derivative tensors of the dynamics (nv^3
entries each: about 6 MB for BattoBot, 11 MB for Wallaby), and the model needs three. The datas
of the nodes therefore own only their results (accelerations, forces, derivatives, costs) and
share the Pinocchio datas of a :class:`ClosedLoopWorkspace` (one per problem: the shooting
problem passes it to every node's model): ``calc`` fills the workspace at its state, and
``calcDiff`` refills it first when another node has used it since (one forward pass more per
node and iteration, about a tenth of a node's ``calcDiff``), instead of keeping 243 x 3 datas.

Example (a biped holding a pose in double support)::

    import crocoddyl
    import numpy as np
    from parawalk.dynamics import KinematicConstraint
    from parawalk.ocp import (ActuationModelJointSelection,
                              DifferentialActionModelClosedLoopFwdDynamics)
    from parawalk.robots import load

    robot = load("battobot", "complete")
    state = crocoddyl.StateMultibody(robot.model)
    actuation = ActuationModelJointSelection(state, robot.motor_v)
    feet = [KinematicConstraint.contact(robot.model, f, q=robot.q0, kd=100.0)
            for f in robot.feet_frames]
    costs = crocoddyl.CostModelSum(state, actuation.nu)
    x0 = np.concatenate([robot.q0, np.zeros(state.nv)])
    costs.addCost("x", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelState(state, x0, actuation.nu)), 1.0)
    costs.addCost("u", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelControl(state, actuation.nu)), 1e-3)
    dam = DifferentialActionModelClosedLoopFwdDynamics(
        state, actuation, feet + list(robot.closures), costs)
    node = crocoddyl.IntegratedActionModelEuler(dam, 0.01)
    problem = crocoddyl.ShootingProblem(x0, [node] * 50, node)
    solver = crocoddyl.SolverFDDP(problem)
    solver.solve([x0] * 51, problem.quasiStatic([x0] * 50), 100)
"""

from __future__ import annotations

from collections.abc import Sequence

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.dynamics import (
    ClosedLoopDynamics,
    ClosedLoopDynamicsData,
    KinematicConstraint,
)
from parawalk.dynamics.closed_loop_dynamics import (
    DEFAULT_ACCURACY,
    DEFAULT_MAX_ITER,
    DEFAULT_MU,
    require_finite,
    require_size,
)
from parawalk.dynamics.derivatives import require_backend, solved_derivatives


def check_state_control(nx: int, nu: int, x: np.ndarray, u: np.ndarray | None) -> None:
    """Raise ValueError, naming the input, unless ``x`` (and ``u`` when given) have the sizes
    ``nx`` (``nu``) and finite entries."""
    require_size("state x", x, nx)
    require_finite("state x", x)
    if u is not None:
        require_size("control u", u, nu)
        require_finite("control u", u)


def crocoddyl_contact(
    state: crocoddyl.StateMultibody, c: KinematicConstraint, nu: int
) -> crocoddyl.ContactModelAbstract:
    """The Crocoddyl contact model equivalent to the world contact ``c`` (its data carries the
    forces that the force-based residuals read)."""
    fid = state.pinocchio.getFrameId(c.frame1)
    gains = np.array([c.kp, c.kd])
    if c.size == 6:
        return crocoddyl.ContactModel6D(
            state, fid, c.placement2, pin.ReferenceFrame.LOCAL, nu, gains
        )
    return crocoddyl.ContactModel3D(
        state, fid, c.placement2.translation, pin.ReferenceFrame.LOCAL, nu, gains
    )


def closed_loop_parts(
    state: crocoddyl.StateMultibody,
    actuation: crocoddyl.ActuationModelAbstract,
    constraints: Sequence[KinematicConstraint | pin.RigidConstraintModel],
    costs: crocoddyl.CostModelSum,
    backend: str,
    accuracy: float,
    mu: float,
    max_iter: int,
) -> tuple[ClosedLoopDynamics, crocoddyl.ContactModelMultiple, list[tuple[str, int]]]:
    """What both implementations of the model build from their arguments, once checked (the
    costs' controls, the back-end): the constrained dynamics, the Crocoddyl contacts of the world
    contacts that name a frame, and those contacts' (name, constraint index)."""
    if costs.nu != actuation.nu:
        raise ValueError(
            f"costs are built for nu = {costs.nu} but the actuation has nu = {actuation.nu}"
        )
    dynamics = ClosedLoopDynamics(state.pinocchio, constraints, accuracy, mu, max_iter)
    require_backend(dynamics, backend)
    contacts = crocoddyl.ContactModelMultiple(state, actuation.nu)
    exposed = []
    for k, c in enumerate(dynamics.constraints):
        if c.is_contact and c.frame1 is not None:
            contacts.addContact(c.name, crocoddyl_contact(state, c, actuation.nu))
            exposed.append((c.name, k))
    return dynamics, contacts, exposed


class ClosedLoopWorkspace:
    """The Pinocchio datas that the nodes of a problem share (see the module docstring).

    Attributes:
        pinocchio: the kinematics and dynamics terms at the state of the last forward pass,
            which the costs and contacts of every node read.
        owner: the node data, state and control of that pass (``None``: none yet).
    """

    def __init__(self, model: pin.Model) -> None:
        self.model = model
        self.pinocchio = pin.Data(model)
        self.owner: tuple[object, np.ndarray, np.ndarray | None] | None = None
        self._dynamics: dict[tuple, ClosedLoopDynamicsData] = {}

    def dynamics_data(self, dynamics: ClosedLoopDynamics) -> ClosedLoopDynamicsData:
        """The constrained-dynamics workspace for constraints of the structure of
        ``dynamics``'s (their names, sizes and joints; placements and gains may differ: the
        workspace holds no constraint parameter)."""
        key = tuple((c.name, c.size, c.joint1, c.joint2) for c in dynamics.constraints)
        if key not in self._dynamics:
            self._dynamics[key] = dynamics.createData()
        return self._dynamics[key]

    def holds(self, data: object, x: np.ndarray, u: np.ndarray | None) -> bool:
        """Whether the last forward pass was that of ``data`` at ``(x, u)``."""
        if self.owner is None or self.owner[0] is not data:
            return False
        _, x0, u0 = self.owner
        same_u = (u is None and u0 is None) or (
            u is not None and u0 is not None and np.array_equal(u, u0)
        )
        return same_u and np.array_equal(x, x0)


class DifferentialActionModelClosedLoopFwdDynamics(crocoddyl.DifferentialActionModelAbstract):
    """Constrained forward dynamics of a closed-chain robot, with costs, for Crocoddyl.

    Args:
        state: multibody state of the (cut-open) kinematic tree.
        actuation: any Crocoddyl actuation model (full, floating base, joint selection...).
        constraints: foot contacts and loop closures (:class:`KinematicConstraint` or Pinocchio
            ``RigidConstraintModel``). Contacts whose ``frame1`` names a model frame are also
            exposed to Crocoddyl as contact data named after the constraint.
        costs: the cost sum, built for ``actuation.nu`` controls.
        backend: "analytical" (default) or "pinocchio", the derivative back-end; 3D loops
            between two moving joints need "analytical".
        accuracy, mu, max_iter: proximal settings of the constrained solve.
        workspace: the Pinocchio datas shared with the other nodes of the problem (default: a
            workspace of this model's own, shared by its datas).
    """

    def __init__(
        self,
        state: crocoddyl.StateMultibody,
        actuation: crocoddyl.ActuationModelAbstract,
        constraints: Sequence[KinematicConstraint | pin.RigidConstraintModel],
        costs: crocoddyl.CostModelSum,
        backend: str = "analytical",
        accuracy: float = DEFAULT_ACCURACY,
        mu: float = DEFAULT_MU,
        max_iter: int = DEFAULT_MAX_ITER,
        workspace: ClosedLoopWorkspace | None = None,
    ) -> None:
        self.dynamics, self.contacts, exposed = closed_loop_parts(
            state, actuation, constraints, costs, backend, accuracy, mu, max_iter
        )
        crocoddyl.DifferentialActionModelAbstract.__init__(self, state, actuation.nu, costs.nr)
        self.actuation = actuation
        self.costs = costs
        self.backend = backend
        self._exposed = [(name, self.dynamics.slices[name]) for name, _ in exposed]
        if workspace is not None and (
            workspace.model.nv != state.nv
            or list(workspace.model.names) != list(state.pinocchio.names)
        ):
            raise ValueError("the workspace belongs to another Pinocchio model")
        self.workspace = workspace or ClosedLoopWorkspace(state.pinocchio)

    @property
    def constraints(self) -> tuple[KinematicConstraint, ...]:
        """All constraints, in the order of the stacked forces ``lambda_c``."""
        return self.dynamics.constraints

    def force(self, data: DifferentialActionDataClosedLoopFwdDynamics, name: str) -> np.ndarray:
        """Force of constraint ``name`` in its frame F1, from the last ``calc``."""
        return data.lambda_c[self.dynamics.slices[name]]

    def createData(self) -> DifferentialActionDataClosedLoopFwdDynamics:
        """Allocate the data of this model."""
        return DifferentialActionDataClosedLoopFwdDynamics(self)

    def _check(self, x: np.ndarray, u: np.ndarray | None) -> None:
        check_state_control(self.state.nx, self.nu, x, u)

    def calc(
        self,
        data: DifferentialActionDataClosedLoopFwdDynamics,
        x: np.ndarray,
        u: np.ndarray | None = None,
    ) -> None:
        """Solve the constrained dynamics (``data.xout``, forces) and evaluate the costs.

        Without ``u`` (terminal node) only the costs are evaluated.
        """
        self._check(x, u)
        self._forward(data, x, u)
        if u is None:
            self.costs.calc(data.costs, x)
            data.cost = data.costs.cost
            return
        data.xout[:] = data.dynamics.ddq
        data.lambda_c[:] = data.dynamics.lambda_c
        data.joint.tau = data.actuation.tau
        data.joint.a = data.xout
        lam = data.lambda_c
        for name, rows in self._exposed:
            contact = data.contacts.contacts[name]
            f = lam[rows]
            contact.f = pin.Force(f) if f.size == 6 else pin.Force(f, np.zeros(3))
        self.costs.calc(data.costs, x, u)
        data.cost = data.costs.cost

    def _forward(
        self,
        data: DifferentialActionDataClosedLoopFwdDynamics,
        x: np.ndarray,
        u: np.ndarray | None,
    ) -> None:
        """Fill the shared workspace at ``(x, u)`` for ``data``: the kinematics and dynamics
        terms, and with ``u`` the actuation and the constrained dynamics."""
        model = self.state.pinocchio
        q, v = x[: model.nq], x[model.nq :]
        pin.computeAllTerms(model, data.pinocchio, q, v)
        pin.computeCentroidalMomentum(model, data.pinocchio)
        if u is not None:
            self.actuation.calc(data.actuation, x, u)
            self.dynamics.solve(data.dynamics, q, v, data.actuation.tau)
        self.workspace.owner = (data, np.array(x), None if u is None else np.array(u))

    def calcDiff(
        self,
        data: DifferentialActionDataClosedLoopFwdDynamics,
        x: np.ndarray,
        u: np.ndarray | None = None,
    ) -> None:
        """Derivatives of the dynamics (Fx, Fu), of the forces and of the costs.

        Assumes ``calc`` was called at the same ``(x, u)`` (its costs and forces are reused); the
        shared workspace is refilled if another node used it since.
        """
        if not self.workspace.holds(data, x, u):
            self._forward(data, x, u)
        if u is None:
            self.costs.calcDiff(data.costs, x)
            return
        nv = self.state.nv
        d = solved_derivatives(self.dynamics, data.dynamics, self.backend)
        self.actuation.calcDiff(data.actuation, x, u)
        # Crocoddyl returns single-column matrices as vectors: keep them 2D
        dtau_dx = data.actuation.dtau_dx
        dtau_du = np.reshape(data.actuation.dtau_du, (nv, self.nu))
        data.Fx[:, :nv] = d.ddq_dq
        data.Fx[:, nv:] = d.ddq_dv
        data.Fu = d.ddq_dtau @ dtau_du
        data.dlambda_dx[:, :nv] = d.dlambda_dq
        data.dlambda_dx[:, nv:] = d.dlambda_dv
        data.dlambda_du[:, :] = d.dlambda_dtau @ dtau_du
        if dtau_dx.any():  # state-dependent actuation; zero for the usual selection models
            data.Fx += d.ddq_dtau @ dtau_dx
            data.dlambda_dx += d.dlambda_dtau @ dtau_dx
        data.joint.dtau_dx = dtau_dx
        data.joint.dtau_du = dtau_du
        data.joint.da_dx = data.Fx
        data.joint.da_du = data.Fu
        for name, rows in self._exposed:
            contact = data.contacts.contacts[name]
            contact.df_dx = data.dlambda_dx[rows]
            contact.df_du = data.dlambda_du[rows]
        self.costs.calcDiff(data.costs, x, u)

    def quasiStatic(
        self,
        data: DifferentialActionDataClosedLoopFwdDynamics,
        x: np.ndarray,
        maxiter: int = 100,
        tol: float = 1e-9,
    ) -> np.ndarray:
        """Controls that hold the configuration of ``x`` at rest: Gauss-Newton on ``ddq = 0``.

        With the velocity set to zero, ``u`` is the minimum-norm minimiser of
        ``|ddq(q, 0, u)|``; this is exact after one step for an actuation linear in ``u``.
        Singular values of ``Fu`` below ``1e-8`` of the largest are treated as zero: an
        over-actuated closed chain (the biped in double support) has controls that produce
        internal forces only, and round-off must not be inverted along them.
        ``ShootingProblem.quasiStatic`` calls this method.
        """
        x_rest = np.array(x, dtype=float)
        x_rest[self.state.nq :] = 0.0
        u = np.zeros(self.nu)
        for _ in range(maxiter):
            self.calc(data, x_rest, u)
            self.calcDiff(data, x_rest, u)
            fu = np.reshape(data.Fu, (self.state.nv, self.nu))
            du = np.linalg.lstsq(fu, -data.xout, rcond=1e-8)[0]
            u += du
            if np.linalg.norm(du) <= tol:
                break
        return u


class DifferentialActionDataClosedLoopFwdDynamics(crocoddyl.DifferentialActionDataAbstract):
    """Data of :class:`DifferentialActionModelClosedLoopFwdDynamics`.

    Attributes:
        pinocchio: Pinocchio data seen by the costs (the workspace's: the kinematics at the
            state of the last forward pass).
        actuation, joint, contacts: Crocoddyl actuation, joint and contact data.
        multibody: the ``DataCollectorJointActMultibodyInContact`` given to the costs.
        costs: the cost data (sharing Lx, Lu, ... with this data).
        dynamics: workspace of the constrained dynamics (shared, like ``pinocchio``).
        lambda_c: stacked constraint forces of this node's last ``calc``; dlambda_dx,
            dlambda_du their derivatives.
    """

    def __init__(self, model: DifferentialActionModelClosedLoopFwdDynamics) -> None:
        crocoddyl.DifferentialActionDataAbstract.__init__(self, model)
        self.pinocchio = model.workspace.pinocchio
        self.actuation = model.actuation.createData()
        self.joint = crocoddyl.JointDataAbstract(model.state, model.actuation, model.nu)
        self.contacts = model.contacts.createData(self.pinocchio)
        self.multibody = crocoddyl.DataCollectorJointActMultibodyInContact(
            self.pinocchio, self.actuation, self.joint, self.contacts
        )
        self.costs = model.costs.createData(self.multibody)
        self.costs.shareMemory(self)
        self.dynamics = model.workspace.dynamics_data(model.dynamics)
        nc = model.dynamics.nc
        self.lambda_c = np.zeros(nc)
        self.dlambda_dx = np.zeros((nc, model.state.ndx))
        self.dlambda_du = np.zeros((nc, model.nu))
