"""The OCP side of the task suite: every shipped reference of every task, on both models.

For each task of :data:`parawalk.envs.TASKS` and each of its shipped references (the commanded
walk's library: one row per speed; the stairs: one row per shipped stair height), the table gives
what the OCP of each model reached (converged, iterations, feasible on its own model, peak torque
over its limit, the straightest knee) and whether the simplified solution lifts onto the
complete model (eq. 21: intervals lifted, the first node out of the linkages' range and by how
much, the lifted motion's peak motor torque). A second table holds each reference against the
simulated motors' torque-speed envelope (``parawalk.envs.motors``; the OCP bounds the torques,
not the speeds): the peak actuator speed over its no-load speed, and the largest excess of the
reference's torque over the envelope at its speed, ``|tau + (tau_peak / omega_0) v| - tau_peak``
(negative: the margin), with the nodes beyond it. Nothing is solved: the solvers' records are the
gait files' metadata; the lifting takes a few seconds per reference.

Usage::

    python benchmarks/task_references.py [--out docs/bench/task_references.md]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from parawalk.envs import TASKS
from parawalk.gaits.feasibility import gait_feasibility
from parawalk.gaits.reference_gait import ReferenceGait
from parawalk.ocp import lift
from parawalk.robots import DEFAULT_ROBOT, load
from parawalk.utils.io import atomic_open


def references(task: str) -> list[tuple[str, Path, Path]]:
    """(label, simplified file, complete file) of each shipped reference of ``task``."""
    from parawalk.gaits.reference_gait import SHIPPED_STAIR_HEIGHTS

    cfg = TASKS[task].config
    if cfg.motion == "stairs":
        import dataclasses

        cfgs = [dataclasses.replace(cfg, stair_height=h) for h in SHIPPED_STAIR_HEIGHTS]
    else:
        cfgs = [cfg]
    out = []
    for c in cfgs:
        pairs = zip(c.gait_files("simplified"), c.gait_files("complete"), strict=True)
        for simplified, complete in pairs:
            gait = ReferenceGait.load(simplified).metadata["gait"]
            heights = gait.get("step_heights") or [0.0]
            label = f"{gait['speed']} m/s" + (f", {heights[0]} m stairs" if heights[0] else "")
            out.append((label, Path(simplified), Path(complete)))
    return out


def solver_cell(gait: ReferenceGait) -> str:
    """Converged (iterations), feasibility, peak torque and straightest knee of a solution."""
    m = gait.metadata
    solver, metrics = m["solver"], m["metrics"]
    verdict = gait_feasibility(m)
    status = f"{'yes' if solver['converged'] else 'no'} ({solver['iterations']})"
    feasible = "feasible" if verdict.feasible else "infeasible: " + "; ".join(verdict.reasons)
    return (
        f"{status} | {feasible} | {100 * metrics['torque_ratio']:.0f} % "
        f"({metrics['peak_torque_actuator']}) | {metrics['knee_min']:.3f}"
    )


def lifting_cell(serial: ReferenceGait, complete_robot) -> str:
    """Whether a simplified solution lifts onto the complete model, and where it stops."""
    lifted = lift(complete_robot, serial)
    n, k = lifted.n_intervals, lifted.lifted_nodes
    if lifted.range_violations:
        worst = max(lifted.range_violations, key=lambda v: v.excess)
        first = lifted.range_violations[0]
        where = f"node {first.node} first, {worst.joint} {worst.excess:.3f} rad past at worst"
    else:
        where = "-"
    peak = float(np.max(lifted.torque_ratio)) if lifted.torque_ratio.size else float("nan")
    ok = "yes" if lifted.feasible else "no"
    return f"{ok}: {k}/{n} intervals | {where} | {100 * peak:.0f} %"


def envelope_cell(gait: ReferenceGait, robot) -> str:
    """Peak speed over the no-load speed, the envelope's excess (or margin) and the nodes past
    it, of a solution on its own model's actuators."""
    v = np.array([robot.model.joints[robot.joint_id(j)].idx_v for j in robot.actuated_joints])
    speed = gait.v[: len(gait.tau), v]
    ratio = np.abs(speed) / robot.velocity_limits
    back_emf = robot.torque_limits / robot.velocity_limits
    excess = np.abs(gait.tau + back_emf * speed) - robot.torque_limits
    worst = np.unravel_index(np.argmax(ratio), ratio.shape)[1]
    beyond = int((excess.max(axis=1) > 0.0).sum())
    return (
        f"{ratio.max():.2f} ({robot.actuated_joints[worst]}) | {excess.max():+.1f} "
        f"| {beyond}/{len(excess)}"
    )


def envelope_table() -> str:
    """The markdown table of every task's shipped references against the motors' envelope."""
    robots = {v: load(DEFAULT_ROBOT, v) for v in ("simplified", "complete")}
    head = (
        "| task | reference | simplified: peak speed / no-load | envelope excess N m "
        "| nodes past it | complete: peak speed / no-load | envelope excess N m "
        "| nodes past it |"
    )
    lines = [head, "|" + "---|" * 8]
    for task in TASKS:
        for label, simplified, complete in references(task):
            cells = [
                envelope_cell(ReferenceGait.load(path), robots[variant])
                for variant, path in (("simplified", simplified), ("complete", complete))
            ]
            lines.append(f"| {task} | {label} | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)


def table() -> str:
    """The markdown table of every task's shipped references."""
    complete_robot = load(DEFAULT_ROBOT, "complete")
    head = (
        "| task | reference | simplified OCP: converged (iterations) | feasible | peak torque "
        "| knee min (rad) | complete OCP: converged (iterations) | feasible | peak torque "
        "| knee min (rad) | simplified lifts onto the linkages | out of range | lifted peak "
        "motor torque |"
    )
    lines = [head, "|" + "---|" * 13]
    for task in TASKS:
        for label, simplified, complete in references(task):
            serial = ReferenceGait.load(simplified)
            lines.append(
                f"| {task} | {label} | {solver_cell(serial)} "
                f"| {solver_cell(ReferenceGait.load(complete))} "
                f"| {lifting_cell(serial, complete_robot)} |"
            )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="also write the table to this file")
    args = parser.parse_args()
    text = table() + "\n\n" + envelope_table()
    print(text)
    if args.out is not None:
        with atomic_open(args.out) as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
