"""Checking agent actions before they reach a simulator.

A NaN that reaches MuJoCo or Bullet does not raise: it silently poisons the state. Every env
therefore passes its action through an :class:`ActionChecker` first.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces


class ActionChecker:
    """Validates and clips actions for one ``Box`` action space.

    * wrong shape -> ``ValueError`` that states the expected shape;
    * NaN or infinite entries -> ``ValueError`` that names the env and shows the action;
    * finite values outside the bounds are clipped to the space (documented behaviour of every
      env in this package, as in dm_control).
    """

    def __init__(self, space: spaces.Box, env_name: str) -> None:
        self.env_name = env_name
        self.shape = space.shape
        self._low = space.low.astype(np.float64)
        self._high = space.high.astype(np.float64)
        # Most spaces share one bound for every entry ([-1, 1]): then plain Python min/max
        # decide whether clipping is needed at all, which is several times cheaper than np.clip.
        uniform = bool(
            np.all(self._low == self._low.flat[0]) and np.all(self._high == self._high.flat[0])
        )
        self._uniform_bounds = (
            (float(self._low.flat[0]), float(self._high.flat[0])) if uniform else None
        )

    def __call__(self, action: object) -> np.ndarray:
        """Returns the action as a float64 array inside the bounds (a new array)."""
        try:
            a = np.array(action, dtype=np.float64)  # copies: the caller's array is never modified
        except (TypeError, ValueError):
            raise ValueError(
                f"{self.env_name}: action must be numeric with shape {self.shape}, got {action!r}"
            ) from None
        if a.shape != self.shape:
            raise ValueError(
                f"{self.env_name}: action has shape {a.shape}, expected shape {self.shape}"
            )
        values = a.ravel().tolist()
        # The sum is finite unless an entry is NaN/inf (or finite entries overflow: re-check).
        if not math.isfinite(sum(values)) and not np.isfinite(a).all():
            raise ValueError(f"{self.env_name}: action contains NaN or infinite values: {action!r}")
        bounds = self._uniform_bounds
        if bounds is None or min(values) < bounds[0] or max(values) > bounds[1]:
            np.clip(a, self._low, self._high, out=a)
        return a
