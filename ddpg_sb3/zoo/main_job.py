"""The README's main job: train ``ddpg_paper`` (the paper's recipe, its defaults) on
``FixedReacher-v0`` with rl_zoo3, then evaluate the final model, plot the learning curve and
record an evaluation video, all into the run folder, and print where they are.

    python -m ddpg_sb3.zoo main-job            # about 5 min on 2 free cores (40k steps)
    python -m ddpg_sb3.zoo main-job -n 12000   # a smoke run
    python -m ddpg_sb3.zoo main-job --env ddpg_envs/CartpoleSwingup-v0 -n 500000

Why the fixed-target reacher: of the paper's tasks it is one the recipe learns in a few minutes
on a CPU, on every seed tried (seeds 0, 1, 2: final evaluations 979, 817 and 977, every episode
above 800; a uniform random policy scores about 98, the reference planner 985;
benchmarks/results/main_job/). The cart-pole tasks, on their 0.01 s control steps, need a few
hundred thousand steps.

Training is rl_zoo3's (progress bar, periodic evaluation, checkpoints); the final evaluation runs
SB3's ``evaluate_policy`` on rl_zoo3's test env; the video is recorded as rl_zoo3's
``record_video`` records it (:mod:`ddpg_sb3.zoo.training` has the three steps).

Budget: ``PaperDDPG`` collects 10k warm-up steps without updates, then does one gradient step per
env step; with one torch thread a free CPU core runs about 120-180 of them per second for the
400-300 networks, so 40,000 steps take about 4 min, plus evaluations and the video. With other
jobs on the machine it takes longer (``torch.set_num_threads(1)`` keeps it from making that
worse).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ddpg_sb3.zoo.algos import ALGO_NAME
from ddpg_sb3.zoo.configs import NAMESPACE_PREFIX
from ddpg_sb3.zoo.report import plot_learning_curve
from ddpg_sb3.zoo.training import evaluate, record_video, train

DEFAULT_ENV = "ddpg_envs/FixedReacher-v0"
DEFAULT_BUDGET = 40_000


def final_evaluation(run_dir: Path, n_timesteps: int) -> tuple[list[float], list[int]] | None:
    """Returns and lengths of the training's own last evaluation (rl_zoo3's ``EvalCallback``,
    deterministic episodes on its separately seeded env) when it evaluated the final model."""
    path = run_dir / "evaluations.npz"
    if path.is_file():
        data = np.load(path)
        if len(data["timesteps"]) > 0 and int(data["timesteps"][-1]) == n_timesteps:
            return [float(r) for r in data["results"][-1]], [int(n) for n in data["ep_lengths"][-1]]
    return None


def main(argv: Sequence[str]) -> None:
    parser = argparse.ArgumentParser(prog="python -m ddpg_sb3.zoo main-job", description=__doc__)
    parser.add_argument("--algo", default=ALGO_NAME)
    parser.add_argument("--env", default=DEFAULT_ENV)
    parser.add_argument("-n", "--n-timesteps", type=int, default=DEFAULT_BUDGET)
    parser.add_argument("-f", "--log-folder", default="logs")
    parser.add_argument("-conf", "--conf-file", help="default: the package's <algo>.yml")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-freq", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument("--save-freq", type=int, default=20_000)
    parser.add_argument(
        "--video-steps", type=int, default=300, help="video length in env steps (FixedReacher: 6 s)"
    )
    parser.add_argument("--video-size", type=int, default=320, help="frame size of ddpg_envs ids")
    parser.add_argument("--num-threads", type=int, default=1)
    args = parser.parse_args(list(argv))

    start = time.perf_counter()
    run_dir = train(
        args.algo,
        args.env,
        n_timesteps=args.n_timesteps,
        log_folder=args.log_folder,
        conf_file=args.conf_file,
        seed=args.seed,
        num_threads=args.num_threads,
        eval_freq=args.eval_freq,
        eval_episodes=args.eval_episodes,
        save_freq=args.save_freq,
        progress=True,
    )
    train_seconds = time.perf_counter() - start

    # The last periodic evaluation is of the final model when the budget is a multiple of
    # --eval-freq: no need to pay for a second one.
    returns, lengths = final_evaluation(run_dir, args.n_timesteps) or evaluate(
        run_dir, args.algo, args.env, args.eval_episodes, args.seed + 1
    )
    curve = plot_learning_curve(
        run_dir, run_dir / "learning_curve.png", f"{args.algo} on {args.env} (seed {args.seed})"
    )
    # ddpg_envs ids render at the width and height given to them: a smaller frame is cheaper.
    ours = args.env.startswith(NAMESPACE_PREFIX)
    video = record_video(
        run_dir,
        args.algo,
        args.env,
        n_steps=args.video_steps,
        seed=args.seed + 2,
        env_kwargs={"width": args.video_size, "height": args.video_size} if ours else {},
    )
    summary = {
        "algo": args.algo,
        "env": args.env,
        "n_timesteps": args.n_timesteps,
        "seed": args.seed,
        "train_seconds": round(train_seconds, 1),
        # The final evaluation, the plot and the video.
        "report_seconds": round(time.perf_counter() - start - train_seconds, 1),
        "total_seconds": round(time.perf_counter() - start, 1),
        "eval_returns": returns,
        "eval_lengths": lengths,
        "eval_mean": float(np.mean(returns)),
        "eval_std": float(np.std(returns)),
        "learning_curve": str(curve),
        "video": str(video) if video.is_file() else None,
    }
    (run_dir / "main_job.json").write_text(json.dumps(summary, indent=2) + "\n")

    print("\n=== main job done ===")
    print(f"run folder:       {run_dir}")
    print(f"time:             {summary['total_seconds']:.0f} s ({train_seconds:.0f} s training)")
    print(
        f"final evaluation: {summary['eval_mean']:.1f} +/- {summary['eval_std']:.1f} "
        f"over {len(returns)} deterministic episodes"
    )
    print(f"learning curve:   {curve}")
    print(f"evaluation video: {summary['video']}")
