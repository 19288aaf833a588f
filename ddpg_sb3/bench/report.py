"""``python -m ddpg_sb3.bench report RUNS_DIR``: a Markdown report of a runs folder.

Into ``RUNS_DIR/report/`` (or ``--out``):

- ``report.md``: what ran; how scores are normalized (and against what); a table in the
  layout of the paper's Table 1 per algorithm, the paper's numbers beside ours; the other
  tasks; final returns; rliable aggregates (IQM, mean, median, optimality gap with 95%
  stratified bootstrap intervals) and performance profiles;
- ``curves/<env>.png``: evaluation return against env steps per task, one line per algorithm
  (mean over seeds, 95% bootstrap band over seeds), random policy and reference as lines;
- ``profiles.png``: the performance profiles;
- ``evaluations.csv``: every evaluation of every run (algo, env, seed, step, return, ...), and
  ``scores.csv``: the final score of every run, for anyone to re-plot;
- for tasks whose env reports ``info["is_success"]``: a success-rate section (the share of
  each evaluation's episodes that ended in success, per algorithm and seed at the scored step)
  and ``curves/success-<env>.png`` beside each task's return curve;
- for DDPG, TD3 and PaperDDPG runs with value columns: a value-estimate section (the critic's
  Q(s, mu(s)) against the discounted return that followed, per seed) and
  ``curves/value-<env>.png`` (both against steps, per run);
- for runs with the spec's ``episode_log``: a section on the training episodes (each one's
  score averaged over the run's envs), with the episodes until solved where the env defines
  "solved" (:data:`ddpg_sb3.bench.episodes.SOLVED`: the 20-arm Reacher's 100-episode average
  of +30), ``curves/episodes-<env>.png`` and ``episodes.csv`` (every logged episode).

Per run, the *final score* is the normalized mean return of its last evaluation (at its budget
when finished). Per task, "av" is the mean of the final scores over seeds and "best" the best
seed's, as in the paper's Table 1 (5 seeds there, at most 2.5M steps).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display on a server

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ddpg_envs import registry
from ddpg_sb3.bench import episodes as episode_scores
from ddpg_sb3.bench.aggregate import aggregate_table, mean_band, performance_profiles
from ddpg_sb3.bench.baselines import runs_env_kwargs
from ddpg_sb3.bench.scores import (
    BASELINES_DIR,
    BEST_RUN,
    PLANNER,
    Normalizer,
    final_scores,
    load_episodes,
    load_runs,
    normalizer,
    paper_task,
    score_matrices,
)
from ddpg_sb3.bench.spec import DEFAULT_BASELINE_EPISODES
from ddpg_sb3.bench.stability import (
    COLLAPSE_DROP,
    LAST_FRACTION,
    algorithm_summary,
    run_stability,
)

# The paper's Table 1 (Lillicrap et al. 2016): task -> (low-dim av, low-dim best, pixels av,
# pixels best), normalized as here: random policy 0, iLQG planner 1; 5 seeds.
PAPER_TABLE_1: dict[str, tuple[float, float, float, float]] = {
    "cartpole": (0.844, 1.115, 0.482, 1.138),
    "cartpoleBalance": (0.951, 1.000, 0.335, 0.996),
    "reacher": (0.720, 0.987, 0.194, 0.878),
    "fixedReacher": (0.849, 1.021, 0.693, 0.981),
    "gripper": (0.655, 0.972, 0.406, 0.790),
    "gripperRandom": (0.618, 0.937, 0.082, 0.791),
    "cheetah": (0.903, 1.206, 0.457, 0.792),
    "hardCheetah": (1.311, 1.990, 1.204, 1.431),
    "walker2d": (0.705, 1.573, 0.944, 1.476),
}


def _num(value: float, digits: int = 3) -> str:
    return "–" if value is None or not np.isfinite(value) else f"{value:.{digits}f}"


def _short(env_id: object) -> str:
    return str(env_id).removeprefix(f"{registry.NAMESPACE}/")


def _extent(cell: pd.DataFrame) -> str:
    """The seeds of a task and the step they are scored at."""
    return f"{len(cell)} x {int(cell['step'].min()):,}"


def _av_best(cell: pd.DataFrame) -> tuple[str, str]:
    values = cell["score"].to_numpy(dtype=float)
    return _num(np.mean(values)), _num(np.max(values))


def _episodes(counts: dict[str, int]) -> str:
    low, high = min(counts.values()), max(counts.values())
    return f"{low}" if low == high else f"{low} to {high}"


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A Markdown table and the blank line after it."""
    lines = [f"| {' | '.join(header)} |", f"|{'---|' * len(header)}"]
    return [*lines, *(f"| {' | '.join(row)} |" for row in rows), ""]


