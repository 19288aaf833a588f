"""Helpers shared by the ddpg_sb3 tests."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ddpg_sb3 import PaperDDPG


class TinyImageEnv(gym.Env):
    """Random channels-first uint8 frames; terminates with probability ``p_terminate``."""

    metadata: dict = {"render_modes": []}  # noqa: RUF012

    def __init__(self, shape: tuple[int, int, int] = (9, 16, 16), p_terminate: float = 0.05):
        self.observation_space = spaces.Box(0, 255, shape, np.uint8)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.p_terminate = p_terminate

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        return self.observation_space.sample(), {}

    def step(self, action):
        obs = self.np_random.integers(0, 256, self.observation_space.shape, dtype=np.uint8)
        terminated = bool(self.np_random.random() < self.p_terminate)
        return obs, float(-np.sum(np.square(action))), terminated, False, {}


def make_pendulum(**kwargs) -> PaperDDPG:
    """PaperDDPG on Pendulum-v1, by default with the paper's batch norm: most tests here check
    its machinery, which the low-dimensional default (``paper.DEFAULT_BATCH_NORM``) leaves
    out; ``batch_norm_default=True`` keeps the default."""
    kwargs.setdefault("buffer_size", 10_000)
    kwargs.setdefault("seed", 0)
    if not kwargs.pop("batch_norm_default", False):
        kwargs["policy_kwargs"] = {"batch_norm": True, **(kwargs.get("policy_kwargs") or {})}
    return PaperDDPG("PaperMlpPolicy", "Pendulum-v1", **kwargs)


class ReachTarget1D(gym.Env):
    """Move a point on [-1, 1] to a target: obs (position, target), action a velocity in
    [-1, 1] (step 0.25 a), reward -|position - target| after the move.

    A cheap task that still needs the whole recipe (a critic that ranks actions by state, an
    actor trained through it, batch norm on both): standing still returns about -13 over the
    20-step episodes (time-limit truncated), moving straight to the target about -1.5.
    """

    def __init__(self) -> None:
        self.observation_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)

    def _obs(self) -> np.ndarray:
        return np.array([self.position, self.target], dtype=np.float32)

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.position, self.target = self.np_random.uniform(-1.0, 1.0, 2)
        return self._obs(), {}

    def step(self, action):
        step = 0.25 * float(np.clip(action[0], -1.0, 1.0))
        self.position = float(np.clip(self.position + step, -1.0, 1.0))
        return self._obs(), -abs(self.position - self.target), False, False, {}


def make_reach_target(max_episode_steps: int = 20) -> gym.Env:
    return gym.wrappers.TimeLimit(ReachTarget1D(), max_episode_steps)
