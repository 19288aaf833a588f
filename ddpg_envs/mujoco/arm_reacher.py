"""The 20-arm Reacher benchmark: a double-jointed arm tracks a moving goal.

The benchmark of the Udacity Deep Reinforcement Learning Nanodegree's continuous-control project,
as Elias Martins Guerra Prado (*Deep Reinforcement Learning Nanodegree Project 2 - Continuous
Control*) and Ivan Masmitja (*Continuous control project (Reacher)*) describe it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.env import MujocoTaskEnv, RenderOptions
from ddpg_envs.mujoco.physics import Physics
from ddpg_envs.mujoco.shaping import Tolerance, distance
from ddpg_envs.mujoco.task import Task

if TYPE_CHECKING:
    from typing_extensions import Unpack  # typing's from Python 3.11

CONTROL_TIMESTEP = 0.02  # two 0.01 s physics steps per action; 1000 steps are 20 s
#: The benchmark's reward: +0.1 for each step with the hand inside the goal region.
REWARD_IN_GOAL = 0.1
#: Radius (m) of the goal region, a sphere around the goal's centre; the arm is 1 m long.
#: Unity's Reacher (the sources' env) scales its goal sphere by 5 (radius 2.5) on an arm of 12
#: (links 8 and 4: the start observation puts their centres 4 and 10 below the shoulder), so its
#: goal is 0.21 of the reach; 0.2 keeps that ratio here. With the first version's 0.1 m, the
#: sources' DDPG averaged 0.35 over episodes 101-200, against 4.4 with 0.2 m (seed 0;
#: BENCHMARKS.md, "The 20-arm Reacher's solved mark").
GOAL_RADIUS = 0.2
# The goal circles the shoulder's vertical axis; every point of its path is within reach.
GOAL_ORBIT_RADIUS = (0.4, 0.7)  # m
GOAL_HEIGHT = (0.2, 0.6)  # m above the shoulder
GOAL_ANGULAR_SPEED = (0.2, 0.8)  # rad/s, either direction
# Start pose: any heading, the rest of the arm bent at random.
START_PITCH = 1.0  # rad, shoulder and elbow pitch uniform in +-this
START_ROLL = 0.5  # rad, elbow roll
#: Score that solves the benchmark: average over the arms, then over 100 consecutive episodes.
SOLVED_SCORE = 30.0
SOLVED_WINDOW = 100
LINKS = ("link1", "link2")
OBSERVATION_SIZE = 33


class ArmReacher(Task):
    """Start state, moving goal, observation and reward of the Reacher benchmark."""

    control_timestep = CONTROL_TIMESTEP

    def __init__(self, goal_radius: float = GOAL_RADIUS) -> None:
        if not (math.isfinite(goal_radius) and goal_radius > 0):
            raise ValueError(
                f"goal_radius must be a positive number of metres, got {goal_radius!r}"
            )
        self.goal_radius = float(goal_radius)
        self._in_goal = Tolerance((0.0, self.goal_radius))  # the indicator of the goal sphere
        # radius, height, angular speed, phase at t = 0, as Python floats: numpy scalars would
        # make goal_at several times slower; the speed also lives in an array for observation()
        self._orbit = (0.5, 0.4, 0.0, 0.0)
        self._speed = np.zeros(1)

    def bind(self, physics: Physics) -> None:
        model, data = physics.model, physics.data
        self._links = [physics.body_id(name) for name in LINKS]
        self._mocap = int(model.body_mocapid[physics.body_id("goal")])
        self._goal = data.mocap_pos[self._mocap]  # live views into MjData ...
        self._hand = data.site_xpos[physics.site_id("hand")]
        # ... and the observation's pieces in order, so that one concatenate builds it.
        self._velocities = [np.zeros(6) for _ in LINKS]  # filled by mj_objectVelocity
        self._pieces = []
        for body, velocity in zip(self._links, self._velocities, strict=True):
            self._pieces += [data.xipos[body], data.xquat[body], velocity]
        self._pieces += [self._goal, self._hand, self._speed]
        self._body_type = int(mujoco.mjtObj.mjOBJ_BODY)

    def goal_at(self, time: float) -> tuple[float, float, float]:
        """The goal's centre at ``time`` seconds into the episode."""
        radius, height, speed, phase = self._orbit
        angle = phase + speed * time
        return radius * math.cos(angle), radius * math.sin(angle), height

    @property
    def goal_angular_speed(self) -> float:
        """rad/s about the vertical axis; positive is counter-clockwise seen from above."""
        return self._orbit[2]

    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        data = physics.data
        data.qpos[:] = (
            rng.uniform(-math.pi, math.pi),
            rng.uniform(-START_PITCH, START_PITCH),
            rng.uniform(-START_PITCH, START_PITCH),
            rng.uniform(-START_ROLL, START_ROLL),
        )
        speed = float(rng.uniform(*GOAL_ANGULAR_SPEED) * rng.choice((-1.0, 1.0)))
        self._orbit = (
            float(rng.uniform(*GOAL_ORBIT_RADIUS)),
            float(rng.uniform(*GOAL_HEIGHT)),
            speed,
            float(rng.uniform(-math.pi, math.pi)),
        )
        self._speed[0] = speed
        self._goal[:] = self.goal_at(0.0)
        # The env's forward() after this computes poses and velocities for the first observation.

    def after_step(self, physics: Physics) -> None:
        self._goal[:] = self.goal_at(float(physics.data.time))
        physics.kinematics(velocities=True)  # link poses and velocities at the current instant

    def observation(self, physics: Physics) -> np.ndarray:
        model, data = physics.model, physics.data
        for body, velocity in zip(self._links, self._velocities, strict=True):
            # angular then linear velocity of the link's centre of mass, world frame
            mujoco.mj_objectVelocity(model, data, self._body_type, body, velocity, 0)
        return np.concatenate(self._pieces)

    def hand_to_goal(self, physics: Physics) -> float:
        """Distance (m) from the hand to the goal's centre."""
        return distance(self._hand, self._goal)

    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        gap = self.hand_to_goal(physics)
        in_goal = self._in_goal(gap)
        return REWARD_IN_GOAL * in_goal, {"in_goal": in_goal, "hand_to_goal": gap}


