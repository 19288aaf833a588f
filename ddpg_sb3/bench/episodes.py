"""Training-episode scores of a run (spec key ``episode_log: true``) and the "solved" marks of
the benchmarks that define one.

Some benchmarks are scored on the training episodes themselves, exploration noise included, rather
than on separate evaluations: the 20-arm Reacher of the Udacity Deep Reinforcement Learning
Nanodegree (the project reports of E. M. G. Prado and I. Masmitja) is solved when the score of each
training episode, averaged over the 20 arms, averages at least +30 over 100 consecutive episodes.
With ``episode_log`` a run writes one row per training episode to ``episodes.csv``
(:data:`EPISODE_COLUMNS`): the ``k``-th episode's score is the mean over the vectorized envs of
each env's ``k``-th episode return (the Monitor wrapper's, before any reward normalization),
written when the last env finishes its ``k``-th episode. Envs under one time limit in lockstep (the
20 arms) finish their episodes at the same step; envs that drift apart (an early termination) are
still matched episode by episode.

The "solved" rules are not written here: :data:`SOLVED` names, per env id, the definition its
module provides (``ddpg_envs.mujoco.arm_reacher``'s ``SOLVED_SCORE``, ``SOLVED_WINDOW`` and
``episodes_to_solve``), and the report applies it to ``episodes.csv``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ddpg_envs.mujoco import arm_reacher

EPISODE_COLUMNS = (
    "episode",  # 1, 2, ...: the count of training episodes so far
    "step",  # the run's step (env steps over all envs) when the last env finished it
    "score",  # mean over the envs of their returns in this episode
    "score_std",
    "score_min",
    "score_max",
    "envs",  # how many envs (arms) the mean is over
    "length",  # mean episode length in steps of one env
    "wall_time_s",
)


@dataclasses.dataclass(frozen=True)
class SolvedRule:
    """When a score history (one score per episode, averaged over the envs) solves a task.

    ``episodes_to_solve(scores, score, window)`` returns the episode count at the end of the
    first ``window`` consecutive episodes whose mean is at least ``score``, or None.
    """

    score: float
    window: int
    episodes_to_solve: Callable[[Sequence[float], float, int], int | None]
    source: str

    def solved_at(self, scores: Sequence[float]) -> int | None:
        return self.episodes_to_solve(scores, self.score, self.window)


SOLVED: dict[str, SolvedRule] = {
    "ddpg_envs/ArmReacher-v0": SolvedRule(
        score=arm_reacher.SOLVED_SCORE,
        window=arm_reacher.SOLVED_WINDOW,
        episodes_to_solve=arm_reacher.episodes_to_solve,
        source=(
            "the Udacity Deep Reinforcement Learning Nanodegree's rule, as E. M. G. Prado's and "
            "I. Masmitja's project reports state it; "
            "`ddpg_envs.mujoco.arm_reacher.episodes_to_solve`"
        ),
    ),
}
"""Env id -> its "solved" rule, for the envs whose benchmark defines one."""

DEFAULT_WINDOW = arm_reacher.SOLVED_WINDOW  # moving average of envs without a rule


def moving_average(scores: Sequence[float], window: int) -> np.ndarray:
    """Mean of each ``window`` consecutive scores (empty when there are fewer)."""
    values = np.asarray(scores, dtype=np.float64)
    if len(values) < window:
        return np.zeros(0)
    cumulative = np.concatenate(([0.0], np.cumsum(values)))
    return (cumulative[window:] - cumulative[:-window]) / window


class EpisodeLog:
    """Collects the envs' finished episodes into rows of ``episodes.csv``.

    ``counts[i]``: episodes env ``i`` finished; ``pending``: episode index (0-based) -> env ->
    (return, length) of the episodes some but not all envs finished. Both go into each
    checkpoint (:meth:`state`), so a resumed run continues the numbering and the half-finished
    episodes of the uninterrupted one.
    """

    def __init__(self, n_envs: int, state: dict[str, Any] | None = None) -> None:
        self.n_envs = n_envs
        self.counts = [0] * n_envs
        self.pending: dict[int, dict[int, tuple[float, int]]] = {}
        if state is not None:
            if len(state["counts"]) != n_envs:
                raise RuntimeError(
                    f"the checkpoint's episode log has {len(state['counts'])} envs, the run "
                    f"{n_envs}"
                )
            self.counts = [int(c) for c in state["counts"]]
            self.pending = {
                int(k): {int(i): (float(r), int(n)) for i, (r, n) in v.items()}
                for k, v in state["pending"].items()
            }

    @property
    def episodes(self) -> int:
        """Episodes every env has finished (rows written)."""
        return min(self.counts)

    def state(self) -> dict[str, Any]:
        return {
            "counts": list(self.counts),
            "pending": {k: dict(v) for k, v in self.pending.items()},
        }

    def add(self, env: int, episode_return: float, length: int) -> list[dict[str, Any]]:
        """Records env ``env``'s finished episode; returns the rows (without ``step`` and
        ``wall_time_s``) of the episodes every env has now finished, in order."""
        index = self.counts[env]
        self.counts[env] += 1
        self.pending.setdefault(index, {})[env] = (float(episode_return), int(length))
        rows = []
        while self.pending and len(self.pending.get(min(self.pending), {})) == self.n_envs:
            index = min(self.pending)
            finished = self.pending.pop(index)
            returns = np.array([finished[i][0] for i in range(self.n_envs)])
            lengths = np.array([finished[i][1] for i in range(self.n_envs)])
            rows.append(
                {
                    "episode": index + 1,
                    "score": float(returns.mean()),
                    "score_std": float(returns.std()),
                    "score_min": float(returns.min()),
                    "score_max": float(returns.max()),
                    "envs": self.n_envs,
                    "length": float(lengths.mean()),
                }
            )
        return rows

    def add_infos(self, infos: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
        """The rows completed by one vectorized step, from the Monitor wrapper's ``episode``
        entries of its ``infos``."""
        rows = []
        for env, info in enumerate(infos):
            episode = info.get("episode")
            if episode is not None:
                rows += self.add(env, float(episode["r"]), int(episode["l"]))
        return rows


def summary(scores: Sequence[float], env_id: str) -> dict[str, Any]:
    """Per run: episodes logged, the last and the best moving average (over the rule's window,
    else :data:`DEFAULT_WINDOW`) and, where the env has a rule, the episode that solved it."""
    rule = SOLVED.get(env_id)
    window = rule.window if rule else DEFAULT_WINDOW
    averages = moving_average(scores, window)
    return {
        "episodes": len(scores),
        "window": window,
        "last_average": float(averages[-1]) if len(averages) else float("nan"),
        "best_average": float(averages.max()) if len(averages) else float("nan"),
        "rule": rule,
        "solved_at": rule.solved_at(scores) if rule and len(scores) else None,
    }
