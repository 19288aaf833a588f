"""The one table of environment ids this package registers.

Every id lives in :data:`ENV_TABLE`, once. Variants of a task are rows with different ``kwargs``
for the same entry point, never copies of a class. Derived ids (the pixel versions) are computed
from this table by the code that adds them, so that no second list of ids exists.

``import ddpg_envs`` registers everything under the namespace ``ddpg_envs``::

    import gymnasium as gym
    import ddpg_envs

    gym.register_envs(ddpg_envs)  # a no-op that keeps linters from removing the import
    env = gym.make("ddpg_envs/CartpoleSwingup-v0")

## Versioning policy

As in Gymnasium, the version ``-vN`` of an id names one behaviour, so that a result reported
on an id stays comparable with every other result on it:

- Any change that can affect learning results gives the id a new version ``-v(N+1)``: the
  dynamics (model, masses, joints, contacts, time step, sub-steps), the reward, the observation
  (content, order, scale, dtype, bounds), the action (meaning, scale, bounds), the start-state
  distribution, when an episode terminates or is truncated, the time limit
  (``max_episode_steps``), and the default kwargs the id is made with.
- The old version stays registered and unchanged: the new one is another row of
  :data:`ENV_TABLE` (the same class, with a kwarg that selects the new behaviour), so runs
  made on ``-vN`` can be reproduced and resumed.
- Changes that cannot affect learning keep the version: rendering of ``render()`` (camera,
  colours, lighting, image size), new diagnostic ``info`` entries, documentation, error
  messages, speed-ups that leave every number the same. A pixel id ``<Task>Pixels-vN`` has its
  task's version, and its frames are its observation: a change to what they show gives the
  task and its pixel id a new version.
- Every env class's docstring ends with a "Version History" listing its ids' versions and what
  each one changed.

Versions start with the 0.1.0 release: ``-v0`` is every id as 0.1.0 ships it. Changes made in
place during development before that release are in the changelog, not in versions.
``tests/test_env_rollout_hashes.py`` holds each registered id to the stored hash of a
fixed-seed rollout; a hash that changes means the env changed, which needs a new version, not
a new hash.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym

from ddpg_envs.wrappers.pixels import PAPER_REPEAT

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
        pixels: whether a pixel version (``<Task>Pixels-vN``) is derived (every row has one).
            A goal-conditioned row's pixel version keeps its ``Dict`` observation with the
            image as ``observation`` and the goal vectors beside it, for HER.
        pixel_kwargs: task arguments that the pixel version adds to ``kwargs``; e.g. the goal
            rows hide a drawn goal, which HER's relabelled goals would contradict.
    """

    name: str
    entry_point: str
    max_episode_steps: int
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    simulator: str = "mujoco"
    paper_task: str | None = None
    pixels: bool = True
    pixel_kwargs: Mapping[str, Any] = field(default_factory=dict)

    @property
    def id(self) -> str:
        return f"{NAMESPACE}/{self.name}"


_CARTPOLE = "ddpg_envs.mujoco.cartpole:CartpoleEnv"
_REACHER = "ddpg_envs.mujoco.reacher:ReacherEnv"
_CHEETAH = "ddpg_envs.mujoco.cheetah:CheetahEnv"
_GRIPPER = "ddpg_envs.mujoco.gripper:GripperEnv"
_JENGA = "ddpg_envs.bullet.jenga:JengaEnv"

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
    # MuJoCo task suite (ddpg_envs/mujoco): the other low-dimensional rows of the paper's
    # Table 1. Variants are kwargs of one env class each.
    EnvEntry("Reacher-v0", _REACHER, 1000, {"random_target": True}, paper_task="reacher"),
    EnvEntry(
        "FixedReacher-v0", _REACHER, 1000, {"random_target": False}, paper_task="fixedReacher"
    ),
    EnvEntry("Cheetah-v0", _CHEETAH, 1000, {"stiff_joints": True}, paper_task="cheetah"),
    EnvEntry("HardCheetah-v0", _CHEETAH, 1000, {"stiff_joints": False}, paper_task="hardCheetah"),
    EnvEntry("Walker-v0", "ddpg_envs.mujoco.walker:WalkerEnv", 1000, paper_task="walker2d"),
    # The 20-arm Reacher of the Udacity Deep Reinforcement Learning Nanodegree (not in Table 1);
    # make_vec(..., num_envs=20) for the 20-arm version.
    EnvEntry("ArmReacher-v0", "ddpg_envs.mujoco.arm_reacher:ArmReacherEnv", 1000),
    EnvEntry("Gripper-v0", _GRIPPER, 1000, {"randomize": False}, paper_task="gripper"),
    EnvEntry("GripperRandom-v0", _GRIPPER, 1000, {"randomize": True}, paper_task="gripperRandom"),
    # GripperRandom in gymnasium-robotics' goal-conditioned form (Dict obs), for HER. Its pixel
    # version does not draw the target: the goal is the desired_goal vector, which HER relabels.
    EnvEntry(
        "GripperGoal-v0",
        "ddpg_envs.mujoco.gripper:GripperGoalEnv",
        1000,
        pixel_kwargs={"show_goal": False},
    ),
    # PyBullet tasks (ddpg_envs/bullet): the Franka Panda Jenga family of "Analysis and Empirical
    # Evaluation of Deep Deterministic Policy Gradient in a Continuous Environment".
    # 3000 steps: the paper's episode limit. JengaTarget-v0 draws the target per episode and
    # shows it in the observation (the authors' "dynamic input"; pass target=... to fix it)
    # and, red, in images (so its pixel version shows it too).
    # JengaPlace-v0 is goal-conditioned for HER and uses ee_delta control, the mode users train
    # first; 600 steps = 10 simulated seconds, time to reach, push and settle at ~0.45 m/s. Its
    # goal is never drawn, so its pixel version needs no pixel_kwargs.
    EnvEntry("Jenga-v0", _JENGA, 3000, {"target": "middle"}, simulator="bullet"),
    EnvEntry("JengaTarget-v0", _JENGA, 3000, {"target": "random"}, simulator="bullet"),
    EnvEntry(
        "JengaPlace-v0",
        "ddpg_envs.bullet.jenga:JengaPlaceEnv",
        600,
        {"target": "middle", "control_mode": "ee_delta"},
        simulator="bullet",
    ),
)


