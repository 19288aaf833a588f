"""Is a run's actor saturated? Reads the last checkpoint of harness run folders (DDPG or TD3:
a deterministic actor ending in tanh) and prints, over the last 20,000 replayed states:

- the fraction of actions with |a| > 0.99, per action dimension;
- the median |pre-tanh| activation, per dimension (tanh' is 0.07 at 2.5 and 1e-6 at 7.5:
  past a few units the actor's gradient through tanh is gone);
- of the saturated dimensions, the fraction where the critic's dQ/da points back inside the
  bounds: the critic asks for a smaller action that the saturated actor cannot learn to give.

Checkpoints stay on the machine that ran the sweep (committed results have none)::

    python benchmarks/saturation_probe.py benchmarks/results/paper/ddpg_paper/*/seed_*
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import TD3
from stable_baselines3.common.save_util import load_from_pkl

import ddpg_envs
from ddpg_sb3 import PaperDDPG

ALGOS = {"ddpg_paper": PaperDDPG, "td3": TD3}
STATES = 20_000
SATURATED = 0.99


def probe(folder: Path) -> str:
    algo = json.loads((folder / "run.json").read_text())["config"]["algo"]
    if algo not in ALGOS:
        return f"{folder}: {algo} has no deterministic tanh actor to probe"
    step = json.loads((folder / "checkpoints" / "latest.json").read_text())["folder"]
    checkpoint = folder / "checkpoints" / step
    model = ALGOS[algo].load(next(checkpoint.glob("rl_model_*_steps.zip")), device="cpu")
    buffer = load_from_pkl(next(checkpoint.glob("rl_model_replay_buffer_*.pkl")))
    filled = buffer.buffer_size if buffer.full else buffer.pos
    states = buffer.observations[:filled].reshape(-1, buffer.observations.shape[-1])[-STATES:]
    obs = th.as_tensor(states, dtype=th.float32)

    actor = model.policy.actor.eval()
    *body, squash = actor.mu  # the last layer is the tanh
    assert isinstance(squash, th.nn.Tanh), f"{folder}: the actor does not end in tanh"
    with th.no_grad():
        pre_tanh = th.nn.Sequential(*body)(obs)
    action = th.tanh(pre_tanh).requires_grad_(True)
    model.policy.critic.eval()
    model.policy.critic(obs, action)[0].sum().backward()
    saturated = action.detach().abs() > SATURATED
    inward = (th.sign(action.grad) == -th.sign(action.detach())) & saturated

    with open(folder / "evaluations.csv") as f:
        last = list(csv.DictReader(f))[-1]
    fraction = saturated.float().mean(0).numpy()
    median = pre_tanh.abs().median(0).values.numpy()
    asks_back = (inward.sum(0) / saturated.sum(0).clamp(min=1)).numpy()
    return (
        f"{folder}: return {float(last['return']):.0f} at {int(last['step']) // 1000}k | "
        f"|a|>{SATURATED}: {np.round(fraction, 2)} | median |pre-tanh|: {np.round(median, 1)} | "
        f"dQ/da inward where saturated: {np.round(asks_back, 2)}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="harness run folders")
    args = parser.parse_args()
    gym.register_envs(ddpg_envs)
    th.set_num_threads(1)
    for folder in args.folders:
        if not (folder / "checkpoints" / "latest.json").is_file():
            print(f"{folder}: no checkpoint here")
            continue
        print(probe(folder), flush=True)


if __name__ == "__main__":
    main()