def _dict_table(rows: list[dict[str, str]]) -> list[str]:
    """:func:`_table` of rows given as column -> cell, with the first row's columns."""
    return _table(list(rows[0]), [list(row.values()) for row in rows])


def _per_task(
    frame: pd.DataFrame, cells: Callable[[str, pd.DataFrame], dict[str, str]]
) -> list[str]:
    """A table with one row per (env, algorithm) of ``frame``: the env, the algorithm and the
    columns that ``cells(env_id, rows)`` returns (column -> cell)."""
    body = [
        {"env": _short(env_id), "algorithm": str(algo), **cells(str(env_id), rows)}
        for (env_id, algo), rows in frame.groupby(["env", "algo"])
    ]
    return _dict_table(body)


def _images(paths: dict[str, Path], out: Path, alt: str = "") -> list[str]:
    """Markdown image lines of ``paths`` (env id -> PNG), relative to ``out``, in env order."""
    return [
        line
        for env_id, path in sorted(paths.items())
        for line in (f"![{_short(env_id)}{alt}]({path.relative_to(out)})", "")
    ]


# Plots -------------------------------------------------------------------------------------


def _env_png(out_dir: Path, env_id: str, prefix: str = "") -> Path:
    return out_dir / f"{prefix}{env_id.replace('/', '-')}.png"


def _save_figure(fig: Figure, ax: Axes, path: Path, legend_size: int | None = 8) -> Path:
    """Grid and legend of a one-axes report figure, saved to ``path`` and closed."""
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_size, loc="best")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _plot_mean_bands(ax: Axes, rows: pd.DataFrame, value: str, algos: list[str], reps: int) -> None:
    """Per algorithm of ``rows``: the mean of ``value`` over seeds with a 95% bootstrap band,
    in the colour of the algorithm's place in ``algos``."""
    for algo, algo_rows in rows.groupby("algo"):
        table = algo_rows.pivot_table(index="seed", columns="step", values=value)
        # Only the steps every seed reached: a mean over a changing set of seeds would jump.
        table = table.dropna(axis=1)
        steps = table.columns.to_numpy()
        mean, low, high = mean_band(table.to_numpy(dtype=float), reps=reps)
        color = f"C{algos.index(str(algo))}"
        ax.plot(steps, mean, color=color, label=f"{algo} ({len(table)} seeds)")
        ax.fill_between(steps, low, high, color=color, alpha=0.2, lw=0)


def plot_curves(
    evaluations: pd.DataFrame, normalize: Normalizer, out_dir: Path, reps: int
) -> dict[str, Path]:
    """One PNG per env: mean evaluation return over seeds with a 95% bootstrap band."""
    paths = {}
    for env_id, rows in evaluations.groupby("env"):
        env_id = str(env_id)
        fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
        _plot_mean_bands(ax, rows, "return", sorted(rows["algo"].unique()), reps)
        ax.axhline(normalize.random[env_id], color="gray", ls=":", label="random policy")
        reference, label = normalize.reference[env_id], normalize.label[env_id]
        ax.axhline(reference, color="black", ls="--", lw=0.8, label=label)
        ax.set(xlabel="environment steps", ylabel="evaluation return", title=_short(env_id))
        paths[env_id] = _save_figure(fig, ax, _env_png(out_dir, env_id))
    return paths


