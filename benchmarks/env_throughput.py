"""Env steps per second and per-step overhead over raw MuJoCo physics, for every MuJoCo id.

For each registered MuJoCo id this measures, interleaved in one run so that machine noise hits
both alike:

* the unwrapped env's ``step`` (action check, control, physics, observation, reward);
* the same env made with ``gym.make`` (adds gymnasium's TimeLimit and order checks);
* raw ``mujoco.mj_step(model, data, nstep=n_substeps)`` on the env's own model.

Overhead = env step time - raw physics time for the same substeps. Times are medians over
blocks of steps. Prints a markdown table (the format of BENCHMARKS.md)::

    python benchmarks/env_throughput.py [--steps 2000] [--repeats 7] [--ids ID ...]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import ddpg_envs
from ddpg_envs.mujoco import mujoco


def time_env_steps(env: gym.Env, actions: np.ndarray) -> float:
    """Seconds per step over ``actions``, resetting when an episode ends."""
    step = env.step
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = step(action)
        if terminated or truncated:
            env.reset()
    return (time.perf_counter() - start) / len(actions)


def time_raw_steps(model: mujoco.MjModel, data: mujoco.MjData, n_substeps: int, n: int) -> float:
    mj_step = mujoco.mj_step
    start = time.perf_counter()
    for _ in range(n):
        mj_step(model, data, n_substeps)
    return (time.perf_counter() - start) / n


def measure(env_id: str, steps: int, repeats: int) -> dict[str, float]:
    wrapped = gym.make(env_id)
    env = gym.make(env_id).unwrapped
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(steps, *env.action_space.shape)).astype(np.float32)
    env.reset(seed=0)
    wrapped.reset(seed=0)
    physics = env.physics
    raw_data = mujoco.MjData(physics.model)
    raw_data.qpos[:] = physics.data.qpos
    time_env_steps(env, actions[: steps // 10])  # warm-up (first-step checks, caches)
    time_env_steps(wrapped, actions[: steps // 10])
    env_times, wrapped_times, raw_times = [], [], []
    for _ in range(repeats):
        env_times.append(time_env_steps(env, actions))
        wrapped_times.append(time_env_steps(wrapped, actions))
        mujoco.mj_resetData(physics.model, raw_data)
        raw_data.qpos[:] = physics.data.qpos
        raw_times.append(time_raw_steps(physics.model, raw_data, env.n_substeps, steps))
    env.close()
    wrapped.close()
    env_t, wrapped_t, raw_t = (statistics.median(t) for t in (env_times, wrapped_times, raw_times))
    return {
        "substeps": env.n_substeps,
        "steps_per_s": 1.0 / env_t,
        "wrapped_steps_per_s": 1.0 / wrapped_t,
        "raw_us": raw_t * 1e6,
        "overhead_us": (env_t - raw_t) * 1e6,
        "wrapped_overhead_us": (wrapped_t - raw_t) * 1e6,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per timed block")
    parser.add_argument("--repeats", type=int, default=7, help="timed blocks per id")
    parser.add_argument("--ids", nargs="*", default=ddpg_envs.env_ids(simulator="mujoco"))
    args = parser.parse_args()

    print(
        "| id | substeps | env steps/s | raw mj_step µs | overhead µs/step "
        "| gym.make steps/s | gym.make overhead µs/step |"
    )
    print("|---|---|---|---|---|---|---|")
    for env_id in args.ids:
        r = measure(env_id, args.steps, args.repeats)
        print(
            f"| {env_id} | {r['substeps']} | {r['steps_per_s']:,.0f} | {r['raw_us']:.1f} "
            f"| {r['overhead_us']:.1f} | {r['wrapped_steps_per_s']:,.0f} "
            f"| {r['wrapped_overhead_us']:.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
