"""The walking OCP's cost weights and dynamics settings (see ``docs/ocp.md`` for the table).

Both are frozen dataclasses of plain numbers, part of the problem's configuration
(:class:`parawalk.ocp.OcpCfg`) and written whole into every gait file the OCP produces. The
per-joint importances of the legs are robot data (:attr:`parawalk.robots.RobotCfg.ocp_joint_q`
and ``ocp_joint_v``), not weights of the problem.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from parawalk.utils.checks import check_choice, check_nonnegative, check_positive


@dataclass(frozen=True)
class CostWeights:
    """Weights of the walking OCP (reference values of the paper's runs).

    The per-joint importances are squared into the activation weights of the state residual.
    Impact weights are divided by ``dt`` when used, since running costs are multiplied by it.

    The centre-of-pressure and friction-cone barriers weigh 1000 here, against 10 and 0 in the
    paper's runs: their residuals are forces and moments (N, N m), so a weak barrier lets a
    lightly loaded foot leave the cone or tip over its edge (what the paper's weights let the
    complete walk do: ``docs/ocp.md``). The cone is also tightened by ``friction_margin``: the
    OCP asks for ``(1 - friction_margin) * friction_mu`` so that the soft barrier keeps the
    true ``friction_mu``.

    The base's lateral position and yaw get importances 5 and 50 (0 and 0 in the paper's
    runs): with nothing to hold them, the walk turned and drifted sideways, the feet nearly
    crossing (measured in ``docs/ocp.md``); a reference that a longer walk repeats
    (:func:`parawalk.gaits.extend.extend_gait`) must go straight.

    Attributes:
        state: state regularisation toward the nominal pose.
        control: control regularisation (all actuators alike).
        com_velocity: forward CoM velocity toward the commanded speed.
        com_height: CoM height toward its initial value (the weight the paper sweeps).
        cop: centre-of-pressure barrier keeping the CoP inside the sole.
        force: foot wrench toward its share of the weight, times 1 / (m g)^2.
        impact_altitude: at touchdown, sole height toward the ground (divided by ``dt``).
        impact_rotation: at touchdown, sole roll and pitch toward flat (divided by ``dt``).
        impact_velocity: at touchdown, sole velocity toward zero (divided by ``dt``).
        fly_high: swing foot's horizontal velocity, fading with its height above the ground.
        fly_high_slope: rate (1/m) at which the fly-high cost fades with the foot's height.
        friction: friction-cone barrier.
        friction_mu: the true friction coefficient.
        friction_margin: fraction by which the OCP's cone is tighter than ``friction_mu``.
        cop_half_size: half-size of the square sole the CoP must stay in (m).
        terminal_state: terminal state toward the nominal pose moved by the walk.
        closure: the loops' opening, ``Log(1M2)`` of every closure (complete model): the
            closed-loop dynamics hold the loops at the acceleration level only (Baumgarte
            gains), and on stairs the optima let them drift open to pass the knee's dead
            centre; 0 leaves the loops to the dynamics, as the reference OCP does.
        base_q: importances of the base position and orientation (x, y, z, roll, pitch, yaw).
        base_v: importances of the base linear and angular velocity.
    """

    state: float = 0.15
    control: float = 0.02
    com_velocity: float = 1000.0
    com_height: float = 1000.0
    cop: float = 1000.0
    force: float = 1.0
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
    closure: float = 0.0
    base_q: tuple[float, ...] = (0.0, 5.0, 0.0, 50.0, 50.0, 50.0)
    base_v: tuple[float, ...] = (0.0, 0.0, 0.0, 3.0, 3.0, 1.0)

    def __post_init__(self) -> None:
        """Refuse a weight that is negative or not finite, naming it: a NaN or negative cost
        solves to a meaningless gait."""
        for name, importances in (("base_q", self.base_q), ("base_v", self.base_v)):
            if len(importances) != 6:
                raise ValueError(
                    f"weights.{name} must have 6 entries (x, y, z, roll, pitch, yaw), not "
                    f"{len(importances)}"
                )
        weights = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        check_nonnegative("weights", **weights)  # base_q and base_v entry by entry
        check_positive("weights", friction_mu=self.friction_mu, cop_half_size=self.cop_half_size)


@dataclass(frozen=True)
class ModelOptions:
    """Dynamics settings of the OCP.

    Attributes:
        contact_kd: Baumgarte velocity gain of the foot contacts (Kp is 0).
        armature: rotor inertia added on the actuated joints.
        backend: derivative back-end of the closed-loop model ("analytical" or "pinocchio").
        compiled: the C++ closed-loop action model and walking residuals
            (:mod:`parawalk.ocp.compiled`, the default); ``False`` runs the Python reference
            implementations of the same model and residuals (the same solve, several times
            slower: ``docs/ocp.md``).
        closure_kp: Baumgarte position gain of the loop closures (complete model).
        closure_kd: Baumgarte velocity gain of the loop closures. The reference OCP has none
            (0, 0), under which explicit Euler lets the loops drift open and FDDP stalls; the
            drift and the convergence with each are measured in ``docs/ocp.md``.
    """

    contact_kd: float = 100.0
    armature: float = 1e-3
    backend: str = "analytical"
    compiled: bool = True
    closure_kp: float = 100.0
    closure_kd: float = 20.0

    def __post_init__(self) -> None:
        check_nonnegative(
            "options",
            contact_kd=self.contact_kd,
            armature=self.armature,
            closure_kp=self.closure_kp,
            closure_kd=self.closure_kd,
        )
        check_choice("options.backend", self.backend, ("analytical", "pinocchio"))
