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
        parts = row["physics_ratio"] + row["reset_ratio"] + row["task_ratio"]
        assert parts == pytest.approx(row["env_overhead_ratio"], rel=1e-9)
        assert row["physics_ratio"] > 0.5 and row["reset_ratio"] >= 0.0
    assert results["commit"] and results["versions"]["mujoco"] and results["machine"]


def test_the_table_beside_the_record_is_the_record(record: tuple[dict, str]) -> None:
    results, table = record
    bench_env = _bench_env()
    assert table.strip() == bench_env.table(results)
    assert "2 worlds, 1 thread" in table
    assert "left to the task within 1.25x raw `mj_step`" in table
    assert "times raw `mj_step`'s time a step" in bench_env.summary(results)


def test_the_times_a_step_are_the_ratios_of_one_env_step(record: tuple[dict, str]) -> None:
    """raw ``mj_step``'s time times the env's overhead is the env's step; what the budget
    leaves to the task plus the physics and resets is the budget."""
    results, _ = record
    bench_env = _bench_env()
    for row in results["actuations"].values():
        times = bench_env.derived(row)
        step_us = 1e6 / row["env_steps_per_s"]
        assert times["raw_step_us"] * row["env_overhead_ratio"] == pytest.approx(step_us)
        assert times["task_us"] == pytest.approx(row["task_ratio"] * times["raw_step_us"])
        spent = row["physics_ratio"] + row["reset_ratio"]
        assert times["task_budget_us"] / times["raw_step_us"] + spent == pytest.approx(
            bench_env.SINGLE_ENV_BUDGET
        )
