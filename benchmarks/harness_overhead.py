"""What the benchmark harness costs beside a bare ``model.learn``, on one run.

Both sides build the same model with rl_zoo3 from the same zoo entry and seed, one torch
thread. The bare side times ``model.learn(steps)``; the harness side times
``ddpg_sb3.bench.execute_run`` (no Ray: the per-run cost) with an evaluation and checkpoint
every ``--every`` steps, and times its parts directly: evaluations, checkpoints, the callback's
own work per step, and what happens outside ``learn`` (run files, rl_zoo3 setup)::

    python benchmarks/harness_overhead.py --algo td3 --env ddpg_envs/CartpoleBalance-v0 \\
        --steps 3000 --every 1000

Prints one markdown row (the format of BENCHMARKS.md).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import torch as th

from ddpg_sb3.bench import RunConfig, execute_run
from ddpg_sb3.bench import run as run_module
from ddpg_sb3.bench.spec import CONFIG_DIR, deep_merge
from ddpg_sb3.bench.store import RunStore
from ddpg_sb3.zoo.algos import register
from ddpg_sb3.zoo.validation import load_config


def timed(function, totals: dict[str, float], name: str):
    """``function`` that adds its run time to ``totals[name]``."""

    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            totals[name] = totals.get(name, 0.0) + time.perf_counter() - start

    return wrapper


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", default="td3")
    parser.add_argument("--env", default="ddpg_envs/CartpoleBalance-v0")
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--every", type=int, default=1000)
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--learning-starts", type=int, default=500)
    args = parser.parse_args()
    register()
    th.set_num_threads(1)

    entry = load_config(CONFIG_DIR / f"{args.algo}.yml")[args.env]
    hyperparams = deep_merge(entry, {"learning_starts": args.learning_starts})
    hyperparams.pop("n_timesteps")
    run = RunConfig(
        name=args.algo,
        algo=args.algo,
        env_id=args.env,
        seed=0,
        budget=args.steps,
        eval_every=args.every,
        eval_episodes=args.episodes,
        hyperparams=hyperparams,
        config_file=str(CONFIG_DIR / f"{args.algo}.yml"),
    )
    with tempfile.TemporaryDirectory() as tmp:
        # Bare: the same rl_zoo3-built model, plain learn().
        store = RunStore(Path(tmp) / "bare")
        store.folder.mkdir()
        manager = run_module._manager(run, store, None)
        model, _ = manager.setup_experiment()
        start = time.perf_counter()
        model.learn(args.steps)
        bare = time.perf_counter() - start

        totals: dict[str, float] = {}
        run_module.evaluate = timed(run_module.evaluate, totals, "eval")
        run_module.BenchCallback.checkpoint = timed(
            run_module.BenchCallback.checkpoint, totals, "checkpoint"
        )
        # The callback's own cost per step, timed directly (a whole-run difference drowns in
        # the noise of a shared machine): the hooks SB3 calls, less evaluations and checkpoints.
        for hook in ("_on_step", "_on_rollout_start", "_on_training_end"):
            setattr(
                run_module.BenchCallback,
                hook,
                timed(getattr(run_module.BenchCallback, hook), totals, "hooks"),
            )
        folder = Path(tmp) / "harness"
        start = time.perf_counter()
        info = execute_run(run, str(folder))
        total = time.perf_counter() - start
        learn = info["attempt_seconds"]
        checkpoint = RunStore(folder).latest_checkpoint()
        assert checkpoint is not None
        size = sum(p.stat().st_size for p in checkpoint.folder.iterdir()) / 1e6

    hooks = totals["hooks"] - totals["eval"] - totals["checkpoint"]
    n_checkpoints = len(range(args.every, args.steps, args.every)) + 1
    n_evals = len(range(0, args.steps, args.every)) + 1
    print(f"{args.algo} on {args.env}, {args.steps} steps, eval+checkpoint every {args.every}")
    print()
    print(
        "| algo | bare learn s | harness learn s | evals s (n x episodes) | checkpoints s "
        "(n, MB each) | callback µs/step | setup + run files s |"
    )
    print("|---|---|---|---|---|---|---|")
    print(
        f"| {args.algo} | {bare:.1f} | {learn:.1f} | {totals['eval']:.1f} ({n_evals} x "
        f"{args.episodes}) | {totals['checkpoint']:.2f} ({n_checkpoints}, {size:.0f}) | "
        f"{1e6 * hooks / args.steps:.0f} | {total - learn:.1f} |"
    )


if __name__ == "__main__":
    main()
