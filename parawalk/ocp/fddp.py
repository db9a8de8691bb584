"""FDDP on a walking shooting problem, with the reference settings.

:func:`solve` runs ``crocoddyl.SolverFDDP`` from the quasi-static guess or from a previous
solution (warm start), with the reference stopping threshold 1e-3, at most 200 iterations and
``reg_min = 1e-6``, and returns a :class:`SolveResult` with the trajectory and the solver's
figures. :class:`ProgressCallback` prints one line per iteration; :func:`limit_blas_threads`
and :func:`openmp_threads` keep the linear algebra (NumPy's and SciPy's BLAS, Eigen's products
inside Crocoddyl) on one thread per solve: Crocoddyl's threads evaluate the nodes, and
parallel solves run in processes.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TextIO

import crocoddyl
import numpy as np

from parawalk.ocp.config import MAX_ITER, REG_MIN, TH_STOP

_BLAS_SETTERS = (
    "scipy_openblas_set_num_threads64_",
    "scipy_openblas_set_num_threads",
    "openblas_set_num_threads64_",
    "openblas_set_num_threads",
)


def _loaded_libraries(fragment: str) -> list[str]:
    """Paths of the shared libraries loaded in this process whose path contains ``fragment``
    (case-insensitive); none where ``/proc/self/maps`` does not exist."""
    try:
        with open("/proc/self/maps") as maps:
            return sorted({line.split()[-1] for line in maps if fragment in line.lower()})
    except OSError:
        return []


def limit_blas_threads(n: int = 1) -> int:
    """Limit every OpenBLAS loaded in this process (NumPy's and SciPy's) to ``n`` threads.

    The closed-loop derivatives are many products of matrices of a few dozen rows: threaded
    BLAS only adds synchronisation to them, and on a shared machine it made one node's
    derivatives 5x slower (17 ms vs 3.4 ms). Returns the number of libraries changed; does
    nothing where ``/proc/self/maps`` does not exist.
    """
    import ctypes

    changed = 0
    for path in _loaded_libraries("openblas"):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        setter = next((getattr(lib, n) for n in _BLAS_SETTERS if hasattr(lib, n)), None)
        if setter is not None:
            setter(int(n))
            changed += 1
    return changed


@contextlib.contextmanager
def openmp_threads(n: int) -> Iterator[None]:
    """Within the block, OpenMP parallel regions that name no team size run ``n`` threads.

    Those are Eigen's matrix products inside Crocoddyl (its wheel is built with OpenMP);
    Crocoddyl's loops over the nodes name their own (``ShootingProblem.nthreads``) and are not
    affected. Two threads for the products spin between them, for small problems (the lifting's
    one-node OCPs) and whenever another process wants the cores: two complete walks solved at
    once on 2 cores took 126 s each, against 19 and 20 s with one thread for the products
    (``benchmarks/bench_ocp.py --full``). :func:`solve` and the lifting run with one. Usable as
    a decorator; does nothing where no OpenMP runtime is loaded.
    """
    import ctypes

    runtimes = [ctypes.CDLL(path) for path in _loaded_libraries("libgomp")]
    previous = [lib.omp_get_max_threads() for lib in runtimes]
    for lib in runtimes:
        lib.omp_set_num_threads(int(n))
    try:
        yield
    finally:
        for lib, k in zip(runtimes, previous, strict=True):
            lib.omp_set_num_threads(k)


class ProgressCallback(crocoddyl.CallbackAbstract):
    """Print iteration, cost, stopping criterion, dynamic feasibility, step and regularisation."""

    def __init__(self, stream: TextIO | None = None, label: str = "") -> None:
        crocoddyl.CallbackAbstract.__init__(self)
        self.stream = stream or sys.stdout
        self.label = f"[{label}] " if label else ""
        self.start = time.perf_counter()

    def __call__(self, solver: crocoddyl.SolverAbstract) -> None:
        """Print the line of the solver's current iteration (the header first)."""
        if solver.iter == 0:
            self.start = time.perf_counter()
            print(
                f"{self.label}{'iter':>4} {'cost':>13} {'stop':>10} {'feas':>10} "
                f"{'step':>6} {'reg':>8} {'time':>7}",
                file=self.stream,
            )
        print(
            f"{self.label}{solver.iter:>4} {solver.cost:>13.6e} {solver.stop:>10.3e} "
            f"{solver.ffeas:>10.3e} {solver.stepLength:>6.3f} {solver.preg:>8.1e} "
            f"{time.perf_counter() - self.start:>6.1f}s",
            file=self.stream,
            flush=True,
        )


