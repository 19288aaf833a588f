"""The task half of a MuJoCo env: start state, observation, reward and termination.

A :class:`Task` reads and sets state only through a :class:`~ddpg_envs.mujoco.physics.Physics`;
it never steps the simulation and never renders. :class:`~ddpg_envs.mujoco.env.MujocoTaskEnv`
composes the two into a Gymnasium env.
"""

from __future__ import annotations

import abc

import numpy as np

from ddpg_envs.mujoco.physics import Physics


def perturbed_reference_state(
    physics: Physics, rng: np.random.Generator, position_noise: float, velocity_noise: float
) -> None:
    """Sets the model's reference pose plus ``U(-position_noise, position_noise)`` on every
    position coordinate, then every velocity to ``velocity_noise * N(0, 1)`` (drawn from
    ``rng`` in that order)."""
    model, data = physics.model, physics.data
    data.qpos[:] = model.qpos0 + rng.uniform(-position_noise, position_noise, model.nq)
    data.qvel[:] = velocity_noise * rng.standard_normal(model.nv)


class Task(abc.ABC):
    """What an env asks of a task. Subclasses define one task family; variants are arguments."""

    #: Seconds of simulated time per agent step (a multiple of the model's timestep).
    control_timestep: float

    def bind(self, physics: Physics) -> None:  # noqa: B027  (optional hook, not abstract)
        """Looks up what the task reads in ``physics``, once: the addresses of named joints,
        bodies and sites, and live views into its buffers. The env calls it when it is built and
        again when its physics is replaced (a deep copy of the env); every other method is then
        called with the physics bound last."""

    @abc.abstractmethod
    def initialize_episode(self, physics: Physics, rng: np.random.Generator) -> None:
        """Sets the start state of an episode from ``rng`` (physics was just reset)."""

    @abc.abstractmethod
    def observation(self, physics: Physics) -> np.ndarray:
        """A new float64 vector of fixed size (never a view of the simulator's buffers)."""

    @abc.abstractmethod
    def reward(self, physics: Physics, action: np.ndarray) -> tuple[float, dict[str, float]]:
        """The step reward and its named terms (these go into ``info``)."""

    def after_step(self, physics: Physics) -> None:  # noqa: B027  (optional hook, not abstract)
        """Called after a step that did not diverge, before :meth:`observation` and
        :meth:`reward`. ``mj_step`` leaves derived quantities (body and site poses, velocities
        of bodies) at the start of its last substep; a task that reads them can bring them up
        to date here, e.g. with :meth:`Physics.kinematics`."""

    def terminated(self, physics: Physics) -> bool:
        """True when the state is terminal for the task; the paper's tasks mostly never are."""
        return False

    def success(self, physics: Physics) -> bool | None:
        """Whether the current state meets the task's success condition, the env's
        ``info["is_success"]``; ``None`` for a task that defines none (the default)."""
        return None
