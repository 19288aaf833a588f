"""The paper's exploration noise: a discrete-time (dt = 1) Ornstein-Uhlenbeck process.

SB3's ``OrnsteinUhlenbeckActionNoise`` defaults to ``dt=1e-2``, which scales the per-step
innovation by sqrt(dt) = 0.1 and the mean reversion by dt: a tiny, slow process. The paper's
process is x_{t+1} = x_t + theta (mu - x_t) + sigma eps_t (dt = 1), whose stationary standard
deviation is sigma / sqrt(1 - (1 - theta)^2) (0.38 for theta 0.15, sigma 0.2).
"""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.noise import (
    ActionNoise,
    OrnsteinUhlenbeckActionNoise,
    VectorizedActionNoise,
)

from ddpg_sb3 import paper


def paper_action_noise(
    n_actions: int,
    n_envs: int = 1,
    sigma: float = paper.OU_SIGMA,
    theta: float = paper.OU_THETA,
    dt: float = paper.OU_DT,
) -> ActionNoise:
    """The paper's OU noise for ``n_actions`` action dimensions (on actions scaled to [-1, 1]);
    one independent process per env when ``n_envs > 1``, each reset when its env's episode ends.
    """
    if n_actions < 1 or n_envs < 1:
        raise ValueError(f"n_actions and n_envs must be >= 1, got {n_actions} and {n_envs}")
    noise = OrnsteinUhlenbeckActionNoise(
        mean=np.zeros(n_actions), sigma=sigma * np.ones(n_actions), theta=theta, dt=dt
    )
    return VectorizedActionNoise(noise, n_envs) if n_envs > 1 else noise


def stationary_std(sigma: float = paper.OU_SIGMA, theta: float = paper.OU_THETA) -> float:
    """Stationary standard deviation of the discrete-time (dt = 1) OU process."""
    return sigma / float(np.sqrt(1.0 - (1.0 - theta) ** 2))


def ou_dt(noise: ActionNoise | None) -> float | None:
    """The ``dt`` of an (optionally vectorized) SB3 OU noise, None for any other noise."""
    if isinstance(noise, VectorizedActionNoise):
        noise = noise.base_noise
    if isinstance(noise, OrnsteinUhlenbeckActionNoise):
        return float(noise._dt)
    return None
