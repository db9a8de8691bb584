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

from parawalk.experiments.paper_comparison.cases import (
    PAPER_PEAK_MOTORS,
    REFERENCE_SPEED,
    SETUPS,
    STARTS,
)
from parawalk.gaits.feasibility import CLOSURE_TOL
from parawalk.robots import DEFAULT_ROBOT, VARIANTS, Linkage, RobotCfg, robot_cfg
from parawalk.utils.io import atomic_open

#: the figures of the report, in the order the summary lists them (one of each per cost set-up,
#: ``<setup>_<name>.png``)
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
        figures = {
            f"{setup}_{n}": f"{setup}_{n}.png"
            for setup in setups(results["cases"])
            for n in FIGURES
            if (folder / f"{setup}_{n}.png").is_file()
        }
    path = folder / "summary.md"
    with atomic_open(path) as f:
        f.write(summary_markdown(results, figures))
    found = setup_findings(results["cases"], results["robot"])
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
    """Records of a sweep, sorted by ``key``; the CoM-weight sweep includes the designs it
    shares with the other studies (the reference walk; the speed study's walk at the
    reference speed, solved once)."""
    out = _select(records, study, variant)
    if study == "com_weight":
        weights = {r["case"]["com_weight"] for r in out}
        for r in _select(records, "reference", variant) + _select(records, "speed", variant):
            if (
                abs(r["case"]["speed"] - REFERENCE_SPEED) < 1e-9
                and r["case"]["com_weight"] not in weights
            ):
                out.append(r)
                weights.add(r["case"]["com_weight"])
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


def _ratio_at_peak(record: dict) -> float:
    """The knee ratio at the node and leg of the knee-motor torque peak: the ratio the linkage
    works at when the most torque is needed."""
    torque = np.abs(np.asarray(record["knee_torque"], dtype=float))
    ratio = np.asarray(record["knee_ratio"], dtype=float)
    if not torque.size or not ratio.size:
        return float("nan")
    node, leg = np.unravel_index(int(np.argmax(torque)), torque.shape)
    return float(ratio[min(node, len(ratio) - 1), leg])


def _lift_ok(record: dict) -> bool:
    return bool(record.get("lifting", {}).get("feasible", False))


#: the marker of each start in the sweeps' figures
START_MARKERS = {"quasi_static": "o", "own_reference": "s", "perturbed": "D", "mapped": "^"}


