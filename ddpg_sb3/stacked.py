"""The paper's networks and one DDPG gradient step as functions of plain tensors, for one agent
(``PaperDDPG``'s fast update) or K agents at once (``ddpg_sb3.multiseed``).

Why: ``nn.Module`` calls, ``torch.optim``'s bookkeeping and autograd's ``.grad`` accumulation add
Python and small-op overhead around the matrix products of an update
(``benchmarks/train_throughput.py`` measures it). Here a network is a :class:`NetworkPlan`, its
layers as a flat list of steps over its parameter list, run by :func:`forward` with
``torch.nn.functional`` calls; gradients come from ``torch.autograd.grad``; Adam is
``torch.optim.adam.adam``, the function ``torch.optim.Adam.step`` calls, on the optimizer's own
hyper-parameters and state tensors; the soft update is one ``_foreach_lerp_``.

Layouts. Unstacked (one agent, ``stacked=False``): tensors are the agent's own, activations
``(B, features)``, and every call is the one the ``nn.Module`` path makes, in the same order, so
the result is the same to the last bit (tested). Stacked (K >= 1 agents): each parameter is
stacked into one tensor with a leading K dimension and activations are feature-major,
``(K, features, B)``: a linear layer is one ``bmm`` of ``(K, out, in)`` by ``(K, in, B)``, whose
weight gradient comes out in the weight's own layout; a batch-norm layer is one
``F.batch_norm`` over ``(1, K * features, B)`` (agent k's feature c is channel
``k * features + c``, normalized over its own B samples); each agent's loss is its own minibatch
mean (their sum has each agent's gradient). The K agents' results equal K single updates up to
float32 rounding: ``bmm`` and the stacked batch norm sum in other orders than ``mm`` and the
single batch norm.

Supported networks: ``PaperActor`` and ``PaperCritic`` with the low-dimensional extractor
(``PaperMlpExtractor``), linear layers, batch norm with running statistics and a momentum, and
elementwise activations, trained with Adam. Anything else raises :class:`UnsupportedNetwork`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import torch as th
from torch import nn
from torch.nn import functional as F
from torch.optim.adam import adam as adam_step

from ddpg_sb3.policies import PaperActor, PaperCritic
from ddpg_sb3.torch_layers import PaperMlpExtractor, batch_norm_layers

LINEAR, BATCH_NORM, LAYER_NORM, ACTIVATION, ACTION_INPUT = (
    "linear",
    "batch_norm",
    "layer_norm",
    "activation",
    "action",
)

# How batch norm normalizes in one forward pass.
UPDATE = "update"  # batch statistics, running statistics updated (train mode)
BATCH = "batch"  # batch statistics, running statistics untouched (frozen)
RUNNING = "running"  # running statistics (eval mode)

# Elementwise activations: applied to stacked activations unchanged. The paper's ReLU and the
# actor's tanh output run as functions, the others as their (parameter-free) modules.
_FUNCTIONS: dict[type[nn.Module], Callable[[th.Tensor], th.Tensor]] = {
    nn.ReLU: th.relu,
    nn.Tanh: th.tanh,
}
_ELEMENTWISE = (
    nn.ReLU,
    nn.Tanh,
    nn.Sigmoid,
    nn.ELU,
    nn.LeakyReLU,
    nn.SiLU,
    nn.GELU,
    nn.Softplus,
    nn.Mish,
)


class UnsupportedNetwork(ValueError):
    """A network (or optimizer) that the stacked update does not implement."""


@dataclasses.dataclass(frozen=True)
class NetworkPlan:
    """One network's layers as steps over its parameter list (``list(network.parameters())``)
    and its batch-norm layers (``batch_norm_layers(network)``), in forward order.

    Steps: ``(LINEAR, weight index, bias index or None)``, ``(BATCH_NORM, weight index or None,
    bias index or None, layer index, momentum, eps)``, ``(LAYER_NORM, weight index, bias index,
    eps)``, ``(ACTIVATION, function)`` and, in a
    critic, ``(ACTION_INPUT,)`` where the action is concatenated to the features.
    """

    steps: tuple[tuple[Any, ...], ...]
    n_params: int
    n_batch_norms: int


def network_plan(network: nn.Module) -> NetworkPlan:
    """The plan of a ``PaperActor`` or ``PaperCritic``; raises :class:`UnsupportedNetwork` for
    other networks or layers."""
    if isinstance(network, PaperActor):
        body: list[nn.Module | str] = [*network.mu]
    elif isinstance(network, PaperCritic):
        body = [*network.state_net, ACTION_INPUT, *network.q_net]
    else:
        raise UnsupportedNetwork(f"not a PaperActor or PaperCritic: {type(network).__name__}")
    extractor = network.features_extractor
    if type(extractor) is not PaperMlpExtractor or extractor.keys is not None:
        raise UnsupportedNetwork(
            "the stacked update supports the low-dimensional PaperMlpExtractor on a Box only, "
            f"got {type(extractor).__name__} on {extractor._observation_space}"
        )
    params = {id(p): i for i, p in enumerate(network.parameters())}
    norms = {id(m): i for i, m in enumerate(batch_norm_layers(network))}

    def index(tensor: th.Tensor | None) -> int | None:
        return None if tensor is None else params[id(tensor)]

    steps: list[tuple[Any, ...]] = []
    for module in [extractor.norm, *body]:
        if isinstance(module, str):  # ACTION_INPUT
            steps.append((ACTION_INPUT,))
        elif isinstance(module, nn.Identity):
            continue
        elif type(module) is nn.Linear:
            steps.append((LINEAR, index(module.weight), index(module.bias)))
        elif isinstance(module, nn.BatchNorm1d):
            if not module.track_running_stats or module.momentum is None:
                raise UnsupportedNetwork(
                    "batch norm needs running statistics with a momentum, got "
                    f"track_running_stats={module.track_running_stats}, "
                    f"momentum={module.momentum}"
                )
            steps.append(
                (
                    BATCH_NORM,
                    index(module.weight),
                    index(module.bias),
                    norms[id(module)],
                    float(module.momentum),
                    float(module.eps),
                )
            )
        elif type(module) is nn.LayerNorm and module.elementwise_affine and module.bias is not None:
            steps.append((LAYER_NORM, index(module.weight), index(module.bias), float(module.eps)))
        elif type(module) in _ELEMENTWISE:
            steps.append((ACTIVATION, _FUNCTIONS.get(type(module), module)))
        else:
            raise UnsupportedNetwork(f"layer {module!r} is not supported by the stacked update")
    return NetworkPlan(tuple(steps), len(params), len(norms))


@dataclasses.dataclass
class NetworkTensors:
    """The tensors one plan runs on: parameters, running means and variances, and batch
    counters (``num_batches_tracked``), each either one agent's or stacked over K agents."""

    params: list[th.Tensor]
    means: list[th.Tensor]
    variances: list[th.Tensor]
    counters: list[th.Tensor]
    # The batch-norm layers the statistics were taken from (``of``), to tell when a layer got
    # new buffers (``Module.to`` replaces buffers; parameters keep their objects).
    layers: list[nn.Module] = dataclasses.field(default_factory=list)

    @classmethod
    def of(cls, network: nn.Module) -> NetworkTensors:
        """The network's own tensors (no copies)."""
        layers = batch_norm_layers(network)
        return cls(
            params=list(network.parameters()),
            means=[layer.running_mean for layer in layers],  # type: ignore[misc]
            variances=[layer.running_var for layer in layers],  # type: ignore[misc]
            counters=[layer.num_batches_tracked for layer in layers],  # type: ignore[misc]
            layers=list(layers),
        )

    def is_current(self) -> bool:
        """Whether every batch-norm layer of ``of`` still holds the statistics and counter
        listed here (always true for stacked tensors, which have no layers)."""
        return all(
            layer.running_mean is mean
            and layer.running_var is variance
            and layer.num_batches_tracked is counter
            for layer, mean, variance, counter in zip(
                self.layers, self.means, self.variances, self.counters, strict=False
            )
        )

    @property
    def stats(self) -> list[th.Tensor]:
        """Running means and variances, in the order of ``module.buffers()`` per layer."""
        return [t for pair in zip(self.means, self.variances, strict=True) for t in pair]


