"""``PaperDDPG``: SB3's DDPG with the recipe of Lillicrap et al. (ICLR 2016).

What it changes in SB3's ``DDPG``:

- separate actor and critic learning rates (each a float or a schedule), applied on every
  ``train()`` call (SB3 resets both optimizers to one schedule);
- L2 weight decay on the critic only (done by ``PaperPolicy``'s optimizers);
- the paper's OU noise (theta 0.15, sigma 0.2, dt 1) by default, one process per env; SB3 resets
  the ended env's process at each episode end and all of them at the start of ``learn``;
- batch norm handled in the update: train mode only inside ``train()``, eval mode when acting
  and after ``learn()``; each online network's running statistics are updated once per gradient
  step (the actor loss runs the critic with batch statistics but without updating them); the
  target networks normalize the next states with their own batch statistics
  (``target_batch_norm``, below);
- ``critic_max_grad_norm``: clips the critic's gradient norm before its Adam step (not in the
  paper, whose default None keeps it off; I. Masmitja's 20-arm Reacher recipe clips at 1);
- ``actor_pre_tanh_l2``: an L2 penalty on the actor's pre-tanh outputs in its loss (not in the
  paper; 0.01 by default for low-dimensional observations, a measured departure,
  ``ddpg_sb3.paper.DEFAULT_ACTOR_PRE_TANH_L2``; 0 for pixels and ``recipe="paper-strict"``,
  the paper's loss). Why it exists: a tanh actor whose pre-activations grow
  past ~5 has no gradient left (tanh' < 2e-4), so once saturated it stays saturated even where
  the critic asks for smaller actions (measured on FixedReacher-v0 seed 1; BENCHMARKS.md, the
  saturated-actor diagnosis). The penalty's gradient does not vanish there;
- ``actor_action_l2``: an L2 penalty on the actor's actions (in [-1, 1]) in its loss, as the
  DDPG of Andrychowicz et al. (2017, "Hindsight Experience Replay") uses (``action_l2=1.0``
  there); 0, the paper's loss, by default. Unlike the pre-tanh penalty its gradient vanishes
  with tanh', so it keeps an actor from saturating rather than bringing a saturated one back;
- ``target_q_bounds``: clips the TD target to a range of discounted returns, as HER's DDPG
  clips it to [-1/(1 - gamma), 0] (Andrychowicz et al. 2017, ``clip_return``); off (None), the
  paper's target, by default. A critic whose estimates pass what any policy can get (for
  rewards in [0, 1], 1/(1 - gamma)) is overestimating;
- ``target_network=False``: the paper's ``cntrl`` ablation (replay and batch norm, no target
  network): the TD target uses the online networks, normalizing the next states as the targets
  would (``target_batch_norm``), without gradients and without updating their statistics;
- pixel observations default to ``PixelReplayBuffer`` (each frame stored once, compressed),
  batch 16 and the paper's 1e6 buffer (3-7 GB for 9x64x64 frames);
- faster updates: fused Adam, one ``torch._foreach_lerp_`` for the soft update of all target
  parameters, no critic weight gradients in the actor loss, losses read back once per call,
  the gradient steps and the rollout's actions run as plain tensor functions
  (``fast_update``, ``ddpg_sb3.stacked``: the same calls without the ``nn.Module`` and
  ``torch.optim`` overhead, bitwise the same results), and denormal floats flushed to zero
  (``flush_denormal``): the critic's weight decay drives the weights of dead ReLU units towards
  zero, into the denormal range, where x86 arithmetic on them is several times slower
  (measured: Pendulum updates fell from ~220 to ~80 per second after ~1700 steps without it).

Where the paper is silent, the defaults are named in ``ddpg_sb3.paper`` and each is an option:

- ``target_batch_norm="batch"``: the TD target Q'(s', mu'(s')) normalizes the minibatch of next
  states with the target networks' own batch statistics, as the critic's loss normalizes the
  states. SB3 copies the online running statistics into the targets (``"copy"``), rllab
  soft-updates them (``"polyak"``); either way the targets' hidden layers, whose weights lag the
  online ones by about 1/tau updates, are normalized with statistics of other weights: harmless
  while the online weights move slowly, ruinous when they move fast (measured on Pendulum with the
  L2 on every critic parameter: the target's first-layer variance 90x the copied one after 6k
  steps, where PaperDDPG stayed at random level; BENCHMARKS.md, the recipe study). CrossQ
  (Bhatt et al., ICLR 2024) makes the same point about normalizing both sides of the TD error
  alike.
- ``critic_weight_decay_params="weights"`` (``PaperPolicy``): the L2 covers weight matrices,
  not biases nor batch-norm scale and shift, as rllab's "regularizable" parameters;
- ``actor_loss_batch_norm="batch"``: the critic in the actor loss normalizes with the minibatch's
  statistics, as in its own loss (rllab: running statistics);
- ``learning_starts=10_000`` with ``warmup="policy"``: rllab's 10k transitions of the untrained
  policy plus noise before the first update; ``reward_scale=1``.

Where the default departs from a value the paper states, ``recipe="paper-strict"`` restores it
(``ddpg_sb3.paper``'s ``DEFAULT_*`` constants say why, with the measurements): the critic's L2
(paper 1e-2, default 0), and for low-dimensional observations batch norm (``PaperMlpPolicy``
default off), tau (paper 0.001, default 0.005) and the actor loss (default: plus the pre-tanh
penalty, ``actor_pre_tanh_l2=0.01``). The pixel networks keep batch norm, tau 0.001 and the
paper's actor loss.
"""

