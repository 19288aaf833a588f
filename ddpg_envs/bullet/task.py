"""The Jenga tasks: what the agent observes, its reward, its success and the episode's end.

As panda-gym's and dm_control's tasks: a task reads the world through the
:class:`~ddpg_envs.bullet.robot.Panda` and the :class:`~ddpg_envs.bullet.scene.JengaScene` and
never steps or renders it. :class:`TouchTask` is the paper's (touch the target block, leave the
other two standing), :class:`PlaceTask` the goal-conditioned one (move the target block to a goal
place); :class:`~ddpg_envs.bullet.jenga.JengaEnv` and
:class:`~ddpg_envs.bullet.jenga.JengaPlaceEnv` compose them with the world and document them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from ddpg_envs.bullet.robot import Panda
from ddpg_envs.bullet.scene import TARGETS, JengaScene, Positions
from ddpg_envs.core.spaces import observation_box

# An observation vector longer than this (Euclidean norm over m, m/s, rad/s) means the solver blew
# up; such a state ends the episode and is never returned, so it also bounds every entry of the
# observation space.
BLOWUP_LIMIT = 1e3
# No part of the hand or fingers is farther than 0.27 m from the end-effector point (the corners
# of their bounding boxes over random arm poses), and no point of a block farther than 0.08 m from
# its centre: beyond 0.4 m the gripper cannot touch the target, and Bullet is not asked.
CONTACT_RANGE = 0.4  # m
# Observation layout.
BLOCK_OBS = 9  # position, linear velocity, angular velocity
BASE_OBS = 3 * BLOCK_OBS + 7 + 14  # blocks, ee position + quaternion, joint angles + velocities
ONE_HOT = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
TARGET_CHOICES = (*TARGETS, "random")
#: Success's bound on every other block's displacement (its centre's distance from its start);
#: why 1 cm: ``JengaEnv``'s Success. A block that tips over drops its centre from 0.075 m above
#: the table to 0.025 m or less.
UNDISTURBED_DISPLACEMENT = 0.01  # m
GOAL_REGION = ((-0.25, 0.05), (-0.25, 0.25))  # x and y ranges of the goal on the table, m
DISTANCE_THRESHOLD = 0.05  # m, success radius, as gymnasium-robotics' Fetch tasks
REWARD_TYPES = ("sparse", "dense")


def touch_success(touched: bool, displacements: Sequence[float], target: int) -> bool:
    """The touch task's success: the target block touched while every other block's
    displacement stays below :data:`UNDISTURBED_DISPLACEMENT`."""
    return touched and all(
        d < UNDISTURBED_DISPLACEMENT for i, d in enumerate(displacements) if i != target
    )


def state_error(obs: Any) -> str | None:
    """What is wrong with the state an observation shows, or None (the goals of a ``Dict``
    observation derive from the same poses as its ``observation``)."""
    flat = obs if isinstance(obs, np.ndarray) else obs["observation"]
    # One dot product: NaN and inf propagate into it, and a norm within the limit bounds
    # every entry (the observation space's bounds).
    if flat @ flat <= BLOWUP_LIMIT * BLOWUP_LIMIT:  # False for NaN as well
        return None
    if not np.isfinite(flat).all():
        return "non-finite state"
    return f"state norm {math.sqrt(flat @ flat):.3g} exceeds {BLOWUP_LIMIT:g}"


class TouchTask:
    """Touch the target block without disturbing the other two (``Jenga-v0``, ``JengaTarget-v0``).

    Args:
        target, target_in_obs: as :class:`~ddpg_envs.bullet.jenga.JengaEnv`'s.
        owner: the env's name, which error messages start with.
    """

    ends_at_touch = True

    def __init__(
        self, target: str = "middle", target_in_obs: bool | None = None, owner: str = "TouchTask"
    ) -> None:
        if target not in TARGET_CHOICES:
            raise ValueError(f"{owner}: target must be one of {TARGET_CHOICES}, got {target!r}")
        self.owner = owner
        self.target = target
        self.target_in_obs = (target == "random") if target_in_obs is None else bool(target_in_obs)
        #: This episode's target: an index into ``TARGETS`` and the scene's blocks.
        self.target_index = TARGETS.index("middle" if target == "random" else target)

    @property
    def target_name(self) -> str:
        return TARGETS[self.target_index]

    def observation_space(self) -> spaces.Space:
        return observation_box(BASE_OBS + (3 if self.target_in_obs else 0), BLOWUP_LIMIT)

    # ------------------------------------------------------------------ episode start
    def select_target(self, rng: np.random.Generator, options: Mapping[str, Any] | None) -> None:
        """This episode's target: ``options["target"]`` when given, else a draw from ``rng``
        when the target is random. Called before the world is reset, so the draw comes first
        from the env's generator."""
        options = options or {}
        unknown = set(options) - {"target"}
        if unknown:
            raise ValueError(f"{self.owner}.reset: unknown options {sorted(unknown)}")
        if "target" in options:
            if options["target"] not in TARGETS:
                raise ValueError(
                    f"{self.owner}.reset: options['target'] must be one of {TARGETS}, "
                    f"got {options['target']!r}"
                )
            self.target_index = TARGETS.index(options["target"])
        elif self.target == "random":
            self.target_index = int(rng.integers(3))

    def reset_goal(self, scene: JengaScene, rng: np.random.Generator) -> None:
        """Draws the episode's goal once the scene is placed; the touch task has none."""

    # ------------------------------------------------------------------ every step
    def evaluate(
        self, robot: Panda, scene: JengaScene, positions: Positions, block_flat: list[float]
    ) -> tuple[Any, float, dict[str, Any]]:
        """Observation, reward and info of the current state, from the scene's
        :meth:`~ddpg_envs.bullet.scene.JengaScene.read` (``block_flat`` is extended in place).

        The observation is the flat layout of ``JengaEnv``'s docstring, made by one numpy
        conversion of one Python list."""
        ee_pos, ee_orn = robot.ee_pose()
        q, qd = robot.joint_state()
        values = block_flat
        values += ee_pos
        values += ee_orn
        values += q
        values += qd
        t = self.target_index
        if self.target_in_obs:
            values += ONE_HOT[t]
        obs = np.array(values)
        d_target = math.dist(ee_pos, positions[t])
        disp = scene.displacements(positions)
        reward = -(d_target + sum(disp) - disp[t])
        touched = d_target < CONTACT_RANGE and robot.gripper_touches(scene.blocks[t])
        info = {
            "d_gripper_target": d_target,
            "d_left": disp[0],
            "d_middle": disp[1],
            "d_right": disp[2],
            "target": TARGETS[t],
            "touched": touched,
            "is_success": float(touch_success(touched, disp, t)),
        }
        return obs, reward, info

    def episode_end(self, positions: Positions, info: dict[str, Any]) -> tuple[bool, bool]:
        """``(terminated, truncated)`` of a step: the touch terminates, a success or not (where
        :attr:`ends_at_touch`); a block off the table truncates (and says so in ``info``) unless
        the step terminates anyway."""
        terminated = self.ends_at_touch and bool(info["touched"])
        off = JengaScene.off_table(positions)
        if off and not terminated:
            info["failure"] = "block_off_table"
            info["off_table"] = [TARGETS[i] for i in off]
            return False, True
        return terminated, False

    # ------------------------------------------------------------------ copies and pickles
    def snapshot(self) -> dict[str, Any]:
        """The task's attributes: its arguments and what ``reset`` drew (target, goal)."""
        return dict(vars(self))

    def restore(self, snapshot: Mapping[str, Any]) -> None:
        vars(self).update(snapshot)


