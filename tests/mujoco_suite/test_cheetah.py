"""Cheetah tasks: the run reward, the stiffness-only difference, and open-loop gaits."""

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.mujoco.cheetah import CheetahEnv
from ddpg_envs.scripted.cheetah import HARD_GAIT, STIFF_GAIT


def set_velocity(env: CheetahEnv, vx: float) -> None:
    env.reset(seed=0)
    qvel = np.zeros(env.physics.model.nv)
    qvel[0] = vx
    env.physics.set_state(env.physics.model.qpos0.copy(), qvel)


@pytest.mark.parametrize(
    "vx, expected", [(0.0, 0.0), (-3.0, 0.0), (2.5, 0.25), (10.0, 1.0), (14.0, 1.0)]
)
def test_run_reward_is_forward_velocity_over_ten_clipped(vx, expected):
    env = CheetahEnv()
    set_velocity(env, vx)
    reward, terms = env.task.reward(env.physics, np.zeros(6))
    assert reward == pytest.approx(expected)
    assert terms["forward_velocity"] == vx and terms["small_control"] == 1.0
    full = np.ones(6)
    assert env.task.reward(env.physics, full)[0] == pytest.approx(expected * 0.8)


def test_observation_skips_root_x():
    env = CheetahEnv()
    env.reset(seed=0)
    data = env.physics.data
    data.qpos[:] = np.arange(9) * 0.01
    data.qvel[:] = np.arange(9) * -0.1
    obs = env.task.observation(env.physics)
    np.testing.assert_array_equal(obs, np.concatenate([data.qpos[1:], data.qvel]))


def model_fields(model) -> dict:
    fields = {}
    for name in dir(model):
        if name.startswith("_"):
            continue
        value = getattr(model, name)
        if isinstance(value, np.ndarray):
            fields[name] = value
    return fields


def test_hard_cheetah_differs_from_cheetah_only_in_joint_stiffness():
    stiff = model_fields(gym.make("ddpg_envs/Cheetah-v0").unwrapped.physics.model)
    hard = model_fields(gym.make("ddpg_envs/HardCheetah-v0").unwrapped.physics.model)
    assert stiff.keys() == hard.keys() and len(stiff) > 50
    different = [k for k in stiff if not np.array_equal(stiff[k], hard[k])]
    assert different == ["jnt_stiffness"]
    # The root joints never had a spring; every leg joint loses its own.
    assert np.all(stiff["jnt_stiffness"][:3] == 0) and np.all(stiff["jnt_stiffness"][3:] > 0)
    assert np.all(hard["jnt_stiffness"] == 0)


@pytest.mark.parametrize(
    "env_id, gait, min_return",
    # Measured over 300 steps, seeds 0-5: Cheetah 45-52 (one seed 11.6) and 1.0-5.6 m;
    # HardCheetah 26-31 and 2.8-3.3 m. Random actions: 1.3-5.8 and -0.5 to +0.5 m.
    [("ddpg_envs/Cheetah-v0", STIFF_GAIT, 30.0), ("ddpg_envs/HardCheetah-v0", HARD_GAIT, 18.0)],
)
def test_gait_moves_the_cheetah_forward_with_positive_reward(env_id, gait, min_return):
    env = gym.make(env_id)
    rng = np.random.default_rng(0)
    for seed in (0, 1, 2):
        env.reset(seed=seed)
        rewards = [env.step(a)[1] for a in gait.actions(300)]
        distance = float(env.unwrapped.physics.data.qpos[0])
        assert sum(rewards) > min_return and distance > 2.0
        env.reset(seed=seed)
        random_return = sum(env.step(rng.uniform(-1, 1, 6))[1] for _ in range(300))
        assert sum(rewards) > 3 * random_return
    env.close()
