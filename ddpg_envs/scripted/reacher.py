"""A resolved-rate (Jacobian) controller for the planar 3-link reacher tasks."""

from __future__ import annotations

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.reacher import JOINTS, ReacherEnv
from ddpg_envs.scripted.kinematics import damped_least_squares


class ReacherJacobianController:
    """Maps a reacher observation to joint torques that drive the fingertip to the target.

    Damped least squares: the joint velocity that moves the fingertip toward the target at
    ``gain`` times the distance, ``qdot* = J^T (J J^T + damping^2 I)^-1 gain e``, is tracked by a
    joint-velocity loop ``tau = velocity_gain (qdot* - qdot)``. The kinematics (link lengths)
    and the motor gears come from the env's own model.

    Args:
        env: the (unwrapped) reacher env.
        gain: 1/s; the fingertip's speed toward the target per metre of distance.
        velocity_gain: 1/s; the joint-velocity loop's gain, scaled per joint by the joint's
            inertia in the straight pose, so that each joint's loop has the same bandwidth
            (a single torque gain makes the light wrist chatter).
        damping: m; keeps the pseudo-inverse bounded near singular poses.
        posture_gain: 1/s; rate of the null-space pull toward a straight elbow and wrist.
    """

    def __init__(
        self,
        env: ReacherEnv,
        gain: float = 8.0,
        velocity_gain: float = 15.0,
        damping: float = 0.02,
        posture_gain: float = 2.0,
    ) -> None:
        model = env.physics.model
        link2, link3 = model.body("link2"), model.body("link3")
        fingertip = model.site("fingertip")
        self.lengths = np.array([float(link2.pos[0]), float(link3.pos[0]), float(fingertip.pos[0])])
        # The actuators are named after their joints.
        self.gears = np.array([float(model.actuator(j).gear[0]) for j in JOINTS])
        # The joint-space inertia's diagonal with the arm straight (kg m^2).
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        self.inertia = np.diag(full).copy()
        self.gain = gain
        self.velocity_gain = velocity_gain
        self.damping = damping
        self.posture_gain = posture_gain

    def jacobian(self, angles: np.ndarray) -> np.ndarray:
        """d(fingertip x, y)/d(joint angles), 2 x 3."""
        absolute = np.cumsum(angles)
        # Column i sums the contributions of link i and every link after it.
        dx = -np.cumsum((self.lengths * np.sin(absolute))[::-1])[::-1]
        dy = np.cumsum((self.lengths * np.cos(absolute))[::-1])[::-1]
        return np.stack([dx, dy])

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        cos, sin = observation[0:3], observation[3:6]
        to_target, velocity = observation[6:8], observation[8:11]
        angles = np.arctan2(sin, cos)
        jac = self.jacobian(angles)
        wanted = damped_least_squares(jac, self.gain * to_target, self.damping)
        # Null-space motion toward a straight elbow and wrist keeps them off their limits, where
        # the arm would otherwise fold up and stall; it does not move the fingertip.
        projector = np.eye(3) - np.linalg.pinv(jac) @ jac
        wanted += projector @ (self.posture_gain * np.array([0.0, -angles[1], -angles[2]]))
        torque = self.velocity_gain * self.inertia * (wanted - velocity)
        return np.clip(torque / self.gears, -1.0, 1.0).astype(np.float32)
