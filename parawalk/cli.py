"""The ``parawalk`` command line, generated from the configuration tree.

Each part of the package contributes its commands as dataclasses in its own ``cli`` module
(``COMMANDS = {name: Command}``); `tyro <https://brentyi.github.io/tyro/>`_ turns each into a
command whose options are the dataclass's fields, nested configurations included (``--task.sim.
timestep``, ``--train.ppo.lr``), with their documentation as help and their defaults from the one
place they are defined. This file only assembles them:

- ``parawalk model``: robot summary and reduction-ratio plot (:mod:`parawalk.robots.cli`);
- ``parawalk gait``: a walking OCP (:mod:`parawalk.ocp.cli`);
- ``parawalk compare``: the paper's comparison (:mod:`parawalk.experiments.cli`);
- ``parawalk replay``: a gait in MuJoCo (:mod:`parawalk.envs.cli`);
- ``parawalk mpc``: whole-body MPC walking the complete robot (:mod:`parawalk.mpc.cli`);
- ``parawalk train`` / ``eval`` / ``export`` / ``bench`` / ``play``: PPO and its policies in
  MuJoCo (:mod:`parawalk.training.cli`);
- ``parawalk demo``: the main job of the README.

Three options come before the fields: ``--config FILE`` reads a command's configuration (its
``cfg`` field: a run's ``config.json``, a gait's OCP configuration) as the defaults that the
other options then override, ``--preset NAME`` starts from one of a command's ``PRESETS``
(``parawalk train --preset warm``), and ``--task NAME`` puts a registered task
(:data:`parawalk.envs.TASKS`: ``Walk``, ``WalkFast``, ``WalkCommand``, ``Stairs``) in the
command's task configuration (``parawalk bench rl --task Stairs``), the ``--task.*`` options
then overriding its fields.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import importlib
import io
import sys
from typing import Any

COMMAND_MODULES = (
    "parawalk.robots.cli",
    "parawalk.ocp.cli",
    "parawalk.experiments.cli",
    "parawalk.envs.cli",
    "parawalk.mpc.cli",
    "parawalk.training.cli",
    "parawalk.demo",
)


def commands() -> dict[str, type]:
    """Every command of the installed parts of the package, by name."""
    table: dict[str, type] = {}
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:  # a part whose optional dependencies are missing
            if exc.name != name:
                raise
            continue
        table.update(module.COMMANDS)
    return table


def _usage(table: dict[str, type]) -> str:
    from parawalk import __version__

    lines = [
        f"usage: parawalk COMMAND [--config FILE] [--preset NAME] [--task NAME] [OPTIONS]  "
        f"(parawalk "
        f"{__version__})",
        "",
        "Closed-chain dynamics, optimal control and RL for walkers with parallel actuation.",
        "",
        "commands:",
    ]
    for name, cls in table.items():
        # the docstring's first sentence, which may run over several lines
        paragraph = " ".join((cls.__doc__ or "").strip().split("\n\n")[0].split())
        summary = paragraph.split(". ")[0].rstrip(".") + "."
        lines.append(f"  {name:<9}{summary}")
    lines += ["", "`parawalk COMMAND --help` lists a command's options and their defaults."]
    return "\n".join(lines)


def _defaults(name: str, cls: type, argv: list[str]) -> tuple[Any, list[str]]:
    """The command's starting point: a preset, a configuration file, both, or the defaults."""
    pre = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    pre.add_argument("--config")
    pre.add_argument("--preset")
    pre.add_argument("--task")
    known, rest = pre.parse_known_args(argv)
    if known.config is None and known.preset is None and known.task is None:
        return None, rest
    import tyro

    presets = getattr(cls, "PRESETS", {})
    if known.preset is not None and known.preset not in presets:
        raise ValueError(
            f"unknown preset {known.preset!r}; presets of {name}: {', '.join(presets) or 'none'}"
        )
    if known.preset is not None:
        default = presets[known.preset]
    else:
        default = cls(
            **{
                f.name: tyro.MISSING
                for f in dataclasses.fields(cls)
                if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
            }
        )
    if known.config is not None:
        from parawalk.utils.config import load

        if "cfg" not in {f.name for f in dataclasses.fields(cls)}:
            raise ValueError(f"{name} takes no --config")
        default = dataclasses.replace(default, cfg=load(_field_type(cls, "cfg"), known.config))
    if known.task is not None:
        default = dataclasses.replace(
            default, cfg=_with_task(name, getattr(default, "cfg", None), known.task)
        )
    return default, rest


