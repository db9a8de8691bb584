"""A new user's first hour (issue 15): the failing cases, end to end through the command line.

Each case is what a user typed and what went wrong: it must now give a one-line error naming
the file or the option and what is wrong, before any long work starts, and leave what was
already written untouched.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from parawalk.cli import main
from parawalk.gaits import default_gait_path
from parawalk.utils.config import to_dict

# ----- training, policies and gait files ---------------------------------------------------------


def _toy():
    """The training tests' toy tracking task (skips without the ``train`` extra)."""
    return pytest.importorskip("test_training")


def _one_line_error(capsys: pytest.CaptureFixture, *words: str) -> str:
    """The command's error: one line, ``parawalk CMD: error: ...``, holding every word."""
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err, err
    assert err.startswith("parawalk ") and ": error: " in err, err
    for word in words:
        assert word in err, (word, err)
    return err


def _toy_run(tmp_path: Path, steps: int = 64, name: str = "run") -> Path:
    """A trained toy run (sb3, a few iterations), made through ``parawalk train``."""
    cfg = tmp_path / f"{name}.json"
    cfg.write_text(json.dumps(to_dict(_toy().tiny("sb3", steps=steps))))
    run = tmp_path / name
    assert main(["train", "--config", str(cfg), "--run-dir", str(run)]) == 0
    return run


def _snapshot(run: Path) -> dict[str, bytes]:
    """Every file of a run directory and its bytes."""
    return {str(p.relative_to(run)): p.read_bytes() for p in sorted(run.rglob("*")) if p.is_file()}


