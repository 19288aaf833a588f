"""Action repeat: one agent step holds the action for several steps of the wrapped env."""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium.core import ActType, ObsType, WrapperObsType


def check_repeat(repeat: Any, owner: str) -> int:
    """``repeat`` as an int >= 1, or a ``ValueError`` naming ``owner``."""
    if isinstance(repeat, bool) or not isinstance(repeat, (int, np.integer)) or repeat < 1:
        raise ValueError(f"{owner}: repeat must be an int >= 1, got {repeat!r}")
    return int(repeat)


class ActionRepeat(
    gym.Wrapper[WrapperObsType, ActType, ObsType, ActType], gym.utils.RecordConstructorArgs
):
    """Applies each action ``repeat`` times and returns the summed reward.

    Unlike gymnasium's ``RepeatAction`` (which this equals for observations), subclasses get a
    hook after every sub-step, :meth:`_after_substep`, which :class:`PixelObservation` uses to
    render each sub-step as the paper's pixel protocol does.

    The repeat stops early when a sub-step ends the episode (``terminated`` or ``truncated``,
    e.g. by the wrapped env's own ``TimeLimit``), so the wrapped env is never stepped past the
    end of its episode. The returned observation, flags and ``info`` are those of the last
    sub-step taken; ``info["repeat_steps"]`` is how many sub-steps were taken (``repeat``
    unless the episode ended early).

    Args:
        env: the env to wrap.
        repeat: sub-steps per agent step (an int >= 1; the paper's pixel tasks use 3).
    """

    def __init__(self, env: gym.Env[ObsType, ActType], repeat: int) -> None:
        repeat = check_repeat(repeat, type(self).__name__)
        gym.utils.RecordConstructorArgs.__init__(self, repeat=repeat)
        gym.Wrapper.__init__(self, env)
        self.repeat = repeat

    def step(
        self, action: ActType
    ) -> tuple[WrapperObsType, SupportsFloat, bool, bool, dict[str, Any]]:
        total_reward = 0.0
        for index in range(self.repeat):
            obs, reward, terminated, truncated, info = self.env.step(action)
            total_reward += float(reward)
            self._after_substep(index, obs)
            if terminated or truncated:
                break
        info["repeat_steps"] = index + 1
        return self._agent_observation(obs), total_reward, terminated, truncated, info

    def _after_substep(self, index: int, obs: ObsType) -> None:
        """Called after sub-step ``index`` (0-based) with its observation; nothing by default."""

    def _agent_observation(self, obs: ObsType) -> WrapperObsType:
        """The observation of the agent step, given the last sub-step's; ``obs`` by default."""
        return obs  # type: ignore[return-value]
