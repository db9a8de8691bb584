"""From a solution of the walking OCP to a reference gait: the motion, its costs, its description.

:func:`solution_gait` turns the states and controls of a :class:`~parawalk.ocp.WalkingProblem`
into a :class:`~parawalk.gaits.ReferenceGait` (arrays and column names, see
``docs/gait_format.md``) whose metadata describes the problem (:func:`describe`: robot, gait
timing, the robot's spec) and holds ``cost_terms``, the total of each cost term.
:func:`~parawalk.ocp.solve_gait` adds the configuration, the solver's status and the physical
checks before the gait is written.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parawalk.gaits import ReferenceGait
from parawalk.ocp.problem import WalkingProblem
from parawalk.utils.config import to_dict


def describe(wp: WalkingProblem) -> dict[str, Any]:
    """What a gait file says about the problem it solves: robot and variant, speed, time step,
    number of nodes, step timing in seconds, the gait and the robot's spec."""
    g, legs = wp.gait, wp.robot.cfg.legs
    return {
        "robot": wp.robot.name,
        "variant": wp.robot.variant,
        "speed": g.speed,
        "dt": g.dt,
        "n_nodes": g.n_nodes,
        "step_timing": {
            "single_support_s": g.single_support_nodes * g.dt,
            "double_support_s": g.double_support_nodes * g.dt,
            "initial_s": g.initial_nodes * g.dt,
            "final_s": g.final_nodes * g.dt,
            "n_steps": g.n_steps,
            "first_swing": legs[g.first_swing],
        },
        "gait": to_dict(g),
        "robot_cfg": to_dict(wp.robot.cfg),
    }


def solution_gait(wp: WalkingProblem, xs: np.ndarray, us: np.ndarray) -> ReferenceGait:
    """The motion of a solution ``(xs, us)`` of ``wp`` as a reference gait: foot wrenches from
    the contact models, feet, CoM and serial joints from the states; ``metadata`` is
    :func:`describe` and ``cost_terms``, the total of each cost term (running terms already
    multiplied by ``dt``)."""
    xs, us = np.asarray(xs), np.asarray(us)
    wp.problem.calc(list(xs), list(us))
    feet = wp.robot.feet_frames
    forces = np.zeros((us.shape[0], len(feet), 6))
    costs: dict[str, float] = {}
    for k, d in enumerate(wp.problem.runningDatas):
        contacts = d.differential.multibody.contacts.contacts
        for i, name in enumerate(feet):
            if name in contacts.todict():
                forces[k, i] = contacts[name].f.vector
        weights = wp.running_models[k].differential.costs.costs
        for name, c in d.differential.costs.costs.todict().items():
            costs[name] = costs.get(name, 0.0) + weights[name].weight * c.cost * wp.gait.dt
    weights = wp.terminal_model.differential.costs.costs
    for name, c in wp.problem.terminalData.differential.costs.costs.todict().items():
        costs[name] = costs.get(name, 0.0) + weights[name].weight * c.cost
    return ReferenceGait.from_states(
        wp.robot,
        xs,
        us,
        wp.schedule.contacts,
        forces,
        wp.gait.dt,
        metadata={**describe(wp), "cost_terms": costs},
    )
