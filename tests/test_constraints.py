"""constraints.txt (the versions setup installs) against pyproject.toml's requirements."""

import json
from importlib.metadata import requires
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

from ddpg_sb3.bench.provenance import VERSIONED_PACKAGES

ROOT = Path(__file__).resolve().parents[1]


def pins() -> dict[str, Version]:
    lines = (ROOT / "constraints.txt").read_text().splitlines()
    pinned = {}
    for line in lines:
        if not line or line.startswith("#"):
            continue
        requirement = Requirement(line)
        (specifier,) = requirement.specifier  # one exact pin per line
        assert specifier.operator == "==", f"{requirement} is not an exact pin"
        pinned[canonicalize_name(requirement.name)] = Version(specifier.version)
    return pinned


def test_every_pin_satisfies_the_package_requirements():
    # the installed package's metadata: pyproject.toml's dependencies (without the extras')
    dependencies = [r for r in map(Requirement, requires("ddpg-suite") or []) if not r.marker]
    requirements = {canonicalize_name(r.name): r for r in dependencies}
    for name, version in pins().items():
        assert name in requirements, f"constraints.txt pins {name}, which is not a dependency"
        assert requirements[name].specifier.contains(version), (
            f"constraints.txt pins {name}=={version} outside pyproject's {requirements[name]}"
        )


def test_the_pins_are_what_the_committed_runs_recorded():
    """Each pinned package at the version the paper sweep's runs recorded in run.json."""
    run = ROOT / "benchmarks/results/paper/td3/ddpg_envs-CartpoleBalance-v0/seed_0/run.json"
    recorded = {canonicalize_name(k): v for k, v in json.loads(run.read_text())["versions"].items()}
    for name, version in pins().items():
        if name not in map(canonicalize_name, VERSIONED_PACKAGES):
            continue  # a tool's pin (tensorboard): no result depends on it, run.json omits it
        assert Version(recorded[name]).public == version.public, (name, recorded[name], version)
