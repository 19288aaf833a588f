"""The Gymnasium env that composes a :class:`Physics` and a :class:`Task`.

Shared behaviour of every MuJoCo task of this package:

* actions are checked by :class:`~ddpg_envs.core.ActionChecker` (wrong shape, NaN or inf raise
  ``ValueError``; values outside [-1, 1] are clipped) and held for ``control_timestep``;
* the time limit comes from the registry (``max_episode_steps``), so episodes end in
  truncation unless the task itself terminates;
* a task with a success condition (:meth:`Task.success`) reports it in every step's
  ``info["is_success"]`` (1.0 or 0.0, as gymnasium-robotics), which SB3's ``EvalCallback`` and
  the benchmark harness's success rate read; tasks without one have no such key;
* a simulation that blows up ends the episode (``truncated=True``, reward 0, the last valid
  observation) with ``info["physics_error"]`` describing what happened; stepping again
  before ``reset()`` raises ``RuntimeError``.
"""

from __future__ import annotations

import os
from typing import Any, ClassVar, TypedDict

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ddpg_envs.core import ActionChecker
from ddpg_envs.core.spaces import observation_box as spaces_box
from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.rendering import HumanViewer, OffscreenRenderer
from ddpg_envs.mujoco.task import Task

DEFAULT_RENDER_SIZE = 480
# "human" opens a window, so it is offered only where there is a display to open it on.
RENDER_MODES = (
    ["human", "rgb_array"]
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    else ["rgb_array"]
)


def observation_box(size: int) -> spaces.Box:
    """The observation box of ``size`` entries of every MuJoCo env: within ``mjMAXVAL``, past
    which MuJoCo flags a divergence and the episode ends
    (:func:`ddpg_envs.core.spaces.observation_box`)."""
    return spaces_box(size, mujoco.mjMAXVAL)


class RenderOptions(TypedDict, total=False):
    """The rendering arguments that every MuJoCo env passes on to :class:`MujocoTaskEnv` as they
    are (``camera`` too, with each env's own default)."""

    render_mode: str | None
    width: int
    height: int


