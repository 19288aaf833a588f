"""Training throughput against the compute floor: stock SB3 DDPG, ``PaperDDPG``'s ``nn.Module``
path and fast path, K seeds in one process (``MultiSeedDDPG``), and pixel-buffer memory.

The floor. One update of DDPG (TD target through both target networks, critic forward and
backward, actor forward and backward through the critic) is a fixed list of matrix products
given the network shapes (:func:`update_gemms`). Their FLOPs (2 m k n each) over this
machine's rate at those very shapes and layouts, measured in the same run with each product
repeated on warm caches (:func:`measure_floor`), is the time an update cannot go below on one
core; 1 / that time is the floor in env steps per second (one update per env step). Every row
is given as a fraction of it. The floor leaves out what is not a matrix product: Adam and the
soft update, which stream every parameter and its optimizer state through memory, batch norm,
and the env itself.

Rows: both algorithms train the same networks on the same env with the same batch size, tau,
noise and one gradient step per env step, timed in short interleaved rounds within one process,
in alternating order (ABBA...). Two clocks: the process's CPU time (``time.process_time``;
with one torch thread it counts this process's work only, so it is robust to other load on a
shared machine) and wall time. Medians over rounds; a speedup is the median of the per-round
ratios against the row it names.

- stock SB3 DDPG, ``MlpPolicy`` 400-300 (no batch norm: SB3's policy has none), and
  ``PaperDDPG`` with ``batch_norm=False`` on both of its paths (the same networks);
- stock SB3 DDPG training ``PaperMlpPolicy`` (the paper's batch-norm networks) with SB3's loop
  and SB3's default (for-loop) Adam: the same work as the next rows, done the stock way;
- ``PaperDDPG(fast_update=False)``: its ``nn.Module`` path (fused Adam, one soft update call);
- ``PaperDDPG``: the fast path (``ddpg_sb3.stacked``, bitwise the same training);
- with ``--compile``: the fast path with ``torch.compile`` of its gradient step (not shipped:
  it does not pay on a CPU, see ``benchmarks/results/train_throughput.md``); skipped when
  compiling fails;
- ``MultiSeedDDPG`` with K = 1 and K = ``--seeds`` agents, per seed (K env steps per step).

``--profile`` first prints where an update's time goes (torch profiler, per operator class).

Usage::

    python benchmarks/train_throughput.py            # Pendulum-v1, 8 rounds of 200 steps
    python benchmarks/train_throughput.py --rounds 4 --steps 400 --profile --compile
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import DDPG
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.noise import ActionNoise
from torch.nn import functional as F

from ddpg_sb3 import PaperDDPG, PaperMlpPolicy, PixelReplayBuffer, paper, paper_action_noise
from ddpg_sb3.multiseed import MultiSeedDDPG

# The floor ---------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Gemm:
    """One matrix product of an update: (m x k) @ (k x n), ``count`` times, in the layout
    autograd uses (``"x @ W.T"`` forward, ``"g @ W"`` input gradient, ``"g.T @ x"`` weight
    gradient)."""

    what: str
    m: int
    k: int
    n: int
    count: int
    layout: str

    @property
    def flops(self) -> int:
        return 2 * self.m * self.k * self.n * self.count


def update_gemms(
    obs_dim: int, action_dim: int, hidden: tuple[int, ...], batch: int, action_layer: int = 1
) -> list[Gemm]:
    """The matrix products of one DDPG update of the paper's networks (actor obs -> hidden ->
    action; critic obs -> hidden[:action_layer], then the action joins), as autograd runs them:
    no input gradient into the observations, none into the critic's state layers or weights in
    the actor loss."""
    actor = list(zip((obs_dim, *hidden), (*hidden, action_dim), strict=True))
    sizes = (obs_dim, *hidden)
    critic = []
    for i, out in enumerate((*hidden, 1)):
        fan_in = sizes[i] + (action_dim if i == action_layer else 0)
        critic.append((fan_in, out))
    gemms: list[Gemm] = []

    def forward(layers: list[tuple[int, int]], what: str, count: int) -> None:
        for i, (fan_in, out) in enumerate(layers):
            gemms.append(Gemm(f"{what} layer {i}", batch, fan_in, out, count, "x @ W.T"))

    def weight_grads(layers: list[tuple[int, int]], what: str) -> None:
        for i, (fan_in, out) in enumerate(layers):
            gemms.append(Gemm(f"{what} layer {i} dW", out, batch, fan_in, 1, "g.T @ x"))

    def input_grads(layers: list[tuple[int, int]], what: str) -> None:
        for i, (fan_in, out) in enumerate(layers):
            gemms.append(Gemm(f"{what} layer {i} dX", batch, out, fan_in, 1, "g @ W"))

    forward(actor, "actor fwd (target on s', online on s)", 2)
    forward(critic, "critic fwd (target, loss, actor loss)", 3)
    weight_grads(critic, "critic loss")
    input_grads(critic[1:], "critic loss")
    input_grads(critic[action_layer:], "actor loss through the critic")
    weight_grads(actor, "actor loss")
    input_grads(actor[1:], "actor loss")
    return gemms


def _gemm_call(gemm: Gemm) -> Callable[[], th.Tensor]:
    if gemm.layout == "x @ W.T":
        x, w = th.randn(gemm.m, gemm.k), th.randn(gemm.n, gemm.k)
        return lambda: F.linear(x, w)
    if gemm.layout == "g @ W":
        g, w = th.randn(gemm.m, gemm.k), th.randn(gemm.k, gemm.n)
        return lambda: g.mm(w)
    g, x = th.randn(gemm.k, gemm.m), th.randn(gemm.k, gemm.n)
    return lambda: g.t().mm(x)


def measure_floor(gemms: list[Gemm], repeats: int = 200) -> float:
    """Seconds of CPU time per update for its matrix products alone, each product timed on its
    own in a warm loop (its operands in cache): the best case of every one."""
    total = 0.0
    for gemm in gemms:
        call = _gemm_call(gemm)
        for _ in range(20):
            call()
        start = time.process_time()
        for _ in range(repeats):
            call()
        total += (time.process_time() - start) / repeats * gemm.count
    return total


# Rows -----------------------------------------------------------------------------------------


@dataclasses.dataclass
class Variant:
    """A row: a model to train in rounds, and how many env steps of one seed a step is."""

    name: str
    make: Callable[[], Any]
    seeds: int = 1
    baseline: str | None = None


def _variants(
    env_id: str, batch_size: int, warmup: int, seeds: int, compile_update: bool
) -> list[Variant]:
    n_actions = int(np.prod(gym.make(env_id).action_space.shape))
    common = dict(
        buffer_size=100_000,
        learning_starts=warmup,
        batch_size=batch_size,
        tau=paper.TAU,
        gamma=paper.GAMMA,
        seed=0,
    )
    paper_common = dict(common, warmup="uniform")  # SB3's warm-up, as the stock rows
    # The paper's batch norm, which PaperMlpPolicy no longer has by default, in every row that
    # does not say otherwise: the rows compare the same networks as before.
    bn = dict(batch_norm=True)

    def noise() -> ActionNoise:  # one process per model
        return paper_action_noise(n_actions)

    def compiled() -> PaperDDPG:
        model = PaperDDPG(
            "PaperMlpPolicy", env_id, action_noise=noise(), policy_kwargs=bn, **paper_common
        )
        model._stacked.step = th.compile(model._stacked.step, dynamic=False)  # type: ignore[union-attr]
        return model

    def trainer(k: int) -> MultiSeedDDPG:
        kwargs = dict(paper_common, policy_kwargs=bn)
        del kwargs["seed"]
        return MultiSeedDDPG.make(env_id, list(range(k)), **kwargs)

    stock_bn = "SB3 DDPG loop + PaperMlpPolicy (BN), for-loop Adam"
    stock = "SB3 DDPG, MlpPolicy 400-300 (no BN)"
    rows = [
        Variant(
            stock,
            lambda: DDPG(
                "MlpPolicy",
                env_id,
                learning_rate=paper.CRITIC_LEARNING_RATE,
                policy_kwargs=dict(net_arch=list(paper.HIDDEN_SIZES)),
                action_noise=noise(),
                **common,
            ),
        ),
        Variant(
            "PaperDDPG, batch_norm=False, nn.Module path",
            lambda: PaperDDPG(
                "PaperMlpPolicy",
                env_id,
                policy_kwargs=dict(batch_norm=False),
                action_noise=noise(),
                fast_update=False,
                **paper_common,
            ),
            baseline=stock,
        ),
        Variant(
            "PaperDDPG, batch_norm=False, fast path",
            lambda: PaperDDPG(
                "PaperMlpPolicy",
                env_id,
                policy_kwargs=dict(batch_norm=False),
                action_noise=noise(),
                **paper_common,
            ),
            baseline=stock,
        ),
        Variant(
            stock_bn,
            lambda: DDPG(
                PaperMlpPolicy,
                env_id,
                learning_rate=paper.CRITIC_LEARNING_RATE,
                policy_kwargs=dict(bn, optimizer_kwargs=dict(fused=False)),
                action_noise=noise(),
                **common,
            ),
        ),
        Variant(
            "PaperDDPG, nn.Module path (fast_update=False)",
            lambda: PaperDDPG(
                "PaperMlpPolicy",
                env_id,
                action_noise=noise(),
                fast_update=False,
                policy_kwargs=bn,
                **paper_common,
            ),
            baseline=stock_bn,
        ),
        Variant(
            "PaperDDPG, fast path",
            lambda: PaperDDPG(
                "PaperMlpPolicy", env_id, action_noise=noise(), policy_kwargs=bn, **paper_common
            ),
            baseline=stock_bn,
        ),
    ]
    if compile_update:
        rows.append(
            Variant("PaperDDPG, fast path + torch.compile (not shipped)", compiled, 1, stock_bn)
        )
    rows.append(Variant("MultiSeedDDPG, K=1", lambda: trainer(1), 1, stock_bn))
    rows.append(
        Variant(f"MultiSeedDDPG, K={seeds}, per seed", lambda: trainer(seeds), seeds, stock_bn)
    )
    return rows


def measure_throughput(
    variants: list[Variant], steps: int, rounds: int, warmup: int, floor_gemms: list[Gemm]
) -> tuple[dict[str, dict[str, list[float]]], list[float]]:
    """Env steps per second per seed of every variant, per round, by CPU time (``"cpu"``) and
    wall time (``"wall"``); and the floor (update seconds) measured in each round."""
    models: dict[str, Any] = {}
    for variant in variants:
        try:
            model = variant.make()
            model.learn(warmup + 200)  # past learning_starts, kernels (and compiles) warm
        except Exception as error:  # torch.compile without a working C++ compiler
            print(f"skipped {variant.name}: {type(error).__name__}: {error}")
            continue
        models[variant.name] = model
    seeds = {v.name: v.seeds for v in variants}
    results: dict[str, dict[str, list[float]]] = {name: {"cpu": [], "wall": []} for name in models}
    floors = []
    for round_ in range(rounds):
        floors.append(measure_floor(floor_gemms))
        # Alternate the order (ABBA...) so that a drift in machine load cancels out.
        order = list(models) if round_ % 2 == 0 else list(models)[::-1]
        for name in order:
            wall, cpu = time.perf_counter(), time.process_time()
            models[name].learn(steps, reset_num_timesteps=False)
            per_seed = steps * seeds[name]
            results[name]["cpu"].append(per_seed / (time.process_time() - cpu))
            results[name]["wall"].append(per_seed / (time.perf_counter() - wall))
    return results, floors


# Profile ----------------------------------------------------------------------------------


_CLASSES = {
    "matrix products": ("aten::mm", "aten::addmm", "aten::bmm", "aten::baddbmm"),
    "Adam": ("aten::_fused_adam_", "aten::_foreach_add_"),
    "soft update": ("aten::lerp_", "aten::_foreach_lerp_", "aten::_foreach_copy_"),
    "batch norm": ("aten::native_batch_norm", "aten::native_batch_norm_backward"),
}


def profile_updates(
    env_id: str, warmup: int, seeds: int, updates: int = 100, repeats: int = 5
) -> None:
    """Where an update's time goes: CPU time per update of each operator class (torch
    profiler, self time), the rest of the aten operators, and the time outside them (Python,
    autograd bookkeeping, dispatch: the unprofiled update time minus the operators' time).
    Each number is the minimum over ``repeats`` passes, the paths alternating, so that other
    load on the machine inflates it least; the profiler's own cost per operator inflates the
    operators' times, so "outside operators" is a lower bound (0 where the two cross)."""
    from torch.profiler import ProfilerActivity, profile

    kwargs = dict(
        buffer_size=10_000,
        learning_starts=warmup,
        warmup="uniform",
        policy_kwargs=dict(batch_norm=True),  # the networks of the rows above
    )
    models = {
        "nn.Module path": PaperDDPG("PaperMlpPolicy", env_id, fast_update=False, **kwargs),
        "fast path": PaperDDPG("PaperMlpPolicy", env_id, **kwargs),
        f"MultiSeedDDPG K={seeds}": MultiSeedDDPG.make(env_id, list(range(seeds)), **kwargs),
    }

    def train(model: Any) -> None:
        for _ in range(updates):
            model.train(1) if isinstance(model, MultiSeedDDPG) else model.train(1, model.batch_size)

    unprofiled: dict[str, list[float]] = {name: [] for name in models}
    profiled: dict[str, list[list[float]]] = {name: [] for name in models}
    for model in models.values():
        model.learn(warmup + 50)
    for _ in range(repeats):
        for name, model in models.items():
            start = time.process_time()
            train(model)
            unprofiled[name].append((time.process_time() - start) / updates * 1e3)
            with profile(activities=[ProfilerActivity.CPU]) as prof:
                train(model)
            by_op = {e.key: e.self_cpu_time_total / 1e3 / updates for e in prof.key_averages()}
            cells = [sum(by_op.get(op, 0.0) for op in ops) for ops in _CLASSES.values()]
            aten = sum(v for k, v in by_op.items() if k.startswith("aten::"))
            profiled[name].append([*cells, aten - sum(cells), aten])
    print(
        f"\n## Where an update's time goes ({env_id}, ms of CPU time per update, torch "
        f"profiler, minimum of {repeats} passes of {updates} updates)\n"
    )
    print(
        "| path | update, unprofiled | "
        + " | ".join(_CLASSES)
        + " | other operators | outside operators |"
    )
    print("|---|" + "---|" * (len(_CLASSES) + 3))
    for name in models:
        best = [min(column) for column in zip(*profiled[name], strict=True)]
        total = min(unprofiled[name])
        outside = max(total - best[-1], 0.0)
        print(
            f"| {name} | {total:.2f} | "
            + " | ".join(f"{c:.2f}" for c in best[:-1])
            + f" | {outside:.2f} |"
        )
    profile_rollouts(env_id, seeds)


def profile_rollouts(env_id: str, seeds: int, steps: int = 1000) -> None:
    """The rest of an env step: CPU time per env step without updates (the policy acts from
    the first step, ``learning_starts`` never reached), SB3's rollout loop against the lockstep
    trainer's."""
    kwargs = dict(
        buffer_size=10_000,
        learning_starts=10**9,
        warmup="policy",
        policy_kwargs=dict(batch_norm=True),  # the networks of the rows above
    )
    models = {
        "PaperDDPG nn.Module path (SB3's collect_rollouts, predict)": PaperDDPG(
            "PaperMlpPolicy", env_id, fast_update=False, **kwargs
        ),
        "PaperDDPG fast path (SB3's collect_rollouts, stacked act)": PaperDDPG(
            "PaperMlpPolicy", env_id, **kwargs
        ),
        "MultiSeedDDPG K=1 (its own loop)": MultiSeedDDPG.make(env_id, [0], **kwargs),
        f"MultiSeedDDPG K={seeds}, per seed": MultiSeedDDPG.make(
            env_id, list(range(seeds)), **kwargs
        ),
    }
    print(f"\n| rollout without updates ({env_id}) | ms of CPU time per env step per seed |")
    print("|---|---|")
    for name, model in models.items():
        model.learn(100)
        k = model.k if isinstance(model, MultiSeedDDPG) else 1
        start = time.process_time()
        model.learn(steps, reset_num_timesteps=False)
        print(f"| {name} | {(time.process_time() - start) / steps / k * 1e3:.3f} |")


# Pixel replay memory ------------------------------------------------------------------------


def _record_pixel_stream(buffer: ReplayBuffer, n_steps: int, episode_length: int) -> None:
    rng = np.random.default_rng(0)
    shape = buffer.obs_shape
    obs = rng.integers(0, 256, (1, *shape), dtype=np.uint8)
    for t in range(1, n_steps + 1):
        next_obs = rng.integers(0, 256, (1, *shape), dtype=np.uint8)
        truncated = t % episode_length == 0
        info = [{"TimeLimit.truncated": truncated}]
        buffer.add(
            obs,
            next_obs,
            np.zeros((1, buffer.action_dim)),
            np.zeros(1),
            np.array([truncated]),
            info,
        )
        obs = rng.integers(0, 256, (1, *shape), dtype=np.uint8) if truncated else next_obs


def pixel_memory(
    obs_shape: tuple[int, ...], action_dim: int, episode_length: int, n_steps: int
) -> list[tuple[str, float]]:
    """Bytes per transition of SB3's buffers and of PixelReplayBuffer after a recorded stream."""
    obs_space = gym.spaces.Box(0, 255, obs_shape, np.uint8)
    action_space = gym.spaces.Box(-1.0, 1.0, (action_dim,), np.float32)
    naive = ReplayBuffer(n_steps, obs_space, action_space, device="cpu")
    naive_bytes = sum(
        a.nbytes
        for a in (naive.observations, naive.next_observations, naive.actions, naive.rewards)
    ) + sum(a.nbytes for a in (naive.dones, naive.timeouts))
    sb3_opt = ReplayBuffer(
        n_steps,
        obs_space,
        action_space,
        optimize_memory_usage=True,
        handle_timeout_termination=False,
    )
    opt_bytes = sum(
        a.nbytes for a in (sb3_opt.observations, sb3_opt.actions, sb3_opt.rewards, sb3_opt.dones)
    )
    # Uncompressed: these frames are random noise, which no codec shrinks; the compressed
    # buffer on real frames is measured by benchmarks/pixel_replay.py.
    pixel = PixelReplayBuffer(n_steps, obs_space, action_space, device="cpu", compression=None)
    _record_pixel_stream(pixel, n_steps, episode_length)
    return [
        ("SB3 ReplayBuffer (obs + next_obs)", naive_bytes / n_steps),
        ("SB3 ReplayBuffer, optimize_memory_usage (loses truncations)", opt_bytes / n_steps),
        (
            f"PixelReplayBuffer, compression=None, {episode_length}-step episodes (measured)",
            pixel.bytes_per_transition(),
        ),
    ]


# Report ------------------------------------------------------------------------------------


def _print_floor(gemms: list[Gemm], floors: list[float]) -> float:
    flops = sum(g.flops for g in gemms)
    floor = statistics.median(floors)
    print(
        f"One update: {len(gemms)} kinds of matrix products, {sum(g.count for g in gemms)} "
        f"in all, {flops / 1e6:.1f} MFLOP; measured one at a time on warm caches, they take "
        f"{floor * 1e3:.2f} ms ({flops / floor / 1e9:.0f} GFLOP/s; median of "
        f"{len(floors)} rounds, {min(floors) * 1e3:.2f}-{max(floors) * 1e3:.2f} ms): "
        f"**floor {1 / floor:.0f} updates (env steps) per second**.\n"
    )
    print("| product | m x k x n | count | layout | MFLOP |")
    print("|---|---|---|---|---|")
    for g in gemms:
        print(
            f"| {g.what} | {g.m} x {g.k} x {g.n} | {g.count} | {g.layout} | {g.flops / 1e6:.2f} |"
        )
    print()
    return floor


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="Pendulum-v1")
    parser.add_argument("--steps", type=int, default=200, help="timed env steps per round")
    parser.add_argument("--rounds", type=int, default=8)
    parser.add_argument("--batch-size", type=int, default=paper.BATCH_SIZE)
    parser.add_argument("--warmup", type=int, default=300, help="learning_starts of every variant")
    parser.add_argument("--seeds", type=int, default=5, help="K of the multi-seed row")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (0: leave as is)")
    parser.add_argument("--episode-length", type=int, default=1000, help="for the pixel buffer")
    parser.add_argument("--compile", action="store_true", help="add the torch.compile row")
    parser.add_argument("--profile", action="store_true", help="print the update's time split")
    args = parser.parse_args()
    if args.threads > 0:
        th.set_num_threads(args.threads)
    # Process-wide: PaperDDPG turns it on at its first update anyway; on from the start, every
    # variant (stock ones too) runs under the same floating-point mode.
    th.set_flush_denormal(True)
    load_before = os.getloadavg()

    env = gym.make(args.env)
    obs_dim = int(np.prod(env.observation_space.shape))
    action_dim = int(np.prod(env.action_space.shape))
    gemms = update_gemms(obs_dim, action_dim, paper.HIDDEN_SIZES, args.batch_size)
    if args.profile:
        profile_updates(args.env, args.warmup, args.seeds)

    variants = _variants(args.env, args.batch_size, args.warmup, args.seeds, args.compile)
    results, floors = measure_throughput(variants, args.steps, args.rounds, args.warmup, gemms)
    load_after = os.getloadavg()

    print(
        f"\n## Training throughput: {args.env}, batch {args.batch_size}, "
        "1 gradient step per env step\n\n"
        f"torch {th.__version__}, {th.get_num_threads()} thread(s), "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"{args.rounds} interleaved rounds of {args.steps} steps, medians, denormals flushed "
        f"to zero for every variant; load average {load_before[0]:.1f} before, "
        f"{load_after[0]:.1f} after\n"
    )
    floor = _print_floor(gemms, floors)
    baselines = {v.name: v.baseline for v in variants}
    print(
        "| variant | env steps/s per seed, CPU time | of the floor | speedup, CPU time "
        "| env steps/s per seed, wall | speedup, wall (per round) |"
    )
    print("|---|---|---|---|---|---|")
    for name, clocks in results.items():
        cells = [name]
        for clock in ("cpu", "wall"):
            rates = clocks[clock]
            cells.append(f"{statistics.median(rates):.0f}")
            if clock == "cpu":
                cells.append(f"{statistics.median(rates) * floor:.0%}")
            baseline = baselines[name]
            if baseline in results:
                ratios = [a / b for a, b in zip(rates, results[baseline][clock], strict=True)]
                speedup = f"{statistics.median(ratios):.2f}x"
                if clock == "wall":
                    speedup += " (" + ", ".join(f"{r:.2f}" for r in ratios) + ")"
            else:
                speedup = "baseline"
            cells.append(speedup)
        print("| " + " | ".join(cells) + " |")

    k_name = f"MultiSeedDDPG, K={args.seeds}, per seed"
    if k_name in results:
        print(
            f"\nK={args.seeds} seeds in one process: time of one lockstep step (all "
            f"{args.seeds} seeds) against one seed's step (median of per-round ratios):"
        )
        for single in (
            "PaperDDPG, fast path",
            "PaperDDPG, nn.Module path (fast_update=False)",
            "MultiSeedDDPG, K=1",
        ):
            if single not in results:
                continue
            cells = []
            for clock in ("wall", "cpu"):
                ratios = [
                    args.seeds * b / a
                    for a, b in zip(results[k_name][clock], results[single][clock], strict=True)
                ]
                cells.append(f"{statistics.median(ratios):.2f}x by {clock} time")
            print(f"- against '{single}': " + ", ".join(cells))

    obs_shape = (9, 64, 64)
    rows = pixel_memory(obs_shape, action_dim=6, episode_length=args.episode_length, n_steps=3_000)
    print(f"\n## Replay memory per transition: {obs_shape} uint8 observations, 6-dim actions\n")
    print("| buffer | bytes / transition | 1e6 transitions |")
    print("|---|---|---|")
    for name, per in rows:
        print(f"| {name} | {per:,.0f} | {per * 1e6 / 1e9:.1f} GB |")
    print(
        "\nCompressed (the pixel default, zstd) on each pixel id's rendered frames: "
        "benchmarks/pixel_replay.py."
    )


if __name__ == "__main__":
    main()
