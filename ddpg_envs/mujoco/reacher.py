"""Planar 3-link reacher, the paper's ``reacher`` (random target) and ``fixedReacher`` tasks."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ddpg_envs.mujoco.env import MujocoTaskEnv, RenderOptions
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.shaping import Tolerance, small_control
from ddpg_envs.mujoco.task import Task

if TYPE_CHECKING:
    from typing_extensions import Unpack  # typing's from Python 3.11

CONTROL_TIMESTEP = 0.02  # two 0.01 s physics steps per action, the Control Suite reacher's 0.02 s
JOINTS = ("shoulder", "elbow", "wrist")
# Random targets lie in the annulus of the Control Suite's reacher, all within the 0.24 m reach.
TARGET_RADIUS_RANGE = (0.05, 0.20)
#: The target of ``fixedReacher``: 0.17 m from the shoulder, up and to the right.
FIXED_TARGET = (0.12, 0.12)
#: The fingertip sphere (radius 0.01 m) touches the target sphere (0.02 m) when their centres are
#: this close: full reward there, and the task's success (``info["is_success"]``).
TOUCH_DISTANCE = 0.03
# Outside it, a long-tailed decay that is still 0.1 at 0.1 m beyond, so every pose has a gradient.
NEAR_MARGIN = 0.1
START_VELOCITY_NOISE = 0.01


class Reacher(Task):
    """Start state, observation and reward of the reacher tasks.

    Args:
        random_target: draw the target each episode (``reacher``) instead of using
            :data:`FIXED_TARGET` (``fixedReacher``).
    """

    control_timestep = CONTROL_TIMESTEP

    def __init__(self, random_target: bool = True) -> None:
        self.random_target = random_target
        self._near = Tolerance((0.0, TOUCH_DISTANCE), margin=NEAR_MARGIN, sigmoid="long_tail")

    def bind(self, physics: Physics) -> None:
        model = physics.model
        self._qpos = [physics.joint_qpos_address(j) for j in JOINTS]
        self._qvel = [physics.joint_dof_address(j) for j in JOINTS]
        self._limits = [
            tuple(model.jnt_range[model.joint(j).id])
            if model.jnt_limited[model.joint(j).id]
            else (-math.pi, math.pi)
            for j in JOINTS
        ]
        self._mocap = int(model.body_mocapid[physics.body_id("target")])
        # Live views into MjData: reading an element of a view costs less than an attribute chain.
        self._finger = physics.data.site_xpos[physics.site_id("fingertip")]
        self._target = physics.data.mocap_pos[self._mocap]

    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        qpos = physics.data.qpos
        for address, (low, high) in zip(self._qpos, self._limits, strict=False):
            qpos[address] = rng.uniform(low, high)
        physics.data.qvel[:] = START_VELOCITY_NOISE * rng.standard_normal(physics.model.nv)
        if self.random_target:
            angle = rng.uniform(-math.pi, math.pi)
            radius = rng.uniform(*TARGET_RADIUS_RANGE)
            x, y = radius * math.cos(angle), radius * math.sin(angle)
        else:
            x, y = FIXED_TARGET
        physics.data.mocap_pos[self._mocap] = (x, y, 0.0)

    def after_step(self, physics: Physics) -> None:
        # The fingertip's site position must belong to the same instant as the joint angles.
        physics.kinematics()

    def observation(self, physics: Physics) -> np.ndarray:
        qpos, qvel = physics.data.qpos, physics.data.qvel
        q0, q1, q2 = qpos[self._qpos[0]], qpos[self._qpos[1]], qpos[self._qpos[2]]
        finger, target = self._finger, self._target
        return np.array(
            [
                math.cos(q0),
                math.cos(q1),
                math.cos(q2),
                math.sin(q0),
                math.sin(q1),
                math.sin(q2),
                target[0] - finger[0],
                target[1] - finger[1],
                qvel[self._qvel[0]],
                qvel[self._qvel[1]],
                qvel[self._qvel[2]],
            ]
        )

    def finger_to_target(self, physics: Physics) -> float:
        """Planar distance from the fingertip's centre to the target's centre, in metres."""
        finger, target = self._finger, self._target
        return math.hypot(target[0] - finger[0], target[1] - finger[1])

    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        near = self._near(self.finger_to_target(physics))
        control = small_control(action)
        return near * control, {"near": near, "small_control": control}

    def success(self, physics: Physics) -> bool:
        """The fingertip sphere touches the target sphere (the reward's full-marks region)."""
        return self.finger_to_target(physics) <= TOUCH_DISTANCE


class ReacherEnv(MujocoTaskEnv):
    """A planar arm of three links on hinges must bring its fingertip to a target.

    The paper's ``reacher`` ("move a 3-DOF arm from a random start to a random target") and
    ``fixedReacher`` (the same to a fixed target), on our own model: links of 0.10, 0.08 and
    0.06 m in the horizontal plane; the elbow and wrist turn +-160 degrees, the shoulder freely.
    Registered as ``ddpg_envs/Reacher-v0`` and ``ddpg_envs/FixedReacher-v0`` (the argument
    ``random_target``).

    ## Action space
    ``Box(-1, 1, (3,), float32)``: torques on the shoulder, elbow and wrist, scaled by the gears
    0.05, 0.03 and 0.015 N m. Values outside [-1, 1] are clipped; NaN, inf or a wrong shape raise
    ``ValueError``.

    ## Observation space
    ``Box(-mjMAXVAL, mjMAXVAL, (11,), float64)``:

    | index | observation                                        | unit  |
    |-------|----------------------------------------------------|-------|
    | 0-2   | cos of the shoulder, elbow, wrist angles           |       |
    | 3-5   | sin of the shoulder, elbow, wrist angles           |       |
    | 6-7   | target minus fingertip, x and y                    | m     |
    | 8-10  | shoulder, elbow, wrist angular velocities          | rad/s |

    The fingertip position is recomputed after every step, so it belongs to the same instant as
    the joint angles.

    ## Rewards (per step, in [0.8, 1] x [0, 1])
    ``near * small_control``: ``near = tolerance(d, bounds=(0, 0.03), margin=0.1,
    sigmoid="long_tail")`` of the fingertip-to-target distance ``d`` (1 while the fingertip
    sphere touches the target sphere, 0.1 at 0.1 m beyond, about 0.01 at 0.3 m), and
    ``small_control = 1 - 0.2 mean(u**2)``, the action cost. Both terms are in ``info``.

    ## Success
    ``info["is_success"]`` is 1.0 while the fingertip sphere touches the target sphere (centres
    within ``TOUCH_DISTANCE`` = 0.03 m, where ``near`` is 1), else 0.0. The paper defines no
    success for this task; this one is the reward's own full-marks region, and the final step's
    value (the fingertip on the target at the episode's end) is what the benchmark harness
    counts as a successful episode.

    ## Starting state
    Shoulder angle ``U(-pi, pi)``, elbow and wrist uniform within their limits, velocities
    ``0.01 N(0, 1)``. ``Reacher-v0``: the target at angle ``U(-pi, pi)`` and radius
    ``U(0.05, 0.20)`` m from the shoulder. ``FixedReacher-v0``: the target at (0.12, 0.12) m.
    All drawn from the env's seeded generator.

    ## Episode end
    Truncated after 1000 steps (20 s; the registry's ``max_episode_steps``); never terminated.
    A simulation blow-up ends the episode with ``truncated=True`` and ``info["physics_error"]``.

    ## Arguments
    - ``random_target`` (True): a new target each episode; False uses the fixed target.
    - ``render_mode``: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
    - ``width``, ``height`` (480): image size for ``"rgb_array"``.
    - ``camera`` (``"fixed"``): a top view of the whole workspace.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), for ``Reacher-v0`` and ``FixedReacher-v0``; the pixel
      versions are described by :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    def __init__(
        self,
        random_target: bool = True,
        camera: int | str | None = "fixed",
        **render: Unpack[RenderOptions],
    ) -> None:
        task = Reacher(random_target=random_target)
        super().__init__(Physics.from_asset("reacher3.xml"), task, camera=camera, **render)
