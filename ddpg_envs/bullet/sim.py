"""A thin owner of one PyBullet physics server, in the role of panda-gym's ``PyBullet`` class.

Each env owns exactly one :class:`BulletSim`, connected in ``DIRECT`` mode (no GUI, no shared
memory), so that any number of envs coexist in one process and never step each other's world.

Why not ``pybullet_utils.bullet_client.BulletClient`` itself: its ``__getattr__`` builds a
``functools.partial`` on every call, about a microsecond each, and an env step makes a dozen calls;
and a ``copy.deepcopy`` of a ``BulletClient`` copies the client id, so the copy's ``__del__``
disconnects the original's server. Here the hot path calls the :mod:`pybullet` functions directly
with ``physicsClientId``, and copying or pickling a :class:`BulletSim` makes a *new* connection
with the same settings and an empty world (the owner rebuilds its scene, see ``JengaEnv``).
"""

from __future__ import annotations

import contextlib
import functools
import os
import re
import tempfile
import zlib

import pybullet as p
import pybullet_data

GRAVITY = -9.81  # m/s^2 along world z


_MESH_FILE = re.compile(r'filename="(?:package://)?([^"]+)"')
VISUALS = ("full", "coarse", "none")


@functools.cache
def _variant_text(file_name: str, visuals: str) -> tuple[str, str]:
    """The file name and text of :func:`urdf_variant` (computed once per process)."""
    source = os.path.join(pybullet_data.getDataPath(), file_name)
    with open(source) as f:
        text = f.read()
    if visuals == "none":
        text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.DOTALL)
    else:
        text = re.sub(
            r"<visual>.*?</visual>",
            lambda m: m.group(0).replace("meshes/visual/", "meshes/collision/"),
            text,
            flags=re.DOTALL,
        )
    folder = os.path.dirname(source)
    text = _MESH_FILE.sub(lambda m: f'filename="{os.path.join(folder, m.group(1))}"', text)
    stem = os.path.splitext(os.path.basename(file_name))[0]
    name = f"ddpg_envs_{stem}_{visuals}_{zlib.crc32(text.encode()):08x}.urdf"
    return name, text


def urdf_variant(file_name: str, visuals: str) -> str:
    """The path of a pybullet_data URDF with lighter visual elements (written when missing).

    ``visuals``: ``"full"`` the file itself; ``"coarse"`` its visual meshes swapped for the
    collision meshes of the same links (``meshes/visual/X`` -> ``meshes/collision/X``; the Panda's
    have about 40 times fewer triangles, and TinyRenderer's time goes into triangles); ``"none"``
    no visual elements at all, for an env that never renders (the Panda's visual meshes are about
    170 of the 200 ms it takes to load).

    Dynamics are untouched: the inertial and collision elements are the same text (a test checks
    that trajectories are identical). Mesh paths are made absolute so that the copy can live
    outside pybullet_data; it is written atomically to the temp directory, under a name that
    hashes its content, so concurrent processes share it safely.
    """
    if visuals not in VISUALS:
        raise ValueError(f"urdf_variant: visuals must be one of {VISUALS}, got {visuals!r}")
    if visuals == "full":
        return os.path.join(pybullet_data.getDataPath(), file_name)
    name, text = _variant_text(file_name, visuals)
    path = os.path.join(tempfile.gettempdir(), name)
    if not os.path.exists(path):  # checked every time: the temp directory may be cleaned
        fd, tmp = tempfile.mkstemp(suffix=".urdf", dir=os.path.dirname(path))
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)  # atomic: concurrent processes never read a partial file
    return path


class BulletSim:
    """One ``DIRECT`` PyBullet connection with a fixed time step and substeps.

    Args:
        time_step: seconds of one physics step.
        n_substeps: physics steps per :meth:`step` (per env action).
        gravity: acceleration along world z, m/s^2.

    One :meth:`step` is *one* ``stepSimulation`` call that Bullet subdivides into ``n_substeps``
    internal steps of ``time_step`` (``setPhysicsEngineParameter(numSubSteps=...)``). It gives
    bitwise the same trajectory as ``n_substeps`` calls with every command re-sent before each
    (a test checks it), because Bullet clears joint torques only when a call returns; and it
    saves the per-call cost, about 5 microseconds per substep.

    Attributes:
        client: the physics client id, passed as ``physicsClientId`` to every pybullet call;
            ``-1`` once closed.
    """

    def __init__(self, time_step: float, n_substeps: int = 1, gravity: float = GRAVITY) -> None:
        self.time_step = float(time_step)
        self.n_substeps = n_substeps
        self.gravity = float(gravity)
        # A forked child inherits the attribute but not the server: only the creating process
        # may disconnect (the same guard as BulletClient's).
        self._pid = os.getpid()
        self.client = p.connect(p.DIRECT)
        if self.client < 0:
            raise RuntimeError("BulletSim: pybullet.connect(DIRECT) failed")
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        p.setPhysicsEngineParameter(
            fixedTimeStep=self.time_step * n_substeps,
            numSubSteps=n_substeps,
            physicsClientId=self.client,
        )
        p.setGravity(0.0, 0.0, self.gravity, physicsClientId=self.client)

    @property
    def closed(self) -> bool:
        return self.client < 0

    def load_urdf(self, file_name: str, visuals: str = "full", **kwargs) -> int:
        """``pybullet.loadURDF`` of a pybullet_data file in this world; returns the body id.

        ``visuals``: ``"full"``, ``"coarse"`` or ``"none"``, see :func:`urdf_variant`.
        """
        return p.loadURDF(urdf_variant(file_name, visuals), physicsClientId=self.client, **kwargs)

    def step(self) -> None:
        """Advances ``n_substeps * time_step`` seconds."""
        p.stepSimulation(physicsClientId=self.client)

    def save_state(self) -> int:
        """An in-memory snapshot id of the whole world (poses, velocities, contact caches)."""
        return p.saveState(physicsClientId=self.client)

    def restore_state(self, state_id: int) -> None:
        p.restoreState(stateId=state_id, physicsClientId=self.client)

    def close(self) -> None:
        """Disconnects this sim's own server; calling it again does nothing."""
        if self.client >= 0 and self._pid == os.getpid():
            # Already gone (e.g. at interpreter shutdown): nothing left to free.
            with contextlib.suppress(p.error):
                p.disconnect(physicsClientId=self.client)
        self.client = -1

    def __del__(self) -> None:
        # Guarded: __init__ may have failed before `client` existed, and at interpreter exit the
        # pybullet module may already be torn down (nothing left to free then).
        with contextlib.suppress(Exception):
            self.close()

    # A copy gets its own fresh connection; it never shares (or later disconnects) this one.
    def __reduce__(self):
        return (type(self), (self.time_step, self.n_substeps, self.gravity))
