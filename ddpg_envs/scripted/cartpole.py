"""Energy-pumping swing-up with LQR balance for the cart-pole tasks."""

from __future__ import annotations

import math

import numpy as np

from ddpg_envs.mujoco.cartpole import CartpoleEnv
from ddpg_envs.scripted.lqr import linearize, lqr_gain

GRAVITY = 9.81


class CartpoleSwingUpController:
    """Maps a cart-pole observation ``[x, cos, sin, xdot, thetadot]`` to an action in [-1, 1].

    Far from upright it pumps the pole's energy toward that of the upright pose (Astrom and
    Furuta, 2000) while a weak spring keeps the cart near the centre; within ``capture_angle``
    of upright, an LQR gain computed from MuJoCo's linearization of the env's own model holds it.

    Args:
        env: the (unwrapped) env whose model the controller is computed for.
        pump_gain: gain of the energy-pumping cart acceleration.
        capture_angle: radians from upright below which the LQR takes over.
    """

    def __init__(
        self, env: CartpoleEnv, pump_gain: float = 20.0, capture_angle: float = 0.8
    ) -> None:
        model = env.physics.model
        pole = model.body("pole")
        cart = model.body("cart")
        self.pole_mass = float(pole.mass[0])
        self.pole_com = float(np.linalg.norm(pole.ipos))
        # inertia about the hinge (y axis) = about the centre of mass + parallel-axis term
        self.pole_inertia = float(pole.inertia[1]) + self.pole_mass * self.pole_com**2
        self.total_mass = self.pole_mass + float(cart.mass[0])
        self.gear = float(model.actuator_gear[0, 0])
        self.pump_gain = pump_gain
        self.capture_angle = capture_angle
        a, b = linearize(env.physics, np.zeros(model.nq), np.zeros(model.nu), env.n_substeps)
        # state order (x, theta, xdot, thetadot); keep the pole upright first, the cart second
        self.gain = lqr_gain(a, b, q=np.diag([1.0, 10.0, 0.1, 0.1]), r=np.array([[1.0]]))[0]

    def energy(self, cos_angle: float, angular_velocity: float) -> float:
        """The pole's energy relative to resting upright (0 upright, negative below)."""
        kinetic = 0.5 * self.pole_inertia * angular_velocity**2
        return kinetic + self.pole_mass * GRAVITY * self.pole_com * (cos_angle - 1.0)

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        x, cos_angle, sin_angle, x_dot, angular_velocity = (float(v) for v in observation)
        angle = math.atan2(sin_angle, cos_angle)
        if abs(angle) < self.capture_angle:
            state = np.array([x, angle, x_dot, angular_velocity])
            return np.clip(-self.gain @ state, -1.0, 1.0).astype(np.float32).reshape(1)
        # dE/dt = -m l a cos(theta) thetadot, so this acceleration raises E toward 0.
        deficit = -self.energy(cos_angle, angular_velocity)
        direction = math.copysign(1.0, angular_velocity * cos_angle) if angular_velocity else 1.0
        acceleration = -self.pump_gain * deficit * direction - 1.0 * x - 1.0 * x_dot
        force = self.total_mass * acceleration
        return np.array([np.clip(force / self.gear, -1.0, 1.0)], dtype=np.float32)
