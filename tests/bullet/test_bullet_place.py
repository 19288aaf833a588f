"""JengaPlace-v0: the goal-conditioned place task, and SB3's HER on it."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest

import ddpg_envs  # noqa: F401 - registers the ids
from ddpg_envs.bullet.jenga import GOAL_REGION, JengaPlaceEnv
from ddpg_envs.bullet.scene import TABLE_TOP, UPRIGHT


def test_observation_is_goal_conditioned_and_achieved_goal_is_the_target_block():
    env = gym.make("ddpg_envs/JengaPlace-v0")
    obs, info = env.reset(seed=3)
    base = env.unwrapped
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"}
    assert obs["observation"].shape == (48,) and obs["achieved_goal"].shape == (2,)
    assert env.observation_space.contains(obs)
    pos, _ = p.getBasePositionAndOrientation(base.target_block, physicsClientId=base.sim.client)
    np.testing.assert_allclose(obs["achieved_goal"], pos[:2])
    (x0, x1), (y0, y1) = GOAL_REGION
    gx, gy = obs["desired_goal"]
    assert x0 <= gx <= x1 and y0 <= gy <= y1
    assert np.linalg.norm(obs["desired_goal"] - obs["achieved_goal"]) > base.distance_threshold
    assert info["is_success"] == 0.0
    env.close()


def test_goals_differ_between_seeds_and_repeat_under_one():
    env = JengaPlaceEnv()
    goals = [env.reset(seed=s)[0]["desired_goal"] for s in (0, 1, 0)]
    assert np.abs(goals[0] - goals[1]).max() > 1e-3
    np.testing.assert_array_equal(goals[0], goals[2])
    env.close()


@pytest.mark.parametrize("reward_type", ["sparse", "dense"])
def test_compute_reward_is_vectorized_and_matches_the_step_reward(reward_type):
    env = JengaPlaceEnv(reward_type=reward_type, control_mode="ee_delta")
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(1)
    achieved = rng.uniform(-0.3, 0.1, (5, 2))
    desired = rng.uniform(-0.3, 0.1, (5, 2))
    batch = env.compute_reward(achieved, desired, [{}] * 5)
    assert batch.shape == (5,)
    single = [env.compute_reward(a, d, {}) for a, d in zip(achieved, desired, strict=True)]
    np.testing.assert_allclose(batch, single)
    d = np.linalg.norm(achieved - desired, axis=-1)
    expected = -(d > env.distance_threshold).astype(float) if reward_type == "sparse" else -d
    np.testing.assert_allclose(batch, expected)
    obs, reward, terminated, _, info = env.step(np.zeros(3))
    assert reward == env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
    assert not terminated
    env.close()


def test_a_block_on_the_goal_is_a_success_and_does_not_end_the_episode():
    env = JengaPlaceEnv(control_mode="ee_delta")
    obs, _ = env.reset(seed=0)
    gx, gy = obs["desired_goal"]
    # Move the target block onto the goal, standing, as a finished push would leave it.
    p.resetBasePositionAndOrientation(
        env.target_block, [gx, gy, TABLE_TOP + 0.075], UPRIGHT, physicsClientId=env.sim.client
    )
    obs, reward, terminated, truncated, info = env.step(np.zeros(3))
    assert info["is_success"] == 1.0 and reward == 0.0
    assert not terminated and not truncated
    env.close()


def test_her_replay_buffer_trains_on_jenga_place():
    from stable_baselines3 import SAC, HerReplayBuffer

    env = gym.make("ddpg_envs/JengaPlace-v0", max_episode_steps=50)
    model = SAC(
        "MultiInputPolicy",
        env,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": 4, "goal_selection_strategy": "future"},
        learning_starts=250,  # 50 gradient steps: enough to exercise sampling
        batch_size=32,
        policy_kwargs={"net_arch": [32, 32]},
        seed=0,
        device="cpu",
    )
    model.learn(300)
    buffer = model.replay_buffer
    assert buffer.size() == 300
    batch = buffer.sample(64)
    # HER's relabelled rewards are the env's own compute_reward on the relabelled goals.
    expected = env.unwrapped.compute_reward(
        batch.next_observations["achieved_goal"].cpu().numpy(),
        batch.observations["desired_goal"].cpu().numpy(),
        {},
    )
    np.testing.assert_allclose(batch.rewards.cpu().numpy().ravel(), expected)
    env.close()
