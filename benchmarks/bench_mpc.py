"""The cost of an MPC tick on the complete closed-loop model, part by part.

Run: ``python benchmarks/bench_mpc.py [--horizons 0.5 1.0] [--threads 1 2] [--repeat 5]
[--json out.json]``

For each horizon (s) and thread count, on the window of the 0.5 m/s reference walk that starts
at node 100 (mid-walk, single support ahead), warm-started from the reference: the time of
``problem.calc`` (the dynamics and costs of every node: FDDP's rollout and each line-search
trial), ``problem.calcDiff`` (their derivatives), FDDP's backward pass (the Riccati recursion
over the 108-dimensional state) and one forward pass (a line-search trial at step 1), and a
whole tick of one FDDP iteration (:meth:`parawalk.mpc.RecedingHorizon.tick`). Each figure is the
median of ``--repeat`` runs; the last column is the tick over the real-time budget, one node of
the gait (15 ms), so that 1 is real time (a tick per node, 67 Hz) and 20 Hz replanning at a
0.5 s horizon needs at most 3.3.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from parawalk.envs.config import TaskCfg
from parawalk.mpc import MpcCfg, RecedingHorizon
from parawalk.mpc.run import reference
from parawalk.ocp.fddp import openmp_threads
from parawalk.robots import load
from parawalk.utils.io import write_record

START_NODE = 100


def timed(fn, repeat: int) -> float:
    """Median wall time of ``fn()`` over ``repeat`` calls (s)."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def measure(horizon_s: float, threads: int, repeat: int) -> dict[str, float]:
    """The parts of a tick at one horizon and thread count."""
    robot = load("battobot", "complete")
    problem, xs, us, gait = reference(TaskCfg(), robot, 4.0, extra_nodes=START_NODE)
    h = round(horizon_s / problem.gait.dt)
    mpc = RecedingHorizon(problem, xs, us, MpcCfg(horizon=h, max_iter=1))
    for _ in range(START_NODE):
        mpc.shift()
    window_xs = [x.copy() for x in xs[START_NODE : START_NODE + h + 1]]
    window_us = [u.copy() for u in us[START_NODE : START_NODE + h]]
    shooting, solver = mpc.problem, mpc.solver
    shooting.nthreads = threads
    with openmp_threads(1):
        calc = timed(lambda: shooting.calc(window_xs, window_us), repeat)
        calc_diff = timed(lambda: shooting.calcDiff(window_xs, window_us), repeat)
        solver.setCandidate(window_xs, window_us, False)
        solver.calcDiff()
        backward = timed(solver.backwardPass, repeat)
        forward = timed(lambda: solver.forwardPass(1.0), repeat)

    def tick() -> None:
        mpc.xs, mpc.us = [x.copy() for x in window_xs], [u.copy() for u in window_us]
        mpc.tick(window_xs[0])

    whole = timed(tick, repeat)
    return {
        "horizon_s": horizon_s,
        "nodes": h,
        "threads": threads,
        "calc_ms": 1e3 * calc,
        "calc_diff_ms": 1e3 * calc_diff,
        "backward_ms": 1e3 * backward,
        "forward_ms": 1e3 * forward,
        "tick_ms": 1e3 * whole,
        "tick_over_node": whole / problem.gait.dt,
    }


def main() -> None:
    """Measure every horizon and thread count; print the table (and optionally write it)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizons", type=float, nargs="+", default=[0.5, 1.0])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args()
    rows = [measure(h, t, args.repeat) for h in args.horizons for t in args.threads]
    text = table(rows)
    print(text)
    if args.json:
        write_record(args.json, {"rows": rows}, text)


def table(rows: list[dict[str, float]]) -> str:
    """The rows in Markdown."""
    lines = [
        "| horizon s (nodes) | threads | calc ms | calcDiff ms | backward pass ms "
        "| forward pass ms | tick (1 iteration) ms | tick / node |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['horizon_s']:g} ({r['nodes']}) | {r['threads']} | {r['calc_ms']:.1f} "
            f"| {r['calc_diff_ms']:.1f} | {r['backward_ms']:.1f} | {r['forward_ms']:.1f} "
            f"| {r['tick_ms']:.1f} | {r['tick_over_node']:.1f} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    main()
