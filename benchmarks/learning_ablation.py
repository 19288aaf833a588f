"""Learning curves of PaperDDPG, its ablations and stock TD3 on one task, side by side.

Each variant trains from the same seed for ``--steps`` env steps (one torch thread) and is
evaluated every ``--eval-every`` steps on 3 deterministic episodes of a separate env. Prints one
markdown row per variant (the format of BENCHMARKS.md)::

    python benchmarks/learning_ablation.py --env ddpg_envs/CartpoleSwingup-v0 --steps 60000 \\
        --variants paper paper_no_weight_decay paper_no_batch_norm td3

Variants: ``paper`` (PaperDDPG's defaults, the paper's recipe), ``paper_no_weight_decay``
(critic L2 0), ``paper_no_batch_norm``, ``paper_no_target`` (the paper's ``cntrl``), and
``td3`` (SB3's TD3 with 400-300 networks, Gaussian noise 0.1, 10k random warm-up steps, as
``zoo_configs/td3.yml``). Variants run one after another; start one process per core to use
both.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.noise import NormalActionNoise

import ddpg_envs
from ddpg_sb3 import PaperDDPG

EVAL_EPISODES = 3


def td3(env: gym.Env, seed: int) -> BaseAlgorithm:
    n = env.action_space.shape[0]
    return TD3(
        "MlpPolicy",
        env,
        seed=seed,
        learning_starts=10_000,
        policy_kwargs={"net_arch": [400, 300]},
        action_noise=NormalActionNoise(np.zeros(n), 0.1 * np.ones(n)),
    )


VARIANTS: dict[str, Callable[[gym.Env, int], BaseAlgorithm]] = {
    "paper": lambda env, seed: PaperDDPG("PaperMlpPolicy", env, seed=seed),
    "paper_no_weight_decay": lambda env, seed: PaperDDPG(
        "PaperMlpPolicy", env, seed=seed, policy_kwargs={"critic_weight_decay": 0.0}
    ),
    "paper_no_batch_norm": lambda env, seed: PaperDDPG(
        "PaperMlpPolicy", env, seed=seed, policy_kwargs={"batch_norm": False}
    ),
    "paper_no_target": lambda env, seed: PaperDDPG(
        "PaperMlpPolicy", env, seed=seed, target_network=False
    ),
    "td3": td3,
}


class PeriodicEvaluation(BaseCallback):
    def __init__(self, eval_env: gym.Env, every: int) -> None:
        super().__init__()
        self.eval_env, self.every = eval_env, every
        self.scores: list[float] = []

    def _on_step(self) -> bool:
        if self.num_timesteps % self.every == 0:
            mean, _ = evaluate_policy(
                self.model, self.eval_env, n_eval_episodes=EVAL_EPISODES, deterministic=True
            )
            self.scores.append(float(mean))
        return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="ddpg_envs/CartpoleSwingup-v0")
    parser.add_argument("--steps", type=int, default=60_000)
    parser.add_argument("--eval-every", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    args = parser.parse_args()
    gym.register_envs(ddpg_envs)
    th.set_num_threads(1)

    marks = range(args.eval_every, args.steps + 1, args.eval_every)
    print(f"{args.env}, seed {args.seed}, mean return of {EVAL_EPISODES} deterministic episodes")
    print()
    print(f"| variant | {' | '.join(f'{m / 1000:g}k' for m in marks)} | wall s |")
    print(f"|---|{'---|' * len(marks)}---|")
    for name in args.variants:
        env, eval_env = Monitor(gym.make(args.env)), Monitor(gym.make(args.env))
        eval_env.reset(seed=args.seed + 1)  # later resets continue this seeded stream
        model = VARIANTS[name](env, args.seed)
        evaluation = PeriodicEvaluation(eval_env, args.eval_every)
        start = time.perf_counter()
        model.learn(args.steps, callback=evaluation)
        seconds = time.perf_counter() - start
        cells = " | ".join(f"{s:.0f}" for s in evaluation.scores)
        print(f"| {name} | {cells} | {seconds:.0f} |", flush=True)
        env.close()
        eval_env.close()


if __name__ == "__main__":
    main()
