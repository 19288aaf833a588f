"""The pixel observations feed SB3's image policies as they are (no transpose wrapper)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.wrappers import PIXELS_KEY, make_pixel_env

sb3 = pytest.importorskip("stable_baselines3")


@pytest.mark.parametrize(
    ("policy", "keep_state"), [("CnnPolicy", False), ("MultiInputPolicy", True)]
)
def test_sb3_ddpg_collects_and_acts_on_pixels(policy, keep_state):
    env = make_pixel_env("ddpg_envs/CartpoleSwingup-v0", keep_state=keep_state)
    # Collection only (no gradient steps: a CPU conv net would make this test slow).
    model = sb3.DDPG(policy, env, buffer_size=32, learning_starts=100, seed=0)
    assert "VecTransposeImage" not in type(model.env).__name__  # channel-first already
    model.learn(12)
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)  # a forward pass of the image policy
    assert action.shape == (1,) and np.all(np.abs(action) <= 1)
    # The buffer holds the frames as uint8 at the observation's shape: nothing was converted.
    stored = model.replay_buffer.observations
    stored = stored[PIXELS_KEY] if keep_state else stored
    assert stored.dtype == np.uint8 and stored.shape[-3:] == (9, 64, 64)
    assert stored[: model.replay_buffer.pos].std() > 5
    env.close()


def test_observation_space_is_an_sb3_channel_first_image():
    preprocessing = pytest.importorskip("stable_baselines3.common.preprocessing")
    env = gym.make("ddpg_envs/CartpoleSwingupPixels-v0")
    assert preprocessing.is_image_space(env.observation_space)
    assert preprocessing.is_image_space_channels_first(env.observation_space)
    env.close()
