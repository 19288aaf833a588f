"""Env steps per second and per-step overhead over raw MuJoCo physics, for every MuJoCo id.

For each registered MuJoCo id, over the same seeded trajectory of uniform random actions:

* the unwrapped env's ``step`` (action check, control, physics, observation, reward);
* the same env made with ``gym.make`` (adds gymnasium's TimeLimit and order checks);
* raw ``mujoco.mj_step(model, data, n_substeps)`` from the exact state that each env step
  started from (recorded with ``mj_getState``), so contacts and falls cost the same in both.

Every call is timed on its own (resets are excluded); the per-step overhead is env step time
minus raw physics time. Figures are medians over repeats, which are interleaved so that machine
noise hits all three alike. Prints a markdown table (the format of BENCHMARKS.md)::

    python benchmarks/env_throughput.py [--steps 2000] [--repeats 5] [--ids ID ...]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import ddpg_envs
from ddpg_envs.mujoco import mujoco

STATE = mujoco.mjtState.mjSTATE_INTEGRATION  # everything mj_step reads


def time_env_steps(env: gym.Env, actions: np.ndarray, seed: int, record: list | None = None):
    """Mean seconds per ``step`` call; optionally records the state before each step."""
    env.reset(seed=seed)
    physics = env.unwrapped.physics
    size = mujoco.mj_stateSize(physics.model, STATE)
    clock, step, total = time.perf_counter, env.step, 0.0
    for action in actions:
        if record is not None:
            state = np.empty(size)
            mujoco.mj_getState(physics.model, physics.data, state, STATE)
            record.append(state)
        start = clock()
        _, _, terminated, truncated, _ = step(action)
        total += clock() - start
        if terminated or truncated:
            env.reset()
    return total / len(actions)


def time_raw_steps(model: mujoco.MjModel, states: list[np.ndarray], n_substeps: int) -> float:
    """Mean seconds per ``mj_step(model, data, n_substeps)`` from each recorded state."""
    data = mujoco.MjData(model)
    clock, mj_step, total = time.perf_counter, mujoco.mj_step, 0.0
    for state in states:
        mujoco.mj_setState(model, data, state, STATE)
        start = clock()
        mj_step(model, data, n_substeps)
        total += clock() - start
    return total / len(states)


def measure(env_id: str, steps: int, repeats: int) -> dict[str, float]:
    wrapped = gym.make(env_id)
    env = wrapped.unwrapped
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(steps, *env.action_space.shape)).astype(np.float32)
    states: list[np.ndarray] = []
    time_env_steps(env, actions, seed=0, record=states)  # also warms up caches
    env_times, wrapped_times, raw_times = [], [], []
    for _ in range(repeats):
        env_times.append(time_env_steps(env, actions, seed=0))
        wrapped_times.append(time_env_steps(wrapped, actions, seed=0))
        raw_times.append(time_raw_steps(env.physics.model, states, env.n_substeps))
    n_substeps = env.n_substeps
    wrapped.close()
    env_t, wrapped_t, raw_t = (statistics.median(t) for t in (env_times, wrapped_times, raw_times))
    return {
        "substeps": n_substeps,
        "steps_per_s": 1.0 / env_t,
        "wrapped_steps_per_s": 1.0 / wrapped_t,
        "raw_us": raw_t * 1e6,
        "overhead_us": (env_t - raw_t) * 1e6,
        "wrapped_overhead_us": (wrapped_t - raw_t) * 1e6,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per timed block")
    parser.add_argument("--repeats", type=int, default=5, help="timed blocks per id")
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
