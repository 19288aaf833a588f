"""Simulator-independent pieces shared by every task: action checks and reward primitives."""

from ddpg_envs.core.actions import ActionChecker
from ddpg_envs.core.rewards import Tolerance, tolerance

__all__ = ["ActionChecker", "Tolerance", "tolerance"]
