"""The documents against the committed records: the comparison's findings, verdicts and the
numbers the OCP page quotes from ``docs/compare/results.json.gz``; the attribution bench's
cell records."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

from parawalk.experiments.paper_comparison.report import (
    findings,
    findings_markdown,
    read_results,
    verdicts_line,
)

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


@pytest.fixture(scope="module")
def results() -> dict:
    return read_results(DOCS / "compare" / "results.json.gz")


def test_the_findings_file_is_the_records(results: dict) -> None:
    found = findings(results["cases"], results["robot"])
    generated = findings_markdown(found) + "\n\n" + verdicts_line(found)
    assert (DOCS / "compare" / "findings.md").read_text().strip() == generated


def _docs_blocks():
    """``benchmarks/docs_blocks.py`` (a script, not a package)."""
    path = ROOT / "benchmarks" / "docs_blocks.py"
    spec = importlib.util.spec_from_file_location("docs_blocks", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["docs_blocks"] = module
    spec.loader.exec_module(module)
    return module


def test_every_generated_block_of_the_docs_is_its_records() -> None:
    """The findings (docs/ocp.md, README), the replays (docs/env.md), the attribution bench
    and the MPC episodes and tick (docs/benchmark.md): ``python benchmarks/docs_blocks.py``
    rewrites them."""
    blocks = _docs_blocks()
    assert not blocks.differences()
    assert len(blocks.BLOCKS) == 6


def test_a_changed_block_is_found(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocks = _docs_blocks()
    text = (ROOT / "README.md").read_text()
    (tmp_path / "README.md").write_text(
        text.replace("finding 2 does not reproduce", "finding 2 reproduces")
    )
    verdicts = blocks.BLOCKS[("README.md", "verdicts")]
    monkeypatch.setattr(blocks, "ROOT", tmp_path)
    monkeypatch.setattr(blocks, "BLOCKS", {("README.md", "verdicts"): verdicts})
    assert blocks.differences() == ["README.md: verdicts"]


def _case(results: dict, study: str, variant: str, **case: float) -> dict:
    (record,) = [
        r
        for r in results["cases"]
        if r["case"]["study"] == study
        and r["case"]["variant"] == variant
        and all(abs(r["case"][k] - v) < 1e-9 for k, v in case.items())
    ]
    return record


def test_the_numbers_the_ocp_page_quotes_are_the_records(results: dict) -> None:
    ocp = (DOCS / "ocp.md").read_text()
    # the open loops of the complete climbs above 0.02 m
    for height in (0.05, 0.08, 0.11):
        residual = _case(results, "stairs", "complete", stair_height=height)["metrics"]
        assert f"{residual['closure_residual_max']:.3f}" in ocp
    # the flat walks' largest closure residual
    flat = max(
        r["metrics"]["closure_residual_max"]
        for r in results["cases"]
        if r["case"]["variant"] == "complete" and r["case"]["study"] != "stairs"
    )
    assert f"The flat walks keep the loops within {flat:.1e}".replace("e-0", "e-") in ocp
    # the simplified climbs' first node out of the rods' range and their largest excess
    for height in (0.05, 0.08):
        lifting = _case(results, "stairs", "simplified", stair_height=height)["lifting"]
        first = min(v["node"] for v in lifting["range_violations"])
        assert f"node {first}" in ocp and f"{lifting['max_range_excess']:.3f}" in ocp
    # the current code's simplified reference walk
    ref = _case(results, "reference", "simplified")["solver"]
    assert f"{ref['iterations']} iterations to a cost of {ref['cost']:.3f}" in ocp


def test_every_attribution_cell_record_is_complete() -> None:
    from parawalk.training.bench import CONTROLS

    cells = sorted((DOCS / "bench" / "attribution").glob("*/cells/*.json"))
    import json

    for path in cells:
        record = json.loads(path.read_text())
        control = record["cell"].rsplit("-", 2)[0]
        assert [r["robot"] for r in record["rows"]] == list(CONTROLS[control].evaluated_on)
        assert all(r["envelope_excess_nm"] < 1e-6 for r in record["rows"])
        assert record["curve"], path
