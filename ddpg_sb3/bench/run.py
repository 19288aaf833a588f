"""One run (algorithm x env x seed) from its spec to its budget: built by rl_zoo3, evaluated and
checkpointed by :class:`BenchCallback`, resumable from its last checkpoint.

The model and its envs come from ``ddpg_sb3.zoo``'s ``ZooExperimentManager`` (rl_zoo3's
``ExperimentManager`` with the YAML noise mappings and the checkpoint loading of this
project): the hyper-parameter preprocessing (schedules, noise, ``policy_kwargs``,
``normalize``, wrappers, ``env_kwargs``) is rl_zoo3's, applied to the run's merged entry,
which is written to the run folder (``zoo_config.yml``) and read back by rl_zoo3.

Evaluation and checkpoints (:class:`BenchCallback`). Both happen between two rollouts
(``on_rollout_start``), where the model has trained on every step it collected:

- an evaluation at step 0 and then every ``eval_every`` steps (at the first rollout boundary
  past it, e.g. every 2048 steps for PPO), and one at the budget: ``eval_episodes``
  deterministic episodes on a separate env seeded with the run's ``eval_seed`` each time, so
  every evaluation starts from the same states and draws nothing from the training streams;
  its row in ``evaluations.csv`` has the mean return and, for a task that reports
  ``info["is_success"]``, the share of those episodes whose last step succeeded
  (``success_rate``, empty for tasks without success), and for DDPG, TD3 and PaperDDPG the
  critic's mean Q(s, mu(s)) over the episodes' steps beside the mean discounted return that
  followed them (``value_estimate``, ``value_realized``: :class:`ValueTrace`), which shows
  whether the critic over- or underestimates what its policy gets;
- after each evaluation, a checkpoint at the next step where every env is at an episode
  boundary (at most one episode later, else then anyway: PPO's rollouts rarely end on one).
  It holds the model, the replay buffer, the ``VecNormalize`` statistics, and the random
  states (Python, NumPy, torch, the action space, each env). Then the training envs are reset.

Training episodes (spec key ``episode_log``): each finished training episode, averaged over
the vectorized envs, is appended to ``episodes.csv`` as it happens
(:class:`~ddpg_sb3.bench.episodes.EpisodeLog`); the log's counters and the episodes some envs
have finished but not all go into each checkpoint, and a resume drops the rows written after
it, as it does with the evaluations.

Resume: the model, buffer and statistics are loaded by rl_zoo3 (``-i``), the random states are
restored, and learning continues the step counter; SB3 resets the envs at the start of
``learn``. The uninterrupted run resets them at the same point (that is why a checkpoint
resets them), and its random streams are in the same state, so a resumed run collects the same
transitions, draws the same minibatches and reports the same evaluations as the uninterrupted
one (tested, on CPU). What is not the same: a checkpoint taken without an episode boundary
ends the episodes under way early in both runs alike (not a difference between them, but a
change from plain ``model.learn``); SB3's episode-statistics window for logging
(``ep_info_buffer``) restarts empty; CUDA random states are not saved (runs default to
``device: cpu``); extending a finished run to a larger budget continues from its final
checkpoint, but rl_zoo3 schedules (``lin_*``) were computed for the old budget.
"""

from __future__ import annotations

import argparse
import copy
import random
import sys
import time
import traceback
from collections.abc import Callable
from math import nan
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import TD3, HerReplayBuffer
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.save_util import load_from_pkl, save_to_pkl
from stable_baselines3.common.vec_env import VecEnv, VecNormalize, sync_envs_normalization

from ddpg_sb3.bench.episodes import EpisodeLog
from ddpg_sb3.bench.provenance import command_line
from ddpg_sb3.bench.spec import RunConfig
from ddpg_sb3.bench.store import FINISHED, STRANDED, Checkpoint, RunStore
from ddpg_sb3.zoo.algos import register
from ddpg_sb3.zoo.manager import ZooExperimentManager

PROGRESS_EVERY_S = 5.0


# Random state -------------------------------------------------------------------------------


def capture_random_state(model: BaseAlgorithm) -> dict[str, Any]:
    """Every random stream training draws from: Python's, NumPy's global one (replay sampling,
    OU noise), torch's (TD3 target noise, SAC), the action space's (warm-up actions) and each
    training env's (resets)."""
    env = model.get_env()
    assert env is not None
    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),  # noqa: NPY002  (SB3 samples from this one)
        "torch": th.get_rng_state(),
        "action_space": model.action_space.np_random.bit_generator.state,
        "envs": [g.bit_generator.state for g in env.get_attr("np_random")],
    }


