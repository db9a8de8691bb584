"""Training machinery: each learner trains a few iterations, checkpoints, resumes and evaluates;
warm starts clone the expert; policies load safely and export to ONNX.

The learners run on a tiny tracking task with the walking environment's contract (a task
configuration as ``config``, residual action in [-1, 1] with an expert ``reference_action()``,
reward terms in ``info``, a privileged critic observation in ``info["observations"]["critic"]``),
so these tests take seconds.
"""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("stable_baselines3")
pytest.importorskip("rsl_rl")

from parawalk.envs.config import TaskCfg, TerminationCfg  # noqa: E402
from parawalk.policies import export_onnx, load_policy  # noqa: E402
from parawalk.robots import VARIANTS  # noqa: E402
from parawalk.training import checkpoints as ck  # noqa: E402
from parawalk.training.config import (  # noqa: E402
    PolicyCfg,
    PpoCfg,
    RunCfg,
    TrainCfg,
    WarmStartCfg,
    preset,
)
from parawalk.training.run import train  # noqa: E402
from parawalk.utils.config import from_dict, to_dict  # noqa: E402

TOY_ID = "parawalk-test/ToyTrack-v0"
#: the toy's task: only its horizon matters, 60 steps
TOY_TASK = TaskCfg(termination=TerminationCfg(max_episode_s=60 * TaskCfg().sim.dt))


