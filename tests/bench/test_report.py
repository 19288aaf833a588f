"""The report on synthetic run folders (known numbers in, known numbers out), and the
aggregate estimators."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from rliable import metrics

from ddpg_sb3.bench import baselines as baselines_module
from ddpg_sb3.bench import report as report_module
from ddpg_sb3.bench import scores
from ddpg_sb3.bench.aggregate import (
    aggregate_table,
    interval_estimate,
    mean_band,
    score_distribution,
    stratified_resamples,
)
from ddpg_sb3.bench.report import write_report
from ddpg_sb3.bench.store import BaselineCache, RunStore

SWINGUP = "ddpg_envs/CartpoleSwingup-v0"
SWINGUP_PIXELS = "ddpg_envs/CartpoleSwingupPixels-v0"
JENGA = "ddpg_envs/Jenga-v0"
# Final returns per (algo, env): seeds 0 and 1. Random policy: 100 on every task.
FINAL = {
    ("ddpg_paper", SWINGUP): (600.0, 1100.0),
    ("td3", SWINGUP): (350.0, 850.0),
    ("ddpg_paper", SWINGUP_PIXELS): (200.0, 300.0),
    ("ddpg_paper", JENGA): (-900.0, -500.0),
    ("td3", JENGA): (-700.0, -300.0),
}
RANDOM = {SWINGUP: 100.0, SWINGUP_PIXELS: 100.0, JENGA: -1100.0}
STEPS = (0, 500, 1000)


@pytest.fixture(autouse=True)
def folder_baselines_only(monkeypatch: pytest.MonkeyPatch) -> None:
    """These synthetic folders bring their own random baselines (RANDOM), which the package's
    stored ones (``ddpg_envs.planning.random_scores()``) would otherwise replace."""
    monkeypatch.setattr(baselines_module, "random_scores", lambda: {})


def write_runs(runs_dir: Path, unfinished: tuple[str, str, int] | None = None) -> None:
    """Run folders as the harness writes them, with linear curves to the FINAL returns."""
    for (algo, env_id), finals in FINAL.items():
        for seed, final in enumerate(finals):
            folder = runs_dir / algo / env_id.replace("/", "-") / f"seed_{seed}"
            store = RunStore(folder)
            config = {"name": algo, "env_id": env_id, "seed": seed, "budget": STEPS[-1]}
            store.write_config(config, "synthetic")
            last = STEPS[-1]
            if unfinished == (algo, env_id, seed):
                last = STEPS[1]
            for step in STEPS:
                if step > last:
                    break
                value = RANDOM[env_id] + (final - RANDOM[env_id]) * step / STEPS[-1]
                store.append_evaluation(
                    {
                        "algo": algo,
                        "env": env_id,
                        "seed": seed,
                        "step": step,
                        "return": value,
                        "return_std": 1.0,
                        "episodes": 5,
                        "episode_length": 1000.0,
                        "wall_time_s": step / 100,
                    }
                )
            if last == STEPS[-1]:
                store.mark_done({"steps": last})
    for env_id, value in RANDOM.items():
        BaselineCache(runs_dir / "baselines").write(
            env_id, {"env": env_id, "episodes": 50, "mean": value, "std": 1.0}
        )


def table_row(text: str, first_cell: str, after: str) -> list[str]:
    """The cells of the Markdown table row starting with ``first_cell`` after ``after``."""
    section = text[text.index(after) :]
    for line in section.splitlines():
        if line.startswith(f"| {first_cell} |"):
            return [c.strip() for c in line.strip("|").split("|")]
    raise AssertionError(f"no row {first_cell!r} after {after!r}")


def test_report_of_synthetic_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(scores, "planner_returns", lambda env_ids: {})
    runs_dir = tmp_path / "runs"
    write_runs(runs_dir)
    path = write_report(runs_dir, reps=200)
    out = path.parent
    text = path.read_text()

    # Normalized by random = 0 and the best return of any run (1100 on the swing-up).
    assert "No planner score yet" in text and "best evaluation return any run" in text
    row = table_row(text, "cartpole", "### ddpg_paper")
    # task, low-dim av, paper, best, paper, pixels av, paper, best, paper, extent
    assert row[1:5] == ["0.750", "0.844", "1.000", "1.115"]
    assert row[5:9] == ["0.750", "0.482", "1.000", "1.138"]  # pixels: 300 is its best run
    assert "low-dim: 2 x 1,000" in row[9]
    assert table_row(text, "cartpole", "### td3")[1:4] == ["0.500", "0.844", "0.750"]
    # Jenga is not in Table 1: av and best of (R + 1100) / 800.
    assert table_row(text, "Jenga-v0", "## Other tasks")[1:4] == ["ddpg_paper", "0.500", "0.750"]

    # Stability: the linear curves never fall, so no run drops; the last 20% of its 3
    # evaluations is the final one. ddpg_paper has 6 runs (3 tasks x 2 seeds).
    row = table_row(text, "ddpg_paper", "## Stability")
    assert row[1] == "6" and row[4:7] == ["0.000", "0.000", "0%"]
    assert row[2] == row[3]  # final mean == last-20% mean
    assert (out / "stability.csv").is_file()

    # rliable: on the tasks both algorithms ran (swing-up and Jenga), 2 seeds each.
    row = table_row(text, "ddpg_paper", "## Aggregate metrics")
    ddpg_scores = np.array([[0.5, 0.25], [1.0, 0.75]])  # (seeds, tasks): swing-up, Jenga
    mean = float(row[2].split()[0])
    assert mean == pytest.approx(metrics.aggregate_mean(ddpg_scores), abs=1e-3)
    low, high = (float(x) for x in row[2].split("[")[1].rstrip("]").split(","))
    assert low <= mean <= high and low < high

    # Files: curves per task, profiles, raw data with every evaluation.
    assert sorted(p.name for p in (out / "curves").iterdir()) == sorted(
        f"{e.replace('/', '-')}.png" for e in RANDOM
    )
    assert (out / "profiles.png").stat().st_size > 0
    with open(out / "evaluations.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * len(FINAL) * len(STEPS)
    assert {"algo", "env", "seed", "step", "return"} <= set(rows[0])
    with open(out / "scores.csv") as f:
        assert len(list(csv.DictReader(f))) == 2 * len(FINAL)
    for env_id in RANDOM:
        assert f"curves/{env_id.replace('/', '-')}.png" in text


def test_planner_scores_replace_the_best_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(scores, "planner_returns", lambda env_ids: {SWINGUP: 850.0})
    monkeypatch.setattr(scores, "planner_names", lambda env_ids: {SWINGUP: "iLQG planner"})
    runs_dir = tmp_path / "runs"
    write_runs(runs_dir, unfinished=("td3", SWINGUP, 1))
    text = write_report(runs_dir, reps=100).read_text()
    assert "iLQG planner's return" in text and "for CartpoleSwingup-v0" in text
    assert "| 850.0 (iLQG planner) |" in text
    # (600 - 100) / 750 and (1100 - 100) / 750.
    assert table_row(text, "cartpole", "### ddpg_paper")[1:4] == ["1.000", "0.844", "1.333"]
    assert "1 run(s) have not reached their budget" in text
    assert "td3/ddpg_envs-CartpoleSwingup-v0/seed_1 (500/1,000)" in text


def test_seeds_are_scored_at_the_last_step_they_all_reached() -> None:
    # Seed 0 extended to 2000 (a sweep raising the budget), seed 1 still at 1000.
    rows = [
        ("td3", SWINGUP, 0, 1000, 500.0),
        ("td3", SWINGUP, 0, 2000, 900.0),
        ("td3", SWINGUP, 1, 500, 300.0),
        ("td3", SWINGUP, 1, 1000, 700.0),
        ("sac", SWINGUP, 0, 2000, 800.0),
        ("sac", SWINGUP, 1, 2000, 600.0),
    ]
    evaluations = pd.DataFrame(rows, columns=["algo", "env", "seed", "step", "return"])
    final = scores.final_scores(evaluations, lambda env_id, value: value / 1000)
    got = {(r.algo, r.seed): (r.step, r.score) for r in final.itertuples()}
    assert got == {
        ("td3", 0): (1000, 0.5),  # not its 2000-step evaluation
        ("td3", 1): (1000, 0.7),
        ("sac", 0): (2000, 0.8),  # another algorithm's cell keeps its own step
        ("sac", 1): (2000, 0.6),
    }


def test_missing_baselines_are_measured_and_cached(tmp_path: Path) -> None:
    from ddpg_sb3.bench.baselines import random_baselines

    records = random_baselines(["Pendulum-v1"], tmp_path, episodes=3)
    assert records["Pendulum-v1"]["episodes"] == 3
    assert len(records["Pendulum-v1"]["returns"]) == 3
    assert -2000 < records["Pendulum-v1"]["mean"] < 0  # Pendulum's random returns
    before = BaselineCache(tmp_path).path("Pendulum-v1").stat().st_mtime_ns
    random_baselines(["Pendulum-v1"], tmp_path, episodes=3)  # cached: not measured again
    assert BaselineCache(tmp_path).path("Pendulum-v1").stat().st_mtime_ns == before


def test_an_empty_folder_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no evaluations"):
        write_report(tmp_path)


def test_stratified_bootstrap_resamples_runs_within_each_task() -> None:
    scores = np.array([[0.0, 10.0], [1.0, 11.0], [2.0, 12.0]])
    samples = stratified_resamples(scores, reps=500, rng=np.random.default_rng(0))
    assert samples.shape == (500, 3, 2)
    assert set(np.unique(samples[:, :, 0])) == {0.0, 1.0, 2.0}  # task 0 keeps its own runs
    assert set(np.unique(samples[:, :, 1])) == {10.0, 11.0, 12.0}


def test_intervals_contain_the_estimate_and_vanish_without_spread() -> None:
    rng = np.random.default_rng(1)
    scores = rng.normal(0.5, 0.2, size=(10, 6))
    table = aggregate_table({"a": scores, "same": np.full((4, 3), 0.7)}, reps=300)
    for name, function in (
        ("IQM", metrics.aggregate_iqm),
        ("mean", metrics.aggregate_mean),
        ("optimality gap", metrics.aggregate_optimality_gap),
    ):
        point, low, high = table["a"][name]
        assert point == pytest.approx(function(scores))
        assert low < point < high
        assert table["same"][name][1] == pytest.approx(table["same"][name][2])
    assert table["same"]["optimality gap"][0] == pytest.approx(0.3)


def test_performance_profile_counts_runs_above_each_threshold() -> None:
    scores = np.array([[0.1, 0.9], [0.5, 1.2]])
    taus = np.array([0.0, 0.5, 1.0])
    assert score_distribution(scores, taus).tolist() == [1.0, 0.5, 0.25]
    profile, low, high = interval_estimate(scores, lambda s: score_distribution(s, taus), 200)
    assert np.all(low <= profile) and np.all(profile <= high)


def test_mean_band_over_seeds_skips_missing_values() -> None:
    values = np.array([[0.0, 1.0, 2.0], [2.0, 3.0, np.nan]])
    mean, low, high = mean_band(values, reps=200)
    assert mean.tolist() == [1.0, 2.0, 2.0]
    assert low[0] == pytest.approx(0.0) and high[0] == pytest.approx(2.0)
    assert np.isnan(low[2]) and np.isnan(high[2])  # one seed: no band


def test_paper_table_matches_the_registry_tasks() -> None:
    from ddpg_envs import registry

    tasks = {e.paper_task for e in registry.ENV_TABLE if e.paper_task}
    assert tasks == set(report_module.PAPER_TABLE_1)


def test_planner_scores_are_read_from_ddpg_envs_planning(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys
    import types

    from ddpg_sb3.bench.baselines import planner_returns

    fake = types.ModuleType("ddpg_envs.planning")
    fake.reference_scores = lambda: {SWINGUP: {"mean": 850.0, "std": 10.0}, JENGA: -40.0}  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "ddpg_envs.planning", fake)
    found = planner_returns([SWINGUP, SWINGUP_PIXELS, JENGA, "ddpg_envs/Walker-v0"])
    # A pixel id takes its task's score; an id the planner has not scored has none.
    assert found == {SWINGUP: 850.0, SWINGUP_PIXELS: 850.0, JENGA: -40.0}


def test_each_planner_score_is_labelled_with_its_planner(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import sys
    import types

    from ddpg_sb3.bench.baselines import planner_names

    fake = types.ModuleType("ddpg_envs.planning")
    fake.reference_scores = lambda: {  # type: ignore[attr-defined]
        SWINGUP: {"mean": 850.0, "planner": "ilqg"},
        JENGA: {"mean": -40.0, "planner": "sampling"},
        "ddpg_envs/Walker-v0": 400.0,  # a bare number does not say which planner
    }
    monkeypatch.setitem(sys.modules, "ddpg_envs.planning", fake)
    names = planner_names([SWINGUP, SWINGUP_PIXELS, JENGA, "ddpg_envs/Walker-v0"])
    assert names == {
        SWINGUP: "iLQG planner",
        SWINGUP_PIXELS: "iLQG planner",
        JENGA: "sampling planner",
        "ddpg_envs/Walker-v0": "planner",
    }
    runs_dir = tmp_path / "runs"
    write_runs(runs_dir)
    text = write_report(runs_dir, reps=100).read_text()
    assert "| -40.0 (sampling planner) |" in text and "| 850.0 (iLQG planner) |" in text
    assert "the sampling planner's return (`ddpg_envs.planning.reference_scores()`) for " in text
