"""MuJoCo tasks. Importing this package chooses the OpenGL backend before mujoco loads."""

from ddpg_envs.mujoco.gl_backend import select_backend

GL_BACKEND = select_backend()

import mujoco  # noqa: E402  (must follow the backend choice)

__all__ = ["GL_BACKEND", "mujoco"]
