"""What ``parawalk gait`` solves: one walking OCP as data (:class:`OcpCfg`).

An :class:`OcpCfg` names the robot and its variant and holds the gait, the cost weights, the
dynamics settings and the solver's settings. It is written whole into the metadata of every gait
file the OCP produces (``metadata["ocp_cfg"]``, beside the robot's own spec in
``metadata["robot_cfg"]``), so a solved walk says exactly how to solve it again:

Example::

    cfg = OcpCfg(variant="simplified", gait=Gait(speed=0.5, n_steps=2))
    gait, result, summary = solve_gait(cfg)
    again = OcpCfg.from_gait(gait)          # == cfg
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from parawalk.gaits.pattern import Gait
from parawalk.gaits.reference_gait import ReferenceGait
from parawalk.ocp.weights import CostWeights, ModelOptions
from parawalk.robots import DEFAULT_ROBOT, VARIANTS, Variant, robot_cfg
from parawalk.utils.checks import check_positive
from parawalk.utils.config import from_dict

#: FDDP's reference settings: stopping threshold, iteration cap, smallest regularisation
TH_STOP = 1e-3
MAX_ITER = 200
REG_MIN = 1e-6
#: FDDP's first regularisation from the lifted guess (see OcpCfg.lifted_reg_init)
LIFTED_REG_INIT = 1e-2


@dataclass(frozen=True)
class OcpCfg:
    """One walking OCP and how it is solved.

    Attributes:
        robot: a robot of :data:`parawalk.robots.ROBOTS`.
        variant: its model, one of :data:`parawalk.robots.VARIANTS`.
        gait: the walking pattern (speed, steps, timing, stairs).
        weights: the cost weights.
        options: the dynamics settings (contact and closure gains, armature, back-end).
        max_iter: FDDP iteration cap (the reference 200).
        th_stop: FDDP stopping threshold (the reference 1e-3).
        reg_min: FDDP's smallest regularisation (the reference 1e-6).
        initial_guess: where FDDP starts: ``"quasi_static"`` (the nominal pose held at every
            node), ``"lifted"`` (complete model only: the simplified model's solution of the
            same OCP lifted onto the complete model, eq. 21) or ``"auto"`` (the default): the
            lifted guess for the complete model of a robot that has a simplified one, when the
            simplified solution converges and lifts onto every interval, else the quasi-static
            guess (the gait's metadata says which, ``initial_guess_used``). The two starts
            reach neighbouring optima; ``docs/ocp.md`` gives their iterations, costs and times
            (``benchmarks/bench_ocp.py --full``).
        lifted_reg_init: FDDP's first regularisation when it starts from the lifted guess
            (from the other guesses it starts at ``reg_min``): a lifted guess is close to a
            complete optimum but off its dynamics, and from ``reg_min`` FDDP rejects its first
            steps (``docs/ocp.md`` gives the measurements).
    """

    robot: str = DEFAULT_ROBOT
    variant: Variant = "complete"
    gait: Gait = field(default_factory=Gait)
    weights: CostWeights = field(default_factory=CostWeights)
    options: ModelOptions = field(default_factory=ModelOptions)
    max_iter: int = MAX_ITER
    th_stop: float = TH_STOP
    reg_min: float = REG_MIN
    initial_guess: Literal["auto", "quasi_static", "lifted"] = "auto"
    lifted_reg_init: float = LIFTED_REG_INIT

    def __post_init__(self) -> None:
        robot_cfg(self.robot)  # an unknown robot is an error that lists the robots
        if self.variant not in VARIANTS:
            raise ValueError(
                f"unknown variant {self.variant!r}; available variants: {', '.join(VARIANTS)}"
            )
        check_positive(
            "ocp", th_stop=self.th_stop, reg_min=self.reg_min, lifted_reg_init=self.lifted_reg_init
        )
        if self.max_iter < 0:
            raise ValueError(f"max_iter must be >= 0, got {self.max_iter}")
        if self.initial_guess not in ("auto", "quasi_static", "lifted"):
            raise ValueError(
                f"unknown initial_guess {self.initial_guess!r}; choose auto, quasi_static or lifted"
            )
        if self.initial_guess == "lifted" and self.variant != "complete":
            raise ValueError(
                "initial_guess 'lifted' starts the complete model from the lifted "
                "simplified solution: it needs variant 'complete'"
            )
        if self.initial_guess == "lifted" and "simplified" not in robot_cfg(self.robot).variants:
            raise ValueError(
                f"initial_guess 'lifted' starts from the simplified solution, and robot "
                f"{self.robot!r} has no simplified model: use 'quasi_static'"
            )

    @classmethod
    def from_gait(cls, gait: ReferenceGait) -> OcpCfg | None:
        """The configuration a gait was solved from (``metadata["ocp_cfg"]``; an extended walk
        keeps its source's); ``None`` for a gait that records none (files written before the
        configuration was stored, lifted motions). A configuration without ``initial_guess``
        (written before it existed) was solved from the quasi-static guess, and one without
        ``lifted_reg_init`` started FDDP at its ``reg_min`` from the lifted guess too."""
        data = gait.metadata.get("ocp_cfg")
        if data is None:
            return None
        # files written before the field existed were solved from the quasi-static guess (the
        # default then), not from today's default
        cfg = {"initial_guess": "quasi_static", **data}
        if "lifted_reg_init" not in data and cfg["initial_guess"] != "quasi_static":
            cfg["lifted_reg_init"] = data.get("reg_min", REG_MIN)
        return from_dict(cls, cfg)
