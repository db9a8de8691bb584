"""The cases of the paper's comparison: one :class:`Case` per OCP, and the sweeps' values."""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass

from parawalk.gaits import Gait
from parawalk.ocp import CostWeights, ModelOptions, OcpCfg
from parawalk.robots import DEFAULT_ROBOT, VARIANTS

#: the studies of the comparison (the reference walks are always solved: the others start from
#: them and the report compares against them)
Study = typing.Literal["reference", "com_weight", "speed", "stairs"]
STUDIES: tuple[Study, ...] = typing.get_args(Study)
#: the cost set-ups: the project's weights (``CostWeights()``), and the paper's runs' weights
#: (:data:`SETUP_WEIGHTS`), whose stairs are the authors' climb (:data:`PAPER_STAIRS`)
Setup = typing.Literal["project", "paper"]
SETUPS: tuple[Setup, ...] = typing.get_args(Setup)
#: where FDDP starts (:attr:`Case.start`)
Start = typing.Literal["quasi_static", "own_reference", "perturbed", "mapped"]
STARTS: tuple[Start, ...] = typing.get_args(Start)
COM_WEIGHTS = (0.0, 10.0, 100.0, 250.0, 500.0, 1000.0, 2500.0, 5000.0, 10000.0)
SPEEDS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
STAIR_HEIGHTS = (0.02, 0.05, 0.08, 0.11)
QUICK_COM_WEIGHTS = (0.0,)
QUICK_SPEEDS = (0.3, 0.7)
QUICK_STAIR_HEIGHTS = (0.05,)
SPEED_STUDY_WEIGHT = 500.0
#: the reference walk's speed (m/s), that of the CoM-weight sweep
REFERENCE_SPEED = 0.5
REFERENCE_WEIGHT = 1000.0
#: the weights of each set-up that differ from :class:`CostWeights`' defaults (the project's):
#: the paper's runs weigh the CoP barrier 10 and the friction cone 0, and leave the base's
#: lateral position and yaw free (``../docs/ocp.md`` lists every difference)
SETUP_WEIGHTS: dict[str, dict[str, typing.Any]] = {
    "project": {},
    "paper": {"cop": 10.0, "friction": 0.0, "base_q": (0.0, 0.0, 0.0, 50.0, 50.0, 0.0)},
}
#: the stair climbs of each set-up: (speed in m/s, number of steps); the paper's is the
#: authors' 8-step climb at 0.3 m/s
STAIRS = {"project": (0.5, 6), "paper": (0.3, 8)}
#: weight of the loops' opening on every stair climb of both set-ups: without it the complete
#: climbs from 0.05 m open their loops to pass the knee's dead centre (the shipped climbs use
#: the same weight; ``docs/ocp.md`` gives what it does)
STAIRS_CLOSURE_WEIGHT = 1000.0
#: the perturbed start: the quasi-static guess with its posture changed, every joint of every
#: node but the first moved by one offset per joint, uniform within this much (rad), from a
#: fixed seed
PERTURBATION = 0.05
PERTURBATION_SEED = 0
#: FDDP iteration cap of every case: twice the paper's 200, which stopped the complete climbs
#: unconverged: from iteration 60 on, the quick set's 0.05 m climb's stop criterion oscillates
#: between 1e-2 and 1e-1 with steps of 0.002 to 1, and it converges at iteration 233 (stop
#: 6.0e-4); a case that converges sooner is solved as before
COMPARISON_MAX_ITER = 400
#: the motors whose lifted peak torques the paper reports (finding 6: ~85 Nm on the hip pitch,
#: up to 68 Nm on the ankle motors), leg-local names of the paper's robot, matched against the
#: robot's motors
PAPER_PEAK_MOTORS = (
    ("hip pitch", ("hip_pitch",)),
    ("ankle motors", ("ankle_motor_a", "ankle_motor_b")),
)


