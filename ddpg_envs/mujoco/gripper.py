"""Planar arm with a two-finger gripper: the paper's ``gripper`` and ``gripperRandom`` tasks,
and ``GripperGoal``, the same task in the goal-conditioned form that HER trains on."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces

from ddpg_envs.core import tolerance
from ddpg_envs.mujoco.env import (
    DEFAULT_RENDER_SIZE,
    MujocoTaskEnv,
    RenderOptions,
    observation_box,
)
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.shaping import Tolerance, small_control
from ddpg_envs.mujoco.task import Task

if TYPE_CHECKING:
    from typing_extensions import Unpack  # typing's from Python 3.11

CONTROL_TIMESTEP = 0.02  # four 0.005 s physics steps per action
ARM_JOINTS = ("shoulder", "elbow", "wrist", "finger_top", "finger_bottom")
SHOULDER_HEIGHT = 0.5
LINK_LENGTH = 0.3
HAND_LENGTH = 0.11  # wrist to the fingertips' outer edge
#: ``gripper``: the payload's start (x, z of its centre) and the target, fixed.
FIXED_OBJECT = (0.4, 0.02)
FIXED_TARGET = (0.2, 0.3)
FIXED_ARM_NOISE = 0.05  # rad, on the three arm hinges of ``gripper``
# ``gripperRandom``: arm angles, payload x on the floor and target (x, z), uniform. The ranges
# keep the box within reach of a grasp from straight above (the wrist at most 0.6 m from the
# shoulder) and the target out of the folded arm's dead zone around the shoulder.
RANDOM_ARM = ((-0.6, 0.3), (-0.8, 0.8), (-0.8, 0.8))
RANDOM_OBJECT_X = (0.2, 0.45)
RANDOM_TARGET = ((0.1, 0.5), (0.1, 0.4))
MIN_START_CLEARANCE = 0.08  # m: elbow, wrist and fingertips above the floor at the start
#: The grasp site (between the fingertips) within this of the payload's centre: full reach.
REACH_DISTANCE = 0.02
#: The payload's centre within this of the target: full place reward, the goal's radius and the
#: task's success (``info["is_success"]``).
TARGET_RADIUS = 0.05
SHAPING_MARGIN = 0.3  # m: both terms are 0.1 this far beyond their bounds (gaussian)


class Gripper(Task):
    """Start state, observation and reward of the gripper tasks.

    Args:
        randomize: draw the arm pose, payload and target each episode (``gripperRandom``)
            instead of the fixed payload and target of ``gripper``.
    """

    control_timestep = CONTROL_TIMESTEP

    def __init__(self, randomize: bool = False) -> None:
        self.randomize = randomize
        self._reach = Tolerance((0.0, REACH_DISTANCE), margin=SHAPING_MARGIN)
        self._place = Tolerance((0.0, TARGET_RADIUS), margin=SHAPING_MARGIN)

    def bind(self, physics: Physics) -> None:
        model, data = physics.model, physics.data
        # The five arm joints are consecutive in qpos and qvel (the model declares them so):
        # one slice copy each in observation().
        arm = []
        for address_of in (physics.joint_qpos_address, physics.joint_dof_address):
            addresses = [address_of(j) for j in ARM_JOINTS]
            if addresses != list(range(addresses[0], addresses[0] + len(ARM_JOINTS))):
                raise ValueError(f"gripper model: arm joints not consecutive: {addresses}")
            arm.append(slice(addresses[0], addresses[0] + len(ARM_JOINTS)))
        self._arm_q, self._arm_v = arm
        self._obj_q = physics.joint_qpos_address("object_x")  # x, z, pitch follow
        self._obj_v = physics.joint_dof_address("object_x")
        origin = model.body("object").pos
        self._obj_origin_x, self._obj_origin_z = float(origin[0]), float(origin[2])
        self._mocap = int(model.body_mocapid[physics.body_id("target")])
        self._target = data.mocap_pos[self._mocap]  # live views
        self._grasp = data.site_xpos[physics.site_id("grasp")]

    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        qpos = physics.data.qpos
        if self.randomize:
            while True:  # rejection sampling: start with the arm clear of the floor
                angles = [rng.uniform(low, high) for low, high in RANDOM_ARM]
                if arm_clearance(angles) > MIN_START_CLEARANCE:
                    break
            object_xz = (rng.uniform(*RANDOM_OBJECT_X), FIXED_OBJECT[1])
            target = (rng.uniform(*RANDOM_TARGET[0]), rng.uniform(*RANDOM_TARGET[1]))
        else:
            angles = rng.uniform(-FIXED_ARM_NOISE, FIXED_ARM_NOISE, 3)
            object_xz, target = FIXED_OBJECT, FIXED_TARGET
        qpos[self._arm_q.start : self._arm_q.start + 3] = angles
        qpos[self._obj_q] = object_xz[0] - self._obj_origin_x
        qpos[self._obj_q + 1] = object_xz[1] - self._obj_origin_z
        self._target[:] = (target[0], 0.0, target[1])

    def after_step(self, physics: Physics) -> None:
        physics.kinematics()  # the grasp site at the same instant as the joints

    def object_position(self, physics: Physics) -> tuple[float, float]:
        """(x, z) of the payload's centre."""
        qpos = physics.data.qpos
        return qpos[self._obj_q] + self._obj_origin_x, qpos[self._obj_q + 1] + self._obj_origin_z

    def grasp_position(self, physics: Physics) -> tuple[float, float]:
        """(x, z) of the grasp site, between the fingertips."""
        return float(self._grasp[0]), float(self._grasp[2])

    def target_position(self, physics: Physics) -> tuple[float, float]:
        """(x, z) of the target."""
        return float(self._target[0]), float(self._target[2])

    def observation(self, physics: Physics) -> np.ndarray:
        qpos, qvel = physics.data.qpos, physics.data.qvel
        grasp, target, q, v = self._grasp, self._target, self._obj_q, self._obj_v
        obs = np.empty(21)
        obs[0:5] = qpos[self._arm_q]
        obs[5:10] = qvel[self._arm_v]
        obs[10] = grasp[0]
        obs[11] = grasp[2]
        obs[12] = qpos[q] + self._obj_origin_x
        obs[13] = qpos[q + 1] + self._obj_origin_z
        pitch = qpos[q + 2]
        obs[14] = math.cos(pitch)
        obs[15] = math.sin(pitch)
        obs[16:19] = qvel[v : v + 3]
        obs[19] = target[0]
        obs[20] = target[2]
        return obs

    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        obj_x, obj_z = self.object_position(physics)
        grasp, target = self._grasp, self._target
        reach = self._reach(math.hypot(grasp[0] - obj_x, grasp[2] - obj_z))
        place = self._place(math.hypot(target[0] - obj_x, target[2] - obj_z))
        control = small_control(action)
        terms = {"reach": reach, "place": place, "small_control": control}
        return control * (reach + place) / 2.0, terms

    def success(self, physics: Physics) -> bool:
        """The payload's centre is within :data:`TARGET_RADIUS` of the target."""
        obj_x, obj_z = self.object_position(physics)
        target = self._target
        return math.hypot(target[0] - obj_x, target[2] - obj_z) <= TARGET_RADIUS