def _with_task(name: str, cfg: Any, task: str) -> Any:
    """``cfg`` (a command's configuration) running the registered task ``task``: the task's
    configuration, with the actuation ``cfg`` had, in place of ``cfg``'s task.

    Raises:
        ValueError: an unknown task (the message lists them), or a command without a task.
    """
    from parawalk.envs import TASKS
    from parawalk.envs.config import TaskCfg

    if task not in TASKS:
        raise ValueError(f"--task {task}: unknown task; tasks: {', '.join(TASKS)}")
    if isinstance(cfg, TaskCfg):
        return dataclasses.replace(TASKS[task].config, actuation=cfg.actuation)
    if not isinstance(getattr(cfg, "task", None), TaskCfg):
        raise ValueError(f"{name} takes no --task")
    chosen = dataclasses.replace(TASKS[task].config, actuation=cfg.task.actuation)
    return dataclasses.replace(cfg, task=chosen)


def _field_type(cls: type, name: str) -> type:
    import typing

    hint = typing.get_type_hints(cls, include_extras=True)[name]
    while typing.get_origin(hint) is typing.Annotated:
        hint = typing.get_args(hint)[0]
    return hint


def parse(name: str, argv: list[str]) -> Any:
    """The command ``parawalk NAME ARGV...`` as an instance of its dataclass, not yet run.

    Raises:
        ValueError: an unknown command or preset, or a configuration file that does not fit.
        SystemExit: ``--help``, or an option that tyro has rejected with its own message.
    """
    import tyro

    table = commands()
    if name not in table:
        raise ValueError(f"unknown command {name!r}; commands: {', '.join(table)}")
    default, rest = _defaults(name, table[name], argv)
    return tyro.cli(
        table[name],
        prog=f"parawalk {name}",
        args=rest,
        default=default,
        config=(tyro.conf.SuppressFixed,),  # a reward term's function is code, not an option
    )


def _parse_reporting_values(name: str, argv: list[str]) -> Any:
    """:func:`parse`, with a value that a configuration refuses (its ``__post_init__``'s
    ``ValueError``, which tyro reports in a box of its own) raised as that ``ValueError``; tyro's
    other reports (unknown or malformed options, with its suggestions) are passed on as they are.

    The refusal is the ``ValueError`` that tyro's exit was raised from (the exception chain
    that Python keeps), so no report is read back."""
    if "-h" in argv or "--help" in argv:  # the help, at the terminal's width
        return parse(name, argv)
    buffer = io.StringIO()
    try:
        with contextlib.redirect_stderr(buffer):
            return parse(name, argv)
    except SystemExit as exc:
        refused = _refusal(exc)
        if refused is not None:
            raise refused from None
        sys.stderr.write(buffer.getvalue())
        raise


def _refusal(exc: BaseException) -> ValueError | None:
    """The innermost ``ValueError`` in the chain of exceptions ``exc`` was raised during, if
    any: the configuration's refusal behind a tyro exit."""
    found, seen = None, set()
    cause = exc.__context__
    while cause is not None and id(cause) not in seen:
        seen.add(id(cause))
        if isinstance(cause, ValueError):
            found = cause
        cause = cause.__context__
    return found


def main(argv: list[str] | None = None) -> int:
    """Run ``parawalk COMMAND ...``; returns the exit status (2 on a usage or input error)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage(commands()), file=sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    if argv[0] == "--version":
        from parawalk import __version__

        print(f"parawalk {__version__}")
        return 0
    name = argv[0]
    try:
        try:
            command = _parse_reporting_values(name, argv[1:])
        except SystemExit as exc:  # --help, or a bad option that tyro has already explained
            return exc.code if isinstance(exc.code, int) else 2
        return int(command.run() or 0)
    except (ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"parawalk {name}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: what was written stays (the commands write atomically)
        print(f"parawalk {name}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