def env_ids(simulator: str | None = None) -> list[str]:
    """All registered ids (``"ddpg_envs/..."``), optionally of one simulator only."""
    return [e.id for e in ENV_TABLE if simulator is None or e.simulator == simulator]


def entry(env_id: str) -> EnvEntry:
    """The table row of ``env_id`` (with or without the namespace), or the entry derived for a
    pixel id (:func:`pixel_entry`)."""
    name = env_id.removeprefix(f"{NAMESPACE}/")
    for e in (*ENV_TABLE, *pixel_entries()):
        if e.name == name:
            return e
    raise KeyError(f"{env_id!r} is not a ddpg_envs id; known ids: {[*env_ids(), *pixel_env_ids()]}")


PIXEL_SUFFIX = "Pixels"
PIXEL_ENTRY_POINT = "ddpg_envs.wrappers.pixels:make_pixel_env"


def pixel_entry(e: EnvEntry) -> EnvEntry:
    """The pixel version of the row ``e``: ``<Task>-vN`` becomes ``<Task>Pixels-vN``.

    It makes ``e``'s id (with its own time limit in simulator steps) and wraps it in
    :class:`~ddpg_envs.wrappers.PixelObservation` with the paper's protocol (3 sub-steps per
    action, each rendered at 64x64, stacked into 9x64x64 uint8). Its limit in agent steps is
    ``ceil(e.max_episode_steps / 3)`` (1000 -> 334): the wrapped task truncates at exactly
    ``e.max_episode_steps`` simulator steps, in the middle of the last agent step. Its kwargs
    are ``{"env_id": e.id, **e.pixel_kwargs}``; a goal-conditioned task keeps its goals (see
    :class:`~ddpg_envs.wrappers.PixelObservation`).
    """
    base, sep, version = e.name.rpartition("-v")
    if not sep or not base:
        raise ValueError(f"{e.name!r} does not end in a version '-vN'")
    return EnvEntry(
        f"{base}{PIXEL_SUFFIX}-v{version}",
        PIXEL_ENTRY_POINT,
        math.ceil(e.max_episode_steps / PAPER_REPEAT),
        {"env_id": e.id, **e.pixel_kwargs},
        simulator=e.simulator,
        paper_task=e.paper_task,
    )


def pixel_entries() -> tuple[EnvEntry, ...]:
    """The pixel version of every row of :data:`ENV_TABLE` that has one, in table order."""
    return tuple(pixel_entry(e) for e in ENV_TABLE if e.pixels)


def pixel_env_ids(simulator: str | None = None) -> list[str]:
    """All registered pixel ids, optionally of one simulator only."""
    return [e.id for e in pixel_entries() if simulator is None or e.simulator == simulator]


def state_id(env_id: str) -> str:
    """The id of the task a pixel id renders (the same physics and reward); any other id,
    ours or not, itself."""
    if env_id in pixel_env_ids():
        return str(entry(env_id).kwargs["env_id"])
    return env_id


def register_all() -> None:
    """Registers every row of :data:`ENV_TABLE` and its pixel version; calling it again changes
    nothing."""
    for e in (*ENV_TABLE, *pixel_entries()):
        if e.id in gym.registry:
            continue
        gym.register(
            id=e.id,
            entry_point=e.entry_point,
            max_episode_steps=e.max_episode_steps,
            kwargs=dict(e.kwargs),
        )
