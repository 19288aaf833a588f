"""RunStore.status: the one place where a run folder's state against a budget is derived (the
sweep's plan and the run itself both read it)."""

from __future__ import annotations

from ddpg_sb3.bench.store import FINISHED, PENDING, RESUMABLE, STRANDED, RunStore


def _checkpoint(store: RunStore, step: int) -> None:
    with store.new_checkpoint(step) as checkpoint:
        checkpoint.model.write_bytes(b"model")
        checkpoint.state.write_bytes(b"state")


def test_an_empty_folder_is_pending(tmp_path):
    status = RunStore(tmp_path / "run").status(1000)
    assert (status.state, status.step, status.checkpoint) == (PENDING, 0, None)


def test_a_checkpoint_below_the_budget_is_resumable(tmp_path):
    store = RunStore(tmp_path)
    _checkpoint(store, 400)
    status = store.status(1000)
    assert (status.state, status.step, status.checkpoint.step) == (RESUMABLE, 400, 400)


def test_done_at_the_budget_is_finished(tmp_path):
    store = RunStore(tmp_path)
    store.mark_done({"steps": 1000, "budget": 1000})
    status = store.status(1000)
    assert (status.state, status.step, status.marked_done) == (FINISHED, 1000, True)
    assert store.status(800).state == FINISHED  # a smaller budget is met too


def test_a_checkpoint_at_the_budget_without_done_is_finished_but_not_marked(tmp_path):
    store = RunStore(tmp_path)
    _checkpoint(store, 1000)
    status = store.status(1000)
    assert (status.state, status.step, status.marked_done) == (FINISHED, 1000, False)


def test_done_below_a_larger_budget(tmp_path):
    store = RunStore(tmp_path)
    store.mark_done({"steps": 1000, "budget": 1000})
    # without a checkpoint (committed results carry none) it cannot continue ...
    assert store.status(2000).state == STRANDED
    assert store.status(2000).step == 1000
    # ... with one it resumes from it
    _checkpoint(store, 1000)
    assert store.status(2000).state == RESUMABLE


def test_the_report_takes_the_budget_a_run_finished_at(tmp_path):
    """run.json keeps the first start's budget; a run finished at a smaller (or larger) budget
    since counts as finished at that one."""
    from ddpg_sb3.bench.scores import load_runs

    store = RunStore(tmp_path / "td3" / "Pendulum-v1" / "seed_0")
    store.write_config(
        {"name": "td3", "env_id": "Pendulum-v1", "seed": 0, "budget": 5000}, "synthetic"
    )
    store.mark_done({"steps": 2000, "budget": 2000})
    _, runs = load_runs(tmp_path)
    assert runs.loc[0, "budget"] == 2000 and bool(runs.loc[0, "finished"])
