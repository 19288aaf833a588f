"""Training-episode logs (spec key ``episode_log``) and the "solved" mark of the 20-arm
Reacher: rows averaged over the envs as they finish, kept consistent across a kill and
resume, and the report's episodes until solved."""

from __future__ import annotations

import csv
import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from bench_helpers import start_and_kill

from ddpg_envs.mujoco import arm_reacher
from ddpg_sb3.bench import execute_run, load_spec
from ddpg_sb3.bench import scores as scores_module
from ddpg_sb3.bench.episodes import EPISODE_COLUMNS, SOLVED, EpisodeLog, summary
from ddpg_sb3.bench.report import write_report
from ddpg_sb3.bench.store import BaselineCache, RunStore

ARM_REACHER = "ddpg_envs/ArmReacher-v0"
REPO = Path(__file__).resolve().parents[2]


def test_rows_average_each_envs_kth_episode_once_all_envs_finished_it() -> None:
    log = EpisodeLog(3)
    assert log.add(0, 1.0, 10) == [] and log.add(0, 4.0, 10) == []  # env 0 is ahead
    assert log.add(1, 2.0, 10) == []
    (row,) = log.add(2, 6.0, 20)  # episode 1 of every env: 1, 2, 6
    assert row["episode"] == 1 and row["score"] == pytest.approx(3.0)
    assert (row["score_min"], row["score_max"], row["envs"]) == (1.0, 6.0, 3)
    assert row["length"] == pytest.approx(40 / 3)
    assert log.episodes == 1 and log.counts == [2, 1, 1]

    # The state of a checkpoint continues the numbering and the half-finished episode 2.
    resumed = EpisodeLog(3, log.state())
    for other in (log, resumed):
        assert other.add(1, 5.0, 10) == []
        (row,) = other.add(2, 0.0, 10)
        assert row["episode"] == 2 and row["score"] == pytest.approx(3.0)  # 4, 5, 0
    with pytest.raises(RuntimeError, match="3 envs, the run 2"):
        EpisodeLog(2, log.state())

    # From the Monitor wrapper's infos of one vectorized step.
    log = EpisodeLog(2)
    infos = [{"episode": {"r": 1.5, "l": 1000, "t": 0.1}}, {"episode": {"r": 2.5, "l": 1000}}]
    (row,) = log.add_infos(infos)
    assert row["score"] == 2.0 and log.add_infos([{}, {}]) == []


def test_solved_rule_is_arm_reachers_own() -> None:
    rule = SOLVED[ARM_REACHER]
    assert (rule.score, rule.window) == (arm_reacher.SOLVED_SCORE, arm_reacher.SOLVED_WINDOW)
    assert rule.episodes_to_solve is arm_reacher.episodes_to_solve
    # A ramp of 0.5 per episode: the mean of episodes k-99..k is 0.5 (k - 49.5) >= 30 from k=110.
    ramp = 0.5 * np.arange(1, 201)
    assert rule.solved_at(ramp) == 110 == arm_reacher.episodes_to_solve(ramp)
    info = summary(list(ramp), ARM_REACHER)
    assert info["solved_at"] == 110 and info["episodes"] == 200 and info["window"] == 100
    assert info["last_average"] == pytest.approx(np.mean(ramp[-100:]))
    short = summary(list(np.full(99, 50.0)), ARM_REACHER)  # fewer episodes than the window
    assert short["solved_at"] is None and np.isnan(short["last_average"])
    assert summary([1.0] * 120, "Pendulum-v1")["rule"] is None


def _monitor_returns(folder: Path) -> list[list[float]]:
    """Each training env's episode returns, from the Monitor files rl_zoo3 wrote."""
    files = sorted((folder / "zoo").rglob("*.monitor.csv"), key=lambda p: int(p.name.split(".")[0]))
    returns = []
    for path in files:
        lines = path.read_text().splitlines()[1:]  # a JSON comment line, then the CSV
        returns.append([float(row["r"]) for row in csv.DictReader(lines)])
    return returns


def test_a_two_arm_reacher_run_logs_each_episode_averaged_over_the_arms(
    write_yaml: Callable[[str, Any], Path], tmp_path: Path
) -> None:
    """The config of the real run (critic clipping, 10 updates every 20 steps), 2 arms instead
    of 20 and fewer updates: 2 episodes of 1000 steps."""
    spec = load_spec(
        write_yaml(
            "arm.yml",
            {
                "algorithms": {
                    "ddpg_armreacher": {
                        "algo": "ddpg_paper",
                        "config": str(REPO / "zoo_configs" / "ddpg_armreacher.yml"),
                        "overrides": {"n_envs": 2, "gradient_steps": 1, "buffer_size": 4000},
                    }
                },
                "envs": [ARM_REACHER],
                "budget": 4000,
                "eval": {"every": 4000, "episodes": 1},
                "baselines": {"episodes": 1},
                "episode_log": True,
            },
        ),
        runs_dir=tmp_path / "runs",
    )
    (run,) = spec.runs
    assert run.episode_log and run.hyperparams["critic_max_grad_norm"] == 1.0
    folder = spec.runs_dir / run.key
    execute_run(run, str(folder))
    rows = RunStore(folder).episodes()
    arms = _monitor_returns(folder)
    assert len(arms) == 2 and [len(a) for a in arms] == [2, 2]
    assert [r["episode"] for r in rows] == [1, 2]
    assert [r["step"] for r in rows] == [2000, 4000]  # 1000 steps of 2 arms each
    assert [r["envs"] for r in rows] == [2, 2] and [r["length"] for r in rows] == [1000.0] * 2
    for k, row in enumerate(rows):
        assert row["score"] == pytest.approx((arms[0][k] + arms[1][k]) / 2, abs=1e-6)
    assert set(RunStore(folder).episodes()[0]) == set(EPISODE_COLUMNS)