class ToyTrack(gym.Env):
    """A PD-driven mass tracking a sine; the residual action shifts the PD target.

    A constant load makes the zero action lag the reference; the expert action is the
    feed-forward that cancels it.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}
    dt, kp, kd, scale, load, period = 0.05, 40.0, 8.0, 0.5, 6.0, 2.0

    def __init__(self, config: TaskCfg | None = None, render_mode=None):
        self.config, self.render_mode = config, render_mode
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (5,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def _ref(self, t: float) -> float:
        return 0.5 * math.sin(2 * math.pi * t / self.period)

    def _obs(self) -> np.ndarray:
        phase = 2 * math.pi * self.t / self.period
        return np.array(
            [self.x, self.v, math.sin(phase), math.cos(phase), self._ref(self.t)], dtype=np.float32
        )

    def _info(self) -> dict:
        critic = np.append(self._obs(), self.load).astype(np.float32)
        return {"observations": {"critic": critic}}

    def reference_action(self) -> np.ndarray:
        return np.array([-self.load / (self.kp * self.scale)], dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0.0
        self.x, self.v = self.np_random.normal(0.0, 0.02), 0.0
        return self._obs(), self._info()

    def step(self, action):
        target = self._ref(self.t) + self.scale * float(np.clip(action[0], -1, 1))
        acc = self.kp * (target - self.x) - self.kd * self.v + self.load
        self.v += acc * self.dt
        self.x += self.v * self.dt
        self.t += self.dt
        error = self.x - self._ref(self.t)
        tracking = math.exp(-((error / 0.1) ** 2))
        info = {**self._info(), "reward_tracking": tracking}
        return self._obs(), tracking, abs(error) > 0.4, False, info

    def render(self):
        return np.zeros((8, 8, 3), dtype=np.uint8)


if TOY_ID not in gym.registry:
    gym.register(TOY_ID, entry_point=ToyTrack, max_episode_steps=60)


def tiny(algo: str, init: str = "scratch", steps: int = 256, env_id: str = TOY_ID, **kw) -> RunCfg:
    """A run of the toy task: the ``init`` preset at a tiny budget (``kw``: TrainCfg fields)."""
    base = preset(init)
    kw.setdefault("vector_env", "sync")  # the toy task has no batched vector entry point
    train_cfg = dataclasses.replace(
        base,
        algo=algo,
        steps=steps,
        num_envs=2,
        checkpoint_every=2,
        norm_episodes=2,
        ppo=dataclasses.replace(base.ppo, n_steps=32, n_epochs=2, num_mini_batches=2),
        policy=dataclasses.replace(base.policy, hidden=(16, 16)),
        warm=WarmStartCfg(episodes=4, bc_epochs=40, critic_epochs=20, batch_size=64, lr=3e-3),
        **kw,
    )
    return RunCfg(task=TOY_TASK, train=train_cfg, env_id=env_id)


@pytest.mark.parametrize("algo", ["sb3", "rsl-rl"])
def test_train_checkpoint_resume(algo: str, tmp_path: Path) -> None:
    run = train(tiny(algo), tmp_path / "run", progress=False)
    for name in (
        "config.json",
        "versions.json",
        "seed",
        "checkpoint.pt",
        "policy.pt",
        "policy.json",
    ):
        assert (run / name).is_file(), name
    assert ck.read_progress(run)[-1]["env_steps"] >= 256  # the first run trained its budget
    assert json.loads((run / "policy.json").read_text())["env_steps"] >= 256
    assert ck.load_run_config(run) == tiny(algo)
    with pytest.raises(ValueError, match="already holds a run.*--resume"):
        train(tiny(algo), run, progress=False)

    train(run_dir=run, resume=True, steps=512, progress=False)
    curve = ck.read_progress(run)
    assert curve and curve[-1]["env_steps"] >= 512
    assert np.all(np.diff([p["env_steps"] for p in curve]) > 0)
    action = load_policy(run)(np.zeros(5, dtype=np.float32))
    assert action.shape == (1,) and -1.0 <= action[0] <= 1.0


def test_resume_after_kill_loses_at_most_one_interval(tmp_path: Path) -> None:
    """SIGKILL a training process, then resume from what it left on disk."""
    run = tmp_path / "run"
    script = (
        "import sys; sys.path.insert(0, sys.argv[1]); import test_training as t; "
        "t.train(t.tiny('rsl-rl', steps=64 * 10_000), sys.argv[2], progress=False)"
    )
    proc = subprocess.Popen([sys.executable, "-c", script, str(Path(__file__).parent), str(run)])
    try:
        deadline = time.monotonic() + 120
        while len(ck.read_progress(run)) < 3:
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.2)
    finally:
        proc.kill()
        proc.wait()
    state = ck.load_checkpoint(run)
    done = int(state["iterations"])
    assert done >= 3
    train(run_dir=run, resume=True, steps=64 * (done + 2), progress=False)
    assert ck.load_checkpoint(run)["iterations"] == done + 2
    curve = ck.read_progress(run)
    assert np.all(np.diff([p["env_steps"] for p in curve]) > 0)


def test_warm_start_clones_expert(tmp_path: Path) -> None:
    cfg = tiny("sb3", init="warm", steps=64)
    run = train(cfg, tmp_path / "warm", progress=False)
    prepare = json.loads((run / "prepare.json").read_text())
    assert prepare["bc_mse"] < 1e-2
    policy = load_policy(run)
    env = gym.make(TOY_ID)
    obs, _ = env.reset(seed=3)
    errors = []
    for _ in range(20):
        errors.append(abs(policy(obs)[0] - env.unwrapped.reference_action()[0]))
        obs, *_ = env.step(policy(obs))
    assert max(errors) < 0.1


def test_checkpoints_are_weights_only(tmp_path: Path) -> None:
    run = train(tiny("sb3", steps=64), tmp_path / "run", progress=False)
    for name in ("checkpoint.pt", "policy.pt"):
        torch.load(run / name, weights_only=True)
    with pytest.raises(FileNotFoundError, match="nothing: no such run, folder or file"):
        load_policy(tmp_path / "nothing")
    (run / "policy.json").unlink()
    with pytest.raises(FileNotFoundError, match=r"no policy at .*run: .*policy\.json is missing"):
        load_policy(run)


def test_onnx_matches_torch(tmp_path: Path) -> None:
    pytest.importorskip("onnxruntime")
    run = train(tiny("rsl-rl", steps=64), tmp_path / "run", progress=False)
    error = export_onnx(run, tmp_path / "policy.onnx")
    assert error < 1e-5
    obs = np.random.default_rng(0).normal(size=(7, 5)).astype(np.float32)
    np.testing.assert_allclose(
        load_policy(tmp_path / "policy.onnx")(obs), load_policy(run)(obs), atol=1e-5
    )


def test_cli_train_resume_export(tmp_path: Path) -> None:
    from parawalk.cli import main

    (tmp_path / "cfg.json").write_text(json.dumps(to_dict(tiny("sb3", steps=64))))
    run = tmp_path / "run"
    assert main(["train", "--config", str(tmp_path / "cfg.json"), "--run-dir", str(run)]) == 0
    assert main(["train", "--run-dir", str(run), "--resume", "--steps", "128"]) == 0
    assert ck.load_checkpoint(run)["num_timesteps"] >= 128
    assert main(["export", str(run), "-o", str(tmp_path / "p.onnx")]) == 0
    assert (tmp_path / "p.onnx").is_file()
    assert main(["export", str(run), "-o", str(tmp_path / "p.txt")]) == 2  # not an ONNX name
    assert not (tmp_path / "p.txt").exists()


def tiny_walk(steps: int, **kw) -> RunCfg:
    """A few rsl-rl iterations on the simplified walking robot (``kw``: TrainCfg fields)."""
    train_cfg = TrainCfg(
        algo="rsl-rl",
        steps=steps,
        num_envs=2,
        norm_episodes=1,
        ppo=PpoCfg(n_steps=16),
        policy=PolicyCfg(hidden=(16,)),
        **kw,
    )
    return RunCfg(task=TaskCfg(actuation="simplified"), train=train_cfg)


def test_walk_env_simplified_policy_evaluated_on_complete_robot(tmp_path: Path) -> None:
    """A simplified-model policy runs on the complete robot through closed-loop IK."""
    pytest.importorskip("parawalk.envs.walk_env")
    from parawalk.gaits.reference_gait import default_gait_path
    from parawalk.training.evaluate import evaluate

    if not default_gait_path("simplified").is_file():
        pytest.skip("no shipped simplified walk")
    run = train(tiny_walk(steps=32), tmp_path / "run", progress=False)
    result = evaluate(run, robot="complete", seeds=1, video=False)
    summary = result["summary"]
    assert result["trained_on"] == "simplified" and result["robot"] == "complete"
    assert 0.0 < summary["duration_s"] <= summary["target_duration_s"] + 1e-9
    assert summary["peak_torque_ratio"] <= 1.0 + 1e-6
    assert summary["closure_pos_m"] < 0.05
    assert 0.0 <= summary["reference_speed_mps"] < summary["nominal_speed_mps"]  # from rest
    assert sum(summary["ends"].values()) == 1
    ended = result["episodes"][0]["end"]
    assert ended in ("time", "base_height", "tilt", "off_path", "unstable")
    assert (ended == "time") == result["episodes"][0]["success"]
    record = json.loads((run / "eval_complete.json").read_text())  # says what made it
    assert record["versions"]["mujoco"] and "commit" in record


def test_best_policy_is_selected_and_evaluated(tmp_path: Path) -> None:
    pytest.importorskip("parawalk.envs.walk_env")
    from parawalk.training.evaluate import evaluate

    cfg = tiny_walk(steps=96, checkpoint_every=1, select_every=1, select_episodes=1)
    run = train(cfg, tmp_path / "run", progress=False)
    rows = (run / "selection.csv").read_text().splitlines()
    assert rows[0].startswith("env_steps,duration_s,base_error_m") and len(rows) == 1 + 3
    best = json.loads((run / "best" / "policy.json").read_text())
    walked = [float(r.split(",")[1]) for r in rows[1:]]
    assert best["selection"]["duration_s"] == pytest.approx(max(walked), abs=1e-6)
    assert best["env_steps"] in [int(r.split(",")[0]) for r in rows[1:]]
    result = evaluate(run, robot="simplified", seeds=1, video=False)
    assert result["policy"] == "best" and result["env_steps"] == best["env_steps"]
    final = evaluate(run, robot="simplified", seeds=1, video=False, which="final")
    assert final["policy"] == "final" and final["env_steps"] == 96
    with pytest.raises(ValueError, match="which"):
        evaluate(run, robot="simplified", seeds=1, video=False, which="last")
    from parawalk.cli import main

    for flags, steps in (([], best["env_steps"]), (["--final"], 96)):  # export follows eval
        assert main(["export", str(run), "-o", str(tmp_path / "p.onnx"), *flags]) == 0
        assert json.loads((tmp_path / "p.json").read_text())["env_steps"] == steps
    from parawalk.training.cli import Play

    assert Play(policy=run).policy_path() == run / "best"  # play takes the run as eval does


def test_a_resumed_run_selects_as_one_never_interrupted(tmp_path: Path) -> None:
    """The selection's schedule counts from the last selection, not from the resume: a run
    stopped before its first selection still selects; a resume cannot shorten a run."""
    pytest.importorskip("parawalk.envs.walk_env")
    cfg = tiny_walk(steps=32, checkpoint_every=1, select_every=2, select_episodes=1)
    run = train(cfg, tmp_path / "run", progress=False)  # one iteration: no selection yet
    assert not (run / "selection.csv").exists()
    train(run_dir=run, resume=True, steps=96, progress=False)
    rows = (run / "selection.csv").read_text().splitlines()[1:]
    assert [int(r.split(",")[0]) for r in rows] == [64]  # as the uninterrupted run's
    assert (run / "best" / "policy.json").is_file()
    with pytest.raises(ValueError, match="has trained 96 env steps already"):
        train(run_dir=run, resume=True, steps=32, progress=False)
    assert ck.load_run_config(run).train.steps == 96  # the refused resume wrote nothing


@pytest.mark.parametrize("algo", ["sb3", "rsl-rl"])
def test_environments_in_subprocesses(algo: str, tmp_path: Path) -> None:
    # worker processes import this module to register the toy
    cfg = tiny(algo, steps=64, vector_env="async", env_id=f"{__name__}:{TOY_ID}")
    run = train(cfg, tmp_path / "run", progress=False)
    assert ck.read_progress(run)


def _tiny_warm() -> TrainCfg:
    """The warm preset shrunk to a bench cell of a few seconds."""
    return dataclasses.replace(
        preset("warm"),
        num_envs=2,
        checkpoint_every=1,
        norm_episodes=1,
        ppo=dataclasses.replace(preset("warm").ppo, n_steps=16),
        policy=dataclasses.replace(preset("warm").policy, hidden=(16,)),
        warm=WarmStartCfg(episodes=2, bc_epochs=2, critic_epochs=2),
    )


def test_bench_table_and_curves(tmp_path: Path) -> None:
    pytest.importorskip("parawalk.envs.walk_env")
    from parawalk.training.bench import BenchCfg, format_table, run_bench

    warm = _tiny_warm()
    cfg = BenchCfg(
        steps=32, controls=("simplified",), inits=("warm",), eval_seeds=1, warm=warm, seeds=2
    )
    result = run_bench(cfg, tmp_path)
    # a simplified policy is evaluated on the complete robot (deployed) and on its own
    assert [(r["seed"], r["robot"]) for r in result["rows"]] == [
        (0, "complete"),
        (0, "simplified"),
        (1, "complete"),
        (1, "simplified"),
    ]
    row = result["rows"][0]
    assert row["control"] == "simplified" and row["init"] == "warm"
    assert 0.0 <= row["success_rate"] <= 1.0
    assert sum(row["ends"].values()) == 1
    assert row["envelope_excess_nm"] < 1e-6 and row["peak_speed_ratio"] > 0.0
    # deployed on the complete robot: the knee stays short of the four-bar's dead centre (0.307)
    assert 0.28 < row["knee_flexion_min_rad"] < 1.3
    assert 0.0 < row["knee_motor_torque_peak_nm"] <= 88.0 and row["knee_motor_speed_peak_radps"] > 0
    for name in ("bench_rl.json", "bench_rl.md", "learning_curves.png"):
        assert (tmp_path / name).is_file()
    table = format_table(result)
    assert "| simplified | warm | 0 | complete |" in table
    # the summary: per robot, the two seeds' mean and interval
    (deployed, own) = result["summary"]
    assert deployed["robot"] == "complete" and deployed["seeds"] == 2
    durations = [r["duration_s"] for r in result["rows"] if r["robot"] == "complete"]
    assert deployed["duration_s"] == pytest.approx(np.mean(durations))
    low, high = deployed["duration_s_ci95"]
    assert low <= min(durations) and high >= max(durations)
    # each cell's record resumes the bench without its run
    import shutil

    shutil.rmtree(tmp_path / "runs")
    again = run_bench(cfg, tmp_path)
    # the report of a partial bench: the recorded cells only, nothing trained
    (tmp_path / "cells" / "simplified-warm-s1.json").unlink()
    partial = run_bench(cfg, tmp_path, report_only=True)
    assert [c["seed"] for c in partial["cells"]] == [0]
    assert not (tmp_path / "runs").exists()
    for key in ("rows", "cells"):  # (as JSON: NaN, a threshold not reached, equals itself)
        assert json.dumps(again[key], sort_keys=True) == json.dumps(result[key], sort_keys=True)
    # a cell recorded with other settings is not taken for one of these
    record = json.loads((tmp_path / "cells" / "simplified-warm-s0.json").read_text())
    assert record["settings"]["steps"] == 32 and record["commit"]
    with pytest.raises(ValueError, match=r"other settings: steps 32 \(now 64\).*another --out"):
        run_bench(dataclasses.replace(cfg, steps=64), tmp_path, report_only=True)


def test_bench_intervals_and_contrasts() -> None:
    from parawalk.training.bench import separated, summarize
    from parawalk.utils.stats import interval

    mean, low, high = interval([1.0, 2.0, 3.0])
    # t(0.975, 2) = 4.303, s = 1, n = 3
    assert (mean, high - mean) == pytest.approx((2.0, 4.303 / np.sqrt(3)), abs=1e-3)
    mean, low, high = interval([2.5])
    assert mean == 2.5 and np.isnan(low) and np.isnan(high)  # one seed: no interval

    def row(control: str, seed: int, duration: float) -> dict:
        return {
            "control": control,
            "init": "warm",
            "robot": "complete",
            "seed": seed,
            "duration_s": duration,
            "success_rate": float(duration >= 10.0),
            "speed_mps": 0.05 * duration,
        }

    rows = [row("complete", k, 10.0) for k in range(3)]
    rows += [row("simplified", k, d) for k, d in enumerate((3.0, 3.5, 4.0))]
    rows += [row("complete_on_simplified_reference", k, d) for k, d in enumerate((2.0, 10.0, 6))]
    summary = {g["control"]: g for g in summarize(rows)}
    assert summary["simplified"]["contrast_with_complete"]  # 3.5 +- 1.2 against 10 +- 0
    # one seed each: no interval, no contrast however far apart
    one = summarize([row("complete", 0, 10.0), row("simplified", 0, 3.0)])
    assert not any(g["contrast_with_complete"] for g in one)
    assert not summary["complete_on_simplified_reference"]["contrast_with_complete"]
    assert separated(summary["simplified"], summary["complete"])


def test_bench_attribution_pairs_the_controls() -> None:
    from parawalk.training.bench import attribution, attribution_table, summarize

    def row(control: str, robot: str, seed: int, duration: float) -> dict:
        return {
            "control": control,
            "init": "warm",
            "robot": robot,
            "seed": seed,
            "duration_s": duration,
            "success_rate": float(duration >= 10.0),
            "speed_mps": 0.05 * duration,
        }

    rows = [row("complete", "complete", k, 10.0) for k in range(3)]
    rows += [row("simplified", "complete", k, d) for k, d in enumerate((3.0, 3.5, 4.0))]
    rows += [row("simplified", "simplified", k, d) for k, d in enumerate((2.0, 10.0, 6.0))]
    effects = {e["effect"]: e for e in attribution(summarize(rows))}
    # only the effects whose two sides were benched
    assert set(effects) == {
        "the whole gap",
        "the deployment through the linkages (model against robot)",
    }
    gap = effects["the whole gap"]
    assert gap["duration_s_difference"] == pytest.approx(6.5)
    assert gap["duration_separated"] and gap["seeds"] == [3, 3]
    deployment = effects["the deployment through the linkages (model against robot)"]
    assert deployment["duration_s_difference"] == pytest.approx(2.5)
    assert not deployment["duration_separated"]  # 6 +- 9.9 against 3.5 +- 1.2
    table = attribution_table(list(effects.values()))
    assert "| +6.50 | yes |" in table and "| +2.50 | no |" in table


def test_bench_controls_are_validated() -> None:
    from parawalk.training.bench import BenchCfg

    with pytest.raises(ValueError, match="unknown bench controls"):
        BenchCfg(controls=("serial",))


def test_bench_control_runs(tmp_path: Path) -> None:
    """The reference and randomisation of each control reach its run's task."""
    from parawalk.training.bench import CONTROL_RANDOMIZATION, BenchCfg

    cfg = BenchCfg()
    reference = cfg.cell("complete_on_simplified_reference", "warm", 0, tmp_path).task
    assert reference.actuation == "complete" and reference.gait.endswith("_as_complete.npz")
    assert Path(reference.gait).is_file()
    randomized = cfg.cell("simplified_randomized", "warm", 0, tmp_path).task
    assert randomized.actuation == "simplified"
    assert randomized.randomization == CONTROL_RANDOMIZATION
    assert randomized.randomization.max_latency_steps == 4


