"""One random-policy baseline per task: the package's table (``ddpg_envs.planning.random_scores()``)
is what ``normalized_score()`` and the benchmark report both normalize by, it is what its
documented command computes, and it agrees with the baselines the committed runs folders
recorded."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.planning import normalized_score, random_policy_returns, random_scores
from ddpg_envs.planning.random_policy import DEFAULT_EPISODES, default_ids, measure
from ddpg_envs.planning.score import markdown_table, reference_scores
from ddpg_sb3.bench import report, scores
from ddpg_sb3.bench.baselines import missing_baselines, random_baselines
from ddpg_sb3.bench.store import BaselineCache
from ddpg_sb3.signatures import builds_registered_env

FIXED_REACHER = "ddpg_envs/FixedReacher-v0"
FIXED_REACHER_PIXELS = "ddpg_envs/FixedReacherPixels-v0"
ARM_REACHER = "ddpg_envs/ArmReacher-v0"
RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results"
TABLE = random_scores()


def test_the_table_has_every_default_id_with_its_provenance():
    assert set(default_ids()) <= set(TABLE), f"missing: {set(default_ids()) - set(TABLE)}"
    for env_id, entry in TABLE.items():
        assert entry["episodes"] == len(entry["returns"]) == DEFAULT_EPISODES, env_id
        assert entry["seed"] == 0, env_id
        assert entry["mean"] == pytest.approx(np.mean(entry["returns"])), env_id
        assert entry["std"] == pytest.approx(np.std(entry["returns"])), env_id
        assert entry["command"].startswith("python -m ddpg_envs.planning random"), env_id
        assert {"mujoco", "numpy", "gymnasium", "ddpg-suite"} <= set(entry["versions"]), env_id


@pytest.mark.parametrize(
    ("env_id", "episodes"),
    [("ddpg_envs/Walker-v0", DEFAULT_EPISODES), (FIXED_REACHER, 3), (FIXED_REACHER_PIXELS, 1)],
)
def test_the_documented_protocol_reproduces_the_stored_returns(env_id, episodes):
    # Walker's random episodes fall within a few dozen steps: all 100 are cheap. Later episodes
    # continue the first one's streams, so the first k of 100 are what k episodes give.
    returns = random_policy_returns(env_id, episodes, seed=TABLE[env_id]["seed"])
    assert returns == pytest.approx(TABLE[env_id]["returns"][:episodes], rel=1e-9, abs=1e-9)


def test_the_command_writes_an_entry_with_the_schema(tmp_path):
    output = tmp_path / "random.json"
    stored = measure(["ddpg_envs/Walker-v0"], episodes=2, seed=0, output=output, log=lambda _: 0)
    entry = random_scores(output)["ddpg_envs/Walker-v0"]
    assert stored["scores"]["ddpg_envs/Walker-v0"] == entry
    assert entry["returns"] == pytest.approx(TABLE["ddpg_envs/Walker-v0"]["returns"][:2])
    with pytest.raises(KeyError, match="not a ddpg_envs id"):
        measure(["Pendulum-v1"], episodes=1, output=output)


@pytest.mark.parametrize("env_id", [FIXED_REACHER, FIXED_REACHER_PIXELS])
def test_normalized_score_and_the_report_normalize_a_return_alike(env_id, tmp_path):
    baselines = tmp_path / "baselines"
    # A folder's own record of a table id (as written before the table existed) is not read.
    BaselineCache(baselines).write(env_id, {"env": env_id, "episodes": 5, "mean": 143.0})
    evaluations = pd.DataFrame({"env": [env_id], "return": [500.0]})
    normalize = scores.normalizer(evaluations, baselines, baseline_episodes=100)
    assert normalize.random[env_id] == TABLE[env_id]["mean"]
    assert normalize.random_episodes[env_id] == DEFAULT_EPISODES
    assert "random_scores()" in report.random_source_text(normalize)
    returns = np.array([-10.0, TABLE[env_id]["mean"], 500.0, 985.0])
    expected = [normalized_score(env_id, r) for r in returns]
    np.testing.assert_allclose(normalize(env_id, returns), expected, rtol=1e-12)
    assert expected[1] == 0.0
    planned = reference_scores()[FIXED_REACHER]["mean"]  # a pixel id takes its task's planner
    assert normalized_score(env_id, planned) == pytest.approx(1.0)


def test_the_harness_measures_only_what_the_table_lacks(tmp_path):
    assert missing_baselines([FIXED_REACHER, "Pendulum-v1"], tmp_path, 100) == ["Pendulum-v1"]
    # env_kwargs that build the registered env use the table; others are measured.
    same, other = {ARM_REACHER: {"goal_radius": 0.2}}, {ARM_REACHER: {"goal_radius": 0.5}}
    assert missing_baselines([ARM_REACHER], tmp_path, 100, same) == []
    assert missing_baselines([ARM_REACHER], tmp_path, 100, other) == [ARM_REACHER]
    records = random_baselines([ARM_REACHER], tmp_path, 2, other)
    assert records[ARM_REACHER]["episodes"] == 2 and "source" not in records[ARM_REACHER]
    assert BaselineCache(tmp_path).read(ARM_REACHER)["env_kwargs"] == {"goal_radius": 0.5}
    assert random_baselines([ARM_REACHER], tmp_path, 2, same)[ARM_REACHER]["episodes"] == 100


def _builds_registered_env(record: dict) -> bool:
    return builds_registered_env(record["env"], record.get("env_kwargs"))


def test_committed_runs_folders_recorded_the_tables_returns():
    """Every baseline a committed runs folder measured on a table id, with the registered env,
    is the table's (same protocol and seed: the first n of its returns)."""
    checked = []
    for path in sorted(RESULTS.glob("*/baselines/*.json")):
        record = json.loads(path.read_text())
        if record["env"] not in TABLE or not _builds_registered_env(record):
            continue
        assert record.get("seed", 0) == TABLE[record["env"]]["seed"], path
        n = min(record["episodes"], DEFAULT_EPISODES)
        stored = TABLE[record["env"]]["returns"][:n]
        assert record["returns"][:n] == pytest.approx(stored, rel=1e-9, abs=1e-9), path
        checked.append(record["env"])
    assert FIXED_REACHER in checked and FIXED_REACHER_PIXELS in checked


def test_the_planner_table_shows_the_stored_random_return():
    scores = reference_scores()
    table = markdown_table({FIXED_REACHER: scores[FIXED_REACHER]})
    assert f"| {TABLE[FIXED_REACHER]['mean']:.1f} |" in table.splitlines()[-1]
    assert "| - |" in markdown_table({FIXED_REACHER: scores[FIXED_REACHER]}, randoms={})
