"""Receding-horizon predictive sampling on the true dynamics (Howell et al., 2022, "Predictive
Sampling: Real-time Behaviour Synthesis with MuJoCo"; MJPC's sampling planner).

The plan is a spline of ``n_knots`` control knots spread over the horizon. Each
:meth:`SamplingPlanner.act` call

1. shifts the plan by one control step (re-sampling the spline at the shifted knot times; the
   part beyond the old horizon holds the last knot),
2. draws ``n_samples - 1`` candidates around it, each knot plus Gaussian noise of
   ``noise_scale`` times the half-range of each actuator, clipped to the limits (the nominal
   plan is always one of the candidates, so the predicted return never decreases),
3. rolls all of them out on the true model in one call into ``mujoco.rollout``'s thread pool
   (the GIL is released while it steps),
4. scores each by the task's **exact** reward summed over the horizon, with the task's
   termination: a candidate that falls gets the fall penalty and nothing after it, as in the
   env,
5. keeps the best, and returns its first action.

Sampling needs no derivatives, so it is the planner for the tasks whose motion is made of
contacts (the gripper's grasp, the cheetah's and walker's feet): there finite-difference
Jacobians of a step say little about the next one, and iLQG, measured, does worse
(``BENCHMARKS.md``).
"""

from __future__ import annotations

import numpy as np

from ddpg_envs.planning.objectives import Objective
from ddpg_envs.planning.simulation import Planner, Simulation

INTERPOLATIONS = ("zero", "linear")


class SamplingPlanner(Planner):
    """Predictive sampling; see the module docstring.

    Args:
        simulation: the env's model copies and rollout pool.
        objective: the task's reward over planner states.
        horizon: planning horizon in control steps.
        n_samples: candidates per control step, the nominal plan included.
        n_knots: spline knots over the horizon (at least 2).
        noise_scale: standard deviation of the knot noise, as a fraction of each actuator's
            half-range.
        interpolation: ``"zero"`` (hold each knot) or ``"linear"``.
        iterations: sampling rounds per control step, each around the previous round's best.
        warmup_iterations: sampling rounds on the first control step of an episode.
        seed: seed of the planner's own noise generator (episodes are reproducible).
    """

    def __init__(
        self,
        simulation: Simulation,
        objective: Objective,
        horizon: int,
        n_samples: int = 32,
        n_knots: int = 4,
        noise_scale: float = 0.2,
        interpolation: str = "linear",
        iterations: int = 1,
        warmup_iterations: int = 10,
        seed: int = 0,
    ) -> None:
        super().__init__(simulation, objective, horizon, iterations, warmup_iterations)
        if n_samples < 2:
            raise ValueError(f"SamplingPlanner: n_samples must be at least 2, got {n_samples}")
        if not 2 <= n_knots <= horizon:
            raise ValueError(
                f"SamplingPlanner: n_knots must be in [2, horizon={horizon}], got {n_knots}"
            )
        if not noise_scale > 0:
            raise ValueError(f"SamplingPlanner: noise_scale must be positive, got {noise_scale}")
        if interpolation not in INTERPOLATIONS:
            raise ValueError(
                f"SamplingPlanner: interpolation must be one of {INTERPOLATIONS}, got "
                f"{interpolation!r}"
            )
        self.n_samples = int(n_samples)
        self.plan_length = self.n_knots = int(n_knots)
        self.noise_scale = float(noise_scale)
        self.interpolation = interpolation
        self.seed = seed
        self._half_range = (simulation.ctrl_high - simulation.ctrl_low) / 2.0
        # Knot times in control steps; the controls of step t are the spline at time t.
        knot_times = np.linspace(0.0, self.horizon - 1, self.n_knots)
        self._weights = _interpolation_matrix(
            knot_times, np.arange(self.horizon, dtype=float), interpolation
        )
        self._shift_weights = _interpolation_matrix(knot_times, knot_times + 1.0, interpolation)
        self.reset()

    def reset(self, seed: int | None = None) -> None:
        """Forgets the plan (:attr:`plan`, the spline's knots): the next :meth:`act` starts a
        new episode.

        Args:
            seed: the episode's seed; the noise stream is ``default_rng([self.seed, seed])``,
                so an episode replays exactly. ``None`` continues the current stream.
        """
        super().reset()
        if seed is not None or not hasattr(self, "_rng"):
            self._rng = np.random.default_rng([self.seed, 0 if seed is None else seed])

    def _shift(self, plan: np.ndarray) -> np.ndarray:
        return self._shift_weights @ plan

    def _first_action(self) -> np.ndarray:
        return np.clip(self._weights[0] @ self.plan, self.sim.ctrl_low, self.sim.ctrl_high)

    def _iterate(self, state0: np.ndarray) -> None:
        knots = self.plan
        noise = self._rng.standard_normal((self.n_samples - 1, self.n_knots, self.nu))
        candidates = np.concatenate(
            (knots[None], knots[None] + self.noise_scale * self._half_range * noise)
        )
        candidates = np.clip(candidates, self.sim.ctrl_low, self.sim.ctrl_high)
        controls = np.einsum("tk,skm->stm", self._weights, candidates)
        initial = np.broadcast_to(state0, (self.n_samples, state0.size))
        states = self.sim.rollout(np.ascontiguousarray(initial), controls)
        returns = self.returns(states, controls)
        self.plan = candidates[int(np.argmax(returns))]

    def returns(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """Each candidate's summed exact reward up to and including the step that ends it."""
        objective = self.objective
        features = objective.features_of_states(states, self._scratch)
        rewards = objective.reward(features, controls)  # (S, T)
        ended = objective.fallen(features)
        # A step after the one that terminated the episode earns nothing.
        after_end = np.cumsum(ended, axis=1) - ended > 0
        rewards = np.where(after_end, 0.0, rewards)
        # A diverged rollout (MuJoCo resets such a state) must never be chosen.
        finite = np.all(np.isfinite(states), axis=(1, 2))
        return np.where(finite, rewards.sum(axis=1), -np.inf)


def _interpolation_matrix(knot_times: np.ndarray, times: np.ndarray, kind: str) -> np.ndarray:
    """``W`` with ``W @ knots`` = the spline at ``times`` (held constant past the last knot)."""
    n = knot_times.size
    times = np.clip(times, knot_times[0], knot_times[-1])
    weights = np.zeros((times.size, n))
    right = np.clip(np.searchsorted(knot_times, times, side="right"), 1, n - 1)
    left = right - 1
    if kind == "zero":
        weights[np.arange(times.size), np.where(times >= knot_times[-1], n - 1, left)] = 1.0
        return weights
    span = knot_times[right] - knot_times[left]
    w_right = (times - knot_times[left]) / span
    weights[np.arange(times.size), left] = 1.0 - w_right
    weights[np.arange(times.size), right] += w_right
    return weights