@dataclass(frozen=True)
class Case:
    """One OCP of the comparison, and where FDDP starts it.

    Attributes:
        study: ``reference``, ``com_weight``, ``speed`` or ``stairs``.
        variant: the robot's model, one of :data:`parawalk.robots.VARIANTS`.
        speed: commanded speed (m/s).
        com_weight: weight of the CoM-height cost.
        stair_height: height of each stair (m); 0 is flat ground.
        n_steps: number of steps.
        max_iter: FDDP iteration cap (:data:`COMPARISON_MAX_ITER`).
        robot: the robot, a name of :data:`parawalk.robots.ROBOTS`.
        setup: the cost set-up, one of :data:`SETUPS` (:data:`SETUP_WEIGHTS`).
        start: where FDDP starts, one of :data:`STARTS`: ``quasi_static`` (the nominal pose
            held), ``perturbed`` (that guess in a perturbed posture, :data:`PERTURBATION`),
            ``own_reference`` (the same model's solution of :attr:`source`: the reference walk
            for a flat case, the climb one stair lower for a climb) or ``mapped`` (the other
            model's solution of the same OCP, :attr:`source`, lifted onto the complete model
            by eq. 21 or projected onto the simplified one).
        source: the case whose solution starts this one (``own_reference`` and ``mapped``).
        baumgarte: the loop closures' Baumgarte gains (:class:`parawalk.ocp.ModelOptions`);
            ``False`` leaves the loops uncorrected, as the paper's OCP does (a probe of the
            paper's set-up: without the gains FDDP lets the loops drift open).
    """

    study: str
    variant: str
    speed: float = REFERENCE_SPEED
    com_weight: float = REFERENCE_WEIGHT
    stair_height: float = 0.0
    n_steps: int = 8
    max_iter: int = COMPARISON_MAX_ITER
    robot: str = DEFAULT_ROBOT
    setup: str = "project"
    start: str = "quasi_static"
    source: Case | None = None
    baumgarte: bool = True

    def __post_init__(self) -> None:
        if self.setup not in SETUPS:
            raise ValueError(f"unknown cost set-up {self.setup!r}; the set-ups: {SETUPS}")
        if self.start not in STARTS:
            raise ValueError(f"unknown start {self.start!r}; the starts: {STARTS}")
        if (self.source is not None) != (self.start in ("own_reference", "mapped")):
            raise ValueError(
                f"a {self.start!r} start "
                f"{'needs' if self.source is None else 'takes no'} source case"
            )

    @property
    def name(self) -> str:
        """File name of the case's gait and record (without suffix)."""
        return (
            f"{self.setup}_{self.study}_{self.variant}_v{self.speed:.2f}_w{self.com_weight:g}"
            f"_h{self.stair_height:.3f}_{self.start}" + ("" if self.baumgarte else "_no_baumgarte")
        )

    @property
    def design(self) -> tuple:
        """The OCP without the model and the start: the cases of one design are the models'
        optima of one problem."""
        return (
            self.robot,
            self.setup,
            self.speed,
            self.com_weight,
            self.stair_height,
            self.n_steps,
            self.max_iter,
            self.baumgarte,
        )

    def gait(self) -> Gait:
        """The walking pattern: flat, or stairs of ``stair_height``."""
        if self.stair_height > 0.0:
            return Gait.stairs(self.stair_height, n_steps=self.n_steps, speed=self.speed)
        return Gait(speed=self.speed, n_steps=self.n_steps)

    def cfg(self) -> OcpCfg:
        """The OCP of the case: its set-up's weights with the case's CoM-height weight, and the
        loops' opening weighed on stairs (:data:`STAIRS_CLOSURE_WEIGHT`)."""
        return OcpCfg(
            robot=self.robot,
            variant=self.variant,
            gait=self.gait(),
            weights=CostWeights(
                com_height=self.com_weight,
                closure=STAIRS_CLOSURE_WEIGHT if self.stair_height > 0.0 else 0.0,
                **SETUP_WEIGHTS[self.setup],
            ),
            options=ModelOptions()
            if self.baumgarte
            else ModelOptions(closure_kp=0.0, closure_kd=0.0),
            max_iter=self.max_iter,
            # the start is the case's (the runner passes it), never the lifted guess of "auto"
            initial_guess="quasi_static",
        )


