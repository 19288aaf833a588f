"""The Franka Panda Jenga envs (``Jenga-v0``, ``JengaTarget-v0``, ``JengaPlace-v0``).

Each env composes, as panda-gym's envs do, a :class:`~ddpg_envs.bullet.sim.BulletSim` (one
``DIRECT`` PyBullet server per env), a :class:`~ddpg_envs.bullet.robot.Panda`, the
:class:`~ddpg_envs.bullet.scene.JengaScene` and a task of :mod:`ddpg_envs.bullet.task`. The
world is built once in the constructor; ``reset`` restores a snapshot of the freshly built world
and then sets the seeded start poses, so that an episode depends only on its seed and actions,
not on what ran before in the same world.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
import pybullet as p
from gymnasium import spaces

from ddpg_envs.bullet.robot import CONTROL_MODES, STOW_POSE, Panda
from ddpg_envs.bullet.scene import (
    BLOCK_NOISE,
    BLOCK_SPACING,
    ROW_CENTER,
    TABLE_TOP,
    JengaScene,
)
from ddpg_envs.bullet.sim import BulletSim
from ddpg_envs.bullet.task import (
    DISTANCE_THRESHOLD,
    GOAL_REGION,
    UNDISTURBED_DISPLACEMENT,
    PlaceTask,
    TouchTask,
    state_error,
    touch_success,
)
from ddpg_envs.core import ActionChecker

# The envs, and the task's names that users import from the env's module.
__all__ = [
    "GOAL_REGION",
    "UNDISTURBED_DISPLACEMENT",
    "JengaEnv",
    "JengaPlaceEnv",
    "touch_success",
]

# ---- defaults the paper left open (reasons in the JengaEnv docstring) ----
TIME_STEP = 1.0 / 240.0  # PyBullet's default physics step
N_SUBSTEPS = 4  # -> 60 actions per simulated second
JOINT_NOISE = 0.02  # rad, uniform, on each arm joint's start angle
ROBOT_BASE = (-0.65, 0.0, TABLE_TOP)  # on the table, near its -x edge
# Camera: a fixed three-quarter view from the front-left that frames the raised arm and all
# three blocks, none hiding another (the point looked at in m, distance m, angles degrees).
DEFAULT_CAMERA: dict[str, Any] = {
    "target": (-0.35, 0.0, 0.9),
    "distance": 1.6,
    "yaw": 125.0,
    "pitch": -30.0,
    "fov": 60.0,
}
CAMERA_NEAR, CAMERA_FAR = 0.05, 5.0
# Smaller than the MuJoCo envs' 480: PyBullet's CPU camera (TinyRenderer) takes about 20 ms a
# frame at 64x64 and about 600 ms at 480x480 (measured on a 2-core x86_64 machine).
DEFAULT_RENDER_SIZE = 64


def _task_attribute(name: str, doc: str | None = None) -> property:
    """A read-only attribute of the env that is its task's attribute ``name``."""
    return property(lambda env: getattr(env.task, name), doc=doc)


