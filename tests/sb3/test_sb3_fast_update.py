"""``PaperDDPG(fast_update=...)``: the functional update of ``ddpg_sb3.stacked`` is the
``nn.Module`` path call for call, so whole training runs are bitwise equal, for every option of
``train()``; unsupported networks fall back (or raise when it was asked for)."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from sb3_helpers import TinyImageEnv, make_pendulum

from ddpg_sb3 import PaperDDPG

# Past learning_starts: 30 env steps with one gradient step each (more with gradient_steps).
LEARNING_STARTS, STEPS = 100, 130

OPTIONS = [
    dict(),
    dict(warmup="uniform"),
    dict(target_batch_norm="copy"),
    dict(target_batch_norm="polyak", actor_loss_batch_norm="running"),
    dict(target_network=False),
    dict(recipe="paper-strict"),
    dict(reward_scale=0.1, tau=0.01, gamma=0.9),
    dict(policy_kwargs=dict(batch_norm=False)),
    dict(policy_kwargs=dict(batch_norm=False, layer_norm=True)),
    dict(policy_kwargs=dict(critic_weight_decay=1e-2, critic_weight_decay_params="all")),
    dict(policy_kwargs=dict(batch_norm_momentum=0.01, net_arch=[32, 16])),
    dict(train_freq=2, gradient_steps=3, actor_learning_rate="lin_1e-4"),
    dict(critic_max_grad_norm=1.0),
    dict(target_q_bounds=(-5.0, -1.0), reward_scale=0.5),
    dict(actor_pre_tanh_l2=0.01),
    dict(actor_action_l2=1.0, actor_pre_tanh_l2=0.01),
]


def _trained(fast_update: bool | None, **kwargs) -> PaperDDPG:
    model = make_pendulum(learning_starts=LEARNING_STARTS, fast_update=fast_update, **kwargs)
    model.learn(STEPS)
    return model


def _optimizer_tensors(model: PaperDDPG) -> list[th.Tensor]:
    return [
        tensor
        for optimizer in (model.actor.optimizer, model.critic.optimizer)
        for state in optimizer.state_dict()["state"].values()
        for tensor in state.values()
    ]


@pytest.mark.parametrize("options", OPTIONS, ids=str)
def test_fast_update_trains_bitwise_like_the_module_path(options):
    module_path, fast = _trained(False, **options), _trained(None, **options)
    assert module_path._stacked is None and fast._stacked is not None
    assert fast._n_updates == module_path._n_updates > 0
    # Same transitions collected (the actions come from the fast path's actor call too) ...
    pos = fast.replay_buffer.pos
    for name in ("observations", "actions", "rewards", "next_observations"):
        mine, theirs = getattr(fast.replay_buffer, name), getattr(module_path.replay_buffer, name)
        assert np.array_equal(mine[:pos], theirs[:pos]), name
    # ... and the same weights, batch-norm statistics, counters and Adam states, bit for bit.
    ours, reference = fast.policy.state_dict(), module_path.policy.state_dict()
    assert ours.keys() == reference.keys()
    for key in reference:
        assert th.equal(ours[key], reference[key]), key
    for mine, theirs in zip(_optimizer_tensors(fast), _optimizer_tensors(module_path), strict=True):
        assert th.equal(mine, theirs)
    assert not [name for name, m in fast.policy.named_modules() if m.training]


def test_a_loaded_model_continues_on_its_loaded_optimizer_state(tmp_path):
    model = _trained(None)
    model.save(tmp_path / "model")
    loaded = PaperDDPG.load(tmp_path / "model", env=model.get_env())
    assert loaded._stacked is not None
    loaded.set_logger(model.logger)  # train() records its losses
    batch = model.replay_buffer.sample(64)
    for m in (model, loaded):
        m.replay_buffer.sample = lambda batch_size, env=None: batch
        m.train(gradient_steps=1, batch_size=64)
    for key, value in model.policy.state_dict().items():
        assert th.equal(loaded.policy.state_dict()[key], value), key
    for mine, theirs in zip(_optimizer_tensors(loaded), _optimizer_tensors(model), strict=True):
        assert th.equal(mine, theirs)


def test_new_batch_norm_buffers_are_picked_up():
    """``Module.to`` gives batch-norm layers new buffers: the fast path follows them."""
    model = _trained(None)
    layer = model.critic.state_net[1]
    layer.running_mean = layer.running_mean.clone()
    replaced = layer.running_mean.clone()
    model.train(gradient_steps=1, batch_size=64)
    assert not th.equal(layer.running_mean, replaced)
    assert any(mean is layer.running_mean for mean in model._stacked.critic.means)


def test_unsupported_networks_fall_back_or_raise_when_asked():
    pixels = PaperDDPG("PaperCnnPolicy", TinyImageEnv(), buffer_size=100, seed=0)
    assert pixels._stacked is None
    with pytest.raises(ValueError, match=r"fast_update=True.*PaperMlpExtractor"):
        PaperDDPG("PaperCnnPolicy", TinyImageEnv(), buffer_size=100, fast_update=True)
    sgd = dict(optimizer_class=th.optim.SGD)
    assert make_pendulum(policy_kwargs=sgd)._stacked is None
    with pytest.raises(ValueError, match="needs Adam, got SGD"):
        make_pendulum(policy_kwargs=sgd, fast_update=True)
    amsgrad = dict(optimizer_kwargs=dict(amsgrad=True))
    with pytest.raises(ValueError, match="amsgrad"):
        make_pendulum(policy_kwargs=amsgrad, fast_update=True)
    # The fallback is the module path, which trains.
    model = make_pendulum(policy_kwargs=sgd, learning_starts=20)
    model.learn(30)
    assert model._n_updates == 10