def plot_success_curves(evaluations: pd.DataFrame, out_dir: Path, reps: int) -> dict[str, Path]:
    """One PNG per env with success data: the mean success rate over seeds with a 95% bootstrap
    band, each algorithm in the colour of its return curve."""
    paths = {}
    for env_id, rows in evaluations.groupby("env"):
        env_id = str(env_id)
        known = rows.dropna(subset=["success_rate"])
        if known.empty:
            continue
        fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
        # In the return curves' colour order, which counts the algorithms without success data.
        _plot_mean_bands(ax, known, "success_rate", sorted(rows["algo"].unique()), reps)
        ax.set(xlabel="environment steps", ylabel="evaluation success rate", ylim=(-0.02, 1.02))
        ax.set_title(f"{_short(env_id)}: success rate")
        paths[env_id] = _save_figure(fig, ax, _env_png(out_dir, env_id, "success-"))
    return paths


def plot_profiles(
    profiles: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]], taus: np.ndarray, path: Path
) -> Path:
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    for index, (algo, (profile, low, high)) in enumerate(sorted(profiles.items())):
        ax.plot(taus, profile, color=f"C{index}", label=algo)
        ax.fill_between(taus, low, high, color=f"C{index}", alpha=0.2, lw=0)
    ax.set(xlabel="normalized score τ", ylabel="fraction of runs with score > τ")
    ax.set_ylim(-0.02, 1.02)
    return _save_figure(fig, ax, path, legend_size=None)


def plot_episodes(episodes: pd.DataFrame, out_dir: Path) -> dict[str, Path]:
    """One PNG per env: each run's training-episode scores and their moving average, with the
    solved score as a line where the env has one."""
    paths = {}
    for env_id, env_rows in episodes.groupby("env"):
        env_id = str(env_id)
        summary = episode_scores.summary([], env_id)
        rule, window = summary["rule"], summary["window"]
        fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
        for index, ((algo, seed), rows) in enumerate(env_rows.groupby(["algo", "seed"])):
            scores = rows["score"].to_numpy(dtype=float)
            ax.plot(rows["episode"], scores, color=f"C{index}", alpha=0.3, lw=0.8)
            # Empty while a run has fewer episodes than the window, labelled all the same.
            average = episode_scores.moving_average(scores, window)
            episodes_axis = rows["episode"].to_numpy()[window - 1 :]
            ax.plot(episodes_axis, average, color=f"C{index}", label=f"{algo} seed {seed}")
        if rule is not None:
            ax.axhline(rule.score, color="black", ls="--", lw=0.8, label=f"solved: {rule.score:g}")
        ax.set(xlabel="training episode", ylabel=f"score (thin), {window}-episode average (thick)")
        ax.set_title(f"{_short(env_id)}: training episodes")
        paths[env_id] = _save_figure(fig, ax, _env_png(out_dir, env_id, "episodes-"))
    return paths


# Sections ----------------------------------------------------------------------------------


def table1_lines(scores: pd.DataFrame) -> list[str]:
    """The paper's Table 1 layout per algorithm, the paper's DDPG numbers beside ours."""
    kinds = ("low-dim", "pixels")
    header = ["task"]
    for kind in kinds:
        header += [f"{kind} av", "paper", f"{kind} best", "paper"]
    header.append("seeds, steps")
    lines: list[str] = []
    for algo, rows in scores.groupby("algo"):
        cells: dict[str, dict[str, pd.DataFrame]] = {}  # task -> kind -> its runs
        for env_id, env_rows in rows.groupby("env"):
            task, pixels = paper_task(str(env_id))
            if task is not None:
                cells.setdefault(task, {})["pixels" if pixels else "low-dim"] = env_rows
        body = []
        for task, paper in PAPER_TABLE_1.items():
            ran = cells.get(task)
            if ran is None:
                continue
            row = [task]
            for index, kind in enumerate(kinds):
                av, best = _av_best(ran[kind]) if kind in ran else ("", "")
                row += [av, _num(paper[2 * index]), best, _num(paper[2 * index + 1])]
            row.append("; ".join(f"{kind}: {_extent(ran[kind])}" for kind in kinds if kind in ran))
            body.append(row)
        if body:
            lines += [f"### {algo}", "", *_table(header, body)]
    return lines


