"""What a stored measurement records about how it was made: package versions and the machine."""

from __future__ import annotations

import datetime
import json
import os
import platform
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

#: Packages whose versions every stored score records (the simulators' own are added to them).
PACKAGES = ("ddpg-suite", "numpy", "gymnasium")


def versions(*extra: str) -> dict[str, str]:
    """Python's, MuJoCo's and :data:`PACKAGES`' versions, then those of the ``extra``
    distributions (e.g. ``"pybullet"``); ``"unknown"`` where one is not installed."""
    from ddpg_envs.mujoco import mujoco  # chooses the GL backend before mujoco loads

    found = {"python": platform.python_version(), "mujoco": mujoco.__version__}
    for name in (*PACKAGES, *extra):
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "unknown"
    return found


def machine() -> str:
    """Architecture, CPU count, OS and the load average at the start (other jobs slow timings)."""
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (
        f"{platform.machine()}, {os.cpu_count()} CPUs, {platform.system()} "
        f"{platform.release()}, load average {load:.1f} at the start"
    )


def date() -> str:
    """Now, in UTC, to the second (ISO 8601)."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def load_scores(path: Path, schema: int, redo: str) -> dict[str, Any]:
    """A stored scores file (``{"schema": ..., "scores": {...}}``), or an empty one where
    ``path`` does not exist; a file of another schema is refused, naming ``redo``, what makes
    it again."""
    if not path.exists():
        return {"schema": schema, "scores": {}}
    stored = json.loads(path.read_text())
    if stored.get("schema") != schema:
        raise ValueError(
            f"{path}: schema {stored.get('schema')!r} is not {schema}; delete the file and {redo}"
        )
    return stored


def write_scores(path: Path, stored: dict[str, Any], order: Sequence[str]) -> None:
    """Writes ``stored`` to ``path``, its ids in the order of ``order`` (any others after them,
    by name), through a temporary file: never a half-written file."""
    rank = {env_id: i for i, env_id in enumerate(order)}
    stored["scores"] = dict(
        sorted(stored["scores"].items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[0]))
    )
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(stored, indent=1) + "\n")
    tmp.replace(path)
