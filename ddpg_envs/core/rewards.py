"""The smooth reward primitive of DeepMind's Control Suite, the descendant of the paper's tasks.

``tolerance(x, bounds, margin, sigmoid, value_at_margin)`` is 1 while ``x`` lies inside
``bounds`` and decays smoothly outside them, reaching ``value_at_margin`` at a distance of
``margin`` from the nearest bound. With ``margin == 0`` it is the indicator of the bounds.

Our own implementation of the published definition (Tassa et al., 2018, "DeepMind Control
Suite", section 2.2). Rewards are computed on every env step, where numpy's per-call overhead
on scalars would dominate the env's own cost, so scalars go through :mod:`math` only, and
:class:`Tolerance` fixes the parameters once (checked and with the sigmoid's scale computed at
construction) for tasks that call it every step. Both use the same decay functions.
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
# These reach exactly 0 at the margin, so they accept value_at_margin == 0.
_REACH_ZERO = ("cosine", "linear", "quadratic")


@functools.lru_cache(maxsize=256)  # a task uses a handful of (sigmoid, value) pairs
def decay_function(sigmoid: str, value_at_1: float) -> Callable[[float], float]:
    """The decaying ``f`` with ``f(0) = 1`` and ``f(1) = value_at_1``, for distances ``d >= 0``."""
    if sigmoid == "gaussian":
        scale = math.sqrt(-2.0 * math.log(value_at_1))
        return lambda d: math.exp(-0.5 * (d * scale) ** 2)
    if sigmoid == "hyperbolic":
        scale = math.acosh(1.0 / value_at_1)
        return lambda d: 1.0 / math.cosh(d * scale)
    if sigmoid == "long_tail":
        scale = math.sqrt(1.0 / value_at_1 - 1.0)
        return lambda d: 1.0 / ((d * scale) ** 2 + 1.0)
    if sigmoid == "reciprocal":
        scale = 1.0 / value_at_1 - 1.0
        return lambda d: 1.0 / (abs(d) * scale + 1.0)
    if sigmoid == "cosine":
        scale = math.acos(2.0 * value_at_1 - 1.0) / math.pi
        return lambda d: (1.0 + math.cos(math.pi * d * scale)) / 2.0 if d * scale < 1.0 else 0.0
    if sigmoid == "linear":
        scale = 1.0 - value_at_1
        return lambda d: 1.0 - d * scale if d * scale < 1.0 else 0.0
    if sigmoid == "quadratic":
        scale = math.sqrt(1.0 - value_at_1)
        return lambda d: 1.0 - (d * scale) ** 2 if d * scale < 1.0 else 0.0
    if sigmoid == "tanh_squared":
        scale = math.atanh(math.sqrt(1.0 - value_at_1))
        return lambda d: 1.0 - math.tanh(d * scale) ** 2
    raise ValueError(f"tolerance: unknown sigmoid {sigmoid!r}; expected one of {SIGMOIDS}")


@functools.lru_cache(maxsize=1024)  # rewards call tolerance with a few fixed argument sets
def _check_arguments(bounds: tuple[float, float], margin: float, sigmoid: str, value: float):
    lower, upper = bounds
    if lower > upper:
        raise ValueError(f"tolerance: lower bound {lower} exceeds upper bound {upper}")
    if margin < 0:
        raise ValueError(f"tolerance: margin must be non-negative, got {margin}")
    if sigmoid not in SIGMOIDS:
        raise ValueError(f"tolerance: unknown sigmoid {sigmoid!r}; expected one of {SIGMOIDS}")
    reaches_zero = sigmoid in _REACH_ZERO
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
    if isinstance(x, (float, int)) or np.ndim(x) == 0:
        return Tolerance(bounds, margin, sigmoid, value_at_margin)(float(x))
    lower, upper = float(bounds[0]), float(bounds[1])
    _check_arguments((lower, upper), margin, sigmoid, value_at_margin)
    xa = np.asarray(x, dtype=np.float64)
    inside = (lower <= xa) & (xa <= upper)
    if margin == 0.0:
        return inside.astype(np.float64)
    distance = np.where(xa < lower, lower - xa, xa - upper) / margin
    decay = np.vectorize(decay_function(sigmoid, value_at_margin), otypes=[np.float64])
    return np.where(inside, 1.0, decay(np.where(inside, 0.0, distance)))


class Tolerance:
    """``tolerance`` with its parameters fixed: checked once, then a few float operations per call.

    ``Tolerance(bounds, margin, sigmoid, value_at_margin)(x) == tolerance(x, bounds, margin,
    sigmoid, value_at_margin)`` for scalar ``x``.
    """

    __slots__ = ("_decay", "lower", "margin", "sigmoid", "upper", "value_at_margin")

    def __init__(
        self,
        bounds: tuple[float, float] = (0.0, 0.0),
        margin: float = 0.0,
        sigmoid: str = "gaussian",
        value_at_margin: float = 0.1,
    ) -> None:
        self.lower, self.upper = float(bounds[0]), float(bounds[1])
        _check_arguments((self.lower, self.upper), margin, sigmoid, value_at_margin)
        self.margin = float(margin)
        self.sigmoid = sigmoid
        self.value_at_margin = float(value_at_margin)
        self._decay = decay_function(sigmoid, self.value_at_margin)

    def __call__(self, x: float) -> float:
        if self.lower <= x <= self.upper:
            return 1.0
        if self.margin == 0.0:
            return 0.0
        return self._decay((self.lower - x if x < self.lower else x - self.upper) / self.margin)
