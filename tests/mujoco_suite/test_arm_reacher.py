"""Reacher benchmark: reward, observation, moving goal, tracking controller, 20 arms, solved."""

import math

import gymnasium as gym
import numpy as np
import pytest

import ddpg_envs  # noqa: F401  (registers the ids)
from ddpg_envs.mujoco.arm_reacher import (
    GOAL_RADIUS,
    ArmReacherEnv,
    episodes_to_solve,
    solved,
)
from ddpg_envs.scripted.arm_reacher import ArmReacherTrackingController


def hand_at(env: ArmReacherEnv, qpos) -> np.ndarray:
    env.reset(seed=0)
    env.physics.set_state(np.asarray(qpos, dtype=float), np.zeros(4))
    return env.physics.data.site_xpos[env.physics.site_id("hand")].copy()


def test_reward_is_one_tenth_inside_the_goal_region_and_zero_outside():
    env = ArmReacherEnv()
    hand = hand_at(env, (0.3, 0.7, 0.9, 0.1))
    for offset, expected in ((0.0, 0.1), (GOAL_RADIUS - 0.005, 0.1), (GOAL_RADIUS + 0.005, 0.0)):
        env.physics.data.mocap_pos[0] = hand + np.array([0.0, offset, 0.0])
        reward, terms = env.task.reward(env.physics, np.ones(4))  # no action cost here
        assert reward == expected
        assert terms["hand_to_goal"] == pytest.approx(offset)
        assert terms["in_goal"] == expected * 10


def test_observation_layout_by_hand():
    env = ArmReacherEnv()
    yaw, pitch = 0.5, 0.8
    hand_at(env, (yaw, pitch, 0.0, 0.0))  # a straight arm, tilted by pitch, turned by yaw
    obs = env.task.observation(env.physics)
    assert obs.shape == (33,)
    direction = np.array(
        [math.sin(pitch) * math.cos(yaw), math.sin(pitch) * math.sin(yaw), math.cos(pitch)]
    )
    np.testing.assert_allclose(obs[0:3], 0.25 * direction, atol=1e-12)  # link 1 centre
    # link 2's centre of mass lies beyond its middle: the hand sphere belongs to it
    link2_com = 0.5 + env.physics.model.body("link2").ipos[2]
    assert 0.75 < link2_com < 0.8
    np.testing.assert_allclose(obs[13:16], link2_com * direction, atol=1e-12)
    np.testing.assert_allclose(obs[29:32], 1.0 * direction, atol=1e-12)  # hand
    np.testing.assert_allclose(np.linalg.norm(obs[3:7]), 1.0)
    np.testing.assert_allclose(obs[26:29], env.physics.data.mocap_pos[0])
    assert obs[32] == env.task.goal_angular_speed
    # spin the shoulder: link 1's angular velocity is about z, its centre moves tangentially
    env.physics.data.qvel[:] = (2.0, 0.0, 0.0, 0.0)
    env.physics.forward()
    obs = env.task.observation(env.physics)
    np.testing.assert_allclose(obs[7:10], (0, 0, 2.0), atol=1e-12)
    np.testing.assert_allclose(obs[10:13], np.cross((0, 0, 2.0), obs[0:3]), atol=1e-12)


def test_goal_circles_the_shoulder_at_its_angular_speed():
    env = gym.make("ddpg_envs/ArmReacher-v0")
    obs, _ = env.reset(seed=5)
    start, speed = obs[26:29].copy(), obs[32]
    assert 0.2 <= abs(speed) <= 0.8
    for _ in range(50):  # 1 s
        obs = env.step(np.zeros(4, dtype=np.float32))[0]
    goal = obs[26:29]
    assert goal[2] == start[2] and np.hypot(*goal[:2]) == pytest.approx(np.hypot(*start[:2]))
    turned = math.atan2(goal[1], goal[0]) - math.atan2(start[1], start[0])
    assert math.remainder(turned, 2 * math.pi) == pytest.approx(speed * 1.0)
    env.close()


def test_tracking_controller_scores_near_the_maximum():
    env = gym.make("ddpg_envs/ArmReacher-v0")  # 1000 steps: the benchmark's episode
    controller = ArmReacherTrackingController(env.unwrapped)
    rng = np.random.default_rng(0)
    # Measured, seeds 0-5: 96.0-98.2 of the maximum 100 (the goal reached after 18-40 steps);
    # random actions score 0.
    for seed in (0, 1):
        obs, _ = env.reset(seed=seed)
        score, truncated = 0.0, False
        while not truncated:
            obs, reward, terminated, truncated, _ = env.step(controller(obs))
            score += reward
            assert not terminated
        assert score > 90.0
        env.reset(seed=seed)
        random_score = sum(env.step(rng.uniform(-1, 1, 4))[1] for _ in range(1000))
        assert random_score < 10.0
    env.close()


def test_twenty_arms_run_side_by_side_with_independent_goals():
    vec = gym.make_vec("ddpg_envs/ArmReacher-v0", num_envs=20)
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (20, 33) and vec.single_action_space.shape == (4,)
    goals = obs[:, 26:29]
    assert len({tuple(np.round(g, 9)) for g in goals}) == 20
    assert len(set(np.round(obs[:, 32], 9))) == 20  # goal speeds differ too
    total = np.zeros(20)
    for _ in range(10):
        obs, rewards, terminated, truncated, _ = vec.step(np.zeros((20, 4), dtype=np.float32))
        total += rewards
        assert rewards.shape == (20,) and not terminated.any() and not truncated.any()
    # zero torque holds every arm still while each goal moves along its own orbit
    assert not np.allclose(obs[:, 26:29], goals)
    vec.close()


def test_solved_helper_on_made_up_histories():
    assert not solved([29.9] * 500)
    assert solved([30.0] * 100)
    assert episodes_to_solve([30.0] * 100) == 100
    assert not solved([40.0] * 99)  # fewer than 100 episodes can never be solved
    ramp = np.concatenate([np.zeros(50), np.full(200, 40.0)])
    # the first window with average >= 30: 25 zeros and 75 forties end at episode 125
    assert episodes_to_solve(ramp) == 125
    # (episodes, arms): averaged over the arms first; one great arm does not carry the rest
    arms = np.zeros((150, 20))
    arms[:, 0] = 100.0
    assert not solved(arms)
    arms[:, 1:] = 30.0
    assert solved(arms) and episodes_to_solve(arms) == 100
    with pytest.raises(ValueError, match="shape"):
        solved(np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="finite"):
        solved([np.nan] * 100)


def test_goal_radius_is_a_knob_that_the_reward_and_the_drawn_sphere_follow():
    assert ArmReacherEnv().task.goal_radius == GOAL_RADIUS == 0.2
    env = ArmReacherEnv(goal_radius=0.05)
    hand = hand_at(env, (0.3, 0.7, 0.9, 0.1))
    model = env.physics.model
    assert model.geom_size[model.geom("goal").id, 0] == 0.05
    for offset, expected in ((0.045, 0.1), (0.055, 0.0)):
        env.physics.data.mocap_pos[0] = hand + np.array([0.0, offset, 0.0])
        assert env.task.reward(env.physics, np.zeros(4))[0] == expected
    for bad in (0.0, -0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="goal_radius"):
            ArmReacherEnv(goal_radius=bad)
