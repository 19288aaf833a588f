"""Reference scores: the planner's mean return per id over fixed seeds, stored with the package.

``python -m ddpg_envs.planning score [--ids ID ...] [--episodes N]`` runs, for each id, ``N``
full episodes with seeds ``0 .. N-1`` (``env.reset(seed=s)``; the sampling planner's noise is
seeded too): the normalized score's 1. After every episode it rewrites the id's entry in the
scores file (``reference_scores.json`` beside this module unless ``--output`` is given), marked
``"complete": false`` until the id's last episode is in, so an interrupted run keeps what it
measured. Entries of ids not scored in this run are kept as they were; each entry records the
command, versions, machine and date that produced it.

The normalized score's 0, the uniform-random policy's mean return, is stored once per id in
``random_scores.json`` (:mod:`~ddpg_envs.planning.random_policy`; ``python -m
ddpg_envs.planning random`` measures it, 100 episodes per id).
"""

from __future__ import annotations

import argparse
import ast
import shlex
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import ddpg_envs
from ddpg_envs import registry
from ddpg_envs.planning import random_policy
from ddpg_envs.planning.config import (
    PLANNER_TABLE,
    TABLE1_IDS,
    make_planner,
    settings_for,
    spec_for,
)
from ddpg_envs.planning.provenance import date, load_scores, machine, versions, write_scores
from ddpg_envs.planning.random_policy import random_scores

SCORES_FILE = Path(__file__).with_name("reference_scores.json")
SCHEMA_VERSION = 1
#: Keys every id's entry has; ``tests/planning`` checks the stored file against them.
ENTRY_KEYS = (
    "mean",
    "std",
    "episodes",
    "seeds",
    "returns",
    "episode_steps",
    "planner",
    "horizon_s",
    "horizon_steps",
    "settings",
    "why",
    "plan_ms_per_step",
    "plan_ms_per_step_p95",
    "plan_cpu_ms_per_step",
    "cpu_s",
    "threads",
    "complete",
    "command",
    "versions",
    "machine",
    "date",
)


def run_episode(env: gym.Env, planner, seed: int) -> tuple[float, int, list[float], list[float]]:
    """One planned episode: its return, its length, and the wall-clock and CPU seconds of
    planning at each step."""
    env.reset(seed=seed)
    planner.reset(seed=seed)
    data = env.unwrapped.physics.data
    total, steps, plan_seconds, cpu_seconds = 0.0, 0, [], []
    while True:
        action = planner.act(data)
        plan_seconds.append(planner.last_plan_seconds)
        cpu_seconds.append(planner.last_plan_cpu_seconds)
        _, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        steps += 1
        if terminated or truncated:
            return total, steps, plan_seconds, cpu_seconds


def _load(path: Path) -> dict[str, Any]:
    return load_scores(path, SCHEMA_VERSION, "score every id again")


def score(
    ids: list[str],
    episodes: int,
    output: Path,
    threads: int,
    command: str,
    overrides: dict[str, Any] | None = None,
    max_steps: int | None = None,
    log=print,
) -> dict[str, Any]:
    """Scores ``ids`` and writes ``output`` after every episode; returns the stored content.

    ``overrides`` replace knobs of the table (:func:`make_planner`) and ``max_steps`` shortens
    the episodes: both for experiments, written to a file other than the packaged one.
    """
    overrides = dict(overrides or {})
    stored = _load(output)
    versions_, machine_ = versions(), machine()
    for env_id in ids:
        spec = spec_for(env_id)
        env = gym.make(env_id, max_episode_steps=max_steps)  # None: the registered length
        planner = make_planner(env, nthread=threads, **overrides)
        planner_name, horizon_s, settings = settings_for(spec, overrides)
        entry: dict[str, Any] = {
            "planner": planner_name,
            "horizon_s": horizon_s,
            "horizon_steps": planner.horizon,
            "settings": settings,
            "why": spec.why,
            "threads": threads,
            "command": command,
            "versions": versions_,
            "machine": machine_,
        }
        returns, lengths, plan_ms, cpu_ms = [], [], [], []
        cpu_start = time.process_time()
        for seed in range(episodes):
            total, steps, seconds, cpu_seconds = run_episode(env, planner, seed)
            returns.append(total)
            lengths.append(steps)
            plan_ms.extend(1e3 * s for s in seconds)
            cpu_ms.extend(1e3 * s for s in cpu_seconds)
            entry.update(
                mean=float(np.mean(returns)),
                std=float(np.std(returns)),
                episodes=len(returns),
                seeds=list(range(len(returns))),
                returns=returns,
                episode_steps=lengths,
                plan_ms_per_step=float(np.mean(plan_ms)),
                plan_ms_per_step_p95=float(np.percentile(plan_ms, 95)),
                plan_cpu_ms_per_step=float(np.mean(cpu_ms)),
                cpu_s=time.process_time() - cpu_start,
                complete=len(returns) == episodes,
                date=date(),
            )
            stored["scores"][env_id] = {key: entry[key] for key in ENTRY_KEYS}
            write_scores(output, stored, TABLE1_IDS)
            log(
                f"{env_id} seed {seed}: return {total:.1f} in {steps} steps, "
                f"{np.mean(seconds) * 1e3:.1f} ms/step planning"
            )
        planner.sim.close()
        env.close()
    return stored


