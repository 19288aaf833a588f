"""The planners' objective: each task's own reward, written over arrays of planner states.

A planner scores thousands of predicted states per control step, so it cannot call
:meth:`Task.reward` on a ``Physics`` one state at a time. An :class:`Objective` computes the same
reward from a small **feature vector** per state (the few coordinates the reward reads: joint
positions and velocities, site positions), vectorized over any leading axes (time, samples).
``tests/planning`` checks that ``Objective.reward`` equals the task's reward on random states,
so the two cannot drift apart; the tolerances are read from the task object itself.

Each objective has two rewards:

* :meth:`Objective.reward`: the task's reward exactly. The sampling planner maximizes it, and
  the tests compare it with the env.
* :meth:`Objective.planning_reward`: what iLQG maximizes. It equals :meth:`reward` except where
  the task's reward is flat or an indicator and so gives a gradient-based planner nothing to
  follow; :data:`SURROGATES` lists each such **surrogate** and why.

Features and their Jacobian (:meth:`Objective.feature_jacobian`) are what the iLQG planner chains
with the dynamics Jacobians: the reward's derivatives are taken in the low-dimensional feature
space by finite differences (:func:`reward_derivatives`), then mapped to the state.
"""

from __future__ import annotations

import abc
import functools
import math

import numpy as np

from ddpg_envs.core import Tolerance
from ddpg_envs.mujoco import mujoco
from ddpg_envs.mujoco.cartpole import Cartpole
from ddpg_envs.mujoco.cheetah import Cheetah
from ddpg_envs.mujoco.gripper import Gripper
from ddpg_envs.mujoco.reacher import Reacher
from ddpg_envs.mujoco.shaping import CONTROL_COST
from ddpg_envs.mujoco.task import Task
from ddpg_envs.mujoco.walker import FALL_HEIGHT, FALL_PENALTY, FALL_PITCH, Walker

#: Where an objective's ``planning_reward`` differs from the task's reward, and why.
SURROGATES: dict[str, str] = {
    "cartpole (dense)": "none: the reward is a product of smooth terms",
    "cartpole (sparse)": (
        "the dense cart-pole reward: the sparse one is an indicator (no gradient anywhere)"
    ),
    "reacher": (
        "none: our reacher's reward is a long-tailed tolerance of the fingertip distance, "
        "smooth everywhere outside the target (the Control Suite's indicator is not used)"
    ),
    "gripper": "none: both terms are gaussian tolerances, smooth everywhere",
    "cheetah": (
        "run = min(v / 10, 1) without the clip at 0: the true reward is flat for v < 0, "
        "so a cheetah moving backward would see no gradient"
    ),
    "walker": (
        "move = min(v / move_speed, 1) without the clip at 0, and no fall penalty (an "
        "indicator); the standing term already pulls the torso up"
    ),
}


# --- vectorized tolerance -------------------------------------------------------------------
# ddpg_envs.core.tolerance works on scalars (and arrays through np.vectorize, for tests); the
# planner needs it on arrays of thousands of states, with the parameters of the task's own
# Tolerance objects. The decay shapes are those of ddpg_envs.core.rewards.decay_function.
def _decay(sigmoid: str, value_at_1: float, d: np.ndarray) -> np.ndarray:
    if sigmoid == "gaussian":
        scale = math.sqrt(-2.0 * math.log(value_at_1))
        return np.exp(-0.5 * (d * scale) ** 2)
    if sigmoid == "long_tail":
        scale = math.sqrt(1.0 / value_at_1 - 1.0)
        return 1.0 / ((d * scale) ** 2 + 1.0)
    if sigmoid == "linear":
        scale = 1.0 - value_at_1
        return np.where(d * scale < 1.0, 1.0 - d * scale, 0.0)
    if sigmoid == "quadratic":
        scale = math.sqrt(1.0 - value_at_1)
        return np.where(d * scale < 1.0, 1.0 - (d * scale) ** 2, 0.0)
    raise ValueError(f"planning objective: sigmoid {sigmoid!r} is not vectorized here")


def tolerance_array(x: np.ndarray, tol: Tolerance) -> np.ndarray:
    """``tol(x)`` element-wise on an array, with the parameters of the ``Tolerance`` ``tol``."""
    inside = (tol.lower <= x) & (x <= tol.upper)
    if tol.margin == 0.0:
        return inside.astype(np.float64)
    distance = np.where(x < tol.lower, tol.lower - x, x - tol.upper) / tol.margin
    return np.where(inside, 1.0, _decay(tol.sigmoid, tol.value_at_margin, distance))


