"""Connections, copies, processes, determinism, the env checker and rendering."""

from __future__ import annotations

import copy
import gc
import os
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest
from gymnasium.utils.env_checker import check_env

import ddpg_envs
from ddpg_envs.bullet.jenga import JengaEnv

BULLET_IDS = ddpg_envs.env_ids("bullet")


def _connected(client: int) -> bool:
    return bool(p.getConnectionInfo(client)["isConnected"])


def _rollout(env: gym.Env, actions: np.ndarray) -> np.ndarray:
    return np.array([env.step(a)[0] for a in actions])


def _rss_mb() -> float:
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def test_bullet_ids_are_registered():
    jenga = ["ddpg_envs/Jenga-v0", "ddpg_envs/JengaTarget-v0", "ddpg_envs/JengaPlace-v0"]
    assert set(jenga) <= set(BULLET_IDS)
    assert gym.spec("ddpg_envs/Jenga-v0").max_episode_steps == 3000  # the paper's limit
    assert gym.spec("ddpg_envs/Jenga-v0").kwargs["target"] == "middle"


@pytest.mark.parametrize("env_id", BULLET_IDS)
def test_check_env_passes_without_warnings(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning fails the test
        check_env(env.unwrapped)
    env.close()


def test_close_is_idempotent_and_disconnects_only_its_own_client():
    a, b = JengaEnv(), JengaEnv()
    a.reset(seed=0)
    b.reset(seed=0)
    ca, cb = a.sim.client, b.sim.client
    assert ca != cb
    a.close()
    a.close()
    assert not _connected(ca) and _connected(cb)
    b.step(np.zeros(7))  # b is untouched
    with pytest.raises(RuntimeError, match="closed"):
        a.step(np.zeros(7))
    b.close()
    assert not _connected(cb)


def test_200_make_close_cycles_leave_no_connection_and_no_memory_growth():
    clients = []

    def cycle():
        env = gym.make("ddpg_envs/Jenga-v0")
        env.reset(seed=0)
        env.step(np.zeros(7, dtype=np.float32))
        clients.append(env.unwrapped.sim.client)
        env.close()

    for _ in range(20):  # warm up allocator pools and caches
        cycle()
    gc.collect()
    before = _rss_mb()
    for _ in range(180):
        cycle()
    gc.collect()
    growth = _rss_mb() - before
    assert len(clients) == 200
    assert not any(_connected(c) for c in set(clients))
    # Bullet reuses a freed client slot: if none leaked, a new connection gets a slot in use
    # before, not the 201st.
    probe = p.connect(p.DIRECT)
    p.disconnect(probe)
    assert probe <= max(clients)
    # One leaked (unclosed) world is about 28 MB here: a single leak would fail this.
    assert growth < 20.0, f"RSS grew by {growth:.1f} MB over 180 make/close cycles"


def test_deepcopy_continues_the_episode_in_its_own_world():
    env = JengaEnv()
    env.reset(seed=5)
    rng = np.random.default_rng(0)
    _rollout(env, rng.uniform(-1, 1, (10, 7)))
    twin = copy.deepcopy(env)
    assert twin.sim.client != env.sim.client
    actions = rng.uniform(-1, 1, (20, 7))
    mine, theirs = _rollout(env, actions), _rollout(twin, actions)
    # A rebuilt world lacks only Bullet's contact warm-start caches: agreement to ~1e-12.
    np.testing.assert_allclose(theirs, mine, rtol=0, atol=1e-9)
    twin.close()
    assert _connected(env.sim.client)
    env.step(np.zeros(7))
    env.close()


def test_pickle_round_trip_and_a_closed_env_pickles_closed():
    env = gym.make("ddpg_envs/JengaPlace-v0")
    env.reset(seed=2)
    clone = pickle.loads(pickle.dumps(env))
    assert clone.unwrapped.sim.client != env.unwrapped.sim.client
    assert clone.unwrapped.spec.id == "ddpg_envs/JengaPlace-v0"
    np.testing.assert_array_equal(clone.unwrapped.goal, env.unwrapped.goal)
    a = np.array([1.0, 0.0, -1.0], dtype=np.float32)
    o1, r1, *_ = env.step(a)
    o2, r2, *_ = clone.step(a)
    np.testing.assert_allclose(o2["observation"], o1["observation"], rtol=0, atol=1e-9)
    assert r1 == r2
    # The unwrapped reset draws the same next goal: the RNG travelled too.
    g1 = env.unwrapped.reset()[0]["desired_goal"]
    g2 = clone.unwrapped.reset()[0]["desired_goal"]
    np.testing.assert_array_equal(g1, g2)
    clone.close()
    env.close()
    closed = pickle.loads(pickle.dumps(env.unwrapped))
    assert closed.sim.closed


def test_deterministic_under_a_seed_whatever_ran_before():
    actions = np.random.default_rng(0).uniform(-1, 1, (60, 7))
    env = JengaEnv()
    env.reset(seed=11)
    first = _rollout(env, actions)
    env.reset(seed=12)
    _rollout(env, actions[::-1])
    env.reset(seed=11)
    again = _rollout(env, actions)
    fresh = JengaEnv()
    fresh.reset(seed=11)
    np.testing.assert_array_equal(again, first)
    np.testing.assert_array_equal(_rollout(fresh, actions), first)
    env.reset(seed=12)
    assert np.abs(_rollout(env, actions) - first).max() > 1e-3  # the seed matters
    env.close()
    fresh.close()


@pytest.mark.parametrize("start_method", ["forkserver", "fork"])
def test_subproc_vec_env_with_two_workers(start_method):
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # An env alive in the parent while workers fork from it: their copies of its BulletSim
    # must not disconnect it when they exit.
    parent = JengaEnv()
    parent.reset(seed=0)
    # "module:id" makes gymnasium import the package (and register the ids) in each worker.
    vec = SubprocVecEnv(
        [lambda: gym.make("ddpg_envs:ddpg_envs/Jenga-v0")] * 2, start_method=start_method
    )
    try:
        vec.seed(7)
        obs = vec.reset()
        assert obs.shape == (2, 48)
        actions = np.random.default_rng(0).uniform(-1, 1, (5, 2, 7)).astype(np.float32)
        steps = [vec.step(a)[0] for a in actions]
    finally:
        vec.close()
    assert _connected(parent.sim.client)
    parent.step(np.zeros(7))
    parent.close()
    # Worker i was seeded 7 + i: the same rollouts happen here, in this process.
    for i in range(2):
        local = gym.make("ddpg_envs/Jenga-v0")
        np.testing.assert_array_equal(local.reset(seed=7 + i)[0], obs[i])
        for k, a in enumerate(actions):
            np.testing.assert_array_equal(local.step(a[i])[0], steps[k][i])
        local.close()


def test_rgb_array_renders_the_scene_at_the_requested_size():
    env = JengaEnv(render_mode="rgb_array", width=80, height=48, gravity_compensation=True)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (48, 80, 3) and frame.dtype == np.uint8
    assert frame.std() > 10  # a scene, not a blank image
    # The camera sees the arm: swinging it changes the picture.
    action = np.zeros(7)
    action[0] = 1.0
    for _ in range(30):
        env.step(action)
    swung = env.render()
    assert np.abs(swung.astype(int) - frame).mean() > 1.0
    # And the blocks: taking the middle one away changes the picture too.
    p.resetBasePositionAndOrientation(
        env.scene.blocks[1], [0, 0, -5], [0, 0, 0, 1], physicsClientId=env.sim.client
    )
    assert np.abs(env.render().astype(int) - swung).sum() > 0
    env.close()
    quiet = JengaEnv()
    assert quiet.render() is None  # no render_mode: nothing rendered
    quiet.close()


def test_the_camera_argument_moves_the_view():
    frames = []
    for camera in (None, {"yaw": 45.0}):
        env = JengaEnv(render_mode="rgb_array", camera=camera)
        env.reset(seed=0)
        frames.append(env.render().astype(int))
        env.close()
    assert np.abs(frames[0] - frames[1]).mean() > 5.0
