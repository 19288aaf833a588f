"""Compare TD3 and ``ddpg_paper`` on one task: same env, budget and seeds, each with its own
zoo YAML recipe; plots both evaluation curves into one PNG and prints the final evaluations.

    python examples/zoo_compare_td3_ddpg_paper.py --n-timesteps 600 --eval-freq 300   # smoke run
    python examples/zoo_compare_td3_ddpg_paper.py --env ddpg_envs/Cheetah-v0 --seeds 0 1 2
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from ddpg_sb3.zoo import cli
from ddpg_sb3.zoo.report import evaluations

REPO = Path(__file__).resolve().parents[1]
ALGOS = ("td3", "ddpg_paper")


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--env", default="ddpg_envs/CartpoleSwingup-v0")
    parser.add_argument("--n-timesteps", type=int, default=100_000)
    parser.add_argument("--eval-freq", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--log-folder", default="logs/compare")
    args = parser.parse_args()

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for color, algo in zip(("C0", "C3"), ALGOS, strict=True):
        curves = []
        for seed in args.seeds:
            argv = [
                "--algo",
                algo,
                "--env",
                args.env,
                "-conf",
                str(REPO / f"zoo_configs/{algo}.yml"),
            ]
            argv += ["-n", str(args.n_timesteps), "-f", args.log_folder, "--seed", str(seed)]
            argv += ["--eval-freq", str(args.eval_freq), "--eval-episodes", str(args.eval_episodes)]
            argv += ["--num-threads", "1", "-P"]
            if args.n_timesteps < 20_000:
                # TD3's recipe starts with 10k random steps: a short comparison would be void.
                argv += ["-params", f"learning_starts:{min(100, args.n_timesteps // 2)}"]
            run_dir = cli.train(argv)
            result = evaluations(run_dir) if run_dir is not None else None
            if result is None or len(result[0]) == 0:
                raise SystemExit(f"{run_dir}: no evaluations (is --eval-freq below --n-timesteps?)")
            steps, returns = result
            curves.append(returns.mean(axis=1))
            print(f"{algo} seed {seed}: final evaluation {returns[-1].mean():.1f} ({run_dir})")
        mean = np.mean(curves, axis=0)
        ax.plot(steps, mean, "o-", color=color, label=f"{algo} ({len(args.seeds)} seed(s))")
        if len(curves) > 1:
            ax.fill_between(
                steps, np.min(curves, axis=0), np.max(curves, axis=0), color=color, alpha=0.2
            )
        print(f"{algo}: final evaluation over seeds {mean[-1]:.1f}")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("evaluation return")
    ax.set_title(f"TD3 vs ddpg_paper on {args.env}")
    ax.grid(alpha=0.3)
    ax.legend()
    out = Path(args.log_folder) / f"compare_{args.env.replace('/', '-')}.png"
    fig.tight_layout()
    fig.savefig(out)
    print(f"comparison plot: {out}")


if __name__ == "__main__":
    main()
