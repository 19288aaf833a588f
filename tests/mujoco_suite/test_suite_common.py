"""Behaviour shared by every id of the MuJoCo task suite beyond what every registered id shares
(tests/test_every_env.py): clipping, faults, copies, the shaping tolerances."""

import copy
import math

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs
from ddpg_envs.core import tolerance
from ddpg_envs.mujoco.shaping import CONTROL_COST, Tolerance, small_control

SUITE_MODULES = (
    "ddpg_envs.mujoco.reacher",
    "ddpg_envs.mujoco.cheetah",
    "ddpg_envs.mujoco.walker",
    "ddpg_envs.mujoco.arm_reacher",
    "ddpg_envs.mujoco.gripper",
)
SUITE_IDS = [e.id for e in ddpg_envs.ENV_TABLE if e.entry_point.split(":")[0] in SUITE_MODULES]


def test_the_suite_registers_its_ids():
    names = {i.removeprefix("ddpg_envs/") for i in SUITE_IDS}
    assert {"Reacher-v0", "FixedReacher-v0", "Cheetah-v0", "HardCheetah-v0", "Walker-v0"} <= names
    for env_id in SUITE_IDS:
        assert env_id in gym.registry


def flat(obs) -> np.ndarray:
    if isinstance(obs, dict):
        return np.concatenate([np.ravel(obs[k]) for k in sorted(obs)])
    return np.ravel(obs)


@pytest.mark.parametrize("env_id", SUITE_IDS)
def test_out_of_range_actions_are_clipped(env_id):
    env = gym.make(env_id).unwrapped
    signs = np.resize([1.0, -1.0], env.action_space.shape).astype(np.float32)
    env.reset(seed=1)
    big = [env.step(5.0 * signs)[0] for _ in range(5)]
    env.reset(seed=1)
    full = [env.step(signs)[0] for _ in range(5)]
    np.testing.assert_array_equal(flat(big[-1]), flat(full[-1]))
    env.close()


@pytest.mark.parametrize("env_id", SUITE_IDS)
def test_blown_up_state_ends_the_episode_with_physics_error(env_id):
    env = gym.make(env_id).unwrapped
    obs, _ = env.reset(seed=0)
    env.physics.data.qvel[:] = 1e12  # beyond mjMAXVAL: MuJoCo flags the state as diverged
    obs_after, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert truncated and not terminated and reward == 0.0
    assert "unstable" in info["physics_error"]
    np.testing.assert_array_equal(flat(obs_after), flat(obs))  # the last valid observation
    with pytest.raises(RuntimeError, match="reset"):
        env.step(env.action_space.sample())
    env.reset(seed=0)
    env.step(env.action_space.sample())  # reset recovers
    env.close()


@pytest.mark.parametrize("env_id", SUITE_IDS)
def test_a_deep_copy_continues_the_episode_on_its_own_physics(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=3)
    env.step(np.zeros(env.action_space.shape, np.float32))
    twin = copy.deepcopy(env)
    shape = (10, *env.action_space.shape)
    actions = np.random.default_rng(3).uniform(-0.2, 0.2, shape).astype(np.float32)
    for action in actions:
        mine, theirs = env.step(action), twin.step(action)
        np.testing.assert_array_equal(flat(theirs[0]), flat(mine[0]))
        assert theirs[1:4] == mine[1:4]
    # The copy's task reads the copy's buffers, and only those.
    before = flat(env.task.observation(env.physics))
    for _ in range(3):
        twin.step(np.ones(env.action_space.shape, np.float32))
    np.testing.assert_array_equal(flat(env.task.observation(env.physics)), before)
    assert not np.array_equal(flat(twin.task.observation(twin.physics)), before)
    # ... and the copy's divergence check watches its own simulator.
    twin.physics.data.qvel[:] = 1e12
    assert "physics_error" in twin.step(np.zeros(env.action_space.shape, np.float32))[4]
    assert "physics_error" not in env.step(np.zeros(env.action_space.shape, np.float32))[4]
    env.close()
    twin.close()


@pytest.mark.parametrize(
    "params",
    [
        ((0.0, 0.03), 0.1, "long_tail", 0.1),
        ((1.2, math.inf), 0.6, "gaussian", 0.1),
        ((10.0, math.inf), 10.0, "linear", 0.0),
        ((-0.05, 0.05), 0.0, "gaussian", 0.1),
    ],
)
def test_fixed_tolerance_equals_the_core_tolerance(params):
    bounds, margin, sigmoid, value = params
    fixed = Tolerance(bounds, margin=margin, sigmoid=sigmoid, value_at_margin=value)
    for x in np.linspace(-3.0, 25.0, 281):
        expected = tolerance(float(x), bounds, margin, sigmoid, value)
        assert fixed(float(x)) == pytest.approx(expected, abs=1e-15)


def test_fixed_tolerance_rejects_bad_parameters():
    with pytest.raises(ValueError, match="margin"):
        Tolerance((0.0, 1.0), margin=-1.0)


def test_small_control_is_the_mean_quadratic_tolerance():
    rng = np.random.default_rng(0)
    for n in (1, 3, 6):
        for _ in range(20):
            u = rng.uniform(-1, 1, n)
            per_actuator = [
                tolerance(float(v), margin=1.0, sigmoid="quadratic", value_at_margin=0.0) for v in u
            ]
            expected = 1 - CONTROL_COST + CONTROL_COST * float(np.mean(per_actuator))
            assert small_control(u) == pytest.approx(expected, abs=1e-12)
    assert small_control(np.zeros(4)) == 1.0
    assert small_control(np.ones(4)) == pytest.approx(1 - CONTROL_COST)


@pytest.mark.parametrize("env_id", SUITE_IDS)
def test_observation_after_a_step_belongs_to_the_current_state(env_id):
    # mj_step leaves body and site poses at the start of its last substep; the tasks that read
    # them refresh them in after_step. A full mj_forward of the same state must change nothing.
    env = gym.make(env_id).unwrapped
    env.reset(seed=2)
    env.action_space.seed(2)
    for _ in range(5):
        obs = env.step(env.action_space.sample())[0]
    env.physics.forward()
    fresh = env.task.observation(env.physics)
    if isinstance(obs, dict):
        fresh = env._split(fresh)
    np.testing.assert_allclose(flat(obs), flat(fresh), rtol=1e-12, atol=1e-12)
    env.close()
