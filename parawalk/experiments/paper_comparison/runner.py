"""Solving the cases of the paper's comparison: workers, starts, resumable records.

Each case (:func:`run_case`) is solved from its start, its simplified solutions lifted onto
the complete model, and its gait file and record (``cases/<case>.json``) written as soon as it
is done; a rerun into the same folder keeps the finished records (:func:`finished_record`).
:func:`solve_cases` submits every case as soon as the case its start comes from
(:attr:`Case.source`) is solved, the longest chain of dependent solves first (the complete
climbs, each started from the one a stair lower).
:func:`run_comparison` then writes the report (:mod:`.report`).

The cases run on workers: local processes (:func:`local_processes`, ``--jobs N``) or the tasks
of a Ray cluster (:func:`ray_tasks`, ``--ray ADDRESS``, the ``ray`` extra), each worker solving
one case at a time in a fresh process (a complete-model solve holds gigabytes until it ends).
The records are the same on either; on a cluster, every node needs parawalk installed and the
output folder on a shared file system.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import multiprocessing
import os
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from parawalk.experiments.paper_comparison.cases import (
    COM_WEIGHTS,
    COMPARISON_MAX_ITER,
    PERTURBATION,
    PERTURBATION_SEED,
    QUICK_COM_WEIGHTS,
    QUICK_SPEEDS,
    QUICK_STAIR_HEIGHTS,
    REFERENCE_WEIGHT,
    SETUP_WEIGHTS,
    SETUPS,
    SPEED_STUDY_WEIGHT,
    SPEEDS,
    STAIR_HEIGHTS,
    STAIRS,
    STAIRS_CLOSURE_WEIGHT,
    STUDIES,
    Case,
    cases,
)
from parawalk.experiments.paper_comparison.report import write_report
from parawalk.gaits import ReferenceGait
from parawalk.gaits.conversion import serial_states_from_complete
from parawalk.ocp import WalkingProblem, lift, solution_gait
from parawalk.ocp.lifting import linkage_ratios
from parawalk.ocp.solve import gait_metrics, solve_gait
from parawalk.robots import DEFAULT_ROBOT, load, robot_cfg
from parawalk.utils.io import write_json


class NoStart(Exception):
    """A case's start does not exist: its source case failed, or its solution does not map
    onto the other model (a simplified solution that leaves the linkages' range)."""


def _start(
    case: Case, wp: WalkingProblem, source: dict[str, Any] | None
) -> tuple[list[np.ndarray], list[np.ndarray]] | None:
    """The warm start (xs, us) of ``case`` on its problem ``wp``, from the record of its
    source case where it has one; ``None``: the quasi-static guess.

    Raises:
        NoStart: the source failed, or its solution does not map onto this model.
    """
    if case.start == "quasi_static":
        return None
    if case.start == "perturbed":
        xs, us = wp.initial_guess()
        offsets = np.random.default_rng(PERTURBATION_SEED).uniform(
            -PERTURBATION, PERTURBATION, wp.robot.model.nq - 7
        )
        for x in xs[1:]:
            x[7 : wp.robot.model.nq] += offsets
        return xs, us
    if source is None or "error" in source:
        why = source.get("error", "") if source else "not solved"
        raise NoStart(f"its source case {case.source.name} failed: {why}")
    if case.start == "mapped" and case.variant == "complete":
        if "lifted_file" not in source:
            lifting = source["lifting"]
            raise NoStart(
                f"the simplified solution lifts onto {lifting['lifted_nodes']} of "
                f"{wp.problem.T} intervals only (past a linkage's range by "
                f"{lifting['max_range_excess']:.3f} rad)"
            )
        ref = ReferenceGait.load(source["lifted_file"])
        xs, us = list(ref.xs), list(ref.tau)
    elif case.start == "mapped":
        complete = load(case.robot, "complete")
        xs, us = serial_states_from_complete(ReferenceGait.load(source["file"]), wp.robot, complete)
    else:
        ref = ReferenceGait.load(source["file"])
        xs, us = list(ref.xs), list(ref.tau)
    if len(us) != wp.problem.T:
        raise NoStart(f"{case.source.name} has {len(us)} intervals, the case {wp.problem.T}")
    return xs, us


def run_case(case: Case, folder: str, source: dict[str, Any] | None = None) -> dict[str, Any]:
    """Solve one case from its start (:attr:`Case.start`; ``source`` is the record of the case
    it starts from), lift it when simplified; write its gait file (and the lifted one); return
    its record. The record's ``knee_ratio`` and ``knee_torque`` are those of the robot's
    linkage with dead centres (BattoBot: the knee).

    Raises:
        NoStart: the case's start does not exist.
    """
    cfg = case.cfg()
    robot = load(case.robot, case.variant)
    wp = WalkingProblem.from_cfg(cfg, robot)
    init = _start(case, wp, source)
    gait_file, result, _ = solve_gait(
        cfg, robot, command=f"parawalk compare ({case.name})", init=init, problem=wp
    )
    path = gait_file.save(Path(folder) / "cases" / f"{case.name}.npz")
    record = {
        "case": dataclasses.asdict(case),
        "name": case.name,
        "file": str(path),
        "solver": result.status(),
        "metrics": gait_file.metadata["metrics"],
        "costs": gait_file.metadata["cost_terms"],
        "warm_start": init is not None,
    }
    complete = robot if case.variant == "complete" else load(case.robot, "complete")
    watched = [
        complete.actuated_joints.index(m)
        for link in complete.cfg.singular_linkages
        for m in complete.cfg.per_leg(link.motors[:1])
    ]
    if case.variant == "complete":
        record["knee_ratio"] = [linkage_ratios(robot, q).tolist() for q in gait_file.q]
        record["knee_torque"] = gait_file.tau[:, watched].tolist()
        record["motor_peak"] = np.abs(gait_file.tau).max(axis=0).tolist()
    else:
        lifted = lift(complete, gait_file)
        record["lifting"] = lifted.status()
        record["lifting_report"] = lifted.report()
        record["knee_ratio"] = np.nan_to_num(lifted.linkage_ratio, nan=-1.0).tolist()
        record["knee_torque"] = lifted.us[:, watched].tolist()
        record["motor_peak"] = (
            np.abs(lifted.us).max(axis=0).tolist()
            if lifted.us.size
            else [float("nan")] * len(complete.actuated_joints)
        )
        if lifted.lifted_nodes == gait_file.n_intervals:
            on_complete_wp = WalkingProblem.from_cfg(
                dataclasses.replace(cfg, variant="complete"), complete
            )
            on_complete = solution_gait(on_complete_wp, lifted.xs, lifted.us)
            record["lifted_costs"] = on_complete.metadata["cost_terms"]
            record["lifted_metrics"] = gait_metrics(complete, on_complete)
            lifted_path = Path(folder) / "cases" / f"{case.name}_lifted.npz"
            record["lifted_file"] = str(on_complete.save(lifted_path))
    record["motor_limits"] = complete.torque_limits.tolist()
    record["motor_names"] = complete.actuated_joints
    return record


def _record_path(case: Case, folder: str | Path) -> Path:
    return Path(folder) / "cases" / f"{case.name}.json"


def finished_record(case: Case, folder: str | Path) -> dict[str, Any] | None:
    """The record of ``case`` left in ``folder`` by an earlier (possibly interrupted) run, if that
    run finished the case without error; ``None`` otherwise."""
    path = _record_path(case, folder)
    try:
        record = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if record.get("case") != dataclasses.asdict(case) or "error" in record:
        return None
    files = [record.get("file", "")] + ([record["lifted_file"]] if "lifted_file" in record else [])
    if not all(Path(f).is_file() for f in files):
        return None
    return record


def _worker(args: tuple[Case, str, dict[str, Any] | None]) -> dict[str, Any]:
    case, folder, source = args
    done = finished_record(case, folder)
    if done is not None:
        print(f"  {case.name}: done in an earlier run, kept", flush=True)
        return done
    start = time.perf_counter()
    try:
        record = run_case(case, folder, source)
    except Exception as exc:  # one failed case must not lose the others
        record = {
            "case": dataclasses.asdict(case),
            "name": case.name,
            "error": f"{type(exc).__name__}: {exc}",
        }
    record["wall_time"] = time.perf_counter() - start
    write_json(_record_path(case, folder), record, default=float)
    print(
        f"  {case.name}: "
        + (
            record.get("error")
            or f"{'converged' if record['solver']['converged'] else 'not converged'} in "
            f"{record['solver']['iterations']} it, {record['wall_time']:.0f} s"
        ),
        flush=True,
    )
    return record


@dataclass(frozen=True)
class Workers:
    """Where the cases run: ``submit(function, item)`` starts ``function(item)`` on a worker
    and returns its future; ``slots`` is how many run at once (the scheduler submits no more,
    so that the case it submits next is always the one it chose)."""

    submit: Callable[[Callable[[Any], Any], Any], Future]
    slots: int


#: the environment of every worker: one BLAS thread (the cases are the parallelism)
WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1"}


@contextlib.contextmanager
def local_processes(jobs: int) -> Iterator[Workers]:
    """:class:`Workers` of ``jobs`` local processes (spawned, a fresh one per task)."""
    for key, value in WORKER_ENV.items():
        os.environ.setdefault(key, value)
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(jobs, maxtasksperchild=1) as pool:

        def submit(function: Callable[[Any], Any], item: Any) -> Future:
            future: Future = Future()
            pool.apply_async(
                function,
                (item,),
                callback=future.set_result,
                error_callback=future.set_exception,
            )
            return future

        yield Workers(submit, jobs)


@contextlib.contextmanager
def ray_tasks(address: str, jobs: int | None = None) -> Iterator[Workers]:
    """:class:`Workers` of Ray tasks (one CPU each, a fresh worker process per task), as many
    at once as the cluster has CPUs.

    ``address``: ``"local"`` starts a Ray instance on this machine with ``jobs`` CPUs (default:
    the cores), stopped afterwards; anything else (``"auto"``, ``"ray://head:10001"``) connects
    to that cluster. An already initialised Ray is used as it is.

    Raises:
        ModuleNotFoundError: Ray is not installed (the ``ray`` extra).
    """
    try:
        import ray
    except ModuleNotFoundError as exc:
        raise ModuleNotFoundError(
            "--ray needs Ray: pip install 'parawalk[ray]'", name=exc.name
        ) from None
    started = not ray.is_initialized()
    if started:
        runtime_env = {"env_vars": dict(WORKER_ENV)}
        if address == "local":
            ray.init(
                num_cpus=jobs or os.cpu_count() or 1,
                include_dashboard=False,
                runtime_env=runtime_env,
                log_to_driver=False,
            )
        else:
            ray.init(address=address, runtime_env=runtime_env, log_to_driver=False)

    remotes: dict[Callable[[Any], Any], Any] = {}

    def submit(function: Callable[[Any], Any], item: Any) -> Future:
        if function not in remotes:
            remotes[function] = ray.remote(num_cpus=1, max_calls=1)(function)
        return remotes[function].remote(item).future()

    try:
        yield Workers(submit, max(1, int(ray.cluster_resources().get("CPU", 1))))
    finally:
        if started:
            ray.shutdown()


#: relative cost of a case in the scheduler's critical path: a complete solve is several times
#: a simplified one (its lifting included), a climb several times a flat walk
def _cost(case: Case) -> float:
    return (5.0 if case.variant == "complete" else 1.0) * (3.0 if case.stair_height else 1.0)


def _priorities(all_cases: list[Case]) -> dict[str, float]:
    """Each case's critical path: its cost plus that of the longest chain of cases that start
    from it (the scheduler runs the longest first)."""
    out: dict[str, float] = {}
    for case in reversed(all_cases):
        after = [out[c.name] for c in all_cases if c.source is not None and c.source == case]
        out[case.name] = _cost(case) + max(after, default=0.0)
    return out


def solve_cases(
    all_cases: list[Case], folder: str | Path, workers: Workers
) -> list[dict[str, Any]]:
    """Solve ``all_cases`` on ``workers``; their records, in the order of ``all_cases``.

    A case is submitted once the case its start comes from (:attr:`Case.source`) is solved,
    with that case's record; among the cases ready, the one with the longest chain of cases
    waiting on it goes first (the complete climbs, each started from the one a stair lower,
    are the critical path). A source missing from ``all_cases`` is solved as well.
    """
    folder = str(folder)
    needed: dict[str, Case] = {}

    def add(case: Case) -> None:
        if case.source is not None:
            add(case.source)
        needed.setdefault(case.name, case)

    for case in all_cases:
        add(case)
    order = list(needed.values())
    priority = _priorities(order)
    pending = sorted(order, key=lambda c: -priority[c.name])
    done: dict[str, dict[str, Any]] = {}
    running: dict[Future, Case] = {}
    while pending or running:
        ready = [c for c in pending if c.source is None or c.source.name in done]
        for case in ready[: workers.slots - len(running)]:
            pending.remove(case)
            source = done.get(case.source.name) if case.source is not None else None
            running[workers.submit(_worker, (case, folder, source))] = case
        finished, _ = wait(running, return_when=FIRST_COMPLETED)
        for future in finished:
            done[running.pop(future).name] = future.result()
    return [done[c.name] for c in all_cases]


def run_comparison(
    folder: str | Path = "results/compare",
    quick: bool = False,
    jobs: int | None = None,
    redo: bool = False,
    robot: str = DEFAULT_ROBOT,
    studies: tuple[str, ...] = STUDIES,
    n_steps: int | None = None,
    ray: str | None = None,
    setups: tuple[str, ...] = SETUPS,
) -> dict[str, Any]:
    """Run the cases of ``studies`` on ``robot`` (the reference walks always) in the cost
    set-ups ``setups``, then write the figures, ``results.json``, ``findings.md`` and
    ``summary.md``; ``n_steps`` overrides the set's walk length.
    The cases run on ``jobs`` local processes (default: the cores), or on the Ray cluster at
    ``ray`` (:func:`ray_tasks`; ``"local"``: a local Ray of ``jobs`` CPUs).

    Each finished case leaves its gait file and its record (``cases/<case>.json``) in
    ``folder`` as soon as it is done, so that an interrupted comparison rerun into the same
    folder only solves the cases that are missing or failed (``redo`` solves them all).

    Raises:
        ValueError: ``robot`` has no simplified model (a fully parallel robot: there is nothing
            to set against its complete model), before anything is solved.
    """
    if "simplified" not in robot_cfg(robot).variants:
        raise ValueError(
            f"the comparison sets the simplified model against the complete one, and robot "
            f"{robot!r} has no simplified model: {robot_cfg(robot).no_simplified}; solve its "
            f"walks with `parawalk gait --robot {robot} --variant complete`"
        )
    import crocoddyl
    import pinocchio as pin

    import parawalk

    folder = Path(folder)
    (folder / "cases").mkdir(parents=True, exist_ok=True)
    all_cases = cases(quick, robot, studies, n_steps, setups)
    if redo:
        for case in all_cases:
            _record_path(case, folder).unlink(missing_ok=True)
    start = time.perf_counter()
    if ray is None:
        jobs = jobs or os.cpu_count() or 1
        workers = local_processes(jobs)
        where = f"{jobs} processes"
    else:
        workers = ray_tasks(ray, jobs)
        where = f"Ray ({ray})"
    print(f"comparison: {len(all_cases)} cases on {where} -> {folder}", flush=True)
    with workers as pool:
        records = solve_cases(all_cases, folder, pool)
    results = {
        "robot": robot,
        "quick": quick,
        "studies": ["reference", *(s for s in studies if s != "reference")],
        "setups": list(setups),
        "wall_time": time.perf_counter() - start,
        "workers": where,
        "versions": {
            "parawalk": parawalk.__version__,
            "pinocchio": pin.__version__,
            "crocoddyl": crocoddyl.__version__,
            "numpy": np.__version__,
        },
        "parameters": {
            "com_weights": QUICK_COM_WEIGHTS if quick else COM_WEIGHTS,
            "speeds": QUICK_SPEEDS if quick else SPEEDS,
            "stair_heights": QUICK_STAIR_HEIGHTS if quick else STAIR_HEIGHTS,
            "speed_study_weight": SPEED_STUDY_WEIGHT,
            "reference_weight": REFERENCE_WEIGHT,
            "setup_weights": {k: SETUP_WEIGHTS[k] for k in setups},
            "stairs": {k: STAIRS[k] for k in setups},
            "stairs_closure_weight": STAIRS_CLOSURE_WEIGHT,
            "perturbation": PERTURBATION,
            "perturbation_seed": PERTURBATION_SEED,
            "max_iter": COMPARISON_MAX_ITER,
        },
        "cases": records,
    }
    write_json(folder / "results.json", results, default=float)
    write_report(results, folder)
    print(f"wrote {folder / 'summary.md'}", flush=True)
    return results
