"""A scripted grasp-and-carry for the planar gripper tasks."""

from __future__ import annotations

import math

import numpy as np

from ddpg_envs.mujoco.gripper import CONTROL_TIMESTEP, GripperEnv
from ddpg_envs.scripted.kinematics import SiteDynamics, damped_least_squares

OPEN, CLOSE = -1.0, 1.0
HAND_DOWN = math.pi / 2  # the sum of the arm angles with the hand pointing at the floor
TASK_DAMPING = 0.01  # m (and rad): regularizes the task-space inverse near singular poses
APPROACH_HEIGHT = 0.15  # m above the box's centre, before descending onto it
#: m: the grasp site this far above the box centre keeps the fingertips off the floor
GRASP_HEIGHT = 0.015


class GripperGraspController:
    """Approach the box from above, descend, close the fingers, carry it to the target, hold.

    Each phase sets a goal for the grasp site; a computed-torque law in the task coordinates
    (site x, z and the hand's angle) through the site's Jacobian, the joint-space inertia and
    the arm's own gravity and Coriolis torques (``qfrc_bias``) drives it there with the hand
    pointing down. Like the ArmReacher tracker, it reads the Jacobian, the bias torques
    and the joint velocities from the env's simulator; the box and target come from the
    observation. Call :meth:`reset` at each episode start.

    Args:
        env: the (unwrapped) gripper env (``GripperEnv`` or ``GripperGoalEnv``).
        stiffness: 1/s^2; the task-space error dynamics are ``e'' + 2 sqrt(k) e' + k e = 0``.
        carry_time: seconds to move the box from the floor to the target.
        max_speed: m/s; the grasp site's reference moves toward each phase's goal no faster
            (a step change of goal would swing the arm through the box).
    """

    def __init__(
        self,
        env: GripperEnv,
        stiffness: float = 100.0,
        carry_time: float = 1.5,
        max_speed: float = 0.4,
    ) -> None:
        self.dynamics = SiteDynamics(env.physics, "grasp")
        self.stiffness = stiffness
        self.damping = 2.0 * math.sqrt(stiffness)  # critically damped
        self.carry_steps = round(carry_time / CONTROL_TIMESTEP)
        self.max_step = max_speed * CONTROL_TIMESTEP
        self._task_jac = np.ones((3, 3))
        self.reset()

    def reset(self) -> None:
        self.phase = "approach"
        self._phase_steps = 0
        self._carry_from = np.zeros(2)
        self._hold_offset = np.zeros(2)
        self._reference: np.ndarray | None = None

    def _next(self, phase: str) -> None:
        self.phase, self._phase_steps = phase, 0

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        grasp, box, target = observation[10:12], observation[12:14], observation[19:21]
        self._phase_steps += 1
        if self._reference is None:
            self._reference = grasp.copy()
        if self.phase == "approach":
            goal, fingers = box + np.array([0.0, APPROACH_HEIGHT]), OPEN
            if np.linalg.norm(goal - grasp) < 0.02 or self._phase_steps > 150:
                self._next("descend")
        elif self.phase == "descend":
            goal, fingers = box + np.array([0.0, GRASP_HEIGHT]), OPEN
            if np.linalg.norm(goal - grasp) < 0.008 or self._phase_steps > 100:
                self._next("close")
        elif self.phase == "close":
            goal, fingers = grasp.copy(), CLOSE
            if self._phase_steps > 25:
                self._carry_from = grasp.copy()
                self._hold_offset = grasp - box  # carry so that the box, not the site, arrives
                self._next("carry")
        else:  # carry, then hold at the target
            fraction = min(1.0, self._phase_steps / self.carry_steps)
            end = target + self._hold_offset
            goal, fingers = self._carry_from + fraction * (end - self._carry_from), CLOSE
        step = goal - self._reference
        length = float(np.linalg.norm(step))
        if length > self.max_step:
            step *= self.max_step / length
        self._reference += step
        return self._arm_action(self._reference - grasp, fingers)

    def _arm_action(self, error: np.ndarray, fingers: float) -> np.ndarray:
        dynamics = self.dynamics
        data = dynamics.physics.data
        # Task coordinates (x, z of the grasp site, hand angle); the hand angle is the sum of
        # the three hinge angles, so its Jacobian row is all ones.
        self._task_jac[:2] = dynamics.jacobian()[[0, 2], :3]
        angle = float(data.qpos[0] + data.qpos[1] + data.qpos[2])
        task_error = np.array([error[0], error[1], HAND_DOWN - angle])
        task_velocity = self._task_jac @ data.qvel[:3]
        wanted = self.stiffness * task_error - self.damping * task_velocity  # accelerations
        accel = damped_least_squares(self._task_jac, wanted, TASK_DAMPING)
        torque = dynamics.inertia()[:3, :3] @ accel + data.qfrc_bias[:3]
        action = np.empty(5, dtype=np.float32)
        action[:3] = np.clip(torque / dynamics.gears[:3], -1.0, 1.0)
        action[3:] = fingers
        return action
