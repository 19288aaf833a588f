"""Offscreen rendering of MuJoCo scenes: one GL context per renderer, freed on ``close()``.

Two qualities share one code path. ``fast=False`` (the default, for videos) keeps the model's
lights, shadows, reflections and multisampling. ``fast=True`` (for pixel observations) turns
those off: on a software rasterizer the 4096 shadow map alone costs about 50x (about 20 instead
of over 1000 frames/s at 64x64).
Fast contexts also get an offscreen buffer of the image size, coarse floor grids and a
coarse tessellation of round shapes (:func:`_fast_context_settings`). Images are rendered
directly at the requested size, never rendered large and resized.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.gl_backend import render_error, require_rendering

_FAST_OFF_FLAGS = (
    mujoco.mjtRndFlag.mjRND_SHADOW,
    mujoco.mjtRndFlag.mjRND_REFLECTION,
    mujoco.mjtRndFlag.mjRND_SKYBOX,
)


# A plane is drawn as a grid of quads, built into the GL context, with the model's spacing
# (geom size[2]): 0.1 m on a 200 m floor is 200x100 quads, each lit per vertex, a large share
# of a 64x64 frame on llvmpipe. Fast contexts build at most this many cells along a plane's
# longer side: 1.4-2x more frames/s on the cart-pole, cheetah and walker (CPU time, llvmpipe).
# The texture mapping is unchanged (it is affine); only the fall-off of spot lights across the
# floor gets coarser (mean pixel change 1-2.5 of 255).
FAST_PLANE_CELLS = 10
# Spheres, capsules and cylinders are built into the context with the model's tessellation
# (MuJoCo's defaults: numslices 28, numstacks 16, numquads 4 per box face side), hundreds
# of vertices per capsule, each lit per vertex: far more than a body a few pixels wide
# needs. Fast contexts use at most these: 2-4x more frames/s on the reacher, walker and
# cheetah (CPU time, llvmpipe, 64x64) for a mean pixel change of 0.1-0.2 of 255.
FAST_SLICES = 12
FAST_STACKS = 6
FAST_QUADS = 1

# The ``model.vis`` settings (group, name) that _fast_context_settings changes and puts back.
_CONTEXT_SETTINGS = (
    ("quality", "offsamples"),
    ("quality", "shadowsize"),
    ("quality", "numslices"),
    ("quality", "numstacks"),
    ("quality", "numquads"),
    ("global_", "offwidth"),
    ("global_", "offheight"),
)


@contextlib.contextmanager
def _fast_context_settings(model: mujoco.MjModel, width: int, height: int) -> Iterator[None]:
    """Swaps the model settings read only when a GL context is made for the fast ones.

    No multisampling and no shadow map; an offscreen buffer of the target size instead of the
    model's (e.g. 1280x1280), which a software rasterizer would allocate and clear every frame;
    coarse plane grids (:data:`FAST_PLANE_CELLS`) and tessellation (:data:`FAST_SLICES`,
    :data:`FAST_STACKS`, :data:`FAST_QUADS`). The model is put back on leaving the block: it is
    shared with physics and the env's full-quality video renderer.
    """
    vis = model.vis
    saved = [getattr(getattr(vis, group), name) for group, name in _CONTEXT_SETTINGS]
    planes = np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
    plane_spacing = model.geom_size[planes, 2].copy()
    vis.quality.offsamples = 0
    vis.quality.shadowsize = 0
    vis.quality.numslices = min(vis.quality.numslices, FAST_SLICES)
    vis.quality.numstacks = min(vis.quality.numstacks, FAST_STACKS)
    vis.quality.numquads = min(vis.quality.numquads, FAST_QUADS)
    vis.global_.offwidth, vis.global_.offheight = width, height
    longer_side = 2.0 * model.geom_size[planes, :2].max(axis=1)  # 0 for an infinite plane: kept
    model.geom_size[planes, 2] = np.maximum(plane_spacing, longer_side / FAST_PLANE_CELLS)
    try:
        yield
    finally:
        for (group, name), value in zip(_CONTEXT_SETTINGS, saved, strict=True):
            setattr(getattr(vis, group), name, value)
        model.geom_size[planes, 2] = plane_spacing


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


def refresh_poses(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Brings body, geom, camera and light poses up to date with ``qpos``.

    ``mj_step`` leaves them at the start of its last substep, so without this every image would
    show the state one physics step old (a whole agent step on single-substep tasks). Only
    position-derived quantities are written, all of which the next ``mj_step`` recomputes, so
    rendering never changes a trajectory.
    """
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)  # subtree centres, for cameras that track a body
    mujoco.mj_camlight(model, data)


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
        self.requested = (self.width, self.height, camera)  # camera as given, for reuse checks
        self.camera_id = resolve_camera(model, camera)
        self.fast = fast
        self._renderer: mujoco.Renderer | None = None

    def _make_renderer(self) -> mujoco.Renderer:
        fast_settings = (
            _fast_context_settings(self.model, self.width, self.height)
            if self.fast
            else contextlib.nullcontext()
        )
        with fast_settings:
            try:
                renderer = mujoco.Renderer(self.model, height=self.height, width=self.width)
            except Exception as exc:  # the GL stack raises many types; all mean "cannot render"
                raise render_error(exc) from exc
        if self.fast:
            for flag in _FAST_OFF_FLAGS:
                renderer.scene.flags[flag] = 0
        return renderer

    def render(self, data: mujoco.MjData, out: np.ndarray | None = None) -> np.ndarray:
        """An ``(height, width, 3)`` uint8 image of ``data``'s current state."""
        if self._renderer is None:
            self._renderer = self._make_renderer()
        refresh_poses(self.model, data)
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
        refresh_poses(self.model, self.data)
        self._viewer.sync()

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
