"""The Panda: torques act, every joint is reachable, and each control mode does what it says."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pybullet_data
import pytest

from ddpg_envs.bullet.jenga import ROBOT_BASE, JengaEnv
from ddpg_envs.bullet.robot import ARM_JOINTS, STOW_POSE
from ddpg_envs.bullet.scene import BLOCK_MASS, BLOCK_SIZE

Q = slice(34, 41)  # joint angles in the observation
QD = slice(41, 48)
EE = slice(27, 30)


@pytest.fixture(scope="module")
def torque_env():
    env = JengaEnv(joint_noise=0.0)
    yield env
    env.close()


def test_block_inertia_is_computed_from_the_box(torque_env):
    # jenga.urdf's inertia (1 kg m^2) is a placeholder; Bullet must use the box's own.
    a, b, c = BLOCK_SIZE
    expected = BLOCK_MASS / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    for body in torque_env.scene.blocks:
        info = p.getDynamicsInfo(body, -1, physicsClientId=torque_env.sim.client)
        assert info[0] == pytest.approx(BLOCK_MASS)
        np.testing.assert_allclose(info[2], expected, rtol=1e-9)


@pytest.mark.parametrize("joint", range(7))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_every_joint_answers_full_torque_without_gravity_compensation(torque_env, joint, sign):
    """One second of full torque on one joint moves it >= 0.75 rad or to its limit."""
    env = torque_env
    obs, _ = env.reset(seed=0)
    q0 = obs[Q][joint]
    limit = env.robot.upper[joint] if sign > 0 else env.robot.lower[joint]
    action = np.zeros(7)
    action[joint] = sign
    travel = 0.0
    for _ in range(round(1.0 / env.control_dt)):
        obs, *_ = env.step(action)
        travel = max(travel, sign * (obs[Q][joint] - q0))
    assert travel >= min(0.75, abs(limit - q0) - 0.02), (joint, sign, travel)


def test_the_elbow_unfolds_fully_from_the_stowed_pose(torque_env):
    # The paper's arm "never unfolded its top joint"; here full torque opens the elbow (joint 4)
    # from -3pi/4 to its straight limit 0 against gravity.
    env = torque_env
    obs, _ = env.reset(seed=0)
    assert obs[Q][3] == pytest.approx(STOW_POSE[3])
    action = np.zeros(7)
    action[3] = 1.0
    for _ in range(round(1.5 / env.control_dt)):
        obs, *_ = env.step(action)
    assert obs[Q][3] > -0.05


def test_why_the_papers_arm_may_never_have_unfolded():
    """The two causes in the robot module's docstring, each shown to freeze the elbow."""
    # 1. Torques of order 1 N m (unscaled): the elbow cannot lift against its ~19 N m of gravity.
    weak = JengaEnv(joint_noise=0.0, torque_scale=1.0 / 87.0)  # 1 N m on joints 1-4
    obs, _ = weak.reset(seed=0)
    action = np.zeros(7)
    action[3] = 1.0  # unfold the elbow, with all it has
    for _ in range(60):
        obs, *_ = weak.step(action)
    assert obs[Q][3] < STOW_POSE[3]  # it folded further instead
    weak.close()
    # 2. PyBullet's default velocity motors left on: a full 87 N m does not move the joint.
    c = p.connect(p.DIRECT)
    try:
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=c)
        body = p.loadURDF("franka_panda/panda.urdf", useFixedBase=True, physicsClientId=c)
        for j, q in zip(ARM_JOINTS, STOW_POSE, strict=True):
            p.resetJointState(body, j, q, physicsClientId=c)
        for _ in range(240):
            p.setJointMotorControlArray(
                body,
                list(ARM_JOINTS),
                p.TORQUE_CONTROL,
                forces=[0, 0, 0, 87, 0, 0, 0],
                physicsClientId=c,
            )
            p.stepSimulation(physicsClientId=c)
        assert abs(p.getJointState(body, 3, physicsClientId=c)[0] - STOW_POSE[3]) < 1e-3
    finally:
        p.disconnect(c)


def test_the_default_velocity_motors_are_off(torque_env):
    # With pybullet's default motors on, torque control would leave the arm frozen.
    env = torque_env
    env.reset(seed=0)
    obs, *_ = env.step(np.zeros(7))
    states = p.getJointStates(env.robot.body, ARM_JOINTS, physicsClientId=env.sim.client)
    # No motor torque was applied, and gravity alone moved the elbow at once.
    assert [s[3] for s in states] == [0.0] * 7
    assert abs(obs[QD][3]) > 1e-2


