"""The generated blocks of the documentation, written from the committed records.

Run: ``python benchmarks/docs_blocks.py`` (``--check`` only compares, exiting 1 on a
difference; ``tests/test_docs_records.py`` runs the same comparison).

A block is the text between ``<!-- NAME: begin -->`` and ``<!-- NAME: end -->`` in a document;
:data:`BLOCKS` says which record makes each one:

- ``findings.md`` (``docs/ocp.md``) and ``verdicts`` (``README.md``): the comparison's findings
  tables and verdicts, from ``docs/compare/results.json.gz``;
- ``compare-runs`` (``docs/ocp.md``): what the full and the quick comparison solved, from their
  ``results.json.gz``;
- ``replay-walk`` (``docs/env.md``): the zero-residual replays, from
  ``docs/bench/replay/walk.json``;
- ``attribution-walk``, ``attribution-walk_fast`` and ``attribution-stairs_80mm``
  (``docs/benchmark.md``): each attribution bench's summary and the effects its controls
  isolate, from the cell records of ``docs/bench/attribution/<task>/cells/``;
- ``deployment-walk`` (``docs/benchmark.md``): its policies with the deployment's and the
  envelope's changes undone, from ``docs/bench/attribution/walk/deployment.json``;
- ``mpc-tasks`` and ``mpc-tick`` (``docs/benchmark.md``): the MPC episodes and the tick's cost,
  from ``docs/bench/mpc/``;
- ``build`` (``README.md``): a fresh clone's set-up and demo times, from
  ``docs/bench/setup/fresh_clone.json``;
- ``env-throughput`` (``docs/env.md``) and ``env-summary`` (``README.md``): the environments'
  throughput, one env's overhead and where it goes, the loop openings and the zero-residual
  replays, from ``docs/bench/env/throughput.json``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

from parawalk.experiments.paper_comparison.report import (
    findings_markdown,
    read_results,
    run_table,
    setup_findings,
    verdicts_line,
)
from parawalk.training.bench import attribution, attribution_table, summarize, summary_table

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _benchmark(name: str):
    """A module of this folder (the benchmarks are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(name, Path(__file__).parent / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _findings() -> list:
    results = read_results(DOCS / "compare" / "results.json.gz")
    return setup_findings(results["cases"], results["robot"])


def _compare_runs() -> str:
    return run_table(
        {
            "full": read_results(DOCS / "compare" / "results.json.gz"),
            "quick": read_results(DOCS / "compare" / "quick" / "results.json.gz"),
        }
    )


def _deployment(task: str) -> str:
    rows = json.loads((DOCS / "bench" / "attribution" / task / "deployment.json").read_text())
    return _benchmark("deployment_attribution").table(rows["rows"])


def _attribution(task: str) -> str:
    cells = sorted((DOCS / "bench" / "attribution" / task / "cells").glob("*.json"))
    rows = [row for path in cells for row in json.loads(path.read_text())["rows"]]
    summary = summarize(rows)
    return summary_table(summary) + "\n\n" + attribution_table(attribution(summary))


def _replay() -> str:
    record = json.loads((DOCS / "bench" / "replay" / "walk.json").read_text())
    return _benchmark("replay_attribution").format_table(record["task"], record["rows"])


def _throughput() -> dict:
    return json.loads((DOCS / "bench" / "env" / "throughput.json").read_text())


def _mpc_tick() -> str:
    rows = json.loads((DOCS / "bench" / "mpc" / "tick.json").read_text())["rows"]
    return _benchmark("bench_mpc").table(rows)


#: (document, block name) -> the block's text, generated from the records
BLOCKS: dict[tuple[str, str], Callable[[], str]] = {
    ("docs/ocp.md", "findings.md"): lambda: findings_markdown(_findings()),
    ("README.md", "verdicts"): lambda: verdicts_line(_findings()),
    ("docs/ocp.md", "compare-runs"): _compare_runs,
    ("docs/benchmark.md", "deployment-walk"): lambda: _deployment("walk"),
    ("docs/env.md", "replay-walk"): _replay,
    ("docs/benchmark.md", "attribution-walk"): lambda: _attribution("walk"),
    ("docs/benchmark.md", "attribution-walk_fast"): lambda: _attribution("walk_fast"),
    ("docs/benchmark.md", "attribution-stairs_80mm"): lambda: _attribution("stairs_80mm"),
    ("docs/benchmark.md", "mpc-tasks"): lambda: _benchmark("mpc_tasks").table(
        DOCS / "bench" / "mpc"
    ),
    ("docs/benchmark.md", "mpc-tick"): _mpc_tick,
    ("README.md", "build"): lambda: _benchmark("bench_build").summary(
        json.loads((DOCS / "bench" / "setup" / "fresh_clone.json").read_text())
    ),
    ("docs/env.md", "env-throughput"): lambda: _benchmark("bench_env").table(_throughput()),
    ("README.md", "env-summary"): lambda: _benchmark("bench_env").summary(_throughput()),
}


def pattern(name: str) -> re.Pattern[str]:
    """The block ``name`` in a document (its text is group 2)."""
    tag = re.escape(name)
    return re.compile(rf"(<!-- {tag}: begin -->)(.*?)(<!-- {tag}: end -->)", re.S)


def block(text: str, name: str) -> str:
    """The text of block ``name`` in ``text``, stripped (``KeyError`` without one)."""
    match = pattern(name).search(text)
    if match is None:
        raise KeyError(f"no block {name!r}")
    return match.group(2).strip()


def differences() -> list[str]:
    """The blocks whose text is not their records' (document: block)."""
    return [
        f"{doc}: {name}"
        for (doc, name), make in BLOCKS.items()
        if block((ROOT / doc).read_text(), name) != make().strip()
    ]


def write() -> None:
    """Write every block from its records."""
    for (doc, name), make in BLOCKS.items():
        path = ROOT / doc
        text = path.read_text()
        body = make().strip()
        # a block written within a line (a table cell) stays within its line
        new, count = pattern(name).subn(
            lambda m, body=body: (
                m.group(1)
                + (body if "\n" not in m.group(2) and "\n" not in body else f"\n{body}\n")
                + m.group(3)
            ),
            text,
        )
        if count != 1:
            raise KeyError(f"{doc} has {count} blocks {name!r}, not one")
        path.write_text(new)


def main() -> None:
    """Write the blocks, or with ``--check`` list those that differ."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare only")
    args = parser.parse_args()
    if args.check:
        stale = differences()
        print("\n".join(stale) or "every block is its records'")
        raise SystemExit(1 if stale else 0)
    write()


if __name__ == "__main__":
    main()
