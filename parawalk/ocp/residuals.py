"""Residuals of the walking OCP that Crocoddyl does not provide, with analytic derivatives.

* :class:`ResidualModelCoMVelocity`: ``r = v_com(q, v) - v_ref`` (3), the CoM-velocity tracking
  that drives the walk toward the commanded speed.
* :class:`ResidualModelFlyHigh`: ``r = exp(-slope (z - z_ground)) * v_xy`` (2), the horizontal
  velocity of a swing foot weighted by an exponential of its altitude: it is cheap to move the
  foot forward only once it is lifted, which makes the foot lift without an altitude target.
* :class:`ResidualModelLoopClosure`: ``r = Log(1M2)`` of every loop closure (6 per closure), the
  position-level opening of the loops, which the closed-loop dynamics only hold at the
  acceleration level (Baumgarte gains), so that a cost can keep them shut.

The first two have compiled counterparts, which the OCP uses by default
(:mod:`parawalk.ocp.compiled`, checked against these in ``tests/test_compiled.py``). These
compute on a private Pinocchio data: they need the kinematic derivatives
(``computeForwardKinematicsDerivatives``), which the Python closed-loop action model does not
leave in its shared data, and computing them privately keeps that data untouched for the other
costs. That data is a scratch space, one per model and per
thread (Crocoddyl evaluates the nodes on several threads), not one per node: a Pinocchio data
of the complete biped takes about 6 MB, and the reference walk has 242 nodes. Each ``calc`` /
``calcDiff`` recomputes what it reads from it. They work under any differential action model
whose data collector is a ``DataCollectorMultibody``.
"""

from __future__ import annotations

import threading

import crocoddyl
import numpy as np
import pinocchio as pin

from parawalk.robots.closed_loop_kinematics import closure_jacobian, closure_residual

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
LOCAL = pin.ReferenceFrame.LOCAL
MAX_EXPONENT = 30.0
_SCRATCH = threading.local()


def scratch_data(model: pin.Model) -> pin.Data:
    """A Pinocchio data of ``model`` private to the calling thread (created on first use)."""
    datas = getattr(_SCRATCH, "datas", None)
    if datas is None:
        datas = _SCRATCH.datas = {}
    entry = datas.get(id(model))
    if entry is None or entry[0] is not model:
        entry = datas[id(model)] = (model, model.createData())
    return entry[1]


class ScratchResidualData(crocoddyl.ResidualDataAbstract):
    """Data of a residual that computes on the thread's scratch Pinocchio data (see the module
    docstring) rather than on the collector's."""

    def __init__(
        self, model: crocoddyl.ResidualModelAbstract, collector: crocoddyl.DataCollectorAbstract
    ) -> None:
        crocoddyl.ResidualDataAbstract.__init__(self, model, collector)
        self.model_pinocchio = model.state.pinocchio

    @property
    def pinocchio(self) -> pin.Data:
        """The calling thread's scratch data of the model."""
        return scratch_data(self.model_pinocchio)


class ResidualModelCoMVelocity(crocoddyl.ResidualModelAbstract):
    """Centre-of-mass velocity minus a reference, in the world frame.

    Args:
        state: multibody state.
        vref: reference CoM velocity (3,), world frame.
        nu: control dimension.
    """

    def __init__(self, state: crocoddyl.StateMultibody, vref: np.ndarray, nu: int) -> None:
        crocoddyl.ResidualModelAbstract.__init__(self, state, 3, nu, True, True, False)
        self.vref = np.asarray(vref, dtype=float).reshape(3).copy()

    def calc(
        self, data: ResidualDataCoMVelocity, x: np.ndarray, u: np.ndarray | None = None
    ) -> None:
        """Residual: CoM velocity minus the reference."""
        model, nq = self.state.pinocchio, self.state.nq
        pin.centerOfMass(model, data.pinocchio, x[:nq], x[nq:])
        data.r[:] = data.pinocchio.vcom[0] - self.vref

    def calcDiff(
        self, data: ResidualDataCoMVelocity, x: np.ndarray, u: np.ndarray | None = None
    ) -> None:
        """Jacobian of the residual with respect to the state."""
        model, nq, nv = self.state.pinocchio, self.state.nq, self.state.nv
        q, v = x[:nq], x[nq:]
        pin.computeForwardKinematicsDerivatives(model, data.pinocchio, q, v, data.zero_a)
        pin.centerOfMass(model, data.pinocchio, q, v)
        data.Rx[:, :nv] = pin.getCenterOfMassVelocityDerivatives(model, data.pinocchio)
        data.Rx[:, nv:] = pin.jacobianCenterOfMass(model, data.pinocchio, q, False)

    def createData(self, collector: crocoddyl.DataCollectorAbstract) -> ResidualDataCoMVelocity:
        """The residual's data, sharing the collector's Pinocchio data."""
        return ResidualDataCoMVelocity(self, collector)


class ResidualDataCoMVelocity(ScratchResidualData):
    """Data of :class:`ResidualModelCoMVelocity`."""

    def __init__(
        self, model: ResidualModelCoMVelocity, collector: crocoddyl.DataCollectorAbstract
    ) -> None:
        ScratchResidualData.__init__(self, model, collector)
        self.zero_a = np.zeros(model.state.nv)


