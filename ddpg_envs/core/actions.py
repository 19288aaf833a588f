"""Checking agent actions before they reach a simulator.

A NaN that reaches MuJoCo or Bullet does not raise: it silently poisons the state. Every env
therefore passes its action through an :class:`ActionChecker` first.
"""

from __future__ import annotations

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

    def __call__(self, action: object) -> np.ndarray:
        """Returns the action as a float64 array inside the bounds (a new array)."""
        a = np.array(action, dtype=np.float64)  # copies: the caller's array is never modified
        if a.shape != self.shape:
            raise ValueError(
                f"{self.env_name}: action has shape {a.shape}, expected shape {self.shape}"
            )
        # sum() is NaN/inf exactly when an entry is (or overflows, itself a bad action).
        if not np.isfinite(a.sum()):
            raise ValueError(f"{self.env_name}: action contains NaN or infinite values: {action!r}")
        np.clip(a, self._low, self._high, out=a)
        return a