@pytest.mark.parametrize("task", ["WalkCommand", "Stairs"])
def test_bench_runs_each_demanding_task(task: str, tmp_path: Path) -> None:
    """A tiny bench cell of the commanded walk and of the stairs, evaluated on the complete robot
    through the converted references (the speed library's four walks, the climb)."""
    from parawalk.envs import TASKS
    from parawalk.training.bench import BenchCfg, format_table, run_bench, task_name

    warm = _tiny_warm()
    cfg = BenchCfg(
        steps=32,
        controls=("simplified",),
        inits=("warm",),
        eval_seeds=2,
        warm=warm,
        task=TASKS[task].config,
    )
    result = run_bench(cfg, tmp_path)
    row = result["rows"][0]
    assert row["robot"] == "complete"
    assert task_name(result["bench"]["task"]) == task
    if task == "WalkCommand":  # two episodes, two commands drawn from their seeds
        assert 0.1 <= row["nominal_speed_mps"] <= 0.7
        converted = sorted(p.name for p in (tmp_path / "runs").rglob("*_as_complete.npz"))
        assert len(converted) == 4
    else:  # the converted climb keeps its stairs: the reference rises while the episode lasts
        assert row["reference_climb_m"] > 0.0
    assert np.isfinite(row["speed_error_rms_mps"]) and row["closure_pos_m"] < 1e-3
    assert "| simplified | warm | 0 |" in format_table(result)