def _linear(x: th.Tensor, weight: th.Tensor, bias: th.Tensor | None, stacked: bool) -> th.Tensor:
    if not stacked:
        return F.linear(x, weight, bias)
    # (K, out, in) @ (K, in, B): its backward gives the weight gradient as (K, out, in) too.
    if bias is None:
        return th.bmm(weight, x)
    return th.baddbmm(bias.unsqueeze(-1), weight, x)


def _batch_norm(
    x: th.Tensor,
    weight: th.Tensor | None,
    bias: th.Tensor | None,
    mean: th.Tensor,
    variance: th.Tensor,
    mode: str,
    momentum: float,
    eps: float,
    stacked: bool,
) -> th.Tensor:
    shape = x.shape
    if stacked:
        # (K, C, B) as (1, K * C, B): agent k's feature c is channel k * C + c.
        x = x.view(1, -1, shape[-1])
        mean, variance = mean.view(-1), variance.view(-1)
        weight = None if weight is None else weight.view(-1)
        bias = None if bias is None else bias.view(-1)
    if mode == UPDATE:
        y = F.batch_norm(x, mean, variance, weight, bias, True, momentum, eps)
    elif mode == BATCH:
        y = F.batch_norm(x, None, None, weight, bias, True, 0.0, eps)
    else:
        y = F.batch_norm(x, mean, variance, weight, bias, False, 0.0, eps)
    return y.view(shape) if stacked else y