class ArmReacherEnv(MujocoTaskEnv):
    """A double-jointed arm in 3-D must keep its hand inside a goal region that moves.

    The Reacher benchmark of the Udacity Deep Reinforcement Learning Nanodegree (the project
    reports of E. M. G. Prado and I. Masmitja) on our own model: two links of
    0.5 m, a shoulder of two hinges (yaw about the vertical, pitch) and an elbow of two hinges
    (pitch, roll), no gravity. The goal, a sphere of radius 0.2 m (Unity's 0.21 of the reach),
    circles the shoulder's vertical axis at constant speed. Registered as
    ``ddpg_envs/ArmReacher-v0``; ``gym.make_vec("ddpg_envs/ArmReacher-v0", num_envs=20)`` gives
    the 20-arm version (each arm its own env and goal), and :func:`solved` tells whether a score
    history solves it.

    ## Action space
    ``Box(-1, 1, (4,), float32)``: torques on shoulder yaw, shoulder pitch, elbow pitch and
    elbow roll, scaled by the gears 20, 20, 10 and 10 N m. Values outside [-1, 1] are clipped;
    NaN, inf or a wrong shape raise ``ValueError``.

    ## Observation space
    ``Box(-mjMAXVAL, mjMAXVAL, (33,), float64)``, world frame with the shoulder at the origin:

    | index | observation                                                  | unit  |
    |-------|--------------------------------------------------------------|-------|
    | 0-2   | link 1 centre of mass position                               | m     |
    | 3-6   | link 1 orientation, quaternion (w, x, y, z)                  |       |
    | 7-9   | link 1 angular velocity                                      | rad/s |
    | 10-12 | link 1 centre of mass velocity                               | m/s   |
    | 13-25 | the same 13 numbers for link 2                               |       |
    | 26-28 | goal centre position                                         | m     |
    | 29-31 | hand position                                                | m     |
    | 32    | goal angular speed about the vertical axis (sign = direction)| rad/s |

    ## Rewards (per step, 0 or 0.1)
    ``0.1 * tolerance(d, bounds=(0, goal_radius))``: +0.1 for each step that the hand is within
    ``goal_radius`` (0.2 m) of the goal's centre, the benchmark's reward (so no action cost,
    unlike the other tasks of the suite: the benchmark's scores stay comparable). The best
    episode scores 100; "solved" is an average of 30. ``info`` has ``in_goal`` (0 or 1) and
    ``hand_to_goal`` (m).

    ## Success
    No per-episode ``info["is_success"]``: the benchmark's success, "solved", belongs to a
    history of episodes, not to one (an average of at least +30 over 100 consecutive episodes,
    each averaged over the 20 arms), and an episode scoring 30 or more alone would be a
    different, easier criterion. :func:`episodes_to_solve` applies the mark to a run's
    training episodes, which the benchmark harness reports as the episodes until solved
    (spec key ``episode_log``); the evaluation return shows how far an episode's mean score is
    from 30.

    ## Starting state
    Shoulder yaw ``U(-pi, pi)``, shoulder and elbow pitch ``U(-1, 1)`` rad, elbow roll
    ``U(-0.5, 0.5)`` rad, at rest. The goal's orbit: radius ``U(0.4, 0.7)`` m, height
    ``U(0.2, 0.6)`` m, angular speed ``U(0.2, 0.8)`` rad/s in a random direction, random start
    angle. All drawn from the env's seeded generator.

    ## Episode end
    Truncated after 1000 steps (20 s; the registry's ``max_episode_steps``); never terminated.
    A simulation blow-up ends the episode with ``truncated=True`` and ``info["physics_error"]``.

    ## Arguments
    - ``render_mode``: ``None``, ``"rgb_array"`` or ``"human"`` (needs a display).
    - ``width``, ``height`` (480): image size for ``"rgb_array"``.
    - ``camera`` (``"fixed"``): a view of the whole workspace from the front, above.
    - ``goal_radius`` (0.2): metres; the drawn goal sphere has this radius too.

    ## Version History
    - v0: initial version (ddpg-suite 0.1.0), ``ArmReacher-v0``, with a goal region of radius 0.2 m.
      Development snapshots before the 0.1.0 release had a 0.1 m goal;
      ``gym.make("ddpg_envs/ArmReacher-v0", goal_radius=0.1)`` builds that task (the changelog
      records the change). The pixel versions are described by
      :class:`~ddpg_envs.wrappers.PixelObservation`.
    """

    def __init__(
        self,
        camera: int | str | None = "fixed",
        goal_radius: float = GOAL_RADIUS,
        **render: Unpack[RenderOptions],
    ) -> None:
        task = ArmReacher(goal_radius)
        physics = Physics.from_asset("arm_reacher.xml")
        # The drawn goal sphere shows the region that pays.
        physics.model.geom_size[physics.model.geom("goal").id, 0] = task.goal_radius
        super().__init__(physics, task, camera=camera, **render)


