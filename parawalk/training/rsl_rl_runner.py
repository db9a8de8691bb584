"""rsl-rl (5.x) PPO on the walking environment, extended the way rsl-rl is meant to be.

The configuration follows rsl-rl 5's format: ``actor`` and ``critic`` sections naming their
``class_name`` (``MLPModel``), a Gaussian ``distribution_cfg`` for the actor, an ``algorithm``
section and ``obs_groups`` that map the environment's ``policy`` group to the actor and its
privileged ``critic`` group, when there is one, to the critic (asymmetric actor-critic).
rsl-rl's own running normalisers stay off: the run's frozen normalisation is applied in the
environments, as for Stable-Baselines3.

Two module-level subclasses, which rsl-rl resolves by name, carry what this project adds:

* :class:`TwoRatePPO` (the ``algorithm``'s ``class_name``): PPO whose critic may keep its own
  fixed learning rate while the actor's follows rsl-rl's adaptive KL schedule;
* :class:`RunRunner`: the ``OnPolicyRunner`` that counts iterations and writes the run's atomic
  checkpoints instead of its own pickled files.

The runner's console report goes to ``rsl_rl.log`` in the run directory, and a progress bar
follows the iterations.
"""

from __future__ import annotations

import contextlib
import math
import statistics
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import torch
from rsl_rl.algorithms import PPO
from rsl_rl.runners import OnPolicyRunner

from parawalk.policies.networks import copy_linear_weights, linear_layers, mlp
from parawalk.training.config import RunCfg
from parawalk.training.envs import ObsNormalizer, episode_steps, make_run_envs
from parawalk.training.rsl_rl_env import RslRlVecEnv


def rsl_rl_config(run: RunCfg, privileged: bool) -> dict[str, Any]:
    """The rsl-rl 5 ``train_cfg`` dictionary of a run."""
    ppo, policy = run.train.ppo, run.train.policy
    model = {
        "class_name": "MLPModel",
        "hidden_dims": list(policy.hidden),
        "activation": policy.activation,
    }
    return {
        "num_steps_per_env": ppo.n_steps,
        # RunRunner.save is rsl-rl's end-of-iteration call; it checkpoints on the run's schedule
        "save_interval": 1,
        "obs_groups": {
            "actor": ["policy"],
            "critic": ["critic" if privileged else "policy"],
        },
        "actor": {
            **model,
            "obs_normalization": False,
            "distribution_cfg": {
                "class_name": "GaussianDistribution",
                "init_std": math.exp(policy.init_log_std),
                "std_type": "log",
            },
        },
        "critic": {**model, "obs_normalization": False},
        "algorithm": {
            "class_name": f"{__name__}:{TwoRatePPO.__name__}",
            "num_learning_epochs": ppo.n_epochs,
            "num_mini_batches": ppo.num_mini_batches,
            "clip_param": ppo.clip_range,
            "gamma": ppo.gamma,
            "lam": ppo.gae_lambda,
            "value_loss_coef": 1.0,
            "entropy_coef": ppo.entropy_coef,
            "learning_rate": ppo.lr,
            "critic_learning_rate": ppo.critic_lr,
            "max_grad_norm": 1.0,
            "schedule": "fixed" if ppo.desired_kl is None else "adaptive",
            "desired_kl": ppo.desired_kl,
        },
        "logger": "tensorboard",
        "check_for_nan": True,
    }


class CriticRateAdam(torch.optim.Adam):
    """Adam whose parameter groups may hold a ``fixed_lr``, used instead of their ``lr``.

    rsl-rl's adaptive schedule writes one learning rate, set by the actor's KL divergence, into
    every group of PPO's optimiser, per minibatch; a group with a ``fixed_lr`` keeps its own rate.
    """

    @torch.no_grad()
    def step(self, closure: Callable[[], float] | None = None) -> float | None:
        """Restore every ``fixed_lr`` group's rate, then take Adam's step."""
        for group in self.param_groups:
            if group.get("fixed_lr") is not None:
                group["lr"] = group["fixed_lr"]
        return super().step(closure)


class TwoRatePPO(PPO):
    """rsl-rl's PPO whose critic may learn at its own fixed rate.

    rsl-rl's PPO has one optimiser for the actor and the critic, and its adaptive schedule writes
    the actor's rate into both. With ``critic_learning_rate`` the optimiser is a
    :class:`CriticRateAdam` with two groups, the actor's (at ``learning_rate``, adapted) and the
    critic's (fixed at ``critic_learning_rate``); without it, this is rsl-rl's PPO. (A critic
    sharing a warm run's small actor rate lags behind the improving policy: see
    :data:`parawalk.training.config.PRESETS`.)
    """

    def __init__(
        self, *args: Any, critic_learning_rate: float | None = None, **kwargs: Any
    ) -> None:
        super().__init__(*args, **kwargs)
        if critic_learning_rate is None:
            return
        if kwargs.get("optimizer", "adam") != "adam":
            raise ValueError("a critic learning rate of its own needs PPO's Adam optimiser")
        self.optimizer = CriticRateAdam(
            [
                {"params": list(self.actor.parameters())},
                {"params": list(self.critic.parameters()), "fixed_lr": critic_learning_rate},
            ],
            lr=self.learning_rate,
        )


def _nothing() -> None:
    """The default of :meth:`RunRunner.learn`'s callbacks."""