def make_figures(records: list[dict], folder: Path) -> dict[str, str]:
    """PNG figures of the comparison, for each cost set-up; returns name -> file name (in
    ``folder``). The sweeps draw every start's optimum and, per model, the band between the
    lowest and the highest (the spread of the optima); the reference walks' figures need the
    quasi-static starts' gait files."""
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

    for setup in setups(records):
        mine = [r for r in records if _case(r)["setup"] == setup and _case(r)["baumgarte"]]
        quasi = start_sets(records, setup)["quasi_static"]
        title = f" ({setup} set-up)"
        refs = {v: _select(quasi, "reference", v) for v in colors}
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
            axes[0].set(
                xlabel="x (m)", ylabel="foot z (m)", title="Feet trajectories (Fig. 4)" + title
            )
            axes[1].set(
                xlabel="t (s)", ylabel="CoM z (m)", title="CoM height (Fig. 5), quasi-static starts"
            )
            for ax in axes:
                ax.legend(fontsize=7)
                ax.grid(alpha=0.3)
            save(fig, f"{setup}_reference_feet_com")

            fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
            for v in colors:
                rec = refs[v][0]
                tau = np.asarray(rec["knee_torque"])
                ratio = np.asarray(rec["knee_ratio"])
                label = "complete" if v == "complete" else "simplified, lifted"
                if tau.size:
                    axes[0].plot(
                        gaits[v].t[: tau.shape[0]], tau[:, 0], color=colors[v], label=label
                    )
                axes[1].plot(
                    gaits[v].t[: ratio.shape[0]], ratio[:, 0], color=colors[v], label=label
                )
            axes[0].set(
                ylabel="left knee motor (Nm)", title="Knee-motor torque, reference walk" + title
            )
            axes[1].set(xlabel="t (s)", ylabel="knee reduction ratio", title="Reduction ratio used")
            for ax in axes:
                ax.legend(fontsize=7)
                ax.grid(alpha=0.3)
            save(fig, f"{setup}_reference_knee")

        valid = {id(r) for r in _results(mine)}
        for study, key, xlabel, log in (
            ("com_weight", "com_weight", "CoM-height weight", True),
            ("speed", "speed", "commanded speed (m/s)", False),
            ("stairs", "stair_height", "stair height (m)", False),
        ):
            by_start = {
                start: {v: _sweep(recs, study, v, key) for v in colors}
                for start, recs in (
                    (s, [r for r in mine if _case(r)["start"] == s]) for s in STARTS
                )
            }
            left_out = {
                v: [
                    r
                    for r in _ok(mine)
                    if r["case"]["study"] == study
                    and r["case"]["variant"] == v
                    and id(r) not in valid
                ]
                for v in colors
            }
            drawn = [r for runs in by_start.values() for recs in runs.values() for r in recs]
            if not drawn and not any(left_out.values()):
                continue
            fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))

            def x_of(recs: list[dict], key: str = key, log: bool = log) -> np.ndarray:
                x = np.array([r["case"][key] for r in recs], dtype=float)
                return np.where(x > 0, x, 1.0) if log else x

            for v in colors:
                label = v if v == "complete" else "simplified, lifted"
                points: dict[float, list[tuple[float, float]]] = {}
                for start, runs in by_start.items():
                    recs = runs[v]
                    if not recs:
                        continue
                    xp = x_of(recs)
                    mean = [r["metrics"]["com_height_mean"] for r in recs]
                    knee = [_knee_peak(r) for r in recs]
                    marker = START_MARKERS[start]
                    axes[0].plot(
                        xp,
                        mean,
                        marker,
                        color=colors[v],
                        mfc="none",
                        label=f"{v}, {SET_LABELS.get(start, start)}",
                    )
                    axes[1].plot(
                        xp,
                        knee,
                        marker,
                        color=colors[v],
                        mfc="none",
                        label=f"{label}, {SET_LABELS.get(start, start)}",
                    )
                    for x, m, k in zip(xp, mean, knee, strict=True):
                        points.setdefault(float(x), []).append((m, k))
                    bad = [
                        xp[i] for i, r in enumerate(recs) if v == "simplified" and not _lift_ok(r)
                    ]
                    if bad:
                        axes[1].plot(bad, [0.0] * len(bad), "x", color="red", ms=10)
                xs = sorted(points)
                if xs:
                    for i, ax in enumerate(axes):
                        low = [min(p[i] for p in points[x]) for x in xs]
                        high = [max(p[i] for p in points[x]) for x in xs]
                        ax.fill_between(xs, low, high, color=colors[v], alpha=0.25, lw=0)
                        ax.plot(
                            xs,
                            [(lo + hi) / 2 for lo, hi in zip(low, high, strict=True)],
                            "-",
                            color=colors[v],
                            lw=0.8,
                        )
            for v, recs in left_out.items():
                if recs:  # marked where they would be, never drawn as results
                    xp = x_of(recs)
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
                ax.legend(fontsize=6)
            axes[0].set(ylabel="mean CoM height (m)", title=f"CoM height per {xlabel}" + title)
            axes[1].set(
                ylabel="peak knee-motor torque (Nm)",
                title="Knee-motor effort (band: spread of the optima)",
            )
            save(fig, f"{setup}_{study}_sweep")
    return figures


