"""Run directories and crash-safe checkpoints.

A run directory holds::

    config.json     the RunCfg: task and learner (``--resume`` reads it back)
    robot.json      the robot's spec (RobotCfg), for the record
    versions.json   versions of Python and of the libraries that shape the result
    seed            the seed, alone, for scripts
    normalizer.npz  the frozen observation normalisation (see parawalk.training.envs)
    checkpoint.pt   learner state: networks, optimiser, counters (tensors and numbers only)
    policy.pt/.json the deployable actor (see parawalk.policies)
    progress.csv    one line per checkpoint: env steps, wall time, mean episode return and length
    selection.csv   scores of the policies evaluated by the selection; best/ the best of them
    tb/             TensorBoard logs

Every file is written to a temporary name in the same directory and then renamed, so a run killed
at any moment leaves the previous complete version, and ``--resume`` loses at most one checkpoint
interval. Checkpoints hold only tensors, numbers and strings and are read with
``torch.load(weights_only=True)``: no pickled code is ever executed when loading.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from parawalk.robots import robot_cfg
from parawalk.training.config import RunCfg
from parawalk.utils import config
from parawalk.utils.io import atomic_open, versions, write_json

CHECKPOINT = "checkpoint.pt"
#: scores of the policies the selection evaluated during training
SELECTION = "selection.csv"
#: sub-directory of a run holding the best policy kept by the selection during training
BEST = "best"
CONFIG = "config.json"
ROBOT = "robot.json"
PROGRESS = "progress.csv"
PROGRESS_HEADER = "env_steps,wall_time_s,mean_return,mean_length\n"
POLICIES = ("best", "final")


def policy_dir(run_dir: str | Path, which: str = "best") -> tuple[Path, str]:
    """Where a run's ``which`` policy is, and which one it is (``"best"`` or ``"final"``).

    ``"best"`` is the policy kept by the selection during training (``<run>/best``), or the final
    one when the run kept none (selection off, or stopped before its first selection).
    """
    if which not in POLICIES:
        raise ValueError(f"which must be one of {', '.join(POLICIES)}, not {which!r}")
    run_dir = Path(run_dir)
    if which == "best" and (run_dir / BEST / "policy.pt").is_file():
        return run_dir / BEST, "best"
    return run_dir, "final"


def chosen_policy(path: str | Path, which: str = "best") -> tuple[Path, str]:
    """The policy ``path`` names, and which one it is: of a run directory (one with a
    ``config.json``), its ``which`` policy (:func:`policy_dir`); else ``path`` itself,
    ``"given"`` (a policy folder or file)."""
    path = Path(path)
    if (path / CONFIG).is_file():
        return policy_dir(path, which)
    return path, "given"


def check_new_run_dir(run_dir: str | Path) -> None:
    """Refuse to start a new run where one is: ``run_dir`` may be missing or a folder without
    a run (no ``config.json``, checkpoint or training history; files of its own are kept).

    Raises:
        ValueError: ``run_dir`` is a file, or already holds a run (resume it or choose
            another directory) or the files of one.
    """
    run_dir = Path(run_dir)
    if run_dir.exists() and not run_dir.is_dir():
        raise ValueError(f"--run-dir {run_dir} is a file, not a directory")
    if (run_dir / CONFIG).exists():
        raise ValueError(
            f"{run_dir} already holds a run ({CONFIG}): continue it with --resume, or give "
            "another --run-dir"
        )
    found = [CHECKPOINT] if (run_dir / CHECKPOINT).exists() else []
    found += history(run_dir)
    if found:
        raise ValueError(
            f"{run_dir} holds the files of a run ({', '.join(found)}) but no {CONFIG}: a new "
            "run would overwrite them; give another --run-dir"
        )


def init_run_dir(run_dir: str | Path, run: RunCfg) -> Path:
    """Create a fresh run directory with its config, its robot's spec, versions and seed.

    Raises:
        ValueError: the directory already holds a run (see :func:`check_new_run_dir`).
    """
    run_dir = Path(run_dir)
    check_new_run_dir(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    save_run_config(run_dir, run)
    config.save(robot_cfg(run.task.robot), run_dir / ROBOT)
    write_json(run_dir / "versions.json", versions())
    with atomic_open(run_dir / "seed") as f:
        f.write(f"{run.train.seed}\n")
    with atomic_open(run_dir / PROGRESS) as f:
        f.write(PROGRESS_HEADER)
    return run_dir


def history(run_dir: str | Path) -> list[str]:
    """What a run directory holds of its training beyond the start: learning-curve points,
    selection scores, a best policy, a policy trained past step 0 (each as a few words).

    A run killed during its preparation or before its first checkpoint has none of them.
    """
    run_dir = Path(run_dir)
    found = []
    points = read_progress(run_dir) if (run_dir / PROGRESS).is_file() else []
    if points:
        found.append(f"{PROGRESS} ({len(points)} points, to {points[-1]['env_steps']:.0f} steps)")
    if (run_dir / SELECTION).exists():
        found.append(SELECTION)
    if (run_dir / BEST).exists():
        found.append(f"{BEST}/")
    meta = run_dir / "policy.json"
    if meta.is_file():
        try:
            trained = json.loads(meta.read_text()).get("env_steps", 1) > 0
        except (json.JSONDecodeError, AttributeError, TypeError):
            trained = True  # unreadable: count it, never overwrite what cannot be checked
        if trained:
            found.append("policy.pt")
    return found


def check_resumable(run_dir: str | Path) -> None:
    """Refuse to resume a run without ``checkpoint.pt`` whose training left a history: resuming
    would train again from step 0 and overwrite it. With the configuration alone (a run killed
    during its preparation) resuming starts the run over, which loses nothing.

    Raises:
        ValueError: no checkpoint but a history (the message names what is there).
    """
    run_dir = Path(run_dir)
    found = [] if (run_dir / CHECKPOINT).is_file() else history(run_dir)
    if found:
        raise ValueError(
            f"{run_dir} has no {CHECKPOINT} to resume from but holds the history of a training "
            f"({', '.join(found)}), which resuming from step 0 would overwrite: restore "
            f"{CHECKPOINT}, or start a new run from its configuration (--config "
            f"{run_dir / CONFIG} --run-dir another)"
        )


def save_run_config(run_dir: str | Path, run: RunCfg) -> None:
    """Write the run's configuration tree to ``<run>/config.json`` (atomically)."""
    config.save(run, Path(run_dir) / CONFIG)


