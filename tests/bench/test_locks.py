"""The folder locks: a run folder trained by one process at a time, a runs folder written by one
sweep at a time; the second fails at once, naming the holder."""

from __future__ import annotations

import pytest

from ddpg_sb3.bench.store import RunStore, exclusive_lock
from ddpg_sb3.bench.sweep import locked


def test_a_second_holder_fails_at_once_naming_the_first(tmp_path):
    lock = tmp_path / "sub" / ".lock"
    with exclusive_lock(lock, lambda holder: f"busy: {holder}", holder="first"):
        with pytest.raises(RuntimeError, match=r"busy: pid \d+ on .*: first"):
            with exclusive_lock(lock, lambda holder: f"busy: {holder}"):
                pass
    with exclusive_lock(lock, lambda holder: "unexpected"):  # released
        pass


def test_run_folder_and_runs_folder_locks(tmp_path):
    store = RunStore(tmp_path / "run")
    with store.exclusive():
        with pytest.raises(RuntimeError, match="is being trained by another process"):
            with store.exclusive():
                pass
    with locked(tmp_path / "runs"):
        with pytest.raises(RuntimeError, match="another sweep is writing"):
            with locked(tmp_path / "runs"):
                pass
