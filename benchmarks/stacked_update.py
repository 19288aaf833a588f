"""How the K-seed stacked update scales with K on one device: ``MultiSeedDDPG``'s gradient step
(minibatch gathering and the stacked update of all K agents) timed for each K.

The first measurement the scaling page (``docs/scaling.md``) asks of a GPU: if the time of one
lockstep update stays flat as K grows, the step is bound by per-call overhead (kernel launches,
Python), and stacking more agents is nearly free; if it grows with K, the device's arithmetic
or memory traffic sets the pace. Each K gets its own trainer (the paper's networks, the
package's defaults, batch 64), a replay filled with ``--fill`` uniform-random steps per agent,
and ``--warm`` untimed updates; then ``--rounds`` rounds of ``--updates`` timed updates, the Ks
in alternating order, with the minibatch gathering timed apart from the update::

    python benchmarks/stacked_update.py                          # CPU, K = 1, 5, 15, 45
    python benchmarks/stacked_update.py --device cuda --ks 1 5 15 45 90

Prints one row per K: milliseconds per lockstep update (median over rounds), per agent, agent
updates per second, and the share of the gathering.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import torch as th

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_sb3.multiseed import MultiSeedDDPG


def make_trainer(env_id: str, k: int, device: str, fill: int) -> MultiSeedDDPG:
    trainer = MultiSeedDDPG.make(
        env_id,
        list(range(k)),
        buffer_size=fill,
        learning_starts=fill,  # uniform warm-up up to here, no update
        warmup="uniform",
        device=device,
    )
    return trainer.learn(fill)


def synchronize(device: str) -> None:
    if device.startswith("cuda"):
        th.cuda.synchronize()


def time_updates(trainer: MultiSeedDDPG, updates: int, device: str) -> tuple[float, float]:
    """Seconds per lockstep update: the whole gradient step and the gathering alone."""
    batch_size = trainer.agents[0].batch_size
    synchronize(device)
    start = time.perf_counter()
    for _ in range(updates):
        trainer._batch(batch_size)
    synchronize(device)
    gather = (time.perf_counter() - start) / updates
    start = time.perf_counter()
    trainer.train(updates)
    synchronize(device)
    return (time.perf_counter() - start) / updates, gather


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", default="ddpg_envs/Cheetah-v0")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--ks", type=int, nargs="+", default=[1, 5, 15, 45])
    parser.add_argument("--fill", type=int, default=1000, help="replay steps per agent")
    parser.add_argument("--warm", type=int, default=20, help="untimed updates per K")
    parser.add_argument("--updates", type=int, default=50, help="timed updates per round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1, help="torch threads (0: leave as is)")
    args = parser.parse_args()
    if args.threads:
        th.set_num_threads(args.threads)
    if args.device.startswith("cuda") and not th.cuda.is_available():
        raise SystemExit(f"--device {args.device}: torch sees no CUDA device")
    if min(args.ks) < 1:
        raise SystemExit(f"--ks must be >= 1, got {args.ks}")

    trainers = {k: make_trainer(args.env, k, args.device, args.fill) for k in args.ks}
    for trainer in trainers.values():
        trainer.train(args.warm)
    step: dict[int, list[float]] = {k: [] for k in args.ks}
    gather: dict[int, list[float]] = {k: [] for k in args.ks}
    for round_ in range(args.rounds):
        # Alternate the order so that a drift in machine load cancels out.
        for k in args.ks if round_ % 2 == 0 else args.ks[::-1]:
            seconds, gathering = time_updates(trainers[k], args.updates, args.device)
            step[k].append(seconds)
            gather[k].append(gathering)

    device = th.cuda.get_device_name() if args.device.startswith("cuda") else platform.processor()
    print(
        f"{args.env}, device {args.device} ({device or platform.machine()}), torch "
        f"{th.__version__}, {th.get_num_threads()} torch threads, {os.cpu_count()} CPUs; "
        f"{args.rounds} rounds of {args.updates} updates per K"
    )
    print("| K | ms per lockstep update | ms per agent | agent updates/s | gathering |")
    print("|---:|---:|---:|---:|---:|")
    for k in args.ks:
        ms = 1e3 * statistics.median(step[k])
        share = statistics.median(gather[k]) / statistics.median(step[k])
        print(f"| {k} | {ms:.2f} | {ms / k:.3f} | {1e3 * k / ms:,.0f} | {share:.0%} |")


if __name__ == "__main__":
    main()