class JengaEnv(gym.Env):
    """Touch the target Jenga block with the Panda's gripper without disturbing the other two.

    The paper's task (``Jenga-v0``) with ``target="middle"``: a Franka Panda with a fixed base on a
    table faces three Jenga blocks (0.15 x 0.05 x 0.03 m, 0.05 kg, inertia computed by Bullet from
    the box) standing upright in a row 0.1 m apart, 0.55 m in front of its base. "Left" is +y,
    on the arm's left when it looks along +x.

    ## Action space
    ``Box(-1, 1, (n,), float32)``; NaN, infinite or wrongly shaped actions raise ``ValueError``,
    finite values outside the bounds are clipped.

    | control_mode       | n | meaning of action ``a``                                          |
    |--------------------|---|------------------------------------------------------------------|
    | ``torque``         | 7 | joint torques ``a * torque_scale * effort_limit`` (the paper)    |
    | ``joint_velocity`` | 7 | target joint velocities ``a * velocity_limit``                   |
    | ``ee_delta``       | 3 | end-effector target ``current + a * ee_step`` (m, world x, y, z) |

    - ``torque``: the effort limits are 87 N m for joints 1-4 and 12 N m for 5-7; the torques
      are held for the whole action, with the velocity motors off.
    - ``joint_velocity``: the velocity limits are 2.175 / 2.61 rad/s; the motors act at the
      effort limits.
    - ``ee_delta``: through Bullet's inverse kinematics and position motors, the gripper kept
      pointing down and the hand across the row of blocks; the motors lag: about 70 % of each
      step is done within it.

    ## Observation space
    ``Box(-1e3, 1e3, (48,), float64)``, 51 with ``target_in_obs`` (a state beyond the bounds
    ends the episode, see below, and is never returned):

    | index | observation                                                  | unit  |
    |-------|--------------------------------------------------------------|-------|
    | 0-2   | left block position                                          | m     |
    | 3-5   | left block linear velocity                                   | m/s   |
    | 6-8   | left block angular velocity                                  | rad/s |
    | 9-17  | the same 9 numbers for the middle block                      |       |
    | 18-26 | the same 9 numbers for the right block                       |       |
    | 27-29 | end effector (the point between the finger tips) position    | m     |
    | 30-33 | end effector orientation, quaternion (x, y, z, w)            |       |
    | 34-40 | arm joint angles (joints 1-7)                                | rad   |
    | 41-47 | arm joint velocities                                         | rad/s |
    | 48-50 | (``target_in_obs`` only) one-hot target: left, middle, right |       |

    ## Rewards
    Per step ``-(d_GT + d_A + d_B)`` (the source report's equation 1, ``-(d_GM + d_LD + d_RD)``):
    ``d_GT`` the distance from the end effector to the target block's centre, ``d_A``, ``d_B`` the
    displacements of the two other blocks' centres from their start positions. ``info`` holds
    ``d_gripper_target`` and ``d_left`` / ``d_middle`` / ``d_right`` (every block's displacement;
    the target's own is not in the reward).

    ## Success
    ``info["is_success"]`` (1.0 or 0.0, a float as in gymnasium-robotics) is 1.0 when the hand
    or a finger touches the target block while each of the two other blocks is displaced by
    less than ``UNDISTURBED_DISPLACEMENT`` = 0.01 m from its start (``d_left`` / ``d_middle`` /
    ``d_right``): the task's point, touching the target without disturbing the others. 1 cm is
    a third of a block's thickness and the half-width of the start positions' jitter; a block left
    alone settles by under 1 mm, one knocked over moves by more than 5 cm. As the touch ends the
    episode, the last step's value is the episode's success. The reward does not use it.

    ## Starting state
    Arm in Franka's stowed "ready" pose ``(0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4)`` plus uniform
    noise of ``joint_noise`` rad per joint, at rest; fingers open; blocks upright at rest with
    uniform noise of ``block_noise`` m in x and y.

    ## Episode end
    - terminated when the hand or a finger touches the target block (Bullet's contact points,
      ``info["touched"]``), a success or not (below);
    - truncated at 3000 steps by the registered ``TimeLimit`` (``max_episode_steps``);
    - truncated, with ``info["failure"] = "block_off_table"`` and ``info["off_table"]`` naming the
      blocks, when a block falls below the table top. Truncated, not terminated: the reward is a
      per-step penalty, so a terminal state would let an agent escape it by knocking a block off;
    - truncated, with ``info["physics_error"]`` stating what blew up, when the state becomes
      non-finite or absurdly large (norm above 1e3); the last valid observation and reward are
      returned, and the next ``reset`` builds a new world.

    ## Arguments (the paper left these open; defaults and why)
    - ``target`` = ``"middle"``: the paper's; ``"left"``, ``"right"``, or ``"random"`` (drawn
      per episode, or chosen with ``reset(options={"target": ...})``), the authors' wished-for
      "dynamic input".
    - ``target_in_obs`` = ``None``: appends the one-hot target; ``None`` means "only if the target
      is random" (a fixed target needs no input).
    - ``mark_target`` = ``None``: colours the target block red in rendered images, so that pixel
      observations (``JengaTargetPixels-v0``) show which block to touch; ``None`` means "only if
      the target is random" (``Jenga-v0`` keeps the paper's look).
    - ``control_mode`` = ``"torque"``: the paper's action.
    - ``time_step`` = 1/240 s: PyBullet's default, which a custom env like the authors' uses
      unless it says otherwise; ``n_substeps`` = 4: 60 actions per second, a usual rate for
      torque-level control, so the 3000-step episode lasts 50 simulated seconds.
    - ``torque_scale`` = 1: action 1 is the URDF effort limit, so every joint can beat gravity
      (see :mod:`ddpg_envs.bullet.robot` for the "top joint" investigation).
    - ``gravity_compensation`` = ``False``: the paper's agent commanded raw torques.
    - ``joint_noise`` = 0.02 rad, ``block_noise`` = 0.01 m: small, so the scene stays the paper's
      while the start state is not a single point.
    - ``block_spacing`` = 0.1 m: leaves 5 cm between blocks, narrower than the open hand's width,
      so touching only the target needs care, as in the paper's figure 1.
    - ``cap_joint_velocity`` = ``True``: joint speeds capped at 2.61 rad/s, the URDF's largest
      velocity limit; uncapped, the wrist reaches 100 rad/s and passes its joint limits.
    - ``ee_step`` = 0.01 m (``ee_delta`` only): 0.6 m/s commanded at full action and 60 Hz
      (about 0.45 m/s achieved), half of panda-gym's 1.25 m/s, as the blocks stand 5 cm apart.
    - ``render_mode`` ``"rgb_array"`` with ``width`` = ``height`` = 64: CPU TinyRenderer, fixed
      camera, rendered at the requested size (not resized).
    - ``camera`` = ``None``: overrides of :data:`DEFAULT_CAMERA` (``target``, ``distance``,
      ``yaw``, ``pitch``, ``fov``), a fixed three-quarter view of the arm and the blocks.
    - ``render_meshes`` = ``"coarse"``: the Panda is drawn with its collision meshes (40 times
      fewer triangles than its visual meshes, about 10 times the frame rate; at 64x64 pixels the
      detail does not show); ``"full"`` draws the detailed meshes. Physics is the same either
      way, and an env without ``render_mode`` loads no visual meshes at all (4 times faster to
      make).

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), for ``Jenga-v0`` and ``JengaTarget-v0``; the pixel
      versions are described by :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["rgb_array"],
        "render_fps": round(1.0 / (TIME_STEP * N_SUBSTEPS)),
    }
    task: TouchTask

    def __init__(
        self,
        target: str = "middle",
        target_in_obs: bool | None = None,
        mark_target: bool | None = None,
        control_mode: str = "torque",
        time_step: float = TIME_STEP,
        n_substeps: int = N_SUBSTEPS,
        torque_scale: float = 1.0,
        gravity_compensation: bool = False,
        joint_noise: float = JOINT_NOISE,
        block_noise: float = BLOCK_NOISE,
        block_spacing: float = BLOCK_SPACING,
        ee_step: float = 0.01,
        cap_joint_velocity: bool = True,
        render_mode: str | None = None,
        width: int = DEFAULT_RENDER_SIZE,
        height: int = DEFAULT_RENDER_SIZE,
        render_meshes: str = "coarse",
        camera: Mapping[str, Any] | None = None,
    ) -> None:
        # Everything needed to rebuild this env in a copy or another process.
        self._init_kwargs = {k: v for k, v in locals().items() if k not in ("self", "__class__")}
        self.task = self._make_task(target, target_in_obs)
        if control_mode not in CONTROL_MODES:
            raise ValueError(
                f"{type(self).__name__}: control_mode must be one of {CONTROL_MODES}, "
                f"got {control_mode!r}"
            )
        if not time_step > 0:
            raise ValueError(f"{type(self).__name__}: time_step must be > 0, got {time_step!r}")
        if not (isinstance(n_substeps, int | np.integer) and n_substeps >= 1):
            raise ValueError(
                f"{type(self).__name__}: n_substeps must be an int >= 1, got {n_substeps!r}"
            )
        if joint_noise < 0:
            raise ValueError(f"{type(self).__name__}: joint_noise must be >= 0, got {joint_noise}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(
                f"{type(self).__name__}: render_mode must be None or one of "
                f"{self.metadata['render_modes']}, got {render_mode!r}"
            )
        if not (int(width) >= 1 and int(height) >= 1):
            raise ValueError(
                f"{type(self).__name__}: width and height must be >= 1, got {width}x{height}"
            )
        if render_meshes not in ("full", "coarse"):
            raise ValueError(
                f"{type(self).__name__}: render_meshes must be 'full' or 'coarse', "
                f"got {render_meshes!r}"
            )
        unknown = set(camera or {}) - set(DEFAULT_CAMERA)
        if unknown:
            raise ValueError(
                f"{type(self).__name__}: unknown camera keys {sorted(unknown)}; "
                f"known: {sorted(DEFAULT_CAMERA)}"
            )
        self.camera = {**DEFAULT_CAMERA, **(camera or {})}
        self.mark_target = (target == "random") if mark_target is None else bool(mark_target)
        self.n_substeps = int(n_substeps)
        self.joint_noise = float(joint_noise)
        self.render_mode = render_mode
        self.width, self.height = int(width), int(height)
        self.control_dt = float(time_step) * self.n_substeps
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.control_dt)}

        self._stow = np.array(STOW_POSE)
        self._build()

        # float32 as the MuJoCo tasks of this package (and SB3's policies); checked in float64.
        self.action_space = spaces.Box(-1.0, 1.0, (self.robot.action_dim,), np.float32)
        self._check_action = ActionChecker(self.action_space, type(self).__name__)
        self.observation_space = self.task.observation_space()
        self._last_obs: Any = None
        self._last_reward = 0.0
        cam = self.camera
        self._view = p.computeViewMatrixFromYawPitchRoll(
            cam["target"], cam["distance"], cam["yaw"], cam["pitch"], 0.0, 2
        )
        self._projection = p.computeProjectionMatrixFOV(
            cam["fov"], self.width / self.height, CAMERA_NEAR, CAMERA_FAR
        )

    def _make_task(self, target: str, target_in_obs: bool | None) -> TouchTask:
        """The task this env runs (the first argument check of the constructor)."""
        return TouchTask(target, target_in_obs, owner=type(self).__name__)

    def _build(self) -> None:
        """Builds the world: a new Bullet server with the scene, and its start snapshot."""
        kw = self._init_kwargs
        # Without a camera the visual meshes are dead weight: most of the build time.
        visuals = kw["render_meshes"] if kw["render_mode"] is not None else "none"
        self.sim = BulletSim(kw["time_step"], self.n_substeps)
        self.scene = JengaScene(
            self.sim, ROW_CENTER, kw["block_spacing"], kw["block_noise"], visuals=visuals
        )
        self.robot = Panda(
            self.sim,
            ROBOT_BASE,
            control_mode=kw["control_mode"],
            torque_scale=kw["torque_scale"],
            gravity_compensation=kw["gravity_compensation"],
            ee_step=kw["ee_step"],
            cap_joint_velocity=kw["cap_joint_velocity"],
            visuals=visuals,
        )
        self.robot.reset(self._stow)
        # The snapshot every reset starts from: it also clears Bullet's contact caches, which
        # would otherwise carry warm-start data from the previous episode into the next.
        self._initial_state = self.sim.save_state()
        self._broken = False

    # ------------------------------------------------------------------ properties
    @property
    def dt(self) -> float:
        """Simulated seconds per ``step()``: ``time_step * n_substeps`` (1/60 s by default), as
        gymnasium's ``MujocoEnv.dt``."""
        return self.control_dt

    target = _task_attribute("target", 'The ``target`` argument: a block\'s name, or ``"random"``.')
    target_in_obs = _task_attribute("target_in_obs")
    target_name = _task_attribute("target_name", "This episode's target block's name.")

    @property
    def target_block(self) -> int:
        """The Bullet body id of this episode's target block."""
        return self.scene.blocks[self.task.target_index]

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._ensure_open()
        self.task.select_target(self.np_random, options)
        if self._broken:
            # After a blow-up, restoring the snapshot is not enough (NaN lingers in Bullet's
            # broadphase and caches): start over in a new world.
            self.sim.close()
            self._build()
        self.sim.restore_state(self._initial_state)
        q0 = self._stow + self.np_random.uniform(-self.joint_noise, self.joint_noise, 7)
        self.robot.reset(np.clip(q0, self.robot.lower, self.robot.upper))
        self.scene.reset(self.np_random)
        if self.mark_target:
            self.scene.mark(self.task.target_index)
        self.task.reset_goal(self.scene, self.np_random)
        obs, reward, info = self.task.evaluate(self.robot, self.scene, *self.scene.read())
        self._last_obs, self._last_reward = obs, reward
        return copy.deepcopy(obs), info

    def step(self, action):
        if self.sim.client < 0:
            self._ensure_open()  # raises
        if self._last_obs is None:
            raise RuntimeError(f"{type(self).__name__}: call reset() before step()")
        a = self._check_action(action)
        self.robot.set_action(a)
        self.sim.step()  # all n_substeps physics steps in one call
        positions, block_flat = self.scene.read()
        obs, reward, info = self.task.evaluate(self.robot, self.scene, positions, block_flat)
        error = state_error(obs)
        if error is not None:
            # The new state is garbage: hand back the last valid one and end the episode.
            info = {"physics_error": error}
            self._broken = True
            return copy.deepcopy(self._last_obs), self._last_reward, False, True, info
        terminated, truncated = self.task.episode_end(positions, info)
        # Returned without a copy: `obs` is a new array every step, and the env only reads it.
        self._last_obs, self._last_reward = obs, reward
        return obs, reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        self._ensure_open()
        _, _, rgba, _, _ = p.getCameraImage(
            self.width,
            self.height,
            self._view,
            self._projection,
            shadow=0,
            flags=p.ER_NO_SEGMENTATION_MASK,
            renderer=p.ER_TINY_RENDERER,
            physicsClientId=self.sim.client,
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3].copy()

    def close(self) -> None:
        """Disconnects this env's own Bullet server; calling it again does nothing."""
        self.sim.close()

    def _ensure_open(self) -> None:
        if self.sim.closed:
            raise RuntimeError(f"{type(self).__name__}: the env is closed")

    # ------------------------------------------------------------------ copies and pickles
    def __getstate__(self) -> dict[str, Any]:
        # The dynamic state, enough to continue the episode in a rebuilt world; None when closed.
        snapshot = None
        if not self.sim.closed:
            snapshot = {
                "scene": self.scene.snapshot(),
                "joints": self.robot.snapshot(),
                "task": self.task.snapshot(),
                "rng": copy.deepcopy(self._np_random),
                "last_obs": copy.deepcopy(self._last_obs),
                "last_reward": self._last_reward,
            }
        return {"init_kwargs": self._init_kwargs, "snapshot": snapshot, "spec": self.spec}

    def __setstate__(self, state: dict[str, Any]) -> None:
        # A new world of its own (never the original's connection), then the same state.
        type(self).__init__(self, **state["init_kwargs"])
        self.spec = state["spec"]
        snap = state["snapshot"]
        if snap is None:
            self.close()
            return
        self.scene.restore(snap["scene"])
        self.robot.restore(snap["joints"])
        self.task.restore(snap["task"])
        self._np_random = snap["rng"]
        self._last_obs, self._last_reward = snap["last_obs"], snap["last_reward"]


