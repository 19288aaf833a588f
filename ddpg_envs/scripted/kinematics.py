"""Task-space helpers shared by the Jacobian-based controllers."""

from __future__ import annotations

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.physics import Physics


def damped_least_squares(
    jacobian: np.ndarray, task_vector: np.ndarray, damping: float
) -> np.ndarray:
    """Joint-space ``J^T (J J^T + damping^2 I)^-1 v``: the pseudo-inverse of ``J`` applied to ``v``,
    kept bounded near singular poses (``damping`` in the task's units)."""
    regularized = jacobian @ jacobian.T + damping**2 * np.eye(jacobian.shape[0])
    return jacobian.T @ np.linalg.solve(regularized, task_vector)


class SiteDynamics:
    """What the model-based controllers read from an env's simulator: the motor gears, the
    Jacobian of a site's position and the joint-space inertia (into buffers made once).

    Args:
        physics: the env's physics, read at every call.
        site: the name of the controlled site.
    """

    def __init__(self, physics: Physics, site: str) -> None:
        self.physics = physics
        model = physics.model
        self.site = physics.site_id(site)
        self.gears = model.actuator_gear[:, 0].copy()
        self._jacp = np.zeros((3, model.nv))
        self._inertia = np.zeros((model.nv, model.nv))

    def jacobian(self) -> np.ndarray:
        """d(site position)/d(qvel) in the current state, 3 x nv (a buffer refilled per call)."""
        mujoco.mj_jacSite(self.physics.model, self.physics.data, self._jacp, None, self.site)
        return self._jacp

    def inertia(self) -> np.ndarray:
        """The joint-space inertia matrix in the current state, nv x nv (a buffer refilled per
        call)."""
        mujoco.mj_fullM(self.physics.model, self.physics.data, self._inertia)
        return self._inertia