def small_control_array(u: np.ndarray) -> np.ndarray:
    """:func:`ddpg_envs.mujoco.shaping.small_control` over the last axis of ``u``."""
    return 1.0 - CONTROL_COST * np.mean(u * u, axis=-1)


def _linear_up_to(x: np.ndarray, full: float) -> np.ndarray:
    """``min(x / full, 1)``: ``clip(x / full, 0, 1)`` without the flat part below 0."""
    return np.minimum(x / full, 1.0)


# --- objectives ------------------------------------------------------------------------------
class Objective(abc.ABC):
    """A task's reward over feature arrays; see the module docstring.

    Subclasses list the coordinates their reward reads in :attr:`FEATURES` and implement
    :meth:`reward`; they override :meth:`planning_reward` where they need a surrogate and
    :meth:`fallen` where the task terminates.

    Args:
        model: the env's compiled model (feature addresses are resolved on it).
        task: the env's task.
    """

    #: The coordinates the reward reads, in the order :meth:`reward` expects: ``("qpos", joint)``
    #: (a joint position), ``("qvel", joint)`` (a joint velocity) or ``("site", site, axis)``
    #: (one world coordinate of a site).
    FEATURES: tuple[tuple, ...] = ()
    #: The world axes of the mocap body ``"target"`` that :meth:`bind` reads into
    #: :attr:`target`, for a task whose reward reads a target the planner cannot move.
    TARGET_AXES: tuple[int, ...] = ()

    def __init__(self, model: mujoco.MjModel, task: Task) -> None:
        if model.nq != model.nv:
            raise ValueError(
                f"{type(self).__name__}: the planner needs nq == nv (hinge and slide joints "
                f"only), the model has nq={model.nq}, nv={model.nv}"
            )
        self.model = model
        self.task = task
        self.n_features = len(self.FEATURES)
        rows = {"qpos": [], "qvel": []}
        cols = {"qpos": [], "qvel": []}
        self._sites = []
        for row, (kind, name, *axis) in enumerate(self.FEATURES):
            if kind == "site":
                self._sites.append((row, int(model.site(name).id), axis[0]))
            else:
                joint = model.joint(name)
                rows[kind].append(row)
                cols[kind].append(int((joint.qposadr if kind == "qpos" else joint.dofadr)[0]))
        self._qpos_rows, self._qvel_rows = (np.array(rows[k], dtype=int) for k in rows)
        self._qpos_cols, self._qvel_cols = (np.array(cols[k], dtype=int) for k in cols)
        self.needs_kinematics = bool(self._sites)
        # Offsets of qpos and qvel in a mjSTATE_FULLPHYSICS vector (time comes first).
        self.qpos_offset = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        self.qvel_offset = self.qpos_offset + model.nq
        if self.TARGET_AXES:
            self._mocap = int(model.body_mocapid[model.body("target").id])

    def bind(self, data: mujoco.MjData) -> None:
        """Reads the target's position, which the planner cannot change, from the state the
        plan starts from (for a task with :attr:`TARGET_AXES`)."""
        if self.TARGET_AXES:
            self.target = data.mocap_pos[self._mocap, list(self.TARGET_AXES)]

    @abc.abstractmethod
    def reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The task's step reward for features ``f`` (``(..., n_features)``) of the state after
        the step and the action ``u`` (``(..., nu)``, within bounds); shape ``(...)``."""

    def planning_reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The reward iLQG maximizes: :meth:`reward` unless :data:`SURROGATES` names a
        surrogate."""
        return self.reward(f, u)

    def fallen(self, f: np.ndarray) -> np.ndarray:
        """Whether the task terminates in the state with features ``f``; shape ``(...)``."""
        return np.zeros(f.shape[:-1], dtype=bool)

    # -- features of states ---------------------------------------------------------------------
    def features_of_states(self, states: np.ndarray, data: mujoco.MjData) -> np.ndarray:
        """Features of ``mjSTATE_FULLPHYSICS`` vectors ``states`` (``(..., nstate)``).

        Joint features are read off the arrays; site features need forward kinematics, one
        ``mj_kinematics`` per state on the scratch ``data``.
        """
        out = np.empty((*states.shape[:-1], self.n_features))
        out[..., self._qpos_rows] = states[..., self.qpos_offset + self._qpos_cols]
        out[..., self._qvel_rows] = states[..., self.qvel_offset + self._qvel_cols]
        if self._sites:
            flat_states = states.reshape(-1, states.shape[-1])
            flat_out = out.reshape(-1, self.n_features)
            qpos = flat_states[:, self.qpos_offset : self.qpos_offset + self.model.nq]
            model, site_xpos = self.model, data.site_xpos
            for n in range(flat_states.shape[0]):
                data.qpos[:] = qpos[n]
                mujoco.mj_kinematics(model, data)
                for row, site, axis in self._sites:
                    flat_out[n, row] = site_xpos[site, axis]
        return out

    def feature_jacobian(self, data: mujoco.MjData, out: np.ndarray, jacp: np.ndarray) -> None:
        """Writes into ``out`` (``(n_features, 2 nv)``) the derivative of the features with
        respect to ``(qpos, qvel)`` at the state in ``data`` (its kinematics up to date).
        ``jacp`` is a ``(3, nv)`` scratch array."""
        nv = self.model.nv
        out[:] = 0.0
        out[self._qpos_rows, self._qpos_cols] = 1.0
        out[self._qvel_rows, nv + self._qvel_cols] = 1.0
        if self._sites:
            mujoco.mj_comPos(self.model, data)  # mj_jacSite needs the dofs' com-based frames
            last_site = -1
            for row, site, axis in self._sites:
                if site != last_site:
                    mujoco.mj_jacSite(self.model, data, jacp, None, site)
                    last_site = site
                out[row, :nv] = jacp[axis]


