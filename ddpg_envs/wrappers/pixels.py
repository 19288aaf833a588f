"""The paper's pixel observation: every action-repeat sub-step rendered, frames stacked.

Lillicrap et al. (2016), section 7, the pixel input: each action is repeated for
``PAPER_REPEAT`` = 3 simulator steps, the scene is rendered after *each* of them, and the three
RGB frames, ``PAPER_SIZE`` = 64 pixels square, are stacked into 9 channels. Existing wrappers
keep only the last frame of a repeat (gymnasium's ``RepeatAction``, dmc2gym) or stack frames on
a new axis (``FrameStackObservation``), which is a different observation.

Here the observation is a channel-first ``(3 * repeat, size, size)`` uint8 array (channels
``3k, 3k+1, 3k+2`` are the RGB of sub-step ``k``), the layout SB3's ``CnnPolicy`` takes without
a transpose, scaling it to [0, 1] itself. Frames are drawn at the target size, never drawn large
and resized (on a software rasterizer the large render is what costs).

Where the frames come from (the *pixel source* protocol): when the unwrapped env has a method
``render_pixels(width, height, camera=None, out=None)`` (every
:class:`~ddpg_envs.mujoco.env.MujocoTaskEnv`), the wrapper calls it; MuJoCo envs answer with
their fast renderer (no shadows, reflections or multisampling; one GL context per env, freed by
``close()``), whatever their ``render_mode``, so ``render()`` keeps full quality for videos.
Any other env (the PyBullet Jenga tasks, gymnasium's own envs) must be made with
``render_mode="rgb_array"`` at the target size, and its ``render()`` is used;
:func:`make_pixel_env` does that.

Time limit: the registered pixel ids (``ddpg_envs/<Task>Pixels-v0``, see
:func:`ddpg_envs.registry.pixel_entry`) wrap the task *with* its own ``TimeLimit`` in simulator
steps (1000 for the MuJoCo tasks), and the repeat stops early when a sub-step truncates, so an
episode is exactly 1000 simulator steps; the pixel id's own limit is ``ceil(1000 / 3)`` = 334
agent steps (the 334th step takes one sub-step), the limit an agent sees in ``spec``.
"""

from __future__ import annotations

from typing import Any, Protocol, SupportsFloat, runtime_checkable

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import load_env_creator

from ddpg_envs.wrappers.action_repeat import GOAL_KEYS, ActionRepeat, check_repeat

PAPER_REPEAT = 3  # simulator steps per action, each one rendered (the paper's pixel protocol)
PAPER_SIZE = 64  # frame height and width in pixels
RGB_CHANNELS = 3
GRAY_CHANNELS = 1
PIXELS_KEY = "pixels"  # the keys of the observation dict when the state is kept too
STATE_KEY = "state"
GOAL_OBSERVATION_KEY, ACHIEVED_GOAL_KEY, DESIRED_GOAL_KEY = GOAL_KEYS


