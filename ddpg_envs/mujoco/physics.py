"""A thin wrapper over one MuJoCo model and its data: loading, stepping, named state getters.

This layer knows nothing of tasks, rewards or agents (dm_control's split): a task reads the
state through it and sets the start state through it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ddpg_envs.mujoco import mujoco

ASSETS = Path(__file__).parent / "assets"

# Warnings that mean the integration blew up. MuJoCo answers them by resetting the state to
# the model's reference pose, so without this check an agent would silently see a teleport.
_DIVERGENCE_WARNINGS = {
    int(mujoco.mjtWarning.mjWARN_BADQPOS): "NaN, Inf or huge value in qpos",
    int(mujoco.mjtWarning.mjWARN_BADQVEL): "NaN, Inf or huge value in qvel",
    int(mujoco.mjtWarning.mjWARN_BADQACC): "NaN, Inf or huge value in qacc",
}


class Physics:
    """One ``MjModel`` and its ``MjData``.

    Args:
        model: a compiled model; see :meth:`from_asset` for models shipped with this package.
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self._warning_counts = self.data.warning.number  # a live view, read every step

    def __setstate__(self, state: dict[str, Any]) -> None:
        # A copy's MjData is new: view its warning counters, not a copy of the original's.
        self.__dict__.update(state)
        self._warning_counts = self.data.warning.number

    @classmethod
    def from_asset(cls, filename: str) -> Physics:
        """Loads ``ddpg_envs/mujoco/assets/<filename>``."""
        return cls(mujoco.MjModel.from_xml_path(str(ASSETS / filename)))

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def reset(self) -> None:
        """Restores the model's reference state (also clears warning counters)."""
        mujoco.mj_resetData(self.model, self.data)

    def forward(self) -> None:
        """Recomputes derived quantities (positions, sensors) after the state was set by hand."""
        mujoco.mj_forward(self.model, self.data)

    def kinematics(self, velocities: bool = False) -> None:
        """Recomputes body and site poses from ``qpos`` (and, with ``velocities``, the bodies'
        spatial velocities ``cvel``) without the cost of a full :meth:`forward`."""
        mujoco.mj_kinematics(self.model, self.data)
        if velocities:
            mujoco.mj_comPos(self.model, self.data)
            mujoco.mj_comVel(self.model, self.data)

    def step(self, n_substeps: int) -> None:
        """Advances the simulation by ``n_substeps`` physics steps with the current controls."""
        mujoco.mj_step(self.model, self.data, n_substeps)

    def divergence(self) -> str | None:
        """A description of the instability when the simulation blew up, else ``None``."""
        counts = self._warning_counts
        for index, message in _DIVERGENCE_WARNINGS.items():
            if counts[index]:
                return f"{message} at t={self.data.time:.3f}s: the simulation is unstable"
        return None

    # Named access, resolved once by the tasks at construction (name look-ups cost a few µs).
    def joint_qpos_address(self, joint: str) -> int:
        return int(self.model.joint(joint).qposadr[0])

    def joint_dof_address(self, joint: str) -> int:
        return int(self.model.joint(joint).dofadr[0])

    def body_id(self, body: str) -> int:
        return int(self.model.body(body).id)

    def site_id(self, site: str) -> int:
        return int(self.model.site(site).id)

    def set_state(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Sets positions and velocities and recomputes the derived quantities."""
        self.data.qpos[:] = qpos
        self.data.qvel[:] = qvel
        self.forward()