def other_tasks_lines(scores: pd.DataFrame) -> list[str]:
    """Tasks outside the paper's Table 1 (Jenga, ...): av and best per algorithm."""
    rows = scores[[paper_task(e)[0] is None for e in scores["env"]]]
    if rows.empty:
        return []

    def cells(env_id: str, cell: pd.DataFrame) -> dict[str, str]:
        av, best = _av_best(cell)
        return {"av": av, "best": best, "seeds x steps": _extent(cell)}

    return ["## Other tasks", "", *_per_task(rows, cells)]


def returns_lines(scores: pd.DataFrame, normalize: Normalizer) -> list[str]:
    def cells(env_id: str, cell: pd.DataFrame) -> dict[str, str]:
        values = cell["return"].to_numpy(dtype=float)
        return {
            "final return (mean ± std)": f"{np.mean(values):.1f} ± {np.std(values):.1f}",
            "best": f"{np.max(values):.1f}",
            "random": f"{normalize.random[env_id]:.1f}",
            "score-1 return": f"{normalize.reference[env_id]:.1f} ({normalize.label[env_id]})",
        }

    return ["## Final returns", "", *_per_task(scores, cells)]


def stability_lines(
    evaluations: pd.DataFrame,
    scores: pd.DataFrame,
    runs: pd.DataFrame,
    normalize: Normalizer,
    out: Path,
) -> list[str]:
    """The stability section: per algorithm and per task, the final score beside the mean of
    the last evaluations and the drop from each run's best evaluation (``stability.csv``)."""
    starts = {
        (r.algo, r.env, r.seed): None if pd.isna(r.learning_starts) else int(r.learning_starts)
        for r in runs.itertuples()
    }
    stability = run_stability(evaluations, scores, normalize, starts)
    stability.to_csv(out / "stability.csv", index=False)
    summary = algorithm_summary(stability)
    if summary.empty:
        return []
    share = f"{LAST_FRACTION:.0%}"
    header = ["algorithm", "runs", "final (mean)", f"last {share} (mean)", "median drop"]
    body = [
        [
            str(r.algo),
            str(r.runs),
            _num(r.final),
            _num(r.last_fifth),
            _num(r.median_drop),
            _num(r.max_drop),
            f"{r.collapsed:.0%}",
        ]
        for r in summary.itertuples()
    ]
    return [
        "## Stability",
        "",
        f"Normalized, per run: *final* is the scored evaluation, *last {share}* the mean of the "
        f"run's last {share} of evaluations, *drop* the score of its best evaluation after its "
        "first update (before it, the untrained policy is measured) minus the final one. A run "
        f"whose drop exceeds {COLLAPSE_DROP:g} counts as *collapsed*. Per run: "
        "[`stability.csv`](stability.csv).",
        "",
        *_table([*header, "largest drop", "collapsed"], body),
        *_per_task(
            stability,
            lambda env_id, cell: {
                "final av": _num(cell["final"].mean()),
                f"last {share} av": _num(cell["last_fifth"].mean()),
                "median drop": _num(cell["drop"].median()),
                "largest drop": _num(cell["drop"].max()),
                "drop per seed": ", ".join(f"{d:.2f}" for d in cell.sort_values("seed")["drop"]),
            },
        ),
    ]


