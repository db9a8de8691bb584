"""The cost of the walking OCP, in one run: per node, per FDDP iteration and per solve, for both
models of a robot, beside the floor of the complete model (Pinocchio's constrained dynamics and
its derivatives on the same model and constraints).

Usage::

    python benchmarks/bench_ocp.py [--robot battobot] [--iterations 5] [--steps 8] [--full]

Three tables:

1. **per node** (a double-support node of the reference walk, the complete model): ``calc`` and
   ``calc + calcDiff`` of the closed-loop action model, compiled and in Python, with each
   derivative back-end, against the floor ``constraintDynamics +
   computeConstraintDynamicsDerivatives``; the ratio is to the floor;
2. **per FDDP iteration** of the reference walk (0.5 m/s, ``--steps`` steps), both models (the
   complete one compiled and in Python), from the quasi-static guess, after one warm-up
   iteration, on one thread (``ShootingProblem.nthreads = 1``: a Python model, once built, turns
   Crocoddyl's threads off in the whole process);
3. with ``--full``, **the reference walk as a user solves it**: ``parawalk gait --variant V
   --gait.speed 0.5`` in a fresh process per model (model building included; the complete walk
   from its default guess, the lifted simplified walk, and from the quasi-static guess), its CPU
   time (user + system), peak resident memory, iterations, stop and cost, and the complete
   model's CPU time over the simplified one's (default guesses); then the wall time of two
   complete walks solved at once, each in its own process, as ``parawalk compare --jobs 2``
   runs two cases.

Each ratio is between numbers of the same run. The machine's other load shows in the times: run
it on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from parawalk.dynamics import BACKENDS, KinematicConstraint
from parawalk.gaits import Gait, ReferenceGait
from parawalk.ocp import ModelOptions, WalkingProblem
from parawalk.ocp.fddp import limit_blas_threads, make_solver
from parawalk.robots import DEFAULT_ROBOT, ROBOTS, load, robot_cfg


def _best(fn, repeats: int) -> float:
    """Smallest of five means of ``repeats`` calls (seconds per call): the least disturbed."""
    means = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(repeats):
            fn()
        means.append((time.perf_counter() - start) / repeats)
    return min(means)


def floor_per_node(robot, repeats: int) -> tuple[float, float]:
    """Seconds of Pinocchio's constraintDynamics and of it with its derivatives, double support."""
    model = robot.model
    data = model.createData()
    rigid = pin.StdVec_RigidConstraintModel()
    for f in robot.feet_frames:
        c = KinematicConstraint.contact(model, f, q=robot.q0, kd=100.0)
        rigid.append(c.rigid_constraint_model(model))
    for c in robot.closures:
        rigid.append(c)
    datas = pin.StdVec_RigidConstraintData()
    for r in rigid:
        datas.append(r.createData())
    pin.initConstraintDynamics(model, data, rigid, datas)
    settings = pin.ProximalSettings(1e-12, 1e-6, 50)
    rng = np.random.default_rng(0)
    v, tau = 0.1 * rng.normal(size=model.nv), rng.normal(size=model.nv)

    def forward() -> None:
        pin.constraintDynamics(model, data, robot.q0, v, tau, rigid, datas, settings)

    def both() -> None:
        forward()
        pin.computeConstraintDynamicsDerivatives(model, data, rigid, datas, settings)

    return _best(forward, repeats), _best(both, repeats)


def node_times(
    robot, gait: Gait, backend: str, compiled: bool, repeats: int
) -> tuple[float, float]:
    """Seconds of ``calc`` and of ``calc + calcDiff`` of the first double-support node's
    differential model (the walk's first node), at a state near the nominal one."""
    wp = WalkingProblem(
        robot,
        Gait(speed=gait.speed, n_steps=1),
        options=ModelOptions(backend=backend, compiled=compiled),
    )
    dam = wp.running_models[0].differential
    data = dam.createData()
    rng = np.random.default_rng(0)
    x = wp.x0.copy()
    x[wp.model.nq :] = 0.1 * rng.normal(size=wp.model.nv)
    u = wp.initial_guess()[1][0]

    def calc() -> None:
        dam.calc(data, x, u)

    def both() -> None:
        dam.calc(data, x, u)
        dam.calcDiff(data, x, u)

    return _best(calc, repeats), _best(both, repeats)


def iteration_time(wp: WalkingProblem, iterations: int, threads: int) -> float:
    """Mean seconds per FDDP iteration over the first ``iterations`` from the quasi-static guess
    (after one warm-up iteration), on ``threads`` threads."""
    wp.problem.nthreads = threads
    xs, us = wp.initial_guess()
    solver = make_solver(wp.problem)
    solver.solve(xs, us, 1, False)
    xs, us = list(solver.xs), list(solver.us)
    start = time.perf_counter()
    solver.solve(xs, us, iterations, False)
    return (time.perf_counter() - start) / max(solver.iter, 1)


def _peak_kb(stderr: str, fallback: int) -> int:
    """The peak resident memory (KB) that /usr/bin/time printed last, else ``fallback``."""
    lines = [line for line in stderr.splitlines() if line.startswith("peak_kb ")]
    return int(lines[-1].split()[1]) if lines else fallback


