"""The evaluations of a runs folder as tables, and their normalization.

Score of a return ``R`` on a task: ``(R - random) / (reference - random)``, the paper's
normalization (uniform-random policy = 0, the reference planner with the true dynamics = 1).
*random* is the package's stored random-policy return (``ddpg_envs.planning.random_scores()``)
where it applies, else a baseline measured into the runs folder's ``baselines/``
(:func:`~ddpg_sb3.bench.baselines.random_baselines`); the reference is the planner's return
where ``ddpg_envs.planning`` provides it, else the best evaluation return any run of the folder
reached on the task (so 1 = the best run here). With the stored random return and the
planner's, a score is ``ddpg_envs.planning.normalized_score(env_id, R)``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ddpg_envs import registry
from ddpg_sb3.bench.baselines import planner_names, planner_returns, random_baselines
from ddpg_sb3.bench.episodes import EPISODE_COLUMNS
from ddpg_sb3.bench.store import CSV_COLUMNS, RunStore

PLANNER, BEST_RUN = "planner", "best run here"
#: ``Normalizer.random_source`` of a baseline measured into the runs folder.
BASELINES_DIR = "baselines/"


def load_runs(runs_dir: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(evaluations: one row per evaluation with the CSV's columns, runs: one row per run
    folder with its algorithm, env, seed, budget, last step, whether it finished and its
    ``learning_starts``)."""
    frames, runs = [], []
    for store, config in _run_stores(runs_dir):
        rows = store.evaluations()
        done = store.done()
        # run.json keeps the budget of the first start; done.json, written only when a budget
        # is reached (and removed when a larger one reopens the run), the one it finished at.
        budget = done.get("budget", done["steps"]) if done is not None else config["budget"]
        runs.append(
            {
                "algo": config["name"],
                "env": config["env_id"],
                "seed": config["seed"],
                "budget": budget,
                "last_step": rows[-1]["step"] if rows else 0,
                "finished": done is not None and done["steps"] >= budget,
                "folder": str(store.folder.relative_to(runs_dir)),
                # Evaluations up to here measure the untrained policy (None: not recorded).
                "learning_starts": config.get("hyperparams", {}).get("learning_starts"),
            }
        )
        if rows:
            frames.append(pd.DataFrame(rows, columns=list(CSV_COLUMNS)))
    evaluations = _concat(frames, CSV_COLUMNS, "step")
    return evaluations, pd.DataFrame(runs)


def load_episodes(runs_dir: str | Path) -> pd.DataFrame:
    """The training episodes of every run folder with an ``episodes.csv`` (spec key
    ``episode_log``): one row per episode, its run's algorithm, env and seed first."""
    frames = []
    for store, config in _run_stores(runs_dir):
        rows = store.episodes()
        if rows:
            run = {"algo": config["name"], "env": config["env_id"], "seed": config["seed"]}
            columns = [*run, *EPISODE_COLUMNS]
            frames.append(pd.DataFrame([{**run, **row} for row in rows], columns=columns))
    return _concat(frames, ("algo", "env", "seed", *EPISODE_COLUMNS), "episode")


def _run_stores(runs_dir: str | Path) -> Iterator[tuple[RunStore, dict[str, Any]]]:
    """Every run folder of ``runs_dir`` in path order, with its ``run.json`` config."""
    for run_json in sorted(Path(runs_dir).glob("*/*/seed_*/run.json")):
        store = RunStore(run_json.parent)
        yield store, store.config()["config"]  # type: ignore[index]


def _concat(frames: list[pd.DataFrame], columns: Iterable[str], last_key: str) -> pd.DataFrame:
    """``frames`` in one table (an empty one with ``columns`` if there are none), sorted by
    env, algorithm, seed and ``last_key``."""
    table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=list(columns))
    return table.sort_values(["env", "algo", "seed", last_key], ignore_index=True)


