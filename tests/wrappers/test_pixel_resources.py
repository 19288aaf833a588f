"""GL contexts and processes: one context per env freed on close(), rendering in vec-env workers."""

from __future__ import annotations

import gc
import os

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.cartpole import Cartpole
from ddpg_envs.mujoco.env import MujocoTaskEnv
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.wrappers import PixelObservation, unstack_frames

PIXEL_ID = "ddpg_envs/CartpoleBalancePixels-v0"
CYCLES = 200
# One 64x64 context of the cart-pole costs ~20 MB of RSS with llvmpipe (measured by leaking
# 10 of them). Growth over 200 cycles beyond this would mean a context or buffer leaks.
RSS_SLACK_MB = 40

# The cart-pole's bodies, joints and motor without its textures: with llvmpipe every texture
# costs ~60 ms of shader compilation per new GL context, which would make 200 cycles of the
# registered model take a minute. Contexts are made and freed by the same code either way.
PLAIN_CARTPOLE = """
<mujoco>
  <option timestep="0.01" integrator="RK4"><flag contact="disable"/></option>
  <visual><global offwidth="128" offheight="128"/></visual>
  <worldbody>
    <light pos="0 0 6" dir="0 0 -1"/>
    <camera name="fixed" pos="0 -4 1" xyaxes="1 0 0 0 0 1"/>
    <geom type="plane" pos="0 0 -0.05" size="4 4 0.2" rgba="0.2 0.3 0.4 1"/>
    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1.8 1.8"/>
      <geom type="box" size="0.2 0.15 0.1" rgba="0.7 0.5 0.3 1" mass="1"/>
      <body name="pole">
        <joint name="hinge" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 1" size="0.045" rgba="0.8 0.6 0.4 1" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/></actuator>
</mujoco>
"""


def process_usage() -> tuple[int, int, float]:
    """Open file descriptors, threads and resident memory (MB) of this process."""
    with open("/proc/self/status") as status:
        rss_kb = next(int(line.split()[1]) for line in status if line.startswith("VmRSS:"))
    return len(os.listdir("/proc/self/fd")), len(os.listdir("/proc/self/task")), rss_kb / 1024


def plain_pixel_env(model: mujoco.MjModel) -> PixelObservation:
    return PixelObservation(MujocoTaskEnv(Physics(model), Cartpole(swing_up=False), camera="fixed"))


def cycle(make) -> None:
    env = make()
    obs, _ = env.reset(seed=0)  # the first frame makes the GL context
    env.step(np.zeros(1, np.float32))
    env.close()
    assert obs.std() > 0


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs Linux /proc")
def test_make_close_cycles_do_not_leak_gl_contexts_or_memory():
    model = mujoco.MjModel.from_xml_string(PLAIN_CARTPOLE)
    for _ in range(10):  # warm-up: allocator pools and llvmpipe's threads settle
        cycle(lambda: plain_pixel_env(model))
    gc.collect()
    fds, threads, rss = process_usage()
    for _ in range(CYCLES):
        cycle(lambda: plain_pixel_env(model))
    gc.collect()
    fds_after, threads_after, rss_after = process_usage()
    assert fds_after == fds
    assert threads_after == threads
    assert rss_after - rss < RSS_SLACK_MB, f"RSS grew {rss_after - rss:.1f} MB in {CYCLES} cycles"


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs Linux /proc")
def test_registered_pixel_id_frees_its_context_on_close():
    for _ in range(3):
        cycle(lambda: gym.make(PIXEL_ID))
    gc.collect()
    fds, _, rss = process_usage()
    for _ in range(10):
        cycle(lambda: gym.make(PIXEL_ID))
    gc.collect()
    fds_after, _, rss_after = process_usage()
    assert fds_after == fds
    # 10 leaked contexts would be ~200 MB.
    assert rss_after - rss < 40, f"RSS grew {rss_after - rss:.1f} MB in 10 cycles"


def test_close_twice_is_harmless():
    env = gym.make(PIXEL_ID)
    env.reset(seed=0)
    env.close()
    env.close()


def test_subproc_vec_env_renders_in_its_workers():
    vec_env_util = pytest.importorskip("stable_baselines3.common.env_util")
    from stable_baselines3.common.vec_env import SubprocVecEnv

    seed = 21
    # "module:id" makes each worker import ddpg_envs, which registers the ids there.
    vec = vec_env_util.make_vec_env(
        f"ddpg_envs:{PIXEL_ID}", n_envs=2, seed=seed, vec_env_cls=SubprocVecEnv
    )
    try:
        obs = vec.reset()
        actions = np.array([[0.5], [-0.5]], dtype=np.float32)
        stepped, *_ = vec.step(actions)
    finally:
        vec.close()
    assert obs.shape == (2, 9, 64, 64) and obs.dtype == np.uint8
    # Worker i was seeded with seed + i: compare with the same envs made in this process.
    for i in range(2):
        local = gym.make(PIXEL_ID)
        expected_reset, _ = local.reset(seed=seed + i)
        expected_step, *_ = local.step(actions[i])
        local.close()
        np.testing.assert_array_equal(obs[i], expected_reset)
        np.testing.assert_array_equal(stepped[i], expected_step)
        assert unstack_frames(obs[i])[0].std() > 5
    assert np.any(obs[0] != obs[1])  # two workers, two different start states
