"""Planar cheetah, the paper's ``cheetah`` and ``hardCheetah`` tasks."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ddpg_envs.mujoco.env import MujocoTaskEnv, RenderOptions
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.shaping import Tolerance, small_control
from ddpg_envs.mujoco.task import Task, perturbed_reference_state

if TYPE_CHECKING:
    from typing_extensions import Unpack  # typing's from Python 3.11

CONTROL_TIMESTEP = 0.01  # one 0.01 s physics step per action, as the Control Suite's cheetah
#: Forward speed (m/s) of full reward, the Control Suite's; reward grows linearly up to it.
RUN_SPEED = 10.0
LEG_JOINTS = ("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot")
# Start-state noise: positions U(-0.1, 0.1) (rad or m) around the model's pose, velocities
# 0.1 N(0, 1), as Gymnasium's HalfCheetah.
START_POSITION_NOISE = 0.1
START_VELOCITY_NOISE = 0.1


class Cheetah(Task):
    """Start state, observation and reward of the cheetah tasks.

    The ``stiff_joints`` argument is applied by :class:`CheetahEnv` to the compiled model; the
    task itself is the same for both variants.
    """

    control_timestep = CONTROL_TIMESTEP

    def __init__(self) -> None:
        # clip(v / RUN_SPEED, 0, 1), written as the Control Suite writes it.
        self._run = Tolerance(
            (RUN_SPEED, float("inf")), margin=RUN_SPEED, value_at_margin=0.0, sigmoid="linear"
        )

    def bind(self, physics: Physics) -> None:
        self._rootx_q = physics.joint_qpos_address("rootx")
        self._rootx_v = physics.joint_dof_address("rootx")

    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        perturbed_reference_state(physics, rng, START_POSITION_NOISE, START_VELOCITY_NOISE)

    def observation(self, physics: Physics) -> np.ndarray:
        data = physics.data
        # Everything but the root's x position, which grows without bound and says nothing of
        # the gait (the Control Suite's and Gymnasium's choice).
        return np.concatenate((data.qpos[self._rootx_q + 1 :], data.qvel))

    def forward_velocity(self, physics: Physics) -> float:
        """Horizontal velocity of the torso's origin, m/s (positive = forward)."""
        return float(physics.data.qvel[self._rootx_v])

    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        velocity = self.forward_velocity(physics)
        run = self._run(velocity)
        control = small_control(action)
        return run * control, {"run": run, "small_control": control, "forward_velocity": velocity}


class CheetahEnv(MujocoTaskEnv):
    """A planar two-legged "cheetah" must run forward as fast as it can.

    The paper's ``cheetah`` and ``hardCheetah`` tasks on our own model: a 1 m torso with a head,
    a back and a front leg of thigh, shin and foot, 20 kg in all, in the x-z plane on a root of
    two slides (x, z) and a hinge (pitch). Every leg joint has a stiffness that springs it back to
    its rest angle; ``HardCheetah-v0`` is the same model with those stiffnesses set to zero
    ("without the stabilizing joint stiffness", as in the paper). Registered as
    ``ddpg_envs/Cheetah-v0`` and ``ddpg_envs/HardCheetah-v0`` (the argument ``stiff_joints``).

    ## Action space
    ``Box(-1, 1, (6,), float32)``: torques on the back thigh, shin, foot and front thigh, shin,
    foot, scaled by the gears 120, 90, 60, 120, 60 and 30 N m. Values outside [-1, 1] are
    clipped; NaN, inf or a wrong shape raise ``ValueError``.

    ## Observation space
    ``Box(-mjMAXVAL, mjMAXVAL, (17,), float64)``:

    | index | observation                                                | unit       |
    |-------|------------------------------------------------------------|------------|
    | 0     | torso height above its start pose (root z)                 | m          |
    | 1     | torso pitch (root hinge)                                   | rad        |
    | 2-7   | bthigh, bshin, bfoot, fthigh, fshin, ffoot angles          | rad        |
    | 8     | forward velocity of the torso origin (root x)              | m/s        |
    | 9     | vertical velocity (root z)                                 | m/s        |
    | 10    | pitch rate                                                 | rad/s      |
    | 11-16 | angular velocities of the six leg joints, in the order above | rad/s    |

    ## Rewards (per step, in [0, 1])
    ``run * small_control``: ``run = tolerance(v, bounds=(10, inf), margin=10,
    sigmoid="linear", value_at_margin=0)`` = ``clip(v / 10, 0, 1)`` of the forward velocity ``v``
    (m/s), the Control Suite's run reward; ``small_control = 1 - 0.2 mean(u**2)``. Standing
    still or running backward scores 0. ``info`` has ``run``, ``small_control`` and
    ``forward_velocity``.

    ## Success
    None defined: the paper gives this task no success condition, only its return, so ``info``
    has no ``is_success`` and the benchmark harness leaves its success rate empty.

    ## Starting state
    The model's pose (standing, torso 0.65 m up) plus ``U(-0.1, 0.1)`` on every position
    coordinate and ``0.1 N(0, 1)`` on every velocity, drawn from the env's seeded generator.

    ## Episode end
    Truncated after 1000 steps (10 s; the registry's ``max_episode_steps``); never terminated,
    not even upside down (the paper's cheetah and the Control Suite's never end early).
    A simulation blow-up ends the episode with ``truncated=True`` and ``info["physics_error"]``.

    ## Arguments
    - ``stiff_joints`` (True): keep the leg joints' stiffness; False is ``hardCheetah``.
    - ``render_mode``: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
    - ``width``, ``height`` (480): image size for ``"rgb_array"``.
    - ``camera`` (``"side"``): a side view that follows the cheetah.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), for ``Cheetah-v0`` and ``HardCheetah-v0``; the pixel
      versions are described by :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    def __init__(
        self,
        stiff_joints: bool = True,
        camera: int | str | None = "side",
        **render: Unpack[RenderOptions],
    ) -> None:
        physics = Physics.from_asset("cheetah.xml")
        if not stiff_joints:
            physics.model.jnt_stiffness[:] = 0.0
        self.stiff_joints = stiff_joints
        super().__init__(physics, Cheetah(), camera=camera, **render)
