"""rsl-rl (5.x) PPO on the walking environment.

The configuration follows rsl-rl 5's format: ``actor`` and ``critic`` sections naming their
``class_name`` (``MLPModel``), a Gaussian ``distribution_cfg`` for the actor, an ``algorithm``
section and ``obs_groups`` that map the environment's ``policy`` group to the actor and its
privileged ``critic`` group, when there is one, to the critic (asymmetric actor-critic).
rsl-rl's own running normalisers stay off: the run's frozen normalisation is applied in the
environments, as for Stable-Baselines3.

rsl-rl's ``OnPolicyRunner`` drives the learning loop; its ``save`` is redirected to the run's
atomic checkpoint, its console report goes to ``rsl_rl.log`` in the run directory, and a progress
bar follows the iterations.
"""

from __future__ import annotations

import contextlib
import math
import statistics
from pathlib import Path
from typing import Any

import torch

from parawalk.envs.vector import RslRlVecEnv
from parawalk.policies.networks import copy_linear_weights, linear_layers, mlp
from parawalk.training.config import TrainConfig
from parawalk.training.envs import ObsNormalizer, make_vector_env


def rsl_rl_config(cfg: TrainConfig, privileged_critic: bool) -> dict[str, Any]:
    """The rsl-rl 5 ``train_cfg`` dictionary of a run."""
    model = {
        "class_name": "MLPModel",
        "hidden_dims": list(cfg.hidden),
        "activation": cfg.activation,
    }
    return {
        "num_steps_per_env": cfg.n_steps,
        "save_interval": cfg.checkpoint_every,
        "obs_groups": {
            "actor": ["policy"],
            "critic": ["critic" if privileged_critic else "policy"],
        },
        "actor": {
            **model,
            "obs_normalization": False,
            "distribution_cfg": {
                "class_name": "GaussianDistribution",
                "init_std": math.exp(cfg.initial_log_std),
                "std_type": "log",
            },
        },
        "critic": {**model, "obs_normalization": False},
        "algorithm": {
            "class_name": "PPO",
            "num_learning_epochs": cfg.n_epochs,
            "num_mini_batches": cfg.num_mini_batches,
            "clip_param": cfg.clip_range,
            "gamma": cfg.gamma,
            "lam": cfg.gae_lambda,
            "value_loss_coef": 1.0,
            "entropy_coef": cfg.entropy_coef,
            "learning_rate": cfg.initial_lr,
            "max_grad_norm": 1.0,
            "schedule": "fixed" if cfg.kl_target is None else "adaptive",
            "desired_kl": cfg.kl_target,
        },
        "logger": "tensorboard",
        "check_for_nan": True,
    }


class CriticRateAdam(torch.optim.Adam):
    """Adam whose parameter groups may hold a ``fixed_lr``, used instead of their ``lr``.

    rsl-rl's PPO has one optimiser for the actor and the critic, and its adaptive schedule writes
    one learning rate, set by the actor's KL divergence, into every group; a critic group with a
    ``fixed_lr`` keeps its own rate.
    """

    @torch.no_grad()
    def step(self, closure: Any = None) -> Any:
        for group in self.param_groups:
            if group.get("fixed_lr") is not None:
                group["lr"] = group["fixed_lr"]
        return super().step(closure)


class RslRlRunner:
    """rsl-rl PPO driven by a :class:`TrainConfig`."""

    def __init__(
        self,
        cfg: TrainConfig,
        run_dir: Path,
        actor_norm: ObsNormalizer,
        critic_norm: ObsNormalizer | None,
    ) -> None:
        from rsl_rl.runners import OnPolicyRunner

        self.cfg, self.run_dir = cfg, run_dir
        envs = make_vector_env(cfg, actor_norm, critic_norm)
        self.action_space = envs.single_action_space
        self.env = RslRlVecEnv(
            envs, seed=cfg.seed, device=cfg.device, reward_scale=cfg.reward_scale
        )
        privileged = "critic" in self.env.get_observations()
        learner = self

        class Runner(OnPolicyRunner):
            """Saves through the run's atomic checkpoint instead of its own files."""

            def save(self, path: str, infos: dict | None = None) -> None:
                learner._on_checkpoint()

        with self._console():
            self.runner = Runner(
                self.env, rsl_rl_config(cfg, privileged), str(run_dir / "tb"), cfg.device
            )
        if cfg.critic_rate is not None:
            alg = self.runner.alg
            alg.optimizer = CriticRateAdam(
                [
                    {"params": list(alg.actor.parameters())},
                    {"params": list(alg.critic.parameters()), "fixed_lr": cfg.critic_rate},
                ],
                lr=cfg.initial_lr,
            )
        self.iterations = 0
        self._on_checkpoint: Any = None

    @contextlib.contextmanager
    def _console(self) -> Any:
        with open(self.run_dir / "rsl_rl.log", "a") as log, contextlib.redirect_stdout(log):
            yield

    @property
    def env_steps(self) -> int:
        return self.iterations * self.cfg.batch_size

    def actor_layers(self) -> list[torch.nn.Linear]:
        return linear_layers(self.runner.alg.actor.mlp)

    def warm_start(self, actor: dict[str, torch.Tensor], critic: dict[str, torch.Tensor]) -> None:
        alg = self.runner.alg
        for sd, model, out in ((actor, alg.actor, self.env.num_actions), (critic, alg.critic, 1)):
            src = mlp(model.obs_dim, self.cfg.hidden, out, self.cfg.activation)
            src.load_state_dict(sd)
            copy_linear_weights(linear_layers(src), linear_layers(model.mlp))

    def state(self) -> dict[str, Any]:
        return {**self.runner.alg.save(), "iterations": self.iterations}

    def load_state(self, state: dict[str, Any]) -> None:
        saved = len(state["optimizer_state_dict"]["param_groups"])
        if saved != len(self.runner.alg.optimizer.param_groups):
            shared = "shared PPO's learning rate" if saved == 1 else "had its own learning rate"
            raise ValueError(
                f"this checkpoint's critic {shared}, and the run's config says otherwise: set "
                "critic_lr / critic_lr_warm in its config.json back to what trained it"
            )
        self.runner.alg.load(state, None, strict=True)
        self.iterations = int(state["iterations"])
        self.runner.current_learning_iteration = self.iterations

    def episode_stats(self) -> tuple[float, float]:
        logger = self.runner.logger
        if not logger.rewbuffer:
            return math.nan, math.nan
        scaled = statistics.mean(logger.rewbuffer)  # of the rewards the learner saw
        return scaled / self.cfg.reward_scale, statistics.mean(logger.lenbuffer)

    def learn(self, on_checkpoint: Any, progress: Any) -> None:
        logger = self.runner.logger
        report = logger.log

        def log_and_count(*args: Any, **kwargs: Any) -> None:
            report(*args, **kwargs)
            self.iterations = kwargs["it"] + 1
            progress.n = min(self.env_steps, self.cfg.steps)
            progress.refresh()

        logger.log = log_and_count
        self._on_checkpoint = on_checkpoint
        remaining = self.cfg.iterations - self.iterations
        with self._console():
            if remaining > 0:
                self.runner.learn(num_learning_iterations=remaining)
            else:
                on_checkpoint()

    def close(self) -> None:
        self.env.close()
