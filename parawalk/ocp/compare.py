"""The paper's comparison of the complete and the simplified model (Sec. V).

Studies (each on both variants; every simplified solution is lifted onto the complete model):

* ``reference``: flat walk at 0.5 m/s, CoM-height weight 1000;
* ``com_weight``: the CoM-height weight in {0, 10, 100, 250, 500, 1000, 2500, 5000, 10000};
* ``speed``: commanded speed 0.1 to 0.7 m/s with the CoM-height weight 500;
* ``stairs``: stairs of increasing height (single support 0.5 s, double support 0.1 s).

:func:`run_comparison` solves the cases in parallel processes (the reference first: the
complete-model sweeps on the same contact pattern are warm-started from its solution; the stairs
of each model are solved in order of height, each from the solution below it), writes
each trajectory as a reference-gait file under ``cases/``, PNG figures, ``results.json`` and
``summary.md`` (a table and, for each of the paper's findings 1-6, whether it reproduces, with
the numbers). ``quick=True`` runs a reduced set on a 4-step walk.
"""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from parawalk.robots.battobot.description import KNEE_DEAD_CENTRES
from parawalk.utils.io import atomic_open, write_json

COM_WEIGHTS = (0.0, 10.0, 100.0, 250.0, 500.0, 1000.0, 2500.0, 5000.0, 10000.0)
SPEEDS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7)
STAIR_HEIGHTS = (0.02, 0.05, 0.08, 0.11)
QUICK_COM_WEIGHTS = (0.0, 10000.0)
QUICK_SPEEDS = (0.3, 0.7)
QUICK_STAIR_HEIGHTS = (0.05,)
SPEED_STUDY_WEIGHT = 500.0
REFERENCE_WEIGHT = 1000.0
#: largest loop-closure residual (log6 norm) of a complete-model solution that counts as closed;
#: the reference walk reaches 1.2e-3
CLOSURE_TOL = 1e-2


@dataclass(frozen=True)
class Case:
    """One OCP of the comparison."""

    study: str
    variant: str
    speed: float = 0.5
    com_weight: float = REFERENCE_WEIGHT
    stair_height: float = 0.0
    n_steps: int = 8
    max_iter: int = 200

    @property
    def name(self) -> str:
        return (
            f"{self.study}_{self.variant}_v{self.speed:.2f}_w{self.com_weight:g}"
            f"_h{self.stair_height:.3f}"
        )

    def gait(self):
        from parawalk.ocp.problem import Gait

        if self.stair_height > 0.0:
            return Gait.stairs(self.stair_height, n_steps=self.n_steps, speed=self.speed)
        return Gait(speed=self.speed, n_steps=self.n_steps)

    @property
    def chain(self) -> tuple[str, str] | None:
        """Stairs cases of one variant form a chain, solved in order of height, each case
        warm-started from the one below (continuation: from the quasi-static guess the backward
        pass fails at 0.08 m and above); ``None`` for the other cases."""
        return (self.study, self.variant) if self.stair_height > 0.0 else None


def cases(quick: bool = False) -> list[Case]:
    """All cases of the comparison, the two reference walks first."""
    n_steps = 4 if quick else 8
    max_iter = 200  # the reference cap; at 40 most 4-step walks of the BattoBot stopped unconverged
    weights = QUICK_COM_WEIGHTS if quick else COM_WEIGHTS
    speeds = QUICK_SPEEDS if quick else SPEEDS
    stairs = QUICK_STAIR_HEIGHTS if quick else STAIR_HEIGHTS
    out = []
    for variant in ("complete", "simplified"):
        out.append(Case("reference", variant, n_steps=n_steps, max_iter=max_iter))
    for variant in ("complete", "simplified"):
        out += [
            Case("com_weight", variant, com_weight=w, n_steps=n_steps, max_iter=max_iter)
            for w in weights
            if w != REFERENCE_WEIGHT
        ]
        out += [
            Case(
                "speed",
                variant,
                speed=s,
                com_weight=SPEED_STUDY_WEIGHT,
                n_steps=n_steps,
                max_iter=max_iter,
            )
            for s in speeds
        ]
        out += [
            Case("stairs", variant, stair_height=h, n_steps=min(n_steps, 6), max_iter=max_iter)
            for h in stairs
        ]
    return out


