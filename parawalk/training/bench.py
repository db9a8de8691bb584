"""``parawalk bench rl``: controls x {scratch, warm} x seeds, side by side.

A control is what a cell trains and where it is evaluated (:data:`CONTROLS`), so that the gap
between the two actuations can be attributed:

* ``complete``: a policy of the complete model on its own reference, on the complete robot;
* ``simplified``: a policy of the simplified model, on the complete robot (through closed-loop
  inverse kinematics, with no bound on its motor residuals: only the motors' range and envelope
  limit them, as on the robot) and on its own simplified robot;
* ``complete_on_simplified_reference``: a complete policy tracking the simplified reference
  converted by closed-loop inverse kinematics: the reference's part of the gap, apart from the
  model;
* ``simplified_randomized``: a simplified policy trained with domain randomisation of its
  dynamics (masses, PD gains, friction, action latency of up to 4 substeps): what a practitioner
  does to cross a model gap;
* ``simplified_motor_gains``: a simplified policy trained on the simplified robot with the
  motors' own gains on its serial joints (``SimCfg.serial_impedance = "motor"``, the impedance
  rule before the reflected one): what the impedance rule changes in RL.

Every cell trains one PPO run with the same budget of environment steps and then evaluates it
(``eval_seeds`` episodes from randomised starts) on each robot of its control. The table
reports, per cell and robot:

* environment steps and wall time until the mean training-episode return first reaches
  ``threshold`` (the reward is at most 1.4 per step at 50 Hz; the default 250 is above what
  tracking the shipped reference with a zero residual from random reset times earns on either
  robot, measured by ``benchmarks/bench_env.py`` into ``docs/env.md``, so it asks for better
  than the reference's open loop); wall time includes the warm start's preparation;
* the mean return at the end of the budget;
* the success rate (full reference walked without falling), the mean time walked, how the
  evaluation episodes ended (``time``, a fall, ``off_path``), the mean forward speed next to the
  reference's over the same time, the peak motor torque over its limit and, for each linkage
  with dead centres (the BattoBot's knee four-bar), its straightest joint and its motors' peak
  torque and speed, on the complete robot, of the best policy kept during training (and at which
  step).

Runs live in ``<out>/runs/<control>-<init>-s<seed>`` and are resumed when the bench is rerun,
so an interrupted bench continues where it stopped; each finished cell writes its rows to
``<out>/cells/<control>-<init>-s<seed>.json`` (small: a bench's records to commit), and a cell
whose record exists is not trained again, even without its run. ``bench_rl.json`` (rows,
per-control summaries with 95 % intervals across seeds, bench config, versions),
``bench_rl.md`` and ``learning_curves.png`` are written atomically.

Every cell is a :class:`~parawalk.training.config.RunCfg`: the bench's ``task`` with the cell's
control (its actuation, reference and randomisation), and its ``scratch`` or ``warm`` training
configuration (by default the :func:`preset` of that start, as ``parawalk train --preset``
trains) with the cell's seed and budget.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from parawalk.envs.config import RandomizationCfg, TaskCfg
from parawalk.robots import Variant, robot_cfg
from parawalk.training import checkpoints as ck
from parawalk.training.config import Algo, Init, RunCfg, TrainCfg, preset
from parawalk.utils.config import to_dict
from parawalk.utils.io import atomic_open, read_json, source_commit, versions, write_json
from parawalk.utils.stats import interval


@dataclass(frozen=True)
class Control:
    """What a bench cell trains and where it is evaluated.

    Attributes:
        actuation: the model the policy is trained on.
        reference: ``"own"`` (the model's reference gaits) or ``"simplified"`` (the simplified
            model's, converted by closed-loop inverse kinematics for the complete model).
        randomized: train with the domain randomisation of :data:`CONTROL_RANDOMIZATION`.
        serial_impedance: the simplified robot's impedance rule
            (:attr:`~parawalk.envs.config.SimCfg.serial_impedance`), in training and in the
            evaluation on the simplified robot.
        evaluated_on: the robot models the policy is evaluated on.
    """

    actuation: Variant
    reference: str = "own"
    randomized: bool = False
    serial_impedance: str = "reflected"
    evaluated_on: tuple[Variant, ...] = ("complete",)


#: the bench's controls (see the module docstring)
CONTROLS = {
    "complete": Control("complete"),
    "simplified": Control("simplified", evaluated_on=("complete", "simplified")),
    "complete_on_simplified_reference": Control("complete", reference="simplified"),
    "simplified_randomized": Control(
        "simplified", randomized=True, evaluated_on=("complete", "simplified")
    ),
    "simplified_motor_gains": Control(
        "simplified", serial_impedance="motor", evaluated_on=("complete", "simplified")
    ),
}
#: the randomisation of the ``simplified_randomized`` control: the task's ranges (masses and PD
#: gains +-10 %, friction 0.4 to 1.0) and up to 4 substeps (8 ms) of action latency
CONTROL_RANDOMIZATION = RandomizationCfg(enabled=True, max_latency_steps=4)


@dataclass(frozen=True)
class BenchCfg:
    """A comparison of PPO set-ups (see the module docstring for the measured quantities)."""

    #: the learner of every cell
    algo: Algo = "rsl-rl"
    #: environment steps per cell
    steps: int = 20_000
    #: seeds of the scratch cells
    seeds: int = 1
    #: seeds of the warm-start cells (default: ``seeds``); warm starts are the cells compared most
    warm_seeds: int | None = None
    #: the controls, one cell each (names of :data:`CONTROLS`; the simplified one first)
    controls: tuple[str, ...] = ("simplified", "complete")
    #: the starts, one cell each
    inits: tuple[Init, ...] = ("scratch", "warm")
    #: mean training-episode return a cell must reach (see the module docstring)
    threshold: float = 250.0
    #: evaluation episodes of each cell's policy on each robot of its control
    eval_seeds: int = 10
    #: the task of every cell (its actuation is the cell's)
    task: TaskCfg = field(default_factory=TaskCfg)
    #: training configuration of the scratch cells (algo, seed and steps are the cell's): the
    #: ``scratch`` preset, as ``parawalk train --preset scratch`` trains
    scratch: TrainCfg = field(default_factory=lambda: preset("scratch"))
    #: training configuration of the warm cells: the ``warm`` preset
    warm: TrainCfg = field(default_factory=lambda: preset("warm"))

    def __post_init__(self) -> None:
        unknown = [c for c in self.controls if c not in CONTROLS]
        if unknown:
            raise ValueError(f"unknown bench controls {unknown}; controls: {', '.join(CONTROLS)}")
        # a fully parallel robot has no simplified model: its bench is `--controls complete`
        for name in self.controls:
            control = CONTROLS[name]
            for variant in {control.actuation, *control.evaluated_on}:
                robot_cfg(self.task.robot).check_variant(variant)
            if control.reference == "simplified":
                robot_cfg(self.task.robot).check_variant("simplified")

    def cell(self, control: str, init: Init, seed: int, out: Path) -> RunCfg:
        """The run of one cell (a converted reference is written into ``out``)."""
        spec = CONTROLS[control]
        task = dataclasses.replace(self.task, actuation=spec.actuation)
        if spec.reference == "simplified" and spec.actuation == "complete":
            task = _on_converted_references(task, out / "references")
        if spec.randomized:
            task = dataclasses.replace(task, randomization=CONTROL_RANDOMIZATION)
        if spec.serial_impedance != task.sim.serial_impedance:
            sim = dataclasses.replace(task.sim, serial_impedance=spec.serial_impedance)
            task = dataclasses.replace(task, sim=sim)
        train = getattr(self, init)
        return RunCfg(
            task=task,
            train=dataclasses.replace(train, algo=self.algo, seed=seed, steps=self.steps),
        )


def _on_converted_references(task: TaskCfg, out: Path) -> TaskCfg:
    """``task`` (complete) tracking its simplified references converted by closed-loop IK."""
    from parawalk.gaits.conversion import complete_gait_path

    converted = tuple(
        str(complete_gait_path(path, out, task.robot)) for path in task.gait_files("simplified")
    )
    if task.command.speed_range is not None:
        return dataclasses.replace(task, command=dataclasses.replace(task.command, gaits=converted))
    return dataclasses.replace(task, gait=converted[0])


def first_reaching(curve: list[dict[str, float]], threshold: float) -> tuple[float, float]:
    """Env steps and wall time of the first curve point at or above ``threshold`` (NaN: never)."""
    for point in curve:
        if point["mean_return"] >= threshold:
            return point["env_steps"], point["wall_time_s"]
    return math.nan, math.nan


def cell_name(control: str, init: Init, seed: int) -> str:
    """The name of a cell's run and record."""
    return f"{control}-{init}-s{seed}"


#: the fields of a :class:`BenchCfg` that make each cell what it is (the rest choose the cells)
CELL_SETTINGS = ("algo", "steps", "threshold", "eval_seeds", "task", "scratch", "warm")


def cell_settings(cfg: BenchCfg) -> dict[str, Any]:
    """What makes a cell of ``cfg`` (:data:`CELL_SETTINGS`), as its record keeps it (JSON)."""
    data = to_dict(cfg)
    return json.loads(json.dumps({k: data[k] for k in CELL_SETTINGS}))


def run_cell(cfg: BenchCfg, control: str, init: Init, seed: int, out: Path) -> dict[str, Any]:
    """Train (or resume) and evaluate one cell; its record (read back when the cell has one):
    its table rows, one per evaluation robot, and its learning curve."""
    from parawalk.training.evaluate import LINKAGE_MIN, LINKAGE_PEAKS, evaluate
    from parawalk.training.run import train

    name = cell_name(control, init, seed)
    record = out / "cells" / f"{name}.json"
    settings = cell_settings(cfg)
    if record.is_file():
        kept = read_json(record, "bench cell record")
        made = kept.get("settings")  # records written before the settings were kept have none
        if made is not None and made != settings:
            changed = ", ".join(
                f"{k} {made.get(k)!r} (now {settings[k]!r})"
                if not isinstance(settings[k], dict)
                else k
                for k in settings
                if made.get(k) != settings[k]
            )
            raise ValueError(
                f"{record}: the cell was made with other settings: {changed}; give another "
                "--out, or remove the record to run the cell again"
            )
        return kept
    run_dir = out / "runs" / name
    if (run_dir / ck.CONFIG).exists():
        train(run_dir=run_dir, resume=True, steps=cfg.steps)
    else:
        train(cfg.cell(control, init, seed, out), run_dir)
    curve = ck.read_progress(run_dir)
    steps, wall = first_reaching(curve, cfg.threshold)
    rows = []
    for robot in CONTROLS[control].evaluated_on:
        ev_result = evaluate(run_dir, robot=robot, seeds=cfg.eval_seeds, video=False)
        ev = ev_result["summary"]
        linkages = {k: ev[k] for k in ev if k.endswith((LINKAGE_MIN, *LINKAGE_PEAKS))}
        rows.append(
            {
                "control": control,
                "actuation": CONTROLS[control].actuation,
                "init": init,
                "seed": seed,
                "robot": robot,
                "steps_to_threshold": steps,
                "wall_s_to_threshold": wall,
                "final_mean_return": curve[-1]["mean_return"] if curve else math.nan,
                "wall_s": curve[-1]["wall_time_s"] if curve else math.nan,
                "success_rate": ev["success_rate"],
                "duration_s": ev["duration_s"],
                "ends": ev["ends"],
                "speed_mps": ev["speed_mps"],
                "reference_speed_mps": ev["reference_speed_mps"],
                "speed_error_rms_mps": ev["speed_error_rms_mps"],
                "nominal_speed_mps": ev["nominal_speed_mps"],
                "climb_m": ev["climb_m"],
                "reference_climb_m": ev["reference_climb_m"],
                "joint_rms_rad": ev["joint_rms_rad"],
                "rms_motor_torque_ratio": ev["rms_torque_ratio"],
                "peak_motor_torque_ratio": ev["peak_torque_ratio"],
                "closure_pos_m": ev["closure_pos_m"],
                "envelope_excess_nm": ev["envelope_excess_nm"],
                "peak_speed_ratio": ev["peak_speed_ratio"],
                "evaluated_policy": ev_result["policy"],
                "evaluated_policy_env_steps": ev_result["env_steps"],
                **linkages,
                "run_dir": str(run_dir),
            }
        )
    result = {
        "cell": name,
        "settings": settings,
        "rows": rows,
        "curve": [{k: p[k] for k in ("env_steps", "mean_return")} for p in curve],
        "versions": versions(),
        "commit": source_commit(),
    }
    write_json(record, result)
    return result


def summarize(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per control, start and evaluation robot: the seeds' mean time walked, success rate and
    forward speed with their 95 % intervals (Student t across seeds)."""
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((r["control"], r["init"], r["robot"]), []).append(r)
    out = []
    for (control, init, robot), group in groups.items():
        entry: dict[str, Any] = {
            "control": control,
            "init": init,
            "robot": robot,
            "seeds": len(group),
        }
        for key in ("duration_s", "success_rate", "speed_mps"):
            mean, low, high = interval([r[key] for r in group])
            entry[key] = mean
            entry[f"{key}_ci95"] = [low, high]
        out.append(entry)
    baselines = {(e["init"], e["robot"]): e for e in out if e["control"] == "complete"}
    for e in out:
        base = baselines.get((e["init"], "complete"))
        contrast = base is not None and e is not base and e["robot"] == "complete"
        # a contrast with the complete policy: the two intervals of time walked separate
        e["contrast_with_complete"] = bool(contrast and separated(e, base))
    return out


def separated(a: dict[str, Any], b: dict[str, Any], key: str = "duration_s") -> bool:
    """Whether two summaries' 95 % intervals of ``key`` do not overlap (a contrast; never
    with a single seed on either side, which has no interval)."""
    (a_low, a_high), (b_low, b_high) = a[f"{key}_ci95"], b[f"{key}_ci95"]
    return bool(a_high < b_low or b_high < a_low)


#: what each pair of summaries isolates: (effect, (control, evaluated on) minus (control,
#: evaluated on)), in the order of :func:`attribution_table`
EFFECTS: tuple[tuple[str, tuple[str, str], tuple[str, str]], ...] = (
    ("the whole gap", ("complete", "complete"), ("simplified", "complete")),
    (
        "the deployment through the linkages (model against robot)",
        ("simplified", "simplified"),
        ("simplified", "complete"),
    ),
    (
        "the reference, apart from the model",
        ("complete", "complete"),
        ("complete_on_simplified_reference", "complete"),
    ),
    (
        "domain randomisation of the serial dynamics",
        ("simplified_randomized", "complete"),
        ("simplified", "complete"),
    ),
    (
        "the impedance rule (reflected against the motors' gains)",
        ("simplified", "complete"),
        ("simplified_motor_gains", "complete"),
    ),
    (
        "the impedance rule, on the simplified robot itself",
        ("simplified", "simplified"),
        ("simplified_motor_gains", "simplified"),
    ),
)


def attribution(summary: list[dict[str, Any]], init: str = "warm") -> list[dict[str, Any]]:
    """The effects of :data:`EFFECTS` that ``summary`` (of :func:`summarize`) has both sides
    of, for the ``init`` cells: the differences of the seeds' mean time walked and speed, and
    whether the two intervals of each separate (a contrast)."""
    by = {(g["control"], g["robot"]): g for g in summary if g["init"] == init}
    out = []
    for effect, left, right in EFFECTS:
        if left not in by or right not in by:
            continue
        a, b = by[left], by[right]
        out.append(
            {
                "effect": effect,
                "left": left,
                "right": right,
                "seeds": [a["seeds"], b["seeds"]],
                **{
                    f"{key}_difference": a[key] - b[key]
                    for key in ("duration_s", "success_rate", "speed_mps")
                },
                "duration_separated": separated(a, b),
                "speed_separated": separated(a, b, "speed_mps"),
            }
        )
    return out


def attribution_table(effects: list[dict[str, Any]]) -> str:
    """The effects of :func:`attribution` in Markdown: each difference of means (left minus
    right), and whether the intervals separate."""
    lines = [
        "| effect | left | right | seeds | time walked: left - right (s) | separates "
        "| success: left - right | speed: left - right (m/s) | separates |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for e in effects:
        (lc, lr), (rc, rr) = e["left"], e["right"]
        lines.append(
            f"| {e['effect']} | {lc} on {lr} | {rc} on {rr} | {e['seeds'][0]}, {e['seeds'][1]} "
            f"| {e['duration_s_difference']:+.2f} | {'yes' if e['duration_separated'] else 'no'} "
            f"| {100 * e['success_rate_difference']:+.0f} % "
            f"| {e['speed_mps_difference']:+.3f} | {'yes' if e['speed_separated'] else 'no'} |"
        )
    return "\n".join(lines)


def task_name(task: dict[str, Any]) -> str:
    """The registered task a bench's task configuration (a dict) is, by its reference, or
    ``"a custom task"``."""
    from parawalk.envs import TASKS

    def key(cfg: dict[str, Any]) -> tuple:
        return cfg["motion"], cfg["stair_height"], cfg["command"]["speed_range"], cfg["gait"]

    for name, registered in TASKS.items():
        if key(to_dict(registered.config)) == key(task):
            return name
    return "a custom task"


def summary_table(summary: list[dict[str, Any]]) -> str:
    """The per-control summary in Markdown: means and 95 % intervals across seeds (none for a
    single seed; shown within the quantity's range, a time and a speed from 0, a success rate
    up to 100 %) and whether the time walked separates from the complete policy's."""
    lines = [
        "| control | init | evaluated on | seeds | walked s (95 % interval) "
        "| success (95 % interval) | speed m/s (95 % interval) "
        "| contrast with the complete policy |",
        "|---|---|---|---|---|---|---|---|",
    ]

    def cell(
        g: dict[str, Any],
        key: str,
        scale: float,
        digits: int,
        unit: str = "",
        top: float = math.inf,
    ) -> str:
        """A mean and its interval, shown within the quantity's range [0, ``top``]."""
        low, high = g[f"{key}_ci95"]
        value = f"{scale * g[key]:.{digits}f}{unit}"
        if math.isnan(low):  # one seed: no interval
            return value
        low, high = max(low, 0.0), min(high, top)
        return f"{value} ({scale * low:.{digits}f} to {scale * high:.{digits}f})"

    for g in summary:
        lines.append(
            f"| {g['control']} | {g['init']} | {g['robot']} | {g['seeds']} "
            f"| {cell(g, 'duration_s', 1.0, 2)} | {cell(g, 'success_rate', 100.0, 0, ' %', 1.0)} "
            f"| {cell(g, 'speed_mps', 1.0, 3)} "
            f"| {'yes' if g['contrast_with_complete'] else '-'} |"
        )
    return "\n".join(lines)


def format_table(result: dict[str, Any]) -> str:
    """The bench tables in Markdown: the per-control summary (means and 95 % intervals across
    seeds), then every cell and robot (a pair of columns per linkage with dead centres)."""
    from parawalk.training.evaluate import LINKAGE_MIN, LINKAGE_PEAKS

    lines = [summary_table(result["summary"])]
    torque, speed = LINKAGE_PEAKS
    names = [link.name for link in robot_cfg(result["bench"]["task"]["robot"]).singular_linkages]
    head = (
        "| control | init | seed | evaluated on | steps to threshold | final return | wall s "
        "| evaluated policy | success | walked s | ends | speed (reference) m/s "
        "| speed RMS error m/s | climb (reference) m | joint RMS rad "
        "| torque / limit: peak, RMS | speed / no-load: peak | envelope excess N m "
        "| loop opening mm |" + "".join(f" {n} min (rad) | {n} motor Nm, rad/s |" for n in names)
    )
    lines += ["", head, "|" + "---|" * (19 + 2 * len(names))]
    for r in result["rows"]:
        linkages = "".join(
            f" {r[n + LINKAGE_MIN]:.3f} | {r[n + torque]:.1f}, {r[n + speed]:.1f} |" for n in names
        )
        reached = not math.isnan(r["steps_to_threshold"])
        steps = f"{r['steps_to_threshold']:.0f}" if reached else "not reached"
        lines.append(
            f"| {r['control']} | {r['init']} | {r['seed']} | {r['robot']} | {steps} "
            f"| {r['final_mean_return']:.1f} | {r['wall_s']:.0f} "
            f"| {r['evaluated_policy']} ({r['evaluated_policy_env_steps']} steps) "
            f"| {100 * r['success_rate']:.0f} % | {r['duration_s']:.2f} "
            f"| {', '.join(f'{n} {why}' for why, n in r['ends'].items())} "
            f"| {r['speed_mps']:.3f} ({r['reference_speed_mps']:.3f}) "
            f"| {r['speed_error_rms_mps']:.3f} "
            f"| {r['climb_m']:.3f} ({r['reference_climb_m']:.3f}) "
            f"| {r['joint_rms_rad']:.3f} "
            f"| {r['peak_motor_torque_ratio']:.2f}, {r['rms_motor_torque_ratio']:.2f} "
            f"| {r['peak_speed_ratio']:.2f} | {r['envelope_excess_nm']:.1e} "
            f"| {1e3 * r['closure_pos_m']:.2f} |{linkages}"
        )
    return "\n".join(lines)


def plot_curves(result: dict[str, Any], path: Path) -> None:
    """Mean training-episode return against environment steps, one line per cell (a colour
    per control and start), every checkpoint marked (so that a cell with a single one shows)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    keys = sorted({(c["control"], c["init"]) for c in result["cells"]})
    colors = {key: f"C{i}" for i, key in enumerate(keys)}
    for cell in result["cells"]:
        key = (cell["control"], cell["init"])
        ax.plot(
            [p["env_steps"] for p in cell["curve"]],
            [p["mean_return"] for p in cell["curve"]],
            color=colors[key],
            marker="o",  # a curve of one checkpoint is a point, which a bare line would not show
            markersize=3,
            label=f"{key[0]} {key[1]} s{cell['seed']}",
        )
    ax.axhline(result["bench"]["threshold"], color="k", ls="--", lw=0.8, label="threshold")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("mean training-episode return")
    ax.set_title(f"PPO ({result['bench']['algo']}) on {task_name(result['bench']['task'])}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    with atomic_open(path, "wb") as f:
        fig.savefig(f, format="png", dpi=120)
    plt.close(fig)


def bench_cells(cfg: BenchCfg) -> list[tuple[int, str, Init]]:
    """The cells of ``cfg`` as (seed, control, start), seed by seed, so that an interrupted
    bench has the same seeds of every control."""
    order = [
        (seed, control, init)
        for control in cfg.controls
        for init in cfg.inits
        for seed in range((cfg.warm_seeds or cfg.seeds) if init == "warm" else cfg.seeds)
    ]
    return sorted(order, key=lambda cell: cell[0])


def run_bench(cfg: BenchCfg, out: str | Path, report_only: bool = False) -> dict[str, Any]:
    """Run every cell of ``cfg`` into ``out`` (those without a record), or with
    ``report_only`` none (the cells recorded so far make the report); the result (also
    written to ``out``)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cells = []
    for seed, control, init in bench_cells(cfg):
        record_path = out / "cells" / f"{cell_name(control, init, seed)}.json"
        if report_only and not record_path.is_file():
            continue
        record = run_cell(cfg, control, init, seed, out)
        cells.append({"control": control, "init": init, "seed": seed, **record})
    if not cells:
        raise FileNotFoundError(f"no bench cell recorded in {out / 'cells'}")
    rows = [row for cell in cells for row in cell["rows"]]
    result = {
        "bench": to_dict(cfg),
        "summary": summarize(rows),
        "rows": rows,
        "cells": [{k: c[k] for k in ("control", "init", "seed", "curve")} for c in cells],
        "versions": versions(),
    }
    write_json(out / "bench_rl.json", result)
    with atomic_open(out / "bench_rl.md") as f:
        f.write(format_table(result) + "\n")
    plot_curves(result, out / "learning_curves.png")
    return result
