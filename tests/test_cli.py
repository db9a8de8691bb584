"""The generated command line: every command, presets, configuration files, errors."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from parawalk.cli import commands, main, parse
from parawalk.envs.config import TaskCfg
from parawalk.ocp import OcpCfg
from parawalk.training.config import PRESETS, RunCfg
from parawalk.utils.config import save, to_dict


@pytest.mark.parametrize("name", sorted(commands()))
def test_every_command_has_help_with_defaults(name: str, capsys: pytest.CaptureFixture) -> None:
    assert main([name, "--help"]) == 0
    text = capsys.readouterr().out
    assert f"parawalk {name}" in text and "default" in text
    assert "fixed to:" not in text  # a field that holds code is not an option


def test_the_top_level_help_gives_each_command_a_whole_sentence(
    capsys: pytest.CaptureFixture,
) -> None:
    assert main(["--help"]) == 0
    rows = [line.split(None, 1) for line in capsys.readouterr().out.splitlines()]
    summaries = {row[0]: row[1] for row in rows if len(row) == 2 and row[0] in commands()}
    assert set(summaries) == set(commands())
    assert all(summary.endswith(".") for summary in summaries.values()), summaries


def test_top_level_usage_version_and_unknown_command(capsys: pytest.CaptureFixture) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in commands())
    assert main([]) == 2
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("parawalk ")
    assert main(["fly"]) == 2
    assert "unknown command 'fly'" in capsys.readouterr().err


def test_python_dash_m_runs_the_same_command_line() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "parawalk", "--version"], capture_output=True, text=True
    )
    assert proc.returncode == 0 and proc.stdout.startswith("parawalk ")


def test_train_options_follow_the_configuration_tree() -> None:
    cmd = parse("train", ["--task.actuation", "simplified", "--train.ppo.lr", "1e-4"])
    assert cmd.cfg.task.actuation == "simplified" and cmd.cfg.train.ppo.lr == 1e-4
    scratch = PRESETS["scratch"]
    assert cmd.cfg.train == replace(scratch, ppo=replace(scratch.ppo, lr=1e-4))
    assert parse("train", []).cfg == RunCfg()  # the defaults are the configuration's own


def test_train_preset_and_config_file(tmp_path: Path) -> None:
    warm = parse("train", ["--preset", "warm", "--train.seed", "3"])
    assert warm.cfg.train == replace(PRESETS["warm"], seed=3)
    run = RunCfg(task=TaskCfg(action_scale=0.1), train=PRESETS["warm"])
    path = save(run, tmp_path / "config.json")
    again = parse("train", ["--config", str(path), "--train.steps", "4096"])
    assert again.cfg.task == run.task and again.cfg.train.steps == 4096
    assert again.cfg.train.ppo == run.train.ppo
    with pytest.raises(ValueError, match="presets of train: scratch, warm"):
        parse("train", ["--preset", "lukewarm"])


def test_a_registered_task_by_name_then_its_fields(capsys: pytest.CaptureFixture) -> None:
    """``--task NAME`` puts the task's configuration in the command's, under a preset too, and
    the ``--task.*`` options override its fields."""
    from parawalk.envs import TASKS

    bench = parse("bench", ["rl", "--task", "WalkCommand", "--task.actuation", "simplified"])
    assert bench.cfg.task == replace(TASKS["WalkCommand"].config, actuation="simplified")
    train = parse("train", ["--preset", "warm", "--task", "Stairs", "--task.stair-height", "0.02"])
    assert train.cfg.train == PRESETS["warm"]
    assert train.cfg.task == replace(TASKS["Stairs"].config, stair_height=0.02)
    assert parse("replay", ["--task", "WalkFast", "g.npz"]).cfg == TASKS["WalkFast"].config
    assert main(["train", "--task", "Run"]) == 2
    err = capsys.readouterr().err
    assert "unknown task" in err and "Walk, WalkFast, WalkCommand, Stairs" in err
    assert main(["model", "--task", "Walk"]) == 2
    assert "takes no --task" in capsys.readouterr().err


def test_gait_warm_start_of_another_length_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from parawalk.gaits.reference_gait import default_gait_path

    out = tmp_path / "g.npz"
    walk = default_gait_path("simplified")
    argv = ["gait", "--variant", "simplified", "--gait.n-steps", "2", "--quiet", "-o", str(out)]
    assert main([*argv, "--warm-start", str(walk)]) == 2
    err = capsys.readouterr().err
    assert "--warm-start" in err and "242 nodes" in err and not out.exists()


def test_a_config_file_that_does_not_fit_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    path = tmp_path / "cfg.json"
    path.write_text(json.dumps({**to_dict(OcpCfg()), "max_iterz": 3}))
    assert main(["gait", "--config", str(path), "-o", str(tmp_path / "g.npz")]) == 2
    err = capsys.readouterr().err
    assert "max_iterz" in err and "cfg.json" in err
    assert main(["model", "--config", str(path)]) == 2
    assert "takes no --config" in capsys.readouterr().err


def test_gait_config_file_then_options(tmp_path: Path) -> None:
    cfg = OcpCfg(variant="simplified", max_iter=3)
    path = save(cfg, tmp_path / "ocp.json")
    cmd = parse("gait", ["--config", str(path), "--gait.speed", "0.3", "-o", "g.npz"])
    assert cmd.cfg.variant == "simplified" and cmd.cfg.max_iter == 3
    assert cmd.cfg.gait.speed == 0.3 and cmd.output == Path("g.npz")


def test_bad_option_value_is_a_usage_error(capsys: pytest.CaptureFixture) -> None:
    assert main(["train", "--train.algo", "dqn"]) == 2
    assert "dqn" in capsys.readouterr().err


def test_rendering_from_python_needs_no_mujoco_gl() -> None:
    """Without a display and without MUJOCO_GL, importing parawalk picks an off-screen back-end
    before MuJoCo is imported, as the command line does."""
    import ctypes.util
    import os

    if not (ctypes.util.find_library("EGL") or ctypes.util.find_library("OSMesa")):
        pytest.skip("no off-screen OpenGL library on this machine")
    unset = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")
    env = {k: v for k, v in os.environ.items() if k not in unset}
    script = (
        "import parawalk, gymnasium as gym\n"
        "env = gym.make('parawalk/Walk-v0', render_mode='rgb_array', width=64, height=48)\n"
        "env.reset(seed=0)\n"
        "print(env.render().shape)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "(48, 64, 3)"


def test_a_refused_value_is_one_line_naming_it(capsys: pytest.CaptureFixture) -> None:
    assert main(["train", "--train.ppo.lr", "-1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "parawalk train: error: ppo.lr must be positive and finite, not -1.0"
    assert main(["gait", "--gait.speed", "9", "-o", "never.npz"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("parawalk gait: error: commanded speed 9.0") and "\n" not in err
    assert not Path("never.npz").exists()


def test_the_demo_steps_are_valid_commands(tmp_path: Path) -> None:
    """Every step of ``parawalk demo`` parses (a renamed option would fail here, not minutes
    into the demo); the demo ends on the shipped policy walking."""
    from parawalk.demo import Demo

    steps = Demo(out=tmp_path).steps()
    for argv in steps:
        parse(argv[0], argv[1:])
    assert [argv[0] for argv in steps] == ["model", "compare", "play"]


def test_the_license_is_the_one_the_package_declares() -> None:
    import tomllib

    root = Path(__file__).resolve().parents[1]
    declared = tomllib.loads((root / "pyproject.toml").read_text())["project"]["license"]["text"]
    assert declared == "BSD-3-Clause"
    assert (root / "LICENSE").read_text().startswith("BSD 3-Clause License")
    assert "## [" in (root / "CHANGELOG.md").read_text()


def test_the_command_line_needs_no_torch() -> None:
    """Torch and the learners come with the ``train`` extra: without them every command is still
    listed (the training ones import torch only when they run)."""
    script = (
        "import sys\n"
        "sys.modules['torch'] = None  # as if the train extra were not installed\n"
        "from parawalk.cli import main\n"
        "sys.exit(main(['--help']))\n"
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    for name in ("gait", "play", "train", "bench", "compare"):
        assert f"  {name} " in proc.stdout
