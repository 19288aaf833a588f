"""Planar biped, the paper's ``walker2d`` task: forward fast, and a fall ends the episode."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ddpg_envs.mujoco.env import MujocoTaskEnv, RenderOptions
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.shaping import Tolerance, small_control
from ddpg_envs.mujoco.task import Task, perturbed_reference_state

if TYPE_CHECKING:
    from typing_extensions import Unpack  # typing's from Python 3.11

CONTROL_TIMESTEP = 0.025  # ten 0.0025 s physics steps per action, the Control Suite walker's
#: Torso-centre height (m) of full ``standing`` reward; the torso stands 1.25 m high.
STAND_HEIGHT = 1.2
STAND_MARGIN = 0.6
#: Forward speed (m/s) of full ``move`` reward, the Control Suite's run speed: "as fast as
#: possible" with a reward that keeps growing up to a brisk run.
RUN_SPEED = 8.0
#: A fall: the torso centre below this height (m; standing is 1.25) ...
FALL_HEIGHT = 0.8
#: ... or the torso pitched more than this from upright (rad, about 57 degrees).
FALL_PITCH = 1.0
#: Added to the reward of the step on which the walker falls (which ends the episode).
FALL_PENALTY = -1.0
START_POSITION_NOISE = 0.05
START_VELOCITY_NOISE = 0.05


class Walker(Task):
    """Start state, observation, reward and fall termination of the walker task.

    Args:
        move_speed: forward speed of full ``move`` reward (m/s).
    """

    control_timestep = CONTROL_TIMESTEP

    def __init__(self, move_speed: float = RUN_SPEED) -> None:
        if not move_speed > 0:
            raise ValueError(f"Walker: move_speed must be positive, got {move_speed}")
        self.move_speed = float(move_speed)
        self._standing = Tolerance((STAND_HEIGHT, float("inf")), margin=STAND_MARGIN)
        # clip(v / move_speed, 0, 1)
        self._move = Tolerance(
            (self.move_speed, float("inf")),
            margin=self.move_speed,
            value_at_margin=0.0,
            sigmoid="linear",
        )

    def bind(self, physics: Physics) -> None:
        self._x_q = physics.joint_qpos_address("rootx")
        self._x_v = physics.joint_dof_address("rootx")
        self._z_q = physics.joint_qpos_address("rootz")
        self._pitch_q = physics.joint_qpos_address("rooty")
        # The root slides start at the torso's model position, so its height is this + rootz.
        self._z0 = float(physics.model.body("torso").pos[2])

    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        perturbed_reference_state(physics, rng, START_POSITION_NOISE, START_VELOCITY_NOISE)
        model, data = physics.model, physics.data
        # Keep the joints inside their limits: the knees rest at 0, their upper limit.
        for j in range(model.njnt):
            if model.jnt_limited[j]:
                adr = model.jnt_qposadr[j]
                data.qpos[adr] = np.clip(data.qpos[adr], *model.jnt_range[j])
        data.qpos[self._z_q] = 0.0  # feet on the floor, not in it

    def torso_height(self, physics: Physics) -> float:
        return self._z0 + float(physics.data.qpos[self._z_q])

    def torso_pitch(self, physics: Physics) -> float:
        return float(physics.data.qpos[self._pitch_q])

    def observation(self, physics: Physics) -> np.ndarray:
        data = physics.data
        obs = np.concatenate((data.qpos[self._x_q + 1 :], data.qvel))
        obs[0] += self._z0  # root z offset -> torso height above the floor
        return obs

    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        height, pitch = self.torso_height(physics), self.torso_pitch(physics)
        standing = self._standing(height)
        upright = (1.0 + math.cos(pitch)) / 2.0
        stand = (3.0 * standing + upright) / 4.0
        move = self._move(float(physics.data.qvel[self._x_v]))
        control = small_control(action)
        penalty = FALL_PENALTY if _fallen(height, pitch) else 0.0
        terms = {
            "standing": standing,
            "upright": upright,
            "move": move,
            "small_control": control,
            "fall_penalty": penalty,
        }
        return stand * (5.0 * move + 1.0) / 6.0 * control + penalty, terms

    def terminated(self, physics: Physics) -> bool:
        """A fall: the torso is below :data:`FALL_HEIGHT` or pitched beyond :data:`FALL_PITCH`."""
        return _fallen(self.torso_height(physics), self.torso_pitch(physics))


def _fallen(height: float, pitch: float) -> bool:
    return height < FALL_HEIGHT or abs(pitch) > FALL_PITCH


class WalkerEnv(MujocoTaskEnv):
    """A planar biped must go forward as fast as it can without falling.

    The paper's ``walker2d`` ("go forward as fast as possible without falling or pitching the
    torso too far; falls end the episode with a penalty") on our own model: a 0.5 m torso
    whose centre stands 1.25 m high, on two legs of thigh, leg and foot, 22 kg in all, in the x-z
    plane. Registered as ``ddpg_envs/Walker-v0``.

    ## Action space
    ``Box(-1, 1, (6,), float32)``: torques on the right hip, knee, ankle and left hip, knee,
    ankle, scaled by the gears 100, 60, 30, 100, 60 and 30 N m. Values outside [-1, 1] are
    clipped; NaN, inf or a wrong shape raise ``ValueError``.

    ## Observation space
    ``Box(-mjMAXVAL, mjMAXVAL, (17,), float64)``:

    | index | observation                                                       | unit  |
    |-------|-------------------------------------------------------------------|-------|
    | 0     | torso-centre height above the floor (1.25 standing)               | m     |
    | 1     | torso pitch (0 upright, positive leaning back)                    | rad   |
    | 2-7   | right hip, knee, ankle, left hip, knee, ankle angles              | rad   |
    | 8     | forward velocity of the torso centre                              | m/s   |
    | 9     | vertical velocity of the torso centre                             | m/s   |
    | 10    | pitch rate                                                        | rad/s |
    | 11-16 | angular velocities of the six leg joints, in the order above      | rad/s |

    Hip angles grow as the leg swings forward, knee angles are negative when bent.

    ## Rewards (per step, in [0, 1] except on the falling step, in [-1, 0])
    ``stand * (5 move + 1) / 6 * small_control + fall_penalty`` (the Control Suite's walker
    reward, plus the paper's fall penalty) with ``stand = (3 standing + upright) / 4``,
    ``standing = tolerance(h, bounds=(1.2, inf), margin=0.6)`` of the torso height ``h``,
    ``upright = (1 + cos(pitch)) / 2``, ``move = clip(v / move_speed, 0, 1)`` of the forward
    velocity (``tolerance(v, bounds=(move_speed, inf), margin=move_speed, sigmoid="linear",
    value_at_margin=0)``), ``small_control = 1 - 0.2 mean(u**2)``, and ``fall_penalty = -1`` on
    the step that ends in a fall, 0 otherwise. Standing still upright scores ``1/6`` per step
    (times the action cost). All terms are in ``info``.

    ## Success
    None defined: the paper gives this task no success condition, only its return, so ``info``
    has no ``is_success`` and the benchmark harness leaves its success rate empty.

    ## Starting state
    Standing: the model's pose plus ``U(-0.05, 0.05)`` on the x position, pitch and every joint
    angle (clipped into the joint limits), the feet on the floor, velocities ``0.05 N(0, 1)``;
    drawn from the env's seeded generator.

    ## Episode end
    Terminated on a fall: torso-centre height below 0.8 m or ``|pitch| > 1.0`` rad (about 57
    degrees), with the fall penalty on that step. Otherwise truncated after 1000 steps (25 s;
    the registry's ``max_episode_steps``). A simulation blow-up ends the episode with
    ``truncated=True`` and ``info["physics_error"]``.

    ## Arguments
    - ``move_speed`` (8.0): forward speed of full ``move`` reward, m/s (1.0 is a walk).
    - ``render_mode``: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
    - ``width``, ``height`` (480): image size for ``"rgb_array"``.
    - ``camera`` (``"side"``): a side view that follows the walker.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), ``Walker-v0``; the pixel versions are described by
      :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    def __init__(
        self,
        move_speed: float = RUN_SPEED,
        camera: int | str | None = "side",
        **render: Unpack[RenderOptions],
    ) -> None:
        task = Walker(move_speed=move_speed)
        super().__init__(Physics.from_asset("walker.xml"), task, camera=camera, **render)
