"""Experiments built on the library: studies that solve, compare and report, outside its core.

* :mod:`parawalk.experiments.paper_comparison`: the paper's comparison of the complete and the
  simplified model (``parawalk compare``).

An experiment may use :mod:`parawalk.ocp`, :mod:`parawalk.gaits`, :mod:`parawalk.robots` and
:mod:`parawalk.utils`; none of those imports an experiment.
"""
