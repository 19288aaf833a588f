"""How well each run holds what it learned: the report's stability columns.

A run's final evaluation hides a collapse that happened before it and a lucky last evaluation
hides one that is about to happen. Beside the final score the report shows, per run (all
normalized as the final score is, see :mod:`ddpg_sb3.bench.scores`):

- ``last_fifth``: the mean score of the run's last 20% of evaluations (at least one);
- ``best``: the best score of its evaluations after its first update (evaluations up to
  ``learning_starts`` measure the untrained policy, which on some tasks scores well: its
  near-zero actions keep the gripper's hand beside the box it starts next to, about half the
  planner's score on ``Gripper-v0``);
- ``drop``: ``best - final``, how far the run fell from the best it learned (>= 0).

Every column uses the evaluations up to the step at which the run is scored (the last step
every seed of its algorithm reached on the task), so the columns describe the same stretch of
training as the final score.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ddpg_sb3.bench.scores import Normalizer

LAST_FRACTION = 0.2
"""The share of a run's evaluations, counted from its last, that ``last_fifth`` averages."""
COLLAPSE_DROP = 0.1
"""A drop from the best evaluation larger than this (normalized) counts as a collapse."""

STABILITY_COLUMNS = ("algo", "env", "seed", "step", "final", "last_fifth", "best", "drop")


def run_stability(
    evaluations: pd.DataFrame,
    scores: pd.DataFrame,
    normalize: Normalizer,
    learning_starts: Mapping[tuple[str, str, int], int | None] | None = None,
) -> pd.DataFrame:
    """One row per run of ``scores`` (the output of
    :func:`~ddpg_sb3.bench.scores.final_scores`) with :data:`STABILITY_COLUMNS`.
    ``learning_starts`` maps (algo, env, seed) to the run's first update step (missing or
    None: every evaluation counts for ``best``)."""
    rows = []
    learning_starts = learning_starts or {}
    scored_at = {(r.algo, r.env, r.seed): r.step for r in scores.itertuples()}
    for (algo, env_id, seed), run in evaluations.groupby(["algo", "env", "seed"]):
        step = scored_at.get((algo, env_id, seed))
        if step is None:
            continue
        run = run[run["step"] <= step].sort_values("step")
        values = normalize(str(env_id), run["return"].to_numpy(dtype=float))
        count = max(1, math.ceil(LAST_FRACTION * len(values)))
        final, last_fifth = float(values[-1]), float(np.mean(values[-count:]))
        start = learning_starts.get((algo, env_id, seed)) or 0
        learned = values[run["step"].to_numpy() > start]
        best = float(np.max(learned)) if len(learned) else final
        rows.append((algo, env_id, seed, int(step), final, last_fifth, best, best - final))
    return pd.DataFrame(rows, columns=list(STABILITY_COLUMNS))


def algorithm_summary(stability: pd.DataFrame) -> pd.DataFrame:
    """Per algorithm over all its scored runs: how many, the mean final and last-fifth scores,
    the median and largest drop, and the share of runs that collapsed (drop above
    :data:`COLLAPSE_DROP`). Runs on tasks without a scale (no run above random) are left out."""
    usable = stability.dropna(subset=["final", "drop"])
    summary = usable.groupby("algo").agg(
        runs=("drop", "size"),
        final=("final", "mean"),
        last_fifth=("last_fifth", "mean"),
        median_drop=("drop", "median"),
        max_drop=("drop", "max"),
        collapsed=("drop", lambda drops: float(np.mean(drops > COLLAPSE_DROP))),
    )
    return summary.reset_index()