@runtime_checkable
class PixelSource(Protocol):
    """An env that draws its current state at a requested size (fast, for observations)."""

    def render_pixels(
        self,
        width: int,
        height: int,
        camera: int | str | None = None,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """A ``(height, width, 3)`` uint8 RGB image; drawn into ``out`` when it is given."""
        ...


def check_size(size: Any, owner: str) -> tuple[int, int]:
    """``size`` (an int, or a ``(height, width)`` pair) as ``(height, width)``."""
    pair = (size, size) if isinstance(size, (int, np.integer)) else size
    try:
        height, width = pair
    except (TypeError, ValueError):
        raise ValueError(
            f"{owner}: size must be an int or a (height, width) pair, got {size!r}"
        ) from None
    for value in (height, width):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise ValueError(f"{owner}: size must hold ints >= 1, got {size!r}")
    return int(height), int(width)


def unstack_frames(pixels: np.ndarray, grayscale: bool = False) -> np.ndarray:
    """The ``(repeat, height, width, channels)`` images of a stacked pixel observation.

    The inverse of the wrapper's stacking, for looking at observations and for tests.
    """
    channels = GRAY_CHANNELS if grayscale else RGB_CHANNELS
    stacked, height, width = pixels.shape
    if stacked % channels:
        raise ValueError(f"{stacked} channels are not a whole number of {channels}-channel frames")
    return pixels.reshape(stacked // channels, channels, height, width).transpose(0, 2, 3, 1)


class PixelObservation(ActionRepeat):
    """The paper's pixel observation: ``repeat`` sub-steps, each rendered, frames stacked.

    One agent step applies the action ``repeat`` times (rewards summed, early stop at the end
    of the episode, see :class:`ActionRepeat`) and renders the scene after every sub-step, at
    ``size``, into one channel-first uint8 observation:

    * RGB (default): ``(3 * repeat, height, width)``; 9x64x64 with the paper's numbers.
    * ``grayscale=True``: ``(repeat, height, width)``, ITU-R BT.601 luma
      (0.299 R + 0.587 G + 0.114 B, OpenCV's ``COLOR_RGB2GRAY``).
    * ``keep_state=True``: a ``Dict`` with ``"pixels"`` (the above) and ``"state"`` (the
      wrapped env's observation after the last sub-step), for SB3's ``MultiInputPolicy``.
    * A goal-conditioned env (``Dict`` observation with ``observation``, ``achieved_goal`` and
      ``desired_goal``, and ``compute_reward``; see
      :func:`~ddpg_envs.wrappers.action_repeat.is_goal_env`): the same ``Dict`` with the image
      in place of ``observation`` and the two goal vectors after the last sub-step, so that
      SB3's ``HerReplayBuffer`` with ``MultiInputPolicy`` trains on it; ``keep_state=True``
      adds the low-dimensional ``observation`` under ``"state"``. The agent step's reward is
      the last sub-step's and ``compute_reward`` is the env's own (see :class:`ActionRepeat`).

    On ``reset`` there is only one state to show, so its frame fills every slot. When the
    episode ends after ``j < repeat`` sub-steps, the last frame fills the remaining slots
    (``info["repeat_steps"]`` is ``j``), so the final observation still shows the final state.

    Args:
        env: the env to wrap (see the module docstring for where frames come from).
        repeat: sub-steps per agent step, each rendered (an int >= 1; paper: 3).
        size: frame size, an int (square) or ``(height, width)`` (paper: 64).
        camera: camera name or id for envs with ``render_pixels``; ``None`` is the env's own.
        grayscale: one luma channel per frame instead of three RGB channels.
        keep_state: a dict observation that also holds the low-dimensional state.

    ## Version History
    A pixel id ``<Task>Pixels-vN`` has its task's version ``N``: a change to the task, or to
    what its frames show (camera, colours, the fast renderer's settings), gives both ids a new
    version (see :mod:`ddpg_envs.registry`).

    - v0: initial version (ddpg-suite 0.1.0), every ``<Task>Pixels-v0`` id: 3 sub-steps per
      action, each rendered at 64x64 RGB after the sub-step, stacked into 9x64x64 uint8 (the
      goal-conditioned ids keep their goal vectors beside the image).
    """

    def __init__(
        self,
        env: gym.Env,
        repeat: int = PAPER_REPEAT,
        size: int | tuple[int, int] = PAPER_SIZE,
        camera: int | str | None = None,
        grayscale: bool = False,
        keep_state: bool = False,
    ) -> None:
        owner = type(self).__name__
        repeat = check_repeat(repeat, owner)
        height, width = check_size(size, owner)
        # Every argument, so that gym.make(env.spec) rebuilds the same wrapper. The first call
        # of RecordConstructorArgs.__init__ wins, so this one precedes ActionRepeat's.
        gym.utils.RecordConstructorArgs.__init__(
            self,
            repeat=repeat,
            size=size,
            camera=camera,
            grayscale=grayscale,
            keep_state=keep_state,
        )
        super().__init__(env, repeat)
        self.height, self.width = height, width
        self.camera = camera
        self.grayscale = bool(grayscale)
        self.keep_state = bool(keep_state)
        self.channels = GRAY_CHANNELS if self.grayscale else RGB_CHANNELS

        base = env.unwrapped
        if isinstance(base, PixelSource):
            self._source: PixelSource | None = base
        else:
            if camera is not None:
                raise ValueError(
                    f"{owner}: camera={camera!r} needs an env with render_pixels(); "
                    f"{type(base).__name__} renders with render(), so choose its camera "
                    "when making it"
                )
            if env.render_mode != "rgb_array":
                raise ValueError(
                    f"{owner}: {type(base).__name__} has no render_pixels(), so it must be made "
                    f'with render_mode="rgb_array" (and width={width}, height={height}); '
                    f"got render_mode={env.render_mode!r}"
                )
            self._source = None
        if self.grayscale:
            import cv2  # only grayscale needs it; `import ddpg_envs` stays light

            self._cv2 = cv2

        pixel_space = spaces.Box(0, 255, (repeat * self.channels, height, width), dtype=np.uint8)
        self.pixel_space = pixel_space
        space = self._compose(pixel_space, env.observation_space)
        self.observation_space = spaces.Dict(space) if isinstance(space, dict) else space
        self._scratch = np.empty((height, width, RGB_CHANNELS), dtype=np.uint8)
        self._pixels: np.ndarray | None = None
        self._filled = 0

    # ------------------------------------------------------------------ gymnasium API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        self._start_stack()
        self._after_substep(0, obs)
        return self._agent_observation(obs), info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        self._start_stack()
        return super().step(action)

    # ------------------------------------------------------------------ frames
    def _start_stack(self) -> None:
        # A new array every agent step: callers may keep observations (replay buffers do).
        self._pixels = np.empty(self.pixel_space.shape, dtype=np.uint8)
        self._filled = 0

    def _frame(self) -> np.ndarray:
        """The current state drawn as a ``(height, width, 3)`` uint8 image."""
        if self._source is not None:
            return self._source.render_pixels(self.width, self.height, self.camera, self._scratch)
        frame = self.env.render()
        expected = (self.height, self.width, RGB_CHANNELS)
        if not isinstance(frame, np.ndarray) or frame.shape != expected:
            got = frame.shape if isinstance(frame, np.ndarray) else type(frame).__name__
            raise ValueError(
                f"{type(self).__name__}: render() of {type(self.env.unwrapped).__name__} gave "
                f"{got}, expected an RGB image of shape {expected}: make the env with "
                f"width={self.width}, height={self.height}"
            )
        return frame

    def _after_substep(self, index: int, obs: Any) -> None:
        frame = self._frame()
        pixels = self._pixels
        c = self.channels
        if self.grayscale:
            pixels[index] = self._cv2.cvtColor(frame, self._cv2.COLOR_RGB2GRAY)
        else:
            pixels[c * index : c * (index + 1)] = frame.transpose(2, 0, 1)
        self._filled = index + 1

    def _agent_observation(self, obs: Any) -> Any:
        pixels, c, filled = self._pixels, self.channels, self._filled
        if filled < self.repeat:  # reset, or an episode that ended mid-repeat
            last = pixels[c * (filled - 1) : c * filled]
            pixels[c * filled :] = np.tile(last, (self.repeat - filled, 1, 1))
        self._pixels = None
        return self._compose(pixels, obs)

    def _compose(self, pixels: Any, state: Any) -> Any:
        """The agent's observation from the stacked frames and the wrapped env's observation;
        given their spaces instead, the parts of the wrapper's space."""
        if self.goal_conditioned:
            goal_obs = {
                GOAL_OBSERVATION_KEY: pixels,
                ACHIEVED_GOAL_KEY: state[ACHIEVED_GOAL_KEY],
                DESIRED_GOAL_KEY: state[DESIRED_GOAL_KEY],
            }
            if self.keep_state:
                goal_obs[STATE_KEY] = state[GOAL_OBSERVATION_KEY]
            return goal_obs
        if self.keep_state:
            return {PIXELS_KEY: pixels, STATE_KEY: state}
        return pixels


def make_pixel_env(
    env_id: str,
    repeat: int = PAPER_REPEAT,
    size: int | tuple[int, int] = PAPER_SIZE,
    camera: int | str | None = None,
    grayscale: bool = False,
    keep_state: bool = False,
    render_mode: str | None = None,
    **env_kwargs: Any,
) -> PixelObservation:
    """The pixel version of a registered id; the entry point of every ``...Pixels-v0`` id.

    The task is made with ``gym.make(env_id)``, so it keeps its registered ``TimeLimit`` in
    simulator steps (see the module docstring). Envs with ``render_pixels`` get ``render_mode``
    as given (e.g. ``"rgb_array"`` for full-quality videos next to the fast observations);
    others are made with ``render_mode="rgb_array"`` at the frame size, since their
    ``render()`` draws the observations.

    Args:
        env_id: the registered task, e.g. ``"ddpg_envs/CartpoleSwingup-v0"``.
        repeat, size, camera, grayscale, keep_state: see :class:`PixelObservation`. With a
            ``repeat`` other than 3, also pass ``max_episode_steps=ceil(limit / repeat)`` to
            ``gym.make`` (the registered agent-step limit assumes 3).
        render_mode: the task's ``render_mode`` (for ``render()``).
        **env_kwargs: passed on to the task.
    """
    spec = gym.spec(env_id)
    creator = (
        load_env_creator(spec.entry_point)
        if isinstance(spec.entry_point, str)
        else spec.entry_point
    )
    height, width = check_size(size, "make_pixel_env")
    if hasattr(creator, "render_pixels"):
        env_kwargs["render_mode"] = render_mode
    else:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(
                f"make_pixel_env: {env_id} draws pixel observations with render(), so its "
                f'render_mode must be "rgb_array" (or None), got {render_mode!r}'
            )
        env_kwargs.update(render_mode="rgb_array", width=width, height=height)
    # The outer gym.make checks the pixel env; checking the task again here would only repeat.
    env = gym.make(env_id, disable_env_checker=True, **env_kwargs)
    try:
        return PixelObservation(env, repeat, size, camera, grayscale, keep_state)
    except Exception:
        env.close()
        raise
