"""Receding-horizon optimal control on the closed-loop model: FDDP over a window of a walking
problem's nodes, re-solved every node from the measured state.

A :class:`RecedingHorizon` keeps a ``crocoddyl.ShootingProblem`` of ``horizon`` nodes of a
:class:`~parawalk.ocp.WalkingProblem` (the contact schedule and the costs of the gait, node by
node; past the gait's last node, its last node again) and a terminal node that pulls the state
toward the reference trajectory's state at the window's end. Each :meth:`tick` sets the
measured state as the window's first state and runs at most ``max_iter`` FDDP iterations
from the previous solution; :meth:`shift` then moves the window one node on
(``ShootingProblem.circularAppend``) and shifts the warm start by one node, its last state and
control repeated. Between ticks the first control is applied with FDDP's Riccati feedback,
``u = u* - K diff(x*, x)`` (:meth:`Plan.control`), at the physics rate.
"""

from __future__ import annotations

from dataclasses import dataclass

import crocoddyl
import numpy as np

from parawalk.ocp.fddp import limit_blas_threads, make_solver, openmp_threads
from parawalk.ocp.problem import WalkingProblem


@dataclass(frozen=True)
class MpcCfg:
    """The receding horizon."""

    #: nodes of the window (of the gait's node duration ``gait.dt`` each)
    horizon: int = 34
    #: FDDP iterations per tick, a fixed budget (what each budget walks: docs/benchmark.md)
    max_iter: int = 3
    #: FDDP's regularisation at each tick (a warm start is near an optimum)
    reg_init: float = 1e-6
    #: physics steps per node (the plant's time step is ``gait.dt / substeps``)
    substeps: int = 8

    def __post_init__(self) -> None:
        if self.horizon < 1 or self.max_iter < 1 or self.substeps < 1:
            raise ValueError(
                f"horizon, max_iter and substeps must be positive, got {self.horizon}, "
                f"{self.max_iter} and {self.substeps}"
            )
        if not self.reg_init > 0.0:
            raise ValueError(f"reg_init must be positive, not {self.reg_init}")


@dataclass(frozen=True)
class Plan:
    """The first node of a tick's solution: what the plant applies until the next tick.

    Attributes:
        u: the first control (motor torques).
        K: its Riccati feedback gain (``nu x ndx``).
        x: the planned states at the start and at the end of the node.
        state: the model's state space (its ``diff`` and ``integrate``).
    """

    u: np.ndarray
    K: np.ndarray
    x: tuple[np.ndarray, np.ndarray]
    state: crocoddyl.StateAbstract

    def control(self, x: np.ndarray, fraction: float) -> np.ndarray:
        """The control at state ``x``, ``fraction`` of the node after the tick: the first
        control with the feedback on the state's distance to the plan, interpolated along the
        node."""
        start, end = self.x
        planned = self.state.integrate(start, fraction * self.state.diff(start, end))
        return self.u - self.K @ self.state.diff(planned, x)


class RecedingHorizon:
    """FDDP on a moving window of ``problem``'s nodes, warm-started from the previous solve.

    Args:
        problem: the walking problem whose nodes (contacts, costs) the window runs over.
        xs, us: its reference trajectory (a solution of it, or a guess): the first warm start
            and the terminal node's targets; as long as the problem (``T + 1`` states).
        cfg: the horizon.
    """

    def __init__(
        self,
        problem: WalkingProblem,
        xs: list[np.ndarray] | np.ndarray,
        us: list[np.ndarray] | np.ndarray,
        cfg: MpcCfg | None = None,
    ) -> None:
        self.cfg = cfg or MpcCfg()
        self.walking = problem
        n = len(problem.running_models)
        if len(xs) != n + 1 or len(us) != n:
            raise ValueError(
                f"the reference has {len(xs)} states and {len(us)} controls; the problem has "
                f"{n + 1} and {n}"
            )
        self.reference_xs = [np.array(x, dtype=float) for x in xs]
        self.reference_us = [np.array(u, dtype=float) for u in us]
        self.node = 0
        h = self.cfg.horizon
        models = [self._model(k) for k in range(h)]
        self.terminal = problem.state_terminal_model(self._reference_x(h))
        self.problem = crocoddyl.ShootingProblem(self.reference_xs[0], models, self.terminal)
        self.solver = make_solver(self.problem)
        self.xs = [self._reference_x(k) for k in range(h + 1)]
        self.us = [self._reference_u(k) for k in range(h)]
        limit_blas_threads(1)

    # ----- the reference past its end: its last node held -------------------------------------
    def _model(self, k: int) -> crocoddyl.ActionModelAbstract:
        models = self.walking.running_models
        return models[min(k, len(models) - 1)]

    def _reference_x(self, k: int) -> np.ndarray:
        return self.reference_xs[min(k, len(self.reference_xs) - 1)].copy()

    def _reference_u(self, k: int) -> np.ndarray:
        return self.reference_us[min(k, len(self.reference_us) - 1)].copy()

    # ----- the loop ---------------------------------------------------------------------------
    def tick(self, x: np.ndarray) -> Plan:
        """Solve the window from the measured state ``x`` (the window's first state is
        replaced by it in the warm start); the plan of its first node."""
        self.problem.x0 = np.asarray(x, dtype=float)
        self.xs[0] = self.problem.x0.copy()
        with openmp_threads(1):
            self.solver.solve(self.xs, self.us, self.cfg.max_iter, False, self.cfg.reg_init)
        self.xs = [np.array(v) for v in self.solver.xs]
        self.us = [np.array(u) for u in self.solver.us]
        return Plan(
            u=self.us[0].copy(),
            K=np.array(self.solver.K[0]),
            x=(self.xs[0].copy(), self.xs[1].copy()),
            state=self.walking.state,
        )

    def shift(self) -> None:
        """Move the window one node on: its next node appended, its first dropped; the warm
        start shifted by one node (its last state and control repeated)."""
        self.node += 1
        h = self.cfg.horizon
        model = self._model(self.node + h - 1)
        self.problem.circularAppend(model, model.createData())
        residual = self.terminal.differential.costs.costs["terminal_state"].cost.residual
        residual.reference = self._reference_x(self.node + h)
        self.xs = [*self.xs[1:], self.xs[-1].copy()]
        self.us = [*self.us[1:], self.us[-1].copy()]