def restore_random_state(model: BaseAlgorithm, state: dict[str, Any]) -> None:
    """Puts back what :func:`capture_random_state` saved, after SB3's ``load`` reseeded all."""
    random.setstate(state["python"])
    np.random.set_state(state["numpy"])  # noqa: NPY002
    th.set_rng_state(state["torch"])
    model.action_space.np_random.bit_generator.state = state["action_space"]
    env = model.get_env()
    assert env is not None
    if len(state["envs"]) != env.num_envs:
        raise RuntimeError(f"the checkpoint has {len(state['envs'])} envs, the run {env.num_envs}")
    for index, bit_state in enumerate(state["envs"]):
        generator = np.random.Generator(getattr(np.random, bit_state["bit_generator"])())
        generator.bit_generator.state = bit_state
        env.set_attr("np_random", generator, indices=[index])
    # load() seeded the envs for their next reset, which would undo the line above.
    env.unwrapped._reset_seeds()  # type: ignore[attr-defined]


# Evaluation -------------------------------------------------------------------------------


#: The share of a discounted return that a time limit may cut off and still count its step:
#: a step t with T - t steps to the limit misses gamma^(T-t) of its scale (0.05 = 300 steps at
#: gamma = 0.99).
VALUE_TAIL_SHARE = 0.05


def discounted_returns(rewards: list[float] | np.ndarray, gamma: float) -> np.ndarray:
    """G_t = r_t + gamma G_{t+1} for every step of an episode, with G after the last step 0."""
    returns, following = np.empty(len(rewards)), 0.0
    for t in range(len(rewards) - 1, -1, -1):
        following = rewards[t] + gamma * following
        returns[t] = following
    return returns


class ValueTrace:
    """The critic's estimate beside the return that followed, over evaluation episodes.

    For an algorithm with a deterministic actor and a critic (DDPG, TD3, PaperDDPG): at every
    step, Q(s_t, mu(s_t)) of the online critic (divided by PaperDDPG's ``reward_scale``), and at
    the episode's end the discounted return that followed each step, G_t = sum_k gamma^k r_{t+k}.
    A truncated episode's last steps are left out (their G_t misses more than
    ``VALUE_TAIL_SHARE`` of the return); a terminated episode keeps every step. Overestimation
    (Q above G) is what TD3's twin critics are built against (Fujimoto et al. 2018).
    """

    def __init__(self, model: BaseAlgorithm, n_envs: int) -> None:
        self.model = model
        self.gamma = float(model.gamma)
        self.scale = float(getattr(model, "reward_scale", 1.0))
        self.tail = int(np.ceil(np.log(VALUE_TAIL_SHARE) / np.log(self.gamma)))
        # Per env, the episode under way: its observations and rewards.
        self.open: list[tuple[list[Any], list[float]]] = [([], []) for _ in range(n_envs)]
        self.estimates: list[float] = []
        self.realized: list[float] = []

    @staticmethod
    def applies(model: BaseAlgorithm) -> bool:
        """Whether ``model`` has a deterministic actor and a critic to read (not SAC or PPO)."""
        return isinstance(model, TD3) and 0.0 < float(model.gamma) < 1.0

    def step(self, observations: Any, index: int, reward: float) -> None:
        """Records env ``index``'s step from ``observations`` (the batch before the step)."""
        single = (
            {key: value[index].copy() for key, value in observations.items()}
            if isinstance(observations, dict)
            else observations[index].copy()
        )
        states, rewards = self.open[index]
        states.append(single)
        rewards.append(float(reward))

    def end_episode(self, index: int, truncated: bool) -> None:
        states, rewards = self.open[index]
        self.open[index] = ([], [])
        realized = discounted_returns(rewards, self.gamma)
        counted = max(len(rewards) - self.tail, 0) if truncated else len(rewards)
        if counted == 0:
            return
        batch = (
            {key: np.stack([s[key] for s in states[:counted]]) for key in states[0]}
            if isinstance(states[0], dict)
            else np.stack(states[:counted])
        )
        policy = self.model.policy
        with th.no_grad():  # one batch per episode; eval mode: running batch-norm statistics
            obs, _ = policy.obs_to_tensor(batch)
            q = policy.critic.q1_forward(obs, policy.actor(obs)).squeeze(-1)
        self.estimates += (q.cpu().numpy() / self.scale).tolist()
        self.realized += realized[:counted].tolist()

    def means(self) -> tuple[float, float]:
        """(mean estimate, mean realized return) over the counted steps; NaN without any."""
        if not self.estimates:
            return float("nan"), float("nan")
        return float(np.mean(self.estimates)), float(np.mean(self.realized))


