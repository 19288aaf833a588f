"""Discrete-time LQR from MuJoCo's own finite-difference linearization."""

from __future__ import annotations

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.physics import Physics


def linearize(
    physics: Physics, qpos: np.ndarray, ctrl: np.ndarray, n_substeps: int = 1, eps: float = 1e-6
) -> tuple[np.ndarray, np.ndarray]:
    """``(A, B)`` of ``x' = A x + B u`` around ``(qpos, 0 velocity, ctrl)`` for one agent step.

    Central differences through ``mj_step`` itself (``mjd_transitionFD`` refuses the RK4
    integrator that the Control Suite's models use). The state is ``(qpos, qvel)``, so models
    with ball or free joints (``nq != nv``) are not supported.
    """
    model = physics.model
    if model.nq != model.nv:
        raise ValueError("linearize supports hinge and slide joints only (nq == nv)")
    nv, nu = model.nv, model.nu
    data = mujoco.MjData(model)
    x0 = np.concatenate([qpos, np.zeros(nv)])

    def step(z: np.ndarray) -> np.ndarray:  # z = (qpos, qvel, ctrl)
        mujoco.mj_resetData(model, data)
        data.qpos[:], data.qvel[:], data.ctrl[:] = z[:nv], z[nv : 2 * nv], z[2 * nv :]
        mujoco.mj_step(model, data, nstep=n_substeps)
        return np.concatenate([data.qpos, data.qvel])

    z0 = np.concatenate([x0, ctrl])
    jacobian = np.zeros((2 * nv, 2 * nv + nu))
    for i in range(z0.size):
        dz = np.zeros(z0.size)
        dz[i] = eps
        jacobian[:, i] = (step(z0 + dz) - step(z0 - dz)) / (2 * eps)
    return jacobian[:, : 2 * nv], jacobian[:, 2 * nv :]


def lqr_gain(
    a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray, iterations: int = 5000
) -> np.ndarray:
    """The gain ``K`` of ``u = -K x`` from the discrete Riccati equation (fixed-point iteration)."""
    p = q.copy()
    for _ in range(iterations):
        k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
        p_next = q + a.T @ p @ (a - b @ k)
        if np.allclose(p_next, p, rtol=1e-10, atol=1e-10):
            break
        p = p_next
    return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
