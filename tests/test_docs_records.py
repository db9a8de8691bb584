"""The documents against the committed records: the comparison's findings, verdicts and the
numbers the OCP page quotes from ``docs/compare/results.json.gz``; the attribution bench's
cell records."""

from __future__ import annotations

import importlib.util
import json
import re
import sys
from pathlib import Path

import pytest

from parawalk.experiments.paper_comparison.report import (
    findings_markdown,
    read_results,
    setup_findings,
    verdicts_line,
)

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


@pytest.fixture(scope="module")
def results() -> dict:
    return read_results(DOCS / "compare" / "results.json.gz")


def test_the_findings_file_is_the_records(results: dict) -> None:
    found = setup_findings(results["cases"], results["robot"])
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
    """The findings (docs/ocp.md, README), the replays and the throughput (docs/env.md,
    README), the attribution bench and the MPC episodes and tick (docs/benchmark.md), the build
    (README): ``python benchmarks/docs_blocks.py`` rewrites them."""
    blocks = _docs_blocks()
    assert not blocks.differences()
    assert len(blocks.BLOCKS) == 13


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


def _valid(results: dict, **case: object) -> list[dict]:
    """The solved records whose case has these fields (``baumgarte`` true unless asked for:
    the probe of the uncorrected loops is left out)."""
    case = {"baumgarte": True, **case}
    return [
        r
        for r in results["cases"]
        if "error" not in r and all(r["case"].get(k) == v for k, v in case.items())
    ]


def test_the_numbers_the_ocp_page_quotes_are_the_records(results: dict) -> None:
    from parawalk.experiments.paper_comparison.report import _lift_ok, _loops_open

    ocp = " ".join((DOCS / "ocp.md").read_text().split())
    # the complete climbs: the paper set-up's loops, the project set-up's opened ones
    climbs = _valid(results, study="stairs", variant="complete")
    paper = max(
        r["metrics"]["closure_residual_max"] for r in climbs if r["case"]["setup"] == "paper"
    )
    assert f"keep their loops within {paper:.1e} at every height" in ocp
    opened = sorted(
        (r for r in climbs if r["case"]["setup"] == "project" and _loops_open(r)),
        key=lambda r: r["case"]["stair_height"],
    )
    residuals = ", ".join(f"{r['metrics']['closure_residual_max']:.3f}" for r in opened)
    knee = min(r["metrics"]["knee_min"] for r in opened)
    assert f"open them, to {residuals}, putting the knee at {knee:.3f} rad" in ocp
    # the speeds: where the simplified walks stop lifting, where the complete ones open
    unlifted, opens = {}, {}
    for setup in ("project", "paper"):
        speeds = _valid(results, study="speed", setup=setup)
        unlifted[setup] = min(
            r["case"]["speed"]
            for r in speeds
            if r["case"]["variant"] == "simplified" and not _lift_ok(r)
        )
        opens[setup] = min(
            r["case"]["speed"]
            for r in speeds
            if r["case"]["variant"] == "complete" and _loops_open(r)
        )
    assert (
        f"from {unlifted['project']:g} m/s in the project's set-up and from "
        f"{unlifted['paper']:g} m/s in the paper's" in ocp
    )
    assert (
        f"from {opens['project']:g} m/s in the project's set-up, from {opens['paper']:g} m/s "
        "in the paper's" in ocp
    )
    flat = [r for r in _valid(results, variant="complete") if r["case"]["study"] != "stairs"]
    assert f"up to {max(r['metrics']['closure_residual_max'] for r in flat):.3f})" in ocp
    # the paper's loops uncorrected, and its reference walk with the gains
    (probe,) = _valid(results, baumgarte=False)
    assert f"lets the loops open to {probe['metrics']['closure_residual_max']:.3f}" in ocp
    ref = _valid(results, study="reference", variant="complete", setup="paper")
    assert f"within {max(r['metrics']['closure_residual_max'] for r in ref):.1e} from every" in ocp
    # the current code's simplified reference walk
    (walk,) = _valid(
        results, study="reference", variant="simplified", setup="project", start="quasi_static"
    )
    solver = walk["solver"]
    assert f"{solver['iterations']} iterations to a cost of {solver['cost']:.3f}" in ocp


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