class JengaPlaceEnv(JengaEnv):
    """Push or carry the target block to a goal place on the table (``JengaPlace-v0``).

    The task the paper's authors wanted and did not get to, in gymnasium-robotics' goal-conditioned
    form, so that Stable-Baselines3's ``HerReplayBuffer`` works on it.

    ## Observation space
    ``Dict(observation=Box(48 or 51), achieved_goal=Box(2), desired_goal=Box(2))``:
    ``observation`` is :class:`JengaEnv`'s flat layout; ``achieved_goal`` the target block's
    (x, y) on the table; ``desired_goal`` the goal's (x, y). The goal is a place, not a height: a
    block may arrive standing or lying.

    ## Rewards
    ``compute_reward(achieved_goal, desired_goal, info)``, vectorized over leading batch axes as in
    gymnasium-robotics: ``"sparse"`` (default, as Fetch): ``-(d > distance_threshold)``;
    ``"dense"``: ``-d``, with ``d`` the (x, y) distance. It depends on the goals only (HER
    relabels them), so disturbing the other blocks is not penalized here.

    ## Starting state
    As :class:`JengaEnv`; the goal is drawn uniformly in x in [-0.25, 0.05] m and y in
    [-0.25, 0.25] m, at least ``distance_threshold`` away from the target's start.

    ## Episode end
    Not terminated at success or contact (as gymnasium-robotics); ``info["is_success"]`` is 1.0
    within ``distance_threshold``; truncated by the time limit, a block off the table or a physics
    error, as :class:`JengaEnv`.

    ## Arguments
    :class:`JengaEnv`'s, plus ``reward_type`` (``"sparse"``) and ``distance_threshold``
    (0.05 m, Fetch's).

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), ``JengaPlace-v0``; the pixel versions are described by
      :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    task: PlaceTask

    def __init__(
        self,
        reward_type: str = "sparse",
        distance_threshold: float = DISTANCE_THRESHOLD,
        **kwargs: Any,
    ) -> None:
        # Read by _make_task, which the base constructor calls first.
        self._place_kwargs = {"reward_type": reward_type, "distance_threshold": distance_threshold}
        super().__init__(**kwargs)
        self._init_kwargs.update(self._place_kwargs)

    def _make_task(self, target: str, target_in_obs: bool | None) -> PlaceTask:
        return PlaceTask(target, target_in_obs, owner=type(self).__name__, **self._place_kwargs)

    reward_type = _task_attribute("reward_type")
    distance_threshold = _task_attribute("distance_threshold")
    goal = _task_attribute("goal", "This episode's goal place, (x, y) on the table in m.")

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray | float:
        return self.task.compute_reward(achieved_goal, desired_goal, info)
