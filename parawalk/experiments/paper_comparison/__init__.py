"""The paper's comparison of the complete and the simplified model (Sec. V).

Studies (each on both variants; every simplified solution is lifted onto the complete model):

* ``reference``: flat walk at 0.5 m/s, CoM-height weight 1000;
* ``com_weight``: the CoM-height weight in {0, 10, 100, 250, 500, 1000, 2500, 5000, 10000};
* ``speed``: commanded speed 0.1 to 0.7 m/s with the CoM-height weight 500;
* ``stairs``: stairs of increasing height (single support 0.5 s, double support 0.1 s).

:mod:`.cases` lists the OCPs, :mod:`.runner` solves them in parallel processes and keeps each
finished case's record, so that an interrupted run resumes, and :mod:`.report` turns the records
into figures, the paper's findings 1-6 with a verdict each and ``summary.md``.

Example::

    from parawalk.experiments.paper_comparison import run_comparison

    run_comparison("results/compare", quick=True)
"""

from parawalk.experiments.paper_comparison.cases import Case, cases
from parawalk.experiments.paper_comparison.report import findings, summary_markdown, write_report
from parawalk.experiments.paper_comparison.runner import finished_record, run_case, run_comparison

__all__ = [
    "Case",
    "cases",
    "findings",
    "finished_record",
    "run_case",
    "run_comparison",
    "summary_markdown",
    "write_report",
]