def _replay(name: str) -> str:
    """A replay's mean time up as the docs quote it."""
    rows = json.loads((DOCS / "bench" / "replay" / "walk.json").read_text())["rows"]
    return f"{rows[name]['duration_s']:.2f}"


def test_the_numbers_the_prose_quotes_are_the_records() -> None:
    """The records' numbers that the README, the env, benchmark and training pages and the
    CHANGELOG write in their prose (the tables beside them are generated blocks)."""
    replay = json.loads((DOCS / "bench" / "replay" / "walk.json").read_text())["rows"]
    rule, gains, complete = (
        replay["simplified"],
        replay["simplified_motor_gains"],
        replay["complete"],
    )
    tick = json.loads((DOCS / "bench" / "mpc" / "tick.json").read_text())["rows"][0]
    walk = json.loads((DOCS / "bench" / "mpc" / "walk.json").read_text())["result"]
    shipped = json.loads(
        (
            ROOT / "parawalk" / "assets" / "policies" / "battobot_complete_walk" / "evaluation.json"
        ).read_text()
    )["summary"]

    def ci(row: dict) -> str:
        low, high = row["duration_ci95_s"]
        return f"{row['duration_s']:.2f} s (95 % interval {low:.2f} to {high:.2f})"

    quotes = {
        "README.md": [
            f"stays up {ci(rule)} instead of {gains['duration_s']:.2f} s",
            f"the complete robot's {complete['duration_s']:.2f} s",
            f"an iteration over the window {tick['tick_ms']:.1f} ms",
            f"at {shipped['speed_mps']:.3f} m/s against the reference's "
            f"{shipped['reference_speed_mps']:.3f}",
        ],
        "docs/env.md": [
            f"it stayed up {gains['duration_s']:.2f} s; with the reflected gains, "
            f"{rule['duration_s']:.2f} s",
            f"stays short ({_replay('simplified_on_complete')} s)",
        ],
        "docs/benchmark.md": [
            f"from {gains['duration_s']:.2f} to {rule['duration_s']:.2f} s, as long as the "
            f"complete robot's {complete['duration_s']:.2f} s",
            f"takes {tick['tick_ms']:.1f} ms here",
            f"(calcDiff, {tick['calc_diff_ms']:.1f} ms)",
            f"state ({tick['backward_ms']:.1f} ms)",
        ],
        "docs/training.md": [
            f"at {shipped['speed_mps']:.3f} m/s against the reference's "
            f"{shipped['reference_speed_mps']:.3f} m/s",
            f"{1e3 * shipped['closure_pos_m']:.3f} mm",
            f"{shipped['peak_speed_ratio']:.2f}",
        ],
        "CHANGELOG.md": [f"{rule['duration_s']:.2f} s instead of {gains['duration_s']:.2f} s"],
    }
    assert walk["duration_s"] >= 10.0 and not walk["fell"]  # the README's "walks 10 s"
    for doc, phrases in quotes.items():
        text = " ".join((ROOT / doc).read_text().split())  # line breaks as spaces
        for phrase in phrases:
            assert phrase in text, f"{doc}: {phrase!r}"