def run_case(case: Case, folder: str, warm: str | None = None) -> dict:
    """Solve one case (and lift it when simplified); write its gait file; return its record.

    ``warm`` is a gait file whose solution starts the solver when it has the case's number of
    nodes (a solution of the same contact pattern)."""
    from parawalk.ocp.lifting import knee_ratio, lift
    from parawalk.ocp.problem import CostWeights, WalkingProblem
    from parawalk.ocp.solve import gait_metrics, solve_gait
    from parawalk.robots import load

    robot = load("battobot", case.variant)
    weights = CostWeights(com_height=case.com_weight)
    init = None
    if warm is not None:
        from parawalk.gaits import ReferenceGait

        ref = ReferenceGait.load(warm)
        if ref.tau.shape[0] == case.gait().n_nodes:
            init = (list(np.hstack([ref.q, ref.v])), list(ref.tau))
    gait_file, result, _ = solve_gait(
        robot,
        case.gait(),
        weights,
        max_iter=case.max_iter,
        command=f"parawalk compare ({case.name})",
        init=init,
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
    complete = robot if case.variant == "complete" else load("battobot", "complete")
    if case.variant == "complete":
        record["knee_ratio"] = [knee_ratio(robot, q).tolist() for q in gait_file.q]
        record["knee_torque"] = gait_file.tau[:, [3, 9]].tolist()
        record["motor_peak"] = np.abs(gait_file.tau).max(axis=0).tolist()
    else:
        lifted = lift(complete, gait_file)
        record["lifting"] = lifted.status()
        record["lifting_report"] = lifted.report()
        record["knee_ratio"] = np.nan_to_num(lifted.knee_ratio, nan=-1.0).tolist()
        record["knee_torque"] = lifted.us[:, [3, 9]].tolist()
        record["motor_peak"] = (
            np.abs(lifted.us).max(axis=0).tolist() if lifted.us.size else [float("nan")] * 12
        )
        if lifted.lifted_nodes == gait_file.tau.shape[0]:
            wp = WalkingProblem(complete, case.gait(), weights)
            traj = wp.trajectory(lifted.xs, lifted.us)
            record["lifted_costs"] = traj.pop("costs")
            record["lifted_metrics"] = gait_metrics(complete, traj)
    record["motor_limits"] = complete.torque_limits.tolist()
    record["motor_names"] = complete.actuated_joints
    return record


def _record_path(case: Case, folder: str | Path) -> Path:
    return Path(folder) / "cases" / f"{case.name}.json"


def finished_record(case: Case, folder: str | Path) -> dict | None:
    """The record of ``case`` left in ``folder`` by an earlier (possibly interrupted) run, if that
    run finished the case without error; ``None`` otherwise."""
    path = _record_path(case, folder)
    try:
        record = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if record.get("case") != dataclasses.asdict(case) or "error" in record:
        return None
    if not Path(record.get("file", "")).is_file():
        return None
    return record


def _worker(args: tuple[Case, str, str | None]) -> dict:
    case, folder, warm = args
    done = finished_record(case, folder)
    if done is not None:
        print(f"  {case.name}: done in an earlier run, kept", flush=True)
        return done
    start = time.perf_counter()
    try:
        record = run_case(case, folder, warm)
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


def _chain_worker(args: tuple[list[Case], str]) -> list[dict]:
    """Solve a chain of cases in order, each warm-started from the previous one's solution."""
    chain, folder = args
    records, warm = [], None
    for case in chain:
        record = _worker((case, folder, warm))
        records.append(record)
        warm = record.get("file")
    return records


def run_comparison(
    folder: str | Path = "results/compare",
    quick: bool = False,
    jobs: int | None = None,
    redo: bool = False,
) -> dict:
    """Run every case, then write the figures, ``results.json`` and ``summary.md``.

    Each finished case leaves its gait file and its record (``cases/<case>.json``) in
    ``folder`` as soon as it is done, so that an interrupted comparison rerun into the same
    folder only solves the cases that are missing or failed (``redo`` solves them all)."""
    import crocoddyl
    import pinocchio as pin

    import parawalk

    folder = Path(folder)
    (folder / "cases").mkdir(parents=True, exist_ok=True)
    jobs = jobs or os.cpu_count() or 1
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    all_cases = cases(quick)
    if redo:
        for case in all_cases:
            _record_path(case, folder).unlink(missing_ok=True)
    start = time.perf_counter()
    ctx = multiprocessing.get_context("spawn")
    print(f"comparison: {len(all_cases)} cases on {jobs} processes -> {folder}", flush=True)
    with ctx.Pool(jobs, maxtasksperchild=1) as pool:
        refs = pool.map(_worker, [(c, str(folder), None) for c in all_cases[:2]])
        warm = refs[0].get("file")
        flat = [c for c in all_cases[2:] if c.chain is None]
        rest = pool.map(
            _worker,
            [(c, str(folder), warm if c.variant == "complete" else None) for c in flat],
            chunksize=1,
        )
        chains: dict[tuple[str, str], list[Case]] = {}
        for c in sorted(all_cases[2:], key=lambda c: c.stair_height):
            if c.chain is not None:
                chains.setdefault(c.chain, []).append(c)
        chained = pool.map(_chain_worker, [(ch, str(folder)) for ch in chains.values()])
    records = refs + rest + [r for ch in chained for r in ch]
    results = {
        "robot": "battobot",
        "quick": quick,
        "wall_time": time.perf_counter() - start,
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
        },
        "cases": records,
    }
    write_json(folder / "results.json", results, default=float)
    figures = make_figures(records, folder)
    with atomic_open(folder / "summary.md") as f:
        f.write(summary_markdown(results, figures))
    print(f"wrote {folder / 'summary.md'}", flush=True)
    return results