def _layer_norm(
    x: th.Tensor, weight: th.Tensor, bias: th.Tensor, eps: float, stacked: bool
) -> th.Tensor:
    if not stacked:
        return F.layer_norm(x, weight.shape, weight, bias, eps)
    # (K, C, B): each sample's C features normalized, then agent k's scale and shift.
    variance, mean = th.var_mean(x, dim=1, correction=0, keepdim=True)
    return th.addcmul(
        bias.unsqueeze(-1), (x - mean) * th.rsqrt(variance + eps), weight.unsqueeze(-1)
    )


def forward(
    plan: NetworkPlan,
    tensors: NetworkTensors,
    x: th.Tensor,
    mode: str,
    stacked: bool,
    actions: th.Tensor | None = None,
) -> th.Tensor:
    """Run a network on ``x``: ``(B, features)`` for one agent, ``(K, features, B)`` for K
    stacked agents (then each tensor has a leading K dimension). ``mode`` says how batch norm
    normalizes (``UPDATE``, ``BATCH`` or ``RUNNING``); ``UPDATE`` updates the running
    statistics but not the batch counters (:meth:`StackedUpdate.step` counts once per update).
    A critic needs ``actions``, shaped like ``x``."""
    params = tensors.params
    for step in plan.steps:
        kind = step[0]
        if kind == LINEAR:
            bias = None if step[2] is None else params[step[2]]
            x = _linear(x, params[step[1]], bias, stacked)
        elif kind == BATCH_NORM:
            _, w, b, layer, momentum, eps = step
            x = _batch_norm(
                x,
                None if w is None else params[w],
                None if b is None else params[b],
                tensors.means[layer],
                tensors.variances[layer],
                mode,
                momentum,
                eps,
                stacked,
            )
        elif kind == LAYER_NORM:
            _, w, b, eps = step
            x = _layer_norm(x, params[w], params[b], eps, stacked)
        elif kind == ACTIVATION:
            x = step[1](x)
        else:
            assert actions is not None, "a critic needs actions"
            x = th.cat([x, actions], dim=1 if stacked else -1)
    return x


