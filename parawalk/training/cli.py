"""``parawalk train`` / ``eval`` / ``export`` / ``bench``: PPO on the walking environment.

::

    parawalk train --algo rsl-rl --actuation complete --init warm --steps 300000
    parawalk train --run-dir runs/rsl-rl-complete-warm-s0 --resume      # after Ctrl-C or a kill
    parawalk eval runs/rsl-rl-complete-warm-s0 --seeds 5                 # on the complete robot
    parawalk export runs/rsl-rl-complete-warm-s0 -o walk.onnx
    parawalk bench rl --steps 100000 --seeds 2

Torch and the learning libraries are imported inside the handlers, so the rest of the command
line starts fast and works without the ``train`` extra.
"""

from __future__ import annotations

import argparse
import dataclasses
import typing
from pathlib import Path

from parawalk.robots import VARIANTS
from parawalk.training.config import Algo, Init, RunCfg, preset
from parawalk.utils import config

ALGOS, INITS = typing.get_args(Algo), typing.get_args(Init)


def _run_cfg(args: argparse.Namespace) -> RunCfg:
    """The run of ``train``'s flags: ``--config`` (a ``config.json``) or the ``--init``
    preset, with the flags given set on it."""
    if args.config:
        run = config.load(RunCfg, args.config)
        train = run.train if args.init is None else dataclasses.replace(run.train, init=args.init)
    else:
        run, train = RunCfg(), preset(args.init or "scratch")
    flags = {k: getattr(args, k) for k in ("algo", "steps", "seed", "num_envs", "device")}
    flags["checkpoint_every"] = args.checkpoint_every
    ppo = {"n_steps": args.n_steps, "lr": args.lr}
    task = {"actuation": args.actuation, "gait": args.reference}
    train = dataclasses.replace(
        train,
        **{k: v for k, v in flags.items() if v is not None},
        ppo=dataclasses.replace(train.ppo, **{k: v for k, v in ppo.items() if v is not None}),
    )
    task_cfg = dataclasses.replace(run.task, **{k: v for k, v in task.items() if v is not None})
    return dataclasses.replace(run, task=task_cfg, train=train)


def _train(args: argparse.Namespace) -> int:
    from parawalk.training.run import train

    if args.resume:
        if args.run_dir is None:
            raise ValueError("--resume needs --run-dir")
        try:
            run = train(run_dir=args.run_dir, resume=True, steps=args.steps)
        except KeyboardInterrupt:
            return 130
    else:
        cfg = _run_cfg(args)
        t = cfg.train
        run_dir = args.run_dir or f"runs/{t.algo}-{cfg.task.actuation}-{t.init}-s{t.seed}"
        try:
            run = train(cfg, run_dir)
        except KeyboardInterrupt:
            return 130
    print(f"run directory: {run} (TensorBoard: tensorboard --logdir {Path(run) / 'tb'})")
    return 0


def _eval(args: argparse.Namespace) -> int:
    from parawalk.training.evaluate import evaluate, format_summary

    result = evaluate(
        args.run,
        robot=args.robot,
        seeds=args.seeds,
        reset_noise=args.reset_noise,
        randomize=args.randomize,
        video=not args.no_video,
        which="final" if args.final else "best",
    )
    print(format_summary(result))
    return 0