def test_a_killed_run_resumes_to_the_same_episode_log(
    pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    """TD3 on 2 Pendulum envs (200-step episodes, 400 steps each): killed at its first
    checkpoint, with a row after it and a row cut mid-write, then resumed."""
    config = tmp_path / "td3.yml"
    spec = load_spec(
        pendulum_spec(
            algorithms={"td3": {"config": str(config), "overrides": {"n_envs": 2}}},
            episode_log=True,
        )
    )
    run = dataclasses.replace(spec.runs[0], budget=1200)
    uninterrupted, killed = tmp_path / "uninterrupted", tmp_path / "killed"
    execute_run(run, str(uninterrupted))
    expected = RunStore(uninterrupted).episodes()
    assert [r["episode"] for r in expected] == [1, 2, 3]
    assert [r["step"] for r in expected] == [400, 800, 1200]

    start_and_kill(run, killed)
    store = RunStore(killed)
    step = store.latest_checkpoint().step  # type: ignore[union-attr]
    assert 0 < step < run.budget
    with open(store.episodes_csv, "a") as f:
        f.write(f"9,{step + 400},-1.0,0.0,-1.0,-1.0,2,200.0,1.0\n9,{step}")  # after it; cut
    execute_run(run, str(killed))
    rows = store.episodes()
    strip = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]
    assert strip == [{k: v for k, v in r.items() if k != "wall_time_s"} for r in expected]
    assert "training episode(s) after the last checkpoint" in store.log_txt.read_text()


def _write_arm_runs(runs_dir: Path) -> None:
    """Two seeds with known episode histories: seed 0 ramps to solve at episode 110, seed 1
    stays at 10 (and is still running)."""
    histories = {0: 0.5 * np.arange(1, 151), 1: np.full(120, 10.0)}
    for seed, scores in histories.items():
        store = RunStore(runs_dir / "ddpg_armreacher" / "ddpg_envs-ArmReacher-v0" / f"seed_{seed}")
        store.write_config(
            {"name": "ddpg_armreacher", "env_id": ARM_REACHER, "seed": seed, "budget": 3_000_000},
            "synthetic",
        )
        for step in (0, len(scores) * 20_000):
            store.append_evaluation(
                {
                    "algo": "ddpg_armreacher",
                    "env": ARM_REACHER,
                    "seed": seed,
                    "step": step,
                    "return": 1.0 + step / 1e5,
                    "return_std": 0.0,
                    "episodes": 5,
                    "episode_length": 1000.0,
                    "wall_time_s": 1.0,
                }
            )
        for episode, score in enumerate(scores, start=1):
            store.append_episode(
                {
                    "episode": episode,
                    "step": episode * 20_000,
                    "score": score,
                    "score_std": 1.0,
                    "score_min": score - 1,
                    "score_max": score + 1,
                    "envs": 20,
                    "length": 1000.0,
                    "wall_time_s": episode * 4.0,
                }
            )
        if seed == 0:
            store.mark_done({"steps": 3_000_000})
    BaselineCache(runs_dir / "baselines").write(
        ARM_REACHER, {"env": ARM_REACHER, "episodes": 20, "mean": 0.0, "std": 0.0}
    )


def test_report_marks_the_episodes_until_solved(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(scores_module, "planner_returns", lambda env_ids: {})
    runs_dir = tmp_path / "runs"
    _write_arm_runs(runs_dir)
    path = write_report(runs_dir, reps=50)
    text = path.read_text()
    section = text[text.index("## Training episodes") :]
    assert "100-episode moving average of the scores" in section and "reaches 30 (" in section
    rows = {
        line.split("|")[3].strip(): [c.strip() for c in line.strip("|").split("|")]
        for line in section.splitlines()
        if line.startswith("| ArmReacher-v0 |")
    }
    # env, algorithm, seed, episodes, envs, last score, window, last avg, best avg, solved at,
    # episodes before the window (the sources' count), wall time until solved (4 s an episode)
    assert rows["0"][3:] == [
        "150", "20", "75.00", "100", "50.25", "50.25", "**110**", "10", "7 min"
    ]  # fmt: skip
    assert rows["1"][3:7] == ["120", "20", "10.00", "100"]
    assert rows["1"][9:] == ["not solved within 120 episodes (still running)", "", ""]
    out = path.parent
    assert (out / "curves" / "episodes-ddpg_envs-ArmReacher-v0.png").stat().st_size > 0
    with open(out / "episodes.csv") as f:
        logged = list(csv.DictReader(f))
    assert len(logged) == 270 and {"algo", "env", "seed", "episode", "score"} <= set(logged[0])
