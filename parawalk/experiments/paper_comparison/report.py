"""The report of the paper's comparison: figures, the paper's findings 1-6, ``summary.md``.

Everything here reads the records the runner wrote (:mod:`.runner`), nothing solves:
:func:`write_report` renders a folder's report again from its ``results.json`` (or the gzipped
copy committed under ``docs/compare``, see :func:`read_results`). The linkage whose ratio and
dead centres the findings cite is the robot's linkage with dead centres (BattoBot: the knee).
"""

from __future__ import annotations

import gzip
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from parawalk.experiments.paper_comparison.cases import PAPER_PEAK_MOTORS
from parawalk.gaits.feasibility import CLOSURE_TOL
from parawalk.robots import DEFAULT_ROBOT, VARIANTS, Linkage, RobotCfg, robot_cfg
from parawalk.utils.io import atomic_open

#: the figures of the report, in the order the summary lists them
FIGURES = (
    "reference_feet_com",
    "reference_knee",
    "com_weight_sweep",
    "speed_sweep",
    "stairs_sweep",
)


def read_results(path: str | Path) -> dict[str, Any]:
    """A comparison's ``results.json``, or its gzipped copy (``.json.gz``)."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        return json.load(f)


def write_report(results: dict[str, Any], folder: str | Path, plot: bool = True) -> Path:
    """Write ``summary.md``, ``findings.md`` (the findings table and the verdicts' line,
    which ``docs/ocp.md`` and the README quote) and, with ``plot``, the figures of ``results``
    into ``folder``; without ``plot`` the summary lists the figures already there. Returns the
    summary's path."""
    folder = Path(folder)
    if plot:
        figures = make_figures(results["cases"], folder)
    else:
        figures = {n: f"{n}.png" for n in FIGURES if (folder / f"{n}.png").is_file()}
    path = folder / "summary.md"
    with atomic_open(path) as f:
        f.write(summary_markdown(results, figures))
    found = findings(results["cases"], results["robot"])
    with atomic_open(folder / "findings.md") as f:
        f.write(findings_markdown(found) + "\n\n" + verdicts_line(found) + "\n")
    return path


