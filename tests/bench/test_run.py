"""One run without Ray: evaluations, checkpoints, kill and resume, skipping finished runs."""

from __future__ import annotations

import dataclasses
import math
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from bench_helpers import start_and_kill

from ddpg_sb3.bench import RunConfig, SpecError, execute_run, load_spec, plan
from ddpg_sb3.bench.store import CSV_COLUMNS, RunStore


def only_run(spec_path: Path, **changes: object) -> RunConfig:
    (run,) = load_spec(spec_path).runs
    return dataclasses.replace(run, **changes)


@pytest.mark.parametrize("algo", ["td3", "ddpg_paper"])
def test_a_killed_run_resumes_to_the_same_evaluations(
    algo: str, pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    run = only_run(pendulum_spec((algo,)), budget=600)
    uninterrupted, killed = tmp_path / "uninterrupted", tmp_path / "killed"
    execute_run(run, str(uninterrupted))
    start_and_kill(run, killed)
    store = RunStore(killed)
    checkpoint = store.latest_checkpoint()
    assert checkpoint is not None and 0 < checkpoint.step < run.budget
    assert store.done() is None

    info = execute_run(run, str(killed))
    assert info["resumed_from"] == checkpoint.step and info["steps"] == run.budget
    expected = RunStore(uninterrupted).evaluations()
    rows = store.evaluations()
    steps = [r["step"] for r in rows]
    assert steps == list(range(0, run.budget + 1, run.eval_every))  # none twice, none missing
    # Same transitions, minibatches and evaluation starts: the same numbers, not only close.
    assert [r["return"] for r in rows] == [r["return"] for r in expected]
    assert [a["from_step"] for a in store.attempt_lines()] == [0, checkpoint.step]
    assert (killed / "zoo").is_dir() and store.error() is None


def test_finished_runs_are_skipped_and_a_larger_budget_extends_them(
    pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    run = only_run(pendulum_spec(), budget=200)
    folder = tmp_path / "run"
    execute_run(run, str(folder))
    store = RunStore(folder)
    assert [r["step"] for r in store.evaluations()] == [0, 100, 200]
    assert set(store.evaluations()[0]) == set(CSV_COLUMNS)
    # Pendulum reports no success: the column is there, empty, and reads as NaN.
    assert all(math.isnan(r["success_rate"]) for r in store.evaluations())
    recorded = store.config()
    assert recorded["config"]["seed"] == run.seed and recorded["git"]["commit"]
    assert recorded["versions"]["stable_baselines3"] and recorded["command"]
    # the machine too: another CPU gives other numbers from the same commit and seed
    machine = recorded["machine"]
    assert machine["cpus"] >= 1 and machine["platform"] and machine["torch_cpu_capability"]
    assert store.attempt_lines()[0]["machine"] == machine
    before = folder.joinpath("evaluations.csv").stat().st_mtime_ns

    assert execute_run(run, str(folder))["steps"] == 200  # finished: nothing is redone
    assert folder.joinpath("evaluations.csv").stat().st_mtime_ns == before
    assert len(store.attempt_lines()) == 1

    info = execute_run(dataclasses.replace(run, budget=300), str(folder))
    assert info["resumed_from"] == 200 and info["steps"] == 300
    assert [r["step"] for r in store.evaluations()] == [0, 100, 200, 300]
    assert store.latest_checkpoint().step == 300  # type: ignore[union-attr]

    # Committed results come without checkpoints: extending them must not restart silently.
    shutil.rmtree(store.checkpoints)
    with pytest.raises(RuntimeError, match="has no checkpoint"):
        execute_run(dataclasses.replace(run, budget=400), str(folder))
    assert [r["step"] for r in store.evaluations()] == [0, 100, 200, 300]


def test_a_cut_row_and_rows_after_the_checkpoint_are_redone_once(
    pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    """What a kill can leave: rows evaluated after the last checkpoint, a row cut mid-write
    and a half-written checkpoint folder. None of them survives as a duplicate."""
    run = only_run(pendulum_spec(), budget=400)
    folder = tmp_path / "run"
    execute_run(run, str(folder))
    reference = RunStore(folder).evaluations()

    broken = tmp_path / "broken"
    start_and_kill(run, broken)
    store = RunStore(broken)
    step = store.latest_checkpoint().step  # type: ignore[union-attr]
    extra = f"td3,Pendulum-v1,0,{step + 100},-1.0,0.0,2,200.0,1.0\n"
    with open(store.csv, "a") as f:
        f.write(extra + "td3,Pendulum-v1,0,99")  # an evaluation after it, then a cut row
    (store.checkpoints / f".tmp_step_{step + 200}").mkdir()  # a checkpoint cut mid-write
    assert store.evaluations()[-1]["step"] == step + 100  # the cut row is not read

    execute_run(run, str(broken))
    rows = store.evaluations()
    assert [r["step"] for r in rows] == [r["step"] for r in reference]
    assert [r["return"] for r in rows] == [r["return"] for r in reference]
    assert store.csv.read_text().endswith("\n")
    assert [p.name for p in store.checkpoints.iterdir() if p.is_dir()] == ["step_400"]
    assert "are redone by this resume" in store.log_txt.read_text()


def test_a_folder_of_another_configuration_is_not_resumed(
    pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    spec = load_spec(pendulum_spec(budget=100))
    (run,) = spec.runs
    execute_run(run, str(spec.runs_dir / run.key))
    other = dataclasses.replace(run, hyperparams={**run.hyperparams, "gamma": 0.5})
    with pytest.raises(RuntimeError, match="another configuration: hyperparams"):
        execute_run(other, str(spec.runs_dir / run.key))

    # The sweep refuses before anything starts, naming the spec, the algorithm and the folder.
    changed = load_spec(
        pendulum_spec(
            budget=100, algorithms={"td3": {"config": run.config_file, "overrides": {"gamma": 0.5}}}
        )
    )
    with pytest.raises(SpecError) as info:
        plan(changed)
    (problem,) = info.value.problems
    assert problem.entry == "algorithms.td3" and problem.key == "runs_dir"
    assert str(spec.runs_dir / run.key) in problem.message and "gamma" in problem.message
    assert [s.status for s in plan(spec)] == ["finished"]


def test_a_failing_run_writes_its_traceback(
    pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    run = only_run(pendulum_spec(), budget=100)
    broken = dataclasses.replace(run, hyperparams={**run.hyperparams, "batch_size": -1})
    with pytest.raises(Exception):  # noqa: B017  (whatever SB3 raises for it)
        execute_run(broken, str(tmp_path / "run"))
    store = RunStore(tmp_path / "run")
    assert "Traceback" in (store.error() or "")
    assert store.progress()["status"] == "failed"  # type: ignore[index]