@dataclasses.dataclass(frozen=True)
class Normalizer:
    """Per-env returns of score 0 (random policy) and 1 (reference), and what the reference
    is (``source``: :data:`PLANNER` or :data:`BEST_RUN`; ``label``: its name in the report,
    e.g. "iLQG planner" or "sampling planner"). ``random_source`` says where each random
    return comes from: the package's table
    (:data:`~ddpg_sb3.bench.baselines.STORED_SOURCE`) or the runs folder's ``baselines/``."""

    random: dict[str, float]
    reference: dict[str, float]
    source: dict[str, str]
    random_episodes: dict[str, int]
    label: dict[str, str]
    random_source: dict[str, str] = dataclasses.field(default_factory=dict)

    def __call__(self, env_id: str, returns: np.ndarray | float) -> np.ndarray:
        low, high = self.random[env_id], self.reference[env_id]
        span = high - low
        if span <= 0:  # no run beat the random policy: no scale to measure progress on
            return np.full_like(np.asarray(returns, dtype=float), np.nan)
        return (np.asarray(returns, dtype=float) - low) / span


def normalizer(
    evaluations: pd.DataFrame,
    baselines_dir: Path,
    baseline_episodes: int,
    env_kwargs: Mapping[str, Mapping[str, Any]] | None = None,
) -> Normalizer:
    """The normalization of every env in ``evaluations``: the package's stored random return
    where it applies, else the folder's (random baselines not cached yet are measured here, with
    ``baseline_episodes`` episodes and the runs' ``env_kwargs``; cached ones are checked against
    them, see :func:`~ddpg_sb3.bench.baselines.random_baselines`)."""
    env_ids = sorted(evaluations["env"].unique())
    records = random_baselines(env_ids, baselines_dir, baseline_episodes, env_kwargs)
    planner, names = planner_returns(env_ids), planner_names(env_ids)
    best = evaluations.groupby("env")["return"].max()
    return Normalizer(
        random={e: float(r["mean"]) for e, r in records.items()},
        reference={e: planner[e] if e in planner else float(best[e]) for e in env_ids},
        source={e: PLANNER if e in planner else BEST_RUN for e in env_ids},
        random_episodes={e: int(r["episodes"]) for e, r in records.items()},
        label={e: names.get(e, PLANNER) if e in planner else BEST_RUN for e in env_ids},
        random_source={e: str(r.get("source", BASELINES_DIR)) for e, r in records.items()},
    )


def final_scores(evaluations: pd.DataFrame, normalize: Normalizer) -> pd.DataFrame:
    """One row per run: its evaluation (step, return) at the last step that every seed of its
    algorithm reached on its task, and the normalized score. So the seeds of a task are
    compared at one budget while a sweep extends them one by one (or one run is cut short)."""
    ordered = evaluations.sort_values("step")
    reached = ordered.groupby(["algo", "env", "seed"])["step"].max()
    common = reached.groupby(["algo", "env"]).min().rename("common_step")
    ordered = ordered.join(common, on=["algo", "env"])
    ordered = ordered[ordered["step"] <= ordered["common_step"]]
    last = ordered.groupby(["algo", "env", "seed"]).tail(1)
    last = last[["algo", "env", "seed", "step", "return"]].reset_index(drop=True)
    last["score"] = [normalize(e, r) for e, r in zip(last["env"], last["return"], strict=True)]
    return last.sort_values(["env", "algo", "seed"], ignore_index=True)


def paper_task(env_id: str) -> tuple[str | None, bool]:
    """(the paper's Table 1 task of ``env_id`` or None, whether it is a pixel id)."""
    for pixels, entries in ((False, registry.ENV_TABLE), (True, registry.pixel_entries())):
        for entry in entries:
            if entry.id == env_id:
                return entry.paper_task, pixels
    return None, False


def score_matrices(scores: pd.DataFrame) -> tuple[dict[str, np.ndarray], list[str], int]:
    """Algorithm -> scores of shape (n_seeds, n_tasks) on the tasks every algorithm has, with
    the same number of seeds everywhere (the smallest count); returns them with the tasks and
    that count. Tasks with no scale (no run above random) are left out."""
    usable = scores.dropna(subset=["score"])
    envs = {algo: set(rows["env"]) for algo, rows in usable.groupby("algo")}
    tasks = sorted(set.intersection(*envs.values())) if envs else []
    seeds = {  # (algo, env) -> its scores in seed order
        key: rows.sort_values("seed")["score"].to_numpy()
        for key, rows in usable[usable["env"].isin(tasks)].groupby(["algo", "env"])
    }
    n_seeds = min((len(cell) for cell in seeds.values()), default=0)
    matrices = {
        algo: np.stack([seeds[algo, env_id][:n_seeds] for env_id in tasks], axis=1)
        if tasks
        else np.zeros((0, 0))
        for algo in envs
    }
    return matrices, tasks, n_seeds