@dataclasses.dataclass
class AdamGroup:
    """One Adam parameter group as the lists ``torch.optim.adam.adam`` takes.

    ``indices`` are the group's positions in its network's parameter list (to pick its
    gradients); ``hyper`` holds ``lr``, ``betas``, ``eps``, ``weight_decay``, ``foreach``,
    ``fused`` and ``decoupled_weight_decay`` as in ``param_groups``.
    """

    HYPER: ClassVar[tuple[str, ...]] = (
        "lr",
        "betas",
        "eps",
        "weight_decay",
        "foreach",
        "fused",
        "decoupled_weight_decay",
    )

    indices: list[int]
    params: list[th.Tensor]
    exp_avgs: list[th.Tensor]
    exp_avg_sqs: list[th.Tensor]
    steps: list[th.Tensor]
    hyper: dict[str, Any]

    def step(self, grads: Sequence[th.Tensor]) -> None:
        beta1, beta2 = self.hyper["betas"]
        adam_step(
            self.params,
            [grads[i] for i in self.indices],
            self.exp_avgs,
            self.exp_avg_sqs,
            [],
            self.steps,
            foreach=self.hyper["foreach"],
            fused=self.hyper["fused"],
            decoupled_weight_decay=self.hyper["decoupled_weight_decay"],
            amsgrad=False,
            beta1=beta1,
            beta2=beta2,
            lr=self.hyper["lr"],
            weight_decay=self.hyper["weight_decay"],
            eps=self.hyper["eps"],
            maximize=False,
        )


def check_adam(optimizer: th.optim.Optimizer) -> None:
    """Raise :class:`UnsupportedNetwork` unless ``optimizer`` is a plain ``torch.optim.Adam``
    (no amsgrad, maximize, capturable or differentiable; AdamW's decoupled decay is fine)."""
    if type(optimizer) not in (th.optim.Adam, th.optim.AdamW):
        raise UnsupportedNetwork(f"the stacked update needs Adam, got {type(optimizer).__name__}")
    for group in optimizer.param_groups:
        for flag in ("amsgrad", "maximize", "capturable", "differentiable"):
            if group.get(flag):
                raise UnsupportedNetwork(f"the stacked update does not implement Adam({flag}=True)")
        if th.is_tensor(group["lr"]):
            raise UnsupportedNetwork("the stacked update needs a float learning rate")


def adam_state(
    optimizer: th.optim.Optimizer, param: th.Tensor, group: dict[str, Any]
) -> dict[str, th.Tensor]:
    """The Adam state of ``param`` (in ``group``), created as ``Adam`` creates it on its first
    step when missing."""
    state = optimizer.state[param]
    if not state:
        on_device = group["capturable"] or group["fused"]
        state["step"] = (
            th.zeros((), dtype=th.float32, device=param.device)
            if on_device
            else th.tensor(0.0, dtype=th.float32)
        )
        state["exp_avg"] = th.zeros_like(param, memory_format=th.preserve_format)
        state["exp_avg_sq"] = th.zeros_like(param, memory_format=th.preserve_format)
    return state


def adam_groups(optimizer: th.optim.Optimizer, params: Sequence[th.Tensor]) -> list[AdamGroup]:
    """The groups of ``optimizer`` over ``params`` (one network's parameter list), on the
    optimizer's own hyper-parameters and state tensors."""
    position = {id(p): i for i, p in enumerate(params)}
    groups = []
    for group in optimizer.param_groups:
        states = [adam_state(optimizer, p, group) for p in group["params"]]
        groups.append(
            AdamGroup(
                indices=[position[id(p)] for p in group["params"]],
                params=list(group["params"]),
                exp_avgs=[state["exp_avg"] for state in states],
                exp_avg_sqs=[state["exp_avg_sq"] for state in states],
                steps=[state["step"] for state in states],
                hyper={key: group[key] for key in AdamGroup.HYPER},
            )
        )
    return groups