class ResidualModelFlyHigh(crocoddyl.ResidualModelAbstract):
    """Horizontal foot velocity damped by the foot altitude: ``exp(-slope (z - z0)) v_xy``.

    Args:
        state: multibody state.
        frame_id: the foot (sole) frame.
        slope: decay rate of the weight with altitude (1/m); 75 in the reference OCP.
        nu: control dimension.
        ground_height: altitude ``z0`` of the ground under the swing foot.
    """

    def __init__(
        self,
        state: crocoddyl.StateMultibody,
        frame_id: int,
        slope: float,
        nu: int,
        ground_height: float = 0.0,
    ) -> None:
        crocoddyl.ResidualModelAbstract.__init__(self, state, 2, nu, True, True, False)
        self.frame_id = int(frame_id)
        self.slope = float(slope)
        self.ground_height = float(ground_height)

    def calc(self, data: ResidualDataFlyHigh, x: np.ndarray, u: np.ndarray | None = None) -> None:
        """Residual: the foot's horizontal velocity, weighted by its height above the ground."""
        model, nq = self.state.pinocchio, self.state.nq
        pd = data.pinocchio
        pin.forwardKinematics(model, pd, x[:nq], x[nq:])
        pin.updateFramePlacement(model, pd, self.frame_id)
        z = pd.oMf[self.frame_id].translation[2]
        # Clipped so that a foot far below the ground during a line search does not overflow.
        data.weight = np.exp(min(-self.slope * (z - self.ground_height), MAX_EXPONENT))
        data.vxy = pin.getFrameVelocity(model, pd, self.frame_id, LWA).linear[:2]
        data.r[:] = data.weight * data.vxy

    def calcDiff(
        self, data: ResidualDataFlyHigh, x: np.ndarray, u: np.ndarray | None = None
    ) -> None:
        """Jacobian of the residual with respect to the state."""
        model, nq, nv = self.state.pinocchio, self.state.nq, self.state.nv
        pd = data.pinocchio
        pin.computeForwardKinematicsDerivatives(model, pd, x[:nq], x[nq:], data.zero_a)
        pin.updateFramePlacement(model, pd, self.frame_id)
        # Pinocchio's LOCAL_WORLD_ALIGNED velocity derivatives are not the derivatives of the
        # world-aligned velocity; differentiate R v_local instead: d(R v) = R dv - R [v]x J_ang.
        dv_dq, dv_dv = pin.getFrameVelocityDerivatives(model, pd, self.frame_id, LOCAL)
        jac = pin.getFrameJacobian(model, pd, self.frame_id, LOCAL)
        rot = pd.oMf[self.frame_id].rotation
        v_local = pin.getFrameVelocity(model, pd, self.frame_id, LOCAL).linear
        dvw_dq = rot @ (dv_dq[:3] - pin.skew(v_local) @ jac[3:])
        dz_dq = (rot @ jac[:3])[2]
        w = data.weight
        data.Rx[:, :nv] = w * dvw_dq[:2] - self.slope * w * np.outer(data.vxy, dz_dq)
        data.Rx[:, nv:] = w * (rot @ dv_dv[:3])[:2]

    def createData(self, collector: crocoddyl.DataCollectorAbstract) -> ResidualDataFlyHigh:
        """The residual's data, sharing the collector's Pinocchio data."""
        return ResidualDataFlyHigh(self, collector)


class ResidualDataFlyHigh(ScratchResidualData):
    """Data of :class:`ResidualModelFlyHigh`: the altitude weight and the horizontal velocity
    of the last ``calc``."""

    def __init__(
        self, model: ResidualModelFlyHigh, collector: crocoddyl.DataCollectorAbstract
    ) -> None:
        ScratchResidualData.__init__(self, model, collector)
        self.zero_a = np.zeros(model.state.nv)
        self.weight = 1.0
        self.vxy = np.zeros(2)


class ResidualModelLoopClosure(crocoddyl.ResidualModelAbstract):
    """Stacked ``Log(1M2)`` of the loop closures (6 rows each): zero when every loop is shut.

    Args:
        state: multibody state of the complete model.
        closures: the loop closures (``RigidConstraintModel``, as the robot's).
        nu: control dimension.
    """

    def __init__(
        self,
        state: crocoddyl.StateMultibody,
        closures: list[pin.RigidConstraintModel],
        nu: int,
    ) -> None:
        crocoddyl.ResidualModelAbstract.__init__(
            self, state, 6 * len(closures), nu, True, False, False
        )
        self.closures = list(closures)

    def calc(
        self, data: ResidualDataLoopClosure, x: np.ndarray, u: np.ndarray | None = None
    ) -> None:
        """Residual: the closures' relative placements' logarithms."""
        model, nq = self.state.pinocchio, self.state.nq
        data.r[:] = closure_residual(model, data.pinocchio, self.closures, x[:nq])

    def calcDiff(
        self, data: ResidualDataLoopClosure, x: np.ndarray, u: np.ndarray | None = None
    ) -> None:
        """Jacobian with respect to the configuration (the velocity does not enter)."""
        model, nq, nv = self.state.pinocchio, self.state.nq, self.state.nv
        data.Rx[:, :nv] = closure_jacobian(model, data.pinocchio, self.closures, x[:nq])[1]

    def createData(self, collector: crocoddyl.DataCollectorAbstract) -> ResidualDataLoopClosure:
        """The residual's data."""
        return ResidualDataLoopClosure(self, collector)


class ResidualDataLoopClosure(ScratchResidualData):
    """Data of :class:`ResidualModelLoopClosure`."""

    def __init__(
        self, model: ResidualModelLoopClosure, collector: crocoddyl.DataCollectorAbstract
    ) -> None:
        ScratchResidualData.__init__(self, model, collector)
