"""Writes the entries of ``zoo_configs/*.yml`` for every registered ``ddpg_envs`` id.

One recipe per algorithm (a function of the task's observation kind: low-dimensional, pixels,
or a goal-conditioned ``Dict``), so a new id needs no hand-written YAML::

    python -m ddpg_sb3.zoo generate-configs           # append entries for ids not in a file yet
    python -m ddpg_sb3.zoo generate-configs --force   # rewrite every file from the recipes

Appending keeps hand edits of existing entries (and the files' comments); ``--force`` discards
them. The files stay plain rl_zoo3 YAML: mappings and scalars only, nothing to ``eval``. The
default folder is a checkout's ``zoo_configs/`` (:mod:`ddpg_sb3.zoo.config_files`); an
installed wheel's files are package data, so there ``--config-dir`` names where to write.

A recipe declines the observation kinds it cannot train (:data:`UNSUPPORTED`, with the reason):
those ids get no entry, and ``python -m ddpg_sb3.zoo check`` names them.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import yaml
from gymnasium import spaces

from ddpg_envs import registry
from ddpg_sb3 import paper
from ddpg_sb3.zoo.algos import ALGO_NAME, OU_NOISE
from ddpg_sb3.zoo.config_files import CONFIG_DIR, is_source_folder

NAMESPACE_PREFIX = f"{registry.NAMESPACE}/"

# Gymnasium's own tasks with an entry too: Pendulum-v1 is the quick sanity check that every
# published DDPG learns (rl_zoo3: -152 +- 94 at 20k steps).
EXTRA_IDS = ("Pendulum-v1",)
# Training budgets in environment steps (ours; the paper trains for at most 2.5M steps).
BUDGETS = {"Cartpole": 300_000, "Reacher": 1_000_000, "FixedReacher": 500_000, "Pendulum": 30_000}
DEFAULT_BUDGET = 1_000_000
# Stock SB3 replay buffers keep two copies of every 9x64x64 uint8 frame: 1e6 of them would be
# 74 GB. 100k transitions are 7.4 GB.
STOCK_PIXEL_BUFFER = 100_000
# rl_zoo3's MuJoCo recipes (hyperparams/td3.yml, sac.yml) start with random actions.
STOCK_LEARNING_STARTS = 10_000
# HER's relabelling as its paper runs it (Andrychowicz et al. 2017, "Hindsight Experience
# Replay": the "future" strategy, k = 4 relabelled goals per real one), and SB3's defaults.
HER_REPLAY = {
    "replay_buffer_class": "HerReplayBuffer",
    "replay_buffer_kwargs": {"goal_selection_strategy": "future", "n_sampled_goal": 4},
}
# What an algorithm's recipe cannot train, by observation kind, and why (no entry is written).
UNSUPPORTED: dict[str, dict[str, str]] = {
    ALGO_NAME: {
        "goal_pixels": "the paper's networks take one state vector or one image, not an image "
        "beside goal vectors",
    },
}


@dataclasses.dataclass(frozen=True)
class Task:
    """What a recipe needs to know about an id."""

    env_id: str
    # "state", "pixels", "goal" (a Dict observation with goal vectors, for HER), "goal_pixels"
    # (the same with an image as its observation) or "dict" (any other Dict)
    kind: str

    @property
    def budget(self) -> int:
        name = self.env_id.removeprefix(NAMESPACE_PREFIX)
        for prefix in sorted(BUDGETS, key=len, reverse=True):
            if name.startswith(prefix):
                return BUDGETS[prefix]
        return DEFAULT_BUDGET


def _is_image(space: spaces.Space) -> bool:
    return isinstance(space, spaces.Box) and len(space.shape) == 3


def observation_kind(space: spaces.Space) -> str:
    """``"pixels"`` for image boxes, ``"goal"`` / ``"goal_pixels"`` for goal-conditioned dicts
    (with a vector or an image observation), ``"dict"`` for other dicts, else ``"state"``."""
    if isinstance(space, spaces.Dict):
        if not {"observation", "desired_goal", "achieved_goal"} <= set(space):
            return "dict"
        return "goal_pixels" if _is_image(space["observation"]) else "goal"
    return "pixels" if _is_image(space) else "state"


def unsupported_reason(algo: str, task: Task) -> str | None:
    """Why ``algo``'s recipe has no entry for ``task``, or None when it has one."""
    return UNSUPPORTED.get(algo, {}).get(task.kind)


def coverage(algo: str, entries: Iterable[str]) -> tuple[list[str], dict[str, list[str]]]:
    """(the ids of :func:`config_ids` that have no entry among ``entries`` though ``algo``'s
    recipe can train them, ``{reason: ids}`` of those it cannot train and that have none)."""
    entries = set(entries)
    missing: list[str] = []
    excluded: dict[str, list[str]] = {}
    for env_id in [e for e in config_ids() if e not in entries]:
        reason = unsupported_reason(algo, task_of(env_id))
        if reason is None:
            missing.append(env_id)
        else:
            excluded.setdefault(reason, []).append(env_id)
    return missing, excluded