class RunRunner(OnPolicyRunner):
    """rsl-rl's runner, counting its iterations and saving through the run's checkpoints.

    rsl-rl calls :meth:`save` after every iteration (``save_interval`` 1) and once more after its
    loop. Here that call counts the iteration (:attr:`iterations`) and reports it
    (``on_iteration``), and ``on_checkpoint`` writes the run's atomic checkpoint where rsl-rl
    would have written its pickled ``model_<it>.pt``: after iterations whose index (from 0) is a
    multiple of ``checkpoint_every`` (the first, then every ``checkpoint_every``-th), and after
    the last.
    """

    def __init__(
        self,
        env: RslRlVecEnv,
        train_cfg: dict[str, Any],
        log_dir: str,
        device: str = "cpu",
        checkpoint_every: int = 1,
    ) -> None:
        super().__init__(env, train_cfg, log_dir, device)
        self.checkpoint_every = checkpoint_every
        self.iterations = 0
        self._on_iteration: Callable[[], None] = _nothing
        self._on_checkpoint: Callable[[], None] = _nothing

    def learn(
        self,
        num_learning_iterations: int,
        init_at_random_ep_len: bool = False,
        on_iteration: Callable[[], None] = _nothing,
        on_checkpoint: Callable[[], None] = _nothing,
    ) -> None:
        """rsl-rl's learning loop, calling ``on_iteration`` after every iteration and
        ``on_checkpoint`` on the checkpoint schedule (see the class docstring)."""
        self._on_iteration, self._on_checkpoint = on_iteration, on_checkpoint
        try:
            super().learn(num_learning_iterations, init_at_random_ep_len)
        finally:
            self._on_iteration = self._on_checkpoint = _nothing

    def save(self, path: str, infos: dict | None = None) -> None:
        """The end of an iteration, or of the loop: count, report, checkpoint when due."""
        done = self.current_learning_iteration + 1
        after_loop = done == self.iterations  # repeats the last iteration's call
        due = (done - 1) % self.checkpoint_every == 0
        if not after_loop:
            self.iterations = done
            self._on_iteration()
        if due != after_loop:  # due now, or the last iteration's was not
            self._on_checkpoint()


class RslRlRunner:
    """rsl-rl PPO driven by a :class:`~parawalk.training.config.RunCfg`."""

    def __init__(
        self,
        run: RunCfg,
        run_dir: Path,
        actor_norm: ObsNormalizer,
        critic_norm: ObsNormalizer | None,
    ) -> None:
        self.run, self.run_dir = run, run_dir
        train = run.train
        envs = make_run_envs(run, actor_norm, critic_norm)
        self.action_space = envs.single_action_space
        self.env = RslRlVecEnv(
            envs,
            episode_steps(envs),
            seed=train.seed,
            device=train.device,
            cfg=run.task,
            reward_scale=train.ppo.reward_scale,
        )
        privileged = "critic" in self.env.get_observations()
        with self._console():
            self.runner = RunRunner(
                self.env,
                rsl_rl_config(run, privileged),
                str(run_dir / "tb"),
                train.device,
                checkpoint_every=train.checkpoint_every,
            )

    @contextlib.contextmanager
    def _console(self) -> Iterator[None]:
        with open(self.run_dir / "rsl_rl.log", "a") as log, contextlib.redirect_stdout(log):
            yield

    @property
    def env_steps(self) -> int:
        """Environment steps taken so far (whole iterations)."""
        return self.runner.iterations * self.run.train.batch_size

    def actor_layers(self) -> list[torch.nn.Linear]:
        """Linear layers of the actor's mean, in forward order."""
        return linear_layers(self.runner.alg.actor.mlp)

    def warm_start(self, actor: dict[str, torch.Tensor], critic: dict[str, torch.Tensor]) -> None:
        """Copy a cloned actor MLP and a pretrained critic MLP into rsl-rl's models."""
        alg, policy = self.runner.alg, self.run.train.policy
        for sd, model, out in ((actor, alg.actor, self.env.num_actions), (critic, alg.critic, 1)):
            src = mlp(model.obs_dim, policy.hidden, out, policy.activation)
            src.load_state_dict(sd)
            copy_linear_weights(linear_layers(src), linear_layers(model.mlp))

    def state(self) -> dict[str, Any]:
        """Models, optimiser and iterations, for a checkpoint."""
        return {**self.runner.alg.save(), "iterations": self.runner.iterations}

    def load_state(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state`.

        Raises:
            ValueError: the checkpoint's critic learned at another kind of rate (shared or its
                own) than the run's config says.
        """
        saved = len(state["optimizer_state_dict"]["param_groups"])
        if saved != len(self.runner.alg.optimizer.param_groups):
            shared = "shared PPO's learning rate" if saved == 1 else "had its own learning rate"
            raise ValueError(
                f"this checkpoint's critic {shared}, and the run's config says otherwise: set "
                "train.ppo.critic_lr in its config.json back to what trained it"
            )
        self.runner.alg.load(state, None, strict=True)
        self.runner.iterations = int(state["iterations"])
        self.runner.current_learning_iteration = self.runner.iterations

    def episode_stats(self) -> tuple[float, float]:
        """Mean raw return and length of the recent training episodes (NaN if none ended)."""
        logger = self.runner.logger
        if not logger.rewbuffer:
            return math.nan, math.nan
        scaled = statistics.mean(logger.rewbuffer)  # of the rewards the learner saw
        return scaled / self.run.train.ppo.reward_scale, statistics.mean(logger.lenbuffer)

    def learn(self, on_checkpoint: Callable[[], None], progress: Any) -> None:
        """Train to ``steps``; ``on_checkpoint()`` on :class:`RunRunner`'s schedule."""

        def report() -> None:
            progress.n = min(self.env_steps, self.run.train.trained_steps)
            progress.refresh()

        remaining = self.run.train.iterations - self.runner.iterations
        with self._console():
            if remaining > 0:
                self.runner.learn(remaining, on_iteration=report, on_checkpoint=on_checkpoint)
            else:
                on_checkpoint()

    def close(self) -> None:
        """Close the environments."""
        self.env.close()
