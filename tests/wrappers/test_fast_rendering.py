"""The fast renderer behind render_pixels(): faster, and it leaves the model and render() alone."""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.mujoco import mujoco

TASK = "ddpg_envs/CartpoleSwingup-v0"
SIZE = 64


def context_settings(model: mujoco.MjModel) -> tuple:
    vis = model.vis
    planes = model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
    return (
        vis.quality.offsamples,
        vis.quality.shadowsize,
        vis.quality.numslices,
        vis.quality.numstacks,
        vis.quality.numquads,
        vis.global_.offwidth,
        vis.global_.offheight,
        tuple(model.geom_size[planes, 2]),
    )


def test_fast_context_leaves_the_model_and_full_quality_render_unchanged():
    env = gym.make(TASK, render_mode="rgb_array", width=SIZE, height=SIZE)
    env.reset(seed=0)
    model = env.unwrapped.physics.model
    before = context_settings(model)
    fast = env.unwrapped.render_pixels(SIZE, SIZE).copy()
    assert context_settings(model) == before
    full_after_fast = env.render()  # its context is made after the fast one

    fresh = gym.make(TASK, render_mode="rgb_array", width=SIZE, height=SIZE)
    fresh.reset(seed=0)
    np.testing.assert_array_equal(full_after_fast, fresh.render())
    assert np.any(fast != full_after_fast)  # two qualities: no skybox, shadow or reflection
    env.close()
    fresh.close()


def test_fast_frames_are_many_times_faster_than_full_quality():
    env = gym.make(TASK, render_mode="rgb_array", width=SIZE, height=SIZE)
    env.reset(seed=0)
    base = env.unwrapped

    def seconds_per_frame(draw, n: int) -> float:
        draw()  # makes the context
        start = time.process_time()
        for _ in range(n):
            draw()
        return (time.process_time() - start) / n

    full = seconds_per_frame(env.render, 3)
    fast = seconds_per_frame(lambda: base.render_pixels(SIZE, SIZE), 30)
    # ~50x measured here (the shadow map); 5x leaves room for a busy machine.
    assert full / fast > 5, f"fast {1 / fast:.0f} frames/s vs full {1 / full:.0f} frames/s"
    env.close()


def test_changing_size_or_camera_remakes_the_one_fast_renderer():
    env = gym.make(TASK)
    env.reset(seed=0)
    base = env.unwrapped
    assert base.render_pixels(32, 48).shape == (48, 32, 3)
    fixed = base.render_pixels(SIZE, SIZE).copy()
    track = base.render_pixels(SIZE, SIZE, camera="track")
    assert track.shape == (SIZE, SIZE, 3) and np.any(track != fixed)
    out = np.empty((SIZE, SIZE, 3), np.uint8)
    assert base.render_pixels(SIZE, SIZE, out=out) is out
    np.testing.assert_array_equal(out, fixed)
    env.close()


@pytest.mark.parametrize("env_id", ["ddpg_envs/Cheetah-v0", "ddpg_envs/CartpoleSwingup-v0"])
def test_frames_show_the_state_after_the_step_not_before(env_id):
    # mj_step leaves body poses at the start of its last substep; a frame must show the state
    # the agent is given, i.e. what a fresh forward pass of the same qpos/qvel draws.
    stepped = gym.make(env_id).unwrapped
    stepped.reset(seed=0)
    for _ in range(10):
        stepped.step(np.full(stepped.action_space.shape, 0.8, dtype=np.float32))
    frame = stepped.render_pixels(64, 64).copy()
    fresh = gym.make(env_id).unwrapped
    fresh.reset(seed=1)
    fresh.physics.set_state(stepped.physics.data.qpos, stepped.physics.data.qvel)
    np.testing.assert_array_equal(frame, fresh.render_pixels(64, 64))
    stepped.close()
    fresh.close()
