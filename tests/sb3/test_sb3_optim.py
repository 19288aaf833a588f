"""Separate learning rates that survive train(), and weight decay on the critic only."""

from __future__ import annotations

import pytest
import torch as th
from sb3_helpers import TinyImageEnv, make_pendulum

from ddpg_sb3 import PaperDDPG, paper
from ddpg_sb3.torch_layers import batch_norm_layers


def _lrs(optimizer: th.optim.Optimizer) -> set[float]:
    return {group["lr"] for group in optimizer.param_groups}


def test_paper_learning_rates_after_learn():
    model = make_pendulum(learning_starts=50)
    model.learn(150)
    assert model._n_updates > 0
    assert _lrs(model.actor.optimizer) == {paper.ACTOR_LEARNING_RATE}
    assert _lrs(model.critic.optimizer) == {paper.CRITIC_LEARNING_RATE}


def test_learning_rate_schedules_are_applied_per_network():
    model = make_pendulum(
        learning_starts=50,
        actor_learning_rate=lambda progress: 2e-4 * progress,
        critic_learning_rate="lin_3e-3",
    )
    model.learn(100)
    model._current_progress_remaining = 0.25
    model.train(gradient_steps=1, batch_size=16)
    assert [g["lr"] for g in model.actor.optimizer.param_groups] == [pytest.approx(0.5e-4)]
    assert [g["lr"] for g in model.critic.optimizer.param_groups] == [pytest.approx(0.75e-3)] * 2


def _decayed(optimizer: th.optim.Optimizer) -> set[int]:
    return {id(p) for g in optimizer.param_groups if g["weight_decay"] for p in g["params"]}


def test_default_has_no_critic_l2_and_paper_strict_has_the_papers():
    assert {g["weight_decay"] for g in make_pendulum().critic.optimizer.param_groups} == {0.0}
    strict = make_pendulum(recipe="paper-strict")
    assert strict.policy.critic_weight_decay == paper.CRITIC_WEIGHT_DECAY == 1e-2
    # An explicit value wins over the recipe.
    mine = make_pendulum(recipe="paper-strict", policy_kwargs=dict(critic_weight_decay=1e-3))
    assert mine.policy.critic_weight_decay == 1e-3


def test_low_dim_defaults_depart_from_batch_norm_and_tau_and_paper_strict_restores_them():
    default = make_pendulum(batch_norm_default=True)
    assert default.tau == paper.DEFAULT_TAU == 5e-3
    assert not default.policy.batch_norm and not batch_norm_layers(default.policy)
    strict = make_pendulum(recipe="paper-strict", batch_norm_default=True)
    assert strict.tau == paper.TAU == 1e-3
    assert strict.policy.batch_norm and batch_norm_layers(strict.actor)
    assert batch_norm_layers(strict.critic)
    # Explicit values win over either recipe.
    mine = make_pendulum(
        recipe="paper-strict",
        tau=0.02,
        policy_kwargs=dict(batch_norm=False),
        batch_norm_default=True,
    )
    assert mine.tau == 0.02 and not batch_norm_layers(mine.policy)
    assert make_pendulum(tau=0.02, batch_norm_default=True).tau == 0.02


def test_a_loaded_model_keeps_its_tau_and_batch_norm(tmp_path):
    for kwargs in (dict(), dict(recipe="paper-strict"), dict(tau=0.03)):
        model = PaperDDPG("PaperMlpPolicy", "Pendulum-v1", buffer_size=10, **kwargs)
        model.save(tmp_path / "model")
        loaded = PaperDDPG.load(tmp_path / "model")
        assert loaded.tau == model.tau
        assert loaded.policy.batch_norm == model.policy.batch_norm
        assert bool(batch_norm_layers(loaded.policy)) == model.policy.batch_norm


def test_pixel_defaults_keep_the_papers_batch_norm_and_tau():
    for recipe in ("default", "paper-strict"):
        model = PaperDDPG("PaperCnnPolicy", TinyImageEnv(), buffer_size=10, recipe=recipe)
        assert model.tau == paper.TAU
        assert model.policy.batch_norm and batch_norm_layers(model.actor)


def test_weight_decay_on_critic_weight_matrices_only():
    model = make_pendulum(recipe="paper-strict")
    actor_opt, critic_opt = model.actor.optimizer, model.critic.optimizer
    assert {g["weight_decay"] for g in actor_opt.param_groups} == {0}
    assert {g["weight_decay"] for g in critic_opt.param_groups} == {paper.CRITIC_WEIGHT_DECAY, 0}
    actor_ids = {id(p) for g in actor_opt.param_groups for p in g["params"]}
    critic_ids = {id(p) for g in critic_opt.param_groups for p in g["params"]}
    assert actor_ids == {id(p) for p in model.actor.parameters()}
    assert critic_ids == {id(p) for p in model.critic.parameters()}
    # rllab's "regularizable" parameters: the three weight matrices, output layer included.
    critic = model.critic
    weights = [critic.state_net[0].weight, critic.q_net[0].weight, critic.q_net[2].weight]
    assert _decayed(critic_opt) == {id(w) for w in weights}

    # Behaviour: with zero loss gradients only the critic's weight matrices move (coupled L2
    # pulls them towards zero); the actor, biases and batch-norm scale and shift stay.
    actor_before = [p.detach().clone() for p in model.actor.parameters()]
    critic_before = {n: p.detach().clone() for n, p in critic.named_parameters()}
    for p in [*model.actor.parameters(), *critic.parameters()]:
        p.grad = th.zeros_like(p)
    actor_opt.step()
    critic_opt.step()
    for before, p in zip(actor_before, model.actor.parameters(), strict=True):
        assert th.equal(before, p)
    for name, p in critic.named_parameters():
        moved = not th.equal(critic_before[name], p)
        assert moved == (p.dim() == 2), name
    first = critic.state_net[0].weight
    assert first.abs().sum() < critic_before["state_net.0.weight"].abs().sum()


@pytest.mark.parametrize(("which", "count"), [("weights", 3), ("hidden_weights", 2), ("all", None)])
def test_weight_decay_coverage_choices(which, count):
    kwargs = dict(critic_weight_decay_params=which)
    model = make_pendulum(recipe="paper-strict", policy_kwargs=kwargs)
    decayed = _decayed(model.critic.optimizer)
    if count is None:
        assert decayed == {id(p) for p in model.critic.parameters()}
    else:
        assert len(decayed) == count
        assert (id(model.critic.q_net[2].weight) in decayed) == (which == "weights")


def test_fused_adam_by_default_and_configurable_decay():
    model = make_pendulum(policy_kwargs=dict(critic_weight_decay=0.0))
    assert all(g["fused"] for g in model.critic.optimizer.param_groups)
    assert {g["weight_decay"] for g in model.critic.optimizer.param_groups} == {0.0}


def _denormal_survives() -> bool:
    return (th.tensor([1e-39]) * 1.0).item() != 0.0


def test_denormals_flushed_during_updates_unless_disabled():
    try:
        th.set_flush_denormal(False)
        assert _denormal_survives()
        make_pendulum(learning_starts=50, flush_denormal=False).learn(60)
        assert _denormal_survives()
        make_pendulum(learning_starts=50).learn(60)
        assert not _denormal_survives()
    finally:
        th.set_flush_denormal(False)  # torch's default
