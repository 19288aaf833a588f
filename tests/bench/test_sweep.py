"""The sweep on a local Ray (2 CPUs, one instance for this file): 2 algorithms x 2 envs x 2
seeds end to end, then an interrupted sweep resumed without redoing finished work."""

from __future__ import annotations

import io
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from bench_helpers import start_and_kill

from ddpg_sb3.bench import load_spec, plan, run_sweep
from ddpg_sb3.bench.store import FINISHED, PENDING, RESUMABLE, BaselineCache, RunStore

ray = pytest.importorskip("ray")

BUDGETS = {"Pendulum-v1": 400, "ddpg_envs/CartpoleBalance-v0": 200}


@pytest.fixture(scope="module")
def local_ray() -> Iterator[None]:
    """One local Ray for the module (starting one takes seconds); run_sweep uses it and
    leaves it running."""
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_sweep_end_to_end_then_resume_without_redoing_finished_runs(
    local_ray: None, pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    spec_path = pendulum_spec(
        ("td3", "ddpg_paper"),
        envs=list(BUDGETS),
        seeds=2,
        budget=BUDGETS,
        eval={"every": 100, "episodes": 1},
    )
    spec = load_spec(spec_path)
    assert len(spec.runs) == 8
    out = io.StringIO()
    result = run_sweep(spec, progress_every=1.0, out=out)
    assert result.ok and len(result.finished) == 8 and not result.skipped, out.getvalue()
    text = out.getvalue()
    assert "8/8 done | 0 running | 0 failed | 0 queued" in text
    for run in spec.runs:
        store = RunStore(spec.runs_dir / run.key)
        steps = [r["step"] for r in store.evaluations()]
        assert steps == list(range(0, run.budget + 1, 100)), run.key
        assert store.done()["steps"] == run.budget  # type: ignore[index]
        assert store.progress()["status"] == "finished"  # type: ignore[index]
    # Pendulum's baseline is measured into the folder; CartpoleBalance's is the package's.
    baselines = BaselineCache(spec.runs_dir / "baselines")
    assert baselines.read("Pendulum-v1")["episodes"] == 2  # type: ignore[index]
    assert baselines.read("ddpg_envs/CartpoleBalance-v0") is None
    assert (spec.runs_dir / "specs" / "spec.yml").read_text() == spec_path.read_text()

    # What a killed sweep leaves: finished runs, a run with a checkpoint but no done.json, a
    # run that never started.
    killed, never = (r for r in spec.runs if r.env_id == "Pendulum-v1" and r.seed == 0)
    shutil.rmtree(spec.runs_dir / killed.key)
    shutil.rmtree(spec.runs_dir / never.key)
    start_and_kill(killed, spec.runs_dir / killed.key)
    statuses = {s.run.key: s.status for s in plan(spec)}
    assert statuses.pop(killed.key) == RESUMABLE and statuses.pop(never.key) == PENDING
    assert set(statuses.values()) == {FINISHED}
    untouched = {
        key: (spec.runs_dir / key / "evaluations.csv").stat().st_mtime_ns for key in statuses
    }

    out = io.StringIO()
    result = run_sweep(spec, progress_every=1.0, out=out)
    assert result.ok and sorted(result.finished) == sorted([killed.key, never.key])
    assert sorted(result.skipped) == sorted(untouched)
    assert "6 finished (skipped), 1 to resume, 1 to start" in out.getvalue()
    for key, mtime in untouched.items():
        assert (spec.runs_dir / key / "evaluations.csv").stat().st_mtime_ns == mtime
        assert len(RunStore(spec.runs_dir / key).attempt_lines()) == 1
    resumed = RunStore(spec.runs_dir / killed.key)
    assert [r["step"] for r in resumed.evaluations()] == list(range(0, 401, 100))
    assert resumed.attempt_lines()[-1]["from_step"] > 0

    # Nothing left to do: no Ray task at all.
    out = io.StringIO()
    assert run_sweep(spec, out=out).skipped and "8 finished (skipped)" in out.getvalue()


def test_a_failing_run_is_reported_and_the_others_finish(
    local_ray: None, pendulum_spec: Callable[..., Path], tmp_path: Path
) -> None:
    spec = load_spec(pendulum_spec(budget=100, seeds=2))
    RunStore(spec.runs_dir / spec.runs[1].key).folder.mkdir(parents=True)
    # A file where the run's checkpoints folder must go: that run fails, the other does not.
    (spec.runs_dir / spec.runs[1].key / "checkpoints").write_text("in the way")
    out = io.StringIO()
    result = run_sweep(spec, out=out)
    assert result.finished == [spec.runs[0].key]
    assert list(result.failed) == [spec.runs[1].key]
    assert "Traceback" in Path(result.failed[spec.runs[1].key]).read_text()
    assert f"FAILED {spec.runs[1].key}" in out.getvalue()


def test_the_progress_line_counts_runs_that_are_still_setting_up(
    pendulum_spec: Callable[..., Path],
) -> None:
    from ddpg_sb3.bench.sweep import Progress

    spec = load_spec(pendulum_spec(budget=1000, seeds=3))
    states = plan(spec)
    progress = Progress(states, io.StringIO())
    training, starting, queued = (s.run.key for s in states)
    for key in (training, starting):
        (spec.runs_dir / key).mkdir(parents=True)
    RunStore(spec.runs_dir / training).write_progress(
        {"status": "running", "step": 400, "budget": 1000, "steps_per_s": 80.0}
    )
    RunStore(spec.runs_dir / starting).write_progress({"status": "starting", "budget": 1000})
    line = progress.line({training, starting, queued})
    assert "0/3 done | 2 running | 0 failed | 1 queued | 80 steps/s" in line
    assert f"{training} 400/1.0k 80/s" in line and f"{starting} starting" in line
