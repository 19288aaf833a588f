"""Where a pixel training step's time goes: ``PaperDDPG`` + ``PaperCnnPolicy`` on a pixel id.

Two timed runs of ``model.learn`` after a warm-up that fills the replay buffer past
``learning_starts`` (so every timed env step has one gradient step at batch 16, as in the
paper's recipe):

1. plain: env steps per second by CPU time and by wall time, next to the same measurement of
   ``PaperMlpPolicy`` on the low-dimensional id (``--lowdim-id``, batch 64);
2. under ``cProfile``: the milliseconds per env step spent in the parts of the loop, found by
   the names of SB3's, torch's and this package's functions (so the table follows the code as
   it changes, without copying ``PaperDDPG.train``): the update (``PaperDDPG.train``) and, in
   it, replay sampling, ``backward``, the optimizer steps and the rest (forward passes, losses,
   soft updates); acting
   (``policy.predict``) and the pixel env's step (physics and rendering). The profiler slows
   Python-heavy parts, so the plain run gives the rate and this one the shares.

3. with ``--variants``: the CPU time of one update (``model.train(10, 16)`` / 10, in interleaved
   rounds, every model sampling the same replay buffer) of the model as it is and of copies
   changed in place, to size what ``ddpg_sb3/policies.py`` could change: the networks in the
   ``channels_last`` memory format (oneDNN's preferred layout on CPUs) and, with
   ``--compile``, the conv stacks under ``torch.compile`` (minutes of compilation first).

Usage::

    python benchmarks/pixel_training.py                        # CartpoleBalancePixels-v0
    python benchmarks/pixel_training.py --steps 300 --id ddpg_envs/CheetahPixels-v0
    python benchmarks/pixel_training.py --variants --compile
"""

from __future__ import annotations

import argparse
import cProfile
import os
import platform
import pstats
import statistics
import time

import gymnasium as gym
import torch as th

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_sb3 import PaperDDPG

# Rows of the breakdown: (label, function names whose cumulative time it sums, where one row's
# functions never call each other, so nothing is counted twice within a row).
PARTS = (
    ("update (PaperDDPG.train)", ("train",), "ddpg_sb3/ddpg.py"),
    ("  replay sample", ("_get_samples",), "ddpg_sb3/buffers.py"),
    ("  backward passes", ("backward",), "torch/_tensor.py"),
    ("  optimizer steps", ("step",), "torch/optim/adam.py"),
    ("act (policy.predict)", ("predict",), "stable_baselines3/common/policies.py"),
    ("env step (physics + 3 renders)", ("step",), "ddpg_envs/wrappers/action_repeat.py"),
)


def make(env_id: str, policy: str, warmup: int, seed: int) -> PaperDDPG:
    # The paper's batch norm on both (PaperMlpPolicy's default has none): same kind of networks.
    model = PaperDDPG(
        policy,
        gym.make(env_id),
        learning_starts=warmup,
        seed=seed,
        device="cpu",
        policy_kwargs=dict(batch_norm=True),
    )
    model.learn(warmup + 10)  # fills the buffer; the last 10 steps warm up the update
    return model


def rate(model: PaperDDPG, steps: int) -> tuple[float, float]:
    """(env steps per CPU second, per wall second) of ``steps`` more training steps."""
    cpu, wall = time.process_time(), time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.process_time() - cpu), steps / (time.perf_counter() - wall)


def breakdown(model: PaperDDPG, steps: int) -> tuple[float, list[tuple[str, float]]]:
    """(profiled total ms per env step, [(part, ms per env step)])."""
    profiler = cProfile.Profile(time.process_time)
    start = time.process_time()
    profiler.enable()
    model.learn(steps, reset_num_timesteps=False)
    profiler.disable()
    total = (time.process_time() - start) * 1e3 / steps
    stats = pstats.Stats(profiler).stats  # {(file, line, name): (cc, nc, tt, ct, callers)}
    rows = []
    for label, names, path in PARTS:
        ct = sum(
            value[3]
            for (file, _, name), value in stats.items()
            if name in names and file.replace(os.sep, "/").endswith(path)
        )
        rows.append((label, ct * 1e3 / steps))
    # What the update spends outside the rows under it: forward passes, losses, soft updates.
    update, *inside = (ms for label, ms in rows[:4])
    rows.insert(4, ("  forward passes and the rest", update - sum(inside)))
    return total, rows