def test_presets_hold_each_starts_step_size() -> None:
    from parawalk.training.rsl_rl_runner import rsl_rl_config

    scratch, warm = preset("scratch"), preset("warm")
    assert scratch == TrainCfg() and (scratch.init, warm.init) == ("scratch", "warm")
    assert (scratch.ppo.lr, scratch.ppo.critic_lr, scratch.ppo.desired_kl) == (3e-4, None, 0.01)
    assert (warm.ppo.lr, warm.ppo.critic_lr, warm.ppo.desired_kl) == (1e-5, 1e-3, 0.002)
    assert (scratch.policy.init_log_std, warm.policy.init_log_std) == (-0.5, -2.0)
    algorithm = rsl_rl_config(RunCfg(train=warm), False)["algorithm"]
    assert (algorithm["learning_rate"], algorithm["desired_kl"]) == (1e-5, 0.002)
    assert algorithm["critic_learning_rate"] == 1e-3
    fixed = dataclasses.replace(warm, ppo=dataclasses.replace(warm.ppo, desired_kl=None))
    assert rsl_rl_config(RunCfg(train=fixed), False)["algorithm"]["schedule"] == "fixed"
    with pytest.raises(ValueError, match="init must be one of"):
        preset("cold")


def _tensors_equal(a: object, b: object) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_tensors_equal(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(_tensors_equal(x, y) for x, y in zip(a, b, strict=True))
    return bool(torch.equal(a, b)) if isinstance(a, torch.Tensor) else a == b


@pytest.mark.parametrize("algo", ["sb3", "rsl-rl"])
def test_run_config_file_rebuilds_the_same_env_and_learner(algo: str, tmp_path: Path) -> None:
    """config.json holds the whole run: read back, it makes the same environment and learner."""
    pytest.importorskip("parawalk.envs.walk_env")
    from parawalk.envs import rewards
    from parawalk.envs.config import RandomizationCfg
    from parawalk.envs.rewards import RewardsCfg, RewardTermCfg
    from parawalk.training.envs import ObsNormalizer, make_env
    from parawalk.training.run import make_learner

    task = TaskCfg(
        actuation="simplified",
        gait="standing",
        action_scale=0.2,
        reset_noise_scale=0.01,
        rewards=RewardsCfg(com=RewardTermCfg(rewards.com, "imitation", 0.2, 0.1)),
        termination=TerminationCfg(max_episode_s=2.0, reset_at_start_prob=0.5),
        randomization=RandomizationCfg(enabled=True, obs_noise_scale=0.5),
    )
    warm = preset("warm")
    train_cfg = dataclasses.replace(
        warm,
        algo=algo,
        seed=3,
        num_envs=2,
        select_variant="simplified",
        ppo=dataclasses.replace(warm.ppo, n_steps=8, gamma=0.98, reward_scale=0.2),
        policy=PolicyCfg(hidden=(8,), activation="tanh", init_log_std=-1.0),
        warm=WarmStartCfg(episodes=3),
    )
    run = RunCfg(task=task, train=train_cfg)
    ck.init_run_dir(tmp_path / "run", run)
    back = ck.load_run_config(tmp_path / "run")
    assert back == run
    assert from_dict(RunCfg, json.loads(json.dumps(to_dict(run)))) == run
    robot = json.loads((tmp_path / "run" / ck.ROBOT).read_text())
    assert robot["name"] == task.robot and robot["linkages"]

    def first_observations(cfg: RunCfg) -> np.ndarray:
        env = make_env(cfg)
        obs, info = env.reset(seed=5)
        steps = [obs, info["observations"]["critic"]]
        for _ in range(3):
            obs, _, _, _, info = env.step(np.full(env.action_space.shape, 0.3, np.float32))
            steps += [obs, info["observations"]["critic"]]
        env.close()
        return np.concatenate(steps)

    np.testing.assert_array_equal(first_observations(back), first_observations(run))
    env = make_env(run)
    obs, info = env.reset(seed=0)
    env.close()
    critic = info["observations"]["critic"]
    norms = (
        ObsNormalizer(np.zeros_like(obs), np.ones_like(obs)),
        ObsNormalizer(np.zeros_like(critic), np.ones_like(critic)),
    )
    states = []
    for cfg, where in ((run, "a"), (back, "b")):
        (tmp_path / where).mkdir()
        torch.manual_seed(cfg.train.seed)
        learner = make_learner(cfg, tmp_path / where, norms)
        states.append(learner.state())
        learner.close()
    assert _tensors_equal(*states)


def test_selection_walks_the_deployment_robot(tmp_path: Path) -> None:
    """A simplified run is selected on the complete robot unless told otherwise."""
    pytest.importorskip("parawalk.envs.walk_env")
    from parawalk.training.evaluate import PolicySelector

    for robot in VARIANTS:
        selector = PolicySelector(tiny_walk(steps=16, select_variant=robot), tmp_path, episodes=1)
        assert selector.env.unwrapped.cfg.actuation == robot
        selector.close()
    with pytest.raises(ValueError, match="cannot be selected on"):
        RunCfg(task=TaskCfg(actuation="complete"), train=TrainCfg(select_variant="simplified"))


def test_rsl_rl_critic_keeps_its_own_learning_rate(tmp_path: Path) -> None:
    """With ``ppo.critic_lr`` the critic's Adam rate stays fixed under the adaptive schedule."""
    cfg = tiny("rsl-rl", init="warm")
    assert cfg.train.ppo.critic_lr == 1e-3
    run = train(cfg, tmp_path / "run", progress=False)
    actor, critic = ck.load_checkpoint(run)["optimizer_state_dict"]["param_groups"]
    assert critic["lr"] == 1e-3 and critic["fixed_lr"] == 1e-3
    assert 1e-5 <= actor["lr"] <= 1e-2 and actor["lr"] != 1e-3  # rsl-rl's adaptive rate
    train(run_dir=run, resume=True, steps=512, progress=False)  # both groups load back
    assert ck.load_checkpoint(run)["optimizer_state_dict"]["param_groups"][1]["lr"] == 1e-3
    options = json.loads((run / "config.json").read_text())
    options["train"]["ppo"]["critic_lr"] = None
    (run / "config.json").write_text(json.dumps(options))
    with pytest.raises(ValueError, match="critic had its own learning rate"):
        train(run_dir=run, resume=True, steps=768, progress=False)


@pytest.mark.parametrize(
    ("section", "field", "value"),
    [
        ("ppo", "lr", -1.0),
        ("ppo", "critic_lr", 0.0),
        ("ppo", "desired_kl", -0.01),
        ("ppo", "gamma", 1.5),
        ("ppo", "gae_lambda", -0.1),
        ("ppo", "clip_range", 0.0),
        ("ppo", "entropy_coef", -1.0),
        ("ppo", "n_steps", 0),
        ("policy", "hidden", (16, 0)),
        ("policy", "hidden", ()),
        ("warm", "lr", 0.0),
        ("warm", "episodes", 0),
        ("warm", "batch_size", 0),
        ("warm", "action_noise", -0.1),
        ("train", "norm_episodes", 0),
        ("train", "select_every", -1),
        ("ppo", "lr", float("nan")),
    ],
)
def test_every_rate_and_size_is_checked(section: str, field: str, value: object) -> None:
    """A bad rate or size is refused when the configuration is made, naming the field."""
    classes = {"ppo": PpoCfg, "policy": PolicyCfg, "warm": WarmStartCfg, "train": TrainCfg}
    with pytest.raises(ValueError, match=rf"{section}\.{field}"):
        classes[section](**{field: value})


def test_rejected_runs_write_nothing(tmp_path: Path) -> None:
    """A run refused by its directory or its task leaves the directory as it was."""
    run = tmp_path / "run"
    bad = dataclasses.replace(tiny("sb3"), task=dataclasses.replace(TOY_TASK, gait="no.npz"))
    with pytest.raises(FileNotFoundError, match="task.gait: gait file not found: no.npz"):
        train(bad, run, progress=False)
    assert not run.exists()
    (tmp_path / "file").write_text("")
    with pytest.raises(ValueError, match="is a file"):
        train(tiny("sb3"), tmp_path / "file", progress=False)
    run = train(tiny("sb3", steps=64), run, progress=False)
    (run / ck.CONFIG).unlink()  # the files of a run without its configuration
    with pytest.raises(ValueError, match="holds the files of a run.*checkpoint.pt"):
        train(tiny("sb3", steps=64), run, progress=False)


@pytest.mark.skipif(torch.cuda.is_available(), reason="a CUDA device is there to use")
def test_a_device_torch_cannot_use_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    with pytest.raises(ValueError, match="train.device 'cuda': torch .* cannot use it"):
        train(tiny("rsl-rl", device="cuda"), run_dir, progress=False)
    assert not run_dir.exists()