def test_the_envelope_and_wallaby_numbers_are_the_records() -> None:
    """docs/env.md's fast walk against the envelope (task_references.md's second table) and
    docs/wallaby.md's evaluations on the new physics (the policies' evaluation.json)."""
    refs = (DOCS / "bench" / "task_references.md").read_text()
    # the second table (against the envelope) is the file's last WalkFast row
    row = [line for line in refs.splitlines() if line.startswith("| WalkFast |")][-1]
    cells = [c.strip() for c in row.strip("|").split("|")]
    simplified_speed, simplified_excess = cells[2].split()[0], cells[3].lstrip("-")
    complete_speed, complete_excess = cells[5].split()[0], cells[6].lstrip("+")
    env = " ".join((DOCS / "env.md").read_text().split())
    assert (
        f"{complete_speed} times its no-load speed and leaves the envelope by {complete_excess} N m"
        in env
    )
    assert (
        f"peaks at {simplified_speed} of its knee's no-load speed, {simplified_excess} N m inside"
        in env
    )
    wallaby = " ".join((DOCS / "wallaby.md").read_text().split())
    policies = ROOT / "parawalk" / "assets" / "policies"
    for name, speed in (("wallaby_complete_walk_slow", "0.3"), ("wallaby_complete_walk", "0.5")):
        record = json.loads((policies / name / "evaluation.json").read_text())
        episodes, summary = record["episodes"], record["summary"]
        walked = sum(e["success"] for e in episodes)
        assert f"the {speed} m/s" in wallaby and f"{walked} of {len(episodes)}" in wallaby
        assert f"{record['env_steps']:,}".replace(",", " ") in wallaby  # the best policy's steps
        assert f"at {summary['speed_mps']:.3f}" in wallaby
        assert f"{summary['reference_speed_mps']:.3f}" in wallaby
        assert f"{summary['peak_speed_ratio']:.2f}" in wallaby
        assert summary["envelope_excess_nm"] < 1e-6  # "inside the envelope"


def test_the_deployment_ablations_say_what_the_benchmark_page_says() -> None:
    """docs/benchmark.md: undoing the deployment's bound or the envelope leaves every deployed
    simplified policy's episodes as benched (to the hundredth of a second), whose motors reach
    about half their no-load speed at most; the as-benched rows are the bench's cells."""
    record = json.loads((DOCS / "bench" / "attribution" / "walk" / "deployment.json").read_text())
    rows = record["rows"]
    serial = [r for r in rows if r["control"].startswith("simplified")]
    for r in serial:
        (benched,) = [
            b
            for b in serial
            if (b["control"], b["seed"], b["condition"]) == (r["control"], r["seed"], "as_benched")
        ]
        assert abs(r["duration_s"] - benched["duration_s"]) < 0.01
        assert r["success_rate"] == benched["success_rate"]
    assert max(r["peak_speed_ratio"] for r in serial) < 0.55
    cells = DOCS / "bench" / "attribution" / "walk" / "cells"
    for r in rows:
        if r["condition"] == "as_benched":
            cell = json.loads((cells / f"{r['control']}-warm-s{r['seed']}.json").read_text())
            (on_complete,) = [c for c in cell["rows"] if c["robot"] == "complete"]
            assert r["duration_s"] == pytest.approx(on_complete["duration_s"])


def _cells(task: str) -> list[dict]:
    """Every row of the attribution bench's cell records of ``task``."""
    cells = sorted((DOCS / "bench" / "attribution" / task / "cells").glob("*.json"))
    return [row for path in cells for row in json.loads(path.read_text())["rows"]]