# ----- analysis ----------------------------------------------------------------------------------
def _ok(records: list[dict]) -> list[dict]:
    return [r for r in records if "error" not in r]


def _loops_open(record: dict) -> bool:
    """A complete-model solution whose loop closures drifted open past ``CLOSURE_TOL``."""
    return record["metrics"].get("closure_residual_max", 0.0) > CLOSURE_TOL


def _results(records: list[dict]) -> list[dict]:
    """The cases that are results: the OCP converged and, on the complete model, its loops stayed
    closed (Baumgarte gains hold them softly; a solution that opens them is not the robot's)."""
    return [r for r in _ok(records) if r["solver"]["converged"] and not _loops_open(r)]


def _select(records: list[dict], study: str, variant: str) -> list[dict]:
    return [
        r
        for r in _results(records)
        if r["case"]["study"] == study and r["case"]["variant"] == variant
    ]


def _sweep(records: list[dict], study: str, variant: str, key: str) -> list[dict]:
    """Records of a sweep including the reference case at its place, sorted by ``key``."""
    out = _select(records, study, variant)
    ref = _select(records, "reference", variant)
    if study == "com_weight":
        out += ref
    return sorted(out, key=lambda r: r["case"][key])


def _peak_motor(record: dict) -> float:
    """Largest motor torque over its limit."""
    peaks = np.asarray(record["motor_peak"], dtype=float)
    return float(np.nanmax(peaks / np.asarray(record["motor_limits"])))


def _knee_peak(record: dict) -> float:
    torque = np.asarray(record["knee_torque"], dtype=float)
    return float(np.abs(torque).max()) if torque.size else float("nan")


