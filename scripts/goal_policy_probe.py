"""What a trained goal-conditioned policy does with the object, from a harness run folder's latest
checkpoint (PaperDDPG with ``HerReplayBuffer`` on ``GripperGoal-v0``; HER models load with
their env).

Runs ``--episodes`` deterministic episodes from the run's evaluation seeds and prints,
per episode: the goal, the object's start, their distance, the closest the object came to the
goal, how far the object moved, the mean ``reach`` term (1 while the hand holds the object)
and the mean absolute action::

    python scripts/goal_policy_probe.py \\
        benchmarks/results/her/ddpg_paper/ddpg_envs-GripperGoal-v0/seed_0 --episodes 10 \\
        --out benchmarks/results/her/diagnostics/final_policy_ddpg_paper_seed0.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd
import torch as th

import ddpg_envs  # noqa: F401
from ddpg_sb3 import PaperDDPG
from ddpg_sb3.bench.store import RunStore


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="a harness run folder with a checkpoint")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--out", type=Path, help="a CSV file for the table")
    args = parser.parse_args()
    th.set_num_threads(1)
    checkpoint = RunStore(args.folder).latest_checkpoint()
    if checkpoint is None:
        raise SystemExit(f"{args.folder}: no checkpoint (they stay on the machine that ran it)")
    config = RunStore(args.folder).config()["config"]
    env = gym.make(config["env_id"], **config["hyperparams"].get("env_kwargs", {}))
    model = PaperDDPG.load(checkpoint.model, env=env, device="cpu")
    rows = []
    for episode in range(args.episodes):
        obs, _ = env.reset(seed=config["eval_seed"] + episode)
        start = obs["achieved_goal"].copy()
        first_gap = float(np.linalg.norm(start - obs["desired_goal"]))
        closest, moved, reach, actions, done = np.inf, 0.0, [], [], False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
            gap = float(np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"]))
            closest = min(closest, gap)
            moved = max(moved, float(np.linalg.norm(obs["achieved_goal"] - start)))
            reach.append(info["reach"])
            actions.append(float(np.abs(action).mean()))
        rows.append(
            {
                "episode": episode,
                "goal_x": obs["desired_goal"][0],
                "goal_z": obs["desired_goal"][1],
                "start_distance": first_gap,
                "closest_distance": closest,
                "object_moved": moved,
                "mean_reach": float(np.mean(reach)),
                "mean_abs_action": float(np.mean(actions)),
            }
        )
    table = pd.DataFrame(rows)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        table.to_csv(args.out, index=False, float_format="%.3f")
    print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))


if __name__ == "__main__":
    main()
