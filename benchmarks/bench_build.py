"""The set-up from a fresh clone, part by part: what ``make demo`` costs a new user.

Run: ``python benchmarks/bench_build.py [--source .] [--json docs/bench/setup/fresh_clone.json]``

Clones ``--source`` (its committed ``HEAD``) into a temporary folder and there, with pip's
cache disabled (as on a new machine):

- ``make venv``: the virtual environment, every dependency and the C++ extension, which
  compiles while pip installs the rest (``Makefile``); each translation unit's compile time is
  recorded on the way (a compiler wrapper), and so is the link;
- ``make demo`` in the ready environment: the demo itself.

The table gives each part's wall time and the whole, beside the 5 minutes aimed for. The
units compile in parallel with each other and with pip, so their times overlap: their sum is
the compile's CPU time, the longest of them the least the compile can take.
"""

from __future__ import annotations

import argparse
import os
import platform
import stat
import subprocess
import tempfile
import time
from pathlib import Path

from parawalk.utils.io import write_record

#: the budget of ``make demo`` from a fresh clone (s)
BUDGET_S = 300.0

WRAPPER = """#!/bin/sh
start=$(date +%s.%N)
"$@"; status=$?
unit=$(printf '%s\\n' "$@" | grep -E '[.]cpp$' | head -n 1)
echo "$start $(date +%s.%N) ${unit:-link}" >> "$COMPILE_LOG"
exit $status
"""


def timed(command: list[str], cwd: Path, env: dict[str, str], log: Path) -> float:
    """Wall time (s) of ``command``, its output in ``log``; a failure raises with the log's
    end."""
    start = time.perf_counter()
    with log.open("w") as out:
        status = subprocess.run(command, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT)
    if status.returncode:
        raise RuntimeError(f"{' '.join(command)} failed:\n{log.read_text()[-3000:]}")
    return time.perf_counter() - start


def measure(source: Path) -> dict:
    """The parts' times of a fresh clone of ``source``."""
    load = os.getloadavg()[0]  # other work on the machine slows the build
    with tempfile.TemporaryDirectory(prefix="parawalk-build-") as tmp:
        tmp_path = Path(tmp)
        clone = tmp_path / "parawalk"
        subprocess.run(["git", "clone", "--quiet", str(source), str(clone)], check=True)
        wrapper = tmp_path / "timed-cc"
        wrapper.write_text(WRAPPER)
        wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
        compile_log = tmp_path / "compile.log"
        env = {
            **os.environ,
            "PIP_NO_CACHE_DIR": "1",
            "COMPILE_LOG": str(compile_log),
            "CC": f"{wrapper} gcc",
            "CXX": f"{wrapper} g++",
            "LDSHARED": f"{wrapper} gcc -shared",
        }
        venv_s = timed(["make", "venv"], clone, env, tmp_path / "venv.log")
        demo_s = timed(["make", "demo"], clone, env, tmp_path / "demo.log")
        units: dict[str, float] = {}
        for line in compile_log.read_text().splitlines():
            begin, end, unit = line.split(maxsplit=2)
            units[Path(unit).name] = float(end) - float(begin)
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=clone, capture_output=True, text=True
        ).stdout.strip()
    return {
        "source_commit": commit,
        "machine": f"{os.cpu_count()} CPUs, {platform.processor() or platform.machine()}",
        "load_average_before": load,
        "make_venv_s": venv_s,
        "make_demo_in_ready_venv_s": demo_s,
        "fresh_clone_to_demo_s": venv_s + demo_s,
        "budget_s": BUDGET_S,
        "units_s": units,
    }


def table(record: dict) -> str:
    """The parts in Markdown."""
    units = {k: v for k, v in record["units_s"].items() if k != "link"}
    lines = [
        "| part | wall s |",
        "|---|---|",
        f"| `make venv` (dependencies and the C++ extension) | {record['make_venv_s']:.0f} |",
        *(f"| - compile `{name}` | {s:.0f} |" for name, s in sorted(units.items())),
        f"| - link | {record['units_s'].get('link', float('nan')):.1f} |",
        f"| `make demo` in the ready environment | {record['make_demo_in_ready_venv_s']:.0f} |",
        f"| **fresh clone to the demo's end** | **{record['fresh_clone_to_demo_s']:.0f}** "
        f"(budget {record['budget_s']:.0f}) |",
    ]
    return "\n".join(lines)


def summary(record: dict) -> str:
    """The record in one sentence, for the README."""
    units = {k: v for k, v in record["units_s"].items() if k != "link"}
    longest = max(units, key=units.get)
    return (
        f"From a fresh clone on a {record['machine'].split(',')[0].replace('CPUs', 'CPU')} "
        f"machine (load average {record['load_average_before']:.1f} at the start), `make venv` "
        f"took {record['make_venv_s']:.0f} s, the longest compile being `{longest}`'s "
        f"{units[longest]:.0f} s, and the demo {record['make_demo_in_ready_venv_s']:.0f} s: "
        f"{record['fresh_clone_to_demo_s']:.0f} s in all (`benchmarks/bench_build.py`, "
        "[docs/bench/setup/](docs/bench/setup/fresh_clone.md))."
    )


def main() -> None:
    """Measure, print, and optionally write the record."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=Path(__file__).resolve().parents[1])
    parser.add_argument("--json", type=Path, help="also write the record and its table here")
    args = parser.parse_args()
    record = measure(args.source)
    text = table(record)
    print(text)
    if args.json:
        write_record(args.json, record, text)


if __name__ == "__main__":
    main()