def config_ids() -> list[str]:
    """The ids every config file has an entry for: the registered ``ddpg_envs`` ids, in
    registration order, and ``EXTRA_IDS``."""
    import ddpg_envs  # noqa: F401

    return [*(k for k in gym.registry if k.startswith(NAMESPACE_PREFIX)), *EXTRA_IDS]


@functools.cache
def task_of(env_id: str) -> Task:
    """The task of ``env_id`` (made once to read its observation space)."""
    env = gym.make(env_id)
    try:
        return Task(env_id, observation_kind(env.observation_space))
    finally:
        env.close()


def ddpg_paper(task: Task) -> dict[str, Any]:
    """The paper's recipe (Lillicrap et al., 2016), every value spelled out: the stated ones, the
    silent choices and the departures (the critic's L2; for low-dimensional observations batch
    norm, tau and the pre-tanh penalty) as ``ddpg_sb3.paper`` names them."""
    pixels = task.kind == "pixels"
    entry: dict[str, Any] = {
        "n_timesteps": task.budget,
        "policy": {"pixels": "PaperCnnPolicy", "goal": "PaperMultiInputPolicy"}.get(
            task.kind, "PaperMlpPolicy"
        ),
        "actor_learning_rate": paper.ACTOR_LEARNING_RATE,
        "critic_learning_rate": paper.CRITIC_LEARNING_RATE,
        "gamma": paper.GAMMA,
        # The low-dimensional defaults depart from tau and batch norm (paper.DEFAULT_BATCH_NORM).
        "tau": paper.TAU if pixels else paper.DEFAULT_TAU,
        "batch_size": paper.PIXEL_BATCH_SIZE if pixels else paper.BATCH_SIZE,
        "buffer_size": paper.PIXEL_BUFFER_SIZE if pixels else paper.BUFFER_SIZE,
        "learning_starts": paper.LEARNING_STARTS,
        "warmup": paper.WARMUP,
        "train_freq": 1,
        "gradient_steps": 1,
        "action_noise": {
            "type": OU_NOISE,
            "sigma": paper.OU_SIGMA,
            "theta": paper.OU_THETA,
            "dt": paper.OU_DT,
        },
        "target_batch_norm": paper.TARGET_BATCH_NORM,
        "actor_loss_batch_norm": paper.ACTOR_LOSS_BATCH_NORM,
        # The low-dimensional default departs from the paper's actor loss
        # (paper.DEFAULT_ACTOR_PRE_TANH_L2).
        "actor_pre_tanh_l2": 0.0 if pixels else paper.DEFAULT_ACTOR_PRE_TANH_L2,
        "policy_kwargs": {
            "net_arch": list(paper.PIXEL_HIDDEN_SIZES if pixels else paper.HIDDEN_SIZES),
            "batch_norm": paper.BATCH_NORM if pixels else paper.DEFAULT_BATCH_NORM,
            "batch_norm_momentum": paper.BATCH_NORM_MOMENTUM,
            # The paper's 1e-2 is recipe "paper-strict"; see paper.DEFAULT_CRITIC_WEIGHT_DECAY.
            "critic_weight_decay": paper.DEFAULT_CRITIC_WEIGHT_DECAY,
            "critic_weight_decay_params": paper.CRITIC_WEIGHT_DECAY_PARAMS,
        },
    }
    if task.kind == "goal":
        # The networks concatenate observation and goals (PaperMlpExtractor); HER relabels the
        # Dict that the replay buffer keeps.
        entry.update(HER_REPLAY)
    elif task.kind == "dict":
        # The paper's networks take one state vector.
        entry["env_wrapper"] = "gymnasium.wrappers.FlattenObservation"
    return entry


def _off_policy(task: Task, policy_kwargs: dict[str, Any] | None, noise: bool) -> dict[str, Any]:
    entry: dict[str, Any] = {"n_timesteps": task.budget, "policy": "MlpPolicy"}
    entry["learning_starts"] = STOCK_LEARNING_STARTS
    if noise:
        # Not noise_type: ornstein-uhlenbeck: rl_zoo3 builds it with dt=0.01, not the paper's 1.
        entry.update(noise_type="normal", noise_std=0.1)
    if task.kind == "pixels":
        entry.update(policy="CnnPolicy", buffer_size=STOCK_PIXEL_BUFFER)
    elif task.kind in ("goal", "goal_pixels", "dict"):
        entry["policy"] = "MultiInputPolicy"
        if task.kind == "goal_pixels":
            entry["buffer_size"] = STOCK_PIXEL_BUFFER  # SB3's dict buffers copy every frame twice
        if task.kind in ("goal", "goal_pixels"):
            entry.update(HER_REPLAY)
    if policy_kwargs:
        entry["policy_kwargs"] = policy_kwargs
    return entry


