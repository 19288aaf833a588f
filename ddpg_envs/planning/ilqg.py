"""Receding-horizon iLQG on the true dynamics (Tassa, Erez and Todorov, IROS 2012; Tassa,
Mansard and Todorov, ICRA 2014), after the iLQG planner of MuJoCo MPC.

One :meth:`ILQGPlanner.act` call plans from the env's exact state and returns the first action
of the plan:

1. **Warm start**: the previous plan shifted by one control step (the last action repeated);
   a new episode starts from zeros and gets ``warmup_iterations`` iterations instead of
   ``iterations``.
2. **Nominal rollout** of the plan on the true model (:meth:`Simulation.rollout`).
3. **Derivatives**: dynamics Jacobians of every control step from ``mjd_transitionFD``
   (chained over the physics substeps, on an implicit-fast copy of an RK4 model); the reward's
   gradient and Hessian in the task's feature space by central differences
   (:func:`~ddpg_envs.planning.objectives.reward_derivatives`), mapped to the state through the
   feature Jacobian. The reward of step t reads the state *after* the step, so it is chained
   through that step's dynamics. ``convexify`` projects the cost's Hessian in feature space
   onto the positive semi-definite cone, per knot: the tasks' rewards are products of bumps,
   whose curvature is mostly of the wrong sign for a minimizer.
4. **Backward pass** (Riccati recursion) with Levenberg-Marquardt regularization ``mu`` on
   ``Q_uu`` (MJPC's default), and the control limits enforced by a box-constrained QP per knot
   (``mju_boxQP``, Tassa et al. 2014): clamped controls get no feedback. A knot whose ``Q_uu`` is
   not positive definite raises ``mu`` and restarts the pass.
5. **Line search** over ``line_search_steps`` (largest first): the plan
   ``u_t = clip(u_t + alpha k_t + K_t (x_t - x_t^nominal))`` is rolled out with its feedback,
   and the first step size that lowers the cost is taken. Success lowers ``mu``, failure raises
   it (Tassa's schedule).

The objective is the task's ``planning_reward`` summed over the horizon (the task's reward, or
a documented surrogate where the reward has no gradient): no discount and no terminal value.
"""

from __future__ import annotations

import numpy as np

from ddpg_envs.mujoco import mujoco
from ddpg_envs.planning.objectives import Objective, reward_derivatives
from ddpg_envs.planning.simulation import STATE_SPEC, Planner, Simulation

#: Tassa et al.'s line search: 10^linspace(0, -3, 11).
DEFAULT_LINE_SEARCH = tuple(float(a) for a in 10.0 ** np.linspace(0.0, -3.0, 11))