def evaluate(
    model: BaseAlgorithm, eval_env: VecEnv, episodes: int, seed: int
) -> tuple[list[float], list[int], list[float | None], ValueTrace | None]:
    """Returns, lengths and successes of ``episodes`` deterministic episodes, starting from
    ``seed``, and their :class:`ValueTrace` (None for an algorithm it does not apply to). An
    episode's success is its last step's ``info["is_success"]`` as a float, or None where that
    info has none (a task without success, or an episode a physics error ended)."""
    train_env = model.get_env()
    if train_env is not None:
        sync_envs_normalization(train_env, eval_env)  # the VecNormalize statistics, if any
    eval_env.seed(seed)
    successes: list[float | None] = []
    # Rewards of a VecNormalize'd env are scaled: the realized return would not be the task's.
    values = (
        ValueTrace(model, eval_env.num_envs)
        if ValueTrace.applies(model) and not isinstance(eval_env, VecNormalize)
        else None
    )

    def record_step(locals_: dict[str, Any], _globals: dict[str, Any]) -> None:
        # Called per env and step before evaluate_policy counts the episode; these are the
        # steps it counts as an episode's end (with a Monitor, only the real ends).
        info, index = locals_["info"], locals_["i"]
        if values is not None:
            values.step(locals_["observations"], index, locals_["reward"])
            if locals_["done"]:
                values.end_episode(index, truncated=bool(info.get("TimeLimit.truncated")))
        if locals_["done"] and ("episode" in info or not locals_["is_monitor_wrapped"]):
            success = info.get("is_success")
            successes.append(None if success is None else float(success))

    returns, lengths = evaluate_policy(
        model,
        eval_env,
        n_eval_episodes=episodes,
        deterministic=True,
        return_episode_rewards=True,
        warn=False,
        callback=record_step,
    )
    return (
        [float(r) for r in returns],  # type: ignore[union-attr]
        [int(n) for n in lengths],  # type: ignore[union-attr]
        successes,
        values,
    )


def success_rate(successes: list[float | None]) -> float:
    """The share of episodes that succeeded; NaN when none reports success (the task defines
    none). An episode without ``is_success`` among ones with it (ended by a physics error)
    counts as failed."""
    if all(s is None for s in successes):
        return float("nan")
    return float(np.mean([bool(s) for s in successes]))