def test_resume_without_checkpoint_keeps_the_history(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 1: --resume of a run without checkpoint.pt refused; nothing is overwritten."""
    run = _toy_run(tmp_path)
    (run / "best").mkdir()
    (run / "best" / "policy.json").write_text((run / "policy.json").read_text())
    (run / "selection.csv").write_text("env_steps,duration_s\n64,1.0\n")
    (run / "checkpoint.pt").unlink()
    before = _snapshot(run)
    capsys.readouterr()
    assert main(["train", "--run-dir", str(run), "--resume"]) == 2
    _one_line_error(capsys, "checkpoint.pt", "progress.csv", "selection.csv", "best", str(run))
    assert _snapshot(run) == before


def test_resume_of_a_run_killed_in_preparation_starts_over(tmp_path: Path) -> None:
    """Item 1: a run directory with only its configuration resumes from the start."""
    toy = _toy()
    run = tmp_path / "run"
    toy.ck.init_run_dir(run, toy.tiny("sb3", steps=64))
    assert main(["train", "--run-dir", str(run), "--resume"]) == 0
    assert toy.ck.load_checkpoint(run)["num_timesteps"] >= 64


@pytest.mark.parametrize("damage", ["empty", "truncated", "text"])
def test_damaged_gait_files_are_named(
    damage: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 5: an empty, truncated or renamed text file given as a gait, refused by name."""
    shipped = default_gait_path("complete").read_bytes()
    content = {"empty": b"", "truncated": shipped[: len(shipped) // 2], "text": b"hello\n"}
    bad = tmp_path / f"{damage}.npz"
    bad.write_bytes(content[damage])
    run = tmp_path / "run"
    assert main(["train", "--task.gait", str(bad), "--run-dir", str(run)]) == 2
    err = _one_line_error(capsys, str(bad), "task.gait")
    assert "allow_pickle" not in err
    if damage == "text":
        assert "not a gait file" in err
    assert not run.exists()


@pytest.mark.parametrize(
    "name", ["best/policy.pt", "policy.pt", "policy.json", "checkpoint.pt", "normalizer.npz"]
)
@pytest.mark.parametrize("damage", ["empty", "truncated"])
def test_damaged_run_files_are_named(
    name: str, damage: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 5: a damaged file of a run, at eval, export or --resume: a one-line error naming it."""
    run = _toy_run(tmp_path)
    (run / "best").mkdir()
    for part in ("policy.pt", "policy.json"):
        (run / "best" / part).write_bytes((run / part).read_bytes())
    path = run / name
    payload = path.read_bytes()
    path.write_bytes(b"" if damage == "empty" else payload[: len(payload) // 2])
    before = _snapshot(run)
    capsys.readouterr()
    commands = {
        "best/policy.pt": [["eval", str(run), "--no-video"], ["export", str(run)]],
        "policy.pt": [["export", str(run), "--final"], ["eval", str(run), "--final"]],
        "policy.json": [["export", str(run), "--final"]],
        "checkpoint.pt": [["train", "--run-dir", str(run), "--resume", "--steps", "128"]],
        "normalizer.npz": [["train", "--run-dir", str(run), "--resume", "--steps", "128"]],
    }
    for argv in commands[name]:
        assert main(argv) == 2, argv
        _one_line_error(capsys, str(path))
    assert _snapshot(run) == before


def test_bad_options_fail_before_anything_is_written(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 6: a bad rate or reference gait fails at once and leaves no run folder behind."""
    run = tmp_path / "run"
    cases = [
        (["--train.ppo.lr", "-1"], ["lr"]),
        (["--train.warm.lr", "0"], ["lr"]),
        (["--task.gait", str(tmp_path / "missing.npz")], ["task.gait", "missing.npz"]),
        (
            ["--task.gait", str(default_gait_path("simplified"))],
            ["task.gait", "simplified", "complete"],
        ),
    ]
    for flags, words in cases:
        assert main(["train", *flags, "--run-dir", str(run)]) == 2, flags
        err = capsys.readouterr().err
        assert all(word in err for word in words), (words, err)
        assert not run.exists(), flags


def test_resume_refuses_a_bad_config(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """Item 6: a half-made run's config.json with a bad rate is refused on --resume, by name."""
    toy = _toy()
    run = tmp_path / "run"
    toy.ck.init_run_dir(run, toy.tiny("sb3", steps=64))
    options = json.loads((run / "config.json").read_text())
    options["train"]["ppo"]["lr"] = -1.0
    (run / "config.json").write_text(json.dumps(options))
    before = _snapshot(run)
    assert main(["train", "--run-dir", str(run), "--resume"]) == 2
    _one_line_error(capsys, str(run / "config.json"), "ppo.lr", "positive")
    assert _snapshot(run) == before


def test_new_run_in_a_folder_that_holds_none_or_one(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 6: an existing folder without a run is used; an existing run is one line."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "notes.txt").write_text("mine\n")
    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps(to_dict(_toy().tiny("sb3", steps=64))))
    assert main(["train", "--config", str(cfg), "--run-dir", str(run)]) == 0
    assert (run / "checkpoint.pt").is_file() and (run / "notes.txt").read_text() == "mine\n"
    before = _snapshot(run)
    capsys.readouterr()
    assert main(["train", "--config", str(cfg), "--run-dir", str(run)]) == 2
    _one_line_error(capsys, str(run), "--resume", "--run-dir")
    assert _snapshot(run) == before


def test_eval_refuses_zero_seeds(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """Item 7: ``eval --seeds 0`` is one line naming the option."""
    run = _toy_run(tmp_path)
    capsys.readouterr()
    assert main(["eval", str(run), "--seeds", "0", "--no-video"]) == 2
    _one_line_error(capsys, "seeds", "0")
    assert not (run / "eval_complete.json").exists()


def test_steps_are_whole_iterations_and_the_bar_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 7: 100 steps of 64-step iterations train 128, and the bar and a note say 128."""
    run = _toy_run(tmp_path, steps=100)
    out, err = capsys.readouterr()
    assert "128/128" in err and "100/100" not in err
    assert "100" in out and "128" in out and "2 PPO iterations" in out
    assert _toy().ck.load_checkpoint(run)["num_timesteps"] == 128


def test_bench_draws_a_one_point_curve(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Item 7: a learning curve of one point is drawn (as a marker), not an empty figure."""
    import matplotlib.pyplot as plt

    from parawalk.envs.config import TaskCfg
    from parawalk.training.bench import plot_curves
    from parawalk.utils.config import to_dict

    cell = {
        "control": "complete",
        "init": "warm",
        "seed": 0,
        "curve": [{"env_steps": 4096, "mean_return": 150.0}],
    }
    bench = {"threshold": 250.0, "algo": "rsl-rl", "task": to_dict(TaskCfg())}
    result = {"bench": bench, "cells": [cell]}
    figures = []
    monkeypatch.setattr(plt, "close", figures.append)  # keep the figure to look at it
    plot_curves(result, tmp_path / "curves.png")
    assert (tmp_path / "curves.png").is_file()
    (fig,) = figures
    fig.axes[0].get_legend().remove()  # the legend's sample line is not the curve
    fig.canvas.draw()
    image = np.asarray(fig.canvas.buffer_rgba())[..., :3] / 255
    c0 = np.array([0x1F, 0x77, 0xB4]) / 255  # matplotlib's C0, the first control's colour
    assert (np.abs(image - c0).max(axis=-1) < 0.05).sum() > 20


def _corrupt_member(src: Path, dst: Path) -> None:
    """Copy a .npz with one of its arrays' bytes flipped (the archive's directory intact)."""
    data = bytearray(src.read_bytes())
    with zipfile.ZipFile(src) as z:
        info = z.getinfo("q.npy")
    start = info.header_offset + 30 + len(info.filename) + len(info.extra)
    for k in range(start + 10, start + 10 + min(200, info.compress_size - 20)):
        data[k] ^= 0xFF
    dst.write_bytes(bytes(data))


def test_gait_with_a_damaged_array_is_named(tmp_path: Path) -> None:
    """Item 5: an archive whose directory is intact but one array damaged: GaitFileError."""
    from parawalk.gaits import GaitFileError, ReferenceGait

    bad = tmp_path / "flipped.npz"
    _corrupt_member(default_gait_path("simplified"), bad)
    with pytest.raises(GaitFileError, match="flipped.npz"):
        ReferenceGait.load(bad)


# ----- gaits, environment, play ------------------------------------------------------------------


def test_an_infeasible_gait_is_marked_then_refused_by_replay_play_and_the_env(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 4: the issue's 1.5 m/s walk is written marked, and refused until allowed."""
    import gymnasium as gym

    from parawalk.gaits import ReferenceGait
    from parawalk.gaits.feasibility import InfeasibleGaitError

    gait = tmp_path / "g.npz"
    argv = ["--variant", "simplified", "--gait.speed", "1.5", "--gait.n-steps", "2"]
    assert main(["gait", *argv, "-o", str(gait), "--quiet"]) == 1
    assert "marked infeasible: FDDP did not converge" in capsys.readouterr().out
    mark = ReferenceGait.load(gait).metadata["feasibility"]
    assert mark["feasible"] is False and any("torque" in r for r in mark["reasons"])
    assert main(["replay", str(gait)]) == 2
    _one_line_error(capsys, str(gait), "infeasible", "--task.allow-infeasible-reference")
    video = tmp_path / "play.mp4"
    assert main(["play", "--gait", str(gait), "-o", str(video)]) == 2
    _one_line_error(capsys, str(gait), "infeasible")
    assert not video.exists()
    with pytest.raises(InfeasibleGaitError, match="g.npz"):
        gym.make("parawalk/Walk-v0", actuation="simplified", gait=str(gait))
    assert main(["replay", str(gait), "--task.allow-infeasible-reference"]) == 0
    assert "simplified: fell at" in capsys.readouterr().out


@pytest.mark.parametrize(
    "name, words",
    [
        ("walk.avi", ("walk.avi", ".mp4")),
        ("a_file/walk.mp4", ("a_file/walk.mp4", "cannot write")),
        ("folder.mp4", ("folder.mp4", "is a folder")),
    ],
)
def test_play_checks_its_video_can_be_written_before_rendering(
    name: str,
    words: tuple[str, ...],
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Item 6: an output that cannot be written is refused before a frame is rendered."""
    import parawalk.envs.replay

    (tmp_path / "a_file").write_text("not a folder")
    (tmp_path / "folder.mp4").mkdir()

    def render(*args: object, **kwargs: object) -> None:
        raise AssertionError("rendered before checking the output")

    monkeypatch.setattr(parawalk.envs.replay, "replay_gait", render)
    assert main(["play", "-o", str(tmp_path / name)]) == 2
    _one_line_error(capsys, *words)
    replay = ["replay", str(default_gait_path("simplified")), "--video", str(tmp_path / name)]
    assert main(replay) == 2
    _one_line_error(capsys, *words)


def _untrained_policy(folder: Path, actuation: str) -> Path:
    """A policy of the walking task on ``actuation`` whose action is zero (the reference), as a
    run writes it."""
    torch = pytest.importorskip("torch")
    from parawalk.envs.walk_env import WalkEnv
    from parawalk.policies.networks import PolicyNet, save_policy

    env = WalkEnv(actuation=actuation)
    net = PolicyNet(env.observation_space.shape[0], env.action_space.shape[0], (8,))
    with torch.no_grad():
        net.mlp[-1].weight.zero_()
        net.mlp[-1].bias.zero_()
    save_policy(folder, net, {"robot": "battobot", "actuation": actuation, "reference": None})
    return folder


def test_play_refuses_a_policy_on_a_model_it_was_not_trained_for(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Item 7: as eval, a complete policy does not play on the simplified robot, and a simplified
    one plays on the complete robot through closed-loop inverse kinematics."""
    complete = _untrained_policy(tmp_path / "complete", "complete")
    video = tmp_path / "play.mp4"
    args = ["-o", str(video), "--width", "64", "--height", "48"]
    assert main(["play", "--policy", str(complete), "--actuation", "simplified", *args]) == 2
    _one_line_error(capsys, "--policy", "complete policy cannot play on the simplified robot")
    assert not video.exists()
    simplified = _untrained_policy(tmp_path / "simplified", "simplified")
    assert main(["play", "--policy", str(simplified), "--actuation", "complete", *args]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"policy: {simplified}\ncomplete: ") and video.is_file()
