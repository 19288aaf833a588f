"""How saturated a trained PaperDDPG actor is, from a harness run folder's latest checkpoint.

For 5000 states drawn from the checkpoint's replay buffer it prints, per action dimension, the
median |pre-tanh output| and the share above 3 (where tanh' < 0.01: no gradient comes back), the
mean action, and the share of states where the critic's gradient dQ/da has the sign of the
action (above 1/2: the critic asks for larger actions; near 0 with saturated actions: it asks
for smaller ones that the actor cannot give). Checkpoints stay on the machine that trained the
run (committed results carry none).

    python scripts/actor_saturation.py benchmarks/results/arm_reacher/<algo>/<env>/seed_0 [...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch as th
from stable_baselines3.common.save_util import load_from_pkl

from ddpg_sb3.bench.store import RunStore
from ddpg_sb3.ddpg import PaperDDPG

STATES = 5000
SATURATED = 3.0  # |pre-tanh| beyond which tanh'(x) = 1 - tanh(x)^2 < 0.01


def saturation(folder: Path, states: int = STATES, seed: int = 0) -> dict[str, np.ndarray]:
    """The statistics above for the run in ``folder`` (raises if it has no checkpoint)."""
    checkpoint = RunStore(folder).latest_checkpoint()
    if checkpoint is None:
        raise SystemExit(f"{folder}: no checkpoint (they stay on the machine that ran it)")
    model = PaperDDPG.load(checkpoint.model, device="cpu")
    buffer = load_from_pkl(checkpoint.replay_buffer)
    stored = buffer.buffer_size if buffer.full else buffer.pos
    obs = buffer.observations[:stored].reshape(-1, buffer.observations.shape[-1])
    picked = np.random.default_rng(seed).choice(len(obs), min(states, len(obs)), replace=False)
    batch = th.as_tensor(obs[picked], dtype=th.float32)
    with th.no_grad():
        pre_tanh = model.policy.actor.pre_tanh(batch).numpy()
    actions = th.tensor(np.tanh(pre_tanh), dtype=th.float32, requires_grad=True)
    model.policy.critic(batch, actions)[0].sum().backward()
    grad = actions.grad.numpy()  # type: ignore[union-attr]
    return {
        "median_abs_pre_tanh": np.median(np.abs(pre_tanh), axis=0),
        "share_saturated": (np.abs(pre_tanh) > SATURATED).mean(axis=0),
        "mean_action": np.tanh(pre_tanh).mean(axis=0),
        "share_pushed_outward": (np.sign(grad) == np.sign(pre_tanh)).mean(axis=0),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="harness run folders")
    args = parser.parse_args()
    th.set_num_threads(1)
    for folder in args.folders:
        print(folder)
        for name, values in saturation(folder).items():
            print(f"  {name:22s} {np.round(values, 2)}")


if __name__ == "__main__":
    main()
