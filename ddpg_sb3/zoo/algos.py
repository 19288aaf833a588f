"""``ddpg_paper`` in rl_zoo3's tables: the algorithm, its hyper-parameter sampler and converter,
and the YAML form of action noise.

rl_zoo3 fixes the choices of ``--algo`` from ``rl_zoo3.utils.ALGOS`` when its parser is built,
before ``--gym-packages`` is imported, so :func:`register` must run before any
rl_zoo3 script parses its arguments. The tables are plain module-level dicts that every rl_zoo3
module imported by name, so adding a key is seen everywhere.

Action noise in YAML: rl_zoo3's ``noise_type: ornstein-uhlenbeck`` builds SB3's OU process with
its default ``dt=1e-2`` (a tenth of the innovation, a hundredth of the mean reversion: not the
paper's process). For ``ddpg_paper`` a YAML mapping is used instead and converted here::

    action_noise: {type: ornstein-uhlenbeck, sigma: 0.2, theta: 0.15, dt: 1.0}
    action_noise: {type: normal, sigma: 0.1}

Leaving ``action_noise`` out gives ``PaperDDPG``'s own default, the paper's OU noise.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import optuna
from rl_zoo3.hyperparams_opt import HYPERPARAMS_CONVERTER, HYPERPARAMS_SAMPLER
from rl_zoo3.utils import ALGOS
from stable_baselines3.common.noise import ActionNoise, NormalActionNoise, VectorizedActionNoise

from ddpg_sb3 import paper
from ddpg_sb3.ddpg import PaperDDPG
from ddpg_sb3.noise import paper_action_noise

ALGO_NAME = "ddpg_paper"

OU_NOISE = "ornstein-uhlenbeck"
NORMAL_NOISE = "normal"
# Keys of the YAML noise mapping, with their defaults (the paper's process for OU).
NOISE_KEYS: dict[str, dict[str, float]] = {
    OU_NOISE: {"sigma": paper.OU_SIGMA, "theta": paper.OU_THETA, "dt": paper.OU_DT},
    NORMAL_NOISE: {"sigma": 0.1},
}


def noise_mapping_errors(spec: Mapping[str, Any]) -> list[str]:
    """What is wrong with a YAML noise mapping (empty when it is valid)."""
    kind = spec.get("type")
    if kind not in NOISE_KEYS:
        return [f"'type' must be one of {sorted(NOISE_KEYS)}, got {kind!r}"]
    errors = []
    for key, value in spec.items():
        if key == "type":
            continue
        if key not in NOISE_KEYS[kind]:
            errors.append(
                f"unknown key {key!r} for {kind} noise; known: {sorted(NOISE_KEYS[kind])}"
            )
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            errors.append(f"{key!r} must be a number, got {type(value).__name__} {value!r}")
        elif value < 0 or (key == "dt" and value == 0):
            errors.append(f"{key!r} must be {'> 0' if key == 'dt' else '>= 0'}, got {value}")
    return errors


def action_noise_from_mapping(spec: Mapping[str, Any], n_actions: int, n_envs: int) -> ActionNoise:
    """The SB3 action noise described by a YAML mapping (see the module docstring); one
    independent process per env, as ``PaperDDPG``'s own default."""
    if errors := noise_mapping_errors(spec):
        raise ValueError(f"action_noise {dict(spec)}: " + "; ".join(errors))
    settings = {**NOISE_KEYS[spec["type"]], **{k: v for k, v in spec.items() if k != "type"}}
    if spec["type"] == OU_NOISE:
        return paper_action_noise(n_actions, n_envs, **settings)
    noise = NormalActionNoise(np.zeros(n_actions), settings["sigma"] * np.ones(n_actions))
    return VectorizedActionNoise(noise, n_envs) if n_envs > 1 else noise


def convert_ddpg_paper_params(params: dict[str, Any]) -> dict[str, Any]:
    """Optuna trial parameters -> ``ddpg_paper`` hyper-parameters (YAML form: the noise is a
    mapping, converted once the action space is known)."""
    return {
        "actor_learning_rate": params["actor_learning_rate"],
        "critic_learning_rate": params["critic_learning_rate"],
        "tau": params["tau"],
        "gamma": 1.0 - params["one_minus_gamma"],
        "batch_size": 2 ** params["batch_size_pow"],
        "policy_kwargs": {
            "batch_norm": params["batch_norm"],
            "critic_weight_decay": params["critic_weight_decay"],
        },
        "action_noise": {"type": OU_NOISE, "sigma": params["noise_sigma"]},
    }


def sample_ddpg_paper_params(
    trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict[str, Any]
) -> dict[str, Any]:
    """rl_zoo3 sampler (``-optimize``): ranges around the paper's values. rl_zoo3 passes the
    result straight to the constructor, so the noise is built here."""
    params = {
        "actor_learning_rate": trial.suggest_float("actor_learning_rate", 1e-5, 1e-3, log=True),
        "critic_learning_rate": trial.suggest_float("critic_learning_rate", 1e-4, 1e-2, log=True),
        "tau": trial.suggest_float("tau", 1e-4, 1e-2, log=True),
        "one_minus_gamma": trial.suggest_float("one_minus_gamma", 1e-3, 5e-2, log=True),
        # 2**4 = 16 (the paper's pixel batch) to 2**8 = 256.
        "batch_size_pow": trial.suggest_int("batch_size_pow", 4, 8),
        "batch_norm": trial.suggest_categorical("batch_norm", [True, False]),
        "critic_weight_decay": trial.suggest_categorical("critic_weight_decay", [0.0, 1e-3, 1e-2]),
        "noise_sigma": trial.suggest_float("noise_sigma", 0.05, 0.5),
    }
    hyperparams = convert_ddpg_paper_params(params)
    hyperparams["action_noise"] = action_noise_from_mapping(
        hyperparams["action_noise"], n_actions, n_envs
    )
    return hyperparams


def register() -> None:
    """Adds ``ddpg_paper`` to rl_zoo3's algorithm, sampler and converter tables and registers
    the ``ddpg_envs`` ids; calling it again changes nothing."""
    import ddpg_envs  # noqa: F401  (registers the ids in the main process)

    ALGOS[ALGO_NAME] = PaperDDPG
    HYPERPARAMS_SAMPLER[ALGO_NAME] = sample_ddpg_paper_params
    HYPERPARAMS_CONVERTER[ALGO_NAME] = convert_ddpg_paper_params
