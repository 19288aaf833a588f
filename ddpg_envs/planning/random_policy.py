"""The uniform-random policy's returns: the "0" of the paper's normalized score, stored once per id.

``python -m ddpg_envs.planning random [--ids ID ...] [--episodes 100] [--seed 0]`` runs, for each
id, ``episodes`` episodes of uniform random actions on ``gym.make(id)`` (the registered
defaults): ``env.action_space.seed(seed)``, the first reset with ``seed=seed``, each later
episode continuing both random streams. It writes the id's entry in ``random_scores.json``
beside this module (unless ``--output`` is given), with the returns, the command, the versions,
the machine and the date; entries of other ids are kept. The default ids are every
low-dimensional id and the pixel ids that committed benchmark runs use.

This is the protocol of the benchmark harness's random baselines (``ddpg_sb3.bench``), which
call :func:`random_policy_returns` too: the stored 100-episode returns are the ones its runs
folders recorded, and the first ``k`` returns of an entry are what ``k`` episodes from the same
seed give. :func:`~ddpg_envs.planning.normalized_score` and the harness's report both normalize
by :func:`random_scores`; the harness measures a baseline of its own only for an env this table
lacks or that its runs build with other ``env_kwargs``.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from ddpg_envs import registry
from ddpg_envs.planning.provenance import date, load_scores, machine, versions, write_scores

RANDOM_SCORES_FILE = Path(__file__).with_name("random_scores.json")
SCHEMA_VERSION = 1
RANDOM_POLICY = "uniform random actions"
DEFAULT_EPISODES = 100
DEFAULT_SEED = 0
#: Pixel ids scored by default, beside every low-dimensional id: those of the committed runs.
DEFAULT_PIXEL_IDS = ("ddpg_envs/FixedReacherPixels-v0",)
#: Keys of every id's entry, in the stored order.
ENTRY_KEYS = (
    "mean",
    "std",
    "sem",
    "episodes",
    "seed",
    "returns",
    "policy",
    "seconds",
    "command",
    "versions",
    "machine",
    "date",
)


def default_ids() -> list[str]:
    return [*registry.env_ids(), *DEFAULT_PIXEL_IDS]


def scorable_ids() -> list[str]:
    """Every id the table can hold: the registry's low-dimensional and pixel ids, in order."""
    return [*registry.env_ids(), *registry.pixel_env_ids()]


def random_policy_returns(
    env_id: str, episodes: int, seed: int = 0, env_kwargs: Mapping[str, Any] | None = None
) -> list[float]:
    """Undiscounted returns of ``episodes`` episodes of uniform random actions on
    ``gym.make(env_id, **env_kwargs)``: ``action_space.sample()`` seeded with ``seed``, the
    first reset seeded with ``seed`` and the others continuing its stream."""
    import ddpg_envs  # noqa: F401  (registers the ids in a fresh worker)

    if episodes < 1:
        raise ValueError(f"episodes must be at least 1, got {episodes}")
    env = gym.make(env_id, **(env_kwargs or {}))
    env.action_space.seed(seed)
    returns = []
    try:
        for episode in range(episodes):
            env.reset(seed=seed if episode == 0 else None)
            total, done = 0.0, False
            while not done:
                _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
                total += float(reward)
                done = terminated or truncated
            returns.append(total)
    finally:
        env.close()
    return returns


def summary(returns: list[float]) -> dict[str, float]:
    """Mean, standard deviation and standard error of the mean of ``returns``."""
    n = len(returns)
    return {
        "mean": float(np.mean(returns)),
        "std": float(np.std(returns)),
        "sem": float(np.std(returns, ddof=1) / np.sqrt(n)) if n > 1 else 0.0,
    }


def _load(path: Path) -> dict[str, Any]:
    return load_scores(path, SCHEMA_VERSION, "measure every id again")


def random_scores(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """The stored random-policy returns, ``{env_id: {"mean": ..., "episodes": ..., "returns":
    [...], "seed": ..., "command": ..., ...}}`` (:data:`ENTRY_KEYS`), from ``path`` or the file
    shipped with the package."""
    stored = _load(RANDOM_SCORES_FILE if path is None else Path(path))
    return {env_id: dict(entry) for env_id, entry in stored["scores"].items()}


def random_score(env_id: str, path: str | Path | None = None) -> float:
    """The stored mean return of the random policy on ``env_id``: the normalized score's 0."""
    scores = random_scores(path)
    if env_id not in scores:
        raise KeyError(
            f"no stored random-policy return for {env_id!r}; measure it with `python -m "
            f"ddpg_envs.planning random --ids {env_id}`; stored ids: {sorted(scores)}"
        )
    return float(scores[env_id]["mean"])


def measure(
    ids: Iterable[str],
    episodes: int = DEFAULT_EPISODES,
    seed: int = DEFAULT_SEED,
    output: Path = RANDOM_SCORES_FILE,
    command: str = "",
    log=print,
) -> dict[str, Any]:
    """Measures each id and rewrites ``output`` after each one; returns the stored content."""
    ids = list(ids)
    simulators = {env_id: registry.entry(env_id).simulator for env_id in ids}  # unknown fail first
    stored = _load(output)
    for env_id in ids:
        start = time.perf_counter()
        returns = random_policy_returns(env_id, episodes, seed)
        entry = {
            **summary(returns),
            "episodes": episodes,
            "seed": seed,
            "returns": returns,
            "policy": RANDOM_POLICY,
            "seconds": round(time.perf_counter() - start, 1),
            "command": command,
            "versions": versions(*(("pybullet",) if simulators[env_id] == "bullet" else ())),
            "machine": machine(),
            "date": date(),
        }
        stored["scores"][env_id] = {key: entry[key] for key in ENTRY_KEYS}
        write_scores(output, stored, scorable_ids())
        log(
            f"{env_id}: random mean {entry['mean']:.2f} +- {entry['sem']:.2f} (sem) over "
            f"{episodes} episodes in {entry['seconds']:.0f} s"
        )
    return stored