def episodes_to_solve(
    scores: Sequence[float] | np.ndarray,
    target: float = SOLVED_SCORE,
    window: int = SOLVED_WINDOW,
) -> int | None:
    """The number of episodes after which the benchmark was first solved, else ``None``.

    Args:
        scores: per-episode scores, either ``(episodes,)`` already averaged over the arms or
            ``(episodes, arms)``, which is averaged over the arms first.
        target: the average score that solves the benchmark (+30).
        window: consecutive episodes the average is taken over (100).

    Returns:
        The count of episodes up to the end of the first window whose average is at least
        ``target`` (so at least ``window``), or ``None`` when no window qualifies.
    """
    values = np.asarray(scores, dtype=np.float64)
    if values.ndim == 2:
        values = values.mean(axis=1)
    if values.ndim != 1:
        raise ValueError(
            f"scores must have shape (episodes,) or (episodes, arms), got {values.shape}"
        )
    if not np.all(np.isfinite(values)):
        raise ValueError("scores must be finite")
    if values.shape[0] < window:
        return None
    cumulative = np.concatenate(([0.0], np.cumsum(values)))
    averages = (cumulative[window:] - cumulative[:-window]) / window
    # A tolerance of a few ulps keeps an exact +30 average from failing by rounding.
    hits = np.flatnonzero(averages >= target - 1e-9 * max(1.0, abs(target)))
    return int(hits[0]) + window if hits.size else None


def solved(
    scores: Sequence[float] | np.ndarray,
    target: float = SOLVED_SCORE,
    window: int = SOLVED_WINDOW,
) -> bool:
    """Whether ``scores`` meets "solved": an average of at least +30 over 100 consecutive
    episodes, each episode's score averaged over the arms. See :func:`episodes_to_solve`."""
    return episodes_to_solve(scores, target, window) is not None
