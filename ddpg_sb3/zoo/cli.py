"""``python -m ddpg_sb3.zoo <command> [rl_zoo3 flags]``: rl_zoo3's scripts with ``ddpg_paper``.

Commands:

- ``train``: ``rl_zoo3.train`` after registering ``ddpg_paper`` and the ``ddpg_envs`` ids and
  checking the config file (:mod:`ddpg_sb3.zoo.validation`); without ``-conf``, an id of ours
  uses the package's ``<algo>.yml`` (:mod:`ddpg_sb3.zoo.config_files`); ``-tb DIR`` logs to
  TensorBoard, ``--track`` to Weights & Biases (``pip install "ddpg-suite[track]"``);
- ``optimize``: ``train -optimize`` (Optuna search; ``ddpg_paper`` has its own sampler);
- ``enjoy``, ``record-video``: ``rl_zoo3.enjoy`` and ``rl_zoo3.record_video``;
- ``check [FILE...] [--algo A] [--all-ids]``: only the config check (the algorithm defaults to
  the file name); ``--all-ids`` also requires an entry for every registered id but those the
  algorithm's recipe cannot train (named, with the reason); without files, the package's own
  files, with ``--all-ids``;
- ``generate-configs``: add entries for newly registered ids to ``zoo_configs/*.yml`` of a
  checkout;
- ``main-job``: the README's main job (train, evaluate, plot, video), see
  :mod:`ddpg_sb3.zoo.main_job`.

Every flag other than the command is passed to rl_zoo3 unchanged; rl_zoo3's ``-h`` lists them.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from ddpg_sb3.zoo import configs, scripts
from ddpg_sb3.zoo.algos import register
from ddpg_sb3.zoo.config_files import CONFIG_DIR
from ddpg_sb3.zoo.training import SetupError
from ddpg_sb3.zoo.validation import ConfigError, algo_of, validate_config

# The commands for in-process callers (examples, tests).
enjoy = scripts.enjoy
record_video = scripts.record_video


def train(argv: Sequence[str]) -> Path | None:
    """The ``train`` command in this process: :func:`ddpg_sb3.zoo.scripts.train`, stopping
    with the reason where the run cannot start as asked; returns the run folder (None for
    ``-optimize``)."""
    try:
        return scripts.train(argv)
    except SetupError as exc:
        raise SystemExit(f"error: {exc}") from None


def check(argv: Sequence[str]) -> int:
    """Checks config files; prints every problem; returns the exit status."""
    parser = argparse.ArgumentParser(prog="python -m ddpg_sb3.zoo check")
    parser.add_argument(
        "files", nargs="*", help="zoo YAML files (default: the package's, with --all-ids)"
    )
    parser.add_argument("--algo", help="algorithm (default: the file name, e.g. td3.yml -> td3)")
    parser.add_argument(
        "--all-ids",
        action="store_true",
        help="require an entry for every registered id, but those the recipe cannot train",
    )
    args = parser.parse_args(list(argv))
    register()
    files = args.files or sorted(str(p) for p in CONFIG_DIR.glob("*.yml"))
    status = 0
    for path in files:
        algo = args.algo or algo_of(path)
        try:
            entries = validate_config(path, algo)
        except ConfigError as exc:
            print(exc, file=sys.stderr)
            status = 1
            continue
        line = f"{path}: {len(entries)} entries OK"
        # Of the package's files, those of an algorithm's recipe cover every id (not those of
        # one task's own recipe, as ddpg_armreacher.yml).
        if args.all_ids or (not args.files and Path(path).stem in configs.RECIPES):
            missing, excluded = configs.coverage(algo, entries)
            if missing:
                print(
                    f"{path}: no entry for {', '.join(missing)}: run generate-configs",
                    file=sys.stderr,
                )
                status = 1
                continue
            line += "; an entry for every registered id"
            for reason, ids in excluded.items():
                line += f" but {', '.join(ids)}: the recipe cannot train them ({reason})"
        print(line)
    return status


def _main_job(argv: Sequence[str]) -> None:
    from ddpg_sb3.zoo.main_job import main  # (matplotlib: only here)

    main(argv)


COMMANDS: dict[str, Callable[[list[str]], object]] = {
    "train": scripts.train,
    "optimize": lambda rest: scripts.train(["-optimize", *rest]),
    "enjoy": scripts.enjoy,
    "record-video": scripts.record_video,
    "check": lambda rest: sys.exit(check(rest)),
    "generate-configs": configs.main,
    "main-job": _main_job,
}


def main(argv: Sequence[str] | None = None) -> None:
    """Dispatches ``<command> [flags]``; the usage message is the module docstring."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in COMMANDS:
        print(__doc__)
        print(f"usage: python -m ddpg_sb3.zoo {{{','.join(COMMANDS)}}} [flags]", file=sys.stderr)
        raise SystemExit(2)
    try:
        COMMANDS[argv[0]](argv[1:])
    except SetupError as exc:
        raise SystemExit(f"error: {exc}") from None
    except ConfigError as exc:
        # The problems are the message; a traceback into the checker would only hide them.
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
