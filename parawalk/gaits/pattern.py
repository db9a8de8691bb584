"""Walking patterns as data: a :class:`Gait` and the per-node :class:`ContactSchedule` of it.

A gait says how a biped walks (commanded speed, number of steps, phase durations in nodes, the
ground height under each step) without naming a robot: the legs come from the robot's spec
(:attr:`parawalk.robots.RobotCfg.legs`), which the gait refers to by index. The walking OCP
(:class:`parawalk.ocp.WalkingProblem`) turns a schedule into contact models and costs; a solved
walk keeps its gait in its file (:class:`parawalk.gaits.ReferenceGait`).

Example::

    gait = Gait(speed=0.5, n_steps=8)
    schedule = gait.schedule()  # schedule.contacts[:, i]: leg robot.cfg.legs[i]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

# Fastest commanded walk accepted: beyond it the foot would have to travel more than a leg length
# per step at the reference timing.
MAX_SPEED = 1.5
# Highest stair accepted (m), and the largest rise from one foothold to the next: the comparison's
# climbs go to 0.11 m (the OCP finds none above 0.08 m on the complete model), and 0.2 m is near
# half a leg (the BattoBot's is 0.46 m from hip to sole).
MAX_STAIR_HEIGHT = 0.2


@dataclass(frozen=True)
class Gait:
    """A walking pattern: double support, ``n_steps`` x (single support, double support), double
    support. The reference walk (8 steps) has 13 + 8 x 27 + 13 = 242 running nodes, 3.63 s.

    Attributes:
        speed: commanded forward CoM speed (m/s).
        n_steps: number of single-support phases (steps), alternating feet; 0 is a stand in
            double support (the ``parawalk gait`` command writes walks: at least one step).
        single_support_nodes: nodes per single-support phase (26 x 15 ms = 0.39 s).
        double_support_nodes: nodes per double-support phase between steps.
        initial_nodes: nodes of double support at the start, before the first step.
        final_nodes: nodes of double support at the end, after the last step.
        dt: integration step (s).
        first_swing: index in the robot's legs (``RobotCfg.legs``) of the leg that moves first;
            1 is the second leg (BattoBot's right leg, the reference walk's first swing).
        step_heights: ground height under the landing foot of each step (m); empty is flat
            ground. Each step rises or falls by at most ``MAX_STAIR_HEIGHT`` from the previous
            foothold. Stairs: see :meth:`stairs`.
    """

    speed: float = 0.5
    n_steps: int = 8
    single_support_nodes: int = 26
    double_support_nodes: int = 1
    initial_nodes: int = 13
    final_nodes: int = 13
    dt: float = 0.015
    first_swing: int = 1
    step_heights: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not 0.0 <= self.speed <= MAX_SPEED:
            raise ValueError(f"commanded speed {self.speed} m/s is outside [0, {MAX_SPEED}] m/s")
        if self.n_steps < 0:
            raise ValueError(f"n_steps must be >= 0, got {self.n_steps}")
        for name in (
            "single_support_nodes",
            "double_support_nodes",
            "initial_nodes",
            "final_nodes",
        ):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.first_swing not in (0, 1):
            raise ValueError(
                f"first_swing must be 0 or 1 (a leg of a biped), got {self.first_swing}"
            )
        if not self.dt > 0.0:
            raise ValueError(f"dt must be > 0, got {self.dt}")
        if self.step_heights and len(self.step_heights) != self.n_steps:
            raise ValueError(
                f"step_heights has {len(self.step_heights)} entries for {self.n_steps} steps"
            )
        if not np.all(np.isfinite(self.step_heights)):
            raise ValueError(f"step_heights must be finite, got {self.step_heights}")
        for k, rise in enumerate(np.diff(self.step_heights, prepend=0.0)):
            if abs(rise) > MAX_STAIR_HEIGHT:
                raise ValueError(
                    f"step {k + 1} rises {rise:.3g} m from the previous foothold: at most "
                    f"{MAX_STAIR_HEIGHT} m"
                )

    @classmethod
    def stairs(cls, height: float, n_steps: int = 6, **kwargs: Any) -> Gait:
        """A stair climb: every step lands one stair higher, the last one joins the other foot.

        Uses the stair timing of the reference (single support 0.5 s, double support 0.1 s)
        unless overridden.

        Raises:
            ValueError: ``height`` is not in (0, ``MAX_STAIR_HEIGHT``] m (flat ground is a
                plain :class:`Gait`).
        """
        if not 0.0 < height <= MAX_STAIR_HEIGHT:
            raise ValueError(
                f"stair height {height} m is outside (0, {MAX_STAIR_HEIGHT}] m: stairs climb, "
                "at most that much per step"
            )
        heights = [height * (i + 1) for i in range(n_steps)]
        if n_steps > 1:
            heights[-1] = heights[-2]
        kwargs.setdefault("single_support_nodes", 33)
        kwargs.setdefault("double_support_nodes", 7)
        return cls(n_steps=n_steps, step_heights=tuple(heights), **kwargs)

    @property
    def n_nodes(self) -> int:
        """Number of running nodes (the shooting problem has one more, terminal)."""
        return (
            self.initial_nodes
            + self.final_nodes
            + self.n_steps * (self.single_support_nodes + self.double_support_nodes)
        )

    @property
    def duration(self) -> float:
        """Horizon length (s)."""
        return self.n_nodes * self.dt

    @property
    def step_period(self) -> float:
        """Time from one touchdown to the next (s)."""
        return (self.single_support_nodes + self.double_support_nodes) * self.dt

    @property
    def step_length(self) -> float:
        """Expected forward distance between consecutive footprints at the commanded speed:
        each foot moves twice per stride, the body once per step."""
        return 2.0 * self.speed * self.step_period

    @property
    def walking_time(self) -> float:
        """Time from the first lift-off to the last touchdown (s)."""
        return (
            self.n_steps * self.single_support_nodes
            + max(self.n_steps - 1, 0) * self.double_support_nodes
        ) * self.dt

    @property
    def final_height(self) -> float:
        """Ground height under both feet at the end."""
        return self.step_heights[-1] if self.step_heights else 0.0

    def schedule(self) -> ContactSchedule:
        """Expand the gait into per-node contacts and touchdown events (legs by index)."""
        contacts: list[tuple[bool, bool]] = [(True, True)] * self.initial_nodes
        ground = [0.0, 0.0]
        swing_ground: list[float] = [0.0] * self.initial_nodes
        touchdowns: list[tuple[int, int, float]] = []
        support_ground: list[float] = [0.0] * self.initial_nodes
        swing = self.first_swing
        for k in range(self.n_steps):
            height = self.step_heights[k] if self.step_heights else 0.0
            stance = [True, True]
            stance[swing] = False
            contacts += [tuple(stance)] * self.single_support_nodes
            swing_ground += [height] * self.single_support_nodes
            support_ground += [ground[1 - swing]] * self.single_support_nodes
            ground[swing] = height
            touchdowns.append((len(contacts), swing, height))
            contacts += [(True, True)] * self.double_support_nodes
            swing_ground += [0.0] * self.double_support_nodes
            support_ground += [0.5 * (ground[0] + ground[1])] * self.double_support_nodes
            swing = 1 - swing
        contacts += [(True, True)] * self.final_nodes
        swing_ground += [0.0] * self.final_nodes
        support_ground += [0.5 * (ground[0] + ground[1])] * self.final_nodes
        contacts.append((True, True))
        support_ground.append(0.5 * (ground[0] + ground[1]))
        return ContactSchedule(
            contacts=np.array(contacts, dtype=bool),
            touchdowns=touchdowns,
            swing_ground=np.array(swing_ground),
            support_ground=np.array(support_ground),
        )


@dataclass
class ContactSchedule:
    """Per-node contact pattern of a :class:`Gait`.

    Attributes:
        contacts: (N+1, 2) bool, each leg's foot in contact at node k, in the order of the
            robot's legs (the terminal node is in double support).
        touchdowns: (node, foot index, ground height) of every landing: node is the first node
            with that foot back in contact.
        swing_ground: (N,) ground height under the swing foot's landing place (0 in double
            support).
        support_ground: (N+1,) mean ground height under the supporting feet.
    """

    contacts: np.ndarray
    touchdowns: list[tuple[int, int, float]]
    swing_ground: np.ndarray
    support_ground: np.ndarray

    @property
    def n_nodes(self) -> int:
        """Number of running nodes."""
        return int(self.contacts.shape[0] - 1)
