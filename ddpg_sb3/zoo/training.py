"""rl_zoo3 training, evaluation and video of this project's runs, as functions (``python -m
ddpg_sb3.zoo train`` takes every rl_zoo3 flag instead: :mod:`ddpg_sb3.zoo.scripts`).

:func:`train` builds rl_zoo3's experiment manager (this package's
:class:`~ddpg_sb3.zoo.manager.ZooExperimentManager`) as ``rl_zoo3.train`` does from its flags,
after the config check (:func:`checked_config`: without ``conf_file``, an id of ours uses the
package's ``<algo>.yml``), and returns the run folder, where :func:`evaluate` and
:func:`record_video` read the final model::

    run_dir = train("ddpg_paper", "ddpg_envs/FixedReacher-v0", n_timesteps=40_000, seed=0)
    returns, lengths = evaluate(run_dir, "ddpg_paper", "ddpg_envs/FixedReacher-v0", 5, seed=1)
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
import yaml
from rl_zoo3.exp_manager import ExperimentManager
from rl_zoo3.utils import ALGOS, EnvironmentName, create_test_env, get_saved_hyperparams
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.utils import set_random_seed
from stable_baselines3.common.vec_env import VecEnv, VecVideoRecorder

from ddpg_sb3.zoo import configs
from ddpg_sb3.zoo.algos import register
from ddpg_sb3.zoo.config_files import CONFIG_DIR, config_file, shipped_algos
from ddpg_sb3.zoo.manager import ZooExperimentManager
from ddpg_sb3.zoo.validation import load_config, validate_config


class SetupError(ValueError):
    """A run that cannot start as asked (no config to use, a missing extra), with what to do."""


def checked_config(algo: str, env_id: str, conf_file: str | Path | None) -> str | None:
    """The config file a run of ``algo`` on ``env_id`` reads, checked before anything is
    built (a bad key must not cost an env and a model first): ``conf_file``, else the
    package's for an id of ours, else None (rl_zoo3's own ``hyperparams/``).

    Raises :class:`~ddpg_sb3.zoo.validation.ConfigError` listing the file's problems, and
    :class:`SetupError` where an id of ours has no package config to use."""
    register()
    if conf_file is None and env_id.startswith(configs.NAMESPACE_PREFIX):
        # rl_zoo3 would look in its own hyperparams/, which has no entry for our ids, and its
        # error for a file without the entry would not say why.
        conf_file = config_file(algo)
        if not conf_file.is_file():
            raise SetupError(
                f"no -conf given and this package has no config for {algo!r} (it has "
                f"{', '.join(shipped_algos())} in {CONFIG_DIR}): pass -conf FILE"
            )
        if env_id not in load_config(conf_file):
            reason = configs.unsupported_reason(algo, configs.task_of(env_id))
            why = f"the {algo} recipe cannot train it ({reason})" if reason else None
            raise SetupError(
                f"{conf_file} has no entry for {env_id}: {why or 'run generate-configs'}; "
                "pass -conf FILE"
            )
        print(f"Using {conf_file} (no -conf given)")
    if conf_file is not None and str(conf_file).endswith((".yml", ".yaml")):
        validate_config(conf_file, algo)
    return None if conf_file is None else str(conf_file)


def train(
    algo: str,
    env_id: str,
    *,
    n_timesteps: int = -1,
    log_folder: str | Path = "logs",
    conf_file: str | Path | None = None,
    seed: int = 0,
    num_threads: int = -1,
    eval_freq: int = 25_000,
    eval_episodes: int = 5,
    save_freq: int = -1,
    hyperparams: dict[str, Any] | None = None,
    env_kwargs: dict[str, Any] | None = None,
    progress: bool = False,
) -> Path:
    """Trains ``algo`` on ``env_id`` as ``rl_zoo3.train`` does with the flags of these names
    (``-n`` is ``n_timesteps``, -1 for the entry's; ``-params`` is ``hyperparams``; ``-P`` is
    ``progress``; a negative ``seed`` draws one) and returns the run folder,
    ``<log_folder>/<algo>/<env>_<N>``, where the final model is saved. Its ``args.yml``
    records these arguments."""
    config = checked_config(algo, env_id, conf_file)
    gym.spec(env_id)  # an unregistered id fails here, with gymnasium's suggestion
    if seed < 0:
        seed = int(np.random.default_rng().integers(2**32 - 1))  # as rl_zoo3.train: a random one
    set_random_seed(seed)
    if num_threads > 0:
        th.set_num_threads(num_threads)
    print("=" * 10, env_id, "=" * 10)
    print(f"Seed: {seed}")
    settings = dict(
        algo=algo,
        env=env_id,
        n_timesteps=n_timesteps,
        log_folder=str(log_folder),
        conf_file=config,
        seed=seed,
        num_threads=num_threads,
        eval_freq=eval_freq,
        eval_episodes=eval_episodes,
        save_freq=save_freq,
        hyperparams=hyperparams,
        env_kwargs=env_kwargs,  # rl_zoo3's enjoy and record_video read it back
        progress=progress,
    )
    manager = ZooExperimentManager(
        argparse.Namespace(**settings),
        algo,
        env_id,
        str(log_folder),
        n_timesteps=n_timesteps,
        eval_freq=eval_freq,
        n_eval_episodes=eval_episodes,
        save_freq=save_freq,
        hyperparams=hyperparams,
        env_kwargs=env_kwargs,
        seed=seed,
        # rl_zoo3.train's defaults where the manager's differ
        log_interval=-1,
        truncate_last_trajectory=True,
        config=config,
        show_progress=progress,
    )
    model, _ = manager.setup_experiment()  # type: ignore[misc]
    manager.learn(model)
    manager.save_trained_model(model)
    return Path(manager.save_path)


def _run_env(
    run_dir: Path, env_id: str, seed: int, env_kwargs: dict[str, Any] | None = None
) -> VecEnv:
    """One env as rl_zoo3 rebuilds it from the run's saved config (wrappers, normalization),
    with ``env_kwargs`` (default: the config's)."""
    hyperparams, stats_path = get_saved_hyperparams(str(run_dir / EnvironmentName(env_id)))
    saved_kwargs = hyperparams.pop("env_kwargs", None) or {}
    return create_test_env(
        env_id,
        n_envs=1,
        stats_path=stats_path,
        seed=seed,
        should_render=False,
        hyperparams=hyperparams,
        env_kwargs=saved_kwargs if env_kwargs is None else env_kwargs,
    )


def evaluate(
    run_dir: Path, algo: str, env_id: str, n_episodes: int, seed: int
) -> tuple[list[float], list[int]]:
    """Returns and lengths of ``n_episodes`` deterministic episodes of the run's final model, on
    the env rl_zoo3 rebuilds from the run's saved config (wrappers, env_kwargs, normalization)."""
    register()
    env = _run_env(run_dir, env_id, seed)
    # No replay memory is needed to act: a 1-transition buffer instead of the saved 1e6.
    model = ALGOS[algo].load(run_dir / f"{EnvironmentName(env_id)}.zip", env=env, buffer_size=1)
    try:
        returns, lengths = evaluate_policy(
            model, env, n_eval_episodes=n_episodes, deterministic=True, return_episode_rewards=True
        )
    finally:
        env.close()
    return [float(r) for r in returns], [int(n) for n in lengths]  # type: ignore[union-attr]


def record_video(
    run_dir: Path,
    algo: str,
    env_id: str,
    *,
    n_steps: int = 1000,
    seed: int = 0,
    video_dir: Path | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> Path:
    """Records ``n_steps`` of the run's final model into ``video_dir`` (default
    ``<run_dir>/videos``) as ``rl_zoo3.record_video`` does (the run's env with its ``args.yml``
    env_kwargs, updated by ``env_kwargs``; deterministic actions but on Atari and MiniGrid);
    returns the video's path."""
    register()
    env_name = EnvironmentName(env_id)
    model_path = run_dir / f"{env_name}.zip"
    print(f"Loading {model_path}")
    set_random_seed(seed)
    # as rl_zoo3's script: the command line's env_kwargs (args.yml), not the config's
    saved: dict[str, Any] = {}
    if (args_path := run_dir / env_name / "args.yml").is_file():
        with open(args_path) as f:
            # rl_zoo3 writes it as a Python OrderedDict and reads it back so.
            saved = yaml.load(f, Loader=yaml.UnsafeLoader).get("env_kwargs") or {}
    env = _run_env(
        run_dir, env_id, seed, {**saved, **(env_kwargs or {}), "render_mode": "rgb_array"}
    )
    load_kwargs: dict[str, Any] = {"seed": seed}  # reseeds the env as rl_zoo3's script does
    if issubclass(ALGOS[algo], OffPolicyAlgorithm):
        load_kwargs.update(buffer_size=1, optimize_memory_usage=False)  # no memory to act
    model = ALGOS[algo].load(model_path, env=env, **load_kwargs)
    stochastic = ExperimentManager.is_atari(env_id) or ExperimentManager.is_minigrid(env_id)
    recorder = VecVideoRecorder(
        env,
        str(video_dir or run_dir / "videos"),
        record_video_trigger=lambda step: step == 0,
        video_length=n_steps,
        name_prefix=f"final-model-{algo}-{env_name}",
    )
    obs = recorder.reset()
    states = None
    episode_starts = np.ones((recorder.num_envs,), dtype=bool)
    try:
        for _ in range(n_steps):
            action, states = model.predict(
                obs,  # type: ignore[arg-type]
                state=states,
                episode_start=episode_starts,
                deterministic=not stochastic,
            )
            obs, _, episode_starts, _ = recorder.step(action)  # type: ignore[assignment]
    finally:
        recorder.close()
    return Path(recorder.video_path)


__all__ = ["SetupError", "checked_config", "evaluate", "record_video", "train"]
