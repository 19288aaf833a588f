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
