"""rl_zoo3's scripts with their own command-line flags, with ``ddpg_paper`` and our ids: the
``train``, ``optimize``, ``enjoy`` and ``record-video`` commands of ``python -m ddpg_sb3.zoo``.

rl_zoo3 builds each script's argument parser inside the script (``rl_zoo3.train.train()``
and ``rl_zoo3.enjoy.enjoy()`` parse ``sys.argv``; ``rl_zoo3.record_video`` is a ``__main__``
block), so these run the script with ``sys.argv`` set to the flags given, restored
afterwards. To train from Python with keyword arguments, use :mod:`ddpg_sb3.zoo.training`.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import runpy
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import rl_zoo3.train

from ddpg_sb3.zoo.algos import register
from ddpg_sb3.zoo.manager import ZooExperimentManager
from ddpg_sb3.zoo.training import SetupError, checked_config

TRACK_INSTALL = 'pip install "ddpg-suite[track]"'


@contextlib.contextmanager
def _as_script(name: str, argv: Sequence[str]) -> Iterator[list[ZooExperimentManager]]:
    """Runs the body with ``ddpg_paper`` and our ids registered, ``sys.argv`` as rl_zoo3's
    script ``name`` would see it and our experiment manager in ``rl_zoo3.train`` (both restored
    afterwards, for in-process callers); yields the list of the managers the body makes."""
    register()
    made: list[ZooExperimentManager] = []

    def manager(*args: Any, **kwargs: Any) -> ZooExperimentManager:
        made.append(ZooExperimentManager(*args, **kwargs))
        return made[-1]

    saved_argv, saved_manager = sys.argv, rl_zoo3.train.ExperimentManager
    sys.argv = [name, *argv]
    rl_zoo3.train.ExperimentManager = manager  # type: ignore[misc, assignment]
    try:
        yield made
    finally:
        sys.argv, rl_zoo3.train.ExperimentManager = saved_argv, saved_manager  # type: ignore[misc]


def _preparse(argv: Sequence[str]) -> argparse.Namespace:
    """The few rl_zoo3 flags this layer reads itself; everything else is left to rl_zoo3."""
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("-h", "--help", action="store_true")
    parser.add_argument("--algo", default="ppo")  # rl_zoo3's default
    parser.add_argument("--env", default="CartPole-v1")
    parser.add_argument("-conf", "--conf-file")
    parser.add_argument("--gym-packages", nargs="+", default=[])
    parser.add_argument("--track", action="store_true")
    parser.add_argument("-optimize", "--optimize-hyperparameters", action="store_true")
    return parser.parse_known_args(argv)[0]


def train(argv: Sequence[str]) -> Path | None:
    """``rl_zoo3.train`` with ``ddpg_paper``, our ids, the config check and our manager;
    returns the run folder (None for ``-optimize``, which writes reports, not a run, and for
    ``-h``). Raises :class:`~ddpg_sb3.zoo.training.SetupError` and
    :class:`~ddpg_sb3.zoo.validation.ConfigError` before anything is built."""
    argv = list(argv)
    args = _preparse(argv)
    if not args.help:
        if args.track and importlib.util.find_spec("wandb") is None:
            # rl_zoo3 would fail only after parsing, with a hint at the bare package.
            raise SetupError(f"--track needs Weights & Biases (wandb): {TRACK_INSTALL}")
        for module in args.gym_packages:  # their ids must exist before the check
            __import__(module)
        config = checked_config(args.algo, args.env, args.conf_file)
        if args.conf_file is None and config is not None:
            argv += ["-conf", config]
    with _as_script("rl_zoo3.train", argv) as managers:
        rl_zoo3.train.train()
    return None if args.optimize_hyperparameters or not managers else Path(managers[-1].save_path)


def enjoy(argv: Sequence[str]) -> None:
    """``rl_zoo3.enjoy`` with ``ddpg_paper`` and our ids."""
    import rl_zoo3.enjoy

    with _as_script("rl_zoo3.enjoy", argv):
        rl_zoo3.enjoy.enjoy()


def record_video(argv: Sequence[str]) -> None:
    """``rl_zoo3.record_video`` (a script without a function) with ``ddpg_paper`` and our ids."""
    with _as_script("rl_zoo3.record_video", argv):
        runpy.run_module("rl_zoo3.record_video", run_name="__main__")
