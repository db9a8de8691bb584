"""Forward dynamics of a kinematic tree closed by bilateral constraints (paper eq. 4).

Given the state ``(q, v)`` and the joint torques ``tau``, :class:`ClosedLoopDynamics` solves

    [ M   J^T ] [ ddq     ]   [ tau - b        ]
    [ J   0   ] [ -lambda ] = [ -a_0 - Baumgarte ]

for the accelerations ``ddq`` and the constraint forces ``lambda`` (stacked in constraint
order), with ``J`` the constraint Jacobian and ``a_0`` the acceleration drift of every
constraint (see :mod:`parawalk.dynamics.constraints` for the conventions). The system is solved
by Pinocchio's proximal algorithm (``pinocchio.constraintDynamics``), which iterates on the
regularised system with ``mu`` until the fixed point: it gives the exact solution when the
constraint rows are independent and the least-squares one when they are redundant (a planar
four-bar closed by a 6D weld), where a plain KKT solve returns NaN. The fixed point does not
depend on ``mu``; ``mu`` only trades conditioning for iterations.

Example::

    dyn = ClosedLoopDynamics(model, [foot, knee_loop])
    data = dyn.createData()
    ddq = dyn.forward(data, q, v, tau)
    f_knee = dyn.force(data, "knee_loop")
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from parawalk.dynamics.constraints import KinematicConstraint, as_constraint

DEFAULT_ACCURACY = 1e-12
DEFAULT_MU = 1e-6
DEFAULT_MAX_ITER = 50


def require_finite(name: str, value: np.ndarray) -> None:
    """Raise ValueError naming ``name`` and the offending indices when ``value`` is not finite."""
    bad = np.flatnonzero(~np.isfinite(value))
    if bad.size:
        raise ValueError(f"{name} has non-finite entries at indices {bad.tolist()}")


def require_size(name: str, value: np.ndarray, size: int) -> None:
    """Raise ValueError when the vector ``value`` does not have ``size`` entries."""
    if np.shape(value) != (size,):
        raise ValueError(f"{name} must be a vector of size {size}, got shape {np.shape(value)}")


def _check_depth_first(model: pin.Model) -> None:
    """Raise ValueError unless the joints of ``model`` are numbered depth first.

    Pinocchio's derivative algorithms assume every subtree occupies a contiguous range of
    joints; a model built by hand in another order gives silently wrong derivatives.
    """
    for i in range(2, model.njoints):
        if model.parents[i] not in model.supports[i - 1]:
            raise ValueError(
                f"joints of model {model.name!r} are not in depth-first order: joint "
                f"{model.names[i]!r} follows {model.names[i - 1]!r} but its parent is "
                f"{model.names[model.parents[i]]!r}; add the joints of each subtree together")


class ClosedLoopDynamicsData:
    """Workspace of :class:`ClosedLoopDynamics`: one per thread / shooting node.

    Attributes:
        pinocchio: Pinocchio data used by ``constraintDynamics`` (and by the "pinocchio"
            derivative back-end, which reads what the forward pass left in it).
        kinematics: Pinocchio data used by the analytical derivative back-end.
        fext: per-joint constraint forces, workspace of the analytical back-end.
        constraint_datas: Pinocchio constraint datas, one per constraint.
        settings: proximal settings; after a solve, ``settings.iter`` is the iteration count.
        ddq: accelerations of the last solve.
        lambda_c: stacked constraint forces of the last solve.
    """

    def __init__(self, dynamics: ClosedLoopDynamics) -> None:
        model = dynamics.model
        self.pinocchio = model.createData()
        self.kinematics = model.createData()
        self.fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            self.fext.append(pin.Force.Zero())
        self.constraint_datas = pin.StdVec_RigidConstraintData()
        for rcm in dynamics.rigid_models:
            self.constraint_datas.append(rcm.createData())
        pin.initConstraintDynamics(model, self.pinocchio, dynamics.rigid_models,
                                   self.constraint_datas)
        self.settings = pin.ProximalSettings(dynamics.accuracy, dynamics.mu, dynamics.max_iter)
        self.ddq = np.zeros(model.nv)
        self.lambda_c = np.zeros(dynamics.nc)


class ClosedLoopDynamics:
    """Constrained forward dynamics of ``model`` under foot contacts and loop closures.

    Args:
        model: the kinematic tree (loops cut open).
        constraints: contacts and closures, as :class:`KinematicConstraint` or Pinocchio
            ``RigidConstraintModel`` (LOCAL). Names must be unique.
        accuracy: stopping tolerance of the proximal iterations.
        mu: proximal regularisation; about 1e-6 handles redundant rows in a few iterations.
        max_iter: iteration cap of the proximal solver.
    """

    def __init__(self, model: pin.Model,
                 constraints: Sequence[KinematicConstraint | pin.RigidConstraintModel],
                 accuracy: float = DEFAULT_ACCURACY, mu: float = DEFAULT_MU,
                 max_iter: int = DEFAULT_MAX_ITER) -> None:
        if not mu > 0.0:
            raise ValueError(f"mu must be > 0, got {mu}")
        _check_depth_first(model)
        self.model = model
        self.constraints = tuple(as_constraint(model, c) for c in constraints)
        names = [c.name for c in self.constraints]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"constraint names must be unique, repeated: {duplicates}")
        for c in self.constraints:
            if c.kind == "3D" and not c.is_contact:
                raise ValueError(f"constraint {c.name!r}: 3D closures between two moving joints "
                                 "are not supported; close the loop with a 6D constraint")
        self.accuracy = accuracy
        self.mu = mu
        self.max_iter = max_iter
        self.rigid_models = pin.StdVec_RigidConstraintModel()
        for c in self.constraints:
            self.rigid_models.append(c.rigid_constraint_model(model))
        offsets = np.cumsum([0] + [c.size for c in self.constraints])
        self.slices = {c.name: slice(int(offsets[i]), int(offsets[i + 1]))
                       for i, c in enumerate(self.constraints)}
        self.nc = int(offsets[-1])
        self.constrained_joints = sorted({j for c in self.constraints for j in (c.joint1, c.joint2)
                                          if j > 0})

    def createData(self) -> ClosedLoopDynamicsData:
        """Allocate a workspace for this model."""
        return ClosedLoopDynamicsData(self)

    def forward(self, data: ClosedLoopDynamicsData, q: np.ndarray, v: np.ndarray,
                tau: np.ndarray) -> np.ndarray:
        """Check the inputs, then solve the constrained dynamics; returns ``data.ddq``."""
        model = self.model
        for name, value, size in (("q", q, model.nq), ("v", v, model.nv), ("tau", tau, model.nv)):
            require_size(name, value, size)
            require_finite(name, value)
        return self.solve(data, q, v, tau)

    def solve(self, data: ClosedLoopDynamicsData, q: np.ndarray, v: np.ndarray,
              tau: np.ndarray) -> np.ndarray:
        """Solve the constrained dynamics without input checks (hot path of the OCP)."""
        data.ddq[:] = pin.constraintDynamics(self.model, data.pinocchio, q, v, tau,
                                             self.rigid_models, data.constraint_datas,
                                             data.settings)
        data.lambda_c[:] = data.pinocchio.lambda_c
        return data.ddq

    def force(self, data: ClosedLoopDynamicsData, name: str) -> np.ndarray:
        """Force of constraint ``name`` (6 or 3 entries, expressed in its frame F1)."""
        return data.lambda_c[self.slices[name]]