class BenchCallback(BaseCallback):
    """Evaluates, checkpoints and reports progress of one run (see the module docstring).

    Args:
        run: the run's configuration.
        store: its folder.
        eval_env: the evaluation env (rl_zoo3's test env of this run).
        next_eval: the first step to evaluate at (0 for a new run).
        wall_offset: seconds this run already trained before this attempt.
        max_defer: how many steps a checkpoint may wait for an episode boundary.
        episode_log: the training-episode log (spec key ``episode_log``), or None.
    """

    def __init__(
        self,
        run: RunConfig,
        store: RunStore,
        eval_env: VecEnv,
        next_eval: int,
        wall_offset: float,
        max_defer: int,
        episode_log: EpisodeLog | None = None,
    ) -> None:
        super().__init__()
        self.episode_log = episode_log
        self.run, self.store, self.eval_env = run, store, eval_env
        self.next_eval = next_eval
        self.last_eval: int | None = None
        self.wall_offset = wall_offset
        self.max_defer = max_defer
        self.pending_since: int | None = None  # step of an evaluation awaiting its checkpoint
        self.at_boundary = False
        self.start = time.perf_counter()
        self.last_report = (self.start, 0)
        self.steps_per_s = 0.0

    def wall_time(self) -> float:
        return self.wall_offset + time.perf_counter() - self.start

    def _on_training_start(self) -> None:
        self.last_report = (time.perf_counter(), self.num_timesteps)
        self.report("running")

    def _on_step(self) -> bool:
        self.at_boundary = bool(np.all(self.locals["dones"]))
        if self.episode_log is not None and np.any(self.locals["dones"]):
            for row in self.episode_log.add_infos(self.locals["infos"]):
                row.update(step=self.num_timesteps, wall_time_s=round(self.wall_time(), 2))
                self.store.append_episode(row)
        now = time.perf_counter()
        if now - self.last_report[0] >= PROGRESS_EVERY_S:
            self.steps_per_s = (self.num_timesteps - self.last_report[1]) / (
                now - self.last_report[0]
            )
            self.last_report = (now, self.num_timesteps)
            self.report("running")
        return True

    def _on_rollout_start(self) -> None:
        step = self.num_timesteps
        if step >= self.next_eval:
            self.evaluate()
            if step > 0:
                self.pending_since = self.pending_since if self.pending_since is not None else step
        if self.pending_since is not None and (
            self.at_boundary or step - self.pending_since >= self.max_defer
        ):
            self.checkpoint(reset_envs=True)
            self.pending_since = None

    def _on_training_end(self) -> None:
        if self.last_eval != self.num_timesteps:
            self.evaluate()  # the last evaluation is always at the final step
        self.checkpoint(reset_envs=False)
        self.report("finished")

    def evaluate(self) -> None:
        step = self.num_timesteps
        returns, lengths, successes, values = evaluate(
            self.model, self.eval_env, self.run.eval_episodes, self.run.eval_seed
        )
        value_estimate, value_realized = (nan, nan) if values is None else values.means()
        self.store.append_evaluation(
            {
                "algo": self.run.name,
                "env": self.run.env_id,
                "seed": self.run.seed,
                "step": step,
                "return": float(np.mean(returns)),
                "return_std": float(np.std(returns)),
                "episodes": len(returns),
                "episode_length": float(np.mean(lengths)),
                "wall_time_s": round(self.wall_time(), 2),
                "success_rate": success_rate(successes),
                "value_estimate": value_estimate,
                "value_realized": value_realized,
            }
        )
        self.last_eval = step
        while self.next_eval <= step:
            self.next_eval += self.run.eval_every

    def checkpoint(self, reset_envs: bool) -> None:
        """Saves a complete checkpoint; with ``reset_envs``, then resets the training envs at
        the point where a run resumed from it resets them (see the module docstring)."""
        model = self.model
        random_state = capture_random_state(model)
        if reset_envs and model.action_noise is not None:
            model.action_noise.reset()  # saved reset, as the resumed run's learn() resets it
        with self.store.new_checkpoint(self.num_timesteps) as checkpoint:
            model.save(checkpoint.model)
            if hasattr(model, "save_replay_buffer") and model.replay_buffer is not None:
                model.save_replay_buffer(checkpoint.replay_buffer)
            vec_normalize = model.get_vec_normalize_env()
            if vec_normalize is not None:
                vec_normalize.save(str(checkpoint.vecnormalize))
            save_to_pkl(
                checkpoint.state,
                {
                    "random": random_state,
                    "wall_time_s": self.wall_time(),
                    "next_eval": self.next_eval,
                    "episode_log": self.episode_log.state() if self.episode_log else None,
                },
            )
        if reset_envs:
            env = model.get_env()
            assert env is not None
            model._last_obs = env.reset()  # type: ignore[assignment]
            model._last_episode_starts = np.ones((env.num_envs,), dtype=bool)
            if vec_normalize is not None:
                model._last_original_obs = vec_normalize.get_original_obs()
        self.at_boundary = False

    def report(self, status: str) -> None:
        self.store.write_progress(
            {
                "status": status,
                "step": self.num_timesteps,
                "budget": self.run.budget,
                "steps_per_s": round(self.steps_per_s, 1),
                "wall_time_s": round(self.wall_time(), 1),
            }
        )


# One run -------------------------------------------------------------------------------------


def _max_defer(run: RunConfig, n_envs: int, model: BaseAlgorithm) -> int:
    """Steps a checkpoint may wait for all envs to be at an episode boundary: one episode
    (envs stepped in lockstep under one time limit get there together). A HER buffer must
    never see an episode cut short, so it always waits."""
    if isinstance(getattr(model, "replay_buffer", None), HerReplayBuffer):
        return sys.maxsize
    limit = gym.spec(run.env_id).max_episode_steps
    return (int(limit) if limit else run.eval_every) * n_envs


def _manager(run: RunConfig, store: RunStore, checkpoint: Checkpoint | None) -> Any:
    entry = {**copy.deepcopy(run.hyperparams), "n_timesteps": run.budget}
    config = store.write_zoo_config(run.env_id, entry)
    args = argparse.Namespace(**{k: v for k, v in run.record().items() if k != "hyperparams"})
    return ZooExperimentManager(
        args,
        run.algo,
        run.env_id,
        log_folder=str(store.zoo_dir),
        n_timesteps=run.budget,
        eval_freq=-1,  # evaluations are BenchCallback's
        save_freq=-1,  # and so are checkpoints
        config=str(config),
        seed=run.seed,
        trained_agent=str(checkpoint.model) if checkpoint else "",
        verbose=1,
        device=run.device,
    )


def no_checkpoint_message(store: RunStore, run: RunConfig) -> str:
    return (
        f"{store.folder} finished {store.done()['steps']} steps but has no checkpoint to "  # type: ignore[index]
        f"continue to {run.budget} from (checkpoints stay on the machine that ran it; a clone "
        "of committed results has none): run it there, or move the folder away to rerun it "
        "from step 0"
    )