def success_lines(
    evaluations: pd.DataFrame, scores: pd.DataFrame, out: Path, reps: int
) -> list[str]:
    """The success-rate section: per task whose env reports success, each algorithm's success
    rate at the scored step (mean over seeds, and per seed), and the success-rate curves."""
    with_success = sorted(evaluations.dropna(subset=["success_rate"])["env"].unique())
    if not with_success:
        return []
    final = scores.merge(evaluations, on=["algo", "env", "seed", "step"], how="left")

    def cells(env_id: str, cell: pd.DataFrame) -> dict[str, str]:
        cell = cell.sort_values("seed")
        rates = cell["success_rate"].to_numpy(dtype=float)
        return {
            "success rate (mean)": _num(
                np.nanmean(rates) if np.isfinite(rates).any() else np.nan, 2
            ),
            "per seed": ", ".join(_num(r, 2) for r in rates),
            "seeds x steps": _extent(cell),
            "episodes": f"{int(cell['episodes'].min())}",
        }

    lines = [
        "## Success rate",
        "",
        "For the tasks whose env reports `is_success` in its step `info` (each task's condition "
        "is in its env's docstring, section *Success*): the share of an evaluation's deterministic "
        "episodes whose last step succeeded, at the step each run is scored at; mean over the "
        "seeds that recorded it (–: runs from before success was recorded), and per seed in "
        "seed order.",
        "",
        *_per_task(final[final["env"].isin(with_success)], cells),
    ]
    without = sorted(set(evaluations["env"]) - set(with_success))
    if without:
        lines += [
            "No success data for "
            + ", ".join(_short(e) for e in without)
            + " (the task defines no success, or its runs predate the success column).",
            "",
        ]
    return lines + _images(
        plot_success_curves(evaluations, out / "curves", reps), out, " success rate"
    )


def _overestimate(rows: pd.DataFrame) -> pd.Series:
    """(Q - G) / |G| per evaluation row: the critic's relative error on its policy's return."""
    return (rows["value_estimate"] - rows["value_realized"]) / rows["value_realized"].abs()


#: Evaluations whose realized return is below this share of the run's largest are left out of
#: the largest relative overestimate: near G = 0 (an untrained policy) the ratio means nothing.
VALUE_RATIO_FLOOR = 0.1


def plot_value_curves(evaluations: pd.DataFrame, out_dir: Path) -> dict[str, Path]:
    """One PNG per env with value data: per run, the critic's estimate Q (dashed) and the
    realized return G (solid) against steps, one colour per run."""
    paths = {}
    for env_id, rows in evaluations.dropna(subset=["value_estimate"]).groupby("env"):
        env_id = str(env_id)
        fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
        runs = rows.sort_values("step").groupby(["algo", "seed"])
        for index, ((algo, seed), run) in enumerate(runs):
            color = f"C{index % 10}"
            ax.plot(run["step"], run["value_realized"], color=color, label=f"{algo} seed {seed}: G")
            ax.plot(run["step"], run["value_estimate"], color=color, ls="--", label="Q")
        ax.set(xlabel="environment steps", ylabel="discounted return")
        ax.set_title(f"{_short(env_id)}: critic's Q(s, mu(s)) (dashed) and realized G (solid)")
        paths[env_id] = _save_figure(fig, ax, _env_png(out_dir, env_id, "value-"))
    return paths


