"""What the attribution bench's policies owe to the deployment and to the motors' envelope:
its trained policies evaluated again on the complete robot with each change undone.

Run: ``python benchmarks/deployment_attribution.py [--bench docs/bench/attribution/walk]
[--episodes 10] [--json out.json]``

The bench's runs (``<bench>/runs/<control>-warm-s<seed>``, best policies) are evaluated on the
complete robot as the bench evaluates them (``parawalk.training.evaluate``: reset noise
0.02 rad, episodes seeded 0..), under four conditions:

- ``as_benched``: the bench's own evaluation, the deployed serial policies' motor residuals
  unbounded (``deployment_task``) and the motors on their torque-speed envelope;
- ``clipped``: the deployed serial policies' motor residuals clipped to +-1, the complete
  policies' own bound (the deployment before it was lifted);
- ``no_back_emf``: the complete robot's motors without their back-EMF (a temporary copy of its
  file: actuator damping 0, the servo's velocity gain the whole damping it had), so that only
  the peak torque bounds them (the physics before the envelope);
- ``clipped_no_back_emf``: both.

The complete policies are evaluated as benched and without the back-EMF (no deployment
applies to them). The third change of the new physics, the simplified robot's impedance, is
the training robot's: an evaluation cannot undo it.

Per control and condition it prints the mean over the seeds of each seed's mean time walked,
success rate and speed, with 95 % Student-t intervals across the seeds; a condition differs
from ``as_benched`` only where the intervals separate. ``--json`` writes the per-seed rows,
the table and how they were made (bench, episodes, commit, versions).
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

import parawalk  # noqa: F401  (registers the environments)
from parawalk.policies import load_policy
from parawalk.robots import ROBOTS
from parawalk.training import checkpoints as ck
from parawalk.training.evaluate import make_eval_env, run_episode, summarize
from parawalk.utils.io import write_record
from parawalk.utils.stats import interval

#: the conditions: (the deployed motor residuals' bound, the motors' back-EMF)
CONDITIONS = {
    "as_benched": (math.inf, True),
    "clipped": (1.0, True),
    "no_back_emf": (math.inf, False),
    "clipped_no_back_emf": (1.0, False),
}
#: the scores of a row, with their format
SCORES = {"duration_s": ".2f", "success_rate": ".2f", "speed_mps": ".3f"}


def without_back_emf(robot: str, out: Path) -> Path:
    """A copy of ``robot``'s complete file in ``out`` whose motors have no back-EMF: actuator
    damping 0 and the servo's velocity gain the damping the motor had in all (``kd`` or the
    back-EMF, whichever the file's motor had), so that the impedance is the same and only the
    peak torque bounds the motor."""
    spec = mujoco.MjSpec.from_file(str(ROBOTS[robot].VARIANT_FILES["complete"]))
    for act in spec.actuators:
        total = act.damping[0] - act.biasprm[2]
        act.damping[0], act.biasprm[2] = 0.0, -total
    path = out / f"{robot}_complete_no_back_emf.xml"
    path.write_text(spec.to_xml())
    return path


def evaluate_run(
    run_dir: Path, episodes: int, bound: float, work: Path
) -> dict[str, float | dict[str, int]]:
    """The summary of ``episodes`` evaluation episodes of ``run_dir``'s best policy on the
    complete robot, its deployed residuals bounded by ``bound``."""
    run = ck.load_run_config(run_dir)
    policy_path, _ = ck.policy_dir(run_dir, "best")
    policy = load_policy(policy_path)
    env = make_eval_env(run, "complete", work, 0.02, False, deployment_bound=bound)
    played = [run_episode(env, policy, seed) for seed in range(episodes)]
    env.close()
    return summarize(played)


def _control(run_dir: Path) -> tuple[str, int]:
    """(control, seed) of a bench run's folder name ``<control>-warm-s<seed>``."""
    control, _, seed = run_dir.name.rsplit("-", 2)
    return control, int(seed.removeprefix("s"))


def measure(bench: Path, episodes: int) -> list[dict[str, Any]]:
    """One row per run and condition that applies to it."""
    runs = sorted(p for p in (bench / "runs").iterdir() if (p / ck.CONFIG).is_file())
    if not runs:
        raise FileNotFoundError(f"no bench run in {bench / 'runs'}")
    robot = ck.load_run_config(runs[0]).task.robot
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        files = ROBOTS[robot].VARIANT_FILES
        shipped, edited = files["complete"], without_back_emf(robot, work)
        for run_dir in runs:
            control, seed = _control(run_dir)
            serial = ck.load_run_config(run_dir).task.actuation == "simplified"
            for condition, (bound, back_emf) in CONDITIONS.items():
                if not serial and bound != math.inf:
                    continue
                # the robot loader reads the variant's file from the robot's table
                files["complete"] = shipped if back_emf else edited
                try:
                    summary = evaluate_run(run_dir, episodes, bound, work)
                finally:
                    files["complete"] = shipped
                rows.append({"control": control, "seed": seed, "condition": condition, **summary})
                print(
                    f"{control} s{seed} {condition}: {summary['duration_s']:.2f} s, "
                    f"success {summary['success_rate']:.2f}, {summary['speed_mps']:.3f} m/s",
                    flush=True,
                )
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    """Per control and condition: the scores' means and 95 % intervals across the seeds, and
    whether the time walked separates from the control's ``as_benched``."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((r["control"], r["condition"]), []).append(r)
    lines = [
        "| control | condition | seeds | time walked (s) | success | speed (m/s) "
        "| time walked vs as benched |",
        "|---|---|---|---|---|---|---|",
    ]
    for (control, condition), group in groups.items():
        cells = []
        for key, fmt in SCORES.items():
            mean, low, high = interval([r[key] for r in group])
            if key == "success_rate":  # a share: its interval within [0, 1]
                low, high = max(low, 0.0), min(high, 1.0)
            cells.append(
                f"{mean:{fmt}}" + ("" if np.isnan(low) else f" ({low:{fmt}} to {high:{fmt}})")
            )
        base = groups[(control, "as_benched")]
        if condition == "as_benched":
            verdict = "-"
        else:
            _, blo, bhi = interval([r["duration_s"] for r in base])
            _, lo, hi = interval([r["duration_s"] for r in group])
            apart = not np.isnan(lo) and (hi < blo or lo > bhi)
            verdict = "differs" if apart else "within the intervals"
        lines.append(
            f"| {control} | {condition} | {len(group)} | " + " | ".join(cells) + f" | {verdict} |"
        )
    return "\n".join(lines)


def main() -> None:
    """Evaluate every run of the bench under every condition; print (and write) the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", type=Path, default=Path("docs/bench/attribution/walk"))
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--json", type=Path, help="also write the rows and the table here")
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error(f"--episodes must be at least 1, not {args.episodes}")
    rows = measure(args.bench, args.episodes)
    text = table(rows)
    print(text)
    if args.json:
        write_record(
            args.json, {"bench": str(args.bench), "episodes": args.episodes, "rows": rows}, text
        )


if __name__ == "__main__":
    main()
