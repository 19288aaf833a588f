"""Reference returns that normalize scores: the uniform-random policy's (score 0) and the
reference planner's (score 1: the paper's iLQG with the true dynamics, or a sampling planner
on the contact tasks where it plans better; ``ddpg_envs.planning`` says which).

The random policy's return of a task is stored once, in the package:
``ddpg_envs.planning.random_scores()`` (100 episodes per id, ``python -m ddpg_envs.planning
random``), the same number ``ddpg_envs.planning.normalized_score()`` uses. It normalizes every
run of an id it has whose ``env_kwargs`` build the registered env (none, or values equal to the
defaults; :func:`ddpg_sb3.signatures.builds_registered_env` compares them).

For any other env (an id the table lacks, such as ``Pendulum-v1``, or runs whose ``env_kwargs``
change the env) the baseline is measured here with the same protocol (``episodes`` episodes of
the spec's ``baselines``, cached per env in the runs folder's ``baselines/`` by
:class:`~ddpg_sb3.bench.store.BaselineCache`) on the env the runs train on, and the cached
record keeps its ``env_kwargs`` (a record without the key was measured with none). A runs folder
holds one baseline per env id, so its runs of one env id share one ``env_kwargs``: a cached
baseline measured with others is an error, never reused nor overwritten. Files in
``baselines/`` for ids the table covers (written before it existed) stay as the folder's record;
they are not read.

The planner's return comes from ``ddpg_envs.planning.reference_scores()``. Where no planner
score exists, the report uses the best return any run reached on the task as score 1, and says
so.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from ddpg_envs import registry
from ddpg_envs.planning.random_policy import (
    RANDOM_POLICY,
    RANDOM_SCORES_FILE,
    random_policy_returns,
    random_scores,
    summary,
)
from ddpg_sb3.bench.store import BaselineCache, RunStore
from ddpg_sb3.signatures import builds_registered_env

#: Where a record of :func:`stored_random_baselines` comes from (its ``"source"``).
STORED_SOURCE = f"ddpg_envs/planning/{RANDOM_SCORES_FILE.name}"


def stored_random_baselines(
    env_ids: Iterable[str], env_kwargs: Mapping[str, Mapping[str, Any]] | None = None
) -> dict[str, dict[str, Any]]:
    """Env id -> the package's stored random-policy record (``mean``, ``episodes``, ``returns``,
    ..., and ``"source"``), for the ids of ``env_ids`` that ``ddpg_envs.planning.random_scores()``
    has and whose ``env_kwargs[env_id]`` (default none) build the registered env."""
    table = random_scores()
    found = {}
    for env_id in env_ids:
        if env_id not in table:
            continue
        kwargs = dict((env_kwargs or {}).get(env_id) or {})
        if not builds_registered_env(env_id, kwargs):
            continue
        found[env_id] = {"env": env_id, "env_kwargs": {}, **table[env_id], "source": STORED_SOURCE}
    return found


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
        **summary(returns),
        "returns": returns,
        "seconds": round(time.perf_counter() - start, 1),
    }
    return str(BaselineCache(folder).write(env_id, record))


def missing_baselines(
    env_ids: Iterable[str],
    folder: Path,
    episodes: int,
    env_kwargs: Mapping[str, Mapping[str, Any]] | None = None,
) -> list[str]:
    """The ids that need a baseline measured into ``folder``: not in the package's table for
    their ``env_kwargs`` (:func:`stored_random_baselines`; none given: the registered env), and
    with no cached record of at least ``episodes`` episodes."""
    env_ids = list(env_ids)
    stored = stored_random_baselines(env_ids, env_kwargs)
    cache = BaselineCache(folder)
    missing = []
    for env_id in (e for e in env_ids if e not in stored):
        record = cache.read(env_id)
        if record is None or record["episodes"] < episodes:
            missing.append(env_id)
    return missing


def mismatched_baselines(
    env_kwargs: Mapping[str, Mapping[str, Any]], folder: Path
) -> dict[str, dict[str, Any]]:
    """Env id -> the ``env_kwargs`` its cached random baseline was measured with, for the ids
    of ``env_kwargs`` (env id -> the env_kwargs of its runs) whose cached one has others. Ids the
    package's table normalizes (:func:`stored_random_baselines`) are left out: their cached
    file is not read."""
    cache = BaselineCache(folder)
    stored = stored_random_baselines(env_kwargs, env_kwargs)
    found: dict[str, dict[str, Any]] = {}
    for env_id, wanted in env_kwargs.items():
        if env_id in stored:
            continue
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
    """Env id -> random-policy record (``mean``, ``episodes``, ...): the package's stored one
    where it applies (:func:`stored_random_baselines`), else the one cached in ``folder``,
    measuring here, with ``episodes`` episodes and ``env_kwargs[env_id]`` (default none), those
    not cached yet. Raises ValueError where a cached one was measured with other
    ``env_kwargs`` than those given (not checked without ``env_kwargs``)."""
    env_ids, cache = list(env_ids), BaselineCache(folder)
    stored = stored_random_baselines(env_ids, env_kwargs)
    measured = [env_id for env_id in env_ids if env_id not in stored]
    if env_kwargs is not None:
        wanted = {env_id: dict(env_kwargs.get(env_id, {})) for env_id in measured}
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
    for env_id in (e for e in measured if cache.read(e) is None):
        print(f"measuring the random policy on {env_id} ({episodes} episodes)", flush=True)
        kwargs = env_kwargs.get(env_id) if env_kwargs is not None else None
        write_random_baseline(env_id, str(folder), episodes, env_kwargs=kwargs)
    cached = {env_id: cache.read(env_id) for env_id in measured}
    return {env_id: stored.get(env_id) or cached[env_id] for env_id in env_ids}  # type: ignore[misc]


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
        for candidate in (env_id, registry.state_id(env_id)):
            if candidate in scores:
                found[env_id] = scores[candidate]
                break
    return found
