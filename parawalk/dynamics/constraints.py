"""Bilateral kinematic constraints: foot contacts and loop closures.

A :class:`KinematicConstraint` ties a frame ``F1`` rigidly attached to ``joint1`` (at
``placement1`` in that joint's frame) to a frame ``F2`` attached to ``joint2`` (at
``placement2``). ``joint2 = 0`` is the world: the constraint is then a contact of ``F1`` with
the environment, with ``placement2`` its reference placement in the world. A 6D constraint
enforces ``Log(1M2) = 0`` (paper eq. 7); a 3D one only the coincidence of the two origins,
rotation free: between two moving joints it is a spherical joint closed by a constraint.

The constraint is enforced in acceleration with an optional Baumgarte correction,

    a_c + Kd * nu_c + Kp * e = 0,    e = -Log(1M2) (6D)  or  e = -1p2 (3D).

For a 6D constraint ``nu_c = 1nu_1 - 1X_2 2nu_2`` is the relative spatial velocity expressed in
``F1`` (eq. 8) and ``a_c`` its time derivative (eq. 9). For a 3D one ``nu_c = v_1 - 1R2 v_2`` is
the velocity of the origin of F1 minus that of F2 and ``a_c = A_1 - 1R2 A_2`` the difference of
their classical accelerations ``A_i = a_i,lin + w_i x v_i``, all in ``F1``: the rows are the
world-frame gap ``o_p1 - o_p2`` and its derivatives rotated into ``F1``. These are Pinocchio's
conventions for ``RigidConstraintModel(..., ReferenceFrame.LOCAL)`` and Crocoddyl's for
``ContactModel6D`` / ``ContactModel3D`` with ``LOCAL`` frames: the force ``lambda`` of a
constraint is the wrench (3D: the force at the origin of F1) applied by the constraint on the
body of ``joint1``, expressed in ``F1``; its opposite acts on the body of ``joint2`` (3D: at the
origin of F2).

Example::

    feet = [KinematicConstraint.contact(model, "left_sole", q=q0, kd=100.0)]
    knee = KinematicConstraint.closure(model, "rod_lock_a", "rod_lock_b")
    ball = KinematicConstraint.closure(model, "crank_tip", "rod_tip", kind="3D")
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

KINDS: dict[str, pin.ContactType] = {
    "6D": pin.ContactType.CONTACT_6D,
    "3D": pin.ContactType.CONTACT_3D,
}


def _frame_id(model: pin.Model, name: str) -> int:
    """Index of the frame ``name`` in ``model``, or a ValueError naming the missing frame."""
    if not model.existFrame(name):
        raise ValueError(f"unknown frame {name!r}: model {model.name!r} has no frame of that name")
    return model.getFrameId(name)


@dataclass(frozen=True)
class KinematicConstraint:
    """One bilateral constraint between frame F1 (on ``joint1``) and F2 (on ``joint2``).

    Attributes:
        name: unique name; used as the Crocoddyl contact name for contacts.
        joint1: index of the joint carrying F1 (a moving joint).
        placement1: placement of F1 in the frame of ``joint1``.
        joint2: index of the joint carrying F2; 0 is the world (a contact).
        placement2: placement of F2 in the frame of ``joint2`` (in the world for a contact).
        kind: "6D" (weld, 6 rows) or "3D" (coincident points, 3 rows).
        kp: Baumgarte gain on the placement error (1/s^2).
        kd: Baumgarte gain on the velocity error (1/s).
        frame1: name of a model frame located at F1, when there is one (contacts need it to be
            exposed to Crocoddyl's force residuals).
    """

    name: str
    joint1: int
    placement1: pin.SE3
    joint2: int = 0
    placement2: pin.SE3 = field(default_factory=pin.SE3.Identity)
    kind: str = "6D"
    kp: float = 0.0
    kd: float = 0.0
    frame1: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(
                f"constraint {self.name!r}: kind must be one of {list(KINDS)}, got {self.kind!r}"
            )
        if self.joint1 <= 0:
            raise ValueError(
                f"constraint {self.name!r}: joint1 must be a moving joint (> 0); "
                "put the world as joint2"
            )
        if self.joint1 == self.joint2:
            raise ValueError(
                f"constraint {self.name!r}: both frames are on joint {self.joint1}; "
                "a constraint needs two different bodies"
            )
        for gain in ("kp", "kd"):
            value = getattr(self, gain)
            if not np.isfinite(value) or value < 0.0:
                raise ValueError(
                    f"constraint {self.name!r}: {gain} must be finite and >= 0, got {value}"
                )

    @property
    def size(self) -> int:
        """Number of constraint rows (6 or 3)."""
        return 6 if self.kind == "6D" else 3

    @property
    def is_contact(self) -> bool:
        """True when F2 is fixed in the world."""
        return self.joint2 == 0

    def check_model(self, model: pin.Model) -> None:
        """Raise ValueError when the joints of this constraint do not exist in ``model``."""
        for attr in ("joint1", "joint2"):
            index = getattr(self, attr)
            if not 0 <= index < model.njoints:
                raise ValueError(
                    f"constraint {self.name!r}: {attr} = {index} is not a joint of "
                    f"model {model.name!r} ({model.njoints} joints)"
                )

    def rigid_constraint_model(self, model: pin.Model) -> pin.RigidConstraintModel:
        """The equivalent Pinocchio constraint (LOCAL frame, same Baumgarte gains)."""
        self.check_model(model)
        rcm = pin.RigidConstraintModel(
            KINDS[self.kind],
            model,
            self.joint1,
            self.placement1,
            self.joint2,
            self.placement2,
            pin.ReferenceFrame.LOCAL,
        )
        rcm.name = self.name
        rcm.m_baumgarte_parameters.Kp = self.kp
        rcm.m_baumgarte_parameters.Kd = self.kd
        return rcm

    @classmethod
    def contact(
        cls,
        model: pin.Model,
        frame: str,
        reference: pin.SE3 | None = None,
        q: np.ndarray | None = None,
        kind: str = "6D",
        kp: float = 0.0,
        kd: float = 0.0,
        name: str | None = None,
    ) -> KinematicConstraint:
        """A contact of model frame ``frame`` with the world.

        The reference placement (the target of the Baumgarte term) is ``reference``, or the
        placement of the frame at configuration ``q``; exactly one of them must be given.
        """
        if (reference is None) == (q is None):
            raise ValueError(f"contact {frame!r}: give exactly one of reference and q")
        fid = _frame_id(model, frame)
        fr = model.frames[fid]
        if reference is None:
            data = model.createData()
            pin.framesForwardKinematics(model, data, q)
            reference = data.oMf[fid]
        return cls(
            name=name or frame,
            joint1=fr.parentJoint,
            placement1=pin.SE3(fr.placement),
            joint2=0,
            placement2=pin.SE3(reference),
            kind=kind,
            kp=kp,
            kd=kd,
            frame1=frame,
        )

    @classmethod
    def closure(
        cls,
        model: pin.Model,
        frame1: str,
        frame2: str,
        closed_at: np.ndarray | None = None,
        kind: str = "6D",
        kp: float = 0.0,
        kd: float = 0.0,
        name: str | None = None,
    ) -> KinematicConstraint:
        """A loop closure welding model frame ``frame1`` to model frame ``frame2``.

        By default the loop is closed when the two frames coincide (their origins, for
        ``kind="3D"``). With ``closed_at`` the closure is instead defined at the relative
        placement the two frames have at that configuration, so that ``closed_at`` lies on the
        constraint manifold.
        """
        f1, f2 = (model.frames[_frame_id(model, f)] for f in (frame1, frame2))
        if f1.parentJoint == f2.parentJoint:
            raise ValueError(
                f"frames {frame1!r} and {frame2!r} are both on joint "
                f"{model.names[f1.parentJoint]!r}: a closure needs two different "
                "joints"
            )
        placement2 = pin.SE3(f2.placement)
        if closed_at is not None:
            data = model.createData()
            pin.forwardKinematics(model, data, closed_at)
            placement2 = data.oMi[f2.parentJoint].actInv(data.oMi[f1.parentJoint] * f1.placement)
        return cls(
            name=name or f"{frame1}__{frame2}",
            joint1=f1.parentJoint,
            placement1=pin.SE3(f1.placement),
            joint2=f2.parentJoint,
            placement2=placement2,
            kind=kind,
            kp=kp,
            kd=kd,
            frame1=frame1,
        )

    @classmethod
    def from_rigid_constraint_model(
        cls, model: pin.Model, rcm: pin.RigidConstraintModel, name: str | None = None
    ) -> KinematicConstraint:
        """Convert a Pinocchio ``RigidConstraintModel`` (LOCAL frame, 6D or 3D)."""
        label = name or rcm.name or f"{model.names[rcm.joint1_id]}__{model.names[rcm.joint2_id]}"
        if rcm.reference_frame != pin.ReferenceFrame.LOCAL:
            raise ValueError(
                f"constraint {label!r}: only LOCAL constraints are supported, got "
                f"{rcm.reference_frame}"
            )
        kinds = {v: k for k, v in KINDS.items()}
        if rcm.type not in kinds:
            raise ValueError(f"constraint {label!r}: unsupported contact type {rcm.type}")
        frame1 = next(
            (
                f.name
                for f in model.frames
                if f.parentJoint == rcm.joint1_id
                and f.placement.isApprox(rcm.joint1_placement, 1e-12)
            ),
            None,
        )
        gains = rcm.m_baumgarte_parameters
        return cls(
            name=label,
            joint1=rcm.joint1_id,
            placement1=pin.SE3(rcm.joint1_placement),
            joint2=rcm.joint2_id,
            placement2=pin.SE3(rcm.joint2_placement),
            kind=kinds[rcm.type],
            kp=float(gains.Kp),
            kd=float(gains.Kd),
            frame1=frame1,
        )


def as_constraint(
    model: pin.Model, constraint: KinematicConstraint | pin.RigidConstraintModel
) -> KinematicConstraint:
    """Accept either description and return a validated :class:`KinematicConstraint`."""
    if isinstance(constraint, pin.RigidConstraintModel):
        constraint = KinematicConstraint.from_rigid_constraint_model(model, constraint)
    constraint.check_model(model)
    return constraint
