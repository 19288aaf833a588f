"""What HER has to learn from on a goal-conditioned task: how far exploration moves the object.

HER relabels a transition's goal with a later ``achieved_goal`` of its episode. If exploration
never moves the object, every relabelled goal is the object's start, and the replay holds no
example of moving it. This runs episodes of the two exploration processes that the recipes start
with, before any learning:

- ``ou``: the paper's Ornstein-Uhlenbeck noise (sigma 0.2, theta 0.15, dt 1) around a zero
  action, what ``ddpg_paper``'s untrained actor (outputs within a few 1e-3 of 0) explores with;
- ``uniform``: uniform random actions, TD3's and SAC's first ``learning_starts`` steps.

Per episode it records the largest displacement of ``achieved_goal`` from its start, whether any
step succeeded, and (where the env's ``info`` has it, Jenga) the hand's distance to the target
block after the first step and the closest it came::

    python scripts/her_exploration.py ddpg_envs/GripperGoal-v0 ddpg_envs/JengaPlace-v0 \\
        --episodes 20 --out benchmarks/results/her/diagnostics/exploration.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd

import ddpg_envs  # noqa: F401
from ddpg_sb3.noise import paper_action_noise

PROCESSES = ("ou", "uniform")


def explore(env_id: str, process: str, episodes: int) -> list[dict[str, object]]:
    """One row per episode of ``process`` on ``env_id`` (seeds 0 .. episodes - 1)."""
    env = gym.make(env_id)
    env.action_space.seed(0)
    noise = paper_action_noise(env.action_space.shape[0])
    rows = []
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        noise.reset()
        start = obs["achieved_goal"].copy()
        moved, success, steps = 0.0, 0.0, 0
        hand_to_target: list[float] = []
        done = False
        while not done:
            if process == "ou":
                action = np.clip(noise(), env.action_space.low, env.action_space.high)
            else:
                action = env.action_space.sample()
            obs, _, terminated, truncated, info = env.step(action.astype(np.float32))
            moved = max(moved, float(np.linalg.norm(obs["achieved_goal"] - start)))
            success = max(success, float(info.get("is_success", 0.0)))
            hand_to_target.append(float(info.get("d_gripper_target", np.nan)))
            steps += 1
            done = terminated or truncated
        rows.append(
            {
                "env": env_id,
                "exploration": process,
                "seed": seed,
                "steps": steps,
                "start_goal_distance": float(np.linalg.norm(start - obs["desired_goal"])),
                "max_object_displacement": moved,
                "any_success": success,
                "first_hand_to_target": hand_to_target[0],
                "closest_hand_to_target": min(hand_to_target),
            }
        )
    env.close()
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env_ids", nargs="+")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    rows = [
        row
        for env_id in args.env_ids
        for process in PROCESSES
        for row in explore(env_id, process, args.episodes)
    ]
    table = pd.DataFrame(rows)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    summary = table.groupby(["env", "exploration"]).agg(
        episodes=("seed", "size"),
        moved_over_5cm=("max_object_displacement", lambda d: float((d > 0.05).mean())),
        median_displacement=("max_object_displacement", "median"),
        any_success=("any_success", "mean"),
        first_hand_to_target=("first_hand_to_target", "median"),
        closest_hand_to_target=("closest_hand_to_target", "median"),
    )
    print(summary.to_string(float_format=lambda x: f"{x:.3f}"))


if __name__ == "__main__":
    main()
