"""What a run folder records about how its result was made: package versions, the source
commit, the command, and the machine with the float kernels it ran on (the same commit,
versions and seed give other numbers on another CPU)."""

from __future__ import annotations

import contextlib
import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[2]
#: Packages whose versions a run records.
VERSIONED_PACKAGES = (
    "ddpg-suite",
    "stable_baselines3",
    "rl_zoo3",
    "torch",
    "numpy",
    "gymnasium",
    "mujoco",
    "pybullet",
    "ray",
)


def package_versions() -> dict[str, str | None]:
    """Installed versions of the packages a result depends on, and Python's."""
    versions: dict[str, str | None] = {"python": sys.version.split()[0]}
    for name in VERSIONED_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


# Environment variables that choose the float kernels of torch (ATen, MKL, oneDNN) and numpy.
# Measured: holding ATen, MKL, oneDNN and numpy to AVX2 on an AVX-512 machine changes a run's
# returns (ATen alone does not). MKL_CBWR pins MKL's code path, so it belongs here too.
KERNEL_ENV_VARS = (
    "ATEN_CPU_CAPABILITY",
    "MKL_ENABLE_INSTRUCTIONS",
    "MKL_CBWR",
    "ONEDNN_MAX_CPU_ISA",
    "NPY_DISABLE_CPU_FEATURES",
)


def machine_info() -> dict[str, Any]:
    """The machine a result came from: the same commit, versions and seed give other numbers on
    another CPU (float kernels differ), so a run records its CPU, its AVX extensions, the kernel
    levels torch and numpy use, and the environment variables that choose them."""
    import torch

    cpu = platform.processor() or None
    flags: list[str] = []
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
            elif line.startswith("flags"):
                flags = sorted(f for f in line.split(":", 1)[1].split() if f.startswith("avx"))
                break
    return {
        "platform": platform.platform(),
        "cpu": cpu,
        "cpus": os.cpu_count(),
        "cpu_avx_flags": flags,
        "torch_cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "numpy_simd": _numpy_simd_targets(),
        "kernel_env": {name: os.environ[name] for name in KERNEL_ENV_VARS if name in os.environ},
    }


def _numpy_simd_targets() -> list[str] | None:
    """numpy's dispatched SIMD targets that are enabled on this CPU (None where numpy does not
    expose them; the module is private, the same one ``numpy.show_runtime`` reads)."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:
        return None
    return [target for target in __cpu_dispatch__ if __cpu_features__.get(target)]


def git_state(repo: Path = REPO) -> dict[str, Any]:
    """The commit of the source tree and whether tracked files differ from it (None where the
    package does not run from a git checkout, e.g. on a cluster node with a wheel)."""
    try:
        commit = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
        status = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}
    return {"commit": commit, "dirty": bool(status.strip())}


def command_line() -> str:
    """The command that started this process (the driver's, for runs started by Ray)."""
    return " ".join(getattr(sys, "orig_argv", sys.argv))