# --- the tasks' objectives (their surrogates: SURROGATES) ------------------------------------
class CartpoleObjective(Objective):
    """Cart-pole (swing-up and balance, dense and sparse)."""

    FEATURES = (("qpos", "slider"), ("qpos", "hinge"), ("qvel", "hinge"))

    def _dense(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        x, theta, theta_dot = f[..., 0], f[..., 1], f[..., 2]
        upright = (np.cos(theta) + 1.0) / 2.0
        centered = (1.0 + tolerance_array(x, self.task._centered)) / 2.0
        small_velocity = (1.0 + tolerance_array(theta_dot, self.task._small_velocity)) / 2.0
        return upright * centered * small_control_array(u) * small_velocity

    def reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        if self.task.sparse:
            centered = tolerance_array(f[..., 0], self.task._sparse_centered)
            return centered * tolerance_array(np.cos(f[..., 1]), self.task._sparse_upright)
        return self._dense(f, u)

    def planning_reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        return self._dense(f, u)


class ReacherObjective(Objective):
    """Reacher (random and fixed target): the fingertip's distance to the target."""

    FEATURES = (("site", "fingertip", 0), ("site", "fingertip", 1))
    TARGET_AXES = (0, 1)

    def reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        distance = np.hypot(self.target[0] - f[..., 0], self.target[1] - f[..., 1])
        return tolerance_array(distance, self.task._near) * small_control_array(u)


class GripperObjective(Objective):
    """Gripper (fixed and random): grasp site x, z and the box's slide joints x, z."""

    FEATURES = (
        ("site", "grasp", 0),
        ("site", "grasp", 2),
        ("qpos", "object_x"),
        ("qpos", "object_z"),
    )
    TARGET_AXES = (0, 2)

    def __init__(self, model: mujoco.MjModel, task: Gripper) -> None:
        super().__init__(model, task)
        origin = model.body("object").pos
        self._box_origin = np.array([origin[0], origin[2]])

    def reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        target = self.target
        box_x = f[..., 2] + self._box_origin[0]
        box_z = f[..., 3] + self._box_origin[1]
        reach = tolerance_array(np.hypot(f[..., 0] - box_x, f[..., 1] - box_z), self.task._reach)
        place = tolerance_array(np.hypot(target[0] - box_x, target[1] - box_z), self.task._place)
        return small_control_array(u) * (reach + place) / 2.0


class CheetahObjective(Objective):
    """Cheetah and hard cheetah: the forward velocity."""

    FEATURES = (("qvel", "rootx"),)

    def reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        return tolerance_array(f[..., 0], self.task._run) * small_control_array(u)

    def planning_reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        return _linear_up_to(f[..., 0], self.task._run.lower) * small_control_array(u)


class WalkerObjective(Objective):
    """Walker: root height (rootz, relative to the model pose), pitch, forward velocity.

    :meth:`fallen` is the task's termination, used by the sampling planner, which scores a
    sample that falls with the penalty and nothing after it, exactly as the env does.
    """

    FEATURES = (("qpos", "rootz"), ("qpos", "rooty"), ("qvel", "rootx"))

    def __init__(self, model: mujoco.MjModel, task: Walker) -> None:
        super().__init__(model, task)
        self._z0 = float(model.body("torso").pos[2])

    def _walk(self, f: np.ndarray, u: np.ndarray, move: np.ndarray) -> np.ndarray:
        standing = tolerance_array(f[..., 0] + self._z0, self.task._standing)
        upright = (1.0 + np.cos(f[..., 1])) / 2.0
        stand = (3.0 * standing + upright) / 4.0
        return stand * (5.0 * move + 1.0) / 6.0 * small_control_array(u)

    def fallen(self, f: np.ndarray) -> np.ndarray:
        return (f[..., 0] + self._z0 < FALL_HEIGHT) | (np.abs(f[..., 1]) > FALL_PITCH)

    def reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        move = tolerance_array(f[..., 2], self.task._move)
        return self._walk(f, u, move) + np.where(self.fallen(f), FALL_PENALTY, 0.0)

    def planning_reward(self, f: np.ndarray, u: np.ndarray) -> np.ndarray:
        return self._walk(f, u, _linear_up_to(f[..., 2], self.task._move.lower))


#: The objective of each task class: one row per task family.
OBJECTIVES: dict[type[Task], type[Objective]] = {
    Cartpole: CartpoleObjective,
    Reacher: ReacherObjective,
    Gripper: GripperObjective,
    Cheetah: CheetahObjective,
    Walker: WalkerObjective,
}


def objective_for(model: mujoco.MjModel, task: Task) -> Objective:
    """The objective of ``task`` on ``model``; a clear error for a task without one."""
    for task_class, objective_class in OBJECTIVES.items():
        if isinstance(task, task_class):
            return objective_class(model, task)
    known = ", ".join(c.__name__ for c in OBJECTIVES)
    raise TypeError(f"no planning objective for task {type(task).__name__}; known: {known}")


# --- derivatives of the reward in feature space ----------------------------------------------
@functools.cache
def _stencil(d: int) -> np.ndarray:
    """Unit offsets of the central finite-difference gradient and Hessian in ``d`` dimensions:
    the centre, then ``+e_i, -e_i`` for each i, then ``(+-e_i +-e_j)`` for each pair i < j."""
    eye = np.eye(d)
    rows = [np.zeros(d)]
    for i in range(d):
        rows += [eye[i], -eye[i]]
    for i in range(d):
        for j in range(i + 1, d):
            rows += [eye[i] + eye[j], eye[i] - eye[j], -eye[i] + eye[j], -eye[i] - eye[j]]
    return np.array(rows)


def reward_derivatives(
    reward, f: np.ndarray, u: np.ndarray, step: float = 1e-4
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Value, gradient and Hessian of ``reward(f, u)`` in ``z = (f, u)`` at each of ``T`` knots.

    Central differences with a step of ``step * (1 + |z_i|)``, all ``1 + 2d^2`` points of all
    knots evaluated in one vectorized call of ``reward``.

    Args:
        reward: a vectorized ``(f, u) -> r`` such as :meth:`Objective.planning_reward`.
        f: ``(T, k)`` features; u: ``(T, m)`` actions.

    Returns:
        ``r`` ``(T,)``, ``grad`` ``(T, d)``, ``hess`` ``(T, d, d)`` with ``d = k + m``.
    """
    k = f.shape[1]
    z = np.concatenate((f, u), axis=1)
    t, d = z.shape
    h = step * (1.0 + np.abs(z))  # (T, d)
    points = z[None] + _stencil(d)[:, None, :] * h[None]  # (P, T, d)
    values = reward(points[..., :k], points[..., k:])  # (P, T)
    r0 = values[0]
    plus, minus = values[1 : 1 + 2 * d : 2], values[2 : 2 + 2 * d : 2]  # (d, T)
    grad = ((plus - minus) / (2.0 * h.T)).T
    hess = np.empty((t, d, d))
    diag = ((plus - 2.0 * r0 + minus) / (h.T * h.T)).T
    hess[:, np.arange(d), np.arange(d)] = diag
    pos = 1 + 2 * d
    for i in range(d):
        for j in range(i + 1, d):
            pp, pm, mp, mm = values[pos : pos + 4]
            pos += 4
            hij = (pp - pm - mp + mm) / (4.0 * h[:, i] * h[:, j])
            hess[:, i, j] = hess[:, j, i] = hij
    return r0, grad, hess
