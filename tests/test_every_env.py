"""Behaviour every registered id shares: checker, seeding, bad input, vectorization."""

import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import ddpg_envs

ALL_IDS = ddpg_envs.env_ids()


def first_box_action(env: gym.Env) -> np.ndarray:
    return np.zeros(env.action_space.shape, dtype=env.action_space.dtype)


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_check_env_passes_without_warnings(env_id):
    env = gym.make(env_id)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []
    env.close()


def rollout(env: gym.Env, seed: int, steps: int = 30) -> list:
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trajectory = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        trajectory += [obs, reward]
        if terminated or truncated:
            break
    return trajectory


def flat(trajectory: list) -> np.ndarray:
    parts = []
    for item in trajectory:
        if isinstance(item, dict):
            parts += [np.ravel(item[k]) for k in sorted(item)]
        else:
            parts.append(np.ravel(item))
    return np.concatenate(parts).astype(np.float64)


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_same_seed_same_trajectory_and_other_seed_other_start(env_id):
    env = gym.make(env_id)
    a, b = flat(rollout(env, 7)), flat(rollout(env, 7))
    np.testing.assert_array_equal(a, b)
    start_7 = flat(rollout(env, 7, steps=0))
    start_8 = flat(rollout(env, 8, steps=0))
    assert not np.array_equal(start_7, start_8)
    env.close()


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_bad_actions_raise_clear_errors(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    name = type(env.unwrapped).__name__
    good = first_box_action(env)
    for bad_value in (np.nan, np.inf, -np.inf):
        bad = good.copy()
        bad[0] = bad_value
        with pytest.raises(ValueError, match=rf"{name}.*NaN or infinite"):
            env.step(bad)
    expected = re.escape(f"expected shape {env.action_space.shape}")
    with pytest.raises(ValueError, match=rf"{name}.*{expected}"):
        env.step(np.zeros(env.action_space.shape[0] + 1, dtype=np.float32))
    with pytest.raises(ValueError, match=rf"{name}.*numeric"):
        env.step("push")
    env.step(good)  # the env is still usable after rejected actions
    env.close()


def test_subproc_vec_env_with_two_workers_runs():
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # SB3's workers start fresh interpreters (forkserver); the "module:" prefix makes gymnasium
    # import ddpg_envs there, which registers the ids (documented in the README).
    vec = make_vec_env(
        "ddpg_envs:ddpg_envs/CartpoleSwingup-v0", n_envs=2, seed=0, vec_env_cls=SubprocVecEnv
    )
    obs = vec.reset()
    assert obs.shape == (2, 5)
    for _ in range(20):
        obs, rewards, dones, _infos = vec.step(np.zeros((2, 1), dtype=np.float32))
    assert obs.shape == (2, 5) and rewards.shape == (2,) and not dones.any()
    assert not np.array_equal(obs[0], obs[1])  # the two workers got different seeds
    vec.close()
