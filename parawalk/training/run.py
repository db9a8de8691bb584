"""One training run, whichever the learner: preparation, warm start, checkpoints, resume.

:func:`train` is what ``parawalk train`` calls. It

1. creates the run directory (the whole :class:`~parawalk.training.config.RunCfg`, the robot's
   spec, versions, seed) or, with ``resume``, reads it back;
2. measures the frozen observation normalisation on reference rollouts, and for a warm run clones
   the reference and pretrains the critic on the same rollouts
   (:mod:`~parawalk.training.warm_start`);
3. builds the learner (:class:`~parawalk.training.sb3_runner.Sb3Runner` or
   :class:`~parawalk.training.rsl_rl_runner.RslRlRunner`), loads the last checkpoint or the warm
   start, and trains to ``train.steps`` environment steps;
4. every ``train.checkpoint_every`` iterations, atomically writes the learner state, the deployable
   policy and one learning-curve point;
5. every ``train.select_every`` iterations (at a checkpoint), scores the deterministic policy from
   the start of the reference on ``select_variant`` (the complete model by default) and keeps
   the best so far in ``<run>/best``
   (:class:`~parawalk.training.evaluate.PolicySelector`; scores in ``selection.csv``).

Wall time in ``progress.csv`` includes the preparation (rollouts, cloning), so warm and scratch
runs are compared at equal cost.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from parawalk.envs import ENV_ID
from parawalk.policies.networks import PolicyNet, copy_linear_weights, linear_layers, save_policy
from parawalk.training import checkpoints as ck
from parawalk.training.config import RunCfg
from parawalk.training.envs import ObsNormalizer, load_normalizers, make_env, save_normalizers
from parawalk.utils.io import atomic_open, read_json, write_json

NORMALIZER = "normalizer.npz"
WARM_START = "warm_start.pt"
PREPARE = "prepare.json"


class Learner(Protocol):
    """What :func:`train` needs from a learning library's PPO."""

    env_steps: int
    action_space: Any

    def warm_start(self, actor: Any, critic: Any) -> None:
        """Copy a cloned actor MLP and a pretrained critic MLP into the learner."""

    def state(self) -> dict[str, Any]:
        """Learner state for a checkpoint (tensors, numbers and strings only)."""

    def load_state(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state`."""

    def actor_layers(self) -> list[Any]:
        """Linear layers of the actor's mean, in forward order."""

    def episode_stats(self) -> tuple[float, float]:
        """Mean return and length of the recent training episodes (NaN if none ended)."""

    def learn(self, on_checkpoint: Callable[[], None], progress: Any) -> None:
        """Train to ``train.steps``; ``on_checkpoint()`` every ``checkpoint_every`` iterations
        and at the end."""

    def close(self) -> None:
        """Release the environments."""


def _prepare(run: RunCfg, run_dir: Path) -> dict[str, Any]:
    """Normalisation (and for a warm run the clone and critic), once per run directory."""
    import torch

    from parawalk.training import warm_start as ws

    start = time.perf_counter()
    cfg = run.train
    warm = cfg.init == "warm"
    episodes = cfg.warm.episodes if warm else cfg.norm_episodes
    noise = cfg.warm.action_noise
    rollouts = ws.collect_reference_rollouts(run, episodes, noise, seed=cfg.seed + 10_000)
    actor_norm, critic_norm = ws.fit_normalizers(rollouts)
    info: dict[str, Any] = {
        "reference_episodes": episodes,
        "reference_steps": len(rollouts.rewards),
        "reference_mean_return": float(
            np.mean([seg.sum() for seg in np.split(rollouts.rewards, rollouts.ends[:-1])])
        ),
        "reference_mean_length": float(np.mean(np.diff(np.concatenate([[0], rollouts.ends])))),
    }
    if warm:
        actor, bc_loss = ws.behaviour_clone(rollouts, actor_norm, cfg)
        # Stable-Baselines3's critic reads the actor's observation; rsl-rl's the privileged one.
        privileged = cfg.algo == "rsl-rl" and critic_norm is not None
        critic_in = critic_norm if privileged and critic_norm else actor_norm
        critic, critic_loss = ws.pretrain_critic(rollouts, critic_in, cfg, privileged)
        info |= {"bc_mse": bc_loss, "critic_mse": critic_loss}
        with atomic_open(run_dir / WARM_START, "wb") as f:
            torch.save({"actor": actor.state_dict(), "critic": critic.state_dict()}, f)
    save_normalizers(run_dir / NORMALIZER, actor_norm, critic_norm)
    info["prepare_time_s"] = time.perf_counter() - start
    write_json(run_dir / PREPARE, info)
    return info


def make_learner(
    run: RunCfg, run_dir: Path, norms: tuple[ObsNormalizer, ObsNormalizer | None]
) -> Learner:
    """The run's learner (its environments included), on the frozen normalisations ``norms``
    (actor, critic); its networks are drawn from torch's current random state."""
    if run.train.algo == "sb3":
        from parawalk.training.sb3_runner import Sb3Runner

        return Sb3Runner(run, run_dir, *norms)
    from parawalk.training.rsl_rl_runner import RslRlRunner

    return RslRlRunner(run, run_dir, *norms)


def policy_net(run: RunCfg, layers: list[Any], norm: ObsNormalizer, action_space: Any) -> PolicyNet:
    """The deployable actor: the learner's mean MLP behind the frozen normalisation."""
    import torch

    policy = run.train.policy
    net = PolicyNet(len(norm.mean), len(layers[-1].bias), policy.hidden, policy.activation)
    copy_linear_weights(layers, linear_layers(net.mlp))
    with torch.no_grad():
        net.obs_mean.copy_(torch.as_tensor(norm.mean))
        net.obs_std.copy_(torch.as_tensor(norm.std))
        net.action_low.copy_(torch.as_tensor(action_space.low))
        net.action_high.copy_(torch.as_tensor(action_space.high))
    return net


def _trained_steps(run_dir: Path) -> int:
    """The env steps of a run's last checkpointed policy (``policy.json``), 0 before any."""
    meta = run_dir / "policy.json"
    return int(read_json(meta, "policy description").get("env_steps", 0)) if meta.is_file() else 0


class _Selection:
    """Keeps the best policy of a run in ``<run>/best`` (see ``TrainCfg.select_every``).

    The best score so far is read back from ``best/policy.json`` on resume; every scored policy
    is a row of ``selection.csv`` (env steps, mean time walked, base error, speed, success).
    """

    def __init__(self, run: RunCfg, run_dir: Path) -> None:
        self.run, self.run_dir = run, run_dir
        # the last selection's steps, not the resume's: an interrupted run still selects
        self.last = ck.last_selection(run_dir)
        self._selector: Any = None
        best = run_dir / ck.BEST / "policy.json"
        self.best = (
            read_json(best, "policy description").get("selection") if best.is_file() else None
        )

    def consider(self, net: PolicyNet, meta: dict[str, Any]) -> None:
        """Score ``net`` if ``select_every`` iterations have passed; keep it if it is the best."""
        from parawalk.policies import torch_policy
        from parawalk.training.evaluate import PolicySelector

        cfg, steps = self.run.train, meta["env_steps"]
        if (
            not cfg.select_every
            or self.run.env_id != ENV_ID
            or steps - self.last < cfg.select_every * cfg.batch_size
        ):
            return
        self.last = steps
        if self._selector is None:
            self._selector = PolicySelector(self.run, self.run_dir, cfg.select_episodes)
        score = self._selector.score(torch_policy(net, meta))
        ck.append_csv(self.run_dir / ck.SELECTION, {"env_steps": steps, **score})
        if PolicySelector.better(score, self.best):
            self.best = score
            save_policy(self.run_dir / ck.BEST, net, {**meta, "selection": score})

    def close(self) -> None:
        """Close the selection's environment, if it made one."""
        if self._selector is not None:
            self._selector.close()


def _reference(run: RunCfg, run_dir: Path) -> RunCfg:
    """The run with its reference gait: the configured one; for the complete walking robot
    without a shipped complete gait, the shipped simplified walk converted by closed-loop inverse
    kinematics (so both models track the same motion), written into the run directory."""
    task = run.task
    if task.gait is not None or task.actuation != "complete" or run.env_id != ENV_ID:
        return run
    from parawalk.gaits.conversion import complete_gait_path

    if task.command.speed_range is not None or all(
        Path(p).is_file() for p in task.gait_files("complete")
    ):
        return run
    run_dir.mkdir(parents=True, exist_ok=True)
    (serial,) = task.gait_files("simplified")
    gait = str(complete_gait_path(serial, run_dir, task.robot))
    return dataclasses.replace(run, task=dataclasses.replace(task, gait=gait))


def check_run(run: RunCfg) -> None:
    """Check what a run needs before anything is written or computed: its reference gait (a
    file that exists, loads, and is of the task's robot and actuation) and its task (one
    environment is made, and closed, so that whatever it refuses is refused at once).

    Raises:
        FileNotFoundError: the reference gait file is missing (the message names ``task.gait``).
        ValueError: a damaged gait file or one of another robot or actuation
            (:class:`~parawalk.gaits.GaitFileError`), a task the environment refuses, or a
            learner device torch cannot use here.
    """
    import torch

    from parawalk.gaits.reference_gait import GaitFileError, ReferenceGait

    try:
        torch.empty(0, device=run.train.device)
    except (RuntimeError, AssertionError) as exc:  # no such device, or torch not built for it
        raise ValueError(
            f"train.device {run.train.device!r}: torch {torch.__version__} cannot use it on "
            f"this machine ({exc})"
        ) from None
    task = run.task
    if task.gait is not None and task.gait != "standing":
        try:
            gait = ReferenceGait.load(task.gait)
        except FileNotFoundError as exc:
            raise FileNotFoundError(f"task.gait: {exc}") from exc
        except GaitFileError as exc:
            raise GaitFileError(f"task.gait: {exc}") from exc
        if gait.robot and gait.robot != task.robot:
            raise GaitFileError(
                f"task.gait: {task.gait} is a gait of the {gait.robot!r} robot, the task's "
                f"robot (task.robot) is {task.robot!r}"
            )
        if gait.variant and gait.variant != task.actuation:
            raise GaitFileError(
                f"task.gait: {task.gait} is a {gait.variant} gait and task.actuation is "
                f"{task.actuation}: give a {task.actuation} gait or --task.actuation "
                f"{gait.variant}"
            )
    make_env(run).close()


def train(
    run: RunCfg | None = None,
    run_dir: str | Path = "runs/default",
    resume: bool = False,
    steps: int | None = None,
    progress: bool = True,
) -> Path:
    """Train (or, with ``resume``, continue) the run in ``run_dir``; returns ``run_dir``.

    ``steps`` overrides the total environment steps (to extend a finished run on resume). A run
    trains whole PPO iterations: ``steps`` is rounded up to a multiple of the batch
    (``TrainCfg.trained_steps``), and a line says so when it is not one already.

    Everything is checked before anything is written: the directory (a new run needs one
    without a run; resuming needs a checkpoint, or no training history at all), the whole
    configuration (:func:`check_run`) and, on resume, the files read back (checkpoint,
    normalisation, warm start). Errors name the file or the option.

    Raises:
        ValueError: a new run is asked for in a directory that holds one, a run without
            checkpoint but with a history is resumed, or a file or an option is bad.
        FileNotFoundError: ``resume`` without a run in ``run_dir``, or a missing gait file.
    """
    import torch
    from tqdm import tqdm

    from parawalk.policies.networks import load_tensors

    run_dir = Path(run_dir)
    if resume:
        run = ck.load_run_config(run_dir)
        ck.check_resumable(run_dir)
    elif run is None:
        raise ValueError("a new run needs a RunCfg")
    else:
        ck.check_new_run_dir(run_dir)
    if steps is not None:
        trained = _trained_steps(run_dir) if resume else 0
        if steps < trained:
            raise ValueError(
                f"steps {steps}: the run in {run_dir} has trained {trained} env steps already; "
                "give at least as many to extend it"
            )
        run = dataclasses.replace(run, train=dataclasses.replace(run.train, steps=steps))
    check_run(run)
    cfg = run.train
    state = None
    if resume and (run_dir / ck.CHECKPOINT).exists():
        state = ck.load_checkpoint(run_dir, cfg.device)
    warm = cfg.init == "warm"
    prepared = (run_dir / PREPARE).is_file() and (not warm or (run_dir / WARM_START).is_file())
    prepared = resume and (prepared or state is not None)  # a checkpoint needs its preparation
    weights = None
    if prepared:
        prep = read_json(run_dir / PREPARE, "preparation record")
        norms = load_normalizers(run_dir / NORMALIZER)
        if state is None and warm:
            weights = load_tensors(run_dir / WARM_START, "warm start", cfg.device)

    if not resume:
        run = _reference(run, run_dir)
        ck.init_run_dir(run_dir, run)
    elif steps is not None:
        ck.save_run_config(run_dir, run)
    torch.set_num_threads(cfg.torch_threads)
    torch.manual_seed(cfg.seed)
    if not prepared:
        try:
            prep = _prepare(run, run_dir)
        except KeyboardInterrupt:
            print(
                f"interrupted while preparing: `parawalk train --resume --run-dir {run_dir}` "
                "prepares again and trains"
            )
            raise
        norms = load_normalizers(run_dir / NORMALIZER)
        if warm:
            weights = load_tensors(run_dir / WARM_START, "warm start", cfg.device)
    learner = make_learner(run, run_dir, norms)

    wall = prep["prepare_time_s"]
    if state is not None:
        learner.load_state(state)
        wall = float(state["wall_time_s"])
    elif weights is not None:
        learner.warm_start(weights["actor"], weights["critic"])
    clock = time.perf_counter()
    action_space = learner.action_space
    meta = {
        "algo": cfg.algo,
        "robot": run.task.robot,
        "actuation": run.task.actuation,
        "init": cfg.init,
        "env_id": run.env_id,
        "reference": run.task.gait,
        "seed": cfg.seed,
    }

    selection = _Selection(run, run_dir)

    def on_checkpoint() -> None:
        elapsed = wall + time.perf_counter() - clock
        state = {**learner.state(), "wall_time_s": elapsed}
        ck.save_checkpoint(run_dir, state)
        net = policy_net(run, learner.actor_layers(), norms[0], action_space)
        save_policy(run_dir, net, {**meta, "env_steps": learner.env_steps})
        mean_return, mean_length = learner.episode_stats()
        if not math.isnan(mean_return):
            ck.append_progress(run_dir, learner.env_steps, elapsed, mean_return, mean_length)
        selection.consider(net, {**meta, "env_steps": learner.env_steps})

    if not (run_dir / "policy.pt").exists():
        save_policy(
            run_dir,
            policy_net(run, learner.actor_layers(), norms[0], action_space),
            {**meta, "env_steps": 0},
        )
    if cfg.trained_steps != cfg.steps:
        n = cfg.iterations
        print(
            f"train.steps {cfg.steps} is not a whole number of PPO iterations of "
            f"{cfg.batch_size} steps (train.num_envs {cfg.num_envs} x train.ppo.n_steps "
            f"{cfg.ppo.n_steps}): training {n} PPO iteration{'s' if n > 1 else ''}, "
            f"{cfg.trained_steps} steps"
        )
    bar = tqdm(
        total=cfg.trained_steps,
        initial=min(learner.env_steps, cfg.trained_steps),
        unit="step",
        disable=not progress,
        desc=f"{cfg.algo} {run.task.actuation} {cfg.init}",
    )
    try:
        learner.learn(on_checkpoint, bar)
    except KeyboardInterrupt:
        bar.close()
        print(f"interrupted: resume with `parawalk train --resume --run-dir {run_dir}`")
        raise
    finally:
        learner.close()
        selection.close()
    bar.close()
    return run_dir