def _ratio_max(record: dict) -> float:
    ratio = np.asarray(record["knee_ratio"], dtype=float)
    return float(ratio.max()) if ratio.size else float("nan")


def _lift_ok(record: dict) -> bool:
    return bool(record.get("lifting", {}).get("feasible", False))


def make_figures(records: list[dict], folder: Path) -> dict[str, str]:
    """PNG figures of the comparison; returns name -> path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from parawalk.gaits import ReferenceGait

    figures: dict[str, str] = {}
    colors = {"complete": "tab:blue", "simplified": "tab:orange"}

    def save(fig, name: str) -> None:
        path = folder / f"{name}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        figures[name] = str(path)

    refs = {v: _select(records, "reference", v) for v in colors}
    if all(refs.values()):
        gaits = {v: ReferenceGait.load(refs[v][0]["file"]) for v in colors}
        fig, axes = plt.subplots(2, 1, figsize=(8, 6))
        for v, g in gaits.items():
            for i, ls in ((0, "-"), (1, "--")):
                axes[0].plot(
                    g.feet[:, i, 0],
                    g.feet[:, i, 2],
                    ls,
                    color=colors[v],
                    label=f"{v} {'left' if i == 0 else 'right'} foot",
                )
            axes[1].plot(g.t, g.com[:, 2], color=colors[v], label=f"{v} CoM height")
        axes[0].set(xlabel="x (m)", ylabel="foot z (m)", title="Feet trajectories (Fig. 4)")
        axes[1].set(xlabel="t (s)", ylabel="CoM z (m)", title="CoM height (Fig. 5)")
        for ax in axes:
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
        save(fig, "reference_feet_com")

        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for v in colors:
            rec = refs[v][0]
            tau = np.asarray(rec["knee_torque"])
            ratio = np.asarray(rec["knee_ratio"])
            label = "complete" if v == "complete" else "simplified, lifted"
            if tau.size:
                axes[0].plot(gaits[v].t[: tau.shape[0]], tau[:, 0], color=colors[v], label=label)
            axes[1].plot(gaits[v].t[: ratio.shape[0]], ratio[:, 0], color=colors[v], label=label)
        axes[0].set(ylabel="left knee motor (Nm)", title="Knee-motor torque, reference walk")
        axes[1].set(xlabel="t (s)", ylabel="knee reduction ratio", title="Reduction ratio used")
        for ax in axes:
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
        save(fig, "reference_knee")

    for study, key, xlabel, log in (
        ("com_weight", "com_weight", "CoM-height weight", True),
        ("speed", "speed", "commanded speed (m/s)", False),
        ("stairs", "stair_height", "stair height (m)", False),
    ):
        data = {v: _sweep(records, study, v, key) for v in colors}
        results = {id(r) for r in _results(records)}
        left_out = {
            v: [
                r
                for r in _ok(records)
                if r["case"]["study"] == study
                and r["case"]["variant"] == v
                and id(r) not in results
            ]
            for v in colors
        }
        if not any(data.values()) and not any(left_out.values()):
            continue
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for v, recs in data.items():
            if not recs:
                continue
            x = np.array([r["case"][key] for r in recs], dtype=float)
            xp = np.where(x > 0, x, 1.0) if log else x
            mean = [r["metrics"]["com_height_mean"] for r in recs]
            top = [r["metrics"]["com_height_max"] for r in recs]
            axes[0].plot(xp, mean, "o-", color=colors[v], label=f"{v} mean")
            axes[0].plot(xp, top, "^:", color=colors[v], label=f"{v} max")
            knee = [_knee_peak(r) for r in recs]
            label = v if v == "complete" else "simplified, lifted"
            axes[1].plot(xp, knee, "o-", color=colors[v], label=label)
            bad = [xp[i] for i, r in enumerate(recs) if v == "simplified" and not _lift_ok(r)]
            if bad:
                axes[1].plot(
                    bad, [0.0] * len(bad), "x", color="red", ms=10, label="lifting infeasible"
                )
        for v, recs in left_out.items():
            if recs:  # marked where they would be, never drawn as results
                x = np.array([r["case"][key] for r in recs], dtype=float)
                xp = np.where(x > 0, x, 1.0) if log else x
                for ax in axes:
                    ax.plot(
                        xp,
                        [ax.get_ylim()[0]] * len(xp),
                        "s",
                        mfc="none",
                        color=colors[v],
                        ms=9,
                        label=f"{v}: not converged or loops open",
                    )
        for ax in axes:
            if log:
                ax.set_xscale("log")
            ax.set_xlabel(xlabel + (" (0 drawn at 1)" if log else ""))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        axes[0].set(ylabel="CoM height (m)", title=f"CoM height per {xlabel}")
        axes[1].set(ylabel="peak knee-motor torque (Nm)", title="Knee-motor effort")
        save(fig, f"{study}_sweep")
    return figures


def findings(records: list[dict]) -> list[str]:
    """The paper's findings 1-6, each with the numbers of this run and a verdict."""
    out: list[str] = []
    ref_c = _select(records, "reference", "complete")
    ref_s = _select(records, "reference", "simplified")
    if ref_c and ref_s:
        c, s = ref_c[0], ref_s[0]
        hc, hs = c["metrics"]["com_height_mean"], s["metrics"]["com_height_mean"]
        mc, ms = c["metrics"]["com_height_max"], s["metrics"]["com_height_max"]
        dist = (c["metrics"]["distance"], s["metrics"]["distance"])
        verdict = "reproduces" if hs > hc + 0.005 else "does not reproduce"
        out.append(
            f"1. Reference walk: CoM height mean {hs:.3f} m (simplified) vs {hc:.3f} m "
            f"(complete), max {ms:.3f} vs {mc:.3f} m; distance walked {dist[1]:.2f} vs "
            f"{dist[0]:.2f} m. Finding 1 (simplified raises the CoM) **{verdict}**."
        )
    sweeps = {v: _sweep(records, "com_weight", v, "com_weight") for v in ("complete", "simplified")}
    if all(len(r) > 1 for r in sweeps.values()):
        span = {
            v: np.ptp([r["metrics"]["com_height_mean"] for r in recs]) for v, recs in sweeps.items()
        }
        verdict = (
            "reproduces" if span["simplified"] > 2 * span["complete"] else "does not reproduce"
        )
        out.append(
            f"2. CoM-height weight sweep: mean CoM height spans "
            f"{1e3 * span['simplified']:.1f} mm (simplified) vs "
            f"{1e3 * span['complete']:.1f} mm (complete) over weights "
            f"{[r['case']['com_weight'] for r in sweeps['complete']]}. Finding 2 "
            f"(simplified sensitive, complete robust) **{verdict}**."
        )
        knee_s = [_knee_peak(r) for r in sweeps["simplified"]]
        knee_c = [_knee_peak(r) for r in sweeps["complete"]]
        ratio_s = max(_ratio_max(r) for r in sweeps["simplified"])
        ratio_c = max(_ratio_max(r) for r in sweeps["complete"])
        flex_s = min(r["metrics"]["knee_min"] for r in sweeps["simplified"])
        flex_c = min(r["metrics"]["knee_min"] for r in sweeps["complete"])
        verdict = (
            "reproduces"
            if np.nanmax(knee_s) > 1.1 * np.nanmax(knee_c) and ratio_s > ratio_c
            else "does not reproduce"
        )
        out.append(
            f"3. Knee motor: peak torque of the lifted simplified solutions "
            f"{np.nanmax(knee_s):.1f} Nm vs {np.nanmax(knee_c):.1f} Nm for the complete "
            f"ones; largest knee reduction ratio used {ratio_s:.2f} vs {ratio_c:.2f}; "
            f"straightest knee {flex_s:.3f} vs {flex_c:.3f} rad (dead centre "
            f"{KNEE_DEAD_CENTRES[0]:.3f}). Finding 3 (the simplified model drives the knee "
            f"toward its singularity and a torque peak) **{verdict}**."
        )
    speeds = {v: _sweep(records, "speed", v, "speed") for v in ("complete", "simplified")}
    if all(len(r) > 1 for r in speeds.values()):

        def slope(recs):
            x = [r["case"]["speed"] for r in recs]
            return float(np.polyfit(x, [r["metrics"]["com_height_mean"] for r in recs], 1)[0])

        by_speed = {r["case"]["speed"]: r for r in speeds["complete"]}
        higher = [
            r["metrics"]["com_height_mean"]
            > by_speed[r["case"]["speed"]]["metrics"]["com_height_mean"]
            for r in speeds["simplified"]
            if r["case"]["speed"] in by_speed
        ]
        infeasible = [r["case"]["speed"] for r in speeds["simplified"] if not _lift_ok(r)]
        excess = {
            r["case"]["speed"]: r["lifting"].get("max_range_excess", 0.0)
            for r in speeds["simplified"]
            if r["lifting"].get("max_range_excess", 0.0) > 0.0
        }
        effort = max(_peak_motor(r) for r in speeds["complete"])
        ok = slope(speeds["complete"]) < 0 and slope(speeds["simplified"]) < 0 and all(higher)
        verdict = (
            "reproduces"
            if ok and infeasible and min(infeasible) >= 0.6
            else ("partly reproduces" if ok or infeasible else "does not reproduce")
        )
        out.append(
            f"4. Speed sweep: CoM height slope {1e3 * slope(speeds['simplified']):.1f} mm "
            f"per m/s (simplified) and {1e3 * slope(speeds['complete']):.1f} (complete); "
            f"simplified higher at {sum(higher)}/{len(higher)} speeds; lifting infeasible "
            f"at speeds {infeasible} (past the linkage's range by "
            f"{ {k: round(v, 3) for k, v in excess.items()} } rad); complete peak motor "
            f"torque at most {100 * effort:.0f} % of a limit. Finding 4 **{verdict}**."
        )
    stairs = {v: _sweep(records, "stairs", v, "stair_height") for v in ("complete", "simplified")}
    if all(stairs.values()):
        infeasible = [r["case"]["stair_height"] for r in stairs["simplified"] if not _lift_ok(r)]
        ratio_c = [_ratio_max(r) for r in stairs["complete"]]
        ratio_s = [_ratio_max(r) for r in stairs["simplified"]]
        verdict = (
            "reproduces"
            if infeasible and max(ratio_c) >= max(ratio_s)
            else "partly reproduces"
            if infeasible or max(ratio_c) >= max(ratio_s)
            else "does not reproduce"
        )
        out.append(
            f"5. Stairs {[r['case']['stair_height'] for r in stairs['complete']]} m: "
            f"largest knee ratio used {np.round(ratio_c, 2).tolist()} (complete) vs "
            f"{np.round(ratio_s, 2).tolist()} (simplified); lifting infeasible at "
            f"{infeasible}. Finding 5 **{verdict}**."
        )
    if ref_c and ref_s and "lifted_costs" in ref_s[0]:
        cc, cl = ref_c[0]["costs"], ref_s[0]["lifted_costs"]
        u_c, u_l = cc.get("control", 0.0), cl.get("control", 0.0)
        cop_c = sum(v for k, v in cc.items() if k.endswith("_cop"))
        cop_l = sum(v for k, v in cl.items() if k.endswith("_cop"))
        peaks = np.asarray(ref_s[0]["motor_peak"])
        names = ref_s[0]["motor_names"]
        hip = max(peaks[i] for i, n in enumerate(names) if "hip_pitch" in n)
        ankle = max(peaks[i] for i, n in enumerate(names) if "ankle_motor" in n)
        change = 100 * (u_l - u_c) / u_c if u_c else float("nan")
        verdict = "reproduces" if change > 5 else "does not reproduce"
        out.append(
            f"6. Lifted simplified vs complete optimum (reference walk, costs of the "
            f"complete OCP): control cost {u_l:.2f} vs {u_c:.2f} ({change:+.0f} %; paper "
            f"+24 %); CoP cost {cop_l:.3g} vs {cop_c:.3g} (paper ~20 000 vs ~2, in the "
            f"authors' cost scaling); lifted peak torques {hip:.1f} Nm (hip pitch), "
            f"{ankle:.1f} Nm (ankle motors) (paper ~85 and up to 68). Finding 6 "
            f"**{verdict}**."
        )
    elif ref_s:
        out.append(
            "6. The reference simplified walk could not be lifted completely: "
            + ref_s[0].get("lifting_report", "no lifting")
        )
    return out