def _networks(model: PaperDDPG) -> tuple[th.nn.Module, ...]:
    return (model.actor, model.critic, model.actor_target, model.critic_target)


def channels_last(model: PaperDDPG) -> PaperDDPG:
    for net in _networks(model):
        net.to(memory_format=th.channels_last)
    return model


def compile_cnn(model: PaperDDPG) -> PaperDDPG:
    for net in _networks(model):
        net.features_extractor.cnn = th.compile(net.features_extractor.cnn)
    return model


def update_variants(
    env_id: str, warmup: int, rounds: int, compile_: bool
) -> list[tuple[str, float, float]]:
    """[(variant, CPU ms per update, ratio to the model as it is)]."""
    variants = {
        "as it is": lambda m: m,
        "channels_last": channels_last,
    }
    if compile_:
        variants["torch.compile of the conv stacks"] = compile_cnn
    models = {
        name: change(make(env_id, "PaperCnnPolicy", warmup, 0)) for name, change in variants.items()
    }
    shared = models["as it is"].replay_buffer
    for model in models.values():
        model.replay_buffer = shared
        model.train(3, model.batch_size)  # warm-up (and compilation)
    times: dict[str, list[float]] = {name: [] for name in models}
    for round_ in range(rounds):
        order = list(models) if round_ % 2 == 0 else list(models)[::-1]  # load drift cancels
        for name in order:
            model = models[name]
            start = time.process_time()
            model.train(10, model.batch_size)
            times[name].append((time.process_time() - start) * 1e3 / 10)
    base = statistics.median(times["as it is"])
    for model in models.values():
        model.env.close()
    return [(name, statistics.median(t), statistics.median(t) / base) for name, t in times.items()]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--id", default="ddpg_envs/CartpoleBalancePixels-v0")
    parser.add_argument("--lowdim-id", default="ddpg_envs/CartpoleBalance-v0")
    parser.add_argument("--steps", type=int, default=200, help="timed steps per run")
    parser.add_argument("--warmup", type=int, default=300, help="learning_starts")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (0: leave as is)")
    parser.add_argument("--variants", action="store_true", help="time changed conv stacks")
    parser.add_argument("--compile", action="store_true", help="with --variants: torch.compile")
    parser.add_argument("--rounds", type=int, default=8, help="with --variants")
    args = parser.parse_args()
    if args.threads > 0:
        th.set_num_threads(args.threads)

    lowdim = make(args.lowdim_id, "PaperMlpPolicy", args.warmup, seed=0)
    lowdim_cpu, lowdim_wall = rate(lowdim, args.steps)
    pixels = make(args.id, "PaperCnnPolicy", args.warmup, seed=0)
    pixel_cpu, pixel_wall = rate(pixels, args.steps)
    total, rows = breakdown(pixels, args.steps)

    print(
        f"## Pixel training: {args.id}, PaperCnnPolicy, batch {pixels.batch_size}, one gradient "
        "step per env step\n\n"
        f"torch {th.__version__}, {th.get_num_threads()} thread(s), "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, load average "
        f"{os.getloadavg()[0]:.1f}; {args.steps} timed steps after {args.warmup} warm-up steps\n"
    )
    print("| model | env steps/s, CPU time | env steps/s, wall |")
    print("|---|---:|---:|")
    print(f"| {args.id}, PaperCnnPolicy (batch 16) | {pixel_cpu:.1f} | {pixel_wall:.1f} |")
    print(
        f"| {args.lowdim_id}, PaperMlpPolicy (batch {lowdim.batch_size}) | {lowdim_cpu:.1f} "
        f"| {lowdim_wall:.1f} |"
    )
    print(f"\nUnder cProfile ({total:.1f} CPU ms per env step in all):\n")
    print("| part | CPU ms per env step | share |")
    print("|---|---:|---:|")
    for label, ms in rows:
        print(f"| {label} | {ms:.2f} | {100 * ms / total:.0f}% |")
    pixels.env.close()
    lowdim.env.close()
    if args.variants:
        print(f"\nOne update at batch 16, CPU time, medians of {args.rounds} rounds of 10:\n")
        print("| variant | CPU ms per update | ratio |")
        print("|---|---:|---:|")
        for name, ms, ratio in update_variants(args.id, args.warmup, args.rounds, args.compile):
            print(f"| {name} | {ms:.1f} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