def test_what_the_benchmark_page_says_of_walk_fast_and_stairs_is_the_records() -> None:
    """docs/benchmark.md's words on the WalkFast and Stairs 0.08 m benches: the deployed
    simplified policies' falls, the motors' speeds, every climb, and which effects separate."""
    from parawalk.training.bench import attribution, summarize

    text = " ".join((DOCS / "benchmark.md").read_text().split())
    fast = _cells("walk_fast")
    deployed = [r for r in fast if r["control"] == "simplified" and r["robot"] == "complete"]
    tilts = sum(r["ends"].get("tilt", 0) for r in deployed)
    episodes = sum(sum(r["ends"].values()) for r in deployed)
    assert f"(`tilt`) in {tilts} of their {episodes} episodes" in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert 2 * tilts == episodes and "tip over in half of their episodes" in readme
    others = [r for r in fast if r not in deployed]
    assert all("tilt" not in r["ends"] for r in others)
    assert all(r["ends"].get("tilt", 0) >= 1 for r in deployed)  # "every seed ... at least once"
    walk = _cells("walk")

    def ends(control: str, robot: str, end: str) -> list[int]:
        rows = [r for r in walk if r["control"] == control and r["robot"] == robot]
        return sorted(r["ends"].get(end, 0) for r in rows)

    # "two seeds of three of the plain simplified policies end every episode off the path"
    assert ends("simplified", "complete", "off_path") == [0, 10, 10]
    assert ends("simplified_randomized", "complete", "time") == [10, 10, 10]  # never leave it
    assert ends("simplified_randomized", "simplified", "tilt") == [0, 9, 9]  # "two Walk seeds"
    for cells in (walk, fast):  # "none of this separates in time walked", on either walk
        effects = {e["effect"]: e for e in attribution(summarize(cells))}
        assert not effects["domain randomisation of the serial dynamics"]["duration_separated"]
        # the deployment "carries what remains of the gap in the means ... do not separate"
        deployment = effects["the deployment through the linkages (model against robot)"]
        assert deployment["duration_s_difference"] > 0 and not deployment["duration_separated"]
    own = [r for r in fast if r["control"] == "complete"]
    assert min(r["peak_speed_ratio"] for r in own) > 0.995  # "to the no-load speed"
    rest = [r for r in others if r["control"] != "complete" and r["robot"] == "complete"]
    assert f"to at most {max(r['peak_speed_ratio'] for r in rest):.2f} of it" in text
    assert all(r["success_rate"] == 1.0 for r in _cells("stairs_80mm"))  # "all of its 10"
    for task in ("walk", "walk_fast", "stairs_80mm"):
        effects = {e["effect"]: e for e in attribution(summarize(_cells(task)))}
        gap = effects["the whole gap"]
        assert not gap["duration_separated"]  # "the time walked does not separate"
        assert gap["speed_separated"] == (task == "walk_fast")  # "the fast walk, only in speed"


def test_what_the_benchmark_page_says_of_the_impedance_control_is_the_records() -> None:
    """docs/benchmark.md and the README on ``simplified_motor_gains``: its falls on both
    robots, none for the reflected rule, and the effect that separates on the simplified robot."""
    from parawalk.training.bench import attribution, summarize

    text = " ".join((DOCS / "benchmark.md").read_text().split())
    walk = _cells("walk")

    def tilts(control: str, robot: str) -> tuple[int, int]:
        rows = [r for r in walk if r["control"] == control and r["robot"] == robot]
        return sum(r["ends"].get("tilt", 0) for r in rows), sum(
            sum(r["ends"].values()) for r in rows
        )

    on_complete, on_own = (
        tilts("simplified_motor_gains", "complete"),
        tilts("simplified_motor_gains", "simplified"),
    )
    assert f"(`tilt`) in {on_complete[0]} of their {on_complete[1]} episodes" in text
    assert f"in {on_own[0]} of {on_own[1]} on their own robot" in text
    assert tilts("simplified", "complete")[0] == tilts("simplified", "simplified")[0] == 0
    own = [
        r for r in walk if r["control"] == "simplified_motor_gains" and r["robot"] == "simplified"
    ]
    assert all(r["success_rate"] == 0.0 for r in own)  # "none ... walks to the end"
    effects = {e["effect"]: e for e in attribution(summarize(walk))}
    itself = effects["the impedance rule, on the simplified robot itself"]
    assert itself["duration_separated"] and itself["speed_separated"]
    assert not effects["the impedance rule (reflected against the motors' gains)"][
        "duration_separated"
    ]


