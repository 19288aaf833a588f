"""Where the zoo config files (``<algo>.yml``, rl_zoo3 YAML) are: defined here only.

The repository's top-level ``zoo_configs/`` folder is their source (``generate-configs`` writes
it); the build installs that folder as the package ``ddpg_sb3.zoo_configs`` (``package-dir`` in
``pyproject.toml``), so a wheel ships the files inside ``ddpg_sb3/`` and an editable install
reads the source folder itself. :func:`config_dir` finds them with :mod:`importlib.resources`,
wherever the package is installed.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ddpg_sb3.zoo.algos import ALGO_NAME

CONFIG_PACKAGE = "ddpg_sb3.zoo_configs"
# Files of one task's own recipe, named after it (not after an algorithm), and the algorithm
# each is for; every other file is named after its algorithm (td3.yml).
TASK_RECIPE_FILES = {"ddpg_armreacher": ALGO_NAME, "ppo_armreacher": "ppo"}
# A source tree run without an install (``PYTHONPATH=.``) has no package of that name.
_SOURCE_DIR = Path(__file__).resolve().parents[2] / "zoo_configs"


def config_dir() -> Path:
    """The folder of the config files: the checkout's ``zoo_configs/`` in a source checkout
    or an editable install, ``.../site-packages/ddpg_sb3/zoo_configs`` in a wheel install."""
    try:
        folder = resources.files(CONFIG_PACKAGE)
    except ModuleNotFoundError:
        return _SOURCE_DIR
    if not isinstance(folder, Path):
        # rl_zoo3 opens -conf by its path: the files must be on disk (not inside a zip).
        raise RuntimeError(f"the {CONFIG_PACKAGE} files are not on disk ({folder!r})")
    return folder


CONFIG_DIR = config_dir()


def config_file(algo: str) -> Path:
    """The config file of ``algo`` (it may not exist: ``algo`` may be one we ship none for)."""
    return CONFIG_DIR / f"{algo}.yml"


def shipped_algos() -> list[str]:
    """The algorithms with a config file of their own, sorted."""
    return sorted(p.stem for p in CONFIG_DIR.glob("*.yml") if p.stem not in TASK_RECIPE_FILES)


def is_source_folder(folder: Path = CONFIG_DIR) -> bool:
    """Whether ``folder`` is a checkout's ``zoo_configs/`` (beside ``pyproject.toml``), the
    folder to edit and regenerate, rather than installed package data."""
    return folder.name == "zoo_configs" and (folder.parent / "pyproject.toml").is_file()