class PlaceTask(TouchTask):
    """Move the target block to a goal place on the table (``JengaPlace-v0``), in
    gymnasium-robotics' goal-conditioned form.

    Args:
        target, target_in_obs, owner: as :class:`TouchTask`.
        reward_type: ``"sparse"`` (``-(d > distance_threshold)``) or ``"dense"`` (``-d``).
        distance_threshold: the success radius, m.
    """

    ends_at_touch = False  # as gymnasium-robotics: neither the goal nor a touch ends the episode

    def __init__(
        self,
        target: str = "middle",
        target_in_obs: bool | None = None,
        reward_type: str = "sparse",
        distance_threshold: float = DISTANCE_THRESHOLD,
        owner: str = "PlaceTask",
    ) -> None:
        if reward_type not in REWARD_TYPES:
            raise ValueError(
                f"{owner}: reward_type must be one of {REWARD_TYPES}, got {reward_type!r}"
            )
        if not distance_threshold > 0:
            raise ValueError(
                f"{owner}: distance_threshold must be positive, got {distance_threshold}"
            )
        self.reward_type = reward_type
        self.distance_threshold = float(distance_threshold)
        self.goal = np.zeros(2)
        super().__init__(target, target_in_obs, owner)

    def observation_space(self) -> spaces.Space:
        goal = observation_box(2, BLOWUP_LIMIT)
        flat = super().observation_space()
        return spaces.Dict({"observation": flat, "achieved_goal": goal, "desired_goal": goal})

    def reset_goal(self, scene: JengaScene, rng: np.random.Generator) -> None:
        start = scene.start[self.target_index, :2]
        while True:  # rejection sampling: the goal must not start out reached
            goal = np.array([rng.uniform(lo, hi) for lo, hi in GOAL_REGION])
            if np.linalg.norm(goal - start) > self.distance_threshold:
                break
        self.goal = goal

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray | float:
        d = np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)
        if self.reward_type == "sparse":
            return -(d > self.distance_threshold).astype(np.float64)
        return -d

    def evaluate(
        self, robot: Panda, scene: JengaScene, positions: Positions, block_flat: list[float]
    ) -> tuple[Any, float, dict[str, Any]]:
        flat, _, info = super().evaluate(robot, scene, positions, block_flat)
        achieved = np.array(positions[self.target_index][:2])
        obs = {"observation": flat, "achieved_goal": achieved, "desired_goal": self.goal.copy()}
        d = float(np.linalg.norm(achieved - self.goal))
        info["d_goal"] = d
        info["is_success"] = float(d <= self.distance_threshold)
        reward = float(self.compute_reward(achieved, self.goal, info))
        return obs, reward, info
