"""PixelReplayBuffer: the same samples as SB3's naive buffer, with one copy of each frame."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from sb3_helpers import TinyImageEnv
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.vec_env import DummyVecEnv

from ddpg_sb3 import PaperDDPG, PixelReplayBuffer


def _record(buffers: list[ReplayBuffer], n_steps: int, seed: int = 0) -> dict[str, int]:
    """Feed the same vectorized stream to every buffer, as SB3's ``_store_transition`` does."""
    venv = DummyVecEnv([lambda: gym.wrappers.TimeLimit(TinyImageEnv(shape=(3, 4, 4)), 6)] * 2)
    venv.seed(seed)
    venv.action_space.seed(seed)
    obs = venv.reset()
    counts = {"terminated": 0, "truncated": 0}
    for step in range(n_steps):
        action = np.stack([venv.action_space.sample() for _ in range(2)])
        new_obs, reward, dones, infos = venv.step(action)
        next_obs = new_obs.copy()
        for i, done in enumerate(dones):
            if done:
                next_obs[i] = infos[i]["terminal_observation"]
                counts["truncated" if infos[i].get("TimeLimit.truncated") else "terminated"] += 1
        for buffer in buffers:
            buffer.add(obs, next_obs, action, reward, dones, infos)
        obs = new_obs
        if step % 5 == 4:
            _assert_same_samples(*buffers)
    return counts


def _assert_same_samples(pixel: PixelReplayBuffer, naive: ReplayBuffer) -> None:
    size = naive.size()
    assert pixel.size() == size
    inds = np.repeat(np.arange(size), 2)
    for seed in range(3):  # each call draws the env index of every sample
        np.random.seed(seed)  # noqa: NPY002 (the buffers draw env indices from it)
        ours = pixel._get_samples(inds)
        np.random.seed(seed)  # noqa: NPY002 (the buffers draw env indices from it)
        theirs = naive._get_samples(inds)
        for name, a, b in zip(theirs._fields, ours, theirs, strict=True):
            if b is not None:
                assert th.equal(a, b), name


def test_same_samples_as_naive_buffer_with_truncations_and_wraparound():
    space = TinyImageEnv(shape=(3, 4, 4)).observation_space
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    pixel = PixelReplayBuffer(40, space, action_space, device="cpu", n_envs=2)
    naive = ReplayBuffer(
        40, space, action_space, device="cpu", n_envs=2, handle_timeout_termination=True
    )
    counts = _record([pixel, naive], n_steps=97)
    assert pixel.full and counts["truncated"] > 5 and counts["terminated"] > 0
    # Truncated transitions bootstrap (done masked), and their next obs is the last frame.
    trunc = naive.timeouts.astype(bool)
    assert trunc.any()
    np.testing.assert_array_equal(pixel.timeouts, naive.timeouts)
    assert not hasattr(pixel, "next_observations")


def test_non_contiguous_stream_keeps_the_given_next_observation():
    space = TinyImageEnv(shape=(3, 4, 4)).observation_space
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    pixel = PixelReplayBuffer(10, space, action_space, device="cpu")
    naive = ReplayBuffer(10, space, action_space, device="cpu")
    rng = np.random.default_rng(0)
    frames = rng.integers(0, 256, (6, 1, 3, 4, 4), dtype=np.uint8)
    no_done, info = np.zeros(1), [{}]
    for buffer in (pixel, naive):
        buffer.add(frames[0], frames[1], np.zeros((1, 2)), np.zeros(1), no_done, info)
        # The env was reset between two learn() calls: the next add does not start at frames[1].
        buffer.add(frames[4], frames[5], np.zeros((1, 2)), np.zeros(1), no_done, info)
    _assert_same_samples(pixel, naive)
    np.testing.assert_array_equal(
        pixel._next_observations(np.array([0, 1]), np.zeros(2, int))[0], frames[1, 0]
    )


def test_memory_per_transition_is_one_observation():
    space = gym.spaces.Box(0, 255, (9, 64, 64), np.uint8)
    action_space = gym.spaces.Box(-1.0, 1.0, (6,), np.float32)
    pixel = PixelReplayBuffer(1_000, space, action_space, device="cpu")
    naive = ReplayBuffer(1_000, space, action_space, device="cpu")
    obs_bytes = 9 * 64 * 64
    assert pixel.observations.nbytes == 1_000 * obs_bytes
    # An empty buffer: one observation, 6 action floats, reward/done/timeout, one flag byte.
    assert pixel.bytes_per_transition() == obs_bytes + 6 * 4 + 3 * 4 + 1
    naive_bytes = (
        sum(
            a.nbytes
            for a in (
                naive.observations,
                naive.next_observations,
                naive.actions,
                naive.rewards,
                naive.dones,
            )
        )
        / 1_000
    )
    assert pixel.bytes_per_transition() < 0.51 * naive_bytes


def test_optimize_memory_usage_is_rejected():
    space = TinyImageEnv().observation_space
    with pytest.raises(ValueError, match="optimize_memory_usage"):
        PixelReplayBuffer(10, space, gym.spaces.Box(-1, 1, (2,)), optimize_memory_usage=True)


def test_pixel_model_trains_with_the_pixel_buffer(tmp_path):
    env = gym.wrappers.TimeLimit(TinyImageEnv(), 10)
    model = PaperDDPG("PaperCnnPolicy", env, buffer_size=200, learning_starts=20, seed=0)
    assert isinstance(model.replay_buffer, PixelReplayBuffer)
    model.learn(60)
    assert model._n_updates == 40
    bn = model.critic.features_extractor.cnn[0]
    assert bn.num_batches_tracked.item() == model._n_updates
    obs = model.observation_space.sample()
    action = model.predict(obs)[0]
    model.save(tmp_path / "pixels.zip")
    np.testing.assert_array_equal(PaperDDPG.load(tmp_path / "pixels.zip").predict(obs)[0], action)
