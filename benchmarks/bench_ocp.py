"""Time per FDDP iteration and total solve time of the reference walk (242 nodes + terminal) on
both robot variants, beside the floor of the complete model: N x (Pinocchio constraintDynamics
+ computeConstraintDynamicsDerivatives) per node, measured in the same run.

Usage::

    python benchmarks/bench_ocp.py [--iterations 5] [--full [--lifted]] [--steps 8]

``--full`` also solves both walks to convergence (minutes for the complete model); ``--lifted``
then solves the complete walk again from the lifted simplified solution
(``OcpCfg.initial_guess = "lifted"``), timing the guess (simplified solve and lifting) and the
solve beside the quasi-static start of the same run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pinocchio as pin

from parawalk.dynamics import KinematicConstraint
from parawalk.gaits import Gait
from parawalk.ocp import OcpCfg, WalkingProblem
from parawalk.ocp.fddp import limit_blas_threads, make_solver, solve
from parawalk.ocp.solve import lifted_guess
from parawalk.robots import DEFAULT_ROBOT, VARIANTS, load


def floor_per_node(robot, repeats: int = 20) -> tuple[float, float]:
    """Seconds of constraintDynamics and of its derivatives at a double-support node."""
    model = robot.model
    data = model.createData()
    rigid = pin.StdVec_RigidConstraintModel()
    for f in robot.feet_frames:
        rigid.append(
            KinematicConstraint.contact(model, f, q=robot.q0, kd=100.0).rigid_constraint_model(
                model
            )
        )
    for c in robot.closures:
        rigid.append(c)
    datas = pin.StdVec_RigidConstraintData()
    for r in rigid:
        datas.append(r.createData())
    pin.initConstraintDynamics(model, data, rigid, datas)
    settings = pin.ProximalSettings(1e-12, 1e-6, 50)
    rng = np.random.default_rng(0)
    v, tau = 0.1 * rng.normal(size=model.nv), rng.normal(size=model.nv)
    start = time.perf_counter()
    for _ in range(repeats):
        pin.constraintDynamics(model, data, robot.q0, v, tau, rigid, datas, settings)
    forward = (time.perf_counter() - start) / repeats
    start = time.perf_counter()
    for _ in range(repeats):
        pin.constraintDynamics(model, data, robot.q0, v, tau, rigid, datas, settings)
        pin.computeConstraintDynamicsDerivatives(model, data, rigid, datas, settings)
    both = (time.perf_counter() - start) / repeats
    return forward, both - forward


def iteration_time(wp: WalkingProblem, iterations: int) -> float:
    """Mean seconds per FDDP iteration over the first ``iterations`` from the quasi-static guess."""
    xs, us = wp.initial_guess()
    solver = make_solver(wp.problem)
    solver.solve(xs, us, 1, False)  # warm-up: allocations, first calcDiff
    xs, us = list(solver.xs), list(solver.us)
    start = time.perf_counter()
    solver.solve(xs, us, iterations, False)
    return (time.perf_counter() - start) / max(solver.iter, 1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=5)
    parser.add_argument("--steps", type=int, default=8)
    parser.add_argument("--full", action="store_true", help="also solve to convergence")
    parser.add_argument(
        "--lifted", action="store_true", help="with --full: the complete walk from the lifted guess"
    )
    args = parser.parse_args()
    limit_blas_threads(1)
    gait = Gait(speed=0.5, n_steps=args.steps)
    n = gait.n_nodes
    complete = load(DEFAULT_ROBOT, "complete")
    forward, derivatives = floor_per_node(complete)
    print(f"walk: {n} running nodes, DT {gait.dt}")
    print(
        f"floor (complete, Pinocchio): constraintDynamics {1e6 * forward:.0f} us + "
        f"derivatives {1e6 * derivatives:.0f} us per node -> "
        f"{1e3 * n * (forward + derivatives):.1f} ms per pass over {n} nodes"
    )
    for variant in reversed(VARIANTS):  # the simplified model first
        robot = complete if variant == "complete" else load(DEFAULT_ROBOT, variant)
        start = time.perf_counter()
        wp = WalkingProblem(robot, gait)
        build = time.perf_counter() - start
        per_iter = iteration_time(wp, args.iterations)
        line = (
            f"{variant:>10}: build {build:.2f} s, {1e3 * per_iter:.1f} ms per FDDP iteration "
            f"({1e6 * per_iter / n:.0f} us per node)"
        )
        if args.full:
            line += "; " + _solved(solve(wp.problem, wp.initial_guess()))
        print(line, flush=True)
    if args.full and args.lifted:
        start = time.perf_counter()
        init = lifted_guess(OcpCfg(variant="complete", gait=gait), complete)
        guess = time.perf_counter() - start
        result = solve(wp.problem, init)  # wp: the complete walk, built last above
        print(
            f"  complete, lifted guess: guess {guess:.1f} s (simplified solve + lifting); "
            + _solved(result),
            flush=True,
        )


def _solved(result) -> str:
    """Time, iterations, stop and cost of a solve."""
    status = "converged" if result.converged else "not conv."
    return (
        f"solve {result.solve_time:.1f} s, {result.iterations} iterations, stop "
        f"{result.stop:.1e} ({status}), cost {result.cost:.3f}"
    )


if __name__ == "__main__":
    main()
