"""Choosing MuJoCo's OpenGL backend, once, before ``mujoco`` is imported.

MuJoCo reads ``MUJOCO_GL`` when it is first imported and cannot switch afterwards; a backend
whose libraries are missing makes ``import mujoco`` itself fail deep inside PyOpenGL. So the
choice is made here, and every module of this package imports mujoco through
:mod:`ddpg_envs.mujoco`, which calls :func:`select_backend` first:

1. a ``MUJOCO_GL`` the user set is respected as it is;
2. otherwise ``egl`` (Mesa's EGL works headless, with a GPU or with the llvmpipe rasterizer);
3. otherwise ``osmesa``;
4. otherwise rendering is disabled, so that physics still works, and rendering raises
   :class:`RenderBackendError`, naming the Debian packages to install.

The probes call the libraries through :mod:`ctypes` (a few milliseconds, no PyOpenGL import, no
subprocess). The choice is written to ``os.environ`` so that worker processes inherit it.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys

DEBIAN_PACKAGES = {
    "egl": "libegl1 libegl-mesa0 libgl1-mesa-dri",
    "osmesa": "libosmesa6",
}
_DISABLED = "disable"
_INSTALL_HINT = (
    "Install headless OpenGL with `sudo apt-get install "
    f"{DEBIAN_PACKAGES['egl']}` (EGL, preferred) or `sudo apt-get install "
    f"{DEBIAN_PACKAGES['osmesa']}` (OSMesa), or set MUJOCO_GL to a backend that works here."
)


class RenderBackendError(RuntimeError):
    """No OpenGL backend is available for MuJoCo's offscreen rendering."""


def _load(names: tuple[str, ...]) -> ctypes.CDLL | None:
    # Plain sonames first: ctypes.util.find_library runs `ldconfig -p`, which costs ~0.4 s.
    for name in names:
        try:
            return ctypes.CDLL(name)
        except OSError:
            continue
    found = ctypes.util.find_library(names[0].removeprefix("lib").split(".so")[0])
    try:
        return ctypes.CDLL(found) if found else None
    except OSError:
        return None


def egl_works() -> bool:
    """True when EGL can initialize a display on a device, as MuJoCo's EGL context does."""
    egl = _load(("libEGL.so.1", "libEGL.so"))
    if egl is None:
        return False
    get_proc = egl.eglGetProcAddress
    get_proc.restype = ctypes.c_void_p
    get_proc.argtypes = [ctypes.c_char_p]
    query_ptr = get_proc(b"eglQueryDevicesEXT")
    platform_ptr = get_proc(b"eglGetPlatformDisplayEXT")
    if not query_ptr or not platform_ptr:
        return False
    query_devices = ctypes.CFUNCTYPE(
        ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_int)
    )(query_ptr)
    get_platform_display = ctypes.CFUNCTYPE(
        ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p
    )(platform_ptr)
    devices = (ctypes.c_void_p * 8)()
    count = ctypes.c_int(0)
    if not query_devices(8, devices, ctypes.byref(count)) or count.value < 1:
        return False
    egl_platform_device_ext = 0x313F
    egl.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    egl.eglTerminate.argtypes = [ctypes.c_void_p]
    for i in range(count.value):
        display = get_platform_display(egl_platform_device_ext, devices[i], None)
        if display and egl.eglInitialize(display, None, None):
            egl.eglTerminate(display)
            return True
    return False


def osmesa_works() -> bool:
    """True when the OSMesa library loads and exports the context constructor MuJoCo uses."""
    osmesa = _load(("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"))
    return osmesa is not None and hasattr(osmesa, "OSMesaCreateContextExt")


_PROBES = {"egl": egl_works, "osmesa": osmesa_works}


def select_backend(environ: dict[str, str] | os._Environ = os.environ) -> str:
    """Decides ``MUJOCO_GL`` (see the module docstring) and returns it."""
    chosen = environ.get("MUJOCO_GL", "").strip().lower()
    if chosen:
        return chosen
    if "mujoco" in sys.modules:
        # Too late to choose: mujoco already decided on its own. Report what it has.
        return "unknown"
    for name, works in _PROBES.items():
        if works():
            # PyOpenGL must load the same platform as MuJoCo's context, or it fails.
            environ.setdefault("PYOPENGL_PLATFORM", name)
            environ["MUJOCO_GL"] = name
            return name
    environ["MUJOCO_GL"] = _DISABLED
    return _DISABLED


def require_rendering() -> None:
    """Raises :class:`RenderBackendError` when the chosen backend cannot render offscreen."""
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if chosen in (_DISABLED, "disabled", "off", "false", "0"):
        raise RenderBackendError(
            "MuJoCo rendering is unavailable: neither EGL nor OSMesa could be initialized "
            f"(MUJOCO_GL={chosen!r}). {_INSTALL_HINT}"
        )


def render_error(cause: BaseException) -> RenderBackendError:
    """Wraps a failure to create a GL context in an error that says how to fix it."""
    chosen = os.environ.get("MUJOCO_GL")
    if chosen is None:
        # select_backend found mujoco already imported, so mujoco chose on its own (GLFW,
        # which needs a display).
        return RenderBackendError(
            f"MuJoCo could not create an OpenGL context: {cause}. mujoco was imported before "
            "ddpg_envs could choose a headless backend: set MUJOCO_GL=egl (or osmesa) in the "
            "environment, or import ddpg_envs.mujoco before mujoco."
        )
    return RenderBackendError(
        f"MuJoCo could not create an OpenGL context with MUJOCO_GL={chosen!r}: {cause}. "
        f"{_INSTALL_HINT}"
    )
