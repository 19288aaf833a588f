"""rl_zoo3's ``ExperimentManager`` with what this project's runs need on top.

- Action noise written as a YAML mapping (``action_noise: {type: ornstein-uhlenbeck, ...}``) is
  converted once the action space is known, with the right ``dt`` (rl_zoo3's ``noise_type``
  strings build SB3's OU noise with dt=0.01).
- ``--save-freq`` checkpoints also save the replay buffer when ``--save-replay-buffer`` is given
  (rl_zoo3 saves it only at the end of a run, so a killed run could not resume with it), and
  ``-i rl_model_<N>_steps.zip`` loads the buffer saved with that checkpoint; checkpoints
  always save ``VecNormalize`` statistics (PPO's configs normalize), and ``-i`` loads them.
- ``-i`` resumes: training continues the step counter of the loaded model and runs only the part
  of the budget (``n_timesteps`` or ``-n``) that is left, instead of the whole budget again.

A second run never overwrites a first: rl_zoo3 gives every run a new folder
``<log folder>/<algo>/<env>_<id + 1>``, and a resumed run is a new run with a new folder.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from typing import Any

from rl_zoo3.exp_manager import ExperimentManager
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from ddpg_sb3.zoo.algos import action_noise_from_mapping

CHECKPOINT_RE = re.compile(r"^(?P<prefix>.+)_(?P<steps>\d+)_steps\.zip$")


def checkpoint_companion(model_path: str, kind: str) -> str | None:
    """A file SB3's ``CheckpointCallback`` saved beside the checkpoint ``model_path``, if it
    exists: ``kind`` ``"replay_buffer"`` or ``"vecnormalize"`` (``rl_model_<N>_steps.zip`` ->
    ``rl_model_<kind>_<N>_steps.pkl``)."""
    match = CHECKPOINT_RE.match(os.path.basename(model_path))
    if match is None:
        return None
    name = f"{match['prefix']}_{kind}_{match['steps']}_steps.pkl"
    path = os.path.join(os.path.dirname(model_path), name)
    return path if os.path.isfile(path) else None


class ZooExperimentManager(ExperimentManager):
    """``ExperimentManager`` with YAML noise mappings, checkpointed replay buffers and resume."""

    def _preprocess_action_noise(
        self, hyperparams: dict[str, Any], saved_hyperparams: dict[str, Any], env: VecEnv
    ) -> dict[str, Any]:
        hyperparams = super()._preprocess_action_noise(hyperparams, saved_hyperparams, env)
        spec = hyperparams.get("action_noise")
        if isinstance(spec, Mapping):
            hyperparams["action_noise"] = action_noise_from_mapping(
                spec, self.n_actions, env.num_envs
            )
            if self.verbose > 0:
                print(f"Applying action noise {dict(spec)}")
        return hyperparams

    def _preprocess_hyperparams(
        self, hyperparams: dict[str, Any]
    ) -> tuple[dict[str, Any], Any, list[BaseCallback], Any]:
        result = super()._preprocess_hyperparams(hyperparams)
        # rl_zoo3 2.9.2 gives a config's env_kwargs to the training env only: its evaluation
        # env keeps the command line's (empty) ones and would evaluate another task variant.
        if self._eval_env_kwargs_args is None:
            self.eval_env_kwargs = self.env_kwargs
        return result

    def create_callbacks(self) -> None:
        super().create_callbacks()
        for callback in self.callbacks:
            if isinstance(callback, CheckpointCallback):
                callback.save_replay_buffer = self.save_replay_buffer
                # Observation statistics are part of the policy's input: a run resumed without
                # them would silently see differently scaled observations.
                callback.save_vecnormalize = True

    def _maybe_normalize(self, env: VecEnv, eval_env: bool) -> VecEnv:
        # rl_zoo3 only looks for the end-of-run <env>/vecnormalize.pkl.
        stats = checkpoint_companion(self.trained_agent, "vecnormalize")
        if stats is None:
            return super()._maybe_normalize(env, eval_env)
        print(f"Loading the checkpoint's VecNormalize statistics {stats}")
        env = VecNormalize.load(stats, env)
        if eval_env:
            env.training = False
            env.norm_reward = False
        return env

    def _load_pretrained_agent(self, hyperparams: dict[str, Any], env: VecEnv) -> BaseAlgorithm:
        model = super()._load_pretrained_agent(hyperparams, env)
        # rl_zoo3 only looks for the end-of-run ``replay_buffer.pkl``.
        buffer_path = checkpoint_companion(self.trained_agent, "replay_buffer")
        if buffer_path is not None and hasattr(model, "load_replay_buffer"):
            print(f"Loading the checkpoint's replay buffer {buffer_path}")
            model.load_replay_buffer(buffer_path, truncate_last_traj=self.truncate_last_trajectory)
        return model

    def learn(self, model: BaseAlgorithm) -> None:
        if not self.continue_training:
            super().learn(model)
            return
        done = model.num_timesteps
        remaining = self.n_timesteps - done
        print(f"Resuming at step {done}: {max(remaining, 0)} of {self.n_timesteps} steps left")
        if remaining <= 0:
            return
        # rl_zoo3's learn() calls model.learn(n), which restarts the step counter: this is the
        # same call (callbacks, log interval, clean-up) with the counter kept, so schedules,
        # checkpoint names and logs continue where the run stopped.
        kwargs: dict[str, Any] = {}
        if self.log_interval > -1:
            kwargs["log_interval"] = self.log_interval
        elif self.log_interval < -1:
            kwargs["log_interval"] = None
        if self.callbacks:
            kwargs["callback"] = self.callbacks
        try:
            model.learn(remaining, reset_num_timesteps=False, **kwargs)
        except KeyboardInterrupt:
            pass  # as rl_zoo3: the model is still saved
        finally:
            if self.callbacks:
                self.callbacks[0].on_training_end()
            if model.env is not None:
                model.env.close()