def value_lines(evaluations: pd.DataFrame, scores: pd.DataFrame, out: Path) -> list[str]:
    """The value-estimate section: per task with value data, each seed's critic estimate
    against the return its policy got, at the scored step and over the run."""
    known = evaluations.dropna(subset=["value_estimate", "value_realized"])
    if known.empty:
        return []
    final = scores.merge(known, on=["algo", "env", "seed", "step"], how="inner")

    def cells(env_id: str, cell: pd.DataFrame) -> dict[str, str]:
        cell = cell.sort_values("seed")
        runs = known[(known["env"] == env_id) & (known["algo"] == cell["algo"].iloc[0])]
        runs = runs.assign(over=_overestimate(runs))
        scale = runs.groupby("seed")["value_realized"].transform(lambda g: g.abs().max())
        meaningful = runs[runs["value_realized"].abs() >= VALUE_RATIO_FLOOR * scale]
        largest = meaningful.groupby("seed")["over"].max()
        return {
            "Q (mean)": _num(cell["value_estimate"].mean(), 1),
            "G (mean)": _num(cell["value_realized"].mean(), 1),
            "(Q - G) / abs(G) per seed": ", ".join(f"{v:+.0%}" for v in _overestimate(cell)),
            "largest over the run, per seed": ", ".join(f"{v:+.0%}" for v in largest),
            "seeds x steps": _extent(cell),
        }

    return [
        "## Value estimates",
        "",
        "For DDPG, TD3 and PaperDDPG runs: the critic's mean Q(s, mu(s)) over an evaluation's "
        "steps (Q) beside the mean discounted return that followed those steps (G), at the step "
        "each run is scored at; steps whose return a time limit cuts by more than 5% are left "
        "out. A critic above G overestimates what its policy gets (what TD3's twin critics "
        "counter); the curves show when. The largest overestimate over a run leaves out the "
        f"evaluations whose G is below {VALUE_RATIO_FLOOR:.0%} of the run's largest (near "
        "G = 0 the ratio means nothing).",
        "",
        *_per_task(final, cells),
        *_images(plot_value_curves(evaluations, out / "curves"), out, " value estimates"),
    ]


def aggregate_lines(scores: pd.DataFrame, out_dir: Path, reps: int) -> list[str]:
    matrices, tasks, n_seeds = score_matrices(scores)
    if not tasks or n_seeds == 0:
        return ["## Aggregate metrics", "", "No task has scores for every algorithm yet.", ""]
    table = aggregate_table(matrices, reps=reps)
    names = list(next(iter(table.values())))
    body = [
        [algo, *(f"{v[0]:.3f} [{v[1]:.3f}, {v[2]:.3f}]" for v in (table[algo][n] for n in names))]
        for algo in sorted(table)
    ]
    everything = np.concatenate([m.ravel() for m in matrices.values()])
    taus = np.linspace(min(0.0, float(everything.min())), max(1.0, float(everything.max())), 101)
    profiles = plot_profiles(
        performance_profiles(matrices, taus, reps=reps), taus, out_dir / "profiles.png"
    )
    return [
        "## Aggregate metrics (rliable)",
        "",
        f"Final scores of {n_seeds} seed(s) per task on the {len(tasks)} task(s) every algorithm "
        f"ran ({', '.join(_short(t) for t in tasks)}), with 95% stratified bootstrap intervals "
        f"({reps} resamples; point estimates by `rliable.metrics`). Optimality gap: the mean "
        "shortfall below score 1 (lower is better).",
        "",
        *_table(["algorithm", *names], body),
        "Performance profiles (fraction of runs above each score, 95% bands):",
        "",
        f"![performance profiles]({profiles.name})",
        "",
    ]


def random_source_text(normalize: Normalizer) -> str:
    """Where the random returns of ``normalize`` come from, as a phrase for the report."""
    sources = normalize.random_source or {e: BASELINES_DIR for e in normalize.random}
    stored = sorted(e for e, s in sources.items() if s != BASELINES_DIR)
    measured = sorted(e for e, s in sources.items() if s == BASELINES_DIR)
    parts = {
        "stored with the package, `ddpg_envs.planning.random_scores()`": stored,
        "measured into `baselines/` of the runs folder": measured,
    }
    if not (stored and measured):  # one source: no need to say which envs
        return "".join(text for text, env_ids in parts.items() if env_ids)
    return "; ".join(
        f"{text} for {', '.join(_short(e) for e in env_ids)}" for text, env_ids in parts.items()
    )


