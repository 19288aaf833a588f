"""atomic_write_bytes: readers see the old or the new file, and an interrupted write leaves
no temporary file in the run folder (committed results once carried three of them)."""

import os

import pytest

from ddpg_sb3.bench import store
from ddpg_sb3.bench.store import atomic_write_text


def test_replaces_the_file_and_leaves_nothing_else(tmp_path):
    path = tmp_path / "done.json"
    atomic_write_text(path, "old")
    atomic_write_text(path, "new")
    assert path.read_text() == "new"
    assert os.listdir(tmp_path) == ["done.json"]


@pytest.mark.parametrize("interrupt", [KeyboardInterrupt, OSError])
def test_an_interrupted_write_keeps_the_old_file_and_removes_its_temporary(
    tmp_path, monkeypatch, interrupt
):
    path = tmp_path / "error.txt"
    atomic_write_text(path, "old")

    def replace(src, dst):
        raise interrupt("interrupted between the write and the rename")

    monkeypatch.setattr(store.os, "replace", replace)
    with pytest.raises(interrupt):
        atomic_write_text(path, "new")
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["error.txt"]
