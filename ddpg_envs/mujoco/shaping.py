"""Per-step reward pieces shared by the MuJoCo tasks, on top of :mod:`ddpg_envs.core.rewards`.

Tasks build their fixed-parameter tolerances once (:class:`~ddpg_envs.core.Tolerance`) and use
the action cost and distance below, which work on scalars: numpy's per-call overhead would be a
large share of an env step.
"""

from __future__ import annotations

import math

import numpy as np

from ddpg_envs.core.rewards import Tolerance

__all__ = ["CONTROL_COST", "Tolerance", "distance", "small_control"]

#: Weight of the action cost: ``small_control`` is 1 for no action and ``1 - CONTROL_COST`` for
#: every actuator at full scale, as in the cart-pole's ``(4 + tolerance(u)) / 5``.
CONTROL_COST = 0.2


def small_control(action: np.ndarray) -> float:
    """The action-cost factor in [1 - CONTROL_COST, 1] of a clipped action in [-1, 1]^n.

    Equals ``1 - CONTROL_COST + CONTROL_COST * mean_i tolerance(u_i, margin=1,
    sigmoid="quadratic", value_at_margin=0)``: that tolerance is ``1 - u_i**2`` on [-1, 1], so the
    mean is computed in one dot product instead of ``n`` tolerance calls.
    """
    return 1.0 - CONTROL_COST * float(action.dot(action)) / action.shape[0]


def distance(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean distance of two 3-vectors, on scalars (numpy's norm costs more per call)."""
    dx, dy, dz = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)
