"""Cart-pole swing-up and balance, the paper's ``cartpole`` and ``cartpoleBalance`` tasks."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ddpg_envs.core import Tolerance
from ddpg_envs.mujoco.env import MujocoTaskEnv, RenderOptions
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.shaping import small_control
from ddpg_envs.mujoco.task import Task

if TYPE_CHECKING:
    from typing_extensions import Unpack  # typing's from Python 3.11

CONTROL_TIMESTEP = 0.01  # one 0.01 s physics step per action, as the Control Suite's cartpole
# Start-state noise of the Control Suite's cartpole.
SWING_UP_NOISE = 0.01
BALANCE_CART_RANGE = 0.25
BALANCE_ANGLE_RANGE = 0.034
#: The Control Suite's success region, the sparse reward's 1 and every variant's success
#: (``info["is_success"]``): cart within 0.25 m of the centre, pole within ~5.7 degrees of upright.
SPARSE_CART_BOUNDS = (-0.25, 0.25)
SPARSE_UPRIGHT_BOUNDS = (0.995, 1.0)


class Cartpole(Task):
    """Start state, observation and reward of the cart-pole tasks.

    Args:
        swing_up: start hanging down (swing-up) instead of near upright (balance).
        sparse: reward 1 inside the success region and 0 elsewhere instead of the smooth reward.
    """

    control_timestep = CONTROL_TIMESTEP

    def __init__(self, swing_up: bool = True, sparse: bool = False) -> None:
        self.swing_up = swing_up
        self.sparse = sparse
        self._centered = Tolerance(margin=2.0)
        self._small_velocity = Tolerance(margin=5.0)
        self._sparse_centered = Tolerance(bounds=SPARSE_CART_BOUNDS)
        self._sparse_upright = Tolerance(bounds=SPARSE_UPRIGHT_BOUNDS)

    def bind(self, physics: Physics) -> None:
        # Array indices of the two joints, looked up once per physics object.
        self._x = physics.joint_qpos_address("slider")
        self._theta = physics.joint_qpos_address("hinge")
        self._xdot = physics.joint_dof_address("slider")
        self._thetadot = physics.joint_dof_address("hinge")

    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        qpos = physics.data.qpos
        if self.swing_up:
            qpos[self._x] = SWING_UP_NOISE * rng.standard_normal()
            qpos[self._theta] = math.pi + SWING_UP_NOISE * rng.standard_normal()
        else:
            qpos[self._x] = rng.uniform(-BALANCE_CART_RANGE, BALANCE_CART_RANGE)
            qpos[self._theta] = rng.uniform(-BALANCE_ANGLE_RANGE, BALANCE_ANGLE_RANGE)
        physics.data.qvel[:] = SWING_UP_NOISE * rng.standard_normal(physics.model.nv)

    def observation(self, physics: Physics) -> np.ndarray:
        qpos, qvel = physics.data.qpos, physics.data.qvel
        theta = qpos[self._theta]
        return np.array(
            [
                qpos[self._x],
                math.cos(theta),
                math.sin(theta),
                qvel[self._xdot],
                qvel[self._thetadot],
            ]
        )

    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        qpos, qvel = physics.data.qpos, physics.data.qvel
        cart_position = float(qpos[self._x])
        cos_angle = math.cos(qpos[self._theta])
        if self.sparse:
            centered = self._sparse_centered(cart_position)
            upright = self._sparse_upright(cos_angle)
            return centered * upright, {"centered": centered, "upright": upright}
        upright = (cos_angle + 1.0) / 2.0
        centered = (1.0 + self._centered(cart_position)) / 2.0
        # (4 + tolerance(u, margin=1, sigmoid="quadratic", value_at_margin=0)) / 5 = 1 - u^2 / 5
        control = small_control(action)
        small_velocity = (1.0 + self._small_velocity(float(qvel[self._thetadot]))) / 2.0
        terms = {
            "upright": upright,
            "centered": centered,
            "small_control": control,
            "small_velocity": small_velocity,
        }
        return upright * centered * control * small_velocity, terms

    def success(self, physics: Physics) -> bool:
        """Cart and pole in the success region (where the sparse reward is 1)."""
        qpos = physics.data.qpos
        centered = self._sparse_centered(float(qpos[self._x]))
        return centered * self._sparse_upright(math.cos(qpos[self._theta])) == 1.0


class CartpoleEnv(MujocoTaskEnv):
    """A pole hinged on a cart that a force moves along a rail.

    The paper's ``cartpole`` (swing-up) and ``cartpoleBalance`` tasks, with the definitions of
    DeepMind's Control Suite, their maintained descendant. Registered as
    ``ddpg_envs/CartpoleSwingup-v0``, ``CartpoleBalance-v0``, ``CartpoleSwingupSparse-v0`` and
    ``CartpoleBalanceSparse-v0`` (the arguments ``swing_up`` and ``sparse``).

    ## Action space
    ``Box(-1, 1, (1,), float32)``: the force on the cart, scaled by the motor's gear of 10 to
    [-10, 10] N. Values outside [-1, 1] are clipped; NaN, inf or a wrong shape raise
    ``ValueError``.

    ## Observation space
    ``Box(-1e10, 1e10, (5,), float64)`` (MuJoCo's ``mjMAXVAL``: beyond it the state has diverged):

    | index | observation                         | unit  |
    |-------|-------------------------------------|-------|
    | 0     | cart position x (rail is +-1.8)     | m     |
    | 1     | cos of the pole angle (1 = upright) |       |
    | 2     | sin of the pole angle               |       |
    | 3     | cart velocity                       | m/s   |
    | 4     | pole angular velocity               | rad/s |

    ## Rewards (per step, in [0, 1])
    Dense (``sparse=False``): ``upright * centered * small_control * small_velocity`` with
    ``upright = (cos + 1) / 2``, ``centered = (1 + tolerance(x, margin=2)) / 2``,
    ``small_control = (4 + tolerance(u, margin=1, sigmoid="quadratic", value_at_margin=0)) / 5``,
    ``small_velocity = (1 + tolerance(angular velocity, margin=5)) / 2``. Upright, centred,
    still and unforced scores 1; hanging down scores 0.
    Sparse (``sparse=True``): 1 when ``|x| <= 0.25`` and ``cos >= 0.995``, else 0.
    The terms are in ``info``.

    ## Success
    ``info["is_success"]`` is 1.0 while the cart is within 0.25 m of the centre and the pole
    within about 5.7 degrees of upright (``|x| <= 0.25`` and ``cos >= 0.995``: the Control
    Suite's success region, where the sparse reward is 1), else 0.0, in all four variants. The
    paper defines no success; the final step's value (swung up, or still balanced, and centred
    at the episode's end) is what the benchmark harness counts as a successful episode.

    ## Starting state
    Swing-up: pole hanging down, angle ``pi + 0.01 N(0, 1)``, cart at ``0.01 N(0, 1)``.
    Balance: angle ``U(-0.034, 0.034)`` rad from upright, cart ``U(-0.25, 0.25)`` m.
    Velocities ``0.01 N(0, 1)``. All drawn from the env's seeded generator.

    ## Episode end
    Truncated after 1000 steps (10 s; the registry's ``max_episode_steps``); never terminated.
    A simulation blow-up ends the episode with ``truncated=True`` and ``info["physics_error"]``.

    ## Arguments
    - ``swing_up`` (True): start hanging down; False starts near upright (balance).
    - ``sparse`` (False): the sparse reward instead of the dense one.
    - ``render_mode``: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
    - ``width``, ``height`` (480): image size for ``"rgb_array"``.
    - ``camera`` (``"fixed"``): ``"fixed"`` sees the whole rail; ``"track"`` follows the cart.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), for ``CartpoleSwingup-v0``, ``CartpoleBalance-v0``,
      ``CartpoleSwingupSparse-v0`` and ``CartpoleBalanceSparse-v0``; the pixel versions are
      described by :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    def __init__(
        self,
        swing_up: bool = True,
        sparse: bool = False,
        camera: int | str | None = "fixed",
        **render: Unpack[RenderOptions],
    ) -> None:
        task = Cartpole(swing_up=swing_up, sparse=sparse)
        super().__init__(Physics.from_asset("cartpole.xml"), task, camera=camera, **render)
