"""Reference returns that normalize scores: the uniform-random policy's (score 0) and the
reference planner's (score 1: the paper's iLQG with the true dynamics, or a sampling planner
on the contact tasks where it plans better; ``ddpg_envs.planning`` says which).

The random policy's return is measured here (``episodes`` episodes, cached per env by
:class:`~ddpg_sb3.bench.store.BaselineCache`) on the env the runs train on: ``gym.make`` with the
``env_kwargs`` of their hyper-parameters (none: the registered defaults), which the cached record
keeps (``"env_kwargs"``; a record without the key was measured with none). A runs folder holds
one baseline per env id, so its runs of one env id share one ``env_kwargs``: a cached baseline
measured with others is an error, never reused nor overwritten. The planner's comes from
``ddpg_envs.planning.reference_scores()`` once that module provides it. Where no planner score
exists, the report uses the best return any run reached on the task as score 1, and says so.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from ddpg_envs import registry
from ddpg_sb3.bench.store import BaselineCache, RunStore

RANDOM_POLICY = "uniform random actions"


def random_policy_returns(
    env_id: str, episodes: int, seed: int = 0, env_kwargs: Mapping[str, Any] | None = None
) -> list[float]:
    """Undiscounted returns of ``episodes`` episodes of uniform random actions (the paper's
    score-0 policy) on ``gym.make(env_id, **env_kwargs)``, the first reset seeded with ``seed``
    and the others continuing its stream."""
    import ddpg_envs  # noqa: F401  (registers the ids in a fresh worker)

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


def write_random_baseline(
    env_id: str,
    folder: str,
    episodes: int,
    seed: int = 0,
    env_kwargs: Mapping[str, Any] | None = None,
) -> str:
    """Measures the random policy on ``env_id`` built with ``env_kwargs`` and caches it in
    ``folder``; returns the file. The task Ray runs for each env of a sweep."""
    start = time.perf_counter()
    returns = random_policy_returns(env_id, episodes, seed, env_kwargs)
    record = {
        "env": env_id,
        "env_kwargs": dict(env_kwargs or {}),
        "policy": RANDOM_POLICY,
        "episodes": episodes,
        "seed": seed,
        "mean": float(np.mean(returns)),
        "std": float(np.std(returns)),
        "sem": float(np.std(returns, ddof=1) / np.sqrt(len(returns))) if len(returns) > 1 else 0.0,
        "returns": returns,
        "seconds": round(time.perf_counter() - start, 1),
    }
    return str(BaselineCache(folder).write(env_id, record))


def missing_baselines(env_ids: Iterable[str], folder: Path, episodes: int) -> list[str]:
    """The ids whose cached random baseline is missing or has fewer than ``episodes``."""
    cache = BaselineCache(folder)
    missing = []
    for env_id in env_ids:
        record = cache.read(env_id)
        if record is None or record["episodes"] < episodes:
            missing.append(env_id)
    return missing


def mismatched_baselines(
    env_kwargs: Mapping[str, Mapping[str, Any]], folder: Path
) -> dict[str, dict[str, Any]]:
    """Env id -> the ``env_kwargs`` its cached random baseline was measured with, for the ids
    of ``env_kwargs`` (env id -> the env_kwargs of its runs) whose cached one has others."""
    cache = BaselineCache(folder)
    found: dict[str, dict[str, Any]] = {}
    for env_id, wanted in env_kwargs.items():
        record = cache.read(env_id)
        if record is not None and record.get("env_kwargs", {}) != dict(wanted):
            found[env_id] = record.get("env_kwargs", {})
    return found


def runs_env_kwargs(folders: Iterable[Path]) -> dict[str, dict[str, Any]]:
    """Env id -> the ``env_kwargs`` of the runs in run ``folders`` (from their ``run.json``);
    raises ValueError where runs of one env id have different ones."""
    found: dict[str, dict[str, Any]] = {}
    for folder in folders:
        record = RunStore(folder).config()
        if record is None:
            continue
        env_id = record["config"]["env_id"]
        kwargs = dict(record["config"].get("hyperparams", {}).get("env_kwargs") or {})
        if found.setdefault(env_id, kwargs) != kwargs:
            raise ValueError(
                f"runs of {env_id} use different env_kwargs ({found[env_id]!r} and {kwargs!r}), "
                f"{folder} among them: one random baseline cannot normalize both; keep them in "
                "separate runs folders"
            )
    return found


def random_baselines(
    env_ids: Iterable[str],
    folder: Path,
    episodes: int,
    env_kwargs: Mapping[str, Mapping[str, Any]] | None = None,
) -> dict[str, dict[str, Any]]:
    """Env id -> cached random-policy record (``mean``, ``episodes``, ...), measuring here,
    with ``episodes`` episodes and ``env_kwargs[env_id]`` (default none), those not cached
    yet. Raises ValueError where a cached one was measured with other ``env_kwargs`` than
    those given (not checked without ``env_kwargs``)."""
    env_ids, cache = list(env_ids), BaselineCache(folder)
    if env_kwargs is not None:
        wanted = {env_id: dict(env_kwargs.get(env_id, {})) for env_id in env_ids}
        mismatched = mismatched_baselines(wanted, folder)
        if mismatched:
            raise ValueError(
                "; ".join(
                    f"{cache.path(e)} was measured with env_kwargs {kwargs!r}, the runs of {e} "
                    f"use {wanted[e]!r}"
                    for e, kwargs in mismatched.items()
                )
                + ": move that file away (it is measured again) or report those runs apart"
            )
    for env_id in missing_baselines(env_ids, folder, 1):
        print(f"measuring the random policy on {env_id} ({episodes} episodes)", flush=True)
        kwargs = env_kwargs.get(env_id) if env_kwargs is not None else None
        write_random_baseline(env_id, str(folder), episodes, env_kwargs=kwargs)
    return {env_id: cache.read(env_id) for env_id in env_ids}  # type: ignore[misc]


def _state_id(env_id: str) -> str:
    """The low-dimensional id a pixel id renders (the same task, the same returns)."""
    for entry in registry.pixel_entries():
        if entry.id == env_id:
            return str(entry.kwargs["env_id"])
    return env_id


# What the report calls each planner of ``reference_scores()`` (its ``"planner"`` field).
PLANNER_NAMES = {"ilqg": "iLQG planner", "sampling": "sampling planner"}


def planner_returns(env_ids: Iterable[str]) -> dict[str, float]:
    """Env id -> the reference planner's mean return, for the ids it has scored (a pixel id
    takes its task's score); empty where ``ddpg_envs.planning`` has no ``reference_scores()``."""
    return {
        env_id: float(entry["mean"] if isinstance(entry, Mapping) else entry)
        for env_id, entry in _planner_entries(env_ids).items()
    }


def planner_names(env_ids: Iterable[str]) -> dict[str, str]:
    """Env id -> which planner scored it ("iLQG planner", "sampling planner"; "planner" where
    the stored score does not say), for the ids :func:`planner_returns` has a score for."""
    names = {}
    for env_id, entry in _planner_entries(env_ids).items():
        kind = entry.get("planner") if isinstance(entry, Mapping) else None
        names[env_id] = PLANNER_NAMES.get(str(kind), f"{kind} planner" if kind else "planner")
    return names


def _planner_entries(env_ids: Iterable[str]) -> dict[str, Any]:
    """Env id -> its stored planner score (a mapping with ``"mean"``, or a number)."""
    try:
        from ddpg_envs.planning import reference_scores  # type: ignore[attr-defined]
    except ImportError:
        return {}
    scores: dict[str, Any] = reference_scores()
    found = {}
    for env_id in env_ids:
        for candidate in (env_id, _state_id(env_id)):
            if candidate in scores:
                found[env_id] = scores[candidate]
                break
    return found
