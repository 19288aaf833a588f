"""Success rates in the harness: counted per evaluation from the episodes' last ``info``,
written to ``evaluations.csv`` (empty for tasks without success), old files without the column
still read and resume, and the report's success section on synthetic run folders."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

from ddpg_sb3.bench import baselines as baselines_module
from ddpg_sb3.bench import execute_run, load_spec, scores
from ddpg_sb3.bench.report import write_report
from ddpg_sb3.bench.run import evaluate, success_rate
from ddpg_sb3.bench.store import CSV_COLUMNS, BaselineCache, RunStore

LENGTH = 3  # steps per episode of the scripted env


class ScriptedOutcomes(gym.Env):
    """Episodes of LENGTH steps; episode k ends with ``is_success`` = ``outcomes[k]`` (no key
    for None), every earlier step reporting the opposite, so that only the last step counts."""

    observation_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, outcomes: list[float | None]) -> None:
        self.outcomes = outcomes
        self.episode = -1
        self.t = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.episode += 1
        self.t = 0
        return np.zeros(1, np.float32), {}

    def step(self, action):
        self.t += 1
        done = self.t == LENGTH
        outcome = self.outcomes[self.episode % len(self.outcomes)]
        info: dict[str, Any] = {}
        if outcome is not None:
            info["is_success"] = outcome if done else 1.0 - outcome
        return np.zeros(1, np.float32), 1.0, done, False, info


class ZeroPolicy:
    """What ``evaluate`` asks of a model: no training env, and actions."""

    def get_env(self) -> None:
        return None

    def predict(self, observation, state=None, episode_start=None, deterministic=False):
        return np.zeros((len(observation), 1), np.float32), None


@pytest.mark.parametrize("monitor", [True, False])
def test_each_episode_counts_its_last_steps_success(monitor: bool) -> None:
    outcomes = [1.0, 0.0, 1.0, None, 0.0]
    wrap = Monitor if monitor else (lambda env: env)
    vec = DummyVecEnv([lambda: wrap(ScriptedOutcomes(outcomes))])
    returns, lengths, successes, _ = evaluate(ZeroPolicy(), vec, episodes=5, seed=0)  # type: ignore[arg-type]
    assert returns == [float(LENGTH)] * 5 and lengths == [LENGTH] * 5
    assert successes == outcomes
    # The episode without is_success (say, ended by a physics error) counts as a failure.
    assert success_rate(successes) == pytest.approx(2 / 5)


def test_a_task_without_success_has_no_rate() -> None:
    vec = DummyVecEnv([lambda: Monitor(ScriptedOutcomes([None]))])
    _, _, successes, _ = evaluate(ZeroPolicy(), vec, episodes=3, seed=0)  # type: ignore[arg-type]
    assert successes == [None, None, None]
    assert math.isnan(success_rate(successes))
    assert success_rate([1.0, 1.0]) == 1.0 and success_rate([0.0]) == 0.0


def test_a_run_on_a_task_with_success_writes_its_rate(
    pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    spec = pendulum_spec(envs=["ddpg_envs/CartpoleBalance-v0"], budget=100)
    (run,) = load_spec(spec).runs
    run = dataclasses.replace(run, eval_episodes=2)
    execute_run(run, str(tmp_path / "run"))
    store = RunStore(tmp_path / "run")
    rows = store.evaluations()
    assert [r["step"] for r in rows] == [0, 100]
    assert all(r["success_rate"] in (0.0, 0.5, 1.0) for r in rows)  # 2 episodes each
    header = store.csv.read_text().splitlines()[0]
    assert header.split(",") == list(CSV_COLUMNS) and "success_rate" in CSV_COLUMNS


OLD_COLUMNS = CSV_COLUMNS[: CSV_COLUMNS.index("success_rate")]  # before success was recorded


def old_run(folder: Path, steps: tuple[int, ...] = (0, 100, 200)) -> RunStore:
    store = RunStore(folder)
    config = {"name": "td3", "env_id": "ddpg_envs/GripperGoal-v0", "seed": 0, "budget": 200}
    store.write_config(config, "old")
    lines = [",".join(OLD_COLUMNS)]
    lines += [f"td3,ddpg_envs/GripperGoal-v0,0,{s},{s / 10},1.0,5,1000.0,{s / 100}" for s in steps]
    store.csv.write_text("\n".join(lines) + "\n")
    return store


def test_old_evaluation_files_load_with_nan_and_upgrade_when_a_run_resumes(
    tmp_path: Path,
) -> None:
    store = old_run(tmp_path / "runs" / "td3" / "ddpg_envs-GripperGoal-v0" / "seed_0")
    rows = store.evaluations()
    assert [r["return"] for r in rows] == [0.0, 10.0, 20.0]
    assert all(math.isnan(r["success_rate"]) for r in rows)
    evaluations, _ = scores.load_runs(tmp_path / "runs")
    assert list(evaluations.columns) == list(CSV_COLUMNS)
    assert evaluations["success_rate"].isna().all() and len(evaluations) == 3

    # A resume from step 100 drops the row after it and appends under the new header.
    dropped = store.keep_evaluations_until(100)
    assert [r["step"] for r in dropped] == [200]
    store.append_evaluation({**rows[2], "success_rate": 0.25})
    text = store.csv.read_text().splitlines()
    assert text[0].split(",") == list(CSV_COLUMNS)
    assert text[1].endswith(",0.0,,,") and text[-1].endswith(",0.25,,")  # old rows: empty cells
    rows = store.evaluations()
    assert [r["step"] for r in rows] == [0, 100, 200]
    assert math.isnan(rows[0]["success_rate"]) and rows[2]["success_rate"] == 0.25


def test_an_old_file_gets_the_new_header_before_a_row_is_appended(tmp_path: Path) -> None:
    store = old_run(tmp_path / "run", steps=(0,))
    first = store.evaluations()[0]
    store.append_evaluation({**first, "step": 100, "success_rate": float("nan")})
    lines = store.csv.read_text().splitlines()
    assert lines[0].split(",") == list(CSV_COLUMNS)
    assert all(line.endswith(",") for line in lines[1:])  # no success: empty cells
    assert [r["step"] for r in store.evaluations()] == [0, 100]
    # A file with a column this version does not know is refused, not silently rewritten.
    store.csv.write_text(",".join((*CSV_COLUMNS, "future")) + "\n")
    with pytest.raises(ValueError, match="future"):
        store.append_evaluation({**first, "step": 200})


def test_the_committed_results_load_without_success_data() -> None:
    folder = Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "paper"
    if not folder.is_dir():
        pytest.skip("no committed results in this checkout")
    evaluations, _ = scores.load_runs(folder)
    assert len(evaluations) and evaluations["success_rate"].isna().all()


# The report -----------------------------------------------------------------------------

GOAL, CHEETAH = "ddpg_envs/GripperGoal-v0", "ddpg_envs/Cheetah-v0"
STEPS = (0, 500, 1000)
# (algo, env, seed) -> success rate per step (None: a run from before the column).
SUCCESS: dict[tuple[str, str, int], tuple[float, ...] | None] = {
    ("ddpg_paper", GOAL, 0): (0.0, 0.4, 0.8),
    ("ddpg_paper", GOAL, 1): (0.0, 0.6, 1.0),
    ("td3", GOAL, 0): (0.0, 0.2, 0.2),
    ("td3", GOAL, 1): (0.0, 0.0, 0.4),
    ("td3", GOAL, 2): None,
    ("td3", CHEETAH, 0): (math.nan,) * 3,
}


def write_success_runs(runs_dir: Path) -> None:
    for (algo, env_id, seed), rates in SUCCESS.items():
        store = RunStore(runs_dir / algo / env_id.replace("/", "-") / f"seed_{seed}")
        store.write_config(
            {"name": algo, "env_id": env_id, "seed": seed, "budget": STEPS[-1]}, "synthetic"
        )
        for index, step in enumerate(STEPS):
            row = {
                "algo": algo,
                "env": env_id,
                "seed": seed,
                "step": step,
                "return": float(step + seed),
                "return_std": 1.0,
                "episodes": 5,
                "episode_length": 1000.0,
                "wall_time_s": step / 100,
            }
            if rates is not None:
                row["success_rate"] = rates[index]
            store.append_evaluation(row)
        store.mark_done({"steps": STEPS[-1]})
    for env_id in (GOAL, CHEETAH):
        BaselineCache(runs_dir / "baselines").write(
            env_id, {"env": env_id, "episodes": 50, "mean": -100.0, "std": 1.0}
        )


def test_report_success_section(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(scores, "planner_returns", lambda env_ids: {})
    # Only the folder's baselines (the package's stored ones, where it has them, would win).
    monkeypatch.setattr(baselines_module, "random_scores", lambda: {}, raising=False)
    runs_dir = tmp_path / "runs"
    write_success_runs(runs_dir)
    report = write_report(runs_dir, reps=200)
    text = report.read_text()
    section = text[text.index("## Success rate") :]
    section = section[: section.index("\n## ", 1)]

    def row(env: str, algo: str) -> list[str]:
        for line in section.splitlines():
            if line.startswith(f"| {env} | {algo} |"):
                return [c.strip() for c in line.strip("|").split("|")]
        raise AssertionError(f"no row {env} {algo}")

    # env, algorithm, mean over seeds, per seed (seed order), seeds x steps, episodes
    assert row("GripperGoal-v0", "ddpg_paper")[2:] == ["0.90", "0.80, 1.00", "2 x 1,000", "5"]
    # The run from before the column has no rate and is left out of the mean.
    assert row("GripperGoal-v0", "td3")[2:] == ["0.30", "0.20, 0.40, –", "3 x 1,000", "5"]
    assert "| Cheetah-v0 |" not in section and "No success data for Cheetah-v0" in section
    curve = report.parent / "curves" / "success-ddpg_envs-GripperGoal-v0.png"
    assert curve.is_file() and "](curves/success-ddpg_envs-GripperGoal-v0.png)" in section
    assert not (report.parent / "curves" / "success-ddpg_envs-Cheetah-v0.png").exists()
    assert (report.parent / "curves" / "ddpg_envs-GripperGoal-v0.png").is_file()  # the return