class MujocoTaskEnv(gym.Env[np.ndarray, np.ndarray]):
    """Runs ``task`` on ``physics``; subclasses only build the two and document the task.

    Args:
        physics: the simulator wrapper (one per env).
        task: start state, observation, reward and termination.
        render_mode: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
        width, height: size of ``rgb_array`` images in pixels.
        camera: camera name or id for ``rgb_array`` images (-1 is MuJoCo's free camera); also
            the default camera of :meth:`render_pixels`.

    Pixel observations (:mod:`ddpg_envs.wrappers`) come from :meth:`render_pixels`, which draws
    with a second, fast renderer (no shadows, reflections, skybox or multisampling) whatever the
    ``render_mode``, so that ``render()`` keeps full quality for videos.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": RENDER_MODES, "render_fps": 0}

    def __init__(
        self,
        physics: Physics,
        task: Task,
        render_mode: str | None = None,
        width: int = DEFAULT_RENDER_SIZE,
        height: int = DEFAULT_RENDER_SIZE,
        camera: int | str | None = None,
    ) -> None:
        if render_mode not in (None, "human", "rgb_array"):
            raise ValueError(
                f"{type(self).__name__}: render_mode must be None, 'rgb_array' or 'human', "
                f"got {render_mode!r}"
            )
        self.physics = physics
        self.task = task
        task.bind(physics)
        substeps = task.control_timestep / physics.timestep
        self.n_substeps = round(substeps)
        if self.n_substeps < 1 or abs(substeps - self.n_substeps) > 1e-6:
            raise ValueError(
                f"control_timestep {task.control_timestep} is not a multiple of the model's "
                f"timestep {physics.timestep}"
            )
        self.metadata = {**self.metadata, "render_fps": round(1.0 / task.control_timestep)}

        self.action_space = spaces.Box(-1.0, 1.0, shape=(physics.model.nu,), dtype=np.float32)
        self.observation_space = observation_box(task.observation(physics).shape[0])
        self._check_action = ActionChecker(self.action_space, type(self).__name__)

        self.render_mode = render_mode
        self._renderer = (
            OffscreenRenderer(physics.model, width, height, camera)
            if render_mode == "rgb_array"
            else None
        )
        self._viewer = HumanViewer(physics.model, physics.data) if render_mode == "human" else None
        self._camera = camera
        self._pixel_renderer: OffscreenRenderer | None = None
        self._last_observation: np.ndarray | None = None
        self._needs_reset = True

    def __setstate__(self, state: dict[str, Any]) -> None:
        # A deep copy's task holds copies of the original's views into MjData, not views of
        # the copy's own physics: bind it again.
        self.__dict__.update(state)
        self.task.bind(self.physics)

    @property
    def dt(self) -> float:
        """Simulated seconds per ``step()``: the model's timestep times the physics steps per
        action (the task's ``control_timestep``), as gymnasium's ``MujocoEnv.dt``."""
        return self.physics.timestep * self.n_substeps

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self.physics.reset()
        self.task.initialize_episode(self.physics, self.np_random)
        self.physics.forward()
        self._needs_reset = False
        self._last_observation = self.task.observation(self.physics)
        if self.render_mode == "human":
            self.render()
        return self._last_observation, {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._needs_reset:
            raise RuntimeError(
                f"{type(self).__name__}: call reset() before step() (the episode has ended "
                "or was never started)"
            )
        action = self._check_action(action)
        physics = self.physics
        physics.data.ctrl[:] = action
        physics.step(self.n_substeps)

        error = physics.divergence()
        if error is not None:
            self._needs_reset = True
            observation = self._last_observation.copy()  # never hand out the same array twice
            return observation, 0.0, False, True, {"physics_error": error}

        self.task.after_step(physics)
        observation = self.task.observation(physics)
        reward, info = self.task.reward(physics, action)
        success = self.task.success(physics)
        if success is not None:
            info["is_success"] = float(success)
        terminated = self.task.terminated(physics)
        self._needs_reset = terminated
        self._last_observation = observation
        if self.render_mode == "human":
            self.render()
        return observation, reward, terminated, False, info

    def render(self) -> np.ndarray | None:
        if self._renderer is not None:
            return self._renderer.render(self.physics.data)
        if self._viewer is not None:
            self._viewer.render()
            return None
        gym.logger.warn(
            f"{type(self).__name__}.render() called without a render_mode; pass "
            'render_mode="rgb_array" to gym.make(...)'
        )
        return None

    def render_pixels(
        self,
        width: int,
        height: int,
        camera: int | str | None = None,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """A ``(height, width, 3)`` uint8 image of the current state, for pixel observations.

        Drawn at exactly ``width`` x ``height`` with the fast renderer (shadows, reflections,
        skybox and multisampling off: on a CPU rasterizer the shadow map alone costs ~50x).
        The env owns one such renderer and its GL context, made on the first call, remade only
        when the size or camera changes, and freed by :meth:`close`. Works in any
        ``render_mode``, including ``None``.

        Args:
            width, height: image size in pixels.
            camera: camera name or id; ``None`` uses the env's ``camera`` argument.
            out: an optional C-contiguous ``(height, width, 3)`` uint8 array to draw into.
        """
        wanted = (width, height, self._camera if camera is None else camera)
        renderer = self._pixel_renderer
        if renderer is None or renderer.requested != wanted:
            if renderer is not None:
                renderer.close()
                self._pixel_renderer = None
            renderer = OffscreenRenderer(self.physics.model, *wanted, fast=True)
            self._pixel_renderer = renderer
        return renderer.render(self.physics.data, out=out)

    def close(self) -> None:
        for closable in (self._renderer, self._viewer, self._pixel_renderer):
            if closable is not None:
                closable.close()
