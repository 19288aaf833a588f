"""Layer structure, batch-norm placement, initialization, and policy resolution."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from rl_zoo3.utils import get_class_by_name
from sb3_helpers import TinyImageEnv, make_pendulum
from stable_baselines3.td3.policies import TD3Policy
from torch import nn

from ddpg_sb3 import PaperCnnPolicy, PaperDDPG, PaperMlpPolicy, paper


def _names(seq: nn.Sequential) -> list[str]:
    return [type(layer).__name__ for layer in seq]


def _linears(module: nn.Module) -> list[nn.Linear]:
    return [m for m in module.modules() if isinstance(m, nn.Linear)]


def test_low_dim_actor_layers_and_batch_norm():
    actor = make_pendulum().actor
    # Batch norm on the state input, then after every hidden layer; tanh output.
    assert isinstance(actor.features_extractor.norm, nn.BatchNorm1d)
    assert actor.features_extractor.norm.num_features == 3
    assert _names(actor.mu) == [
        "Linear", "BatchNorm1d", "ReLU", "Linear", "BatchNorm1d", "ReLU", "Linear", "Tanh",
    ]  # fmt: skip
    assert [(m.in_features, m.out_features) for m in _linears(actor)] == [
        (3, 400),
        (400, 300),
        (300, 1),
    ]


def test_low_dim_critic_action_enters_second_layer():
    critic = make_pendulum().critic
    assert isinstance(critic.features_extractor.norm, nn.BatchNorm1d)
    # Before the action input: 400 units with batch norm; after it: no batch norm.
    assert _names(critic.state_net) == ["Linear", "BatchNorm1d", "ReLU"]
    assert _names(critic.q_net) == ["Linear", "ReLU", "Linear"]
    assert critic.state_net[0].in_features == 3  # the state only
    assert critic.q_net[0].in_features == 400 + 1  # hidden features and the action
    assert critic.q_net[-1].out_features == 1


def test_batch_norm_switch_removes_every_batch_norm():
    model = make_pendulum(policy_kwargs=dict(batch_norm=False))
    assert not [m for m in model.policy.modules() if isinstance(m, nn.modules.batchnorm._BatchNorm)]
    assert _names(model.actor.mu) == ["Linear", "ReLU", "Linear", "ReLU", "Linear", "Tanh"]


def test_layer_norm_follows_every_hidden_layer_of_both_networks(tmp_path):
    model = make_pendulum(policy_kwargs=dict(batch_norm=False, layer_norm=True))
    # As OpenAI baselines' DDPG: dense -> layer norm (scale and shift) -> ReLU, the critic's
    # layers after the action input too; the biases stay (layer norm does not cancel them).
    assert _names(model.actor.mu) == [
        "Linear", "LayerNorm", "ReLU", "Linear", "LayerNorm", "ReLU", "Linear", "Tanh",
    ]  # fmt: skip
    assert _names(model.critic.state_net) == ["Linear", "LayerNorm", "ReLU"]
    assert _names(model.critic.q_net) == ["Linear", "LayerNorm", "ReLU", "Linear"]
    for network in (model.actor, model.critic, model.actor_target, model.critic_target):
        norms = [m for m in network.modules() if isinstance(m, nn.LayerNorm)]
        assert [m.normalized_shape for m in norms] == [(400,), (300,)]
        assert all(m.elementwise_affine and m.bias is not None for m in norms)
        assert all(layer.bias is not None for layer in _linears(network))
    # The critic's L2 covers weight matrices only, never the layer norms' scale and shift.
    decayed = model.critic.optimizer.param_groups[0]["params"]
    assert {p.dim() for p in decayed} == {2}
    model.save(tmp_path / "model")
    loaded = PaperDDPG.load(tmp_path / "model")
    assert loaded.policy.layer_norm and _names(loaded.critic.q_net)[1] == "LayerNorm"


def _assert_fan_in_uniform(layer: nn.Linear | nn.Conv2d) -> None:
    bound = 1 / math.sqrt(layer.weight[0].numel())
    for tensor in (layer.weight, layer.bias) if layer.bias is not None else (layer.weight,):
        values = tensor.detach().abs()
        assert values.max() <= bound
        if tensor.numel() >= 100:  # the bound is reached: not a smaller init
            assert values.max() > 0.9 * bound


def _assert_final_uniform(layer: nn.Linear, bound: float) -> None:
    assert layer.weight.detach().abs().max() <= bound
    assert layer.bias.detach().abs().max() <= bound
    assert layer.weight.detach().abs().max() > 0.5 * bound


def test_no_bias_before_batch_norm_and_a_plain_input_standardization():
    """A bias that batch norm subtracts again, or an input scale and shift that the first layer
    absorbs, would have a zero (or redundant) gradient: the layers leave them out."""
    policy = make_pendulum().policy
    actor, critic = policy.actor, policy.critic
    assert [m.bias is None for m in _linears(actor)] == [True, True, False]
    assert [m.bias is None for m in _linears(critic)] == [True, False, False]
    for net in (actor, critic):
        assert not net.features_extractor.norm.affine
    assert all(bn.affine for bn in [actor.mu[1], actor.mu[4], critic.state_net[1]])
    # Without batch norm every layer has its bias.
    plain = make_pendulum(policy_kwargs=dict(batch_norm=False)).policy
    assert all(m.bias is not None for m in _linears(plain))


def test_low_dim_init_ranges():
    policy = make_pendulum().policy
    for net in (policy.actor, policy.critic):
        *hidden, final = _linears(net)
        for layer in hidden:
            _assert_fan_in_uniform(layer)
        _assert_final_uniform(final, paper.FINAL_LAYER_INIT)
    # The paper's final init is much smaller than PyTorch's default 1/sqrt(300) = 0.058.
    assert policy.actor.mu[-2].weight.abs().max() <= 3e-3


def test_pixel_networks_structure_and_init():
    env = gym.wrappers.TimeLimit(TinyImageEnv(shape=(9, 64, 64)), 10)
    model = PaperDDPG("PaperCnnPolicy", env, buffer_size=100, seed=0)
    for net in (model.actor, model.critic):
        cnn = net.features_extractor.cnn
        # BN on the image input, then 3 x (conv 32 -> BN -> ReLU), no pooling.
        assert _names(cnn) == ["BatchNorm2d"] + ["Conv2d", "BatchNorm2d", "ReLU"] * 3 + ["Flatten"]
        convs = [m for m in cnn if isinstance(m, nn.Conv2d)]
        assert [c.out_channels for c in convs] == [32, 32, 32]
        assert not [m for m in net.modules() if "Pool" in type(m).__name__]
        for conv in convs:
            _assert_fan_in_uniform(conv)
        _assert_final_uniform(_linears(net)[-1], paper.PIXEL_FINAL_LAYER_INIT)
    features = model.actor.features_extractor.features_dim
    assert features == 32 * 7 * 7
    assert _names(model.actor.mu) == [
        "Linear", "BatchNorm1d", "ReLU", "Linear", "BatchNorm1d", "ReLU", "Linear", "Tanh",
    ]  # fmt: skip
    assert [m.out_features for m in _linears(model.actor)] == [200, 200, 2]
    # Actions enter the critic at the first fully connected layer, which has no batch norm.
    assert len(model.critic.state_net) == 0
    assert model.critic.q_net[0].in_features == features + 2
    assert _names(model.critic.q_net) == ["Linear", "ReLU", "Linear", "ReLU", "Linear"]
    # Pixel defaults: minibatch 16 and a buffer that fits the machine.
    defaults = PaperDDPG("PaperCnnPolicy", TinyImageEnv())
    assert defaults.batch_size == paper.PIXEL_BATCH_SIZE
    assert defaults.buffer_size == paper.PIXEL_BUFFER_SIZE
    assert type(defaults.replay_buffer).__name__ == "PixelReplayBuffer"


def test_aliases_and_dotted_paths_resolve_to_the_paper_policies():
    assert type(make_pendulum().policy) is PaperMlpPolicy
    # rl_zoo3 imports a policy string containing a dot as a class path.
    assert get_class_by_name("ddpg_sb3.policies.PaperMlpPolicy") is PaperMlpPolicy
    assert get_class_by_name("ddpg_sb3.policies.PaperCnnPolicy") is PaperCnnPolicy
    model = PaperDDPG(
        get_class_by_name("ddpg_sb3.policies.PaperMlpPolicy"), "Pendulum-v1", buffer_size=100
    )
    assert type(model.policy) is PaperMlpPolicy


def test_bad_arguments_fail_clearly():
    with pytest.raises(TypeError, match="actor_learning_rate"):
        PaperDDPG("PaperMlpPolicy", "Pendulum-v1", learning_rate=1e-3)
    with pytest.raises(ValueError, match="critic_weight_decay"):
        make_pendulum(policy_kwargs=dict(optimizer_kwargs=dict(weight_decay=1e-2)))
    with pytest.raises(TypeError, match="PaperPolicy"):
        PaperDDPG(TD3Policy, "Pendulum-v1", buffer_size=100)
    with pytest.raises(ValueError, match="batch_size >= 2"):
        make_pendulum(batch_size=1)
    with pytest.raises(ValueError, match="lin_"):
        make_pendulum(actor_learning_rate="cosine_1e-4")
    with pytest.raises(ValueError, match="n_critics"):
        make_pendulum(policy_kwargs=dict(n_critics=2))
    for kwargs, name in [
        (dict(target_batch_norm="running"), "target_batch_norm"),
        (dict(actor_loss_batch_norm="eval"), "actor_loss_batch_norm"),
        (dict(warmup="random"), "warmup"),
        (dict(reward_scale=0.0), "reward_scale"),
        (dict(policy_kwargs=dict(critic_weight_decay_params="biases")), "critic_weight_decay_pa"),
        (dict(policy_kwargs=dict(batch_norm_momentum=0.0)), "batch_norm_momentum"),
        (dict(policy_kwargs=dict(batch_norm=True, layer_norm=True)), "layer_norm"),
    ]:
        with pytest.raises(ValueError, match=name):
            make_pendulum(**kwargs)
    # Without batch norm a batch of one is allowed.
    assert make_pendulum(batch_size=1, policy_kwargs=dict(batch_norm=False)).batch_size == 1
    assert np.isfinite(make_pendulum().tau)
