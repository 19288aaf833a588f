"""The learning curve of an rl_zoo3 run folder, as a PNG.

It reads what rl_zoo3 already writes into the run folder: the ``Monitor`` files
(``*.monitor.csv``, one line per training episode, with exploration noise) and the
``EvalCallback`` results (``evaluations.npz``, deterministic evaluation episodes every
``--eval-freq`` steps).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display on a server

import matplotlib.pyplot as plt
import numpy as np
from stable_baselines3.common.monitor import get_monitor_files


def training_episodes(run_dir: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(cumulative env steps at each episode end, episode return) of the training episodes of
    every env, in the order they ended (read without pandas, which SB3's ``load_results``
    needs)."""
    rows = []
    for path in get_monitor_files(str(run_dir)):
        with open(path) as f:
            next(f)  # the JSON header line
            table = np.genfromtxt(f, delimiter=",", names=True, ndmin=1)
        if table.size:
            rows.append(np.stack([table["t"], table["l"], table["r"]], axis=1))
    if not rows:
        return np.zeros(0), np.zeros(0)
    episodes = np.concatenate(rows)
    episodes = episodes[np.argsort(episodes[:, 0], kind="stable")]
    return np.cumsum(episodes[:, 1]), episodes[:, 2]


def evaluations(run_dir: str | Path) -> tuple[np.ndarray, np.ndarray] | None:
    """(steps, returns of shape (n_evaluations, n_episodes)) from ``evaluations.npz``, if any."""
    path = Path(run_dir) / "evaluations.npz"
    if not path.is_file():
        return None
    data = np.load(path)
    return data["timesteps"], data["results"]


def plot_learning_curve(run_dir: str | Path, out_path: str | Path, title: str) -> Path:
    """Plots training and evaluation returns against env steps into ``out_path``."""
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    steps, returns = training_episodes(run_dir)
    if len(steps) > 0:  # none when the run stopped before its first episode ended
        ax.plot(steps, returns, "o-", ms=3, lw=1, alpha=0.6, label="training episodes (with noise)")
    evals = evaluations(run_dir)
    if evals is not None and len(evals[0]) > 0:
        eval_steps, results = evals
        mean, std = results.mean(axis=1), results.std(axis=1)
        ax.plot(
            eval_steps, mean, "s-", color="C3", label=f"evaluation (mean of {results.shape[1]})"
        )
        ax.fill_between(eval_steps, mean - std, mean + std, color="C3", alpha=0.2)
    ax.set_xlabel("environment steps")
    ax.set_ylabel("episode return")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    out_path = Path(out_path)
    fig.savefig(out_path)
    plt.close(fig)
    return out_path
