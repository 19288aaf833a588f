"""Which planner each env id gets, with its horizon and knobs: the one table of planner choices.

iLQG is the paper's reference planner and is used wherever it is the better of the two: on the
smooth, contact-free cart-pole and reacher. On the tasks whose motion is made of contacts,
finite-difference Jacobians of one step say little about the next, and predictive sampling on
the true simulator does better, measured: iLQG runs the cheetah at half the speed, lets the
walker fall within 60 steps, and grasps and carries the gripper's box in half the time but
drops it on some seeds. ``BENCHMARKS.md`` has the measurements behind each choice.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym

from ddpg_envs.mujoco.env import MujocoTaskEnv
from ddpg_envs.planning.ilqg import ILQGPlanner
from ddpg_envs.planning.objectives import objective_for
from ddpg_envs.planning.sampling import SamplingPlanner
from ddpg_envs.planning.simulation import Simulation

PLANNERS: dict[str, type] = {"ilqg": ILQGPlanner, "sampling": SamplingPlanner}


@dataclass(frozen=True)
class PlannerSpec:
    """The planner of one env id.

    Attributes:
        planner: ``"ilqg"`` or ``"sampling"`` (a key of :data:`PLANNERS`).
        horizon: planning horizon in seconds of simulated time (rounded to control steps).
        kwargs: the planner's other constructor arguments.
        why: the reason for the choice, in a few words (goes into the scores file).
    """

    planner: str
    horizon: float
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    why: str = ""


_SWING_UP = PlannerSpec(
    "ilqg",
    1.0,
    {"iterations": 2},
    "smooth; 1 s horizon (0.6 s: the pole is swung up but not caught, return 446 on seed 0)",
)
_BALANCE = PlannerSpec(
    "ilqg",
    1.0,
    {},
    "smooth; 1 s horizon (0.5 s: the cart drifts off centre until the pole falls, 646 on "
    "seed 0: recentring needs the pole tipped first, which a short horizon will not pay for)",
)
_REACHER = PlannerSpec("ilqg", 0.5, {}, "smooth, contact-free")
_GRIPPER = PlannerSpec(
    "sampling",
    0.5,
    {"n_samples": 32, "n_knots": 4, "noise_scale": 0.3},
    "grasp contacts; iLQG grasps and carries too, in half the time, but drops the box on some "
    "seeds (5 seeds: 913 +- 135 and 873 +- 144 against 935 +- 7 and 919 +- 55)",
)
_CHEETAH = PlannerSpec(
    "sampling",
    0.5,
    {"n_samples": 128, "n_knots": 5, "noise_scale": 0.5},
    "feet contacts; iLQG reaches 141 (Cheetah) and 69 (HardCheetah) on seed 0",
)
_WALKER = PlannerSpec(
    "sampling",
    0.75,
    {"n_samples": 64, "n_knots": 4, "noise_scale": 0.4},
    "feet contacts; iLQG falls within 60 steps; 0.75 s horizon (0.5 s: 3 of 5 seeds fall, "
    "339 +- 159)",
)

#: The planner of every id it supports, keyed by the registered id.
PLANNER_TABLE: dict[str, PlannerSpec] = {
    "ddpg_envs/CartpoleSwingup-v0": _SWING_UP,
    "ddpg_envs/CartpoleBalance-v0": _BALANCE,
    "ddpg_envs/CartpoleSwingupSparse-v0": _SWING_UP,
    "ddpg_envs/CartpoleBalanceSparse-v0": _BALANCE,
    "ddpg_envs/Reacher-v0": _REACHER,
    "ddpg_envs/FixedReacher-v0": _REACHER,
    "ddpg_envs/Gripper-v0": _GRIPPER,
    "ddpg_envs/GripperRandom-v0": _GRIPPER,
    "ddpg_envs/Cheetah-v0": _CHEETAH,
    "ddpg_envs/HardCheetah-v0": _CHEETAH,
    "ddpg_envs/Walker-v0": _WALKER,
}

#: The rows of the paper's Table 1 (MuJoCo), in the paper's order: the ids ``score`` scores.
TABLE1_IDS: tuple[str, ...] = (
    "ddpg_envs/CartpoleSwingup-v0",
    "ddpg_envs/CartpoleBalance-v0",
    "ddpg_envs/Reacher-v0",
    "ddpg_envs/FixedReacher-v0",
    "ddpg_envs/Gripper-v0",
    "ddpg_envs/GripperRandom-v0",
    "ddpg_envs/Cheetah-v0",
    "ddpg_envs/HardCheetah-v0",
    "ddpg_envs/Walker-v0",
)


def spec_for(env_id: str) -> PlannerSpec:
    """The table row of ``env_id``; a clear error for an id without a planner."""
    try:
        return PLANNER_TABLE[env_id]
    except KeyError:
        raise KeyError(
            f"no reference planner for {env_id!r}; planned ids: {sorted(PLANNER_TABLE)}"
        ) from None


def settings_for(spec: PlannerSpec, overrides: Mapping[str, Any]) -> tuple[str, float, dict]:
    """The planner, horizon (seconds) and other knobs of ``spec`` with the ``overrides`` of
    :func:`make_planner`."""
    kwargs = dict(overrides)
    planner = kwargs.pop("planner", spec.planner)
    if planner == spec.planner:
        kwargs = {**spec.kwargs, **kwargs}
    return planner, float(kwargs.pop("horizon", spec.horizon)), kwargs


def make_planner(env: gym.Env, nthread: int = 0, **overrides: Any):
    """The reference planner of ``env`` (made with ``gym.make`` from a planned id).

    Args:
        env: the env, wrapped or not; the planner copies its model and reads its state at each
            :meth:`act` call (``planner.act(env.unwrapped.physics.data)``).
        nthread: threads of the rollout pool (0: rollouts on the calling thread).
        overrides: replace the table's knobs, e.g. ``horizon=0.6`` (seconds) or
            ``n_samples=64``; ``planner="ilqg"`` swaps the planner (and drops the table's
            knobs of the other one).

    Returns:
        An :class:`ILQGPlanner` or :class:`SamplingPlanner`, ready for a new episode.
    """
    base = env.unwrapped
    if not isinstance(base, MujocoTaskEnv):
        raise TypeError(f"make_planner needs a MuJoCo env of ddpg_envs, got {type(base).__name__}")
    if env.spec is None:
        raise ValueError("make_planner needs an env made with gym.make(id) (it has no spec)")
    planner, horizon_s, kwargs = settings_for(spec_for(env.spec.id), overrides)
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {sorted(PLANNERS)}, got {planner!r}")
    simulation = Simulation(base.physics.model, base.n_substeps, nthread=nthread)
    steps = round(horizon_s / simulation.control_timestep)
    objective = objective_for(simulation.model, base.task)
    return PLANNERS[planner](simulation, objective, steps, **kwargs)