from __future__ import annotations

import warnings
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.preprocessing import is_image_space
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from stable_baselines3.common.utils import FloatSchedule, LinearSchedule, update_learning_rate
from stable_baselines3.ddpg.ddpg import DDPG
from torch.nn import functional as F

from ddpg_sb3 import paper
from ddpg_sb3.buffers import PixelReplayBuffer
from ddpg_sb3.noise import ou_dt, paper_action_noise
from ddpg_sb3.policies import PaperCnnPolicy, PaperMlpPolicy, PaperMultiInputPolicy, PaperPolicy
from ddpg_sb3.stacked import (
    NetworkTensors,
    StackedUpdate,
    UnsupportedNetwork,
    UpdateSettings,
    adam_groups,
    check_adam,
    network_plan,
    soft_update,
    td_target,
    with_actor_penalties,
)
from ddpg_sb3.torch_layers import batch_norm_layers, frozen_batch_norm_stats

SelfPaperDDPG = TypeVar("SelfPaperDDPG", bound="PaperDDPG")

PAPER_NOISE = "paper"
"""``action_noise`` default: the paper's OU process, built once the action space is known."""

TARGET_BATCH_NORM = ("copy", "polyak", "batch")
"""Choices of ``PaperDDPG(target_batch_norm=...)``."""
ACTOR_LOSS_BATCH_NORM = ("batch", "running")
"""Choices of ``PaperDDPG(actor_loss_batch_norm=...)``."""
WARMUP = ("uniform", "policy")
"""Choices of ``PaperDDPG(warmup=...)``."""

RECIPES: dict[str, dict[str, Any]] = {
    # The paper's stated values, with the silent choices filled as documented, and the measured
    # departures (ddpg_sb3.paper's DEFAULT_* constants).
    "default": {"policy_kwargs": {}},
    # Every value the paper states, as stated (the same silent choices).
    "paper-strict": {
        "tau": paper.TAU,
        "actor_pre_tanh_l2": 0.0,
        "policy_kwargs": {
            "critic_weight_decay": paper.CRITIC_WEIGHT_DECAY,
            "batch_norm": paper.BATCH_NORM,
        },
    },
}
"""Choices of ``PaperDDPG(recipe=...)``: what each sets where the caller gives no value."""


