"""Training configuration: one plain dataclass, written to every run directory as JSON.

Everything that changes a run's outcome lives here, so that ``config.json`` alone reproduces a run
and ``--resume`` rebuilds exactly the same learner. Scaling to a GPU or a cluster is a matter of
``device`` and ``num_envs`` (and ``n_steps``, to keep the batch size), not of code.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ALGOS = ("sb3", "rsl-rl")
INITS = ("scratch", "warm")
ACTUATIONS = ("complete", "simplified")


@dataclass
class WarmStartConfig:
    """How PPO is warm-started from the reference (OCP) gait.

    Attributes:
        episodes: reference-tracking rollouts collected for cloning and critic pretraining.
        action_noise: std of the Gaussian noise added to the executed expert action while
            collecting, so that the clone also sees (and is labelled on) states off the reference.
        bc_epochs: passes of behaviour cloning over the collected data.
        critic_epochs: passes of critic regression on the discounted returns of the rollouts.
        batch_size: minibatch size of both regressions.
        lr: Adam learning rate of both regressions.
    """

    episodes: int = 32
    action_noise: float = 0.1
    bc_epochs: int = 60
    critic_epochs: int = 60
    batch_size: int = 256
    lr: float = 1e-3


@dataclass
class TrainConfig:
    """A PPO run.

    Attributes:
        algo: ``"sb3"`` (Stable-Baselines3 PPO) or ``"rsl-rl"`` (rsl-rl's PPO with a privileged
            critic when the environment provides one).
        actuation: robot model the policy is trained on, ``"complete"`` (motors, loop closures) or
            ``"simplified"`` (fictive serial actuators).
        init: ``"scratch"`` (random initialisation) or ``"warm"`` (behaviour cloning of the
            reference gait plus critic pretraining, see :mod:`parawalk.training.warm_start`).
        steps: total environment steps (summed over the parallel environments).
        seed: seed of the networks, the environments and the sampling.
        num_envs: parallel environments; the main knob for a GPU or a cluster.
        n_steps: steps per environment and per PPO iteration (batch = ``num_envs * n_steps``).
        lr: Adam learning rate of PPO for a scratch run (the initial one with rsl-rl's
            adaptive schedule).
        lr_warm: the same for a warm run: small, so that the first iteration, before the
            schedule has adapted, does not move the clone by more than the later ones (from
            3e-4 the first iteration moved it by a KL of 0.06, the next ones by 0.01).
        critic_lr: fixed Adam learning rate of rsl-rl's critic in a scratch run; ``None``: the
            critic shares PPO's (adaptive) rate with the actor, as rsl-rl does. (Stable-Baselines3
            has one optimiser and one rate for its policy and value networks: not used there.)
        critic_lr_warm: the same for a warm run. The actor's rate is small there (``lr_warm``,
            adapted to a small KL), and a critic sharing it lags behind the improving policy:
            on the complete robot its value loss grew four- to sevenfold, and the policy collapsed
            after 13 to 25 iterations in every such run; with its own rate of 1e-3 it did not.
        gamma: discount factor.
        reward_scale: factor on the rewards the learner sees (the logged returns stay raw).
            With rewards up to 1.4 per step and ``gamma`` 0.99, raw values reach 100; scaled by
            0.1 they reach 10. (Alone it did not stop the complete warm runs' collapse; the
            critic's own learning rate, ``critic_lr_warm``, did: see ``docs/training.md``.)
        gae_lambda: GAE parameter.
        n_epochs: PPO epochs per iteration.
        num_mini_batches: minibatches per epoch.
        clip_range: PPO ratio clipping.
        entropy_coef: entropy bonus.
        desired_kl: target KL of rsl-rl's adaptive learning rate for a scratch run (``None``:
            fixed ``lr``); SB3 stops an update early at 1.5 times this value. rsl-rl lowers the
            rate only above twice the target, per minibatch, so an iteration moves the policy by
            a KL of two to five times it.
        desired_kl_warm: the same for a warm run: smaller, so that PPO refines the warm start
            instead of leaving it (an iteration moved the policy by a KL of 0.025 to 0.03 with
            0.01, about 0.01 with 0.002).
        hidden: hidden layer sizes of the actor and of the critic.
        activation: ``"elu"`` or ``"tanh"``.
        log_std_scratch: initial log std of the actions for a scratch run.
        log_std_warm: initial log std for a warm run: small, so that PPO explores around the clone
            rather than destroying it.
        checkpoint_every: PPO iterations between atomic checkpoints (``--resume`` loses at most
            this many).
        select_every: PPO iterations between evaluations of the deterministic policy on
            ``select_episodes`` episodes from the start of the reference, on the training
            robot (at the next checkpoint); the best policy so far (longest time walked, then
            smallest distance to the reference base) is kept in ``<run>/best``, since PPO's
            last policy is not its best. 0 turns the selection off; it needs the walking
            environment (``env_id`` ``parawalk/Walk-v0``), whose time walked it measures.
        select_episodes: episodes of each selection evaluation (seeds distinct from
            ``parawalk eval``'s, so the reported evaluation is not the one that chose).
        select_robot: robot the selection walks the policy on: ``"complete"``, the one every
            policy is deployed on (a simplified-model policy through closed-loop inverse
            kinematics, as ``parawalk eval`` runs it), or ``"simplified"`` for a simplified run
            scored on its own model. (A simplified warm policy walked about 2 s on its own model
            at every selection and 9.75 s on the complete robot at the end.)
        device: torch device of the learner (``"cpu"``, ``"cuda"``, ``"cuda:1"``...).
        vector_env: ``"sync"`` (environments stepped in this process) or ``"async"`` (one process
            per environment: the way to use many CPU cores, the simulation being on the CPU).
        torch_threads: CPU threads torch may use (1 on a shared machine).
        env_id: Gymnasium id of the environment.
        reference: reference gait file, passed as the environment's ``gait`` (``None``: the
            environment's default for ``actuation``).
        env_kwargs: extra keyword arguments of the environment.
        norm_episodes: reference rollouts used to fix the observation normalisation (scratch runs;
            warm runs reuse their cloning data).
        warm: warm-start settings.
    """

    algo: str = "sb3"
    actuation: str = "complete"
    init: str = "scratch"
    steps: int = 200_000
    seed: int = 0
    num_envs: int = 4
    n_steps: int = 256
    lr: float = 3e-4
    lr_warm: float = 1e-5
    critic_lr: float | None = None
    critic_lr_warm: float | None = 1e-3
    gamma: float = 0.99
    reward_scale: float = 0.1
    gae_lambda: float = 0.95
    n_epochs: int = 5
    num_mini_batches: int = 4
    clip_range: float = 0.2
    entropy_coef: float = 0.0
    desired_kl: float | None = 0.01
    desired_kl_warm: float | None = 0.002
    hidden: tuple[int, ...] = (256, 128)
    activation: str = "elu"
    log_std_scratch: float = -0.5
    log_std_warm: float = -2.0
    checkpoint_every: int = 5
    select_every: int = 10
    select_episodes: int = 2
    select_robot: str = "complete"
    device: str = "cpu"
    vector_env: str = "sync"
    torch_threads: int = 1
    env_id: str = "parawalk/Walk-v0"
    reference: str | None = None
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    norm_episodes: int = 32
    warm: WarmStartConfig = field(default_factory=WarmStartConfig)

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ValueError(f"algo must be one of {', '.join(ALGOS)}, not {self.algo!r}")
        if self.init not in INITS:
            raise ValueError(f"init must be one of {', '.join(INITS)}, not {self.init!r}")
        if self.actuation not in ACTUATIONS:
            raise ValueError(
                f"actuation must be one of {', '.join(ACTUATIONS)}, not {self.actuation!r}"
            )
        if self.activation not in ("elu", "tanh"):
            raise ValueError(f"activation must be 'elu' or 'tanh', not {self.activation!r}")
        if self.vector_env not in ("sync", "async"):
            raise ValueError(f"vector_env must be 'sync' or 'async', not {self.vector_env!r}")
        if min(self.steps, self.num_envs, self.n_steps, self.checkpoint_every) < 1:
            raise ValueError("steps, num_envs, n_steps and checkpoint_every must be positive")
        if not self.reward_scale > 0.0:
            raise ValueError(f"reward_scale must be positive, not {self.reward_scale}")
        if self.select_every < 0 or self.select_episodes < 1:
            raise ValueError("select_every must be >= 0 and select_episodes >= 1")
        selectable = ACTUATIONS if self.actuation == "simplified" else ("complete",)
        if self.select_robot not in selectable:
            raise ValueError(
                f"a {self.actuation} policy cannot be selected on the {self.select_robot!r} robot"
            )
        self.hidden = tuple(int(h) for h in self.hidden)
        if isinstance(self.warm, dict):
            self.warm = WarmStartConfig(**self.warm)

    @property
    def batch_size(self) -> int:
        """Transitions per PPO iteration."""
        return self.num_envs * self.n_steps

    @property
    def iterations(self) -> int:
        """PPO iterations needed to reach ``steps`` (the last one may overshoot)."""
        return -(-self.steps // self.batch_size)

    @property
    def initial_log_std(self) -> float:
        return self.log_std_warm if self.init == "warm" else self.log_std_scratch

    @property
    def initial_lr(self) -> float:
        """This run's (initial) PPO learning rate, ``lr`` or ``lr_warm``."""
        return self.lr_warm if self.init == "warm" else self.lr

    @property
    def critic_rate(self) -> float | None:
        """This run's fixed critic learning rate (``critic_lr`` or ``critic_lr_warm``), if any."""
        return self.critic_lr_warm if self.init == "warm" else self.critic_lr

    @property
    def kl_target(self) -> float | None:
        """The target KL of this run's PPO updates (``desired_kl`` or ``desired_kl_warm``)."""
        return self.desired_kl_warm if self.init == "warm" else self.desired_kl

    def make_env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``gymnasium.make(env_id, ...)``."""
        kwargs: dict[str, Any] = {"actuation": self.actuation}
        if self.reference is not None:
            kwargs["gait"] = self.reference
        kwargs.update(self.env_kwargs)
        return kwargs

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrainConfig:
        """Inverse of :meth:`to_dict`; unknown keys are an error, so typos do not pass silently."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = set(data) - names
        if unknown:
            raise ValueError(f"unknown training options: {', '.join(sorted(unknown))}")
        return cls(**data)

    @classmethod
    def load(cls, path: str | Path) -> TrainConfig:
        return cls.from_dict(json.loads(Path(path).read_text()))
