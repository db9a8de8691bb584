"""The paper comparison's case sets: studies and walk lengths."""

from __future__ import annotations

import pytest

from parawalk.experiments.paper_comparison.cases import STUDIES, cases
from parawalk.robots import VARIANTS


def test_a_subset_of_studies_keeps_the_reference_walks_first() -> None:
    full = cases(quick=True)
    assert {c.study for c in full} == set(STUDIES)
    demo = cases(quick=True, studies=("reference",), n_steps=2)
    assert [(c.study, c.variant) for c in demo] == [("reference", v) for v in VARIANTS]
    assert all(c.n_steps == 2 and c.cfg().gait.n_steps == 2 for c in demo)
    speeds = cases(quick=True, studies=("speed",))
    assert [c.study for c in speeds[:2]] == ["reference", "reference"]
    assert {c.study for c in speeds[2:]} == {"speed"}
    assert len(speeds) == 2 + len([c for c in full if c.study == "speed"])


def test_bad_case_sets_are_refused() -> None:
    with pytest.raises(ValueError, match="unknown studies \\['sprint'\\]"):
        cases(studies=("sprint",))
    with pytest.raises(ValueError, match="at least one step"):
        cases(n_steps=0)