def _export(args: argparse.Namespace) -> int:
    from parawalk.policies import export_onnx
    from parawalk.training.checkpoints import CONFIG, policy_dir

    source, chosen = Path(args.run), "given"
    if (source / CONFIG).is_file():  # a run directory: its best policy, as eval takes it
        source, chosen = policy_dir(source, "final" if args.final else "best")
    out = args.output or str(Path(args.run) / "policy.onnx")
    error = export_onnx(source, out)
    print(f"wrote {out} from the {chosen} policy (max |onnxruntime - torch| = {error:.2e})")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from parawalk.training.bench import BenchCfg, format_table, run_bench

    cfg = BenchCfg(
        algo=args.algo,
        steps=args.steps,
        seeds=args.seeds,
        warm_seeds=args.warm_seeds,
        actuations=tuple(args.actuations),
        inits=tuple(args.inits),
        eval_seeds=args.eval_seeds,
        **({} if args.threshold is None else {"threshold": args.threshold}),
    )
    result = run_bench(cfg, args.out)
    print(format_table(result))
    print(f"results in {args.out}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``train``, ``eval``, ``export`` and ``bench`` to the ``parawalk`` command line."""
    p = subparsers.add_parser("train", help="train a walking policy with PPO")
    p.add_argument("--algo", choices=ALGOS)
    p.add_argument("--actuation", choices=VARIANTS)
    p.add_argument(
        "--init", choices=INITS, help="scratch, or warm start from the reference (its preset)"
    )
    p.add_argument("--steps", type=int, help="total environment steps")
    p.add_argument("--seed", type=int)
    p.add_argument("--num-envs", type=int, help="parallel environments (scale up on big machines)")
    p.add_argument("--n-steps", type=int, help="steps per environment and PPO iteration")
    p.add_argument("--lr", type=float, help="(initial) PPO learning rate of the run")
    p.add_argument("--device", help="torch device of the learner: cpu, cuda, cuda:1...")
    p.add_argument("--reference", help="reference gait .npz (default: the shipped walk)")
    p.add_argument("--checkpoint-every", type=int, help="PPO iterations between checkpoints")
    p.add_argument("--config", help="a run's config.json (RunCfg); the flags override it")
    p.add_argument("--run-dir", help="default: runs/<algo>-<actuation>-<init>-s<seed>")
    p.add_argument("--resume", action="store_true", help="continue the run in --run-dir")
    p.set_defaults(func=_train)

    p = subparsers.add_parser("eval", help="evaluate a trained policy on the robot")
    p.add_argument("run", help="run directory")
    p.add_argument("--robot", choices=VARIANTS, default="complete")
    p.add_argument("--seeds", type=int, default=5, help="episodes (one seed each)")
    p.add_argument("--reset-noise", type=float, default=0.02, help="joint noise at reset (rad)")
    p.add_argument("--randomize", action="store_true", help="domain randomisation on")
    p.add_argument("--no-video", action="store_true")
    p.add_argument(
        "--final",
        action="store_true",
        help="evaluate the last policy, not the best one kept during training (<run>/best)",
    )
    p.set_defaults(func=_eval)

    p = subparsers.add_parser("export", help="export a policy to ONNX (checked with onnxruntime)")
    p.add_argument("run", help="run directory (its best policy), <run>/best or a policy.pt")
    p.add_argument("-o", "--output", help="default: <run>/policy.onnx")
    p.add_argument("--final", action="store_true", help="export a run's last policy, not its best")
    p.set_defaults(func=_export)

    p = subparsers.add_parser("bench", help="benchmarks: `bench rl` compares PPO set-ups")
    p.add_argument("what", choices=["rl"])
    p.add_argument("--algo", choices=ALGOS, default="rsl-rl")
    p.add_argument("--steps", type=int, default=20_000, help="environment steps per run")
    p.add_argument("--seeds", type=int, default=1)
    p.add_argument(
        "--warm-seeds", type=int, default=None, help="seeds of the warm cells (default: --seeds)"
    )
    p.add_argument("--actuations", nargs="+", choices=VARIANTS, default=list(VARIANTS))
    p.add_argument("--inits", nargs="+", choices=INITS, default=list(INITS))
    p.add_argument(
        "--threshold",
        type=float,
        default=None,
        help="tracking-return threshold (default: BenchCfg's, 250)",
    )
    p.add_argument("--eval-seeds", type=int, default=3)
    p.add_argument("--out", default="results/bench_rl")
    p.set_defaults(func=_bench)
