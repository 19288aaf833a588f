"""A goal-tracking controller for the 3-D arm of the Reacher benchmark."""

from __future__ import annotations

import numpy as np

from ddpg_envs.mujoco.arm_reacher import ArmReacherEnv
from ddpg_envs.scripted.kinematics import SiteDynamics, damped_least_squares


class ArmReacherTrackingController:
    """Resolved-rate tracking of the moving goal.

    The wanted hand velocity is the goal's own velocity (from its position and angular speed in
    the observation) plus ``gain`` times the hand-to-goal vector; damped least squares through
    the hand's Jacobian turns it into joint velocities, which a joint-velocity loop scaled by
    the joint inertias tracks. Unlike the observation-only controllers, it reads the Jacobian
    and the joint velocities from the env's simulator, which is fine for a reference controller.

    Args:
        env: the (unwrapped) env.
        gain: 1/s, hand speed toward the goal per metre of distance.
        velocity_gain: 1/s, bandwidth of the joint-velocity loop.
        damping: m, keeps the pseudo-inverse bounded near singular poses.
    """

    def __init__(
        self,
        env: ArmReacherEnv,
        gain: float = 5.0,
        velocity_gain: float = 20.0,
        damping: float = 0.05,
    ) -> None:
        self.dynamics = SiteDynamics(env.physics, "hand")
        self.gain, self.velocity_gain, self.damping = gain, velocity_gain, damping

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        dynamics = self.dynamics
        goal, hand, speed = observation[26:29], observation[29:32], observation[32]
        goal_velocity = np.array([-speed * goal[1], speed * goal[0], 0.0])
        wanted = goal_velocity + self.gain * (goal - hand)
        joint_velocity = damped_least_squares(dynamics.jacobian(), wanted, self.damping)
        inertia = np.diag(dynamics.inertia())
        torque = self.velocity_gain * inertia * (joint_velocity - dynamics.physics.data.qvel)
        return np.clip(torque / dynamics.gears, -1.0, 1.0).astype(np.float32)