def clip_grad_norm(grads: Sequence[th.Tensor], max_norm: float, stacked: bool) -> None:
    """Scales ``grads`` in place to a total L2 norm of at most ``max_norm``, as
    ``torch.nn.utils.clip_grad_norm_`` scales a network's ``.grad`` (the same calls: bitwise
    the same result for one agent). Stacked gradients (a leading K dimension) are clipped per
    agent, each by the norm of its own slices."""
    grads = list(grads)
    if not grads:
        return
    if not stacked:
        total = th.nn.utils.get_total_norm(grads)
        th._foreach_mul_(grads, th.clamp(max_norm / (total + 1e-6), max=1.0))
        return
    k = grads[0].shape[0]
    norms = th.stack([g.reshape(k, -1).norm(dim=1) for g in grads])  # (n_params, K)
    coefs = th.clamp(max_norm / (norms.norm(dim=0) + 1e-6), max=1.0)  # one per agent
    for g in grads:
        g.mul_(coefs.view(k, *([1] * (g.dim() - 1))))


def td_target(
    rewards: th.Tensor,
    dones: th.Tensor,
    discounts: th.Tensor | float,
    next_q: th.Tensor,
    reward_scale: float,
    bounds: tuple[float, float] | None,
) -> th.Tensor:
    """The TD target ``reward_scale * r + (1 - done) * gamma * Q'``, clipped to ``bounds``
    (returns in reward units, scaled like the rewards) where given; both update paths use it."""
    target_q = reward_scale * rewards + (1 - dones) * discounts * next_q
    if bounds is not None:
        target_q = target_q.clamp(reward_scale * bounds[0], reward_scale * bounds[1])
    return target_q


def with_actor_penalties(
    loss: th.Tensor,
    pre_tanh: th.Tensor,
    actions: th.Tensor,
    pre_tanh_l2: float,
    action_l2: float,
    stacked: bool = False,
) -> th.Tensor:
    """The actor loss plus ``pre_tanh_l2 * mean(u ** 2)`` and ``action_l2 * mean(mu ** 2)``,
    each an agent's mean over its minibatch and action dimensions (one per agent stacked);
    both update paths use it."""
    for weight, values in ((pre_tanh_l2, pre_tanh), (action_l2, actions)):
        if weight:
            squares = values.square()
            loss = loss + weight * (squares.mean((1, 2)) if stacked else squares.mean())
    return loss


def soft_update(
    target_params: Sequence[th.Tensor],
    online_params: Sequence[th.Tensor],
    target_stats: Sequence[th.Tensor],
    online_stats: Sequence[th.Tensor],
    target_counters: Sequence[th.Tensor],
    online_counters: Sequence[th.Tensor],
    tau: float,
    target_batch_norm: str,
) -> None:
    """theta' <- tau theta + (1 - tau) theta', and the targets' batch-norm statistics as
    ``target_batch_norm`` says (soft-updated, copied, or their own); both update paths use
    it."""
    th._foreach_lerp_(target_params, online_params, tau)
    if not online_stats:
        return
    if target_batch_norm == "polyak":
        th._foreach_lerp_(target_stats, online_stats, tau)
    elif target_batch_norm == "copy":
        th._foreach_copy_(target_stats, online_stats)
    th._foreach_copy_(target_counters, online_counters)