def _choice(name: str, value: str, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise ValueError(f"{name} must be one of {list(choices)}, got {value!r}")
    return value


def as_schedule(value: float | str | Schedule) -> Schedule:
    """A learning-rate schedule from a float, a callable of the progress remaining, or an
    rl-zoo style ``"lin_<initial>"`` string (linear decay to 0)."""
    if isinstance(value, str):
        kind, _, initial = value.partition("_")
        if kind != "lin" or not initial:
            raise ValueError(f"learning-rate string must look like 'lin_1e-4', got {value!r}")
        return FloatSchedule(LinearSchedule(float(initial), 0.0, 1.0))
    if not callable(value) and value <= 0:
        raise ValueError(f"learning rate must be > 0, got {value}")
    return FloatSchedule(value)


class PaperDDPG(DDPG):
    """DDPG with the paper's recipe (Lillicrap et al., "Continuous control with deep RL").

    :param policy: ``"PaperMlpPolicy"``, ``"PaperCnnPolicy"``, ``"PaperMultiInputPolicy"`` (a goal
        ``Dict``, for ``HerReplayBuffer``) or a ``PaperPolicy`` subclass
    :param env: environment or its registered id
    :param actor_learning_rate: actor Adam learning rate or schedule (the paper: 1e-4)
    :param critic_learning_rate: critic Adam learning rate or schedule (the paper: 1e-3)
    :param buffer_size: replay capacity (default: the paper's 1e6, pixels too, compressed)
    :param learning_starts: steps collected before the first update (not in the paper; default
        10k, as rllab)
    :param warmup: how those steps act: ``"policy"`` (default, rllab: the untrained policy plus
        the noise) or ``"uniform"`` (SB3: uniform random actions, plus the noise)
    :param batch_size: minibatch size (default: the paper's 64; pixels 16)
    :param tau: soft target update coefficient (the paper: 0.001; default: 0.005 for
        low-dimensional observations, a measured departure, ``ddpg_sb3.paper.DEFAULT_TAU``;
        the paper's 0.001 for pixels and ``recipe="paper-strict"``)
    :param gamma: discount (the paper: 0.99)
    :param train_freq: update every ``train_freq`` steps (the paper: every step)
    :param gradient_steps: gradient steps per update (the paper: 1)
    :param action_noise: ``"paper"`` (default) for the paper's OU noise, None for none, or any
        SB3 ``ActionNoise``
    :param replay_buffer_class: default ``ReplayBuffer``, or ``PixelReplayBuffer`` for images
    :param replay_buffer_kwargs: keyword arguments of the replay buffer
    :param optimize_memory_usage: SB3's memory-optimized buffer (loses truncations; prefer the
        pixel buffer)
    :param target_network: False for the paper's ``cntrl`` ablation (no target networks)
    :param target_batch_norm: how the target networks normalize the next states, which the
        paper does not say: ``"copy"`` (running statistics copied from the online networks after
        every update, as SB3 does), ``"polyak"`` (running statistics soft-updated with ``tau``
        like the weights, as rllab does) or ``"batch"`` (each target normalizes the minibatch of
        next states with its own batch statistics, as the online critic does with the states)
    :param actor_loss_batch_norm: how the critic normalizes in the actor loss: ``"batch"`` (the
        minibatch's statistics, as in its own loss) or ``"running"`` (its running statistics,
        as rllab does); either way its statistics are not updated there
    :param reward_scale: factor on the rewards in the TD target (rllab's ``scale_reward``; the
        critic then estimates scaled returns); 1 is the paper's unscaled reward
    :param critic_max_grad_norm: clip the critic's gradients to this total L2 norm before each
        of its optimizer steps (``torch.nn.utils.clip_grad_norm_``, in both update paths);
        None (default) is the paper's unclipped update
    :param target_q_bounds: ``(low, high)``: clip the TD target ``r + gamma Q'`` to this range of
        discounted returns, in reward units (multiplied by ``reward_scale``), e.g. ``(0, 100)``
        for rewards in [0, 1] at gamma 0.99; None (default) is the paper's unclipped target
    :param actor_pre_tanh_l2: weight of ``mean(u ** 2)`` in the actor loss, where ``u`` are the
        actor's outputs before its tanh (over the minibatch and the action dimensions); 0 is the
        paper's loss ``-mean Q(s, mu(s))``. Default: 0.01 for low-dimensional observations, a
        measured departure (``ddpg_sb3.paper.DEFAULT_ACTOR_PRE_TANH_L2``); 0 for pixels and
        ``recipe="paper-strict"``. The logged actor loss includes it.
    :param actor_action_l2: weight of ``mean(mu(s) ** 2)`` in the actor loss, the actions in
        [-1, 1] (over the minibatch and the action dimensions), as HER's DDPG (Andrychowicz et
        al. 2017: ``action_l2=1.0``); 0 (default) is the paper's loss. Logged with it.
    :param flush_denormal: flush denormal floats (< 1.2e-38) to zero during updates, for speed.
        ``torch.set_flush_denormal`` is process-wide and torch offers no way to read it back, so
        it stays on after the first update; False leaves torch's default alone.
    :param fast_update: run the gradient steps and the rollout's actions through
        ``ddpg_sb3.stacked`` (the same ``torch`` calls on the same tensors, without the
        ``nn.Module`` and ``torch.optim`` overhead: bitwise the same results, faster). None
        (default): where the networks and optimizer are supported (``PaperMlpPolicy`` with Adam),
        else the ``nn.Module`` path; True: raise where unsupported; False: never.
    :param tensorboard_log: tensorboard log directory
    :param policy_kwargs: keyword arguments of the policy, e.g. ``dict(batch_norm=False)``
    :param recipe: ``"default"``, or ``"paper-strict"`` for every value the paper states, as
        stated, where the default departs from it (the critic's L2 1e-2; for low-dimensional
        observations also batch norm, tau 0.001 and the actor loss without the pre-tanh
        penalty); explicit arguments win over either
    :param verbose: verbosity
    :param seed: random seed
    :param device: torch device
    :param learning_rate: not accepted: use ``actor_learning_rate`` and ``critic_learning_rate``
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {
        "PaperMlpPolicy": PaperMlpPolicy,
        "PaperCnnPolicy": PaperCnnPolicy,
        "PaperMultiInputPolicy": PaperMultiInputPolicy,
    }
    policy: PaperPolicy

    def __init__(
        self,
        policy: str | type[PaperPolicy],
        env: GymEnv | str | None,
        actor_learning_rate: float | str | Schedule = paper.ACTOR_LEARNING_RATE,
        critic_learning_rate: float | str | Schedule = paper.CRITIC_LEARNING_RATE,
        buffer_size: int | None = None,
        learning_starts: int = paper.LEARNING_STARTS,
        batch_size: int | None = None,
        tau: float | None = None,
        gamma: float = paper.GAMMA,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 1,
        action_noise: ActionNoise | str | None = PAPER_NOISE,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        optimize_memory_usage: bool = False,
        target_network: bool = True,
        target_batch_norm: str = paper.TARGET_BATCH_NORM,
        actor_loss_batch_norm: str = paper.ACTOR_LOSS_BATCH_NORM,
        warmup: str = paper.WARMUP,
        reward_scale: float = 1.0,
        critic_max_grad_norm: float | None = None,
        target_q_bounds: tuple[float, float] | None = None,
        actor_pre_tanh_l2: float | None = None,
        actor_action_l2: float = 0.0,
        flush_denormal: bool = True,
        fast_update: bool | None = None,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        recipe: str = "default",
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
        learning_rate: Any = None,
    ) -> None:
        if learning_rate is not None:
            raise TypeError(
                "PaperDDPG has separate learning rates: pass actor_learning_rate and "
                "critic_learning_rate instead of learning_rate"
            )
        if isinstance(action_noise, str) and action_noise != PAPER_NOISE:
            raise ValueError(
                f"action_noise must be an ActionNoise, None or 'paper', got {action_noise!r}"
            )
        if tau is not None and not 0.0 < tau <= 1.0:
            raise ValueError(f"tau must be in (0, 1], got {tau}")
        for name, weight in (
            ("actor_pre_tanh_l2", actor_pre_tanh_l2),
            ("actor_action_l2", actor_action_l2),
        ):
            if weight is not None and not (np.isfinite(weight) and weight >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {weight}")
        _choice("recipe", recipe, tuple(RECIPES))
        policy_kwargs = {**RECIPES[recipe]["policy_kwargs"], **(policy_kwargs or {})}
        if not reward_scale > 0:
            raise ValueError(f"reward_scale must be > 0, got {reward_scale}")
        if critic_max_grad_norm is not None and not critic_max_grad_norm > 0:
            raise ValueError(
                f"critic_max_grad_norm must be > 0 or None, got {critic_max_grad_norm}"
            )
        if target_q_bounds is not None:
            bounds = tuple(float(b) for b in target_q_bounds)
            if len(bounds) != 2 or not bounds[0] < bounds[1]:
                raise ValueError(
                    f"target_q_bounds must be (low, high) with low < high, got {target_q_bounds}"
                )
            target_q_bounds = bounds  # type: ignore[assignment]
        super().__init__(
            policy=policy,
            env=env,  # type: ignore[arg-type]
            # SB3 needs one rate; the critic's stands for it in logs and in the policy's build.
            learning_rate=1.0,  # replaced by _setup_lr_schedule
            buffer_size=paper.BUFFER_SIZE if buffer_size is None else buffer_size,
            learning_starts=learning_starts,
            batch_size=paper.BATCH_SIZE if batch_size is None else batch_size,
            tau=paper.TAU if tau is None else tau,  # resolved below, once the spaces are known
            gamma=gamma,
            train_freq=train_freq,
            gradient_steps=gradient_steps,
            action_noise=action_noise,  # type: ignore[arg-type]
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=optimize_memory_usage,
            tensorboard_log=tensorboard_log,
            policy_kwargs=policy_kwargs,
            verbose=verbose,
            seed=seed,
            device=device,
            _init_setup_model=False,
        )
        self.actor_learning_rate = actor_learning_rate
        self.critic_learning_rate = critic_learning_rate
        self.learning_rate = critic_learning_rate
        self.recipe = recipe
        self.target_network = target_network
        self.target_batch_norm = _choice("target_batch_norm", target_batch_norm, TARGET_BATCH_NORM)
        self.actor_loss_batch_norm = _choice(
            "actor_loss_batch_norm", actor_loss_batch_norm, ACTOR_LOSS_BATCH_NORM
        )
        self.warmup = _choice("warmup", warmup, WARMUP)
        self.reward_scale = reward_scale
        self.critic_max_grad_norm = critic_max_grad_norm
        self.target_q_bounds = target_q_bounds
        self.actor_action_l2 = actor_action_l2
        self.flush_denormal = flush_denormal
        self.fast_update = fast_update
        # Pixel defaults (on load without an env the saved values replace these).
        observation_space = getattr(self, "observation_space", None)
        pixels = observation_space is not None and is_image_space(
            observation_space, check_channels=False
        )
        if tau is None:
            # The low-dimensional networks' measured departure (paper.DEFAULT_TAU); pixels and
            # "paper-strict" keep the paper's.
            tau = RECIPES[recipe].get("tau", paper.TAU if pixels else paper.DEFAULT_TAU)
        self.tau = tau
        if actor_pre_tanh_l2 is None:
            # The low-dimensional networks' measured departure (paper.DEFAULT_ACTOR_PRE_TANH_L2);
            # pixels and "paper-strict" keep the paper's loss.
            actor_pre_tanh_l2 = RECIPES[recipe].get(
                "actor_pre_tanh_l2", 0.0 if pixels else paper.DEFAULT_ACTOR_PRE_TANH_L2
            )
        self.actor_pre_tanh_l2 = actor_pre_tanh_l2
        if pixels:
            if buffer_size is None:
                self.buffer_size = paper.PIXEL_BUFFER_SIZE
            if batch_size is None:
                self.batch_size = paper.PIXEL_BATCH_SIZE
            if replay_buffer_class is None and not optimize_memory_usage:
                self.replay_buffer_class = PixelReplayBuffer
        if _init_setup_model:
            self._setup_model()

    def _setup_lr_schedule(self) -> None:
        self.actor_lr_schedule = as_schedule(self.actor_learning_rate)
        self.critic_lr_schedule = as_schedule(self.critic_learning_rate)
        self.lr_schedule = self.critic_lr_schedule

    def _setup_model(self) -> None:
        if not (isinstance(self.policy_class, type) and issubclass(self.policy_class, PaperPolicy)):
            raise TypeError(
                "PaperDDPG needs a PaperPolicy (PaperMlpPolicy, PaperCnnPolicy, "
                f"PaperMultiInputPolicy), got {self.policy_class}"
            )
        batch_norm = self.policy_kwargs.get("batch_norm", self.policy_class.default_batch_norm)
        if batch_norm and self.batch_size < 2:
            raise ValueError(f"batch norm needs batch_size >= 2, got {self.batch_size}")
        if self.action_noise == PAPER_NOISE:
            assert isinstance(self.action_space, spaces.Box)
            self.action_noise = paper_action_noise(int(self.action_space.shape[0]), self.n_envs)
        dt = ou_dt(self.action_noise)
        if dt is not None and dt != paper.OU_DT:
            warnings.warn(
                f"OrnsteinUhlenbeckActionNoise has dt={dt}; the paper's process is discrete "
                "(dt=1). "
                "SB3 and rl_zoo3 default to dt=0.01, a much smaller and slower noise: use "
                "ddpg_sb3.paper_action_noise or action_noise='paper'",
                stacklevel=2,
            )
        super()._setup_model()
        # The policy built both optimizers with the critic's rate: give each its own.
        progress = self._current_progress_remaining
        update_learning_rate(self.actor.optimizer, self.actor_lr_schedule(progress))
        update_learning_rate(self.critic.optimizer, self.critic_lr_schedule(progress))

        # Flat tensor lists for the fused soft update and the statistics copy.
        self._online_params = [*self.actor.parameters(), *self.critic.parameters()]
        self._target_params = [*self.actor_target.parameters(), *self.critic_target.parameters()]
        online_stats = [*self.actor.buffers(), *self.critic.buffers()]
        target_stats = [*self.actor_target.buffers(), *self.critic_target.buffers()]
        # Running means and variances (soft-updated by "polyak") apart from the batch counters.
        self._online_stats = [t for t in online_stats if t.is_floating_point()]
        self._target_stats = [t for t in target_stats if t.is_floating_point()]
        self._online_counters = [t for t in online_stats if not t.is_floating_point()]
        self._target_counters = [t for t in target_stats if not t.is_floating_point()]
        self._target_bn_layers = [
            *batch_norm_layers(self.actor_target),
            *batch_norm_layers(self.critic_target),
        ]
        self._online_bn_layers = [*batch_norm_layers(self.actor), *batch_norm_layers(self.critic)]
        self._actor_params = list(self.actor.parameters())
        self._stacked = self._make_stacked_update()

    def _make_stacked_update(self) -> StackedUpdate | None:
        """The functional update of ``fast_update`` over this model's own tensors, or None."""
        if self.fast_update is False:
            return None
        try:
            check_adam(self.actor.optimizer)
            check_adam(self.critic.optimizer)
            actor_plan, critic_plan = network_plan(self.actor), network_plan(self.critic)
        except UnsupportedNetwork as error:
            if self.fast_update:
                raise ValueError(f"fast_update=True is not possible here: {error}") from error
            return None
        return StackedUpdate(
            actor_plan,
            critic_plan,
            NetworkTensors.of(self.actor),
            NetworkTensors.of(self.critic),
            NetworkTensors.of(self.actor_target),
            NetworkTensors.of(self.critic_target),
            UpdateSettings.of(self),
            stacked=False,
        )

    def _current_stacked(self) -> StackedUpdate | None:
        """``_stacked``, rebuilt if the networks got new batch-norm buffers (``policy.to``)."""
        if self._stacked is not None and not self._stacked.is_current():
            self._stacked = self._make_stacked_update()
        return self._stacked

    def _excluded_save_params(self) -> list[str]:
        return [
            *super()._excluded_save_params(),
            "_online_params",
            "_target_params",
            "_online_stats",
            "_target_stats",
            "_online_counters",
            "_target_counters",
            "_target_bn_layers",
            "_online_bn_layers",
            "_actor_params",
            "_stacked",
            "actor_batch_norm_stats",
            "critic_batch_norm_stats",
            "actor_batch_norm_stats_target",
            "critic_batch_norm_stats_target",
        ]

    def _update_learning_rate(self, optimizers: Any = None) -> None:
        """Set each optimizer from its own schedule (SB3's version sets both from one)."""
        progress = self._current_progress_remaining
        actor_lr = self.actor_lr_schedule(progress)
        critic_lr = self.critic_lr_schedule(progress)
        update_learning_rate(self.actor.optimizer, actor_lr)
        update_learning_rate(self.critic.optimizer, critic_lr)
        self.logger.record("train/actor_learning_rate", actor_lr)
        self.logger.record("train/critic_learning_rate", critic_lr)

    def _sample_action(
        self, learning_starts: int, action_noise: ActionNoise | None = None, n_envs: int = 1
    ) -> tuple[np.ndarray, np.ndarray]:
        # warmup="policy": the untrained policy (plus noise) acts from the first step.
        if self.warmup == "policy":
            learning_starts = 0
        stacked = self._current_stacked()
        if stacked is None or self.num_timesteps < learning_starts:
            return super()._sample_action(learning_starts, action_noise, n_envs)
        # SB3's steps without predict()'s per-call checks: the actor in eval mode on the
        # (vectorized, Box) observations, unscaled to the action space as predict() returns it,
        # then scaled back, noised and clipped in [-1, 1].
        assert self._last_obs is not None, "self._last_obs was not set"
        actions = stacked.act(th.as_tensor(self._last_obs, device=self.device))
        actions = actions.cpu().numpy().reshape((-1, *self.action_space.shape))
        unscaled_action = self.policy.unscale_action(actions)
        scaled_action = self.policy.scale_action(unscaled_action)
        if action_noise is not None:
            scaled_action = np.clip(scaled_action + action_noise(), -1, 1)
        return self.policy.unscale_action(scaled_action), scaled_action

    def _next_q(self, next_observations: th.Tensor) -> th.Tensor:
        """Q'(s', mu'(s')) without gradients: the target networks (for ``cntrl``, the online
        ones), normalizing the next states as ``target_batch_norm`` says (their own batch
        statistics, or running statistics) and updating no statistics."""
        if self.target_network:
            actor, critic, layers = self.actor_target, self.critic_target, self._target_bn_layers
        else:
            actor, critic, layers = self.actor, self.critic, self._online_bn_layers
        if self.target_batch_norm == "batch":
            with frozen_batch_norm_stats(layers):
                return critic.q1_forward(next_observations, actor(next_observations))
        if self.target_network:  # targets are always in eval mode: running statistics
            return critic.q1_forward(next_observations, actor(next_observations))
        self.policy.set_training_mode(False)
        try:
            return critic.q1_forward(next_observations, actor(next_observations))
        finally:
            self.policy.set_training_mode(True)

    def _actor_loss(self, observations: th.Tensor) -> th.Tensor:
        """-mean Q(s, mu(s)), plus ``actor_pre_tanh_l2`` times the mean squared pre-tanh output
        and ``actor_action_l2`` times the mean squared action:
        the actor normalizes with (and updates) its batch statistics; the critic normalizes as
        ``actor_loss_batch_norm`` says, without updating its statistics."""
        pre_tanh = self.actor.pre_tanh(observations)
        actions = th.tanh(pre_tanh)  # the actor's forward, keeping its pre-tanh outputs
        critic = self.critic
        if self.actor_loss_batch_norm == "running":
            critic.set_training_mode(False)
            try:
                loss = -critic.q1_forward(observations, actions).mean()
            finally:
                critic.set_training_mode(True)
        else:
            with critic.frozen_batch_norm_stats():
                loss = -critic.q1_forward(observations, actions).mean()
        return with_actor_penalties(
            loss, pre_tanh, actions, self.actor_pre_tanh_l2, self.actor_action_l2
        )

    def _update_targets(self) -> None:
        """Soft update theta' <- tau theta + (1 - tau) theta', and the targets' running
        statistics as ``target_batch_norm`` says."""
        soft_update(
            self._target_params,
            self._online_params,
            self._target_stats,
            self._online_stats,
            self._target_counters,
            self._online_counters,
            self.tau,
            self.target_batch_norm,
        )

    def _train_stacked(self, gradient_steps: int, batch_size: int) -> None:
        """``train()`` on ``fast_update``'s functional update (``ddpg_sb3.stacked``): the steps
        of the ``nn.Module`` loop below, call for call, on the same tensors and optimizer state;
        the networks' train/eval modes are not touched (they stay in eval mode)."""
        self._update_learning_rate()
        if self.flush_denormal:
            th.set_flush_denormal(True)
        update = self._current_stacked()
        assert update is not None
        update.settings = UpdateSettings.of(self)  # the options as they are now
        critic_optim = adam_groups(self.critic.optimizer, update.critic.params)
        actor_optim = adam_groups(self.actor.optimizer, update.actor.params)
        critic_losses, actor_losses = [], []
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            critic_loss, actor_loss = update.step(
                data.observations,
                data.actions,
                data.next_observations,
                data.rewards,
                data.dones,
                data.discounts if data.discounts is not None else self.gamma,
                critic_optim,
                actor_optim,
            )
            critic_losses.append(critic_loss)
            actor_losses.append(actor_loss)
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        if critic_losses:
            self.logger.record("train/critic_loss", th.stack(critic_losses).mean().item())
            self.logger.record("train/actor_loss", th.stack(actor_losses).mean().item())

    def train(self, gradient_steps: int, batch_size: int = paper.BATCH_SIZE) -> None:
        if self._stacked is not None:
            return self._train_stacked(gradient_steps, batch_size)
        actor, critic = self.actor, self.critic
        self._update_learning_rate()
        if self.flush_denormal:
            th.set_flush_denormal(True)
        # Train mode (batch statistics) only for the online networks' forward passes below.
        self.policy.set_training_mode(True)
        critic_losses, actor_losses = [], []
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            discounts = data.discounts if data.discounts is not None else self.gamma

            with th.no_grad():
                next_q = self._next_q(data.next_observations)
                target_q = td_target(
                    data.rewards,
                    data.dones,
                    discounts,
                    next_q,
                    self.reward_scale,
                    self.target_q_bounds,
                )

            # Critic step: the only pass that updates the critic's running statistics.
            critic_loss = F.mse_loss(critic.q1_forward(data.observations, data.actions), target_q)
            critic.optimizer.zero_grad(set_to_none=True)
            critic_loss.backward()
            if self.critic_max_grad_norm is not None:
                th.nn.utils.clip_grad_norm_(critic.parameters(), self.critic_max_grad_norm)
            critic.optimizer.step()

            # Actor step: the only pass that updates the actor's running statistics.
            actor_loss = self._actor_loss(data.observations)
            actor.optimizer.zero_grad(set_to_none=True)
            # Gradients for the actor only: the critic's weight gradients would be discarded.
            actor_loss.backward(inputs=self._actor_params)
            actor.optimizer.step()

            if self.target_network:
                with th.no_grad():
                    self._update_targets()
            critic_losses.append(critic_loss.detach())
            actor_losses.append(actor_loss.detach())
        # Back to eval mode: acting, predict and anything after learn() see running statistics.
        self.policy.set_training_mode(False)

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        if critic_losses:
            self.logger.record("train/critic_loss", th.stack(critic_losses).mean().item())
            self.logger.record("train/actor_loss", th.stack(actor_losses).mean().item())

    def learn(
        self: SelfPaperDDPG,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "PaperDDPG",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfPaperDDPG:
        try:
            return super().learn(
                total_timesteps=total_timesteps,
                callback=callback,
                log_interval=log_interval,
                tb_log_name=tb_log_name,
                reset_num_timesteps=reset_num_timesteps,
                progress_bar=progress_bar,
            )
        finally:
            self.policy.set_training_mode(False)
