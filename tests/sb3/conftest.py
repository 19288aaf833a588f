"""Fixtures for the ddpg_sb3 tests (helpers live in sb3_helpers.py)."""

from __future__ import annotations

import pytest
import torch as th


@pytest.fixture(autouse=True)
def _one_thread():
    """Small networks run faster and more predictably on one thread of a shared machine."""
    threads = th.get_num_threads()
    th.set_num_threads(1)
    yield
    th.set_num_threads(threads)