def load_run_config(run_dir: str | Path) -> RunCfg:
    """The configuration tree a run was started with (``ValueError`` naming the file if it is
    not one, e.g. written by an older version)."""
    path = Path(run_dir) / CONFIG
    if not path.is_file():
        raise FileNotFoundError(f"no run in {run_dir} (missing {CONFIG})")
    return config.load(RunCfg, path)


def save_checkpoint(run_dir: str | Path, state: dict[str, Any]) -> None:
    """Atomically write the learner state (tensors, numbers and strings only)."""
    import torch

    with atomic_open(Path(run_dir) / CHECKPOINT, "wb") as f:
        torch.save(state, f)


def load_checkpoint(path: str | Path, device: str = "cpu") -> dict[str, Any]:
    """Read a checkpoint without unpickling code (``weights_only=True``).

    Raises:
        FileNotFoundError: no checkpoint there.
        ValueError: an empty or damaged checkpoint (the message names the file).
    """
    from parawalk.policies.networks import load_tensors

    path = Path(path)
    if path.is_dir():
        path = path / CHECKPOINT
    state = load_tensors(path, "checkpoint", device)
    if not isinstance(state, dict):
        raise ValueError(f"{path}: not a checkpoint (no learner state)")
    return state


def append_progress(
    run_dir: str | Path, env_steps: int, wall_time: float, mean_return: float, mean_length: float
) -> None:
    """Append one learning-curve point to ``progress.csv`` (see :func:`append_csv`)."""
    row = {
        "env_steps": env_steps,
        "wall_time_s": wall_time,
        "mean_return": mean_return,
        "mean_length": mean_length,
    }
    append_csv(Path(run_dir) / PROGRESS, row)


def append_csv(path: str | Path, row: dict[str, float]) -> None:
    """Append ``row`` (its first key being ``env_steps``) to a CSV file, rewriting it atomically.

    Rows at or beyond its ``env_steps`` (left by an interrupted run that is resumed from an
    earlier checkpoint) are dropped first, so the file stays monotonic.
    """
    path = Path(path)
    lines = path.read_text().splitlines(keepends=True)[1:] if path.exists() else []
    kept = [line for line in lines if int(line.split(",")[0]) < row["env_steps"]]
    with atomic_open(path) as f:
        f.write(",".join(row) + "\n")
        f.writelines(kept)
        f.write(",".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in row.values()))
        f.write("\n")


def last_selection(run_dir: str | Path) -> int:
    """The env steps of a run's last selection (``selection.csv``'s last row), 0 before its
    first: a resumed run selects on the same schedule as one never interrupted."""
    path = Path(run_dir) / SELECTION
    rows = path.read_text().splitlines()[1:] if path.is_file() else []
    return int(rows[-1].split(",")[0]) if rows else 0


def read_progress(run_dir: str | Path) -> list[dict[str, float]]:
    """The learning curve of a run, one dict per checkpoint."""
    path = Path(run_dir) / PROGRESS
    if not path.exists():
        return []
    rows = path.read_text().splitlines()
    keys = rows[0].split(",")
    return [dict(zip(keys, map(float, row.split(",")), strict=True)) for row in rows[1:]]
