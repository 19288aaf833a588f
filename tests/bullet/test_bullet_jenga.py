"""Jenga-v0 and JengaTarget-v0: reward, contact termination, time limit, failures, targets."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest

import ddpg_envs  # noqa: F401 - registers the ids
from ddpg_envs.bullet.jenga import UNDISTURBED_DISPLACEMENT, JengaEnv, touch_success
from ddpg_envs.bullet.robot import EE_DOWN, EE_LINK, GRIPPER_LINKS
from ddpg_envs.bullet.scene import BLOCK_SIZE, TABLE_TOP, TARGETS, UPRIGHT

Q = slice(34, 41)
QD = slice(41, 48)
EE = slice(27, 30)
BLOCK = {name: slice(9 * i, 9 * i + 3) for i, name in enumerate(TARGETS)}


def _poses(env: JengaEnv) -> tuple[np.ndarray, np.ndarray]:
    """The end effector and the three block positions, read from Bullet directly."""
    c = env.sim.client
    ee = np.array(p.getLinkState(env.robot.body, EE_LINK, 1, 1, physicsClientId=c)[4])
    blocks = np.array(
        [p.getBasePositionAndOrientation(b, physicsClientId=c)[0] for b in env.scene.blocks]
    )
    return ee, blocks


def _hand_reward(env: JengaEnv, start: np.ndarray, target: int) -> float:
    ee, blocks = _poses(env)
    others = [i for i in range(3) if i != target]
    return -(
        np.linalg.norm(ee - blocks[target])
        + sum(np.linalg.norm(blocks[i] - start[i]) for i in others)
    )


def _drive_ee(env: JengaEnv, obs: np.ndarray, goal: np.ndarray, steps: int):
    """ee_delta mode: full-speed straight line towards `goal`, stopping within 3 mm."""
    info: dict = {}
    for _ in range(steps):
        error = goal - obs[EE]
        if np.linalg.norm(error) < 0.003:
            break
        obs, _, terminated, truncated, info = env.step(np.clip(error / env.robot.ee_step, -1, 1))
        assert not (terminated or truncated), info
    return obs, info


def test_reward_is_the_paper_formula_on_the_simulator_poses():
    env = JengaEnv(block_noise=0.01)
    env.reset(seed=4)
    start = _poses(env)[1]
    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(120):
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 7))
        assert reward == pytest.approx(_hand_reward(env, start, 1), abs=1e-12)
        ee, blocks = _poses(env)
        assert info["d_gripper_target"] == pytest.approx(np.linalg.norm(ee - blocks[1]))
        assert info["d_left"] == pytest.approx(np.linalg.norm(blocks[0] - start[0]))
        checked += 1
        if terminated or truncated:
            break
    assert checked > 10
    env.close()


def _joint_space_reach_onto(env: JengaEnv, block: str, steps: int = 600):
    """Torque-mode PD in joint space: above `block`, then down onto its top face.

    Yields (step, terminated, truncated, info, gripper contact with `block` from Bullet).
    """
    obs, _ = env.reset(seed=0)
    c, body = env.sim.client, env.robot.body
    target = obs[BLOCK[block]]
    top = target[2] + BLOCK_SIZE[0] / 2

    def ik(point) -> np.ndarray:
        q = p.calculateInverseKinematics(
            body, EE_LINK, list(point), EE_DOWN, maxNumIterations=100, physicsClientId=c
        )
        return np.array(q[:7])

    waypoints = [ik(target + np.array([0, 0, 0.25])), ik([target[0], target[1], top - 0.01])]
    block_id = env.scene.blocks[TARGETS.index(block)]
    for k in range(steps):
        q_goal = waypoints[0] if k < 150 else waypoints[1]
        torque = 300.0 * (q_goal - obs[Q]) - 30.0 * obs[QD]
        obs, _, terminated, truncated, info = env.step(
            np.clip(torque / env.robot.max_torque, -1, 1)
        )
        contacts = p.getContactPoints(body, block_id, physicsClientId=c)
        yield k, terminated, truncated, info, any(cp[3] in GRIPPER_LINKS for cp in contacts)
        if terminated or truncated:
            return


def test_scripted_joint_motion_into_the_middle_block_terminates_at_contact():
    env = JengaEnv(gravity_compensation=True, joint_noise=0.0, block_noise=0.0)
    touched_at = None
    for k, terminated, truncated, info, contact in _joint_space_reach_onto(env, "middle"):
        assert terminated == contact, k  # exactly at the first contact, not before or after
        assert not truncated, info
        if terminated:
            touched_at = k
    assert touched_at is not None and touched_at >= 150, "the gripper never touched the block"
    assert info["touched"] and info["is_success"]
    # Only the middle block was touched: the others stand where they started.
    assert info["d_left"] < 1e-3 and info["d_right"] < 1e-3
    env.close()


def test_scripted_push_on_a_side_block_lowers_the_reward_by_its_displacement():
    env = JengaEnv(control_mode="ee_delta", joint_noise=0.0, block_noise=0.0)
    obs, info = env.reset(seed=0)
    start = _poses(env)[1]
    left = obs[BLOCK["left"]].copy()
    # Behind the left block at its centre height (the hand lies along x, 0.07 m wide in y),
    obs, info = _drive_ee(env, obs, left + np.array([-0.2, 0.0, 0.0]), 300)
    assert info["d_left"] < 1e-3
    # then through it.
    obs, info = _drive_ee(env, obs, left + np.array([-0.03, 0.0, 0.0]), 100)
    for _ in range(30):  # let it settle
        obs, reward, _, _, info = env.step(np.zeros(3))
    ee, blocks = _poses(env)
    d_left = np.linalg.norm(blocks[0] - start[0])
    assert d_left > 0.05  # knocked over: its centre dropped and moved
    assert info["d_middle"] < 1e-3 and info["d_right"] < 1e-3
    untouched_reward = -(np.linalg.norm(ee - blocks[1]) + np.linalg.norm(blocks[2] - start[2]))
    assert reward == pytest.approx(untouched_reward - d_left, abs=1e-12)
    env.close()


def test_three_thousand_steps_truncate():
    env = gym.make("ddpg_envs/Jenga-v0", gravity_compensation=True)
    env.reset(seed=0)
    action = np.zeros(7, dtype=np.float32)
    steps = 0
    for _ in range(3001):
        _, _, terminated, truncated, info = env.step(action)
        steps += 1
        assert not terminated
        if truncated:
            break
    assert steps == 3000 and truncated
    assert "failure" not in info and "physics_error" not in info
    env.close()


def test_a_side_block_off_the_table_ends_the_episode_with_the_reason():
    env = JengaEnv(gravity_compensation=True)
    env.reset(seed=0)
    right = env.scene.blocks[2]
    p.resetBasePositionAndOrientation(
        right, [0.0, -0.7, TABLE_TOP - 0.2], [0, 0, 0, 1], physicsClientId=env.sim.client
    )
    _, _, terminated, truncated, info = env.step(np.zeros(7))
    assert truncated and not terminated
    assert info["failure"] == "block_off_table" and info["off_table"] == ["right"]
    env.close()


@pytest.mark.parametrize("blow_up", ["flung", "nan"])
def test_a_blow_up_ends_the_episode_cleanly_with_the_last_valid_state(blow_up):
    env = JengaEnv(gravity_compensation=True)
    fresh = [env.reset(seed=0)[0], env.step(np.zeros(7))[0]]
    obs, reward, *_ = env.step(np.zeros(7))
    # What a solver explosion looks like from outside: a body flung absurdly far, or NaN.
    c, block = env.sim.client, env.scene.blocks[0]
    if blow_up == "flung":
        p.resetBasePositionAndOrientation(block, [1e5, 0, 1], [0, 0, 0, 1], physicsClientId=c)
    else:
        p.resetBaseVelocity(block, [math.nan, 0, 0], [0, 0, 0], physicsClientId=c)
    obs2, reward2, terminated, truncated, info = env.step(np.zeros(7))
    assert truncated and not terminated
    assert ("norm" if blow_up == "flung" else "non-finite") in info["physics_error"]
    np.testing.assert_array_equal(obs2, obs)
    assert reward2 == reward
    # reset recovers the very same world as before the blow-up.
    again = [env.reset(seed=0)[0], env.step(np.zeros(7))[0]]
    np.testing.assert_array_equal(again[0], fresh[0])
    np.testing.assert_array_equal(again[1], fresh[1])
    env.close()


@pytest.mark.parametrize("target", TARGETS)
def test_the_target_argument_moves_the_goal(target):
    env = gym.make("ddpg_envs/JengaTarget-v0", target=target)
    obs, info = env.reset(seed=0)
    base = env.unwrapped
    assert obs.shape == (48,) and not base.target_in_obs  # a fixed target needs no input
    ee, blocks = _poses(base)
    i = TARGETS.index(target)
    assert info["target"] == target
    assert info["d_gripper_target"] == pytest.approx(np.linalg.norm(ee - blocks[i]))
    start = blocks.copy()
    obs, reward, *_ = env.step(np.zeros(7, dtype=np.float32))
    assert reward == pytest.approx(_hand_reward(base, start, i), abs=1e-12)
    env.close()


def test_random_target_is_drawn_per_episode_and_shown_in_the_observation():
    env = gym.make("ddpg_envs/JengaTarget-v0")
    seen = set()
    for seed in range(12):
        obs, info = env.reset(seed=seed)
        assert obs.shape == (51,)
        one_hot = obs[48:51]
        assert one_hot.sum() == 1.0 and TARGETS[int(one_hot.argmax())] == info["target"]
        seen.add(info["target"])
    assert seen == set(TARGETS)
    obs, info = env.reset(seed=0, options={"target": "right"})
    assert info["target"] == "right" and obs[50] == 1.0
    with pytest.raises(ValueError, match="target"):
        env.reset(options={"target": "top"})
    env.close()


def test_touch_test_follows_the_target():
    # The same reach onto the middle block does not end an episode whose target is the left one.
    env = JengaEnv(target="left", gravity_compensation=True, joint_noise=0.0, block_noise=0.0)
    contacts = 0
    for _, terminated, truncated, info, contact in _joint_space_reach_onto(env, "middle", 300):
        contacts += contact
        assert not terminated and not truncated, info
        assert info["target"] == "left" and not info["touched"]
    assert contacts > 0  # the gripper did touch the middle block
    env.close()


def test_bad_actions_raise_value_error():
    env = JengaEnv()
    env.reset(seed=0)
    for bad in (np.zeros(6), np.full(7, np.nan), np.array([np.inf] + [0.0] * 6), np.zeros((1, 7))):
        with pytest.raises(ValueError):
            env.step(bad)
    # Out-of-bounds finite actions are clipped, not rejected.
    env.step(np.full(7, 5.0))
    env.close()


@pytest.mark.parametrize(
    "kwargs",
    [
        {"target": "top"},
        {"control_mode": "position"},
        {"n_substeps": 0},
        {"block_spacing": 0.04},
        {"block_noise": 0.1},
        {"render_mode": "human"},
        {"torque_scale": 0.0},
        {"render_meshes": "none"},
        {"camera": {"zoom": 2.0}},
        {"joint_noise": -1.0},
    ],
)
def test_bad_constructor_arguments_raise_value_error(kwargs):
    with pytest.raises(ValueError):
        JengaEnv(**kwargs)


def test_blocks_start_upright_at_rest_with_seeded_noise():
    env = JengaEnv(block_noise=0.01)
    a, _ = env.reset(seed=1)
    b, _ = env.reset(seed=2)
    for name, s in BLOCK.items():
        assert a[s][2] == pytest.approx(TABLE_TOP + BLOCK_SIZE[0] / 2), name
        assert 0 < np.abs(a[s][:2] - b[s][:2]).max() <= 0.02
    assert math.isclose(np.abs(a[0:27].reshape(3, 9)[:, 3:]).max(), 0.0)
    env.close()


def test_a_rendering_env_has_the_same_physics():
    # Non-rendering envs load collision-only copies of the URDFs; nothing else may change.
    actions = np.random.default_rng(3).uniform(-1, 1, (40, 7))
    runs = []
    for render_mode, meshes in ((None, "coarse"), ("rgb_array", "coarse"), ("rgb_array", "full")):
        env = JengaEnv(render_mode=render_mode, render_meshes=meshes)
        obs = [env.reset(seed=9)[0]] + [env.step(a)[0] for a in actions]
        runs.append(np.array(obs))
        env.close()
    np.testing.assert_array_equal(runs[0], runs[1])
    np.testing.assert_array_equal(runs[0], runs[2])


def red_pixels(image: np.ndarray) -> np.ndarray:
    return (image[..., 0] > 80) & (image[..., 0] > 3 * image[..., 1])


def test_random_target_is_marked_in_the_image_and_follows_the_target():
    env = gym.make("ddpg_envs/JengaTarget-v0", render_mode="rgb_array", width=160, height=120)
    red_columns = {}
    for target in ("left", "right"):
        env.reset(seed=0, options={"target": target})
        image = env.render().astype(int)
        red = red_pixels(image)
        assert red.sum() >= 10, target  # the target block is drawn red (the wood is brown)
        red_columns[target] = np.nonzero(red)[1].mean()
    assert abs(red_columns["left"] - red_columns["right"]) > 5  # the mark moved with the target
    env.close()
    plain = gym.make("ddpg_envs/Jenga-v0", render_mode="rgb_array", width=160, height=120)
    plain.reset(seed=0)
    assert red_pixels(plain.render().astype(int)).sum() == 0
    plain.close()


def test_touch_success_needs_the_touch_and_every_other_block_below_the_threshold():
    below = np.nextafter(UNDISTURBED_DISPLACEMENT, 0.0)
    assert touch_success(True, [below, 0.5, below], target=1)  # the target's own move is free
    assert not touch_success(True, [UNDISTURBED_DISPLACEMENT, 0.0, 0.0], target=1)
    assert not touch_success(True, [0.0, 0.0, UNDISTURBED_DISPLACEMENT], target=1)
    assert touch_success(True, [0.3, 0.0, 0.0], target=0)  # JengaTarget: the left one
    assert not touch_success(True, [0.0, UNDISTURBED_DISPLACEMENT, 0.0], target=0)
    assert not touch_success(False, [0.0, 0.0, 0.0], target=1)


def _hand_on(env: JengaEnv, block: str, target_option: bool = False) -> None:
    """A hand-built state: the arm at rest, its hand pressing 2 mm into the top face of
    `block` (Bullet's collision detection run on the posed world, no step taken)."""
    env.reset(seed=0, options={"target": block} if target_option else None)
    c, body = env.sim.client, env.robot.body
    centre = env.scene.start[TARGETS.index(block)]
    # The point between the finger tips 4 cm below the top face: the fingers straddle the
    # 3 cm thick block and the hand's palm meets its top.
    point = [centre[0], centre[1], centre[2] + BLOCK_SIZE[0] / 2 - 0.04]
    q = p.calculateInverseKinematics(
        body, EE_LINK, point, EE_DOWN, maxNumIterations=200, physicsClientId=c
    )
    for joint, angle in enumerate(q[:7]):
        p.resetJointState(body, joint, angle, 0.0, physicsClientId=c)
    p.performCollisionDetection(physicsClientId=c)


def _shift(env: JengaEnv, block: str, dx: float) -> None:
    """Moves `block` by `dx` along x from its start (a displacement of |dx|)."""
    start = env.scene.start[TARGETS.index(block)]
    p.resetBasePositionAndOrientation(
        env.scene.blocks[TARGETS.index(block)],
        (start[0] + dx, start[1], start[2]),
        UPRIGHT,
        physicsClientId=env.sim.client,
    )
    p.performCollisionDetection(physicsClientId=env.sim.client)


def _info(env: JengaEnv) -> dict:
    return env.task.evaluate(env.robot, env.scene, *env.scene.read())[2]


@pytest.mark.parametrize(
    ("target", "touched", "moved", "success"),
    [
        ("middle", "middle", None, 1.0),
        ("middle", "middle", "left", 1.0),  # moved by half the threshold
        ("middle", "middle", "right", 0.0),  # moved by 1.5 times the threshold
        ("middle", "left", None, 0.0),  # the wrong block touched
        ("random", "left", "middle", 0.0),  # JengaTarget: a neighbour of the target moved
        ("random", "right", None, 1.0),
    ],
)
def test_success_in_hand_built_states(target, touched, moved, success):
    env = JengaEnv(target=target, joint_noise=0.0, block_noise=0.0)
    _hand_on(env, touched, target_option=target == "random")
    if target == "random":
        assert env.target_name == touched
    info = _info(env)
    assert info["touched"] == (touched == env.target_name)
    assert info["d_left"] < 1e-9 and info["d_right"] < 1e-9
    if moved is not None:
        factor = 0.5 if moved == "left" and target == "middle" else 1.5
        _shift(env, moved, factor * UNDISTURBED_DISPLACEMENT)
        info = _info(env)
        assert info[f"d_{moved}"] == pytest.approx(factor * UNDISTURBED_DISPLACEMENT)
        assert info["touched"] == (touched == env.target_name)
    assert info["is_success"] == success
    env.close()
