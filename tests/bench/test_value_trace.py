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


# The report ---------------------------------------------------------------------------------

SWINGUP = "ddpg_envs/CartpoleSwingup-v0"
STEPS = (0, 500, 1000)
# (algo, seed) -> (Q, G) per step; None: a run without the value columns (SAC, or older).
VALUES = {
    ("ddpg_paper", 0): ((10.0, 10.0), (30.0, 20.0), (24.0, 20.0)),
    # at step 0, G = 1 is below 0.1 x the run's largest G (50): its +400% is no overestimate
    ("ddpg_paper", 1): ((5.0, 1.0), (12.0, 10.0), (55.0, 50.0)),
    ("sac", 0): None,
}


def test_report_value_section(tmp_path, monkeypatch) -> None:
    from ddpg_sb3.bench import baselines as baselines_module
    from ddpg_sb3.bench import scores
    from ddpg_sb3.bench.report import write_report
    from ddpg_sb3.bench.store import BaselineCache, RunStore

    monkeypatch.setattr(scores, "planner_returns", lambda env_ids: {})
    monkeypatch.setattr(baselines_module, "random_scores", lambda: {}, raising=False)
    runs_dir = tmp_path / "runs"
    for (algo, seed), values in VALUES.items():
        store = RunStore(runs_dir / algo / SWINGUP.replace("/", "-") / f"seed_{seed}")
        store.write_config({"name": algo, "env_id": SWINGUP, "seed": seed, "budget": 1000}, "t")
        for index, step in enumerate(STEPS):
            q, g = (math.nan, math.nan) if values is None else values[index]
            store.append_evaluation(
                {
                    **dict(algo=algo, env=SWINGUP, seed=seed, step=step, return_std=1.0),
                    **dict(episodes=5, episode_length=1000.0, wall_time_s=1.0),
                    **{"return": float(step), "value_estimate": q, "value_realized": g},
                }
            )
        store.mark_done({"steps": 1000})
    BaselineCache(runs_dir / "baselines").write(
        SWINGUP, {"env": SWINGUP, "episodes": 50, "mean": -100.0, "std": 1.0}
    )
    report = write_report(runs_dir, reps=100)
    text = report.read_text()
    section = text[text.index("## Value estimates") :]
    rows = [line for line in section.splitlines() if line.startswith("| CartpoleSwingup-v0 |")]
    # Q mean 39.5 and G mean 35 at 1,000; +20% and +10% then; the largest +50% (seed 0 at 500)
    # and +20% (seed 1 at 500, its step 0 left out)
    assert rows == [
        "| CartpoleSwingup-v0 | ddpg_paper | 39.5 | 35.0 | +20%, +10% | +50%, +20% | 2 x 1,000 |"
    ]
    assert (report.parent / "curves" / "value-ddpg_envs-CartpoleSwingup-v0.png").is_file()


def test_a_goal_dict_observation_gets_values() -> None:
    from stable_baselines3 import HerReplayBuffer

    import ddpg_envs  # noqa: F401

    env = Monitor(gym.make("ddpg_envs/GripperGoal-v0", max_episode_steps=8))
    model = PaperDDPG(
        "PaperMultiInputPolicy",
        env,
        gamma=0.5,  # 5 steps of tail: 3 of the 8 count
        replay_buffer_class=HerReplayBuffer,
        buffer_size=100,
        policy_kwargs={"net_arch": [8]},
        seed=0,
    )
    *_, values = evaluate(model, DummyVecEnv([lambda: env]), episodes=2, seed=0)
    assert values is not None and len(values.estimates) == 6
    assert all(math.isfinite(v) for v in values.means())