def test_what_the_env_page_says_of_one_env_is_the_record() -> None:
    """docs/env.md: the single env misses 1.25x raw ``mj_step``, the task's numpy alone being
    more than that margin, the physics and the resets adding to it."""
    text = " ".join((DOCS / "env.md").read_text().split())
    assert "the task's numpy alone is more than that margin" in text
    assert "less than a tenth of what its numpy takes on the complete robot" in text
    assert "whose physics and resets alone exceed it" in text
    record = json.loads((DOCS / "bench" / "env" / "throughput.json").read_text())
    for row in record["actuations"].values():
        assert row["env_overhead_ratio"] > 1.25
        assert row["task_ratio"] > 0.25 and row["physics_ratio"] > 1.0 and row["reset_ratio"] > 0
    derived = _docs_blocks()._benchmark("bench_env").derived
    complete, simplified = (derived(record["actuations"][a]) for a in ("complete", "simplified"))
    assert 0 < complete["task_budget_us"] < complete["task_us"] / 10
    assert simplified["task_budget_us"] < 0


def test_the_docs_name_every_field_of_the_task_and_training_configurations() -> None:
    """docs/env.md's ``TaskCfg`` paragraph and docs/training.md's tree list every field, and the
    selection's defaults are the configuration's."""
    import dataclasses

    from parawalk.envs.config import TaskCfg
    from parawalk.training.config import TrainCfg

    env = (DOCS / "env.md").read_text()
    paragraph = env.split("## The task: `TaskCfg`", 1)[1].split("\n\n", 2)[1]
    missing = [f.name for f in dataclasses.fields(TaskCfg) if f"`{f.name}`" not in paragraph]
    assert not missing, f"docs/env.md's TaskCfg paragraph misses {missing}"
    training = (DOCS / "training.md").read_text()
    tree = training.split("├── train: TrainCfg", 1)[1].split("└── env_id", 1)[0]
    words = set(re.findall(r"[a-z_]+", tree))
    missing = [f.name for f in dataclasses.fields(TrainCfg) if f.name not in words]
    assert not missing, f"docs/training.md's TrainCfg tree misses {missing}"
    text = " ".join(training.split())
    cfg = TrainCfg()
    assert f"`train.select_every` PPO iterations (default {cfg.select_every}," in text
    assert f"`select_episodes` episodes (default {cfg.select_episodes})" in text


def test_what_the_docs_say_of_the_shipped_walks_starts_and_the_old_benches_is_so() -> None:
    """docs/ocp.md: the reference walks predate the initial_guess field, the fast walks record
    the quasi-static guess, the complete slow walks the lifted one; docs/benchmark.md and
    docs/wallaby.md: the old benches' default evaluation count, and today's."""
    from parawalk.gaits.reference_gait import ReferenceGait
    from parawalk.training.bench import BenchCfg

    gaits = ROOT / "parawalk" / "assets" / "gaits"

    def start(name: str) -> str | None:
        return ReferenceGait.load(gaits / f"{name}.npz").metadata["ocp_cfg"].get("initial_guess")

    assert start("battobot_complete_walk") is None and start("battobot_simplified_walk") is None
    assert {start(f"battobot_{v}_walk_fast") for v in ("complete", "simplified")} == {
        "quasi_static"
    }
    assert start("battobot_complete_walk_slow") == start("battobot_complete_walk_slowest")
    assert start("battobot_complete_walk_slow") == "lifted"
    ocp = " ".join((DOCS / "ocp.md").read_text().split())
    assert "complete 0.1 and 0.3 m/s walks of the speed library start from the lifted guess" in ocp
    now = BenchCfg().eval_seeds
    bench = " ".join((DOCS / "benchmark.md").read_text().split())
    assert f"`--eval-seeds` was 3 by default; it is {now} now" in bench
    wallaby = " ".join((DOCS / "wallaby.md").read_text().split())
    assert f"(`--eval-seeds` was then 3 by default, it is {now} now)" in wallaby
    for folder in ("walk", "wallaby"):  # the old records were evaluated over 3 episodes
        record = json.loads((DOCS / "bench" / folder / "bench_rl.json").read_text())
        assert record["bench"]["eval_seeds"] == 3
