"""Actuation on a chosen set of joints: the motors of a closed-chain robot.

A closed-chain biped has many more degrees of freedom than motors (the complete reference biped:
54 velocities, 12 motors); the passive joints of the linkages and the free-flyer receive no
torque. :class:`ActuationModelJointSelection` maps the control ``u`` (one torque per motor) to
the generalised torques ``tau = S^T u``, where ``S`` selects the given velocity indices.

Example::

    import crocoddyl
    from parawalk.ocp import ActuationModelJointSelection
    from parawalk.robots import load

    robot = load("battobot", "complete")
    state = crocoddyl.StateMultibody(robot.model)
    motors = [robot.joint_id(name) for name in robot.motor_joints]
    actuation = ActuationModelJointSelection.from_joints(state, motors)
    # the same from the motors' velocity indices:
    assert list(ActuationModelJointSelection(state, robot.motor_v).v_indices) == list(
        actuation.v_indices
    )
"""

from __future__ import annotations

from collections.abc import Sequence

import crocoddyl
import numpy as np

from parawalk.ocp import _native


class ActuationModelJointSelection(_native.ActuationModelJointSelection):
    """``tau = S^T u``: the control drives the listed velocity indices one to one.

    The model is C++ (``parawalk/ocp/native``): Crocoddyl calls it without going through
    Python. Its data has the constant ``dtau_du = S^T``; ``dtau_dx = 0``.

    Attributes:
        v_indices: the actuated velocity indices, one per control.
    """

    def __init__(self, state: crocoddyl.StateMultibody, v_indices: Sequence[int]) -> None:
        indices = np.asarray(v_indices, dtype=int)
        nv = state.nv
        if indices.ndim != 1 or indices.size == 0:
            raise ValueError("v_indices must be a non-empty list of velocity indices")
        if indices.min() < 0 or indices.max() >= nv:
            raise ValueError(f"v_indices must lie in [0, {nv}), got {indices.tolist()}")
        if np.unique(indices).size != indices.size:
            raise ValueError(f"v_indices has repeated entries: {indices.tolist()}")
        super().__init__(state, [int(i) for i in indices])
        self.v_indices = indices

    @classmethod
    def from_joints(
        cls, state: crocoddyl.StateMultibody, joint_ids: Sequence[int]
    ) -> ActuationModelJointSelection:
        """Actuate every velocity of the given (Pinocchio) joints, in that order."""
        model = state.pinocchio
        indices: list[int] = []
        for jid in joint_ids:
            if not 0 < jid < model.njoints:
                raise ValueError(f"joint {jid} is not a moving joint of model {model.name!r}")
            joint = model.joints[jid]
            indices.extend(range(joint.idx_v, joint.idx_v + joint.nv))
        return cls(state, indices)