def normalization_lines(normalize: Normalizer) -> list[str]:
    planner = sorted(e for e, s in normalize.source.items() if s == PLANNER)
    best = sorted(e for e, s in normalize.source.items() if s == BEST_RUN)
    lines = [
        "## Normalization",
        "",
        "score = (return − random) / (reference − random), as in the paper's Table 1. *random*: "
        "the mean return of uniform random actions over "
        f"{_episodes(normalize.random_episodes)} episodes per task ({random_source_text(normalize)}"
        "; the return of each task is in the final-returns table).",
        "",
    ]
    for name in sorted({normalize.label[e] for e in planner}):
        envs = [e for e in planner if normalize.label[e] == name]
        lines.append(
            f"*reference* = the {name}'s return (`ddpg_envs.planning.reference_scores()`) "
            f"for {', '.join(_short(e) for e in envs)}."
        )
    if best:
        lines.append(
            f"**No planner score yet for {', '.join(_short(e) for e in best)}: there the "
            "reference (score 1) is the best evaluation return any run in this folder reached, "
            "so these scores rank the runs against each other and are not comparable with the "
            "paper's planner-normalized numbers.**"
        )
    return [*lines, ""]


def episodes_lines(episodes: pd.DataFrame, runs: pd.DataFrame, out: Path) -> list[str]:
    """The training-episode section: per run, the episodes logged, the last and best moving
    average and, where the env defines "solved", the episodes until solved."""
    if episodes.empty:
        return []
    finished = {(r.algo, r.env, r.seed): bool(r.finished) for r in runs.itertuples()}
    lines = [
        "## Training episodes",
        "",
        "Runs of a spec with `episode_log: true` log every training episode (exploration noise "
        "included, as the benchmarks that score training episodes measure): its score is the "
        "return averaged over the run's vectorized envs (the 20 arms of the 20-arm Reacher). "
        "*last* and *best average*: the moving average over the last *window* episodes, at "
        "the end and at its best. Raw data: [`episodes.csv`](episodes.csv).",
        "",
    ]
    for env_id in sorted(episodes["env"].unique()):
        rule = episode_scores.SOLVED.get(str(env_id))
        if rule is not None:
            lines += [
                f"**{_short(env_id)}** is solved at the first episode count at which the "
                f"{rule.window}-episode moving average of the scores (each averaged over the "
                f"envs first) reaches {rule.score:g} ({rule.source}). *solved at episode* is "
                f"that count, the end of the first {rule.window}-episode window that averages "
                f"{rule.score:g}; *episodes before the window* is the count the benchmark's "
                f"sources report (solved at episode minus {rule.window}); *wall time to solved* "
                "is the run's training time until then (evaluations and checkpoints included; "
                "the machine and its load are in the run's `run.json` and `attempts.jsonl`).",
                "",
            ]
    body = []
    for (env_id, algo, seed), rows in episodes.groupby(["env", "algo", "seed"]):
        scores = rows.sort_values("episode")["score"].to_numpy(dtype=float)
        summary = episode_scores.summary(scores, str(env_id))
        solved_at, window = summary["solved_at"], summary["window"]
        solved, before, wall = "", "", ""
        if solved_at is not None:
            solved, before = f"**{solved_at}**", str(solved_at - window)
            at = rows[rows["episode"] == solved_at]
            if len(at):
                wall = f"{float(at['wall_time_s'].iloc[0]) / 60:.0f} min"
        elif summary["rule"] is not None:
            still = "" if finished.get((algo, env_id, seed), False) else " (still running)"
            solved = f"not solved within {summary['episodes']} episodes{still}"
        body.append(
            {
                "env": _short(env_id),
                "algorithm": str(algo),
                "seed": str(seed),
                "episodes": str(summary["episodes"]),
                "envs": f"{int(rows['envs'].iloc[-1])}",
                "last score": f"{scores[-1]:.2f}",
                "window": str(window),
                "last average": _num(summary["last_average"], 2),
                "best average": _num(summary["best_average"], 2),
                "solved at episode": solved,
                "episodes before the window": before,
                "wall time to solved": wall,
            }
        )
    lines += _dict_table(body)
    return lines + _images(plot_episodes(episodes, out / "curves"), out, " training episodes")