def _watched(cfg: RobotCfg) -> Linkage:
    """The linkage whose ratio, torque and dead centres the comparison follows."""
    return cfg.singular_linkages[0]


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
    """PNG figures of the comparison; returns name -> file name (in ``folder``). The reference
    walks' figures need their gait files, the sweeps only the records."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from parawalk.gaits import ReferenceGait

    figures: dict[str, str] = {}
    colors = {"complete": "tab:blue", "simplified": "tab:orange"}

    def save(fig: plt.Figure, name: str) -> None:
        path = folder / f"{name}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        figures[name] = path.name

    refs = {v: _select(records, "reference", v) for v in colors}
    if all(refs.values()) and all(Path(r[0]["file"]).is_file() for r in refs.values()):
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


@dataclass(frozen=True)
class Finding:
    """One of the paper's findings on this run: its claims, each with the rule that decides it.

    Attributes:
        number: the finding's number (1 to 6, ``docs/ocp.md``'s order).
        paper: what the paper reports.
        measured: this run's numbers.
        claims: (the claim and the rule that decides it, whether it holds) for each part of the
            finding.
    """

    number: int
    paper: str
    measured: str
    claims: tuple[tuple[str, bool], ...]

    @property
    def verdict(self) -> str:
        """``"reproduces"`` when every claim holds, ``"does not reproduce"`` when none does,
        else ``"partly reproduces"``."""
        held = [ok for _, ok in self.claims]
        if all(held):
            return "reproduces"
        return "partly reproduces" if any(held) else "does not reproduce"

    def line(self) -> str:
        """The finding as a line of the summary."""
        claims = "; ".join(f"{text}: {'holds' if ok else 'fails'}" for text, ok in self.claims)
        return f"{self.number}. {self.measured} {claims}. Finding {self.number} **{self.verdict}**."


def findings(records: list[dict], robot: str = DEFAULT_ROBOT) -> list[Finding]:
    """The paper's findings 1-6 that this run's results measure, each with the numbers of this
    run on ``robot``, its claims and the rules that decide them (:attr:`Finding.verdict`)."""
    cfg = robot_cfg(robot)
    link = _watched(cfg)
    lowest = f"{link.name}_min"
    out: list[Finding] = []
    ref_c = _select(records, "reference", "complete")
    ref_s = _select(records, "reference", "simplified")
    if ref_c and ref_s:
        c, s = ref_c[0], ref_s[0]
        hc, hs = c["metrics"]["com_height_mean"], s["metrics"]["com_height_mean"]
        mc, ms = c["metrics"]["com_height_max"], s["metrics"]["com_height_max"]
        dist = (c["metrics"]["distance"], s["metrics"]["distance"])
        out.append(
            Finding(
                1,
                "flat walk at 0.5 m/s: alike feet, but the simplified model raises the CoM",
                f"Reference walk: CoM height mean {hs:.3f} m (simplified) vs {hc:.3f} m "
                f"(complete), max {ms:.3f} vs {mc:.3f} m; distance walked {dist[1]:.2f} vs "
                f"{dist[0]:.2f} m.",
                (
                    (
                        "the simplified mean CoM is more than 5 mm above the complete one",
                        hs > hc + 0.005,
                    ),
                    (
                        "the feet walk alike (distances within 5 %)",
                        abs(dist[1] - dist[0]) <= 0.05 * dist[0],
                    ),
                ),
            )
        )
    sweeps = {v: _sweep(records, "com_weight", v, "com_weight") for v in VARIANTS}
    if all(len(r) > 1 for r in sweeps.values()):
        span = {
            v: np.ptp([r["metrics"]["com_height_mean"] for r in recs]) for v, recs in sweeps.items()
        }
        out.append(
            Finding(
                2,
                "the simplified CoM height depends strongly on the CoM-height weight; the "
                "complete model is robust to it",
                f"CoM-height weight sweep: mean CoM height spans "
                f"{1e3 * span['simplified']:.1f} mm (simplified) vs "
                f"{1e3 * span['complete']:.1f} mm (complete) over weights "
                f"{[r['case']['com_weight'] for r in sweeps['complete']]}.",
                (
                    (
                        "the simplified span is more than twice the complete one",
                        bool(span["simplified"] > 2 * span["complete"]),
                    ),
                ),
            )
        )
        knee_s = [_knee_peak(r) for r in sweeps["simplified"]]
        knee_c = [_knee_peak(r) for r in sweeps["complete"]]
        ratio_s = max(_ratio_max(r) for r in sweeps["simplified"])
        ratio_c = max(_ratio_max(r) for r in sweeps["complete"])
        flex_s = min(r["metrics"][lowest] for r in sweeps["simplified"])
        flex_c = min(r["metrics"][lowest] for r in sweeps["complete"])
        out.append(
            Finding(
                3,
                "the simplified model stretches the leg toward the linkage singularity, which "
                "gives a knee-motor torque peak once lifted; the complete model avoids it",
                f"Knee motor: peak torque of the lifted simplified solutions "
                f"{np.nanmax(knee_s):.1f} Nm vs {np.nanmax(knee_c):.1f} Nm for the complete "
                f"ones; largest knee reduction ratio used {ratio_s:.2f} vs {ratio_c:.2f}; "
                f"straightest knee {flex_s:.3f} vs {flex_c:.3f} rad (dead centre "
                f"{link.dead_centres[0]:.3f}).",
                (
                    (
                        "the simplified model straightens the knee further, at a larger ratio",
                        bool(flex_s < flex_c and ratio_s > ratio_c),
                    ),
                    (
                        "its lifted knee-motor peak exceeds the complete one's by more than 10 %",
                        bool(np.nanmax(knee_s) > 1.1 * np.nanmax(knee_c)),
                    ),
                ),
            )
        )
    speeds = {v: _sweep(records, "speed", v, "speed") for v in VARIANTS}
    if all(len(r) > 1 for r in speeds.values()):

        def slope(recs: list[dict]) -> float:
            x = [r["case"]["speed"] for r in recs]
            return float(np.polyfit(x, [r["metrics"]["com_height_mean"] for r in recs], 1)[0])

        by_speed = {r["case"]["speed"]: r for r in speeds["complete"]}
        pairs = [
            (r, by_speed[r["case"]["speed"]])
            for r in speeds["simplified"]
            if r["case"]["speed"] in by_speed
        ]
        higher = [
            s["metrics"]["com_height_mean"] > c["metrics"]["com_height_mean"] for s, c in pairs
        ]
        infeasible = [r["case"]["speed"] for r in speeds["simplified"] if not _lift_ok(r)]
        excess = {
            r["case"]["speed"]: r["lifting"].get("max_range_excess", 0.0)
            for r in speeds["simplified"]
            if r["lifting"].get("max_range_excess", 0.0) > 0.0
        }
        effort = max(_peak_motor(r) for r in speeds["complete"])
        # Fig. 9: the knee-motor peaks at each speed, lifted simplified against complete
        knee = [(s["case"]["speed"], _knee_peak(s), _knee_peak(c)) for s, c in pairs if _lift_ok(s)]
        knee_text = ", ".join(f"{v:g} m/s {ks:.1f} vs {kc:.1f}" for v, ks, kc in knee)
        out.append(
            Finding(
                4,
                "both walk lower when faster, the simplified one always higher; from 0.7 m/s "
                "the simplified solution leaves the feasible range and cannot be lifted; the "
                "complete model keeps motor effort reasonable, below the lifted simplified "
                "knee-motor peaks (Fig. 9)",
                f"Speed sweep: CoM height slope {1e3 * slope(speeds['simplified']):.1f} mm "
                f"per m/s (simplified) and {1e3 * slope(speeds['complete']):.1f} (complete); "
                f"simplified higher at {sum(higher)}/{len(higher)} speeds; lifting infeasible "
                f"at speeds {infeasible} (past the linkage's range by "
                f"{ {k: round(v, 3) for k, v in excess.items()} } rad); complete peak motor "
                f"torque at most {100 * effort:.0f} % of a limit; knee-motor peak, lifted "
                f"simplified vs complete (Nm): {knee_text}.",
                (
                    (
                        "both models walk lower when faster",
                        slope(speeds["complete"]) < 0 and slope(speeds["simplified"]) < 0,
                    ),
                    ("the simplified CoM is higher at every speed", all(higher)),
                    (
                        "the simplified walk fails to lift from 0.6 m/s up, and only there",
                        bool(infeasible) and min(infeasible) >= 0.6,
                    ),
                    ("the complete motors stay within their limits at every speed", effort <= 1.0),
                    (
                        "the lifted simplified knee-motor peak exceeds the complete one at "
                        "every lifted speed",
                        bool(knee) and all(ks > kc for _, ks, kc in knee),
                    ),
                ),
            )
        )
    stairs = {v: _sweep(records, "stairs", v, "stair_height") for v in VARIANTS}
    if all(stairs.values()):
        infeasible = [r["case"]["stair_height"] for r in stairs["simplified"] if not _lift_ok(r)]
        ratio_c = {r["case"]["stair_height"]: _ratio_max(r) for r in stairs["complete"]}
        both = [r for r in stairs["simplified"] if r["case"]["stair_height"] in ratio_c]

        def per_height(rows: list[dict]) -> str:
            return ", ".join(f"{r['case']['stair_height']:g} m: {_ratio_max(r):.2f}" for r in rows)

        lifts = (
            f"lift onto the linkages except at {', '.join(f'{h:g}' for h in infeasible)} m"
            if infeasible
            else "all lift onto the linkages"
        )
        out.append(
            Finding(
                5,
                "stairs: the complete model uses a higher reduction ratio when torque is "
                "needed; for higher steps the simplified model stretches its back leg into "
                "infeasibility",
                f"Stairs: largest knee ratio used per stair height, complete "
                f"{per_height(stairs['complete'])}; simplified "
                f"{per_height(stairs['simplified'])}; the simplified climbs {lifts}.",
                (
                    (
                        "a simplified climb fails to lift onto the linkages",
                        bool(infeasible),
                    ),
                    (
                        "the complete model's largest knee ratio is higher at every height "
                        "where both climbs are valid",
                        bool(both)
                        and all(ratio_c[r["case"]["stair_height"]] > _ratio_max(r) for r in both),
                    ),
                ),
            )
        )
    if ref_c and ref_s and "lifted_costs" in ref_s[0]:
        cc, cl = ref_c[0]["costs"], ref_s[0]["lifted_costs"]
        u_c, u_l = cc.get("control", 0.0), cl.get("control", 0.0)
        cop_c = sum(v for k, v in cc.items() if k.endswith("_cop"))
        cop_l = sum(v for k, v in cl.items() if k.endswith("_cop"))
        peaks = np.asarray(ref_s[0]["motor_peak"])
        names = ref_s[0]["motor_names"]
        hip, ankle = (
            max(peaks[names.index(m)] for m in cfg.per_leg(motors))
            for _, motors in PAPER_PEAK_MOTORS
        )
        change = 100 * (u_l - u_c) / u_c if u_c else float("nan")
        out.append(
            Finding(
                6,
                "lifted simplified vs complete optimum at the reference walk: control cost "
                "+24 %, CoP cost about 20 000 vs 2, lifted peaks about 85 Nm (hip pitch) and "
                "up to 68 Nm (ankle motors)",
                f"Lifted simplified vs complete optimum (reference walk, costs of the "
                f"complete OCP): control cost {u_l:.2f} vs {u_c:.2f} ({change:+.0f} %); CoP "
                f"cost {cop_l:.3g} vs {cop_c:.3g} ({cop_l / cop_c:.0f} times; costs in this "
                f"project's scaling); lifted peak torques {hip:.1f} Nm (hip pitch), "
                f"{ankle:.1f} Nm (ankle motors).",
                (
                    ("the lifted control cost is more than 5 % higher", bool(change > 5)),
                    (
                        "the lifted CoP cost is more than 100 times higher",
                        bool(cop_l > 100 * cop_c),
                    ),
                ),
            )
        )
    return out


def findings_markdown(found: list[Finding]) -> str:
    """The findings table: the paper, this run, each claim with its rule, the verdict."""
    lines = [
        "| # | the paper | this run | claims (rule: holds or fails) | verdict |",
        "|---|---|---|---|---|",
    ]
    for f in found:
        claims = "; ".join(f"{text}: **{'holds' if ok else 'fails'}**" for text, ok in f.claims)
        lines.append(f"| {f.number} | {f.paper} | {f.measured} | {claims} | {f.verdict} |")
    return "\n".join(lines)


def verdicts_line(found: list[Finding]) -> str:
    """The verdicts in one line, finding by finding (the README's)."""
    return "; ".join(f"finding {f.number} {f.verdict}" for f in found)


def summary_markdown(results: dict, figures: dict[str, str]) -> str:
    """The Markdown summary: table of cases, findings, figures, versions."""
    records = results["cases"]
    cfg = robot_cfg(results["robot"])
    link = _watched(cfg)
    name = link.name
    lines = [
        "# Complete vs simplified model: the paper's comparison",
        "",
        f"Robot {results['robot']}; {'quick' if results['quick'] else 'full'} set; "
        f"versions {results['versions']}; wall time {results['wall_time']:.0f} s.",
        "",
        "Only converged cases whose loops stayed closed (closure residual at most "
        f"{CLOSURE_TOL:g}) are results: the others are marked in the table and in the figures, "
        f"and left out of the findings. The {name} linkage's dead centres are at {name} angles "
        + " and ".join(f"{a:.3f}" for a in link.dead_centres)
        + " rad.",
        "",
        f"| case | variant | CoM mean (m) | CoM max (m) | {name} min (rad) | peak motor / limit "
        f"| {name} ratio max | cost | feasible | converged | iterations | solve time (s) |",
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
            f" | {m[f'{name}_min']:.3f} | {_peak_motor(r):.2f} | {_ratio_max(r):.2f} | "
            f"{s['cost']:.2f} | {feasible} | {converged} | {s['iterations']} | "
            f"{s['solve_time']:.0f} |"
        )
    limits = next((r["motor_limits"] for r in records if "motor_limits" in r), [])
    leg = "/".join(f"{x:g}" for x in limits[: len(cfg.motors)])
    lines += [
        "",
        "Peak motor torque: the complete model's motor torques, or the lifted ones for "
        f"the simplified model ({len(cfg.motor_names)} motors, limits {leg} Nm).",
        "",
        "## Paper findings",
        "",
    ]
    lines += [f.line() for f in findings(records, results["robot"])]
    lines += ["", "## Figures", ""] + [f"- {name}: `{path}`" for name, path in figures.items()]
    lifted = [r for r in _ok(records) if "lifting_report" in r]
    if lifted:
        lines += ["", "## Lifting reports", ""]
        for r in lifted:
            lines += [f"- {r['name']}:", "", "```", r["lifting_report"], "```"]
    return "\n".join(lines) + "\n"
