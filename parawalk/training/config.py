"""Configuration of a training run: one typed tree, written whole to every run directory.

A run is a :class:`RunCfg`: the task (:class:`~parawalk.envs.config.TaskCfg`: robot, actuation,
reference gait, rewards, physics...) and the learner (:class:`TrainCfg`, with its PPO constants
in :class:`PpoCfg`, its networks in :class:`PolicyCfg` and its warm start in
:class:`WarmStartCfg`). ``<run>/config.json`` holds the whole tree in the file form of
:mod:`parawalk.utils.config`, so that it alone reproduces a run and ``--resume`` rebuilds
exactly the same environments and learner.

The PPO constants that depend on how a run starts come from a preset, :data:`PRESETS`
(:func:`preset`): ``"scratch"`` and ``"warm"``, each documented with the measurements behind its
values. Scaling to a GPU or a cluster is a matter of ``device`` and ``num_envs`` (and
``ppo.n_steps``, to keep the batch size), not of code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Literal

from parawalk.envs import ENV_ID
from parawalk.envs.config import TaskCfg
from parawalk.robots import VARIANTS, Variant, robot_cfg
from parawalk.utils.checks import check_choice, check_positive, check_range

Algo = Literal["sb3", "rsl-rl"]
Init = Literal["scratch", "warm"]
Activation = Literal["elu", "tanh"]
VectorEnvKind = Literal["batched", "sync", "async"]


@dataclass(frozen=True)
class PpoCfg:
    """PPO's constants. The defaults are the ``"scratch"`` preset's (see :data:`PRESETS` for the
    ``"warm"`` one and why its step size is smaller)."""

    #: Adam learning rate of PPO (with rsl-rl's adaptive schedule, the initial one)
    lr: float = 3e-4
    #: fixed Adam learning rate of rsl-rl's critic; ``None``: the critic shares PPO's (adaptive)
    #: rate with the actor, as rsl-rl does. (Stable-Baselines3 has one optimiser and one rate for
    #: its policy and value networks: not used there.)
    critic_lr: float | None = None
    #: target KL of rsl-rl's adaptive learning rate (``None``: fixed ``lr``); SB3 stops an update
    #: early at 1.5 times this value. rsl-rl lowers the rate only above twice the target, per
    #: minibatch, so an iteration moves the policy by more than the target
    desired_kl: float | None = 0.01
    #: discount factor
    gamma: float = 0.99
    #: GAE parameter
    gae_lambda: float = 0.95
    #: PPO epochs per iteration
    n_epochs: int = 5
    #: minibatches per epoch
    num_mini_batches: int = 4
    #: PPO ratio clipping
    clip_range: float = 0.2
    #: entropy bonus
    entropy_coef: float = 0.0
    #: factor on the rewards the learner sees (the logged returns stay raw): with rewards up to
    #: 1.4 per step and ``gamma`` 0.99, raw values reach 100, scaled by 0.1 they reach 10
    reward_scale: float = 0.1
    #: steps per environment and per PPO iteration (batch = ``num_envs * n_steps``)
    n_steps: int = 128

    def __post_init__(self) -> None:
        check_positive(
            "ppo",
            lr=self.lr,
            critic_lr=self.critic_lr,
            desired_kl=self.desired_kl,
            n_epochs=self.n_epochs,
            num_mini_batches=self.num_mini_batches,
            clip_range=self.clip_range,
            reward_scale=self.reward_scale,
            n_steps=self.n_steps,
        )
        check_range("ppo", "gamma", self.gamma, 0.0, 1.0)
        check_range("ppo", "gae_lambda", self.gae_lambda, 0.0, 1.0)
        check_range("ppo", "entropy_coef", self.entropy_coef, 0.0, math.inf)


@dataclass(frozen=True)
class PolicyCfg:
    """The actor's and the critic's networks."""

    #: hidden layer sizes of the actor and of the critic
    hidden: tuple[int, ...] = (256, 128)
    #: activation between the layers
    activation: Activation = "elu"
    #: initial log std of the actions (in action units; see :data:`PRESETS`)
    init_log_std: float = -0.5

    def __post_init__(self) -> None:
        check_choice("activation", self.activation, Activation)
        if not self.hidden or min(self.hidden) < 1:
            raise ValueError(f"policy.hidden must be positive layer sizes, not {self.hidden}")


@dataclass(frozen=True)
class WarmStartCfg:
    """How PPO is warm-started from the reference (OCP) gait (see
    :mod:`parawalk.training.warm_start`)."""

    #: reference-tracking rollouts collected for cloning and critic pretraining
    episodes: int = 32
    #: std of the Gaussian noise added to the executed expert action while collecting, so that
    #: the clone also sees (and is labelled on) states off the reference
    action_noise: float = 0.1
    #: passes of behaviour cloning over the collected data
    bc_epochs: int = 60
    #: passes of critic regression on the discounted returns of the rollouts
    critic_epochs: int = 60
    #: minibatch size of both regressions
    batch_size: int = 256
    #: Adam learning rate of both regressions
    lr: float = 1e-3

    def __post_init__(self) -> None:
        check_positive(
            "warm",
            episodes=self.episodes,
            bc_epochs=self.bc_epochs,
            critic_epochs=self.critic_epochs,
            batch_size=self.batch_size,
            lr=self.lr,
        )
        check_range("warm", "action_noise", self.action_noise, 0.0, math.inf)


@dataclass(frozen=True)
class TrainCfg:
    """The learner of a run: which PPO, how it starts, its budget, and where it runs."""

    #: fields renamed since files were written (old -> new; :func:`parawalk.utils.config.from_dict`)
    RENAMED: ClassVar[dict[str, str]] = {"select_robot": "select_variant"}

    #: ``"sb3"`` (Stable-Baselines3 PPO) or ``"rsl-rl"`` (rsl-rl's PPO with a privileged critic
    #: when the environment provides one)
    algo: Algo = "sb3"
    #: ``"scratch"`` (random initialisation) or ``"warm"`` (behaviour cloning of the reference
    #: gait plus critic pretraining, see :mod:`parawalk.training.warm_start`); start from the
    #: matching :func:`preset`, whose PPO step size suits it
    init: Init = "scratch"
    #: total environment steps (summed over the parallel environments); a run trains whole PPO
    #: iterations of ``num_envs * ppo.n_steps`` steps, so this is rounded up to a multiple of
    #: that batch (:attr:`trained_steps`)
    steps: int = 200_000
    #: seed of the networks, the environments and the sampling
    seed: int = 0
    #: parallel environments; the main knob for a GPU or a cluster (the throughput at each
    #: count is measured in docs/env.md)
    num_envs: int = 32
    #: torch device of the learner (``"cpu"``, ``"cuda"``, ``"cuda:1"``...)
    device: str = "cpu"
    #: ``"batched"`` (every world in one :class:`~parawalk.envs.batched.BatchedWalkEnv`, the
    #: registered vector entry point: physics on ``physics_threads`` C threads, observations
    #: and rewards once for all), ``"sync"`` (Gymnasium's vector env of single environments in
    #: this process) or ``"async"`` (one process per environment)
    vector_env: VectorEnvKind = "batched"
    #: threads stepping the batched worlds' physics (``vector_env="batched"``); 0: one per core
    physics_threads: int = 0
    #: CPU threads torch may use (1 on a shared machine)
    torch_threads: int = 1
    #: PPO iterations between atomic checkpoints (``--resume`` loses at most this many)
    checkpoint_every: int = 2
    #: PPO iterations between evaluations of the deterministic policy on ``select_episodes``
    #: episodes from the start of the reference, on the ``select_variant`` model (at the next
    #: checkpoint); the best policy so far (longest time walked, then smallest distance to the
    #: reference base) is kept in ``<run>/best``, since PPO's last policy is not its best. 0 turns
    #: the selection off; it needs the walking environment, whose time walked it measures
    select_every: int = 6
    #: episodes of each selection evaluation (seeds distinct from ``parawalk eval``'s, so the
    #: reported evaluation is not the one that chose)
    select_episodes: int = 3
    #: the robot's model the selection walks the policy on: ``"complete"``, the one every policy is
    #: deployed on (a simplified-model policy through closed-loop inverse kinematics, as
    #: ``parawalk eval`` runs it), or ``"simplified"`` for a simplified run scored on its own
    #: model
    select_variant: Variant = "complete"
    #: reference rollouts used to fix the observation normalisation (scratch runs; warm runs
    #: reuse their cloning data)
    norm_episodes: int = 32
    #: PPO's constants
    ppo: PpoCfg = field(default_factory=PpoCfg)
    #: the networks
    policy: PolicyCfg = field(default_factory=PolicyCfg)
    #: warm-start settings (used when ``init`` is ``"warm"``)
    warm: WarmStartCfg = field(default_factory=WarmStartCfg)

    def __post_init__(self) -> None:
        check_choice("algo", self.algo, Algo)
        check_choice("init", self.init, Init)
        check_choice("vector_env", self.vector_env, VectorEnvKind)
        check_choice("select_variant", self.select_variant, VARIANTS)
        check_positive(
            "train",
            steps=self.steps,
            num_envs=self.num_envs,
            torch_threads=self.torch_threads,
            checkpoint_every=self.checkpoint_every,
            select_episodes=self.select_episodes,
            norm_episodes=self.norm_episodes,
        )
        check_range("train", "select_every", self.select_every, 0, math.inf)
        check_range("train", "physics_threads", self.physics_threads, 0, math.inf)

    @property
    def batch_size(self) -> int:
        """Transitions per PPO iteration."""
        return self.num_envs * self.ppo.n_steps

    @property
    def iterations(self) -> int:
        """PPO iterations needed to reach ``steps``: a run trains whole iterations."""
        return -(-self.steps // self.batch_size)

    @property
    def trained_steps(self) -> int:
        """Environment steps a run takes: ``steps`` rounded up to whole PPO iterations."""
        return self.iterations * self.batch_size


#: The two starts of a run and the PPO constants that suit each; everything else at
#: :class:`TrainCfg`'s defaults.
#:
#: * ``"scratch"``: random networks, Adam rate 3e-4 shared by the actor and the critic, target
#:   KL 0.01, initial log std -0.5.
#: * ``"warm"``: the clone of the reference and the pretrained critic. A small initial log std,
#:   -2.0 (std 0.14 in action units), so that PPO explores around the clone rather than
#:   destroying it; a small rate, 1e-5, so that the first iteration, before the adaptive
#:   schedule has adapted, does not move the clone more than the later ones; a smaller target
#:   KL, 0.002, so that PPO refines the warm start instead of leaving it; and the critic's own
#:   fixed rate, 1e-3, so that the critic keeps up with the improving policy (with the actor's
#:   small rate it lagged and the policy collapsed: ``docs/training.md`` gives the
#:   measurements).
PRESETS: dict[str, TrainCfg] = {
    "scratch": TrainCfg(
        init="scratch",
        ppo=PpoCfg(lr=3e-4, critic_lr=None, desired_kl=0.01),
        policy=PolicyCfg(init_log_std=-0.5),
    ),
    "warm": TrainCfg(
        init="warm",
        ppo=PpoCfg(lr=1e-5, critic_lr=1e-3, desired_kl=0.002),
        policy=PolicyCfg(init_log_std=-2.0),
    ),
}


def preset(init: Init) -> TrainCfg:
    """The :data:`PRESETS` entry of a start, ``"scratch"`` or ``"warm"``."""
    check_choice("init", init, tuple(PRESETS))
    return PRESETS[init]


@dataclass(frozen=True)
class RunCfg:
    """A whole run: the task the policy learns and the learner; ``<run>/config.json``."""

    #: the task: robot, actuation, reference gait, actions, observations, rewards, physics
    task: TaskCfg = field(default_factory=TaskCfg)
    #: the learner
    train: TrainCfg = field(default_factory=TrainCfg)
    #: Gymnasium id of the environment, made with ``config=task``
    env_id: str = ENV_ID

    def __post_init__(self) -> None:
        check_choice("task.actuation", self.task.actuation, VARIANTS)
        robot_cfg(self.task.robot).check_variant(self.task.actuation)
        selectable = VARIANTS if self.task.actuation == "simplified" else ("complete",)
        if self.train.select_variant not in selectable:
            raise ValueError(
                f"a {self.task.actuation} policy cannot be selected on the "
                f"{self.train.select_variant!r} robot"
            )
