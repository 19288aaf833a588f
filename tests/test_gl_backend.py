"""The headless rendering backend is chosen before mujoco loads, and fails with a clear message."""

import os
import subprocess
import sys

import pytest

from ddpg_envs.mujoco import gl_backend


def fresh_python(code: str, **env_overrides: str | None) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    env.update({k: v for k, v in env_overrides.items() if v is not None})
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    return out.stdout.strip()


def test_user_choice_is_respected():
    environ = {"MUJOCO_GL": "osmesa"}
    assert gl_backend.select_backend(environ) == "osmesa"
    assert environ == {"MUJOCO_GL": "osmesa"}


def test_egl_is_tried_before_osmesa(monkeypatch):
    calls = []
    monkeypatch.setattr(
        gl_backend,
        "_PROBES",
        {"egl": lambda: calls.append("egl") or True, "osmesa": lambda: calls.append("osmesa")},
    )
    monkeypatch.delitem(sys.modules, "mujoco")  # pretend mujoco is not imported yet
    environ: dict[str, str] = {}
    assert gl_backend.select_backend(environ) == "egl"
    assert calls == ["egl"]
    assert environ == {"MUJOCO_GL": "egl", "PYOPENGL_PLATFORM": "egl"}


def test_falls_back_to_osmesa_then_disables_rendering(monkeypatch):
    monkeypatch.delitem(sys.modules, "mujoco")
    monkeypatch.setattr(gl_backend, "_PROBES", {"egl": lambda: False, "osmesa": lambda: True})
    assert gl_backend.select_backend({}) == "osmesa"
    monkeypatch.setattr(gl_backend, "_PROBES", {"egl": lambda: False, "osmesa": lambda: False})
    environ: dict[str, str] = {}
    assert gl_backend.select_backend(environ) == "disable"
    assert environ["MUJOCO_GL"] == "disable"


def test_no_backend_gives_an_error_naming_the_debian_packages(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "disable")
    with pytest.raises(gl_backend.RenderBackendError) as raised:
        gl_backend.require_rendering()
    for package in ("libegl1", "libosmesa6"):
        assert package in str(raised.value)


def test_rendering_env_without_backend_fails_at_construction():
    # In a fresh process with rendering disabled, physics works and rgb_array raises clearly.
    code = (
        "import gymnasium as gym, ddpg_envs\n"
        "env = gym.make('ddpg_envs/CartpoleBalance-v0'); env.reset(seed=0); env.step([0.0])\n"
        "try:\n"
        "    gym.make('ddpg_envs/CartpoleBalance-v0', render_mode='rgb_array')\n"
        "except Exception as e:\n"
        "    print(type(e).__name__, 'libegl1' in str(e))\n"
    )
    assert fresh_python(code, MUJOCO_GL="disable") == "RenderBackendError True"


@pytest.mark.skipif(not gl_backend.egl_works(), reason="this machine has no working EGL")
def test_fresh_process_picks_egl_here_and_renders():
    code = (
        "import os, gymnasium as gym, ddpg_envs\n"
        "env = gym.make('ddpg_envs/CartpoleBalance-v0', render_mode='rgb_array', width=32,"
        " height=24)\n"
        "env.reset(seed=0)\n"
        "print(os.environ['MUJOCO_GL'], env.render().shape)\n"
    )
    assert fresh_python(code) == "egl (24, 32, 3)"
