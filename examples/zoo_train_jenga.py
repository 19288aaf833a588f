"""Train on the PyBullet Jenga task from a zoo YAML file, with rl_zoo3.

    python examples/zoo_train_jenga.py                      # the YAML's budget (1M steps)
    python examples/zoo_train_jenga.py --n-timesteps 500    # a smoke run
    python examples/zoo_train_jenga.py --algo td3           # zoo_configs/td3.yml instead

The same run from the shell:

    python -m ddpg_sb3.zoo train --algo ddpg_paper --env ddpg_envs/Jenga-v0 \
        -conf zoo_configs/ddpg_paper.yml --save-freq 50000 -P
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ddpg_sb3.zoo import cli

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument(
        "--algo", default="ddpg_paper", choices=["ddpg_paper", "ddpg", "td3", "sac", "ppo"]
    )
    parser.add_argument("--n-timesteps", type=int, default=-1, help="-1: the YAML's n_timesteps")
    parser.add_argument("--log-folder", default="logs")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    config = REPO / "zoo_configs" / f"{args.algo}.yml"
    argv = ["--algo", args.algo, "--env", "ddpg_envs/Jenga-v0", "-conf", str(config)]
    argv += ["-n", str(args.n_timesteps), "-f", args.log_folder, "--seed", str(args.seed)]
    # Jenga episodes are 3000 steps: evaluate and checkpoint every 10 episodes of a full run,
    # and never more often than the budget allows.
    budget = args.n_timesteps if args.n_timesteps > 0 else 30_000
    argv += ["--eval-freq", str(min(30_000, budget)), "--eval-episodes", "2"]
    argv += ["--save-freq", str(min(30_000, budget)), "--num-threads", "1", "-P"]
    if args.n_timesteps > 0 and args.algo != "ppo":
        # A tiny budget never leaves the YAML's random warm-up: start learning early instead.
        argv += ["-params", f"learning_starts:{min(100, args.n_timesteps // 2)}"]
    run_dir = cli.train(argv)
    print(f"run folder: {run_dir}")


if __name__ == "__main__":
    main()
