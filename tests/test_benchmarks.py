"""The environment benchmark end to end: its record, its table and the parts of one env's step."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def record(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, str]:
    out = tmp_path_factory.mktemp("bench") / "throughput.json"
    args = "--steps 60 --repeat 1 --worlds 2 --threads 1 --closure-steps 30 --open-loop-episodes 1"
    subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "bench_env.py"), *args.split(), "--out", out],
        check=True,
        capture_output=True,
        timeout=600,
    )
    return json.loads(out.read_text()), out.with_suffix(".md").read_text()


def _bench_env():
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        import bench_env
    finally:
        sys.path.pop(0)
    return bench_env


def test_the_parts_of_one_env_step_add_up_to_its_overhead(record: tuple[dict, str]) -> None:
    results, _ = record
    assert set(results["actuations"]) == {"complete", "simplified"}
    for row in results["actuations"].values():
        # each part is measured on its own (the task is the rest): every one is a real share
        assert 0.5 < row["physics_ratio"] < row["env_overhead_ratio"]
        assert row["task_ratio"] > 0.0 and row["reset_ratio"] >= 0.0
        assert row["resets_per_1000_steps"] > 0 and row["reset_ms"] > 0.0
    assert results["commit"] and results["versions"]["mujoco"] and results["machine"]


def test_the_table_beside_the_record_is_the_record(record: tuple[dict, str]) -> None:
    results, table = record
    bench_env = _bench_env()
    assert table.strip() == bench_env.table(results)
    assert "2 worlds, 1 thread" in table
    assert "left to the task within 1.25x raw `mj_step`" in table
    assert "times raw `mj_step`'s time a step" in bench_env.summary(results)


def test_the_times_a_step_are_computed_from_the_ratios() -> None:
    """A row of known ratios: raw ``mj_step`` 10 substeps at 10 000 steps/s is 1000 µs a step;
    the task's 0.7 of it is 700 µs; 1.25 - 1.1 - 0.05 leaves 100 µs."""
    bench_env = _bench_env()
    row = {
        "frame_skip": 10,
        "raw_mj_step_per_s": 10_000.0,
        "physics_ratio": 1.1,
        "reset_ratio": 0.05,
        "task_ratio": 0.7,
    }
    times = bench_env.derived(row)
    assert times["raw_step_us"] == pytest.approx(1000.0)
    assert times["task_us"] == pytest.approx(700.0)
    assert times["task_budget_us"] == pytest.approx(100.0)
    over = bench_env.derived({**row, "physics_ratio": 1.3})
    assert over["task_budget_us"] == pytest.approx(-100.0)  # physics and resets alone exceed it