def cases(
    quick: bool = False,
    robot: str = DEFAULT_ROBOT,
    studies: tuple[str, ...] = STUDIES,
    n_steps: int | None = None,
    setups: tuple[str, ...] = SETUPS,
) -> list[Case]:
    """The cases of ``studies`` on ``robot`` in each cost set-up of ``setups``, the reference
    walks first, with ``n_steps`` steps per walk (default 8, 4 for the ``quick`` set; stairs
    as :data:`STAIRS`, at most ``n_steps``).

    Every OCP (a design) is solved by both models from three starts: the quasi-static guess;
    the model's own reference (for the reference walk and the lowest climb, which have none,
    the perturbed guess); and the other model's solution (from its own reference) mapped
    across. A design two studies share (the CoM-height weight of the speed study at the
    reference speed) is solved once, in the speed study. The full set's paper set-up adds its
    complete reference walk with the loops left uncorrected (``baumgarte=False``), from the
    quasi-static guess.

    Raises:
        ValueError: an unknown study or set-up (the message lists them), or fewer than one
            step.
    """
    unknown = sorted(set(studies) - set(STUDIES))
    if unknown:
        raise ValueError(f"unknown studies {unknown}; the studies: {', '.join(STUDIES)}")
    unknown = sorted(set(setups) - set(SETUPS))
    if unknown or not setups:
        raise ValueError(f"unknown cost set-ups {unknown}; the set-ups: {', '.join(SETUPS)}")
    if n_steps is not None and n_steps < 1:
        raise ValueError(f"a walk of the comparison needs at least one step, not {n_steps}")
    n_steps = n_steps or (4 if quick else 8)
    weights = QUICK_COM_WEIGHTS if quick else COM_WEIGHTS
    speeds = QUICK_SPEEDS if quick else SPEEDS
    heights = QUICK_STAIR_HEIGHTS if quick else STAIR_HEIGHTS
    shared = SPEED_STUDY_WEIGHT if "speed" in studies and REFERENCE_SPEED in speeds else None
    out: list[Case] = []
    for setup in setups:
        stair_speed, stair_steps = STAIRS[setup]
        designs: list[Case] = [Case("reference", "", n_steps=n_steps)]
        if "com_weight" in studies:
            designs += [
                Case("com_weight", "", com_weight=w, n_steps=n_steps)
                for w in weights
                if w not in (REFERENCE_WEIGHT, shared)
            ]
        if "speed" in studies:
            designs += [
                Case("speed", "", speed=v, com_weight=SPEED_STUDY_WEIGHT, n_steps=n_steps)
                for v in speeds
            ]
        if "stairs" in studies:
            designs += [
                Case(
                    "stairs",
                    "",
                    speed=stair_speed,
                    stair_height=h,
                    n_steps=min(n_steps, stair_steps),
                )
                for h in heights
            ]
        designs = [dataclasses.replace(d, robot=robot, setup=setup) for d in designs]
        out += _starts(designs)
        if setup == "paper" and not quick:
            out.append(dataclasses.replace(designs[0], variant="complete", baumgarte=False))
    return out


def _starts(designs: list[Case]) -> list[Case]:
    """The cases of ``designs`` (the reference walk first, stairs in order of height): each
    model from the quasi-static guess, from its own reference (or the perturbed guess) and
    from the other model's solution mapped across; the quasi-static cases first, design by
    design and model by model, then the second starts, then the mapped ones."""
    quasi, second, mapped = [], [], []
    own: dict[tuple[str, int], Case] = {}
    for v in VARIANTS:
        lower = None
        for i, d in enumerate(designs):
            d = dataclasses.replace(d, variant=v)
            if d.study == "reference" or (d.study == "stairs" and lower is None):
                own[v, i] = d
                perturbed = dataclasses.replace(d, start="perturbed")
            else:
                source = lower if d.study == "stairs" else own[v, 0]
                own[v, i] = perturbed = dataclasses.replace(d, start="own_reference", source=source)
            if d.study == "stairs":
                lower = own[v, i]
            quasi.append((i, d))
            second.append((i, perturbed))
    other = dict(zip(VARIANTS, reversed(VARIANTS), strict=True))
    for v in VARIANTS:
        for i in range(len(designs)):
            source = own[other[v], i]
            mapped.append(
                (i, dataclasses.replace(source, variant=v, start="mapped", source=source))
            )
    return [c for group in (quasi, second, mapped) for _, c in sorted(group, key=_first)]


def _first(item: tuple[int, Case]) -> int:
    """Sort key of a (design index, case) pair: the design's index."""
    return item[0]
