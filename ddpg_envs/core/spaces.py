"""The observation-space convention of every simulator in the package."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces


def observation_box(size: int, divergence_limit: float) -> spaces.Box:
    """The float64 box of ``size`` observation entries within ``+-divergence_limit``.

    Each simulator ends an episode as diverged where its state passes a limit of its own
    (MuJoCo's ``mjMAXVAL`` on any entry, 1e10; the Jenga scene's norm of 1e3), and never returns
    such a state, so that limit bounds every observation an agent sees: the bounds are finite
    and true, rather than infinite.
    """
    return spaces.Box(-divergence_limit, divergence_limit, shape=(size,), dtype=np.float64)