def concurrent_walls(robot: str, steps: int, count: int) -> list[float]:
    """Wall seconds of ``count`` complete reference walks solved at once, each by ``parawalk
    gait`` in its own process (as ``parawalk compare --jobs COUNT`` runs its cases)."""
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        runs = [
            subprocess.Popen(
                [sys.executable, "-m", "parawalk", "gait", "--robot", robot, "--variant"]
                + ["complete", "--gait.speed", "0.5", "--gait.n-steps", str(steps), "--quiet"]
                + ["-o", str(Path(tmp) / f"gait{k}.npz")],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
            for k in range(count)
        ]
        walls = [0.0] * count
        while any(w == 0.0 for w in walls):
            for k, run in enumerate(runs):
                if walls[k] == 0.0 and run.poll() is not None:
                    walls[k] = time.perf_counter() - start
            time.sleep(0.05)
    return walls


def user_solve(robot: str, variant: str, steps: int, *extra: str) -> dict:
    """``parawalk gait`` of the reference walk in a fresh process: CPU, peak memory, result."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "gait.npz"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        # /usr/bin/time reports the child's own peak: ru_maxrss of RUSAGE_CHILDREN also counts
        # this process's pages shared at the fork (1.2 GB here after the node timings)
        timer = ["/usr/bin/time", "-f", "peak_kb %M"] if Path("/usr/bin/time").is_file() else []
        cmd = [*timer, sys.executable, "-m", "parawalk", "gait", "--robot", robot]
        cmd += ["--variant", variant]
        cmd += ["--gait.speed", "0.5", "--gait.n-steps", str(steps), *extra, "-o", str(out)]
        run = subprocess.run(cmd, capture_output=True, text=True, check=False)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        solver = ReferenceGait.load(out).metadata["solver"] if out.is_file() else {}
    return {
        "cpu": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
        "wall": wall,
        "peak_gb": _peak_kb(run.stderr, after.ru_maxrss) / 1e6,
        **solver,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default=DEFAULT_ROBOT, choices=sorted(ROBOTS))
    parser.add_argument("--iterations", type=int, default=5)
    parser.add_argument("--steps", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=50, help="calls per timing of a node")
    parser.add_argument("--full", action="store_true", help="also solve as `parawalk gait` does")
    args = parser.parse_args()
    limit_blas_threads(1)
    gait = Gait(speed=0.5, n_steps=args.steps)
    variants = robot_cfg(args.robot).variants[::-1]  # the simplified model first, if any
    complete = load(args.robot, "complete")

    forward, floor = floor_per_node(complete, args.repeats)
    print(f"{args.robot}: per node (double support, complete model, nv {complete.model.nv})\n")
    print("| | calc | calc + calcDiff | / floor |")
    print("|---|---|---|---|")
    print(f"| floor: Pinocchio | {1e6 * forward:.0f} us | {1e6 * floor:.0f} us | 1.00 |")
    for compiled in (True, False):
        for backend in BACKENDS:
            label = f"{'compiled' if compiled else 'Python'}, {backend} back-end"
            try:
                calc, both = node_times(complete, gait, backend, compiled, args.repeats)
            except ValueError as error:  # the pinocchio back-end refuses 3D loops
                print(f"| {label} | - | - | refused: {error} |")
                continue
            print(f"| {label} | {1e6 * calc:.0f} us | {1e6 * both:.0f} us | {both / floor:.2f} |")

    print(f"\nper FDDP iteration, reference walk ({gait.n_nodes} nodes, 0.5 m/s)\n")
    print("| model | threads | build | per iteration | per node |")
    print("|---|---|---|---|---|")
    runs = [(v, True, 1) for v in variants] + [("complete", False, 1)]
    for variant, compiled, threads in runs:
        if variant not in variants:
            continue
        robot = complete if variant == "complete" else load(args.robot, variant)
        start = time.perf_counter()
        wp = WalkingProblem(robot, gait, options=ModelOptions(compiled=compiled))
        build = time.perf_counter() - start
        per_iter = iteration_time(wp, args.iterations, threads)
        label = (
            variant
            if variant == "simplified"
            else f"complete ({'compiled' if compiled else 'Python'})"
        )
        print(
            f"| {label} | {threads} | {build:.1f} s | {1e3 * per_iter:.0f} ms | "
            f"{1e6 * per_iter / gait.n_nodes:.0f} us |",
            flush=True,
        )
        del wp

    if not args.full:
        return
    print("\nthe reference walk as `parawalk gait --variant V --gait.speed 0.5` solves it\n")
    print("| model | CPU | wall | peak memory | iterations | converged, stop | cost |")
    print("|---|---|---|---|---|---|---|")
    cpu = {}
    runs = [(v, v, ()) for v in variants]  # the default guesses: the complete walk lifted
    if len(variants) == 2:  # and the complete walk from the quasi-static guess
        runs.append(
            ("complete, quasi-static guess", "complete", ("--initial-guess", "quasi_static"))
        )
    for label, variant, extra in runs:
        r = user_solve(args.robot, variant, args.steps, *extra)
        cpu.setdefault(variant, r["cpu"])
        print(
            f"| {label} | {r['cpu']:.1f} s | {r['wall']:.1f} s | {r['peak_gb']:.2f} GB | "
            f"{r.get('iterations', '-')} | {r.get('converged', '-')}, "
            f"{r.get('stop', float('nan')):.1e} | {r.get('cost', float('nan')):.3f} |",
            flush=True,
        )
    if len(cpu) == 2:
        print(f"\ncomplete / simplified CPU: {cpu['complete'] / cpu['simplified']:.1f}x")
    walls = concurrent_walls(args.robot, args.steps, 2)
    print(
        "\ntwo complete walks at once, one process each (as `parawalk compare --jobs 2`): "
        + ", ".join(f"{w:.1f} s" for w in walls)
    )


if __name__ == "__main__":
    main()