class ILQGPlanner(Planner):
    """Receding-horizon iLQG; see the module docstring.

    Args:
        simulation: the env's model copies and rollout pool.
        objective: the task's reward over planner states.
        horizon: planning horizon in control steps.
        iterations: iLQG iterations per control step (after the first of an episode).
        warmup_iterations: iterations on the first control step of an episode (plan from zeros).
        line_search_steps: step sizes tried, largest first.
        mu_init, mu_min, mu_max, mu_factor: Levenberg-Marquardt regularization of ``Q_uu``:
            its start, floor, ceiling and growth factor (Tassa et al.: 1, 1e-6, 1e10, 1.6).
        convexify: project the cost's feature-space Hessian onto the PSD cone, per knot.
        fd_step: relative finite-difference step of the reward's derivatives.
        converged: an iteration whose predicted cost reduction is below this fraction of the
            cost stops there (the plan is at a local optimum; raising ``mu`` would only slow
            the next step's adaptation).
    """

    def __init__(
        self,
        simulation: Simulation,
        objective: Objective,
        horizon: int,
        iterations: int = 1,
        warmup_iterations: int = 20,
        line_search_steps: tuple[float, ...] = DEFAULT_LINE_SEARCH,
        mu_init: float = 1.0,
        mu_min: float = 1e-6,
        mu_max: float = 1e10,
        mu_factor: float = 1.6,
        convexify: bool = True,
        fd_step: float = 1e-4,
        converged: float = 1e-9,
    ) -> None:
        super().__init__(simulation, objective, horizon, iterations, warmup_iterations)
        if not line_search_steps or any(not 0 < a <= 1 for a in line_search_steps):
            raise ValueError(
                f"ILQGPlanner: line_search_steps must be in (0, 1], got {line_search_steps}"
            )
        if not 0 < mu_min <= mu_init <= mu_max or mu_factor <= 1:
            raise ValueError(
                "ILQGPlanner: need 0 < mu_min <= mu_init <= mu_max and mu_factor > 1, got "
                f"{mu_min}, {mu_init}, {mu_max}, {mu_factor}"
            )
        self.line_search_steps = tuple(sorted(line_search_steps, reverse=True))
        self.mu_init, self.mu_min, self.mu_max, self.mu_factor = mu_init, mu_min, mu_max, mu_factor
        self.convexify = convexify
        self.fd_step = fd_step
        self.converged = converged

        self.plan_length = self.horizon
        self.n = (
            2 * simulation.model.nv
        )  # tangent state (qpos, qvel): the objective checks nq == nv
        self._x = slice(objective.qpos_offset, objective.qpos_offset + self.n)
        self._jacp = np.zeros((3, simulation.model.nv))
        self.reset()

    def reset(self, seed: int | None = None) -> None:
        """Forgets the plan: the next :meth:`act` starts a new episode. iLQG is
        deterministic, so ``seed`` (accepted for a common interface) changes nothing."""
        super().reset()
        self.mu = self.mu_init
        self._mu_rate = 1.0
        self._previous_k: np.ndarray | None = None

    # -- the MPC step -------------------------------------------------------------------------
    def _shift(self, plan: np.ndarray) -> np.ndarray:
        return np.concatenate((plan[1:], plan[-1:]))  # the last action repeated

    def _first_action(self) -> np.ndarray:
        return self.plan[0].copy()

    def _iterate(self, state0: np.ndarray) -> None:
        plan = self.plan
        substeps = self.sim.rollout(state0[None], plan[None], every_substep=True)[0]
        n_sub = self.sim.n_substeps
        states = substeps[n_sub - 1 :: n_sub]  # after each control step, (T, nstate)
        before = np.concatenate((state0[None], substeps[:-1]))  # before each physics step
        features = self.objective.features_of_states(states, self._scratch)
        cost = -float(np.sum(self.objective.planning_reward(features, plan)))

        derivatives = self._derivatives(before, states, features, plan)
        while (gains := self._backward_pass(plan, *derivatives)) is None:
            if not self._raise_mu():
                return  # regularization at its ceiling: keep the plan
        k, big_k, dv1, dv2 = gains
        if -(dv1 + dv2) <= self.converged * (1.0 + abs(cost)):
            return  # converged: the model predicts no improvement, so leave mu alone
        nominal_x = np.concatenate((state0[None, self._x], states[:-1, self._x]))
        for alpha in self.line_search_steps:
            new_plan, new_cost = self._feedback_rollout(state0, plan, nominal_x, alpha, k, big_k)
            # Tassa et al. accept any actual reduction: z = actual / expected > 0.
            if new_cost < cost:
                self.plan = new_plan
                self._lower_mu()
                return
        self._raise_mu()

    # -- derivatives --------------------------------------------------------------------------
    def _derivatives(self, before, states, features, plan):
        """Jacobians of each control step and the cost's derivatives in ``(x_t, u_t)``."""
        t_len, n, m, n_sub = self.horizon, self.n, self.nu, self.sim.n_substeps
        a = np.empty((t_len, n, n))
        b = np.empty((t_len, n, m))
        fjac = np.empty((t_len, self.objective.n_features, n))
        scratch, model = self._scratch, self.sim.model
        for t in range(t_len):
            self.sim.step_jacobians(before[t * n_sub : (t + 1) * n_sub], plan[t], a[t], b[t])
            if self.objective.needs_kinematics:
                mujoco.mj_setState(model, scratch, states[t], STATE_SPEC)
                mujoco.mj_kinematics(model, scratch)
            self.objective.feature_jacobian(scratch, fjac[t], self._jacp)

        _, grad, hess = reward_derivatives(
            self.objective.planning_reward, features, plan, self.fd_step
        )
        grad, hess = -grad, -hess  # cost = -reward
        if self.convexify:
            eigenvalues, vectors = np.linalg.eigh(hess)
            hess = np.einsum("tij,tj,tkj->tik", vectors, np.maximum(eigenvalues, 0.0), vectors)
        k = self.objective.n_features
        g_f, g_u = grad[:, :k], grad[:, k:]
        h_ff, h_fu, h_uu = hess[:, :k, :k], hess[:, :k, k:], hess[:, k:, k:]
        # Cost terms in the state after the step, then chained through x' = A x + B u.
        c_x = np.einsum("tfi,tf->ti", fjac, g_f)
        c_xx = np.einsum("tfi,tfg,tgj->tij", fjac, h_ff, fjac)
        c_xu = np.einsum("tfi,tfu->tiu", fjac, h_fu)
        l_x = np.einsum("tji,tj->ti", a, c_x)
        l_u = np.einsum("tju,tj->tu", b, c_x) + g_u
        l_xx = np.einsum("tki,tkl,tlj->tij", a, c_xx, a)
        bt_cxx = np.einsum("tku,tkl->tul", b, c_xx)
        cux_a = np.einsum("tku,tkj->tuj", c_xu, a)
        l_ux = np.einsum("tul,tlj->tuj", bt_cxx, a) + cux_a
        cux_b = np.einsum("tku,tkv->tuv", c_xu, b)
        l_uu = np.einsum("tul,tlv->tuv", bt_cxx, b) + cux_b + cux_b.transpose(0, 2, 1) + h_uu
        return a, b, l_x, l_u, l_xx, l_ux, l_uu

    # -- backward pass ------------------------------------------------------------------------
    def _backward_pass(self, plan, a, b, l_x, l_u, l_xx, l_ux, l_uu):
        """Riccati recursion with box-constrained controls; ``None`` if a ``Q_uu`` is not PD."""
        t_len, n, m = self.horizon, self.n, self.nu
        k = np.zeros((t_len, m))
        big_k = np.zeros((t_len, m, n))
        v_x = np.zeros(n)
        v_xx = np.zeros((n, n))
        dv1 = dv2 = 0.0
        low, high = self.sim.ctrl_low, self.sim.ctrl_high
        reg = self.mu * np.eye(m)
        res = np.zeros(m)
        chol = np.zeros((m, m + 7))
        index = np.zeros(m, dtype=np.int32)
        for t in range(t_len - 1, -1, -1):
            at, bt = a[t], b[t]
            vxx_a = v_xx @ at
            q_x = l_x[t] + at.T @ v_x
            q_u = l_u[t] + bt.T @ v_x
            q_xx = l_xx[t] + at.T @ vxx_a
            q_ux = l_ux[t] + bt.T @ vxx_a
            q_uu = l_uu[t] + bt.T @ v_xx @ bt
            q_uu = 0.5 * (q_uu + q_uu.T)
            h = np.ascontiguousarray(q_uu + reg)
            res[:] = self._previous_k[t] if self._previous_k is not None else 0.0
            n_free = mujoco.mju_boxQP(res, chol, index, h, q_u, low - plan[t], high - plan[t])
            if n_free < 0:
                return None
            k[t] = res
            kt, kk = k[t], big_k[t]
            if n_free > 0:
                free = index[:n_free]
                kk[free] = -np.linalg.solve(h[np.ix_(free, free)], q_ux[free])
            # Cost-to-go with the unregularized Q (Tassa et al. 2012, eq. 11).
            quu_k = q_uu @ kt
            dv1 += float(kt @ q_u)
            dv2 += 0.5 * float(kt @ quu_k)
            v_x = q_x + kk.T @ (quu_k + q_u) + q_ux.T @ kt
            v_xx = q_xx + kk.T @ q_uu @ kk + kk.T @ q_ux + q_ux.T @ kk
            v_xx = 0.5 * (v_xx + v_xx.T)
        self._previous_k = k
        return k, big_k, dv1, dv2

    # -- line search --------------------------------------------------------------------------
    def _feedback_rollout(self, state0, plan, nominal_x, alpha, k, big_k):
        """Rolls out the updated plan with its feedback; returns its actions and cost."""
        sim = self.sim
        model, data = sim.model, sim.data
        mujoco.mj_setState(model, data, state0, STATE_SPEC)
        data.warning.number[:] = 0  # _diverged reads the counts of this rollout only
        actions = np.empty_like(plan)
        states = np.empty((self.horizon, sim.nstate))
        for t in range(self.horizon):
            dx = np.concatenate((data.qpos, data.qvel)) - nominal_x[t]
            u = np.clip(plan[t] + alpha * k[t] + big_k[t] @ dx, sim.ctrl_low, sim.ctrl_high)
            actions[t] = u
            data.ctrl[:] = u
            mujoco.mj_step(model, data, sim.n_substeps)
            mujoco.mj_getState(model, data, states[t], STATE_SPEC)
        if not np.all(np.isfinite(states[:, self._x])) or _diverged(data):
            return actions, float("inf")
        features = self.objective.features_of_states(states, self._scratch)
        return actions, -float(np.sum(self.objective.planning_reward(features, actions)))

    # -- regularization schedule (Tassa et al. 2012) ------------------------------------------
    def _raise_mu(self) -> bool:
        self._mu_rate = max(self._mu_rate * self.mu_factor, self.mu_factor)
        self.mu = max(self.mu * self._mu_rate, self.mu_min)
        if self.mu > self.mu_max:
            self.mu = self.mu_max
            return False
        return True

    def _lower_mu(self) -> None:
        self._mu_rate = min(self._mu_rate / self.mu_factor, 1.0 / self.mu_factor)
        self.mu = max(self.mu * self._mu_rate, self.mu_min)


_DIVERGED = tuple(getattr(mujoco.mjtWarning, f"mjWARN_BAD{x}") for x in ("QACC", "QPOS", "QVEL"))


def _diverged(data: mujoco.MjData) -> bool:
    return any(data.warning[w].number for w in _DIVERGED)