def train(run: RunConfig, store: RunStore, log: Callable[[str], None] = print) -> dict[str, Any]:
    """Trains ``run`` to its budget in this process, resuming from the folder's last
    checkpoint; returns what ``done.json`` records. Output goes to ``log`` and stdout."""
    register()
    th.set_num_threads(1)  # one CPU per run (two threads on two busy cores are much slower)
    status = store.status(run.budget)
    if status.state == FINISHED and status.marked_done:
        return store.done()  # type: ignore[return-value]
    if status.state == FINISHED:
        # A finished run whose done.json a kill prevented (or a smaller budget now).
        info = {"steps": status.step, "budget": run.budget, "resumed_from": status.step}
        store.mark_done(info)
        return info
    if status.state == STRANDED:
        raise RuntimeError(no_checkpoint_message(store, run))
    checkpoint = status.checkpoint
    store.clear_done()
    dropped = store.keep_evaluations_until(checkpoint.step if checkpoint else -1)
    if dropped:
        log(
            f"{run.key}: {len(dropped)} evaluation(s) after the last checkpoint "
            f"(steps {[r['step'] for r in dropped]}) are redone by this resume"
        )
    if run.episode_log:
        dropped = store.keep_episodes_until(checkpoint.step if checkpoint else -1)
        if dropped:
            log(
                f"{run.key}: {len(dropped)} training episode(s) after the last checkpoint "
                f"(episodes {dropped[0]['episode']} to {dropped[-1]['episode']}) are redone"
            )
    store.append_attempt({"from_step": checkpoint.step if checkpoint else 0})

    manager = _manager(run, store, checkpoint)
    model, _ = manager.setup_experiment()
    eval_env = manager.create_envs(1, eval_env=True)
    saved: dict[str, Any] = {"wall_time_s": 0.0, "next_eval": 0}
    if checkpoint is not None:
        saved = load_from_pkl(checkpoint.state)
        restore_random_state(model, saved["random"])
        log(f"{run.key}: resuming at step {model.num_timesteps} of {run.budget}")
    episode_log = None
    if run.episode_log:
        if checkpoint is not None and saved.get("episode_log") is None:
            raise RuntimeError(f"{checkpoint.folder} has no episode log to continue")
        episode_log = EpisodeLog(model.n_envs, saved.get("episode_log"))
    callback = BenchCallback(
        run,
        store,
        eval_env,
        next_eval=saved["next_eval"],
        wall_offset=saved["wall_time_s"],
        max_defer=_max_defer(run, manager.n_envs, model),
        episode_log=episode_log,
    )
    start = time.perf_counter()
    start_step = model.num_timesteps
    try:
        model.learn(
            run.budget - model.num_timesteps,
            callback=callback,
            reset_num_timesteps=checkpoint is None,
        )
    finally:
        eval_env.close()
        if model.get_env() is not None:
            model.get_env().close()  # type: ignore[union-attr]
    seconds = time.perf_counter() - start
    info = {
        "steps": model.num_timesteps,
        "budget": run.budget,
        "resumed_from": start_step,
        "attempt_seconds": round(seconds, 1),
        "attempt_steps_per_s": round((model.num_timesteps - start_step) / max(seconds, 1e-9), 1),
        "wall_time_s": round(callback.wall_time(), 1),
    }
    store.mark_done(info)
    return info


def execute_run(run: RunConfig, folder: str, command: str | None = None) -> dict[str, Any]:
    """Runs one run in its folder with output to its ``log.txt``; the function Ray executes
    (one CPU each). Writes ``error.txt`` and raises again when the run fails."""
    store = RunStore(folder)
    with store.exclusive():
        return _execute(run, store, command)


def _execute(run: RunConfig, store: RunStore, command: str | None) -> dict[str, Any]:
    recorded = store.config()
    if recorded is not None and run.differences(recorded["config"]):
        raise RuntimeError(
            f"{store.folder} holds a run with another configuration: "
            + "; ".join(run.differences(recorded["config"]))
        )
    store.write_config(run.record(), command or command_line())
    # Building the env and loading a checkpoint (with its replay buffer) can take a minute
    # before training reports "running": the progress line counts the run meanwhile.
    store.write_progress({"status": "starting", "budget": run.budget})
    with store.logging_to_file():
        try:
            return train(run, store)
        except BaseException:
            store.write_error(traceback.format_exc())
            store.write_progress({"status": "failed", "budget": run.budget})
            raise
