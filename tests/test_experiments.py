"""The paper comparison: its case sets (studies and walk lengths) and its workers."""

from __future__ import annotations

from concurrent.futures import Future

import pytest

from parawalk.experiments.paper_comparison.cases import (
    COM_WEIGHTS,
    QUICK_SPEEDS,
    SETUPS,
    SPEEDS,
    STAIR_HEIGHTS,
    STAIRS,
    STAIRS_CLOSURE_WEIGHT,
    STUDIES,
    Case,
    cases,
)
from parawalk.experiments.paper_comparison.runner import Workers
from parawalk.robots import VARIANTS


def test_a_subset_of_studies_keeps_the_reference_walks_first() -> None:
    full = cases(quick=True)
    assert {c.study for c in full} == set(STUDIES)
    demo = cases(quick=True, studies=("reference",), n_steps=2)
    assert [(c.study, c.variant) for c in demo[:2]] == [("reference", v) for v in VARIANTS]
    assert {c.study for c in demo} == {"reference"}
    assert all(c.n_steps == 2 and c.cfg().gait.n_steps == 2 for c in demo)
    speeds = cases(quick=True, studies=("speed",), setups=("project",))
    assert [c.study for c in speeds[:2]] == ["reference", "reference"]
    assert len(speeds) == 3 * 2 * (1 + len(QUICK_SPEEDS))


def test_every_design_is_solved_by_both_models_from_three_starts() -> None:
    """The quasi-static guess, the model's own reference (the perturbed guess where there is
    none) and the other model's solution mapped across, for every design of both set-ups;
    the design two studies share is solved once."""
    full = cases()
    names = [c.name for c in full]
    assert len(names) == len(set(names))
    # the paper's loops, uncorrected: one probe, the complete reference walk
    (probe,) = [c for c in full if not c.baumgarte]
    assert (probe.setup, probe.study, probe.variant, probe.start) == (
        "paper",
        "reference",
        "complete",
        "quasi_static",
    )
    assert probe.cfg().options.closure_kp == probe.cfg().options.closure_kd == 0.0
    assert all(c.baumgarte for c in cases(quick=True))
    full.remove(probe)
    by_design: dict[tuple, list] = {}
    for c in full:
        by_design.setdefault((c.design, c.variant), []).append(c)
    assert all(len(group) == 3 for group in by_design.values())
    designs = {d for d, _ in by_design}
    assert {(d, v) for d in designs for v in VARIANTS} == set(by_design)
    per_setup = 1 + len(COM_WEIGHTS) - 2 + len(SPEEDS) + len(STAIR_HEIGHTS)
    assert len(designs) == len(SETUPS) * per_setup
    for (design, variant), group in by_design.items():
        starts = {c.start: c for c in group}
        assert "quasi_static" in starts and "mapped" in starts
        mapped = starts["mapped"]
        assert mapped.source.variant != variant and mapped.source.design == design
        assert mapped.source.start != "mapped"
        own = starts.get("own_reference")
        if own is None:  # the reference walk and the lowest climb
            assert "perturbed" in starts
            assert group[0].study == "reference" or group[0].stair_height == STAIR_HEIGHTS[0]
        elif own.study == "stairs":
            assert own.source.stair_height < own.stair_height
            assert own.source.variant == variant
        else:
            assert own.source.study == "reference" and own.source.variant == variant
            assert own.source.start == "quasi_static" and own.source.setup == own.setup
    paper_stairs = [c for c in full if c.setup == "paper" and c.study == "stairs"]
    assert all((c.speed, c.n_steps) == STAIRS["paper"] for c in paper_stairs)
    assert all(c.cfg().weights.closure == STAIRS_CLOSURE_WEIGHT for c in paper_stairs)
    paper = next(c for c in full if c.setup == "paper").cfg().weights
    assert (paper.cop, paper.friction, paper.base_q[1], paper.base_q[5]) == (10, 0, 0, 0)


def test_bad_case_sets_are_refused() -> None:
    with pytest.raises(ValueError, match="unknown studies \\['sprint'\\]"):
        cases(studies=("sprint",))
    with pytest.raises(ValueError, match="at least one step"):
        cases(n_steps=0)
    with pytest.raises(ValueError, match="unknown cost set-ups \\['authors'\\]"):
        cases(setups=("authors",))
    with pytest.raises(ValueError, match="needs source case"):
        Case("speed", "complete", start="mapped")


def _solved(record: dict) -> dict:
    """What a case's record says about its solution (not where or how fast it ran)."""
    solver = {k: record["solver"][k] for k in ("converged", "iterations", "cost", "stop")}
    kept = ("name", "metrics", "costs", "knee_torque", "motor_peak", "warm_start")
    return {"solver": solver, **{k: record[k] for k in kept}}


def _done(result) -> Future:
    future: Future = Future()
    future.set_result(result)
    return future


#: the serial reference of the workers: each case solved here and now
IN_PROCESS = Workers(lambda function, item: _done(function(item)), 1)


def test_a_sweep_on_a_local_ray_gives_the_serial_records(tmp_path) -> None:
    """Two short cases solved in this process and as the tasks of a local Ray of two CPUs: the
    same records."""
    pytest.importorskip("ray")
    from parawalk.experiments.paper_comparison.runner import ray_tasks, solve_cases

    two = [
        Case("reference", "simplified", n_steps=2, max_iter=3),
        Case("speed", "simplified", speed=0.3, n_steps=2, max_iter=3),
    ]
    serial = solve_cases(two, tmp_path / "serial", IN_PROCESS)
    with ray_tasks("local", jobs=2) as workers:
        on_ray = solve_cases(two, tmp_path / "ray", workers)
    assert [_solved(r) for r in on_ray] == [_solved(r) for r in serial]
    assert all((tmp_path / "ray" / "cases" / f"{c.name}.json").is_file() for c in two)


def test_each_case_is_submitted_after_its_source_with_its_record(monkeypatch) -> None:
    """The order in which the full set's cases reach the workers: the complete climbs' chain
    (the critical path) first, every case after the case it starts from, with its record."""
    from parawalk.experiments.paper_comparison import runner

    def solved(args):
        case, _, source = args
        return {"name": case.name, "source": source and source["name"]}

    monkeypatch.setattr(runner, "_worker", solved)
    submitted = []

    def submit(function, item):
        submitted.append(item[0])
        return _done(function(item))

    full = cases()
    records = runner.solve_cases(full, "unused", Workers(submit, 2))
    first = submitted[0]
    assert (first.study, first.variant, first.stair_height) == ("stairs", "complete", 0.02)
    order = {c.name: i for i, c in enumerate(submitted)}
    assert len(order) == len(full) == len(records)
    for c, record in zip(full, records, strict=True):
        assert record["name"] == c.name
        if c.source is None:
            assert record["source"] is None
        else:
            assert record["source"] == c.source.name and order[c.source.name] < order[c.name]