def reference_scores(path: Path | None = None, include_partial: bool = False) -> dict[str, dict]:
    """The stored reference scores: the "1" of the paper's normalized score.

    Args:
        path: a scores file; the one shipped with the package by default.
        include_partial: also return ids whose scoring run was interrupted.

    Returns:
        ``{env_id: {"mean": float, "std": float, "episodes": int, ...}}`` keyed by registered
        id (``"ddpg_envs/CartpoleSwingup-v0"``, ...); each value also has the planner, the
        planning time per control step and the command that produced it (:data:`ENTRY_KEYS`).
        The "0", the random policy's return, is in
        :func:`~ddpg_envs.planning.random_policy.random_scores`.
    """
    stored = _load(SCORES_FILE if path is None else Path(path))
    return {
        env_id: dict(entry)
        for env_id, entry in stored["scores"].items()
        if include_partial or entry["complete"]
    }


def normalized_score(
    env_id: str,
    episode_return: float,
    path: Path | None = None,
    random_path: Path | None = None,
) -> float:
    """``(R - random) / (planner - random)``: the paper's normalized score of a return.

    *planner* is the mean return of :func:`reference_scores` (a pixel id takes its task's),
    *random* the stored uniform-random policy's of ``env_id`` itself
    (:func:`~ddpg_envs.planning.random_policy.random_scores`; a pixel id's differs from its
    task's, since each action is repeated over 3 sub-steps). The benchmark report
    (``ddpg_sb3.bench``) normalizes with the same two numbers.
    """
    scores = reference_scores(path)
    planned = registry.state_id(env_id)  # a pixel id is normalized by its task's planner
    if planned not in scores:
        raise KeyError(f"no reference score for {env_id!r}; scored ids: {sorted(scores)}")
    random = random_policy.random_score(env_id, random_path)
    span = scores[planned]["mean"] - random
    if not span > 0:
        raise ValueError(f"{env_id}: the planner's mean does not exceed the random policy's")
    return (episode_return - random) / span


