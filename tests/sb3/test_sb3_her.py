"""PaperDDPG on a goal-conditioned Dict with SB3's HerReplayBuffer (PaperMultiInputPolicy)."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3 import HerReplayBuffer

import ddpg_envs  # noqa: F401
from ddpg_sb3 import PaperDDPG
from ddpg_sb3.torch_layers import PaperMlpExtractor

HER = {"goal_selection_strategy": "future", "n_sampled_goal": 4}


def test_extractor_concatenates_a_dict_in_key_order():
    space = spaces.Dict(
        {"observation": spaces.Box(-1, 1, (3,)), "achieved_goal": spaces.Box(-1, 1, (2,))}
    )
    extractor = PaperMlpExtractor(space, batch_norm=False)
    assert extractor.features_dim == 5
    obs = {"observation": th.tensor([[1.0, 2.0, 3.0]]), "achieved_goal": th.tensor([[4.0, 5.0]])}
    # gymnasium sorts a Dict's keys: achieved_goal comes first
    assert list(space) == ["achieved_goal", "observation"]
    np.testing.assert_array_equal(extractor(obs).numpy(), [[4.0, 5.0, 1.0, 2.0, 3.0]])


def test_extractor_rejects_a_dict_with_an_image_or_discrete_part():
    space = spaces.Dict({"a": spaces.Box(-1, 1, (2,)), "b": spaces.Discrete(3)})
    with pytest.raises(TypeError, match="Dict of Box spaces"):
        PaperMlpExtractor(space)


def make_her_model(env: gym.Env, **kwargs) -> PaperDDPG:
    return PaperDDPG(
        "PaperMultiInputPolicy",
        env,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=HER,
        learning_starts=100,
        batch_size=32,
        buffer_size=1000,
        policy_kwargs={"net_arch": [32, 32]},
        seed=0,
        **kwargs,
    )


def test_paper_ddpg_trains_with_her_and_reloads(tmp_path):
    env = gym.make("ddpg_envs/GripperGoal-v0", max_episode_steps=50)
    model = make_her_model(env)
    # a Dict observation has no stacked fast path: the module update runs
    assert model._stacked is None
    before = [p.detach().clone() for p in model.critic.parameters()]
    model.learn(total_timesteps=300)
    assert any(not th.equal(a, b) for a, b in zip(before, model.critic.parameters(), strict=True))
    samples = model.replay_buffer.sample(64)
    # HER's relabelled rewards are the env's own sparse reward of the sampled goals
    expected = env.unwrapped.compute_reward(
        samples.next_observations["achieved_goal"].numpy(),
        samples.observations["desired_goal"].numpy(),
        None,
    )
    np.testing.assert_allclose(samples.rewards.numpy().ravel(), expected)

    obs, _ = env.reset(seed=3)
    action, _ = model.predict(obs, deterministic=True)
    model.save(tmp_path / "her")
    loaded = PaperDDPG.load(tmp_path / "her", env=env)
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], action)
    env.close()


def test_fast_update_true_on_a_dict_names_the_reason():
    env = gym.make("ddpg_envs/GripperGoal-v0", max_episode_steps=50)
    with pytest.raises(ValueError, match=r"fast_update=True.*on a Box only"):
        make_her_model(env, fast_update=True)
    env.close()
