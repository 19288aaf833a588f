"""The harness's value columns: the critic's Q(s, mu(s)) beside the discounted return that
followed, per evaluation (``ddpg_sb3.bench.run.ValueTrace``), checked against hand-computed
returns and the critic's own output."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3 import SAC, TD3
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

from ddpg_sb3 import PaperDDPG
from ddpg_sb3.bench.run import VALUE_TAIL_SHARE, ValueTrace, evaluate


class Countdown(gym.Env):
    """Observation t / length, reward 1 + t, ``length`` steps; the end is a termination or,
    with ``truncate``, a time limit."""

    observation_space = spaces.Box(0.0, 1.0, (1,), np.float32)
    action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, length: int, truncate: bool) -> None:
        self.length, self.truncate, self.t = length, truncate, 0

    def obs(self) -> np.ndarray:
        return np.array([self.t / self.length], np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return self.obs(), {}

    def step(self, action):
        reward = 1.0 + self.t
        self.t += 1
        end = self.t == self.length
        return self.obs(), reward, end and not self.truncate, end and self.truncate, {}


def critic_of(model, t: int, length: int) -> float:
    obs = th.tensor([[t / length]], dtype=th.float32)
    with th.no_grad():
        return float(model.critic.q1_forward(obs, model.actor(obs)))


@pytest.mark.parametrize("truncate", [False, True])
def test_estimates_and_returns_match_hand_computed_values(truncate: bool) -> None:
    gamma, length = 0.5, 8
    env = Monitor(Countdown(length, truncate))
    model = TD3("MlpPolicy", env, gamma=gamma, policy_kwargs={"net_arch": [8]}, seed=0)
    model.policy.set_training_mode(False)
    *_, values = evaluate(model, DummyVecEnv([lambda: env]), episodes=2, seed=0)
    assert values is not None
    tail = math.ceil(math.log(VALUE_TAIL_SHARE) / math.log(gamma))  # 5 steps at gamma 0.5
    counted = length - tail if truncate else length
    rewards = 1.0 + np.arange(length)
    returns = [sum(gamma**k * r for k, r in enumerate(rewards[t:])) for t in range(counted)]
    q = [critic_of(model, t, length) for t in range(counted)]
    estimate, realized = values.means()
    assert realized == pytest.approx(np.mean(returns))  # the same in both episodes
    assert estimate == pytest.approx(np.mean(q), rel=1e-6)


def test_paper_ddpg_estimates_are_in_reward_units() -> None:
    env = Monitor(Countdown(4, truncate=False))
    model = PaperDDPG("PaperMlpPolicy", env, gamma=0.5, reward_scale=0.1, seed=0)
    model.policy.set_training_mode(False)
    *_, values = evaluate(model, DummyVecEnv([lambda: env]), episodes=1, seed=0)
    q = [critic_of(model, t, 4) / 0.1 for t in range(4)]
    assert values is not None and values.means()[0] == pytest.approx(np.mean(q), rel=1e-6)


def test_no_values_for_a_stochastic_actor_or_where_every_step_is_cut() -> None:
    env = Monitor(Countdown(4, truncate=True))
    sac = SAC("MlpPolicy", env, policy_kwargs={"net_arch": [8]}, seed=0)
    assert not ValueTrace.applies(sac)
    *_, values = evaluate(sac, DummyVecEnv([lambda: env]), episodes=1, seed=0)
    assert values is None
    # gamma 0.99: a 4-step truncated episode has no step 300 steps before its limit
    td3 = TD3("MlpPolicy", env, policy_kwargs={"net_arch": [8]}, seed=0)
    *_, values = evaluate(td3, DummyVecEnv([lambda: env]), episodes=1, seed=0)
    assert values is not None and all(math.isnan(v) for v in values.means())
