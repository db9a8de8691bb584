"""Whether a reference gait is a motion the robot can make: the mark its file carries.

A gait solved by the walking OCP may be what FDDP stopped at rather than a walk: not converged,
over a torque limit, outside the friction cone or the sole, with its loop closures open. The
OCP's writer (:func:`parawalk.ocp.solve.solve_gait`) and the lifting
(:func:`parawalk.ocp.lift`) record their verdict in the gait's metadata::

    metadata["feasibility"] = {"feasible": false, "reasons": ["FDDP did not converge ...", ...]}

and the environment refuses a gait marked infeasible unless the task allows it explicitly
(``TaskCfg.allow_infeasible_reference``): imitating a motion the robot cannot make trains and
replays nothing useful, and silently. A gait written before the mark existed is judged from the
solver status and the physical checks its metadata holds (:func:`assess`); one that records
neither (a motion built in memory) has nothing to judge and counts as feasible.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

#: largest loop-closure residual (log6 norm) of a complete-model motion that counts as closed;
#: the shipped complete walk reaches 1.2e-3, the comparison's open stairs climbs 0.21 and more
CLOSURE_TOL = 1e-2


class InfeasibleGaitError(ValueError):
    """A gait marked infeasible was given where a feasible one is needed."""


@dataclass(frozen=True)
class Feasibility:
    """A gait's verdict: ``feasible`` when ``reasons`` (what is wrong, readable) is empty."""

    reasons: tuple[str, ...] = ()

    @property
    def feasible(self) -> bool:
        """Nothing is wrong with the motion."""
        return not self.reasons

    def to_metadata(self) -> dict[str, Any]:
        """The mark as written in a gait's metadata (``metadata["feasibility"]``)."""
        return {"feasible": self.feasible, "reasons": list(self.reasons)}


def assess(metadata: dict[str, Any]) -> Feasibility:
    """The verdict on an OCP solution from its metadata: the solver's status (``solver``) and
    the physical checks of :func:`parawalk.ocp.solve.gait_metrics` (``metrics``).

    A motion is infeasible when FDDP did not converge, an actuator's peak torque is over its
    limit, a loaded foot's force leaves the friction cone or its CoP the sole, or (complete
    model) a loop closure opened past :data:`CLOSURE_TOL`. Missing entries are not judged.
    """
    solver, metrics = metadata.get("solver", {}), metadata.get("metrics", {})
    reasons = []
    if solver.get("converged") is False:
        reasons.append(
            f"FDDP did not converge (stop {solver.get('stop', float('nan')):.1e} after "
            f"{solver.get('iterations', '?')} iterations)"
        )
    if metrics.get("torque_ratio", 0.0) > 1.0:
        reasons.append(
            f"peak torque {100 * metrics['torque_ratio']:.0f} % of the limit of "
            f"{metrics.get('peak_torque_actuator', 'an actuator')}"
        )
    if metrics.get("friction_ok") is False:
        reasons.append(
            f"foot force outside the friction cone (|ft|/fz up to "
            f"{metrics.get('friction_ratio', float('nan')):.2f})"
        )
    if metrics.get("cop_ok") is False:
        reasons.append(
            f"centre of pressure outside the sole ({1e3 * metrics.get('cop_max', 0.0):.1f} mm "
            "from its centre)"
        )
    if metrics.get("closure_residual_max", 0.0) > CLOSURE_TOL:
        reasons.append(
            f"loop closures open (residual up to {metrics['closure_residual_max']:.2g} > "
            f"{CLOSURE_TOL:g})"
        )
    return Feasibility(tuple(reasons))


def gait_feasibility(metadata: dict[str, Any]) -> Feasibility:
    """The verdict on a gait from its metadata: its recorded mark (``metadata["feasibility"]``),
    else :func:`assess` of its solver status and checks (files written before the mark)."""
    mark = metadata.get("feasibility")
    if mark is None:
        return assess(metadata)
    reasons = tuple(mark.get("reasons", ()))
    if not mark.get("feasible", True) and not reasons:
        reasons = ("marked infeasible",)
    return Feasibility(reasons)
