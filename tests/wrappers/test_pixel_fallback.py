"""The render() fallback of the pixel-source protocol: envs without render_pixels()."""

from __future__ import annotations

import importlib.util

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.registry import pixel_env_ids
from ddpg_envs.wrappers import PixelObservation, unstack_frames

GYM_TASK = "InvertedPendulum-v5"  # gymnasium's own MuJoCo env: render() only


def test_gymnasium_env_renders_through_render_at_the_target_size():
    env = PixelObservation(gym.make(GYM_TASK, render_mode="rgb_array", width=64, height=64))
    obs, _ = env.reset(seed=0)
    assert obs.shape == (9, 64, 64) and obs.dtype == np.uint8
    obs, reward, *_ = env.step(np.ones(1, np.float32))
    frames = unstack_frames(obs)
    assert frames[0].std() > 5
    assert np.any(frames[0] != frames[2])  # the pendulum moved between sub-steps
    assert reward == 3.0  # InvertedPendulum pays 1 per step alive: three sub-steps summed
    env.close()


def test_fallback_needs_rgb_array_the_right_size_and_no_camera():
    with pytest.raises(ValueError, match='render_mode="rgb_array"'):
        PixelObservation(gym.make(GYM_TASK))
    with pytest.raises(ValueError, match="camera"):
        PixelObservation(gym.make(GYM_TASK, render_mode="rgb_array", width=64, height=64), camera=0)
    env = PixelObservation(gym.make(GYM_TASK, render_mode="rgb_array", width=32, height=32))
    with pytest.raises(ValueError, match="expected an RGB image of shape"):
        env.reset(seed=0)
    env.close()


@pytest.mark.skipif(importlib.util.find_spec("pybullet") is None, reason="pybullet missing")
def test_jenga_pixel_ids_render_with_tinyrenderer():
    ids = pixel_env_ids("bullet")
    assert "ddpg_envs/JengaPixels-v0" in ids
    env = gym.make("ddpg_envs/JengaPixels-v0")
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    obs, *_ = env.step(env.action_space.sample())
    frames = unstack_frames(obs)
    assert frames[0].std() > 10
    assert np.any(frames[0] != frames[2])  # the arm moves between sub-steps
    with pytest.raises(ValueError, match="render_mode"):
        gym.make("ddpg_envs/JengaPixels-v0", render_mode="human")
    env.close()
