"""The Franka Panda arm of pybullet_data, with torque, joint-velocity and end-effector control.

What the Jenga paper's authors saw ("the arm never learned to unfold its top joint") and what we
found when we checked every joint of this model:

* PyBullet gives every revolute joint a default *velocity motor* (target velocity 0). While it is
  enabled, ``TORQUE_CONTROL`` commands have no visible effect: with the default motors on, a full
  87 N m on any joint moves it by less than 1e-3 rad in a second. The motors must be switched off
  with ``setJointMotorControlArray(..., VELOCITY_CONTROL, forces=0)``, which :class:`Panda` does.
* A torque command lasts for one ``stepSimulation`` call only (Bullet clears it when the call
  returns): an env that sets it once per action and then calls ``stepSimulation`` several times
  drives the arm only during the first. Here one call per action advances all its substeps
  (see :class:`~ddpg_envs.bullet.sim.BulletSim`), so the torque acts for the whole action.
* Gravity holds the arm folded. In the stowed start pose the elbow (joint 4) carries about
  19 N m of gravity torque and the shoulder (joint 2) up to 50 N m when stretched. Torques of
  order 1 N m (an action space in newton metres, unscaled) can never unfold the elbow: under
  them it falls to its folded limit. Scaled to the URDF effort limits (87 N m for joints 1-4,
  12 N m for joints 5-7), every joint moves at least 0.75 rad each way within one second of
  full action from the start pose, joints that meet no obstacle reach their limits, and the
  elbow unfolds fully, all without gravity compensation (``tests/bullet/test_bullet_panda.py``).
* Uncapped, full torque spins the light wrist to Bullet's default speed cap of 100 rad/s, where
  the joint limits give way (joint 7 ends 0.25 rad past its stop and stays there); joint speeds
  are therefore capped at the URDF's largest velocity limit, 2.61 rad/s (``cap_joint_velocity``;
  Bullet's cap is one number per body).

The seed says its action space did include every joint; its code is not published, so which of
these it met cannot be told. The first and the third each freeze the elbow on their own
(``test_why_the_papers_arm_may_never_have_unfolded`` shows both); the second divides the
effective torque by the number of ``stepSimulation`` calls per action, which against gravity
can do the same.
Here all seven arm joints are in the action and reachable; the two finger joints are not in the
action (the paper's action is the arm's joint torques) and are held open by position motors.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pybullet as p

from ddpg_envs.bullet.sim import BulletSim

URDF = "franka_panda/panda.urdf"
ARM_JOINTS = (0, 1, 2, 3, 4, 5, 6)  # panda_joint1 ... panda_joint7
FINGER_JOINTS = (9, 10)
HAND_LINK = 8  # panda_hand
FINGER_LINKS = (9, 10)  # panda_leftfinger, panda_rightfinger
EE_LINK = 11  # panda_grasptarget: the point between the finger tips
SNAPSHOT_JOINTS = range(FINGER_JOINTS[-1] + 1)  # the arm's, the fixed hand joint, the fingers'
# The gripper for the touch test: the hand and the two fingers.
GRIPPER_LINKS = frozenset((HAND_LINK, *FINGER_LINKS))
# Franka's "ready" pose: elbow folded, gripper pointing down, the stowed pose of the paper's fig. 1.
STOW_POSE = (0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4)
FINGER_OPENING = 0.04  # m per finger, fully open (URDF upper limit)
FINGER_FORCE = 20.0  # N, the URDF effort limit of the finger joints
# The orientation the ee_delta mode holds: pointing straight down as panda-gym's, and turned a
# quarter about z so the hand (0.21 m long between the finger housings, 0.07 m across) lies along
# x, across the row of blocks rather than along it: 0.07 m fits between the blocks, 0.21 m would
# hit two at once; the fingers then close on a standing block's 0.03 m thickness.
EE_DOWN = p.getQuaternionFromEuler((math.pi, 0.0, math.pi / 2))
CONTROL_MODES = ("torque", "joint_velocity", "ee_delta")
# Position motors (ee_delta mode): Bullet's default gain 0.1 covers a third of each 1 cm target
# step per 1/60 s action; 0.3 covers about 0.7 with no overshoot; 0.5 and above overshoot and
# sag under gravity by a quarter of the commanded motion (measured at 4 substeps of 1/240 s).
POSITION_GAINS = [0.3] * 7
# Inverse-kinematics iterations (about 8 us each): 20 leave millimetres of error per step that
# add up to 40 % lag along y; 30 track within 0.7 mm of 50 at 60 % of their cost.
IK_ITERATIONS = 30


class Panda:
    """A fixed-base Panda in a :class:`BulletSim`.

    Args:
        sim: the world to load into.
        base_position: world position of the base, m.
        control_mode, torque_scale, ee_step: the action, one of :data:`CONTROL_MODES`, as the
            action table of :class:`~ddpg_envs.bullet.jenga.JengaEnv` says.
        gravity_compensation: add the arm's gravity torques to the commanded torques (torque mode;
            the sum is clipped to the effort limits).
        cap_joint_velocity: cap every joint's speed at the largest URDF velocity limit
            (2.61 rad/s; why: the module docstring). The real arm's controller never exceeds its
            velocity limits either.
        visuals: ``"full"``, ``"coarse"`` or ``"none"`` visual meshes, see
            :func:`~ddpg_envs.bullet.sim.urdf_variant`.
    """

    def __init__(
        self,
        sim: BulletSim,
        base_position: tuple[float, float, float],
        control_mode: str = "torque",
        torque_scale: float = 1.0,
        gravity_compensation: bool = False,
        ee_step: float = 0.01,
        cap_joint_velocity: bool = True,
        visuals: str = "full",
    ) -> None:
        if not torque_scale > 0:
            raise ValueError(f"Panda: torque_scale must be positive, got {torque_scale}")
        if not ee_step > 0:
            raise ValueError(f"Panda: ee_step must be positive, got {ee_step}")
        self.sim = sim
        self.control_mode = control_mode
        self.gravity_compensation = bool(gravity_compensation)
        self.ee_step = float(ee_step)
        c = sim.client
        self.body = sim.load_urdf(
            URDF, visuals=visuals, basePosition=base_position, useFixedBase=True
        )
        infos = [p.getJointInfo(self.body, j, physicsClientId=c) for j in ARM_JOINTS]
        self.lower = np.array([i[8] for i in infos])
        self.upper = np.array([i[9] for i in infos])
        self.effort = np.array([i[10] for i in infos])
        self.max_velocity = np.array([i[11] for i in infos])
        self.max_torque = self.effort * float(torque_scale)
        if cap_joint_velocity:
            p.changeDynamics(
                self.body, -1, maxJointVelocity=float(self.max_velocity.max()), physicsClientId=c
            )
        self._joints = list(ARM_JOINTS)
        self._zeros_movable = [0.0] * (len(ARM_JOINTS) + len(FINGER_JOINTS))
        self._finger_q = [FINGER_OPENING] * len(FINGER_JOINTS)
        self.action_dim = 3 if control_mode == "ee_delta" else len(ARM_JOINTS)

    def reset(self, joint_positions: np.ndarray) -> None:
        """Puts the arm at rest at ``joint_positions`` and (re)arms the motors of the mode."""
        c = self.sim.client
        for j, q in zip(ARM_JOINTS, joint_positions, strict=True):
            p.resetJointState(self.body, j, float(q), 0.0, physicsClientId=c)
        for j in FINGER_JOINTS:
            p.resetJointState(self.body, j, FINGER_OPENING, 0.0, physicsClientId=c)
        self._motors(
            p.POSITION_CONTROL,
            list(FINGER_JOINTS),
            targetPositions=self._finger_q,
            forces=[FINGER_FORCE] * len(FINGER_JOINTS),
        )
        if self.control_mode == "torque":
            # Off with the default velocity motors, or torques do nothing (module docstring).
            self._motors(p.VELOCITY_CONTROL, forces=[0.0] * 7)
        else:
            # Hold the start pose until the first action.
            self._position_targets(np.asarray(joint_positions, dtype=np.float64))

    def _motors(self, mode: int, joints: list[int] | None = None, **kwargs: Any) -> None:
        """``setJointMotorControlArray`` of the arm joints (or of ``joints``)."""
        p.setJointMotorControlArray(
            self.body, joints or self._joints, mode, physicsClientId=self.sim.client, **kwargs
        )

    def _position_targets(self, q: np.ndarray) -> None:
        self._motors(
            p.POSITION_CONTROL,
            targetPositions=q.tolist(),
            forces=self.effort.tolist(),
            positionGains=POSITION_GAINS,
        )

    def set_action(self, action: np.ndarray) -> None:
        """Sends one (checked, clipped) action to the motors, for the next ``sim.step()``."""
        c = self.sim.client
        if self.control_mode == "torque":
            tau = action * self.max_torque
            if self.gravity_compensation:
                q = [s[0] for s in p.getJointStates(self.body, range(9), physicsClientId=c)]
                tau = tau + np.asarray(
                    p.calculateInverseDynamics(
                        self.body, q, self._zeros_movable, self._zeros_movable, physicsClientId=c
                    )[:7]
                )
                np.clip(tau, -self.effort, self.effort, out=tau)
            self._motors(p.TORQUE_CONTROL, forces=tau.tolist())
            return
        if self.control_mode == "joint_velocity":
            self._motors(
                p.VELOCITY_CONTROL,
                targetVelocities=(action * self.max_velocity).tolist(),
                forces=self.effort.tolist(),
            )
            return
        target = np.array(self.ee_pose()[0]) + action * self.ee_step
        q = p.calculateInverseKinematics(
            self.body,
            EE_LINK,
            target.tolist(),
            EE_DOWN,
            maxNumIterations=IK_ITERATIONS,
            physicsClientId=c,
        )
        self._position_targets(np.clip(np.asarray(q[:7]), self.lower, self.upper))

    def joint_state(self) -> tuple[list[float], list[float]]:
        """Arm joint angles (rad) and velocities (rad/s), as lists (see JengaScene.read)."""
        states = p.getJointStates(self.body, self._joints, physicsClientId=self.sim.client)
        return [s[0] for s in states], [s[1] for s in states]

    def snapshot(self) -> list[tuple[float, float]]:
        """The angle and velocity of every joint up to the fingers, for :meth:`restore` in a
        rebuilt world."""
        states = p.getJointStates(self.body, SNAPSHOT_JOINTS, physicsClientId=self.sim.client)
        return [(s[0], s[1]) for s in states]

    def restore(self, joints: list[tuple[float, float]]) -> None:
        for j, (q, qd) in enumerate(joints):
            p.resetJointState(self.body, j, q, qd, physicsClientId=self.sim.client)

    def ee_pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """World position and orientation quaternion (x, y, z, w) of the end effector.

        With forward kinematics: the link frame Bullet caches is the one from *before* the last
        step's integration (1e-4 m behind at full speed), and stale after ``resetJointState``.
        """
        s = p.getLinkState(
            self.body, EE_LINK, computeForwardKinematics=True, physicsClientId=self.sim.client
        )
        return s[4], s[5]

    def gripper_touches(self, body: int) -> bool:
        """Whether the hand or a finger is in contact with ``body`` (Bullet's contact points)."""
        contacts = p.getContactPoints(self.body, body, physicsClientId=self.sim.client)
        return any(cp[3] in GRIPPER_LINKS for cp in contacts)
