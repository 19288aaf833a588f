"""Throughput of the PyBullet Jenga env: steps/s, overhead over raw physics, and render rate.

Run: ``.venv/bin/python benchmarks/jenga_throughput.py [--steps N] [--frames N] [--repeats R]``

Measures, on one core in this process:

* ``Jenga-v0`` (torque control, the paper's task) env steps per second with uniform random
  actions, and the env's *per-step overhead* over raw ``stepSimulation``: the time of a whole
  ``env.step`` minus the time spent inside its ``stepSimulation`` call (one call runs the 4
  substeps, see ``BulletSim``), timed in place on the same trajectory since physics cost depends
  on contacts, minus the cost of the timer itself. Also the ``ee_delta`` mode, whose inverse
  kinematics is extra. For reference, the raw physics of the same random torques run as 4
  ``stepSimulation`` calls with the torque re-sent before each, nothing read.
* simulated seconds per wall second, beside panda-gym's ``PandaPush-v3`` if it is installed
  (panda-gym is not a dependency of this package).
* ``rgb_array`` frames per second at 64x64 (CPU TinyRenderer), beside panda-gym's.

Episodes are reset when they end; the reset time is excluded. The best of ``--repeats`` runs
is reported (the machine is shared: the minimum is the least disturbed measurement). Prints a
markdown table.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable
from importlib.metadata import version

import gymnasium as gym
import numpy as np
import pybullet as p

import ddpg_envs  # noqa: F401 - registers the ids
from ddpg_envs.bullet.jenga import JengaEnv


def _timer_cost() -> float:
    """Seconds one ``perf_counter`` pair costs (subtracted from the overhead)."""
    n = 100_000
    t0 = time.perf_counter()
    for _ in range(n):
        time.perf_counter()
        time.perf_counter()
    return (time.perf_counter() - t0) / n


def bench_jenga(control_mode: str, steps: int) -> dict[str, float]:
    """Env step time and the stepSimulation time inside it, per env step."""
    env = JengaEnv(control_mode=control_mode)
    client = env.sim.client
    physics = [0.0]

    def timed_step() -> None:  # replaces BulletSim.step on this instance only
        t = time.perf_counter()
        p.stepSimulation(physicsClientId=client)
        physics[0] += time.perf_counter() - t

    env.sim.step = timed_step
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, *env.action_space.shape)).astype(np.float32)
    env.reset(seed=0)
    total = 0.0
    for a in actions:
        t = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(a)
        total += time.perf_counter() - t
        if terminated or truncated:
            env.reset()
    timer = _timer_cost()  # one timer pair per step, counted as physics above
    out = {
        "step_us": total / steps * 1e6,
        "physics_us": (physics[0] - timer * steps) / steps * 1e6,
        "overhead_us": (total - physics[0]) / steps * 1e6 + timer * 1e6,
        "control_dt": env.control_dt,
    }
    env.close()
    return out


def bench_raw_physics(steps: int) -> float:
    """Microseconds per env step of raw physics as 4 separate calls, torques re-sent, no reads."""
    env = JengaEnv(n_substeps=1)  # one physics step per stepSimulation call
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    torques = (rng.uniform(-1, 1, (steps, 7)) * env.robot.max_torque).tolist()
    body, joints, client = env.robot.body, list(range(7)), env.sim.client
    t0 = time.perf_counter()
    for tau in torques:
        for _ in range(4):
            p.setJointMotorControlArray(
                body, joints, p.TORQUE_CONTROL, forces=tau, physicsClientId=client
            )
            p.stepSimulation(physicsClientId=client)
    out = (time.perf_counter() - t0) / steps * 1e6
    env.close()
    return out


def bench_render(make: Callable[[], gym.Env], frames: int) -> float:
    env = make()
    env.reset(seed=0)
    env.render()  # the first frame builds the renderer's caches
    t0 = time.perf_counter()
    for _ in range(frames):
        frame = env.render()
    fps = frames / (time.perf_counter() - t0)
    assert frame.shape[:2] == (64, 64), frame.shape
    env.close()
    return fps


def bench_panda_gym(steps: int) -> dict[str, float] | None:
    try:
        import panda_gym  # noqa: F401
    except ImportError:
        return None
    env = gym.make("PandaPush-v3")
    env.reset(seed=0)
    env.action_space.seed(0)
    total = 0.0
    for _ in range(steps):
        a = env.action_space.sample()
        t = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(a)
        total += time.perf_counter() - t
        if terminated or truncated:
            env.reset()
    dt = env.unwrapped.sim.dt
    env.close()
    return {"step_us": total / steps * 1e6, "control_dt": dt}


def _make_panda_render() -> gym.Env:
    return gym.make("PandaPush-v3", render_mode="rgb_array", render_width=64, render_height=64)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    # Interleaved repeats: on a shared machine each round sees about the same load for every
    # measurement, so the ratios stay fair; the best round of each measurement is reported.
    have_panda = bench_panda_gym(10) is not None
    rounds = []
    for _ in range(args.repeats):
        r = {
            "torque": bench_jenga("torque", args.steps),
            "ee": bench_jenga("ee_delta", args.steps),
            "raw": bench_raw_physics(args.steps),
            "fps": bench_render(lambda: JengaEnv(render_mode="rgb_array"), args.frames),
        }
        if have_panda:
            r["panda"] = bench_panda_gym(args.steps)
            r["panda_fps"] = bench_render(_make_panda_render, args.frames)
        rounds.append(r)
    torque = min((r["torque"] for r in rounds), key=lambda m: m["overhead_us"])
    ee = min((r["ee"] for r in rounds), key=lambda m: m["overhead_us"])
    raw = min(r["raw"] for r in rounds)
    fps = max(r["fps"] for r in rounds)
    panda = min((r["panda"] for r in rounds), key=lambda m: m["step_us"]) if have_panda else None
    panda_fps = max(r["panda_fps"] for r in rounds) if have_panda else None

    print(
        f"{platform.machine()}, {os.cpu_count()} cores, pybullet {version('pybullet')}, "
        f"{args.steps} steps, best of {args.repeats}\n"
    )
    print("| measurement | value |")
    print("|---|---|")
    rows = [
        ("Jenga-v0 (torque) env steps/s", f"{1e6 / torque['step_us']:.0f}"),
        ("Jenga-v0 step time, us", f"{torque['step_us']:.1f}"),
        (
            "  of which stepSimulation (1 call, 4 substeps, same trajectory), us",
            f"{torque['physics_us']:.1f}",
        ),
        ("  env overhead per step, us (target <= 40)", f"{torque['overhead_us']:.1f}"),
        ("raw: 4 stepSimulation calls + torques, nothing read, us", f"{raw:.1f}"),
        (
            "Jenga-v0 simulated s per wall s",
            f"{torque['control_dt'] * 1e6 / torque['step_us']:.1f}",
        ),
        ("Jenga ee_delta env steps/s", f"{1e6 / ee['step_us']:.0f}"),
        ("  ee_delta overhead per step (incl. IK), us", f"{ee['overhead_us']:.1f}"),
        ("Jenga rgb_array 64x64 frames/s (TinyRenderer)", f"{fps:.0f}"),
    ]
    if panda is not None:
        rows += [
            ("panda-gym PandaPush-v3 env steps/s", f"{1e6 / panda['step_us']:.0f}"),
            (
                "panda-gym PandaPush-v3 simulated s per wall s",
                f"{panda['control_dt'] * 1e6 / panda['step_us']:.1f}",
            ),
            ("panda-gym PandaPush-v3 rgb_array 64x64 frames/s", f"{panda_fps:.0f}"),
        ]
    else:
        rows.append(("panda-gym", "not installed"))
    for name, value in rows:
        print(f"| {name} | {value} |")


if __name__ == "__main__":
    main()
