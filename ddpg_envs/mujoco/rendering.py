"""Offscreen rendering of MuJoCo scenes: one GL context per renderer, freed on ``close()``.

Two qualities share one code path. ``fast=False`` (the default, for videos) keeps the model's
lights, shadows, reflections and multisampling. ``fast=True`` (for pixel observations) turns
those off: on a software rasterizer the 4096 shadow map alone costs about 50x (SPEC section 6).
Images are rendered directly at the requested size, never rendered large and resized.
"""

from __future__ import annotations

import os

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.gl_backend import render_error, require_rendering

_FAST_OFF_FLAGS = (
    mujoco.mjtRndFlag.mjRND_SHADOW,
    mujoco.mjtRndFlag.mjRND_REFLECTION,
    mujoco.mjtRndFlag.mjRND_SKYBOX,
)


def resolve_camera(model: mujoco.MjModel, camera: int | str | None) -> int:
    """The id of ``camera`` (a name or an id; ``None`` or -1 is MuJoCo's free camera)."""
    if camera is None:
        return -1
    if isinstance(camera, str):
        camera_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if camera_id < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise ValueError(f"unknown camera {camera!r}; this model has cameras {names}")
        return camera_id
    if not -1 <= int(camera) < model.ncam:
        raise ValueError(f"camera id {camera} out of range [-1, {model.ncam})")
    return int(camera)


class OffscreenRenderer:
    """Renders RGB images of one model at a fixed size and camera.

    The GL context is created on the first :meth:`render` call, so an env that never renders
    never touches OpenGL.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        width: int,
        height: int,
        camera: int | str | None,
        fast: bool = False,
    ) -> None:
        for name, value, limit in (
            ("width", width, model.vis.global_.offwidth),
            ("height", height, model.vis.global_.offheight),
        ):
            if not isinstance(value, (int, np.integer)) or not 1 <= value <= limit:
                raise ValueError(f"render {name} must be an integer in [1, {limit}], got {value!r}")
        require_rendering()
        self.model = model
        self.width = int(width)
        self.height = int(height)
        self.requested_camera = camera
        self.camera_id = resolve_camera(model, camera)
        self.fast = fast
        self._renderer: mujoco.Renderer | None = None

    def _make_renderer(self) -> mujoco.Renderer:
        vis = self.model.vis
        saved = (
            vis.quality.offsamples,
            vis.quality.shadowsize,
            vis.global_.offwidth,
            vis.global_.offheight,
        )
        if self.fast:
            # Read only while the GL context is made: no multisampling, no shadow map, and an
            # offscreen buffer of the target size instead of the model's (1280x1280 for the
            # cart-pole), which a software rasterizer would allocate and clear on every frame.
            # This makes context creation ~2x and 64x64 frames ~1.3x faster with llvmpipe.
            vis.quality.offsamples = 0
            vis.quality.shadowsize = 0
            vis.global_.offwidth, vis.global_.offheight = self.width, self.height
        try:
            renderer = mujoco.Renderer(self.model, height=self.height, width=self.width)
        except Exception as exc:  # the GL stack raises many types; all mean "cannot render"
            raise render_error(exc) from exc
        finally:
            # The model is shared with the env's other renderer (videos at full quality).
            (
                vis.quality.offsamples,
                vis.quality.shadowsize,
                vis.global_.offwidth,
                vis.global_.offheight,
            ) = saved
        if self.fast:
            for flag in _FAST_OFF_FLAGS:
                renderer.scene.flags[flag] = 0
        return renderer

    def render(self, data: mujoco.MjData, out: np.ndarray | None = None) -> np.ndarray:
        """An ``(height, width, 3)`` uint8 image of ``data``'s current state."""
        if self._renderer is None:
            self._renderer = self._make_renderer()
        self._renderer.update_scene(data, camera=self.camera_id)
        return self._renderer.render(out=out)

    def close(self) -> None:
        """Frees the GL context; safe to call more than once."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class HumanViewer:
    """MuJoCo's viewer window for ``render_mode="human"``, on a machine with a display."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise ValueError(
                'render_mode="human" needs a display (DISPLAY is not set); '
                'use render_mode="rgb_array" on a headless machine'
            )
        self.model, self.data = model, data
        self._viewer = None

    def render(self) -> None:
        if self._viewer is None:
            import mujoco.viewer  # imports GLFW: only when a window is wanted

            self._viewer = mujoco.viewer.launch_passive(self.model, self.data)
        self._viewer.sync()

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