@dataclass(frozen=True)
class Claim:
    """One claim of a finding and the rule that decides it: ``left > right`` for a comparison
    (the quantities named by the labels; across starts, every ``left`` must exceed every
    ``right``: the models differ by more than the spread of their optima), or a plain truth
    value (across starts, true from every start).

    Attributes:
        text: the claim, with its rule.
        holds: whether it holds.
        left: the quantity that must be the larger (a comparison), else ``None``.
        right: the quantity it must exceed.
        labels: what ``left`` and ``right`` are.
        fmt: the format of their values.
    """

    text: str
    holds: bool
    left: float | None = None
    right: float | None = None
    labels: tuple[str, str] = ("", "")
    fmt: str = ".3f"

    @classmethod
    def exceeds(
        cls, text: str, left: float, right: float, labels: tuple[str, str], fmt: str = ".3f"
    ) -> Claim:
        """The claim ``left > right``."""
        return cls(text, bool(left > right), float(left), float(right), labels, fmt)

    def numbers(self) -> str:
        """Its quantities, ``left vs right`` (empty for a plain truth value)."""
        if self.left is None:
            return ""
        return _versus(self.labels, f"{self.left:{self.fmt}}", f"{self.right:{self.fmt}}")


@dataclass(frozen=True)
class Finding:
    """One of the paper's findings on this run: its claims, each with the rule that decides it.

    Attributes:
        number: the finding's number (1 to 6, ``docs/ocp.md``'s order).
        paper: what the paper reports.
        measured: this run's numbers.
        claims: the claims that make up the finding.
    """

    number: int
    paper: str
    measured: str
    claims: tuple[Claim, ...]

    @property
    def verdict(self) -> str:
        """``"reproduces"`` when every claim holds, ``"does not reproduce"`` when none does,
        else ``"partly reproduces"``."""
        held = [c.holds for c in self.claims]
        if all(held):
            return "reproduces"
        return "partly reproduces" if any(held) else "does not reproduce"

    def line(self) -> str:
        """The finding as a line of the summary."""
        claims = "; ".join(f"{c.text}: {'holds' if c.holds else 'fails'}" for c in self.claims)
        return f"{self.number}. {self.measured} {claims}. Finding {self.number} **{self.verdict}**."


