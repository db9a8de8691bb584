"""``parawalk gait`` and ``parawalk compare``: walking OCPs from the command line.

* ``parawalk gait --variant complete --speed 0.5 [--steps 8] [--stair-height 0.05] -o gait.npz``
  solves one walk and writes a reference gait file (:mod:`parawalk.gaits.reference_gait`);
* ``parawalk compare [--quick] [-o results/compare]`` runs the paper's comparison
  (:mod:`parawalk.experiments.paper_comparison`).
"""

from __future__ import annotations

import argparse

from parawalk.robots import DEFAULT_ROBOT


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``gait`` and ``compare`` subcommands."""
    p = subparsers.add_parser(
        "gait",
        help="solve a walking OCP and write a reference gait file",
        description="Solve the walking OCP (FDDP from the quasi-static "
        "guess) and write the trajectory as a reference gait (.npz).",
    )
    p.add_argument("--robot", default=DEFAULT_ROBOT)
    p.add_argument("--variant", default="complete", help="complete or simplified")
    p.add_argument("--speed", type=float, default=0.5, help="commanded speed (m/s)")
    p.add_argument("--steps", type=int, default=8, help="number of steps")
    p.add_argument(
        "--stair-height",
        type=float,
        default=0.0,
        help="climb stairs of this height (m); 0 is flat ground",
    )
    p.add_argument(
        "--com-height-weight",
        type=float,
        default=None,
        help="weight of the CoM-height cost (default: the reference 1000)",
    )
    p.add_argument(
        "--closure-gains",
        type=float,
        nargs=2,
        default=(100.0, 20.0),
        metavar=("KP", "KD"),
        help="Baumgarte gains of the loop closures (complete "
        "model; default 100 20; the reference OCP has none: 0 0)",
    )
    p.add_argument("--max-iter", type=int, default=200)
    p.add_argument("--quiet", action="store_true", help="no per-iteration progress")
    p.add_argument("-o", "--output", required=True, help="output .npz file")
    p.set_defaults(func=_gait)

    p = subparsers.add_parser(
        "compare",
        help="complete vs simplified model: the paper's studies",
        description="Reference walk, CoM-height-weight sweep, speed sweep "
        "and stairs on both models, with lifting; figures and a summary.",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="a reduced set: 4-step walks, 12 cases (about 14 min on 2 cores)",
    )
    p.add_argument("-o", "--output", default="results/compare", help="output folder")
    p.add_argument("--jobs", type=int, default=None, help="parallel processes (default: cores)")
    p.add_argument(
        "--redo",
        action="store_true",
        help="solve every case again (default: keep the cases an earlier run into the same "
        "folder finished, so an interrupted comparison resumes)",
    )
    p.set_defaults(func=_compare)


def _gait(args: argparse.Namespace) -> int:
    import dataclasses

    from parawalk.ocp import CostWeights, Gait, ModelOptions, OcpCfg
    from parawalk.ocp.solve import solve_gait
    from parawalk.robots import load

    robot = load(args.robot, args.variant)
    if args.stair_height:
        gait = Gait.stairs(args.stair_height, n_steps=args.steps, speed=args.speed)
    else:
        gait = Gait(speed=args.speed, n_steps=args.steps)
    weights = CostWeights()
    if args.com_height_weight is not None:
        weights = dataclasses.replace(weights, com_height=args.com_height_weight)
    print(
        f"{robot.name}/{robot.variant}: {gait.n_steps} steps at {gait.speed} m/s, "
        f"{gait.n_nodes} nodes ({gait.duration:.2f} s)",
        flush=True,
    )
    command = (
        f"parawalk gait --robot {args.robot} --variant {args.variant} --speed "
        f"{args.speed} --steps {args.steps} --stair-height {args.stair_height}"
        + (
            f" --com-height-weight {args.com_height_weight}"
            if args.com_height_weight is not None
            else ""
        )
        + f" --closure-gains {args.closure_gains[0]} {args.closure_gains[1]}"
        + f" -o {args.output}"
    )
    options = ModelOptions(closure_kp=args.closure_gains[0], closure_kd=args.closure_gains[1])
    cfg = OcpCfg(
        robot=args.robot,
        variant=args.variant,
        gait=gait,
        weights=weights,
        options=options,
        max_iter=args.max_iter,
    )
    gait_file, result, summary = solve_gait(cfg, robot, verbose=not args.quiet, command=command)
    path = gait_file.save(args.output)
    print(summary)
    print(f"wrote {path}")
    return 0 if result.converged else 1


def _compare(args: argparse.Namespace) -> int:
    from parawalk.experiments.paper_comparison import run_comparison

    run_comparison(args.output, quick=args.quick, jobs=args.jobs, redo=args.redo)
    return 0
