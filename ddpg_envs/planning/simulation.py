"""The planners' copies of an env's simulator (rollouts of the true model, and the model that
finite-difference Jacobians are taken on), and the receding-horizon loop both planners share.

The planner never touches the env's own ``MjModel`` or ``MjData``: it copies the model once and
reads the env's state (``mjSTATE_FULLPHYSICS``: time, positions, velocities, activations and
mocap poses, so a reacher's target comes with it) at every control step.
"""

from __future__ import annotations

import copy
import time

import numpy as np
from mujoco import rollout as mj_rollout

from ddpg_envs.mujoco import mujoco

STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS


class Simulation:
    """One env's model, copied, with what both planners need.

    Args:
        model: the env's compiled model (copied; later changes to it are not seen).
        n_substeps: physics steps per control step (the env's ``n_substeps``).
        nthread: threads of the :mod:`mujoco.rollout` pool (0 runs rollouts on the calling
            thread). The pool releases the GIL while it steps.

    Attributes:
        model: the true model, used for every rollout the planners score.
        derivative_model: the model ``mjd_transitionFD`` runs on: the true model, or an
            implicit-fast copy of it when the task integrates with RK4, which
            ``mjd_transitionFD`` does not support (what MJPC does too).
    """

    def __init__(self, model: mujoco.MjModel, n_substeps: int, nthread: int = 0) -> None:
        if n_substeps < 1:
            raise ValueError(f"n_substeps must be at least 1, got {n_substeps}")
        if nthread < 0:
            raise ValueError(f"nthread must be non-negative, got {nthread}")
        self.model = copy.deepcopy(model)
        self.n_substeps = int(n_substeps)
        self.data = mujoco.MjData(self.model)
        self.derivative_model = self.model
        if self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            self.derivative_model = copy.deepcopy(self.model)
            self.derivative_model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        self.derivative_data = mujoco.MjData(self.derivative_model)
        self.nstate = mujoco.mj_stateSize(self.model, STATE_SPEC)
        self.nthread = int(nthread)
        self._pool = mj_rollout.Rollout(nthread=self.nthread)
        self._pool_data = [mujoco.MjData(self.model) for _ in range(max(1, self.nthread))]
        self.ctrl_low = self.model.actuator_ctrlrange[:, 0].copy()
        self.ctrl_high = self.model.actuator_ctrlrange[:, 1].copy()
        self.control_timestep = self.model.opt.timestep * self.n_substeps

    def close(self) -> None:
        """Stops the rollout threads."""
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def get_state(self, data: mujoco.MjData) -> np.ndarray:
        state = np.empty(self.nstate)
        mujoco.mj_getState(self.model, data, state, STATE_SPEC)
        return state

    def rollout(
        self, initial_states: np.ndarray, controls: np.ndarray, every_substep: bool = False
    ) -> np.ndarray:
        """Open-loop rollouts of the true model, in one call into the C thread pool.

        Args:
            initial_states: ``(B, nstate)`` full-physics states.
            controls: ``(B, T, nu)`` controls per **control** step (held for ``n_substeps``).
            every_substep: return the state after every physics step instead of after every
                control step.

        Returns:
            ``(B, T, nstate)`` (or ``(B, T * n_substeps, nstate)``) states after each step.
        """
        if self._pool is None:
            raise RuntimeError("Simulation.rollout called after close()")
        n_sub = self.n_substeps
        controls = np.ascontiguousarray(np.repeat(controls, n_sub, axis=1))
        states, _ = self._pool.rollout(self.model, self._pool_data, initial_states, controls)
        return states if every_substep else states[:, n_sub - 1 :: n_sub]

    def step_jacobians(
        self, substep_states: np.ndarray, control: np.ndarray, a: np.ndarray, b: np.ndarray
    ) -> None:
        """Jacobians of one control step, ``x' = f(x, u)`` with ``u`` held for every substep.

        ``mjd_transitionFD`` gives ``A_s, B_s`` of each physics step at its start state; the
        control step's are their chain ``A = A_n ... A_1`` and ``B = sum_s A_n .. A_{s+1} B_s``.

        Args:
            substep_states: ``(n_substeps, nstate)``, the state before each physics step.
            control: ``(nu,)``.
            a, b: outputs, ``(2 nv, 2 nv)`` and ``(2 nv, nu)``.
        """
        model, data = self.derivative_model, self.derivative_data
        data.ctrl[:] = control
        a_s, b_s = np.empty_like(a), np.empty_like(b)
        for s in range(self.n_substeps):
            mujoco.mj_setState(model, data, substep_states[s], STATE_SPEC)
            mujoco.mjd_transitionFD(model, data, 1e-6, False, a_s, b_s, None, None)
            if s == 0:
                a[:], b[:] = a_s, b_s
            else:
                b[:] = a_s @ b + b_s
                a[:] = a_s @ a


class Planner:
    """What both planners share: validation, the warm-started MPC step and its timing.

    A subclass sets ``plan_length`` and plans :attr:`plan`, ``(plan_length, nu)``, which
    ``_shift(plan)`` moves on by one control step, ``_iterate(state0)`` improves and
    ``_first_action()`` reads the action to take from.
    """

    def __init__(
        self,
        simulation: Simulation,
        objective,
        horizon: int,
        iterations: int,
        warmup_iterations: int,
    ) -> None:
        name = type(self).__name__
        if horizon < 2:
            raise ValueError(f"{name}: horizon must be at least 2 control steps, got {horizon}")
        if iterations < 1 or warmup_iterations < 1:
            raise ValueError(
                f"{name}: iterations and warmup_iterations must be at least 1, got "
                f"{iterations} and {warmup_iterations}"
            )
        self.sim = simulation
        self.objective = objective
        self.horizon = int(horizon)
        self.iterations = int(iterations)
        self.warmup_iterations = int(warmup_iterations)
        self.nu = simulation.model.nu
        self._scratch = mujoco.MjData(simulation.model)

    def reset(self, seed: int | None = None) -> None:
        """Forgets the plan: the next :meth:`act` starts a new episode."""
        self.plan: np.ndarray | None = None
        self.last_plan_seconds = 0.0  # wall-clock time of the last act()
        self.last_plan_cpu_seconds = 0.0  # and the process's CPU time in it

    def act(self, data: mujoco.MjData) -> np.ndarray:
        """Plans from the state in ``data`` (the env's) and returns the plan's first action.

        A new episode plans from zeros with ``warmup_iterations``; a later step starts from the
        previous plan shifted by one control step, with ``iterations``.
        """
        start, cpu_start = time.perf_counter(), time.process_time()
        state0 = self.sim.get_state(data)
        self.objective.bind(data)
        if self.plan is None:
            self.plan = np.zeros((self.plan_length, self.nu))
            iterations = self.warmup_iterations
        else:
            self.plan = self._shift(self.plan)
            iterations = self.iterations
        for _ in range(iterations):
            self._iterate(state0)
        self.last_plan_seconds = time.perf_counter() - start
        self.last_plan_cpu_seconds = time.process_time() - cpu_start
        return self._first_action()
