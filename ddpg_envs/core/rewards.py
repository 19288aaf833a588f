"""The smooth reward primitive of DeepMind's Control Suite, the descendant of the paper's tasks.

``tolerance(x, bounds, margin, sigmoid, value_at_margin)`` is 1 while ``x`` lies inside
``bounds`` and decays smoothly outside them, reaching ``value_at_margin`` at a distance of
``margin`` from the nearest bound. With ``margin == 0`` it is the indicator of the bounds.

Our own implementation of the published definition (Tassa et al., 2018, "DeepMind Control
Suite", section 2.2). Scalar inputs take a fast path through :mod:`math`: task rewards are computed
once per env step and numpy's per-call overhead on scalars would dominate the env's own cost.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

SIGMOIDS = (
    "gaussian",
    "hyperbolic",
    "long_tail",
    "reciprocal",
    "cosine",
    "linear",
    "quadratic",
    "tanh_squared",
)


def _sigmoid_scalar(sigmoid: str, x: float, value_at_1: float) -> float:
    """A decaying function with f(0) = 1 and f(1) = value_at_1, for x >= 0."""
    if sigmoid == "gaussian":
        scale = math.sqrt(-2.0 * math.log(value_at_1))
        return math.exp(-0.5 * (x * scale) ** 2)
    if sigmoid == "hyperbolic":
        scale = math.acosh(1.0 / value_at_1)
        return 1.0 / math.cosh(x * scale)
    if sigmoid == "long_tail":
        scale = math.sqrt(1.0 / value_at_1 - 1.0)
        return 1.0 / ((x * scale) ** 2 + 1.0)
    if sigmoid == "reciprocal":
        scale = 1.0 / value_at_1 - 1.0
        return 1.0 / (abs(x) * scale + 1.0)
    if sigmoid == "cosine":
        scale = math.acos(2.0 * value_at_1 - 1.0) / math.pi
        scaled = x * scale
        return (1.0 + math.cos(math.pi * scaled)) / 2.0 if abs(scaled) < 1.0 else 0.0
    if sigmoid == "linear":
        scale = 1.0 - value_at_1
        scaled = x * scale
        return 1.0 - scaled if abs(scaled) < 1.0 else 0.0
    if sigmoid == "quadratic":
        scale = math.sqrt(1.0 - value_at_1)
        scaled = x * scale
        return 1.0 - scaled * scaled if abs(scaled) < 1.0 else 0.0
    if sigmoid == "tanh_squared":
        scale = math.atanh(math.sqrt(1.0 - value_at_1))
        return 1.0 - math.tanh(x * scale) ** 2
    raise ValueError(f"unknown sigmoid {sigmoid!r}; expected one of {SIGMOIDS}")


@functools.lru_cache(maxsize=1024)  # rewards call tolerance with a few fixed argument sets
def _check_arguments(bounds: tuple[float, float], margin: float, sigmoid: str, value: float):
    lower, upper = bounds
    if lower > upper:
        raise ValueError(f"tolerance: lower bound {lower} exceeds upper bound {upper}")
    if margin < 0:
        raise ValueError(f"tolerance: margin must be non-negative, got {margin}")
    if sigmoid not in SIGMOIDS:
        raise ValueError(f"tolerance: unknown sigmoid {sigmoid!r}; expected one of {SIGMOIDS}")
    # Sigmoids that reach exactly 0 at the margin accept value_at_margin == 0; the others need
    # a strictly positive target value.
    reaches_zero = sigmoid in ("cosine", "linear", "quadratic")
    if not (0.0 <= value < 1.0) or (value == 0.0 and not reaches_zero):
        raise ValueError(
            f"tolerance: value_at_margin must be in {'[0, 1)' if reaches_zero else '(0, 1)'} "
            f"for sigmoid {sigmoid!r}, got {value}"
        )


def tolerance(
    x: float | np.ndarray,
    bounds: tuple[float, float] = (0.0, 0.0),
    margin: float = 0.0,
    sigmoid: str = "gaussian",
    value_at_margin: float = 0.1,
) -> float | np.ndarray:
    """Returns 1 when ``x`` is within ``bounds``, decaying to ``value_at_margin`` at ``margin``.

    Args:
        x: a scalar or an array (evaluated element-wise).
        bounds: ``(lower, upper)`` interval of full reward; may be infinite on one side.
        margin: distance outside the bounds at which the output equals ``value_at_margin``.
            ``0`` makes the output the indicator of ``bounds``.
        sigmoid: shape of the decay, one of :data:`SIGMOIDS`.
        value_at_margin: output at distance ``margin``; must be in (0, 1) (``0`` allowed for the
            ``cosine``, ``linear`` and ``quadratic`` shapes, which reach zero).

    Returns:
        A float for scalar input, else an array of the shape of ``x``, with values in [0, 1].
    """
    _check_arguments(tuple(bounds), margin, sigmoid, value_at_margin)
    lower, upper = bounds
    if isinstance(x, (float, int)) or np.ndim(x) == 0:
        xf = float(x)
        if lower <= xf <= upper:
            return 1.0
        if margin == 0.0:
            return 0.0
        distance = (lower - xf if xf < lower else xf - upper) / margin
        return _sigmoid_scalar(sigmoid, distance, value_at_margin)

    xa = np.asarray(x, dtype=np.float64)
    inside = (lower <= xa) & (xa <= upper)
    if margin == 0.0:
        return inside.astype(np.float64)
    distance = np.where(xa < lower, lower - xa, xa - upper) / margin
    decay: Callable[[float], float] = np.vectorize(
        lambda d: _sigmoid_scalar(sigmoid, d, value_at_margin), otypes=[np.float64]
    )
    return np.where(inside, 1.0, decay(np.where(inside, 0.0, distance)))