def summary_markdown(results: dict, figures: dict[str, str]) -> str:
    """The Markdown summary: table of cases, findings, figures, versions."""
    records = results["cases"]
    lines = [
        "# Complete vs simplified model: the paper's comparison",
        "",
        f"Robot {results['robot']}; {'quick' if results['quick'] else 'full'} set; "
        f"versions {results['versions']}; wall time {results['wall_time']:.0f} s.",
        "",
        "Only converged cases whose loops stayed closed (closure residual at most "
        f"{CLOSURE_TOL:g}) are results: the others are marked in the table and in the figures, "
        "and left out of the findings. The knee four-bar's dead centres are at flexion "
        f"{KNEE_DEAD_CENTRES[0]:.3f} and {KNEE_DEAD_CENTRES[1]:.3f} rad.",
        "",
        "| case | variant | CoM mean (m) | CoM max (m) | knee min (rad) | peak motor / limit "
        "| knee ratio max | cost | feasible | converged | iterations | solve time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in records:
        c = r["case"]
        label = f"{c['study']} v={c['speed']:.2f} w={c['com_weight']:g}" + (
            f" h={c['stair_height']:.3f}" if c["stair_height"] else ""
        )
        if "error" in r:
            lines.append(f"| {label} | {c['variant']} | error: {r['error']} ||||||||||")
            continue
        m, s = r["metrics"], r["solver"]
        if c["variant"] == "simplified":
            feasible = "lifted" if _lift_ok(r) else "lifting: NO"
        elif _loops_open(r):
            feasible = f"**loops open** ({m['closure_residual_max']:.2f})"
        else:
            feasible = "yes" if m["torque_ratio"] <= 1.0 else "torque > limit"
        converged = "yes" if s["converged"] else f"**no** (stop {s['stop']:.1e})"
        lines.append(
            f"| {label} | {c['variant']} | {m['com_height_mean']:.3f} | {m['com_height_max']:.3f}"
            f" | {m['knee_min']:.3f} | {_peak_motor(r):.2f} | {_ratio_max(r):.2f} | "
            f"{s['cost']:.2f} | {feasible} | {converged} | {s['iterations']} | "
            f"{s['solve_time']:.0f} |"
        )
    lines += [
        "",
        "Peak motor torque: the complete model's motor torques, or the lifted ones for "
        "the simplified model (12 motors, limits 48/48/88/88/36/36 Nm).",
        "",
        "## Paper findings",
        "",
    ]
    lines += findings(records)
    lines += ["", "## Figures", ""] + [f"- {name}: `{path}`" for name, path in figures.items()]
    lifted = [r for r in _ok(records) if "lifting_report" in r]
    if lifted:
        lines += ["", "## Lifting reports", ""]
        for r in lifted:
            lines += [f"- {r['name']}:", "", "```", r["lifting_report"], "```"]
    return "\n".join(lines) + "\n"
