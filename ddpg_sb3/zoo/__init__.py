"""rl-baselines3-zoo (``rl_zoo3``) training for this project: ``ddpg_paper`` in rl_zoo3's tables,
a config check run before training, and the README's main job.

Run ``python -m ddpg_sb3.zoo train --algo ddpg_paper --env ddpg_envs/CartpoleSwingup-v0``; see
:mod:`ddpg_sb3.zoo.cli` for the commands. In Python, :mod:`ddpg_sb3.zoo.training` trains,
evaluates and records a run with keyword arguments; call :func:`register` before using
``rl_zoo3.utils.ALGOS["ddpg_paper"]`` directly.
"""

from ddpg_sb3.zoo.algos import ALGO_NAME, action_noise_from_mapping, register
from ddpg_sb3.zoo.validation import ConfigError, validate_config

__all__ = ["ALGO_NAME", "ConfigError", "action_noise_from_mapping", "register", "validate_config"]
