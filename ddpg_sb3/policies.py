"""The paper's actor and critic networks as SB3 policies (``PaperMlpPolicy``, ``PaperCnnPolicy``).

Low-dimensional networks (Lillicrap et al., section 7):

- actor: BN(state) -> 400 -> BN -> ReLU -> 300 -> BN -> ReLU -> action -> tanh
- critic: BN(state) -> 400 -> BN -> ReLU -> [concat action] -> 300 -> ReLU -> 1

Pixel networks: BN(image) -> 3 x (conv 32 -> BN -> ReLU) -> flatten, then 200 -> BN -> ReLU ->
200 -> BN -> ReLU -> action -> tanh for the actor; the critic concatenates the action with the
conv features, then 200 -> ReLU -> 200 -> ReLU -> 1 ("actions were not included until the
fully-connected layers").

Batch norm is on the state input, after every actor layer, and after every critic layer before
the action input. As in Ioffe and Szegedy, a layer that batch norm follows has no bias (the mean
subtraction cancels it), and the input's batch norm only standardizes (the first layer absorbs a
scale and shift): parameters with a zero gradient would only collect Adam's normalized rounding
noise, a random walk that the running statistics must then follow. Final layers are initialized
U[-3e-3, 3e-3] (pixels U[-3e-4, 3e-4]), all others U[-1/sqrt(fan_in), 1/sqrt(fan_in)].
"""

from __future__ import annotations

from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BaseModel, BasePolicy
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, get_actor_critic_arch
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from stable_baselines3.td3.policies import TD3Policy
from torch import nn

from ddpg_sb3 import paper
from ddpg_sb3.torch_layers import (
    BatchNorm1d,
    PaperCnnExtractor,
    PaperMlpExtractor,
    batch_norm_layers,
    fan_in_uniform_,
    final_uniform_,
    frozen_batch_norm_stats,
)

WEIGHT_DECAY_PARAMS = ("weights", "hidden_weights", "all")
"""Choices of ``PaperPolicy(critic_weight_decay_params=...)``."""


def weight_decay_groups(
    network: nn.Module, which: str
) -> tuple[list[nn.Parameter], list[nn.Parameter]]:
    """Split ``network``'s parameters into (decayed, not decayed) for ``which`` of
    ``WEIGHT_DECAY_PARAMS``: weight matrices of linear and conv layers (``"weights"``), the same
    without the last linear layer, the Q output (``"hidden_weights"``), or everything (``"all"``).
    """
    if which == "all":
        return list(network.parameters()), []
    layers = [m for m in network.modules() if isinstance(m, nn.Linear | nn.Conv2d)]
    if which == "hidden_weights":
        layers = layers[:-1]
    decayed_ids = {id(layer.weight) for layer in layers}
    decayed = [p for p in network.parameters() if id(p) in decayed_ids]
    free = [p for p in network.parameters() if id(p) not in decayed_ids]
    return decayed, free


def _dense_block(
    in_dim: int,
    out_dim: int,
    activation_fn: type[nn.Module],
    batch_norm: bool,
    layer_norm: bool = False,
) -> list[nn.Module]:
    # Batch norm subtracts each feature's mean over the batch: a bias before it has no effect
    # and a zero gradient. Layer norm subtracts each sample's mean over the features, which
    # cancels only the bias's own mean: the bias stays.
    linear = nn.Linear(in_dim, out_dim, bias=not batch_norm)
    fan_in_uniform_(linear)
    block: list[nn.Module] = [linear]
    if batch_norm:
        block.append(BatchNorm1d(out_dim))
    if layer_norm:
        block.append(nn.LayerNorm(out_dim))
    block.append(activation_fn())
    return block