def markdown_table(scores: dict[str, dict], randoms: dict[str, dict] | None = None) -> str:
    """The scores as the Markdown table of ``BENCHMARKS.md``, with the stored random policy's
    mean return (``randoms``, by default :func:`random_scores`; "-" where it has none)."""
    randoms = random_scores() if randoms is None else randoms
    lines = [
        "| id | planner | horizon | episodes | return mean +- std | min-max | random mean "
        "| plan ms/step (wall, p95) | plan CPU ms/step |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for env_id, e in scores.items():
        partial = "" if e["complete"] else " (partial)"
        random = f"{randoms[env_id]['mean']:.1f}" if env_id in randoms else "-"
        lines.append(
            f"| {env_id} | {e['planner']} | {e['horizon_s']:g} s ({e['horizon_steps']} steps) "
            f"| {e['episodes']}{partial} | {e['mean']:.1f} +- {e['std']:.1f} "
            f"| {min(e['returns']):.1f}-{max(e['returns']):.1f} | {random} "
            f"| {e['plan_ms_per_step']:.1f} ({e['plan_ms_per_step_p95']:.1f}) "
            f"| {e['plan_cpu_ms_per_step']:.1f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m ddpg_envs.planning",
        description="Reference planner (iLQG / predictive sampling with the true dynamics) "
        "and the random policy: the 1 and 0 of the normalized score.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("score", help="compute and store the reference scores")
    run.add_argument(
        "--ids",
        nargs="+",
        default=list(TABLE1_IDS),
        help="registered ids (default: the paper's Table 1 rows)",
    )
    run.add_argument("--episodes", type=int, default=3, help="episodes (seeds 0..N-1) per id")
    run.add_argument("--output", type=Path, default=SCORES_FILE, help="scores file to update")
    run.add_argument(
        "--threads", type=int, default=0, help="mujoco.rollout threads (0: calling thread)"
    )
    run.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KNOB=VALUE",
        help="override a planner knob of the table, e.g. horizon=0.6 or planner='ilqg' "
        "(experiments only: needs --output)",
    )
    run.add_argument("--max-steps", type=int, help="shorter episodes (experiments only)")
    show = commands.add_parser("show", help="print the stored scores")
    show.add_argument("--scores", type=Path, default=SCORES_FILE, help="scores file to read")
    show.add_argument("--markdown", action="store_true", help="a Markdown table")
    rand = commands.add_parser("random", help="measure and store the random policy's returns")
    rand.add_argument(
        "--ids",
        nargs="+",
        default=random_policy.default_ids(),
        help="registered ids (default: every low-dimensional id and "
        f"{', '.join(random_policy.DEFAULT_PIXEL_IDS)})",
    )
    rand.add_argument(
        "--episodes", type=int, default=random_policy.DEFAULT_EPISODES, help="episodes per id"
    )
    rand.add_argument(
        "--seed", type=int, default=random_policy.DEFAULT_SEED, help="seed of the first episode"
    )
    rand.add_argument(
        "--output",
        type=Path,
        default=random_policy.RANDOM_SCORES_FILE,
        help="random-scores file to update",
    )
    args = parser.parse_args(argv)
    command = "python -m ddpg_envs.planning " + shlex.join(sys.argv[1:] if argv is None else argv)

    if args.command == "show":
        scores = reference_scores(args.scores, include_partial=True)
        randoms = random_scores()
        if args.markdown:
            print(markdown_table(scores, randoms))
            return 0
        for env_id, entry in scores.items():
            flag = "" if entry["complete"] else " (partial)"
            random = f"{randoms[env_id]['mean']:.1f}" if env_id in randoms else "-"
            print(
                f"{env_id:34s} {entry['mean']:8.1f} +- {entry['std']:6.1f} "
                f"({entry['episodes']} ep., random {random}, "
                f"{entry['planner']}, {entry['plan_ms_per_step']:.1f} ms/step){flag}"
            )
        return 0

    if args.episodes < 1:
        parser.error(f"--episodes must be at least 1, got {args.episodes}")
    if args.command == "random":
        known = random_policy.scorable_ids()
        unknown = [i for i in args.ids if i not in known]
        if unknown:
            parser.error(f"not ddpg_envs ids: {unknown}; known ids: {known}")
    else:
        unknown = [i for i in args.ids if i not in PLANNER_TABLE]
        if unknown:
            planned = sorted(PLANNER_TABLE)
            parser.error(f"no reference planner for {unknown}; planned ids: {planned}")
        if args.threads < 0:
            parser.error(f"--threads must be non-negative, got {args.threads}")
        overrides = {}
        for item in args.set:
            knob, sep, value = item.partition("=")
            if not sep or not knob:
                parser.error(f"--set takes KNOB=VALUE, got {item!r}")
            try:
                overrides[knob] = ast.literal_eval(value)
            except (ValueError, SyntaxError):
                parser.error(f"--set {knob}: {value!r} is not a Python literal (quote strings)")
        if args.max_steps is not None and args.max_steps < 1:
            parser.error(f"--max-steps must be at least 1, got {args.max_steps}")
        if (overrides or args.max_steps) and args.output.resolve() == SCORES_FILE.resolve():
            parser.error(
                "--set and --max-steps change what is measured; write to another file with "
                "--output (the packaged file holds the reference planner's full episodes only)"
            )
    gym.register_envs(ddpg_envs)
    start = time.perf_counter()
    if args.command == "random":
        random_policy.measure(args.ids, args.episodes, args.seed, args.output, command)
    else:
        score(
            args.ids, args.episodes, args.output, args.threads, command, overrides, args.max_steps
        )
    print(f"wrote {args.output} in {(time.perf_counter() - start) / 60.0:.1f} min")
    return 0
