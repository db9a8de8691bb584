"""Whole-body MPC on the task suite: each episode's scores, and their table.

Run: ``python benchmarks/mpc_tasks.py [--out docs/bench/mpc] [--only NAME ...]``

Each episode is ``parawalk mpc`` with the arguments of :data:`EPISODES` (the default receding
horizon: 34 nodes, 0.51 s, 3 FDDP iterations a tick), its record ``<out>/<name>.json`` (the
command's ``-o``: the configuration, the scores, the versions). An episode whose record exists
is not run again, so the suite resumes; ``tasks.md`` is the table of every record there.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from parawalk.cli import main as parawalk
from parawalk.utils.io import atomic_open

#: the episodes: name -> ``parawalk mpc`` arguments
EPISODES = {
    "walk": ["--task", "Walk"],
    "walk_push_lateral": ["--task", "Walk", "--push.force", "0", "60", "0", "--push.start", "2.0"],
    "walk_push_forward": ["--task", "Walk", "--push.force", "60", "0", "0", "--push.start", "2.0"],
    "walk_trunk_mass_110": ["--task", "Walk", "--trunk-mass-scale", "1.1"],
    "walk_fast": ["--task", "WalkFast"],
    "stairs_50mm": ["--task", "Stairs"],
    "stairs_80mm": ["--task", "Stairs", "--task.stair-height", "0.08"],
    "wallaby_walk": ["--task", "Walk", "--task.robot", "wallaby"],
    # the baseline: MPC on the simplified model, through the transmission and on its own robot
    "walk_simplified_on_complete": ["--task", "Walk", "--task.actuation", "simplified"],
    "walk_simplified_on_simplified": [
        "--task",
        "Walk",
        "--task.actuation",
        "simplified",
        "--plant",
        "simplified",
    ],
    "walk_fast_simplified_on_complete": ["--task", "WalkFast", "--task.actuation", "simplified"],
    "stairs_80mm_simplified_on_complete": [
        "--task",
        "Stairs",
        "--task.stair-height",
        "0.08",
        "--task.actuation",
        "simplified",
    ],
}


def table(out: Path) -> str:
    """The Markdown table of the episodes recorded in ``out``."""
    lines = [
        "| episode | robot | model on plant | walked s | fell | speed (reference) m/s "
        "| torque / limit: peak | speed / no-load: peak | knee min rad | loop opening mm "
        "| envelope excess N m "
        "| solve ms: median, p95, max | real-time factor |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in EPISODES:
        path = out / f"{name}.json"
        if not path.is_file():
            continue
        record = json.loads(path.read_text())
        r, cfg = record["result"], record["config"]
        lines.append(
            f"| {name} | {cfg['task']['robot']} "
            f"| {cfg['task']['actuation']} on {cfg.get('plant', 'complete')} "
            f"| {r['duration_s']:.2f} "
            f"| {'yes' if r['fell'] else 'no'} "
            f"| {r['speed_mps']:.3f} ({r['reference_speed_mps']:.3f}) "
            f"| {r['peak_torque_ratio']:.2f} | {r['peak_speed_ratio']:.2f} "
            f"| {r['knee_flexion_min_rad']:.3f} | {1e3 * r['closure_pos_m']:.2f} "
            f"| {r['envelope_excess_nm']:.1e} | {r['solve_median_ms']:.0f}, "
            f"{r['solve_p95_ms']:.0f}, {r['solve_max_ms']:.0f} | {r['real_time_factor']:.3f} |"
        )
    return "\n".join(lines)


def main() -> None:
    """Run the missing episodes, then write the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/bench/mpc"))
    parser.add_argument("--only", nargs="+", choices=sorted(EPISODES), help="these episodes")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name in args.only or EPISODES:
        path = args.out / f"{name}.json"
        if not path.is_file():
            parawalk(["mpc", *EPISODES[name], "-o", str(path)])
    text = table(args.out)
    print(text)
    with atomic_open(args.out / "tasks.md") as f:
        f.write(text + "\n")


if __name__ == "__main__":
    main()
