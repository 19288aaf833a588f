"""Task-space helpers shared by the Jacobian-based controllers."""

from __future__ import annotations

import numpy as np


def damped_least_squares(
    jacobian: np.ndarray, task_vector: np.ndarray, damping: float
) -> np.ndarray:
    """Joint-space ``J^T (J J^T + damping^2 I)^-1 v``: the pseudo-inverse of ``J`` applied to ``v``,
    kept bounded near singular poses (``damping`` in the task's units)."""
    rows = jacobian.shape[0]
    regularized = jacobian @ jacobian.T + damping**2 * np.eye(rows)
    return jacobian.T @ np.linalg.solve(regularized, task_vector)