@dataclass
class SolveResult:
    """Outcome of :func:`solve`.

    Attributes:
        xs, us: state (N+1) and control (N) trajectories.
        converged: FDDP reported convergence: the stopping criterion fell below the threshold
            (a run whose backward pass failed, or that stopped at ``max_iter``, did not).
        iterations: FDDP iterations done.
        cost: total cost of the solution.
        stop: final value of the stopping criterion.
        feasibility: final dynamic infeasibility (max gap).
        solve_time: wall-clock seconds spent in ``solve``.
    """

    xs: np.ndarray
    us: np.ndarray
    converged: bool
    iterations: int
    cost: float
    stop: float
    feasibility: float
    solve_time: float

    @property
    def time_per_iteration(self) -> float:
        """Wall-clock seconds per FDDP iteration."""
        return self.solve_time / max(self.iterations, 1)

    def status(self) -> dict:
        """Plain-data summary, for metadata and tables."""
        return {
            "converged": self.converged,
            "iterations": self.iterations,
            "cost": self.cost,
            "stop": self.stop,
            "feasibility": self.feasibility,
            "solve_time": self.solve_time,
        }


def make_solver(
    problem: crocoddyl.ShootingProblem, th_stop: float = TH_STOP, reg_min: float = REG_MIN
) -> crocoddyl.SolverFDDP:
    """An FDDP solver with the reference settings."""
    solver = crocoddyl.SolverFDDP(problem)
    solver.th_stop = th_stop
    solver.reg_min = reg_min
    return solver


def solve(
    problem: crocoddyl.ShootingProblem,
    init: tuple[Sequence[np.ndarray], Sequence[np.ndarray]] | None = None,
    max_iter: int = MAX_ITER,
    th_stop: float = TH_STOP,
    reg_min: float = REG_MIN,
    reg_init: float | None = None,
    verbose: bool = False,
    label: str = "",
    stream: TextIO | None = None,
) -> SolveResult:
    """Solve ``problem`` with FDDP.

    Args:
        problem: the shooting problem.
        init: (xs, us) warm start (a previous solution, or
            :meth:`WalkingProblem.initial_guess`); default Crocoddyl's quasi-static guess
            (x0 everywhere and the controls that hold it).
        max_iter, th_stop, reg_min: solver settings (reference values by default).
        reg_init: the first iteration's regularisation (default ``reg_min``, as Crocoddyl).
        verbose: print one line per iteration (to ``stream``, default stdout).
        label: prefix of the printed lines.

    OpenBLAS is limited to one thread first (see :func:`limit_blas_threads`), and so are
    Eigen's products inside Crocoddyl during the solve (:func:`openmp_threads`); Crocoddyl
    still evaluates the nodes on ``problem.nthreads`` threads.
    """
    limit_blas_threads(1)
    if init is None:
        xs = [np.array(problem.x0) for _ in range(problem.T + 1)]
        us = list(problem.quasiStatic(xs[:-1]))
    else:
        xs, us = [np.asarray(x) for x in init[0]], [np.asarray(u) for u in init[1]]
        if len(xs) != problem.T + 1 or len(us) != problem.T:
            raise ValueError(
                f"warm start has {len(xs)} states and {len(us)} controls; the "
                f"problem needs {problem.T + 1} and {problem.T}"
            )
    solver = make_solver(problem, th_stop, reg_min)
    if verbose:
        solver.setCallbacks([ProgressCallback(stream, label)])
    start = time.perf_counter()
    # FDDP says whether it converged: a backward pass that fails at the largest regularisation
    # returns False with the stopping criterion never computed (left at 0).
    with openmp_threads(1):
        converged = bool(
            solver.solve(xs, us, max_iter, False, reg_min if reg_init is None else reg_init)
        )
    elapsed = time.perf_counter() - start
    return SolveResult(
        xs=np.array(solver.xs),
        us=np.array(solver.us),
        converged=converged and bool(solver.stop <= th_stop) and bool(np.isfinite(solver.cost)),
        iterations=int(solver.iter),
        cost=float(solver.cost),
        stop=float(solver.stop),
        feasibility=float(solver.ffeas),
        solve_time=elapsed,
    )
