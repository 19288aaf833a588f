"""ActionRepeat: repeated actions, summed rewards, early stop at the end of an episode."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.wrappers import ActionRepeat

TASK = "ddpg_envs/CartpoleSwingup-v0"
SEED = 3


def bare_steps(env_id: str, seed: int, actions: list[np.ndarray], **make_kwargs) -> list[tuple]:
    """The (obs, reward, terminated, truncated) of each step of a bare env."""
    env = gym.make(env_id, **make_kwargs)
    env.reset(seed=seed)
    out = []
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        out.append((obs, float(reward), terminated, truncated))
        if terminated or truncated:
            break
    env.close()
    return out


class CountdownEnv(gym.Env):
    """Terminates after ``length`` steps; reward of step k (1-based) is k."""

    observation_space = gym.spaces.Box(0, 100, (1,), np.float64)
    action_space = gym.spaces.Box(-1, 1, (1,), np.float32)

    def __init__(self, length: int) -> None:
        self.length = length
        self.t = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return np.array([0.0]), {}

    def step(self, action):
        if self.t >= self.length:
            raise RuntimeError("stepped past the end of the episode")
        self.t += 1
        return np.array([float(self.t)]), float(self.t), self.t == self.length, False, {}


def test_rewards_are_summed_and_the_observation_is_the_last_substep():
    rng = np.random.default_rng(0)
    actions = [rng.uniform(-1, 1, 1).astype(np.float32) for _ in range(4)]
    bare = bare_steps(TASK, SEED, [a for a in actions for _ in range(3)])
    env = ActionRepeat(gym.make(TASK), 3)
    env.reset(seed=SEED)
    for k, action in enumerate(actions):
        obs, reward, terminated, truncated, info = env.step(action)
        chunk = bare[3 * k : 3 * k + 3]
        assert reward == pytest.approx(sum(r for _, r, _, _ in chunk), rel=1e-12, abs=0)
        assert reward > 0  # the cart-pole's dense reward: a real sum, not zeros
        np.testing.assert_array_equal(obs, chunk[-1][0])
        assert info["repeat_steps"] == 3
        assert not (terminated or truncated)
    env.close()


def test_stops_early_on_termination():
    env = ActionRepeat(CountdownEnv(length=5), 3)
    env.reset()
    obs, reward, terminated, _, info = env.step(np.zeros(1, np.float32))
    assert (reward, terminated, info["repeat_steps"]) == (1 + 2 + 3, False, 3)
    # Steps 4 and 5; the env raises if stepped a 6th time, so stopping early is required.
    obs, reward, terminated, _, info = env.step(np.zeros(1, np.float32))
    assert (reward, terminated, info["repeat_steps"], obs[0]) == (4 + 5, True, 2, 5.0)


def test_stops_early_on_the_wrapped_time_limit():
    env = ActionRepeat(gym.make(TASK, max_episode_steps=5), 3)
    env.reset(seed=SEED)
    action = np.ones(1, np.float32)
    assert env.step(action)[3] is False
    _, _, terminated, truncated, info = env.step(action)
    assert (terminated, truncated, info["repeat_steps"]) == (False, True, 2)
    assert env.unwrapped.physics.data.time == pytest.approx(5 * 0.01)


@pytest.mark.parametrize("repeat", [0, -1, 1.5, True, "3", None])
def test_bad_repeat_raises(repeat):
    with pytest.raises(ValueError, match="repeat must be an int >= 1"):
        ActionRepeat(CountdownEnv(3), repeat)


def test_repeat_one_is_the_bare_env():
    actions = [np.full(1, 0.5, np.float32)] * 3
    bare = bare_steps(TASK, SEED, actions)
    env = ActionRepeat(gym.make(TASK), 1)
    env.reset(seed=SEED)
    for action, (obs_b, reward_b, _, _) in zip(actions, bare, strict=True):
        obs, reward, *_ = env.step(action)
        np.testing.assert_array_equal(obs, obs_b)
        assert reward == reward_b
    env.close()
