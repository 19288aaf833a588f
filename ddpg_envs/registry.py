"""The one table of environment ids this package registers.

Every id lives in :data:`ENV_TABLE`, once. Variants of a task are rows with different ``kwargs``
for the same entry point, never copies of a class. Derived ids (the pixel versions) are computed
from this table by the code that adds them, so that no second list of ids exists.

``import ddpg_envs`` registers everything under the namespace ``ddpg_envs``::

    import gymnasium as gym
    import ddpg_envs

    gym.register_envs(ddpg_envs)  # a no-op that keeps linters from removing the import
    env = gym.make("ddpg_envs/CartpoleSwingup-v0")
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym

NAMESPACE = "ddpg_envs"


@dataclass(frozen=True)
class EnvEntry:
    """One registered id.

    Attributes:
        name: the id without namespace, e.g. ``"CartpoleSwingup-v0"``.
        entry_point: ``"module:Class"``, imported only when the env is made.
        max_episode_steps: the time limit in agent steps (the episode ends in truncation).
        kwargs: constructor arguments that define this variant of the task.
        simulator: ``"mujoco"`` or ``"bullet"``.
        paper_task: the name of the task in the paper's Table 1, when it has one.
    """

    name: str
    entry_point: str
    max_episode_steps: int
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    simulator: str = "mujoco"
    paper_task: str | None = None

    @property
    def id(self) -> str:
        return f"{NAMESPACE}/{self.name}"


_CARTPOLE = "ddpg_envs.mujoco.cartpole:CartpoleEnv"

ENV_TABLE: tuple[EnvEntry, ...] = (
    EnvEntry(
        "CartpoleSwingup-v0",
        _CARTPOLE,
        1000,
        {"swing_up": True, "sparse": False},
        paper_task="cartpole",
    ),
    EnvEntry(
        "CartpoleBalance-v0",
        _CARTPOLE,
        1000,
        {"swing_up": False, "sparse": False},
        paper_task="cartpoleBalance",
    ),
    EnvEntry("CartpoleSwingupSparse-v0", _CARTPOLE, 1000, {"swing_up": True, "sparse": True}),
    EnvEntry("CartpoleBalanceSparse-v0", _CARTPOLE, 1000, {"swing_up": False, "sparse": True}),
)


def env_ids(simulator: str | None = None) -> list[str]:
    """All registered ids (``"ddpg_envs/..."``), optionally of one simulator only."""
    return [e.id for e in ENV_TABLE if simulator is None or e.simulator == simulator]


def entry(env_id: str) -> EnvEntry:
    """The table row of ``env_id`` (with or without the namespace)."""
    name = env_id.removeprefix(f"{NAMESPACE}/")
    for e in ENV_TABLE:
        if e.name == name:
            return e
    raise KeyError(f"{env_id!r} is not a ddpg_envs id; known ids: {env_ids()}")


def register_all() -> None:
    """Registers every row of :data:`ENV_TABLE`; calling it again changes nothing."""
    for e in ENV_TABLE:
        if e.id in gym.registry:
            continue
        gym.register(
            id=e.id,
            entry_point=e.entry_point,
            max_episode_steps=e.max_episode_steps,
            kwargs=dict(e.kwargs),
        )