def arm_clearance(angles) -> float:
    """The lowest height (m) of the elbow, wrist and fingertips for the three arm angles."""
    a1, a2, a3 = angles
    elbow = SHOULDER_HEIGHT - LINK_LENGTH * math.sin(a1)
    wrist = elbow - LINK_LENGTH * math.sin(a1 + a2)
    tips = wrist - HAND_LENGTH * math.sin(a1 + a2 + a3)
    return min(elbow, wrist, tips)


class GripperEnv(MujocoTaskEnv):
    """A planar arm with a two-finger gripper must pick up a box and carry it to a target.

    The paper's ``gripper`` ("grasp an object with an arm that has a gripper and carry it to a
    fixed target"; 5 actuators) and ``gripperRandom`` ("the same with arm, object and target
    randomized") on our own model: in the x-z plane, a shoulder 0.5 m above the floor, two
    0.3 m links and a hand on hinges, two fingers sliding toward each other, and a 0.1 kg box of
    4 cm on planar joints. Registered as ``ddpg_envs/Gripper-v0`` and
    ``ddpg_envs/GripperRandom-v0`` (the argument ``randomize``).

    ## Action space
    ``Box(-1, 1, (5,), float32)``: torques on the shoulder, elbow and wrist (gears 12, 8 and
    6 N m; gravity acts on the arm) and forces on the top and bottom fingers (gear 8 N;
    positive closes). Values outside [-1, 1] are clipped; NaN, inf or a wrong shape raise
    ``ValueError``.

    ## Observation space
    ``Box(-mjMAXVAL, mjMAXVAL, (21,), float64)``:

    | index | observation                                                   | unit     |
    |-------|---------------------------------------------------------------|----------|
    | 0-2   | shoulder, elbow, wrist angles (hand points down at sum pi/2)  | rad      |
    | 3-4   | top and bottom finger closings (0 open, 0.045 closed)         | m        |
    | 5-9   | the five velocities, in the order above                       | rad/s, m/s |
    | 10-11 | grasp site (between the fingertips) x, z                      | m        |
    | 12-13 | box centre x, z                                               | m        |
    | 14-15 | cos and sin of the box's pitch                                |          |
    | 16-18 | box velocity x, z and pitch rate                              | m/s, rad/s |
    | 19-20 | target x, z                                                   | m        |

    ## Rewards (per step, in [0, 1])
    ``small_control * (reach + place) / 2``: ``reach = tolerance(|grasp - box|, bounds=(0,
    0.02), margin=0.3)`` (moving toward the payload), ``place = tolerance(|box - target|,
    bounds=(0, 0.05), margin=0.3)`` (moving the payload to the target), both gaussian with 0.1
    at the margin, and ``small_control = 1 - 0.2 mean(u**2)``. Holding the box at the target
    scores about 1. The terms are in ``info``.

    ## Success
    ``info["is_success"]`` is 1.0 while the box's centre is within ``TARGET_RADIUS`` = 0.05 m
    of the target (where ``place`` is 1; ``GripperGoal``'s goal radius), else 0.0. The paper
    defines no success for these tasks; the final step's value (the box at the target at the
    episode's end) is what the benchmark harness counts as a successful episode.

    ## Starting state
    ``Gripper-v0``: the arm straight out (angles ``U(-0.05, 0.05)`` rad), fingers open, the box on
    the floor at x = 0.4 m, the target at (0.2, 0.3) m. ``GripperRandom-v0``: shoulder
    ``U(-0.6, 0.3)``, elbow and wrist ``U(-0.8, 0.8)`` rad (redrawn until the arm is 8 cm
    clear of the floor), the box at x ``U(0.2, 0.45)`` m, the target at x ``U(0.1, 0.5)``, z
    ``U(0.1, 0.4)`` m. At rest; drawn from the env's seeded generator.

    ## Episode end
    Truncated after 1000 steps (20 s; the registry's ``max_episode_steps``); never terminated.
    A simulation blow-up ends the episode with ``truncated=True`` and ``info["physics_error"]``.

    ## Arguments
    - ``randomize`` (False): randomize arm, box and target (``gripperRandom``).
    - ``render_mode``: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
    - ``width``, ``height`` (480): image size for ``"rgb_array"``.
    - ``camera`` (``"fixed"``): a side view of the whole workspace.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), for ``Gripper-v0`` and ``GripperRandom-v0``; the pixel
      versions are described by :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    def __init__(
        self,
        randomize: bool = False,
        camera: int | str | None = "fixed",
        **render: Unpack[RenderOptions],
    ) -> None:
        task = Gripper(randomize=randomize)
        super().__init__(Physics.from_asset("gripper.xml"), task, camera=camera, **render)


#: The entries of the flat observation under each key of GripperGoal's: ``observation`` is
#: everything but the target, which is the ``desired_goal`` (HER relabels it, so it must not
#: hide in the state); ``achieved_goal`` is the box's centre x, z.
GOAL_SLICES = {
    "observation": slice(0, 19),
    "achieved_goal": slice(12, 14),
    "desired_goal": slice(19, 21),
}
HIDDEN_GROUP = 5  # a visual group that MuJoCo's default options do not draw


class GripperGoalEnv(GripperEnv):
    """``GripperRandom`` in the goal-conditioned form of gymnasium-robotics, for HER.

    Registered as ``ddpg_envs/GripperGoal-v0``. The physics, task and start state are those of
    ``GripperRandom-v0``; the observation is split into a ``Dict`` and the reward is the sparse
    success indicator of ``compute_reward``, which HER re-evaluates on relabelled goals. The
    class implements the ``GoalEnv`` interface (``compute_reward``, ``compute_terminated``,
    ``compute_truncated``) without inheriting from ``gymnasium_robotics.GoalEnv``: importing
    gymnasium-robotics prints deprecation notices and registers hundreds of ids.

    ## Observation space
    ``Dict`` of float64 boxes (bounds +-mjMAXVAL):

    | key               | shape | content                                                |
    |-------------------|-------|--------------------------------------------------------|
    | ``observation``   | (19,) | entries 0-18 of ``GripperEnv``'s (all but the target)  |
    | ``achieved_goal`` | (2,)  | the box centre x, z (m)                                |
    | ``desired_goal``  | (2,)  | the target x, z (m)                                    |

    ## Rewards (per step, 0 or 1)
    ``compute_reward(achieved_goal, desired_goal, info) = tolerance(|achieved - desired|,
    bounds=(0, 0.05))``: 1 with the box centre within 0.05 m of the target, else 0; it accepts
    batches (any leading shape). No action cost: HER relabels goals, not actions, so the reward
    must be a function of the goals alone. ``info`` has ``is_success`` and the dense terms of
    ``GripperRandom`` (``reach``, ``place``, ``small_control``).

    Action space, start state, episode end and arguments: as :class:`GripperEnv` with
    ``randomize=True`` (episodes of 1000 steps; ``gym.make(..., max_episode_steps=N)`` shortens
    them, as HER setups usually do), plus ``show_goal`` (True): whether images draw the target
    sphere. ``GripperGoalPixels-v0`` passes False: HER replaces ``desired_goal`` with goals the
    episode reached, and an image that still showed the original target would contradict them.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), ``GripperGoal-v0``; the pixel versions are described
      by :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    # Every argument named, no **render: the benchmark harness reads an env's defaults down its
    # bases while a signature takes **kwargs, and GripperEnv's randomize=False is not this env's.
    def __init__(
        self,
        *,
        render_mode: str | None = None,
        width: int = DEFAULT_RENDER_SIZE,
        height: int = DEFAULT_RENDER_SIZE,
        camera: int | str | None = "fixed",
        show_goal: bool = True,
    ) -> None:
        super().__init__(
            randomize=True, render_mode=render_mode, width=width, height=height, camera=camera
        )
        self.show_goal = bool(show_goal)
        if not self.show_goal:
            # MuJoCo's default visual options draw groups 0-2 only, so both renderers skip a
            # group-5 geom and site; the physics does not read groups.
            model = self.physics.model
            model.geom_group[model.geom("target").id] = HIDDEN_GROUP
            model.site_group[self.physics.site_id("target")] = HIDDEN_GROUP
        self.observation_space = spaces.Dict(
            {key: observation_box(part.stop - part.start) for key, part in GOAL_SLICES.items()}
        )

    @staticmethod
    def _split(flat: np.ndarray) -> dict[str, np.ndarray]:
        return {key: flat[part].copy() for key, part in GOAL_SLICES.items()}

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        flat, info = super().reset(seed=seed, options=options)
        return self._split(flat), info

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        flat, _, terminated, truncated, info = super().step(action)  # dense reward unused
        obs = self._split(flat)
        if "physics_error" in info:
            return obs, 0.0, terminated, truncated, info
        # compute_reward's value for one pair of goals, on scalars (the batched form costs ~10x)
        gap = math.hypot(flat[12] - flat[19], flat[13] - flat[20])
        reward = 1.0 if gap <= TARGET_RADIUS else 0.0
        info["is_success"] = reward
        return obs, reward, terminated, truncated, info

    def compute_reward(
        self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None
    ) -> np.ndarray:
        """1 where the box is within the target radius of the goal, else 0; batched."""
        gap = np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)
        return np.asarray(tolerance(gap, bounds=(0.0, TARGET_RADIUS)), dtype=np.float64)

    def compute_terminated(
        self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None
    ) -> bool:
        """Never: reaching the goal does not end the episode (the arm must hold the box)."""
        return False

    def compute_truncated(
        self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None
    ) -> bool:
        """Never from the goals; the time limit comes from the registry."""
        return False
