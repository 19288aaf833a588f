"""Open-loop sinusoidal gaits for the planar cheetah tasks."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ddpg_envs.mujoco.cheetah import CONTROL_TIMESTEP


@dataclass(frozen=True)
class CheetahGait:
    """Every leg joint driven by ``amplitude * sin(2 pi frequency t + phase_j)``.

    The front leg runs half a cycle behind the back leg (a bound); ``phases`` are the shin and
    foot phases relative to their thigh, back leg first. The presets below were found by a
    random search over 800 gaits of 3 s on each model (the best distance covered); they are
    evidence that the model can be driven forward, not good runners.

    Call :meth:`reset` at the start of each episode: the gait keeps its own clock.
    """

    frequency: float  # Hz
    phases: tuple[float, float, float, float]  # rad: bshin, bfoot, fshin, ffoot vs. their thigh
    amplitude: float  # fraction of full torque

    def actions(self, steps: int) -> np.ndarray:
        """The gait's first ``steps`` actions, ``(steps, 6)`` float32."""
        b_shin, b_foot, f_shin, f_foot = self.phases
        offsets = np.array([0.0, b_shin, b_foot, math.pi, math.pi + f_shin, math.pi + f_foot])
        t = np.arange(steps)[:, None] * CONTROL_TIMESTEP
        phase = 2 * math.pi * self.frequency * t + offsets
        return (self.amplitude * np.sin(phase)).astype(np.float32)


#: For ``Cheetah-v0``: about 2 m/s (the distance varies with the start state, 6-21 m in 10 s).
STIFF_GAIT = CheetahGait(3.047, (2.15, 0.49, 0.10, 0.11), 0.922)
#: For ``HardCheetah-v0``: about 1.1 m/s (11-12 m in 10 s).
HARD_GAIT = CheetahGait(2.467, (2.99, 1.73, -1.20, -1.45), 0.904)
