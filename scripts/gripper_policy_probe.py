"""What a policy does with the box on the gripper tasks (``Gripper-v0``, ``GripperRandom-v0``,
``GripperGoal-v0``): a harness run folder's latest checkpoint, or the passive arm (``--zero``:
every action 0, the arm falling under gravity).

Runs ``--episodes`` deterministic episodes seeded ``eval_seed + i`` (the harness seeds its
evaluation env once, so only the first is one of its evaluation episodes) and prints, per
episode: the return, the target, the box's start distance from it, the closest the box came,
how far the box moved and how high it was lifted, the mean ``reach`` and ``place`` reward terms
(``reach`` is 1 while the grasp site is at the box) and the mean absolute action::

    python scripts/gripper_policy_probe.py \\
        benchmarks/results/her/ddpg_paper/ddpg_envs-GripperGoal-v0/seed_0 --episodes 10 \\
        --out benchmarks/results/her/diagnostics/final_policy_ddpg_paper_seed0.csv
    python scripts/gripper_policy_probe.py --zero --env ddpg_envs/Gripper-v0 --eval-seed 1000

HER models load with their env, so every model is loaded with one.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd
import torch as th
from rl_zoo3.utils import ALGOS

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_sb3.bench.store import RunStore
from ddpg_sb3.zoo.algos import register


def probe(env: gym.Env, act: Callable, eval_seed: int, episodes: int) -> pd.DataFrame:
    """One row per deterministic episode of ``act`` (observation -> action) on ``env``."""
    task, physics = env.unwrapped.task, env.unwrapped.physics
    rows = []
    for episode in range(episodes):
        obs, _ = env.reset(seed=eval_seed + episode)
        start, goal = np.array(task.object_position(physics)), task.target_position(physics)
        closest, moved, lift, total = np.inf, 0.0, 0.0, 0.0
        reach, place, actions, done = [], [], [], False
        while not done:
            action = act(obs)
            obs, reward, terminated, truncated, info = env.step(action)
            done = terminated or truncated
            box = np.array(task.object_position(physics))
            closest = min(closest, float(np.linalg.norm(box - goal)))
            moved = max(moved, float(np.linalg.norm(box - start)))
            lift = max(lift, float(box[1] - start[1]))
            total += float(reward)
            reach.append(info["reach"])
            place.append(info["place"])
            actions.append(float(np.abs(action).mean()))
        rows.append(
            {
                "episode": episode,
                "return": total,
                "goal_x": goal[0],
                "goal_z": goal[1],
                "start_distance": float(np.linalg.norm(start - goal)),
                "closest_distance": closest,
                "object_moved": moved,
                "object_lift": lift,
                "mean_reach": float(np.mean(reach)),
                "mean_place": float(np.mean(place)),
                "mean_abs_action": float(np.mean(actions)),
            }
        )
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, nargs="?", help="a harness run folder")
    parser.add_argument("--zero", action="store_true", help="the passive arm instead of a run")
    parser.add_argument("--env", help="env id (with --zero)")
    parser.add_argument("--eval-seed", type=int, help="first episode's seed (with --zero)")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--out", type=Path, help="a CSV file for the table")
    args = parser.parse_args()
    th.set_num_threads(1)
    if args.zero == (args.folder is not None):
        parser.error("give a run folder or --zero, not both")
    if args.zero:
        if args.env is None or args.eval_seed is None:
            parser.error("--zero needs --env and --eval-seed")
        env = gym.make(args.env)
        table = probe(
            env, lambda obs: np.zeros(env.action_space.shape), args.eval_seed, args.episodes
        )
    else:
        store = RunStore(args.folder)
        checkpoint = store.latest_checkpoint()
        if checkpoint is None:
            raise SystemExit(f"{args.folder}: no checkpoint (they stay on the machine that ran it)")
        config = store.config()["config"]
        env = gym.make(config["env_id"], **config["hyperparams"].get("env_kwargs", {}))
        register()  # ddpg_paper in rl_zoo3's ALGOS
        model = ALGOS[config["algo"]].load(checkpoint.model, env=env, device="cpu")
        table = probe(
            env,
            lambda obs: model.predict(obs, deterministic=True)[0],
            config["eval_seed"],
            args.episodes,
        )
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        table.to_csv(args.out, index=False, float_format="%.3f")
    print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))


if __name__ == "__main__":
    main()