def td3(task: Task) -> dict[str, Any]:
    """rl_zoo3's TD3 recipe for MuJoCo tasks (the TD3 paper's 400-300 networks), and SB3's DDPG
    as rl_zoo3 runs it: Gaussian noise, no batch norm, one learning rate."""
    return _off_policy(task, {"net_arch": [400, 300]}, noise=True)


def sac(task: Task) -> dict[str, Any]:
    """rl_zoo3's SAC recipe for MuJoCo tasks (SB3 defaults, random warm-up)."""
    return _off_policy(task, None, noise=False)


def ppo(task: Task) -> dict[str, Any]:
    """SB3's PPO defaults for continuous control, observations and rewards normalized."""
    entry: dict[str, Any] = {
        "n_timesteps": task.budget,
        "policy": "MlpPolicy",
        "n_envs": 1,
        "normalize": True,
        "n_steps": 2048,
        "batch_size": 64,
        "n_epochs": 10,
        "gamma": 0.99,
        "gae_lambda": 0.95,
        "learning_rate": 3.0e-4,
        "clip_range": 0.2,
        "ent_coef": 0.0,
    }
    if task.kind in ("pixels", "goal_pixels"):
        # Images are scaled by the policy; only rewards are normalized.
        entry.update(policy="CnnPolicy", normalize={"norm_obs": False, "norm_reward": True})
    if task.kind in ("goal", "goal_pixels", "dict"):
        entry["policy"] = "MultiInputPolicy"
    return entry


RECIPES: dict[str, Callable[[Task], dict[str, Any]]] = {
    ALGO_NAME: ddpg_paper,
    "ddpg": td3,
    "td3": td3,
    "sac": sac,
    "ppo": ppo,
}

PAPER_HEADER = (
    "PaperDDPG (ddpg_sb3) with the paper's recipe: run with python -m ddpg_sb3.zoo "
    "train --algo ddpg_paper.\n# action_noise is a mapping converted by ddpg_sb3.zoo "
    "(dt=1, the paper's discrete OU process)."
)
STOCK_HEADER = "Stock SB3 {}. Plain rl_zoo3 reads this file too (--gym-packages ddpg_envs)."


def entry_text(env_id: str, entry: dict[str, Any]) -> str:
    """One entry as YAML (flow style for short lists and mappings of scalars)."""
    return yaml.safe_dump({env_id: entry}, sort_keys=False, default_flow_style=None, width=100)


def write_configs(
    algos: Sequence[str], env_ids: Sequence[str], config_dir: Path, force: bool = False
) -> dict[Path, list[str]]:
    """Writes (``force``) or appends the entries of ``env_ids`` missing from each file; returns
    the ids written per file."""
    config_dir.mkdir(parents=True, exist_ok=True)
    tasks = {env_id: task_of(env_id) for env_id in env_ids}
    written: dict[Path, list[str]] = {}
    for algo in algos:
        path = config_dir / f"{algo}.yml"
        text = "" if force or not path.is_file() else path.read_text()
        existing = yaml.safe_load(text) or {}
        missing = [
            env_id
            for env_id in env_ids
            if env_id not in existing and unsupported_reason(algo, tasks[env_id]) is None
        ]
        if not missing and not force:
            continue
        if not text:
            header = PAPER_HEADER if algo == ALGO_NAME else STOCK_HEADER.format(algo.upper())
            text = (
                f"# {header}\n"
                "# Generated by `python -m ddpg_sb3.zoo generate-configs` (recipes in "
                "ddpg_sb3/zoo/configs.py); edit freely:\n"
                "# regenerating only appends ids that are missing.\n"
            )
        for env_id in missing:
            text += "\n" + entry_text(env_id, RECIPES[algo](tasks[env_id]))
        path.write_text(text)
        written[path] = missing
    return written


def main(argv: Sequence[str]) -> None:
    parser = argparse.ArgumentParser(prog="python -m ddpg_sb3.zoo generate-configs")
    parser.add_argument(
        "--config-dir", type=Path, help=f"default: a checkout's zoo_configs/ ({CONFIG_DIR})"
    )
    parser.add_argument("--algos", nargs="+", default=list(RECIPES), choices=list(RECIPES))
    parser.add_argument("--force", action="store_true", help="rewrite the files (drops hand edits)")
    args = parser.parse_args(list(argv))
    if args.config_dir is None and not is_source_folder(CONFIG_DIR):
        parser.error(
            f"{CONFIG_DIR} holds this install's package data, not a checkout's zoo_configs/: "
            "pass --config-dir DIR"
        )
    config_dir = args.config_dir or CONFIG_DIR
    written = write_configs(args.algos, config_ids(), config_dir, force=args.force)
    for path, ids in written.items():
        print(f"{path}: wrote {len(ids)} entries")
    if not written:
        print("every registered id has an entry in every file")
