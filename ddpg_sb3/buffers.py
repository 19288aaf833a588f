"""A replay buffer that stores every observation once, for pixel observations.

SB3's ``ReplayBuffer`` keeps ``observations`` and ``next_observations``: two copies of every
frame (a 1e6 buffer of 9x64x64 uint8 observations is 74 GB). Its ``optimize_memory_usage`` keeps
one copy by reading the next observation from the following slot, but then a time-limit
truncation (where the next observation is the episode's last one, not the reset one) is lost,
which is why SB3 refuses ``handle_timeout_termination`` with it.

``PixelReplayBuffer`` reads the next observation from the following slot too, and stores the next
observation separately only where the following slot does not hold it: at every episode end
(terminated or truncated, so samples are identical to SB3's naive buffer) and wherever the
stream of ``add`` calls is not contiguous (e.g. the env was reset between two ``learn`` calls).
The newest transition's next observation is kept aside until the following ``add``, so every
stored transition can be sampled.

Memory per transition: ``obs_bytes * (1 + 1 / mean_episode_length)`` plus the action
(4 bytes per dimension), reward, done and timeout (4 bytes each) and a 1-byte flag. For 9x64x64
uint8 observations and 1000-step episodes that is about 36.9 KB, against 73.8 KB for the naive
buffer.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.buffers import BaseBuffer, ReplayBuffer
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from stable_baselines3.common.vec_env import VecNormalize


class PixelReplayBuffer(ReplayBuffer):
    """Replay buffer storing each observation once and handling truncation correctly.

    Samples are the same as those of SB3's ``ReplayBuffer`` with ``optimize_memory_usage=False``
    and the same ``handle_timeout_termination``.

    :param buffer_size: capacity in transitions (over all envs)
    :param observation_space: observation space (a ``Box``; Dict spaces are not supported)
    :param action_space: action space
    :param device: torch device of the sampled tensors
    :param n_envs: number of parallel environments
    :param optimize_memory_usage: must be False: this buffer is the memory-optimized one
    :param handle_timeout_termination: do not treat time-limit truncations as terminal
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        device: Any = "auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = False,
        handle_timeout_termination: bool = True,
    ) -> None:
        if optimize_memory_usage:
            raise ValueError(
                "PixelReplayBuffer already stores each observation once; "
                "leave optimize_memory_usage=False"
            )
        if not isinstance(observation_space, spaces.Box):
            raise TypeError(
                f"PixelReplayBuffer needs a Box observation space, got {observation_space}"
            )
        # ReplayBuffer.__init__ would allocate next_observations: set up the base buffer only.
        BaseBuffer.__init__(
            self, buffer_size, observation_space, action_space, device, n_envs=n_envs
        )
        self.buffer_size = max(buffer_size // n_envs, 1)
        self.optimize_memory_usage = False
        self.handle_timeout_termination = handle_timeout_termination

        shape = (self.buffer_size, self.n_envs)
        # np.zeros reserves address space only: pages are committed as the buffer fills.
        self.observations = np.zeros((*shape, *self.obs_shape), dtype=observation_space.dtype)
        self.actions = np.zeros(
            (*shape, self.action_dim), dtype=self._maybe_cast_dtype(action_space.dtype)
        )
        self.rewards = np.zeros(shape, dtype=np.float32)
        self.dones = np.zeros(shape, dtype=np.float32)
        self.timeouts = np.zeros(shape, dtype=np.float32)
        # Where observations[(pos + 1) % size, env] is not the next observation of (pos, env).
        self.has_explicit_next = np.zeros(shape, dtype=bool)
        self.explicit_next: dict[tuple[int, int], np.ndarray] = {}
        # Next observation of the newest transition, per env (its slot is not written yet).
        self.pending_next = np.zeros((self.n_envs, *self.obs_shape), dtype=observation_space.dtype)
        self._newest = -1  # slot of the newest transition, -1 when empty

    @property
    def obs_nbytes(self) -> int:
        """Bytes of one observation."""
        return int(np.prod(self.obs_shape)) * np.dtype(self.observation_space.dtype).itemsize

    def bytes_per_transition(self) -> float:
        """Bytes per stored transition, counting the separately stored next observations."""
        fixed = (
            self.observations.nbytes
            + self.actions.nbytes
            + self.rewards.nbytes
            + self.dones.nbytes
            + self.timeouts.nbytes
            + self.has_explicit_next.nbytes
        ) / (self.buffer_size * self.n_envs)
        stored = max(self.size() * self.n_envs, 1)
        return fixed + len(self.explicit_next) * self.obs_nbytes / stored

    def nbytes(self) -> int:
        """Bytes used now (arrays at full capacity plus the separately stored observations)."""
        arrays = (
            self.observations,
            self.actions,
            self.rewards,
            self.dones,
            self.timeouts,
            self.has_explicit_next,
            self.pending_next,
        )
        return sum(a.nbytes for a in arrays) + len(self.explicit_next) * self.obs_nbytes

    def _set_explicit(self, pos: int, env: int, next_obs: np.ndarray) -> None:
        self.has_explicit_next[pos, env] = True
        self.explicit_next[(pos, env)] = np.array(next_obs, dtype=self.observation_space.dtype)

    def add(
        self,
        obs: np.ndarray,
        next_obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        done: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        obs = np.asarray(obs).reshape((self.n_envs, *self.obs_shape))
        next_obs = np.asarray(next_obs).reshape((self.n_envs, *self.obs_shape))
        done = np.asarray(done).reshape(self.n_envs)
        action = np.asarray(action).reshape((self.n_envs, self.action_dim))

        # The previous newest transition's next observation lands in this slot: keep it aside
        # where this obs is not it (an episode end, or a non-contiguous stream).
        if self._newest >= 0:
            for env in range(self.n_envs):
                prev_next = self.pending_next[env]
                if not self.has_explicit_next[self._newest, env] and not np.array_equal(
                    prev_next, obs[env]
                ):
                    self._set_explicit(self._newest, env, prev_next)

        # Overwrite the oldest transition of this slot.
        pos = self.pos
        for env in np.flatnonzero(self.has_explicit_next[pos]):
            del self.explicit_next[(pos, int(env))]
        self.has_explicit_next[pos] = False

        self.observations[pos] = obs
        self.actions[pos] = action
        self.rewards[pos] = np.asarray(reward).reshape(self.n_envs)
        self.dones[pos] = done
        if self.handle_timeout_termination:
            self.timeouts[pos] = [info.get("TimeLimit.truncated", False) for info in infos]
        # At an episode end the next observation is the terminal one, never the reset one that
        # the next add writes to the following slot.
        for env in np.flatnonzero(done):
            self._set_explicit(pos, int(env), next_obs[env])
        self.pending_next[:] = next_obs

        self._newest = pos
        self.pos += 1
        if self.pos == self.buffer_size:
            self.full = True
            self.pos = 0

    def reset(self) -> None:
        super().reset()
        self.has_explicit_next[:] = False
        self.explicit_next.clear()
        self._newest = -1

    def _next_observations(self, batch_inds: np.ndarray, env_indices: np.ndarray) -> np.ndarray:
        next_obs = self.observations[(batch_inds + 1) % self.buffer_size, env_indices]
        newest = (batch_inds == self._newest) & ~self.has_explicit_next[batch_inds, env_indices]
        if newest.any():
            next_obs[newest] = self.pending_next[env_indices[newest]]
        for i in np.flatnonzero(self.has_explicit_next[batch_inds, env_indices]):
            next_obs[i] = self.explicit_next[(int(batch_inds[i]), int(env_indices[i]))]
        return next_obs

    def _get_samples(
        self, batch_inds: np.ndarray, env: VecNormalize | None = None
    ) -> ReplayBufferSamples:
        # SB3's global RNG, as in ReplayBuffer (seeded by the algorithm's set_random_seed).
        env_indices = np.random.randint(0, high=self.n_envs, size=(len(batch_inds),))  # noqa: NPY002
        data = (
            self._normalize_obs(self.observations[batch_inds, env_indices], env),
            self.actions[batch_inds, env_indices],
            self._normalize_obs(self._next_observations(batch_inds, env_indices), env),
            # Only terminations end the bootstrap: time-limit truncations do not.
            (
                self.dones[batch_inds, env_indices] * (1 - self.timeouts[batch_inds, env_indices])
            ).reshape(-1, 1),
            self._normalize_reward(self.rewards[batch_inds, env_indices].reshape(-1, 1), env),
        )
        return ReplayBufferSamples(*tuple(map(self.to_torch, data)))