def findings(records: list[dict], robot: str = DEFAULT_ROBOT) -> list[Finding]:
    """The paper's findings 1-6 that ``records`` measure (one record per model and design: the
    optima of one start, :func:`start_sets`), each with its numbers on ``robot``, its claims
    and the rules that decide them (:attr:`Finding.verdict`)."""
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
                    Claim.exceeds(
                        "the simplified mean CoM is more than 5 mm above the complete one",
                        hs,
                        hc + 0.005,
                        ("simplified mean CoM (m)", "complete's + 5 mm"),
                    ),
                    Claim.exceeds(
                        "the feet walk alike (distances within 5 %)",
                        0.05 * dist[0],
                        abs(dist[1] - dist[0]),
                        ("5 % of the complete distance (m)", "difference"),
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
                    Claim.exceeds(
                        "the simplified span is more than twice the complete one",
                        1e3 * span["simplified"],
                        2e3 * span["complete"],
                        ("simplified span (mm)", "twice the complete one"),
                        ".1f",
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
                    Claim.exceeds(
                        "the simplified model straightens the knee further",
                        flex_c,
                        flex_s,
                        ("straightest complete knee (rad)", "simplified"),
                    ),
                    Claim.exceeds(
                        "at a larger knee ratio",
                        ratio_s,
                        ratio_c,
                        ("largest simplified ratio", "complete"),
                        ".2f",
                    ),
                    Claim.exceeds(
                        "its lifted knee-motor peak exceeds the complete one's by more than 10 %",
                        float(np.nanmax(knee_s)),
                        1.1 * float(np.nanmax(knee_c)),
                        ("lifted simplified peak (Nm)", "complete + 10 %"),
                        ".1f",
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
        above = [
            s["metrics"]["com_height_mean"] - c["metrics"]["com_height_mean"] for s, c in pairs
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
        slopes = {v: 1e3 * slope(speeds[v]) for v in VARIANTS}
        out.append(
            Finding(
                4,
                "both walk lower when faster, the simplified one always higher; from 0.7 m/s "
                "the simplified solution leaves the feasible range and cannot be lifted; the "
                "complete model keeps motor effort reasonable, below the lifted simplified "
                "knee-motor peaks (Fig. 9)",
                f"Speed sweep: CoM height slope {slopes['simplified']:.1f} mm per m/s "
                f"(simplified) and {slopes['complete']:.1f} (complete); simplified higher at "
                f"{sum(a > 0 for a in above)}/{len(above)} speeds; lifting infeasible at speeds "
                f"{infeasible} (past the linkage's range by "
                f"{ {k: round(v, 3) for k, v in excess.items()} } rad); complete peak motor "
                f"torque at most {100 * effort:.0f} % of a limit; knee-motor peak, lifted "
                f"simplified vs complete (Nm): {knee_text}.",
                (
                    Claim.exceeds(
                        "the complete model walks lower when faster",
                        0.0,
                        slopes["complete"],
                        ("", "complete CoM slope (mm per m/s)"),
                        ".1f",
                    ),
                    Claim.exceeds(
                        "the simplified model walks lower when faster",
                        0.0,
                        slopes["simplified"],
                        ("", "simplified CoM slope (mm per m/s)"),
                        ".1f",
                    ),
                    Claim.exceeds(
                        "the simplified CoM is higher at every speed",
                        1e3 * min(above),
                        0.0,
                        ("smallest simplified-minus-complete CoM (mm)", ""),
                        ".1f",
                    ),
                    Claim(
                        "the simplified walk fails to lift from 0.6 m/s up, and only there",
                        bool(infeasible) and min(infeasible) >= 0.6,
                    ),
                    Claim.exceeds(
                        "the complete motors stay within their limits at every speed",
                        1.0,
                        effort,
                        ("", "complete peak torque over its limit"),
                        ".2f",
                    ),
                    Claim.exceeds(
                        "the lifted simplified knee-motor peak exceeds the complete one at "
                        "every lifted speed",
                        min((ks - kc for _, ks, kc in knee), default=float("nan")),
                        0.0,
                        ("smallest lifted-minus-complete knee peak (Nm)", ""),
                        ".1f",
                    ),
                ),
            )
        )
    stairs = {v: _sweep(records, "stairs", v, "stair_height") for v in VARIANTS}
    if all(stairs.values()):
        infeasible = [r["case"]["stair_height"] for r in stairs["simplified"] if not _lift_ok(r)]
        complete = {r["case"]["stair_height"]: r for r in stairs["complete"]}
        both = [
            (r, complete[r["case"]["stair_height"]])
            for r in stairs["simplified"]
            if r["case"]["stair_height"] in complete and _lift_ok(r)
        ]

        def per_height(rows: list[dict]) -> str:
            return ", ".join(f"{r['case']['stair_height']:g} m: {_ratio_max(r):.2f}" for r in rows)

        def at_peak(rows: list[tuple[dict, dict]]) -> str:
            return ", ".join(
                f"{s['case']['stair_height']:g} m: {_ratio_at_peak(c):.2f} vs "
                f"{_ratio_at_peak(s):.2f}"
                for s, c in rows
            )

        margins = {
            r["case"]["stair_height"]: r["lifting"].get("max_range_excess", 0.0)
            for r in stairs["simplified"]
            if not _lift_ok(r)
        }
        lifts = (
            "lift onto the linkages except at "
            + ", ".join(f"{h:g} m ({m:.3f} rad past the range)" for h, m in margins.items())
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
                f"{per_height(stairs['simplified'])}; knee ratio at the knee-motor torque "
                f"peak, complete vs lifted simplified, "
                f"{at_peak(both) or 'no height valid for both'}; "
                f"the simplified climbs {lifts}.",
                (
                    Claim(
                        "a simplified climb fails to lift onto the linkages",
                        bool(infeasible),
                    ),
                    Claim.exceeds(
                        "at the knee-motor torque peak, the complete model's knee ratio is "
                        "higher at every height where both climbs are valid",
                        min(
                            (_ratio_at_peak(c) - _ratio_at_peak(s) for s, c in both),
                            default=float("nan"),
                        ),
                        0.0,
                        ("smallest complete-minus-simplified ratio", ""),
                        ".2f",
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
                    Claim.exceeds(
                        "the lifted control cost is more than 5 % higher",
                        change,
                        5.0,
                        ("lifted control cost change (%)", ""),
                        ".1f",
                    ),
                    Claim.exceeds(
                        "the lifted CoP cost is more than 100 times higher",
                        cop_l,
                        100 * cop_c,
                        ("lifted CoP cost", "100 times the complete one"),
                        ".3g",
                    ),
                ),
            )
        )
    return out


#: the start sets the findings are computed on, in the tables' order: the quasi-static guess;
#: each model's own reference (the perturbed guess for the reference walk and the lowest climb,
#: which have none); the other model's solution mapped across
START_SETS = ("quasi_static", "own_reference", "mapped")
SET_LABELS = {
    "quasi_static": "quasi-static",
    "own_reference": "own reference",
    "mapped": "mapped across",
}


def _case(record: dict) -> dict:
    """A record's case, with the set-up and start of records written before they existed
    (the project's weights; the complete flat cases from the complete reference)."""
    start = "own_reference" if record.get("warm_start") else "quasi_static"
    return {"setup": "project", "start": start, "baumgarte": True, **record["case"]}


def setups(records: list[dict]) -> list[str]:
    """The cost set-ups of ``records``, in :data:`SETUPS`' order."""
    present = {_case(r)["setup"] for r in records}
    return [s for s in SETUPS if s in present]


def start_sets(records: list[dict], setup: str) -> dict[str, list[dict]]:
    """The records of ``setup`` by start set (:data:`START_SETS`), one per model and design:
    the own-reference set takes the perturbed start where a design has no own reference."""
    mine = [r for r in records if _case(r)["setup"] == setup and _case(r)["baumgarte"]]
    starts = {s: [r for r in mine if _case(r)["start"] == s] for s in STARTS}
    return {
        "quasi_static": starts["quasi_static"],
        "own_reference": starts["own_reference"] + starts["perturbed"],
        "mapped": starts["mapped"],
    }


@dataclass(frozen=True)
class SetupFindings:
    """The findings of one cost set-up: on each start set, and across them.

    Attributes:
        setup: the cost set-up.
        by_start: the findings on each start set (:data:`START_SETS`).
        across: each finding measured on every start set, its claims decided across them
            (:func:`across_starts`).
        probes: what the set-up's probes found (:func:`probe_line`): the loops left
            uncorrected.
    """

    setup: str
    by_start: dict[str, list[Finding]]
    across: list[Finding]
    probes: tuple[str, ...] = ()


def across_starts(by_start: dict[str, list[Finding]]) -> list[Finding]:
    """The findings measured on every start set, each claim decided across the sets: a
    comparison holds when its smaller ``left`` exceeds its larger ``right`` (the models differ
    by more than the spread of their optima), a truth value when it holds on every set. A
    finding some set cannot measure is decided on the sets that do."""
    numbers = sorted({f.number for found in by_start.values() for f in found})
    out = []
    for n in numbers:
        per = {
            s: next(f for f in found if f.number == n)
            for s, found in by_start.items()
            if any(f.number == n for f in found)
        }
        first = next(iter(per.values()))
        claims = []
        for i, claim in enumerate(first.claims):
            each = [f.claims[i] for f in per.values()]
            if claim.left is None:
                claims.append(Claim(claim.text, all(c.holds for c in each)))
                continue
            lefts = [c.left for c in each if not np.isnan(c.left)]
            rights = [c.right for c in each if not np.isnan(c.right)]
            holds = bool(lefts and rights and min(lefts) > max(rights))
            claims.append(
                Claim(
                    claim.text,
                    holds,
                    min(lefts, default=float("nan")),
                    max(rights, default=float("nan")),
                    claim.labels,
                    claim.fmt,
                )
            )
        spread = "; ".join(
            _versus(
                c.labels,
                _range([f.claims[i].left for f in per.values()], c.fmt),
                _range([f.claims[i].right for f in per.values()], c.fmt),
            )
            for i, c in enumerate(first.claims)
            if c.left is not None
        )
        measured = (
            f"Over the {len(per)} start sets ({', '.join(SET_LABELS[s] for s in per)}): {spread}."
        )
        out.append(Finding(n, first.paper, measured, tuple(claims)))
    return out


def _versus(labels: tuple[str, str], left: str, right: str) -> str:
    """``label left vs label right``, a side without a label as its bare value."""
    return " vs ".join(
        " ".join(p for p in side if p) for side in zip(labels, (left, right), strict=True)
    )


def _range(values: list[float | None], fmt: str) -> str:
    """``low to high`` of the finite ``values`` (one value when they agree)."""
    finite = [v for v in values if v is not None and not np.isnan(v)]
    if not finite:
        return "n/a"
    low, high = min(finite), max(finite)
    if f"{low:{fmt}}" == f"{high:{fmt}}":
        return f"{low:{fmt}}"
    return f"{low:{fmt}} to {high:{fmt}}"


def setup_findings(records: list[dict], robot: str = DEFAULT_ROBOT) -> list[SetupFindings]:
    """The findings of every cost set-up of ``records``."""
    out = []
    for setup in setups(records):
        sets = start_sets(records, setup)
        by_start = {s: findings(recs, robot) for s, recs in sets.items() if recs}
        probes = tuple(
            probe_line(r)
            for r in records
            if _case(r)["setup"] == setup and not _case(r)["baumgarte"]
        )
        out.append(SetupFindings(setup, by_start, across_starts(by_start), probes))
    return out


def probe_line(record: dict) -> str:
    """What a probe with the loops left uncorrected (the paper's OCP) found."""
    c = _case(record)
    what = (
        f"The {c['variant']} {c['study']} walk with the loops uncorrected (no Baumgarte "
        f"gains, as the paper's OCP), from the quasi-static guess"
    )
    if "error" in record:
        return f"{what}: error {record['error']}."
    s, m = record["solver"], record["metrics"]
    solved = (
        f"converges in {s['iterations']} iterations"
        if s["converged"]
        else f"does not converge in {s['iterations']} iterations (stop {s['stop']:.1e})"
    )
    return (
        f"{what}: FDDP {solved}; its loops open to {m['closure_residual_max']:.3g} "
        f"(largest closure residual; a result needs at most {CLOSURE_TOL:g})."
    )


SETUP_TITLES = {
    "project": "the project's cost set-up",
    "paper": "the paper's cost set-up (CoP 10, friction 0, base y and yaw free; "
    "the authors' 8-step climb at 0.3 m/s)",
}


def findings_markdown(found: list[SetupFindings]) -> str:
    """The findings tables, one per cost set-up: the paper, this run across the starts (the
    spread of the optima), each claim with its rule decided across the starts, the verdict
    across the starts and the verdict from each start alone."""
    lines: list[str] = []
    for sf in found:
        lines += [
            f"**{SETUP_TITLES[sf.setup][0].upper()}{SETUP_TITLES[sf.setup][1:]}.**",
            "",
            "| # | the paper | this run, across starts | claims (rule, decided across the "
            "starts: holds or fails) | verdict | from each start ("
            + " / ".join(SET_LABELS[s] for s in START_SETS)
            + ") |",
            "|---|---|---|---|---|---|",
        ]
        for f in sf.across:
            claims = "; ".join(f"{c.text}: **{'holds' if c.holds else 'fails'}**" for c in f.claims)
            each = " / ".join(
                next((g.verdict for g in sf.by_start.get(s, []) if g.number == f.number), "n/a")
                for s in START_SETS
            )
            lines.append(
                f"| {f.number} | {f.paper} | {f.measured} | {claims} | {f.verdict} | {each} |"
            )
        lines += ["", *sf.probes, ""] if sf.probes else [""]
    return "\n".join(lines).rstrip()


def verdicts_line(found: list[SetupFindings]) -> str:
    """The verdicts across the starts in one line, set-up by set-up (the README's)."""
    return "; ".join(
        f"{sf.setup} set-up: " + ", ".join(f"finding {f.number} {f.verdict}" for f in sf.across)
        for sf in found
    )


def run_table(runs: dict[str, dict]) -> str:
    """What each run of ``runs`` (label -> its ``results``) solved, per cost set-up: its
    cases, how many converged, the complete solutions whose loops opened, the simplified ones
    that do not lift onto the linkages, the cases without a start (their source failed or
    does not map), the solves' time added up, and the run's wall time."""
    lines = [
        "| run | set-up | cases | converged | complete, loops open | simplified, not lifted "
        "| not solved (no start) | solves (CPU s) | wall time |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for label, results in runs.items():
        records = results["cases"]
        wall = results["wall_time"]
        for setup in setups(records):
            mine = [r for r in records if _case(r)["setup"] == setup]
            ok = _ok(mine)
            complete = [r for r in ok if r["case"]["variant"] == "complete"]
            simplified = [r for r in ok if r["case"]["variant"] == "simplified"]
            lines.append(
                f"| {label} | {setup} | {len(mine)} "
                f"| {sum(r['solver']['converged'] for r in ok)} "
                f"| {sum(_loops_open(r) for r in complete)} "
                f"| {sum(not _lift_ok(r) for r in simplified)} "
                f"| {len(mine) - len(ok)} "
                f"| {sum(r.get('wall_time', 0.0) for r in mine):.0f} "
                f"| {int(wall // 60)} min {wall % 60:.0f} s ({results['workers']}) |"
            )
    return "\n".join(lines)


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
        f"| set-up | case | variant | start | CoM mean (m) | CoM max (m) | {name} min (rad) "
        f"| peak motor / limit | {name} ratio max | cost | feasible | converged | iterations "
        f"| solve time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in records:
        c = _case(r)
        label = f"{c['study']} v={c['speed']:.2f} w={c['com_weight']:g}" + (
            f" h={c['stair_height']:.3f}" if c["stair_height"] else ""
        )
        first = f"| {c['setup']} | {label} | {c['variant']} | {c['start']}"
        if "error" in r:
            lines.append(f"{first} | error: {r['error']} ||||||||||")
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
            f"{first} | {m['com_height_mean']:.3f} | {m['com_height_max']:.3f}"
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
    for sf in setup_findings(records, results["robot"]):
        lines += [f"### {SETUP_TITLES[sf.setup][0].upper()}{SETUP_TITLES[sf.setup][1:]}", ""]
        lines += ["Across the starts:", ""] + [f.line() for f in sf.across]
        lines += ["", *sf.probes] if sf.probes else []
        for start, found in sf.by_start.items():
            lines += ["", f"From the {SET_LABELS[start]} starts:", ""]
            lines += [f.line() for f in found]
        lines.append("")
    lines += ["", "## Figures", ""] + [f"- {name}: `{path}`" for name, path in figures.items()]
    lifted = [r for r in _ok(records) if "lifting_report" in r]
    if lifted:
        lines += ["", "## Lifting reports", ""]
        for r in lifted:
            lines += [f"- {r['name']}:", "", "```", r["lifting_report"], "```"]
    return "\n".join(lines) + "\n"