@dataclasses.dataclass
class UpdateSettings:
    """The options of ``PaperDDPG.train()`` that the update honours, with the same meaning."""

    gamma: float
    tau: float
    reward_scale: float
    target_network: bool
    target_batch_norm: str
    actor_loss_batch_norm: str
    critic_max_grad_norm: float | None = None
    target_q_bounds: tuple[float, float] | None = None
    actor_pre_tanh_l2: float = 0.0
    actor_action_l2: float = 0.0

    @classmethod
    def of(cls, model: Any) -> UpdateSettings:
        return cls(
            gamma=model.gamma,
            tau=model.tau,
            reward_scale=model.reward_scale,
            target_network=model.target_network,
            target_batch_norm=model.target_batch_norm,
            actor_loss_batch_norm=model.actor_loss_batch_norm,
            critic_max_grad_norm=model.critic_max_grad_norm,
            target_q_bounds=model.target_q_bounds,
            actor_pre_tanh_l2=model.actor_pre_tanh_l2,
            actor_action_l2=model.actor_action_l2,
        )


class StackedUpdate:
    """One DDPG gradient step, as ``PaperDDPG.train()`` does it, for one agent or K stacked.

    Per step: the TD target from the target networks (batch norm as ``target_batch_norm``
    says; the online networks with running statistics without targets), the critic's loss and
    Adam step (its running statistics updated), the actor's loss through the updated critic
    (the critic's statistics as ``actor_loss_batch_norm`` says, not updated) and Adam step, each
    online batch counter once, then the soft update of the targets and their statistics.

    :param actor_plan: plan of the actor (and its target)
    :param critic_plan: plan of the critic (and its target)
    :param actor: the online actor's tensors
    :param critic: the online critic's tensors
    :param actor_target: the target actor's tensors (unused without target networks)
    :param critic_target: the target critic's tensors
    :param settings: the algorithm's options
    :param stacked: False for one agent's own tensors (``(B, features)`` activations, the
        ``nn.Module`` path's calls); True for tensors with a leading K dimension
        (``(K, features, B)`` activations). Keyword-only: the two layouts take different
        inputs, so each call site names its own.
    """

    def __init__(
        self,
        actor_plan: NetworkPlan,
        critic_plan: NetworkPlan,
        actor: NetworkTensors,
        critic: NetworkTensors,
        actor_target: NetworkTensors,
        critic_target: NetworkTensors,
        settings: UpdateSettings,
        *,
        stacked: bool,
    ) -> None:
        self.stacked = stacked
        self.actor_plan, self.critic_plan = actor_plan, critic_plan
        # The actor without its tanh output: the actor step keeps the pre-tanh outputs for
        # actor_pre_tanh_l2's penalty.
        assert actor_plan.steps[-1] == (ACTIVATION, th.tanh), "the actor ends in tanh"
        self.actor_body_plan = dataclasses.replace(actor_plan, steps=actor_plan.steps[:-1])
        self.actor, self.critic = actor, critic
        self.actor_target, self.critic_target = actor_target, critic_target
        self.settings = settings
        self.online_params = [*actor.params, *critic.params]
        self.target_params = [*actor_target.params, *critic_target.params]
        self.online_stats = [*actor.stats, *critic.stats]
        self.target_stats = [*actor_target.stats, *critic_target.stats]
        self.online_counters = [*actor.counters, *critic.counters]
        self.target_counters = [*actor_target.counters, *critic_target.counters]

    def is_current(self) -> bool:
        """Whether the networks this update was built from still hold its tensors."""
        return all(
            t.is_current() for t in (self.actor, self.critic, self.actor_target, self.critic_target)
        )

    def observations(self, observations: th.Tensor) -> th.Tensor:
        """One agent's Box observations as its extractor sees them: float32 (``preprocess_obs``)
        and flattened after the batch dimension (``nn.Flatten``). Stacked observations are
        given as ``(K, features, B)`` float32 already."""
        return observations if self.stacked else observations.float().flatten(1)

    def act(self, observations: th.Tensor) -> th.Tensor:
        """Actions of the online actors in eval mode (running statistics), without gradients."""
        with th.no_grad():
            x = self.observations(observations)
            return forward(self.actor_plan, self.actor, x, RUNNING, self.stacked)

    def next_q(self, next_observations: th.Tensor) -> th.Tensor:
        """Q'(s', mu'(s')) without gradients, normalized as ``PaperDDPG._next_q`` does."""
        s, stacked = self.settings, self.stacked
        mode = BATCH if s.target_batch_norm == "batch" else RUNNING
        if not s.target_network:
            actions = forward(self.actor_plan, self.actor, next_observations, mode, stacked)
            return forward(self.critic_plan, self.critic, next_observations, mode, stacked, actions)
        actions = forward(self.actor_plan, self.actor_target, next_observations, mode, stacked)
        return forward(
            self.critic_plan, self.critic_target, next_observations, mode, stacked, actions
        )

    def _means(self, values: th.Tensor) -> th.Tensor:
        # Each agent's minibatch mean (one per agent stacked, a scalar unstacked).
        return values.mean(-1).view(-1) if self.stacked else values.mean()

    def _total(self, losses: th.Tensor) -> th.Tensor:
        # The sum over agents has each agent's own gradient.
        return losses.sum() if self.stacked else losses

    def step(
        self,
        observations: th.Tensor,
        actions: th.Tensor,
        next_observations: th.Tensor,
        rewards: th.Tensor,
        dones: th.Tensor,
        discounts: th.Tensor | float,
        critic_optim: Sequence[AdamGroup],
        actor_optim: Sequence[AdamGroup],
    ) -> tuple[th.Tensor, th.Tensor]:
        """One gradient step on a minibatch (``(B, features)`` unstacked, ``(K, features, B)``
        stacked; ``discounts`` a float or shaped like ``rewards``); returns the critic and
        actor losses, detached: scalars unstacked, one per agent stacked."""
        s, stacked = self.settings, self.stacked
        observations = self.observations(observations)
        next_observations = self.observations(next_observations)
        with th.no_grad():
            next_q = self.next_q(next_observations)
            target_q = td_target(
                rewards, dones, discounts, next_q, s.reward_scale, s.target_q_bounds
            )

        # Critic step: the only pass that updates the critic's running statistics.
        q = forward(self.critic_plan, self.critic, observations, UPDATE, stacked, actions)
        if stacked:
            critic_losses = self._means(F.mse_loss(q, target_q, reduction="none"))
        else:
            critic_losses = F.mse_loss(q, target_q)
        grads = th.autograd.grad(self._total(critic_losses), self.critic.params)
        with th.no_grad():
            if s.critic_max_grad_norm is not None:
                clip_grad_norm(grads, s.critic_max_grad_norm, stacked)
            for group in critic_optim:
                group.step(grads)

        # Actor step through the updated critic: the only pass that updates the actor's
        # running statistics; gradients for the actor only.
        pre_tanh = forward(self.actor_body_plan, self.actor, observations, UPDATE, stacked)
        mu = th.tanh(pre_tanh)  # the actor plan's last step, keeping its pre-tanh outputs
        critic_mode = BATCH if s.actor_loss_batch_norm == "batch" else RUNNING
        actor_losses = -self._means(
            forward(self.critic_plan, self.critic, observations, critic_mode, stacked, mu)
        )
        actor_losses = with_actor_penalties(
            actor_losses, pre_tanh, mu, s.actor_pre_tanh_l2, s.actor_action_l2, stacked
        )
        grads = th.autograd.grad(self._total(actor_losses), self.actor.params)
        with th.no_grad():
            for group in actor_optim:
                group.step(grads)
            if self.online_counters:
                th._foreach_add_(self.online_counters, 1)
            if s.target_network:
                self.update_targets()
        return critic_losses.detach(), actor_losses.detach()

    def update_targets(self) -> None:
        """theta' <- tau theta + (1 - tau) theta', and the targets' statistics as
        ``target_batch_norm`` says: :func:`soft_update`, as the module path calls it."""
        soft_update(
            self.target_params,
            self.online_params,
            self.target_stats,
            self.online_stats,
            self.target_counters,
            self.online_counters,
            self.settings.tau,
            self.settings.target_batch_norm,
        )
