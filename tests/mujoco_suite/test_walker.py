"""Walker task: stand and move rewards, the fall thresholds and the fall penalty."""

import math

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.mujoco.walker import FALL_HEIGHT, FALL_PENALTY, FALL_PITCH, WalkerEnv

GAUSS_SCALE = math.sqrt(-2.0 * math.log(0.1))


def set_root(env: WalkerEnv, height: float, pitch: float = 0.0, vx: float = 0.0) -> None:
    env.reset(seed=0)
    qpos = env.physics.model.qpos0.copy()
    qpos[1] = height - 1.25  # rootz is the offset from the torso's model height
    qpos[2] = pitch
    qvel = np.zeros(env.physics.model.nv)
    qvel[0] = vx
    env.physics.set_state(qpos, qvel)


def test_standing_still_upright_scores_one_sixth():
    env = WalkerEnv()
    set_root(env, 1.25)
    reward, terms = env.task.reward(env.physics, np.zeros(6))
    assert reward == pytest.approx(1 / 6)
    assert terms["standing"] == 1.0 and terms["upright"] == 1.0 and terms["move"] == 0.0
    assert terms["fall_penalty"] == 0.0 and not env.task.terminated(env.physics)


def test_reward_by_hand_while_running_crouched_and_leaning():
    env = WalkerEnv()
    height, pitch, vx = 1.0, 0.5, 4.0
    set_root(env, height, pitch, vx)
    u = np.full(6, 0.5)
    standing = math.exp(-0.5 * ((1.2 - height) / 0.6 * GAUSS_SCALE) ** 2)
    upright = (1 + math.cos(pitch)) / 2
    move = vx / 8.0
    control = 1 - 0.2 * 0.25
    expected = (3 * standing + upright) / 4 * (5 * move + 1) / 6 * control
    reward, terms = env.task.reward(env.physics, u)
    assert reward == pytest.approx(expected)
    assert terms["move"] == pytest.approx(0.5) and terms["standing"] == pytest.approx(standing)
    set_root(env, 1.25, 0.0, 20.0)  # faster than the run speed: move saturates at 1
    assert env.task.reward(env.physics, np.zeros(6))[0] == pytest.approx(1.0)


@pytest.mark.parametrize(
    "height, pitch, fallen",
    [
        (FALL_HEIGHT + 0.01, 0.0, False),
        (FALL_HEIGHT - 0.01, 0.0, True),
        (1.25, FALL_PITCH - 0.01, False),
        (1.25, FALL_PITCH + 0.01, True),
        (1.25, -FALL_PITCH - 0.01, True),
    ],
)
def test_fall_thresholds_and_penalty(height, pitch, fallen):
    env = WalkerEnv()
    set_root(env, height, pitch)
    reward, terms = env.task.reward(env.physics, np.zeros(6))
    assert env.task.terminated(env.physics) is fallen
    assert terms["fall_penalty"] == (FALL_PENALTY if fallen else 0.0)
    unpenalized = (3 * terms["standing"] + terms["upright"]) / 4 / 6
    assert reward == pytest.approx(unpenalized + terms["fall_penalty"])


def test_pushing_the_walker_over_terminates_with_the_penalty():
    env = gym.make("ddpg_envs/Walker-v0")
    env.reset(seed=0)
    env.unwrapped.physics.data.qvel[2] = 4.0  # a shove: the torso pitches at 4 rad/s
    steps_taken = 0
    terminated = truncated = False
    while not (terminated or truncated) and steps_taken < 200:
        obs, reward, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
        steps_taken += 1
    assert terminated and not truncated
    assert steps_taken <= 40  # measured: falls on step 8-10 (0.2-0.25 s), seeds 0-2
    assert info["fall_penalty"] == FALL_PENALTY and -1.0 <= reward < 0.0
    assert obs[0] < FALL_HEIGHT or abs(obs[1]) > FALL_PITCH
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(6, dtype=np.float32))


def test_start_is_standing_with_feet_on_the_floor():
    env = WalkerEnv()
    for seed in range(10):
        obs, _ = env.reset(seed=seed)
        assert obs[0] == 1.25 and abs(obs[1]) <= 0.05
        feet = [env.physics.model.body(f"{s}_foot").id for s in ("right", "left")]
        assert np.all(env.physics.data.xpos[feet, 2] == pytest.approx(0.05, abs=0.01))
        assert env.task.reward(env.physics, np.zeros(6))[1]["fall_penalty"] == 0.0
