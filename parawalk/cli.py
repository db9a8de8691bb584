"""The ``parawalk`` command line.

Each part of the package contributes its subcommands through a ``register(subparsers)`` function
in its own ``cli`` module, so this file only assembles them:

- ``parawalk model``: robot summary and reduction-ratio plot (:mod:`parawalk.robots.cli`);
- ``parawalk gait`` / ``compare``: walking OCPs, the paper's comparison (:mod:`parawalk.ocp.cli`);
- ``parawalk replay`` / ``play``: gaits and policies in MuJoCo (:mod:`parawalk.envs.cli`);
- ``parawalk train`` / ``eval`` / ``export`` / ``bench``: PPO (:mod:`parawalk.training.cli`);
- ``parawalk demo``: the main job of the README.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

# MuJoCo picks its OpenGL back-end when it is first imported: without a display, render
# off-screen through EGL unless the user chose otherwise.
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

COMMAND_MODULES = (
    "parawalk.robots.cli",
    "parawalk.ocp.cli",
    "parawalk.envs.cli",
    "parawalk.training.cli",
    "parawalk.demo",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="parawalk",
        description="Closed-chain dynamics, optimal control and RL for walkers with parallel "
        "actuation.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise
            continue
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"parawalk {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