def write_report(
    runs_dir: str | Path,
    out_dir: str | Path | None = None,
    reps: int = 2000,
    baseline_episodes: int = DEFAULT_BASELINE_EPISODES,
) -> Path:
    """Writes the report of ``runs_dir`` (see the module docstring); returns ``report.md``."""
    runs_dir = Path(runs_dir).resolve()
    out = Path(out_dir) if out_dir is not None else runs_dir / "report"
    (out / "curves").mkdir(parents=True, exist_ok=True)
    evaluations, runs = load_runs(runs_dir)
    if evaluations.empty:
        raise ValueError(f"no evaluations under {runs_dir} (no */*/seed_*/evaluations.csv)")
    env_kwargs = runs_env_kwargs(runs_dir / folder for folder in runs["folder"])
    normalize = normalizer(evaluations, runs_dir / "baselines", baseline_episodes, env_kwargs)
    scores = final_scores(evaluations, normalize)
    evaluations.to_csv(out / "evaluations.csv", index=False)
    scores.to_csv(out / "scores.csv", index=False)
    curves = plot_curves(evaluations, normalize, out / "curves", reps=min(reps, 1000))

    unfinished = runs[~runs["finished"]]
    lines = [
        f"# Benchmark report: {runs_dir.name}",
        "",
        f"Generated {time.strftime('%Y-%m-%d %H:%M')} by `python -m ddpg_sb3.bench report "
        f"{runs_dir.name}` from {len(runs)} run folder(s) ({len(runs) - len(unfinished)} "
        f"finished): {evaluations['algo'].nunique()} algorithm(s) x "
        f"{evaluations['env'].nunique()} task(s). Raw data: [`evaluations.csv`](evaluations.csv)"
        " (one row per evaluation) and [`scores.csv`](scores.csv) (final score per run).",
        "",
    ]
    if len(unfinished):
        lines += [
            f"**{len(unfinished)} run(s) have not reached their budget**; each task's seeds are "
            "scored at the last step all of them reached: "
            + ", ".join(
                f"{r.folder} ({r.last_step:,}/{r.budget:,})" for r in unfinished.itertuples()
            )
            + ".",
            "",
        ]
    lines += normalization_lines(normalize)
    lines += [
        "## Table 1 layout",
        "",
        "Normalized final score (each run at the last step every seed of its algorithm reached "
        "on the task), mean over seeds (av) and best seed (best); *paper* is the "
        "DDPG paper's Table 1 (5 seeds, at most 2.5M steps, planner-normalized). Steps are "
        "agent steps (a pixel step is 3 simulator steps).",
        "",
    ]
    lines += table1_lines(scores) or ["No task of the paper's Table 1 ran.", ""]
    lines += other_tasks_lines(scores)
    lines += returns_lines(scores, normalize)
    lines += stability_lines(evaluations, scores, runs, normalize, out)
    lines += success_lines(evaluations, scores, out, reps=min(reps, 1000))
    lines += value_lines(evaluations, scores, out)
    lines += aggregate_lines(scores, out, reps)
    episodes = load_episodes(runs_dir)
    if not episodes.empty:
        episodes.to_csv(out / "episodes.csv", index=False)
    lines += episodes_lines(episodes, runs, out)
    lines += [
        "## Learning curves",
        "",
        "Mean evaluation return over seeds with a 95% bootstrap band (over seeds), up to the "
        "last step every seed reached.",
        "",
        *_images(curves, out),
    ]
    report = out / "report.md"
    report.write_text("\n".join(lines) + "\n")
    return report