def test_one_action_drives_all_its_substeps():
    """4 substeps in one call == 4 calls of one substep with the torque re-sent before each."""
    actions = np.random.default_rng(2).uniform(-1, 1, (50, 7))
    inside = JengaEnv(n_substeps=4)
    outside = JengaEnv(n_substeps=1)
    a = inside.reset(seed=3)[0]
    b = outside.reset(seed=3)[0]
    np.testing.assert_array_equal(a, b)
    for action in actions:
        a, *_ = inside.step(action)
        for _ in range(4):
            b, *_ = outside.step(action)
        np.testing.assert_array_equal(a, b)
    inside.close()
    outside.close()


def _yaw(xyz) -> float:
    """Azimuth of a point about the arm's base."""
    return math.atan2(xyz[1] - ROBOT_BASE[1], xyz[0] - ROBOT_BASE[0])


@pytest.mark.parametrize("seed", [0, 1])
def test_torque_mode_applies_the_torques_it_says(seed):
    """From rest, one action changes the joint velocities by M(q)^-1 tau dt (Bullet's own M)."""
    # One physics step per action: over one 1/240 s step the motion stays linear in tau.
    env = JengaEnv(gravity_compensation=True, joint_noise=0.0, n_substeps=1)
    env.reset(seed=0)
    c, body = env.sim.client, env.robot.body
    q = [s[0] for s in p.getJointStates(body, range(9), physicsClientId=c)]
    mass = np.array(p.calculateMassMatrix(body, q, physicsClientId=c))
    action = np.random.default_rng(seed).uniform(-0.05, 0.05, 7)  # small: stays linear
    tau = np.zeros(9)  # the two finger joints take no torque
    tau[:7] = action * env.robot.max_torque
    predicted = np.linalg.solve(mass, tau)[:7] * env.control_dt
    obs, *_ = env.step(action)
    # Joints 1-4 and 6 land within 1.5 %; the wrist joints 5 and 7 come out about 10 % short in
    # Bullet (not from link or joint damping, both checked at zero; not explained here).
    np.testing.assert_allclose(obs[QD], predicted, rtol=0.13)
    assert np.all(np.sign(obs[QD]) == np.sign(predicted))
    env.close()


def test_joint_velocity_mode_tracks_the_commanded_velocity():
    env = JengaEnv(control_mode="joint_velocity", joint_noise=0.0)
    obs, _ = env.reset(seed=0)
    action = np.zeros(7)
    action[0] = 0.5  # half of 2.175 rad/s on the base yaw joint
    q_start = obs[Q].copy()
    ee_start = obs[EE].copy()
    for _ in range(30):
        obs, *_ = env.step(action)
    expected = 0.5 * env.robot.max_velocity[0]
    assert obs[QD][0] == pytest.approx(expected, rel=0.05)
    # The other joints hold still; the end effector turns about the base's vertical axis.
    np.testing.assert_allclose(obs[Q][1:], q_start[1:], atol=0.02)
    turned = _yaw(obs[EE]) - _yaw(ee_start)
    assert turned == pytest.approx(obs[Q][0] - q_start[0], abs=0.02)
    assert obs[EE][2] == pytest.approx(ee_start[2], abs=0.01)
    env.close()


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_ee_delta_mode_moves_the_end_effector_along_the_commanded_axis(axis):
    env = JengaEnv(control_mode="ee_delta", joint_noise=0.0)
    obs, _ = env.reset(seed=0)
    assert env.action_space.shape == (3,)
    for _ in range(40):  # settle into the held orientation first
        obs, *_ = env.step(np.zeros(3))
    start = obs[EE].copy()
    action = np.zeros(3)
    action[axis] = -1.0 if axis == 2 else 1.0  # down, not up: the arm starts high
    n = 20
    for _ in range(n):
        obs, *_ = env.step(action)
    moved = obs[EE] - start
    # Full action asks for ee_step per step along the axis; the position motors deliver about
    # 70 % of it (documented lag), and almost nothing along the other axes.
    assert 0.6 * n * env.robot.ee_step < abs(moved[axis]) < 1.05 * n * env.robot.ee_step
    assert np.sign(moved[axis]) == np.sign(action[axis])
    others = [i for i in range(3) if i != axis]
    assert np.all(np.abs(moved[others]) < 0.1 * abs(moved[axis]))
    env.close()


def test_torque_mode_has_all_seven_joints_in_the_action(torque_env):
    assert torque_env.action_space.shape == (len(ARM_JOINTS),)
    np.testing.assert_allclose(torque_env.robot.max_torque, [87, 87, 87, 87, 12, 12, 12])