class PaperActor(BasePolicy):
    """Deterministic actor mu(s): the features extractor (input batch norm, or the pixel conv
    stack), dense layers each followed by batch norm and the activation, and a tanh output.

    :param observation_space: observation space
    :param action_space: action space (a ``Box``; outputs are in [-1, 1], rescaled by SB3)
    :param net_arch: hidden layer sizes
    :param features_extractor: the network's own (unshared) features extractor
    :param features_dim: output size of the features extractor
    :param activation_fn: hidden activation (the paper: ReLU)
    :param batch_norm: batch norm after every hidden layer
    :param layer_norm: layer norm (with scale and shift) after every hidden layer, before the
        activation
    :param final_layer_init: bound of the uniform init of the output layer
    :param normalize_images: divide images by 255
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        activation_fn: type[nn.Module] = nn.ReLU,
        batch_norm: bool = True,
        layer_norm: bool = False,
        final_layer_init: float = paper.FINAL_LAYER_INIT,
        normalize_images: bool = True,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            features_extractor=features_extractor,
            normalize_images=normalize_images,
            squash_output=True,
        )
        self.layer_norm = layer_norm
        self.net_arch = net_arch
        self.features_dim = features_dim
        self.activation_fn = activation_fn
        self.batch_norm = batch_norm
        self.final_layer_init = final_layer_init

        layers: list[nn.Module] = []
        in_dim = features_dim
        for size in net_arch:
            layers += _dense_block(in_dim, size, activation_fn, batch_norm, layer_norm)
            in_dim = size
        out = nn.Linear(in_dim, get_action_dim(action_space))
        final_uniform_(out, final_layer_init)
        self.mu = nn.Sequential(*layers, out, nn.Tanh())

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            dict(
                net_arch=self.net_arch,
                features_dim=self.features_dim,
                activation_fn=self.activation_fn,
                features_extractor=self.features_extractor,
                batch_norm=self.batch_norm,
                layer_norm=self.layer_norm,
                final_layer_init=self.final_layer_init,
            )
        )
        return data

    def forward(self, obs: th.Tensor) -> th.Tensor:
        return self.mu(self.extract_features(obs, self.features_extractor))

    def pre_tanh(self, obs: th.Tensor) -> th.Tensor:
        """The outputs before the final tanh (``forward`` is their tanh)."""
        *body, _tanh = self.mu
        features = self.extract_features(obs, self.features_extractor)
        for layer in body:
            features = layer(features)
        return features

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        # DDPG's policy is deterministic: exploration noise is added by the algorithm.
        return self(observation)


class PaperCritic(BaseModel):
    """Q(s, a) with the action entering after ``action_layer`` state-only hidden layers.

    The features extractor and the state-only layers carry batch norm; the layers after the
    action input do not. ``forward`` returns a 1-tuple, like SB3's ``ContinuousCritic``.

    :param observation_space: observation space
    :param action_space: action space
    :param net_arch: hidden layer sizes
    :param features_extractor: the network's own (unshared) features extractor
    :param features_dim: output size of the features extractor
    :param action_layer: number of hidden layers before the action input (low-dim: 1, i.e. the
        action enters at the 2nd hidden layer; pixels: 0)
    :param activation_fn: hidden activation (the paper: ReLU)
    :param batch_norm: batch norm after every hidden layer before the action input
    :param layer_norm: layer norm (with scale and shift) after every hidden layer, before and
        after the action input, before the activation
    :param final_layer_init: bound of the uniform init of the output layer
    :param normalize_images: divide images by 255
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        action_layer: int = paper.CRITIC_ACTION_LAYER,
        activation_fn: type[nn.Module] = nn.ReLU,
        batch_norm: bool = True,
        layer_norm: bool = False,
        final_layer_init: float = paper.FINAL_LAYER_INIT,
        normalize_images: bool = True,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            features_extractor=features_extractor,
            normalize_images=normalize_images,
        )
        if not 0 <= action_layer <= len(net_arch):
            raise ValueError(
                f"action_layer={action_layer} must be between 0 and len(net_arch)={len(net_arch)}"
            )
        self.action_layer = action_layer
        self.batch_norm = batch_norm
        self.layer_norm = layer_norm
        state_layers: list[nn.Module] = []
        in_dim = features_dim
        for size in net_arch[:action_layer]:
            state_layers += _dense_block(in_dim, size, activation_fn, batch_norm, layer_norm)
            in_dim = size
        joint_layers: list[nn.Module] = []
        in_dim += get_action_dim(action_space)
        for size in net_arch[action_layer:]:
            joint_layers += _dense_block(
                in_dim, size, activation_fn, batch_norm=False, layer_norm=layer_norm
            )
            in_dim = size
        out = nn.Linear(in_dim, 1)
        final_uniform_(out, final_layer_init)
        self.state_net = nn.Sequential(*state_layers)
        self.q_net = nn.Sequential(*joint_layers, out)
        # Plain list (not registered again as submodules): the layers whose statistics the actor
        # loss must not update.
        self._bn_layers = batch_norm_layers(self)

    def q1_forward(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        state = self.state_net(self.extract_features(obs, self.features_extractor))
        return self.q_net(th.cat([state, actions], dim=1))

    def forward(self, obs: th.Tensor, actions: th.Tensor) -> tuple[th.Tensor, ...]:
        return (self.q1_forward(obs, actions),)

    def frozen_batch_norm_stats(self):
        """Context in which train-mode batch norm uses batch statistics without updating the
        running ones: the actor loss evaluates Q(s, mu(s)) on the minibatch the critic was just
        trained on, and must not update the critic's statistics a second time."""
        return frozen_batch_norm_stats(self._bn_layers)


class PaperPolicy(TD3Policy):
    """Actor, critic and their targets with the paper's architecture, and their optimizers.

    Both optimizers are created with the same ``optimizer_kwargs``; the critic alone gets
    ``weight_decay=critic_weight_decay`` (Adam's coupled L2, as in the paper) on the parameters
    that ``critic_weight_decay_params`` names. With the default
    ``torch.optim.Adam`` the fused implementation is used unless ``optimizer_kwargs`` chooses.
    Learning rates are set by ``PaperDDPG`` (one schedule per network).

    :param observation_space: observation space
    :param action_space: action space
    :param lr_schedule: schedule for the initial learning rate of both optimizers (``PaperDDPG``
        then sets each optimizer from its own schedule)
    :param net_arch: hidden sizes, a list for both networks or ``dict(pi=[...], qf=[...])``
        (default: the paper's 400-300, pixels 200-200)
    :param activation_fn: hidden activation (the paper: ReLU)
    :param batch_norm: batch norm on the state input, every actor layer and the critic layers
        before the action input, as the paper (default: the class's ``default_batch_norm``:
        ``PaperCnnPolicy`` on, ``PaperMlpPolicy`` off, a measured departure, see
        ``ddpg_sb3.paper.DEFAULT_BATCH_NORM``; ``recipe="paper-strict"`` turns it on)
    :param layer_norm: layer norm with scale and shift after every hidden layer of both
        networks, before the activation, as OpenAI baselines' DDPG (``layer_norm=True`` there by
        default; not in the paper). Default off; not with ``batch_norm``
    :param critic_weight_decay: L2 weight decay of the critic (default 0, a measured departure
        from the paper's 1e-2: see ``ddpg_sb3.paper.DEFAULT_CRITIC_WEIGHT_DECAY``)
    :param critic_weight_decay_params: which critic parameters the L2 covers, which the paper
        does not say: ``"weights"`` (default: every weight matrix, output layer included, never
        biases or batch-norm scale and shift; rllab's "regularizable" parameters),
        ``"hidden_weights"`` (the hidden layers' weight matrices only; OpenAI baselines) or
        ``"all"`` (every parameter, as Adam's ``weight_decay`` over ``critic.parameters()``)
    :param batch_norm_momentum: momentum of the batch-norm running statistics (default 0.1: the
        paper does not say; Torch7, Lasagne/rllab and PyTorch use 0.1, TensorFlow's layers 0.01
        or 0.001)
    :param critic_action_layer: critic hidden layers before the action input (default: low-dim 1,
        pixels 0)
    :param final_layer_init: bound of the output layers' uniform init (default: 3e-3, pixels 3e-4)
    :param features_extractor_class: input network (default: the class's
        ``default_features_extractor_class``); receives ``batch_norm`` as keyword argument
    :param features_extractor_kwargs: its other keyword arguments
    :param normalize_images: divide images by 255
    :param optimizer_class: optimizer (default Adam)
    :param optimizer_kwargs: optimizer keyword arguments shared by both networks; must not contain
        ``weight_decay`` (use ``critic_weight_decay``)
    :param n_critics: must be 1 (DDPG has one critic)
    :param share_features_extractor: must be False (actor and critic have separate inputs)
    """

    actor: PaperActor
    actor_target: PaperActor
    critic: PaperCritic
    critic_target: PaperCritic

    default_net_arch: tuple[int, ...] = paper.HIDDEN_SIZES
    default_critic_action_layer: int = paper.CRITIC_ACTION_LAYER
    default_final_layer_init: float = paper.FINAL_LAYER_INIT
    default_features_extractor_class: type[BaseFeaturesExtractor] = PaperMlpExtractor
    default_batch_norm: bool = paper.DEFAULT_BATCH_NORM

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        batch_norm: bool | None = None,
        layer_norm: bool = False,
        critic_weight_decay: float = paper.DEFAULT_CRITIC_WEIGHT_DECAY,
        critic_weight_decay_params: str = paper.CRITIC_WEIGHT_DECAY_PARAMS,
        batch_norm_momentum: float = paper.BATCH_NORM_MOMENTUM,
        critic_action_layer: int | None = None,
        final_layer_init: float | None = None,
        features_extractor_class: type[BaseFeaturesExtractor] | None = None,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        n_critics: int = 1,
        share_features_extractor: bool = False,
    ) -> None:
        if n_critics != 1:
            raise ValueError(
                f"PaperPolicy has exactly one critic (DDPG), got n_critics={n_critics}"
            )
        if share_features_extractor:
            raise ValueError(
                "PaperPolicy does not share the features extractor between actor and critic"
            )
        if optimizer_kwargs and "weight_decay" in optimizer_kwargs:
            raise ValueError(
                "optimizer_kwargs['weight_decay'] would apply to the actor too; the paper decays "
                "the critic only: pass critic_weight_decay instead"
            )
        if features_extractor_kwargs and "batch_norm" in features_extractor_kwargs:
            raise ValueError("pass batch_norm to the policy, not in features_extractor_kwargs")
        if critic_weight_decay < 0:
            raise ValueError(f"critic_weight_decay must be >= 0, got {critic_weight_decay}")
        if critic_weight_decay_params not in WEIGHT_DECAY_PARAMS:
            raise ValueError(
                f"critic_weight_decay_params must be one of {sorted(WEIGHT_DECAY_PARAMS)}, "
                f"got {critic_weight_decay_params!r}"
            )
        if not 0.0 < batch_norm_momentum <= 1.0:
            raise ValueError(f"batch_norm_momentum must be in (0, 1], got {batch_norm_momentum}")
        # TD3Policy.__init__ builds its own networks; the shared part lives in BasePolicy.
        if features_extractor_class is None:
            features_extractor_class = self.default_features_extractor_class
        BasePolicy.__init__(
            self,
            observation_space,
            action_space,
            features_extractor_class,
            features_extractor_kwargs,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            squash_output=True,
            normalize_images=normalize_images,
        )
        if net_arch is None:
            net_arch = list(self.default_net_arch)
        self.net_arch = net_arch
        self.actor_arch, self.critic_arch = get_actor_critic_arch(net_arch)
        self.activation_fn = activation_fn
        self.batch_norm = self.default_batch_norm if batch_norm is None else batch_norm
        if layer_norm and self.batch_norm:
            raise ValueError(
                "layer_norm=True with batch norm on would normalize every hidden layer twice: "
                "pass batch_norm=False with it"
            )
        self.layer_norm = layer_norm
        self.critic_weight_decay = critic_weight_decay
        self.critic_weight_decay_params = critic_weight_decay_params
        self.batch_norm_momentum = batch_norm_momentum
        self.critic_action_layer = (
            self.default_critic_action_layer if critic_action_layer is None else critic_action_layer
        )
        self.final_layer_init = (
            self.default_final_layer_init if final_layer_init is None else final_layer_init
        )
        self.n_critics = 1
        self.share_features_extractor = False
        self._build(lr_schedule)

    def make_features_extractor(self) -> BaseFeaturesExtractor:
        return self.features_extractor_class(
            self.observation_space, batch_norm=self.batch_norm, **self.features_extractor_kwargs
        )

    def _network_kwargs(self, features_extractor: BaseFeaturesExtractor | None) -> dict[str, Any]:
        """What the actor and the critic are both built with (their own extractor each)."""
        extractor = features_extractor or self.make_features_extractor()
        return {
            "observation_space": self.observation_space,
            "action_space": self.action_space,
            "features_extractor": extractor,
            "features_dim": extractor.features_dim,
            "activation_fn": self.activation_fn,
            "batch_norm": self.batch_norm,
            "layer_norm": self.layer_norm,
            "final_layer_init": self.final_layer_init,
            "normalize_images": self.normalize_images,
        }

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> PaperActor:
        return PaperActor(net_arch=self.actor_arch, **self._network_kwargs(features_extractor)).to(
            self.device
        )

    def make_critic(self, features_extractor: BaseFeaturesExtractor | None = None) -> PaperCritic:
        return PaperCritic(
            net_arch=self.critic_arch,
            action_layer=self.critic_action_layer,
            **self._network_kwargs(features_extractor),
        ).to(self.device)

    def _optimizer_kwargs(self) -> dict[str, Any]:
        kwargs = dict(self.optimizer_kwargs)
        # Fused Adam does the whole update in one kernel: the optimizer step is a large share of
        # an update of these small networks on a CPU.
        if self.optimizer_class in (th.optim.Adam, th.optim.AdamW) and not (
            {"fused", "foreach"} & kwargs.keys()
        ):
            kwargs["fused"] = True
        return kwargs

    def _build(self, lr_schedule: Schedule) -> None:
        self.actor = self.make_actor()
        self.actor_target = self.make_actor()
        self.actor_target.load_state_dict(self.actor.state_dict())
        self.critic = self.make_critic()
        self.critic_target = self.make_critic()
        self.critic_target.load_state_dict(self.critic.state_dict())
        for layer in batch_norm_layers(self):
            layer.momentum = self.batch_norm_momentum

        kwargs = self._optimizer_kwargs()
        self.actor.optimizer = self.optimizer_class(
            self.actor.parameters(),
            lr=lr_schedule(1),  # type: ignore[call-arg]
            **kwargs,
        )
        decayed, free = weight_decay_groups(self.critic, self.critic_weight_decay_params)
        self.critic.optimizer = self.optimizer_class(
            [
                {"params": decayed, "weight_decay": self.critic_weight_decay},
                {"params": free, "weight_decay": 0.0},
            ],
            lr=lr_schedule(1),  # type: ignore[call-arg]
            **kwargs,
        )
        # Targets are only evaluated (eval mode, no gradients); they follow the online networks
        # through PaperDDPG's soft update.
        for target in (self.actor_target, self.critic_target):
            target.set_training_mode(False)
            target.requires_grad_(False)
        # Act in eval mode from the start: a batch of one in train-mode batch norm raises.
        self.set_training_mode(False)

    def train(self, mode: bool = True) -> PaperPolicy:
        """``nn.Module.train`` that keeps the targets in eval mode: a target in train mode would
        normalize with batch statistics and update its running ones."""
        super().train(mode)
        self.actor_target.train(False)
        self.critic_target.train(False)
        return self

    def set_training_mode(self, mode: bool) -> None:
        """Train (batch statistics) or eval (running statistics) mode for actor and critic.

        A no-op when both are already in ``mode``: SB3 sets the mode before every action and
        every update, and walking the module tree each time is a measurable share of a step.
        """
        if self.training == mode and self.actor.training == mode and self.critic.training == mode:
            return
        super().set_training_mode(mode)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = BasePolicy._get_constructor_parameters(self)
        data.update(
            dict(
                net_arch=self.net_arch,
                activation_fn=self.activation_fn,
                batch_norm=self.batch_norm,
                layer_norm=self.layer_norm,
                critic_weight_decay=self.critic_weight_decay,
                critic_weight_decay_params=self.critic_weight_decay_params,
                batch_norm_momentum=self.batch_norm_momentum,
                critic_action_layer=self.critic_action_layer,
                final_layer_init=self.final_layer_init,
                lr_schedule=self._dummy_schedule,  # not needed to load the policy alone
                optimizer_class=self.optimizer_class,
                optimizer_kwargs=self.optimizer_kwargs,
                features_extractor_class=self.features_extractor_class,
                features_extractor_kwargs=self.features_extractor_kwargs,
                n_critics=1,
                share_features_extractor=False,
            )
        )
        return data


class PaperMlpPolicy(PaperPolicy):
    """The paper's low-dimensional networks: 400-300, action into the critic's 2nd layer;
    without batch norm by default (``ddpg_sb3.paper.DEFAULT_BATCH_NORM`` says why)."""


class PaperMultiInputPolicy(PaperPolicy):
    """``PaperMlpPolicy``'s networks on a goal-conditioned ``Dict`` observation (observation,
    achieved and desired goal, concatenated by ``PaperMlpExtractor``), for SB3's
    ``HerReplayBuffer``, which stores and relabels the ``Dict``."""


class PaperCnnPolicy(PaperPolicy):
    """The paper's pixel networks: 3 conv layers of 32 filters, then 200-200; the action enters
    the critic at its first fully connected layer; final layers U[-3e-4, 3e-4]."""

    default_net_arch = paper.PIXEL_HIDDEN_SIZES
    default_critic_action_layer = paper.PIXEL_CRITIC_ACTION_LAYER
    default_final_layer_init = paper.PIXEL_FINAL_LAYER_INIT
    default_features_extractor_class = PaperCnnExtractor
    default_batch_norm = paper.BATCH_NORM
