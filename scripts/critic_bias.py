"""How far a trained critic's Q(s, mu(s)) is from the return its actor really gets, from a
harness run folder's latest checkpoint of ``ddpg_paper``, DDPG or TD3 (the overestimation that
TD3's twin critics address; for TD3, the first critic).

Runs ``--episodes`` deterministic episodes of the checkpoint's policy on the run's env (seeded
with the run's evaluation seed). At each step it compares the critic's estimate Q(s_t, mu(s_t))
(the online critic in evaluation mode, divided by ``PaperDDPG``'s ``reward_scale``) with the
discounted return that followed, G_t = sum_k gamma^k r_{t+k}. Only the steps at least
``--tail`` steps before the episode's end are counted: the return after a time limit is
missing from G_t, and gamma^300 = 0.05 for gamma = 0.99. It prints, per run, the mean of Q, of
G and of Q - G, and the mean Q - G over the first and the second half of the counted steps.
Checkpoints stay on the machine that trained the run (committed results carry none).

    python scripts/critic_bias.py benchmarks/results/table1/ddpg_paper/<env>/seed_0 [...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from rl_zoo3.utils import ALGOS

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_sb3.bench.run import discounted_returns
from ddpg_sb3.bench.spec import RunConfig
from ddpg_sb3.bench.store import RunStore
from ddpg_sb3.zoo.algos import register

TAIL = 300  # steps before an episode's end left out: gamma^300 = 0.05 at gamma = 0.99


def critic_bias(folder: Path, episodes: int, tail: int = TAIL) -> dict[str, float]:
    """The statistics above for the run in ``folder`` (raises if it has no checkpoint)."""
    store = RunStore(folder)
    checkpoint = store.latest_checkpoint()
    if checkpoint is None:
        raise SystemExit(f"{folder}: no checkpoint (they stay on the machine that ran it)")
    run = RunConfig(
        **{k: v for k, v in store.config()["config"].items() if k not in ("key", "eval_seed")}
    )  # type: ignore[index]
    register()  # ddpg_paper in rl_zoo3's ALGOS
    model = ALGOS[run.algo].load(checkpoint.model, device="cpu")
    model.policy.set_training_mode(False)
    env = gym.make(run.env_id, **run.env_kwargs)
    estimates, realized = [], []
    for episode in range(episodes):
        obs, _ = env.reset(seed=run.eval_seed + episode)
        states, rewards, done = [], [], False
        while not done:
            states.append(obs)
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            rewards.append(float(reward))
            done = terminated or truncated
        # A terminated episode has no return after its end: every step counts.
        counted = len(rewards) if terminated else max(len(rewards) - tail, 0)
        batch = th.as_tensor(np.asarray(states[:counted]), dtype=th.float32)
        with th.no_grad():
            q = model.critic.q1_forward(batch, model.actor(batch)).squeeze(-1).numpy()
        estimates.append(q / getattr(model, "reward_scale", 1.0))
        realized.append(discounted_returns(np.asarray(rewards), model.gamma)[:counted])
    env.close()
    q, g = np.concatenate(estimates), np.concatenate(realized)
    half = len(q) // 2
    return {
        "steps": float(len(q)),
        "mean_q": float(q.mean()),
        "mean_return": float(g.mean()),
        "mean_bias": float((q - g).mean()),
        "bias_first_half": float((q[:half] - g[:half]).mean()),
        "bias_second_half": float((q[half:] - g[half:]).mean()),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="harness run folders")
    parser.add_argument("--episodes", type=int, default=3, help="evaluation episodes per run")
    parser.add_argument("--tail", type=int, default=TAIL, help="steps before a time limit left out")
    args = parser.parse_args()
    th.set_num_threads(1)
    print("run,steps,mean_q,mean_return,mean_bias,bias_first_half,bias_second_half")
    for folder in args.folders:
        stats = critic_bias(folder, args.episodes, args.tail)
        print(",".join([str(folder), *(f"{value:.2f}" for value in stats.values())]), flush=True)


if __name__ == "__main__":
    main()
