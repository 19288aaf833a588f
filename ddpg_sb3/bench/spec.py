"""Benchmark specs: a YAML file that names algorithms, tasks, seeds, a budget and evaluation
settings, checked in full before anything starts.

A spec (``benchmarks/specs/*.yml``)::

    name: paper                      # default: the file's stem
    runs_dir: benchmarks/results/paper   # default: runs/<name>
    algorithms:
      ddpg_paper: {}                 # zoo_configs/ddpg_paper.yml, entry of each env
      td3:
        overrides: {learning_starts: 1000}
      ddpg_paper_no_bn:              # a variant: any name, with `algo:`
        algo: ddpg_paper
        overrides: {policy_kwargs: {batch_norm: false}}
        env_overrides:
          ddpg_envs/CartpolePixels-v0: {buffer_size: 50000}
    envs: [paper-lowdim, ddpg_envs/Jenga-v0]   # ids or suites (see SUITES)
    seeds: 2                         # 0 and 1; or a list [0, 3, 7]
    budget: {default: 50000, ddpg_envs/CartpoleSwingup-v0: 100000}   # or one number
    eval: {every: 5000, episodes: 5}
    baselines: {episodes: 100}       # random policy, for envs the package's table lacks
    episode_log: false               # true: each run logs its training episodes (episodes.csv)

An algorithm entry takes its hyper-parameters from ``config`` (default the package's
``<algo>.yml``, :mod:`ddpg_sb3.zoo.config_files`; relative paths are relative to the current
directory, as rl_zoo3's ``-conf``), entry ``<env id>``, then ``overrides``, then
``env_overrides[<env id>]``, merged key by key (mappings such as ``policy_kwargs`` recursively).
The config's ``n_timesteps`` is replaced by the spec's budget, which counts env steps over all
of a run's envs (SB3's ``num_timesteps``: one step of ``n_envs: 20`` vectorized envs is 20).

``baselines`` sets how many uniform-random episodes measure the random-policy return of an env
the package's table (``ddpg_envs.planning.random_scores()``) does not cover: an id it lacks, or
runs whose ``env_kwargs`` change the env; the table's ids are normalized by its own 100-episode
numbers (:mod:`ddpg_sb3.bench.baselines`).

``env_kwargs`` (from the config entry or the overrides, e.g. ``overrides: {env_kwargs:
{goal_radius: 0.2}}``) builds the env of the runs and of its measured random-policy baseline
(:mod:`ddpg_sb3.bench.baselines`). A runs folder normalizes each env id by one baseline, so every
run of one env id in a spec must have the same ``env_kwargs``: runs of another variant of a task
go in another spec with another ``runs_dir``.

``episode_log: true`` makes every run of the spec write one row per training episode
(``episodes.csv``: the score averaged over its vectorized envs, :mod:`ddpg_sb3.bench.episodes`),
and the report adds the episodes until solved for the envs that define "solved".

Every problem is reported at once, each naming the file, the entry and the key; the config
entries and the merged overrides are checked with :mod:`ddpg_sb3.zoo.validation`, the checks
``python -m ddpg_sb3.zoo train`` runs.
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import yaml
from rl_zoo3.utils import ALGOS, EnvironmentName

from ddpg_envs import registry
from ddpg_sb3.multiseed import EVAL_SEED_OFFSET
from ddpg_sb3.problems import Problem, ProblemsError
from ddpg_sb3.zoo.algos import ALGO_NAME, register
from ddpg_sb3.zoo.config_files import CONFIG_DIR
from ddpg_sb3.zoo.validation import check_entry

DEFAULT_RUNS_ROOT = Path("runs")
DEFAULT_EVAL = {"every": 10_000, "episodes": 5}
DEFAULT_BASELINE_EPISODES = 100

TOP_KEYS = {
    "name",
    "runs_dir",
    "algorithms",
    "envs",
    "seeds",
    "budget",
    "eval",
    "baselines",
    "device",
    "max_retries",
    "episode_log",
}
ALGO_KEYS = {"algo", "config", "overrides", "env_overrides"}
EVAL_KEYS = set(DEFAULT_EVAL)
BASELINE_KEYS = {"episodes"}


def _suites() -> dict[str, list[str]]:
    """Named groups of ids, computed from :mod:`ddpg_envs.registry` (no second list of ids)."""
    lowdim = [e.id for e in registry.ENV_TABLE if e.paper_task]
    pixels = [e.id for e in registry.pixel_entries() if e.paper_task]
    return {
        # The low-dimensional rows of the paper's Table 1.
        "paper-lowdim": lowdim,
        # Their pixel versions (the paper's protocol: 3 repeats, 9x64x64).
        "paper-pixels": pixels,
        # Every PyBullet Franka Panda task (Jenga-v0, JengaTarget-v0, goal-conditioned JengaPlace).
        "jenga": registry.env_ids("bullet"),
        # Every registered id, pixel ids included.
        "all": [*registry.env_ids(), *registry.pixel_env_ids()],
    }


SUITES = _suites()


class SpecError(ProblemsError):
    """A benchmark spec has problems; ``problems`` lists them all."""

    what = "benchmark spec"


# Identity keys that run folders written before they existed lack, with the value they had.
IDENTITY_DEFAULTS: dict[str, Any] = {"episode_log": False}
# ddpg_paper hyper-parameters that zoo configs began to spell out after folders were recorded,
# with the value such a folder's runs had (the constructor's default then): a spec that pins
# that value resumes the folder, one that takes today's default (another run) does not.
RECORDED_BEFORE_HYPERPARAMS: dict[str, Any] = {"actor_pre_tanh_l2": 0.0}


@dataclasses.dataclass(frozen=True)
class RunConfig:
    """Everything one run (algorithm x env x seed) needs; picklable, so that Ray can ship it.

    ``hyperparams`` is the merged zoo entry (config entry, then overrides) without
    ``n_timesteps``: ``budget`` replaces it.
    """

    name: str
    algo: str
    env_id: str
    seed: int
    budget: int
    eval_every: int
    eval_episodes: int
    hyperparams: dict[str, Any]
    config_file: str
    device: str = "cpu"
    episode_log: bool = False

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The keyword arguments the run's env is made with (empty: the registered defaults)."""
        value = self.hyperparams.get("env_kwargs")
        return dict(value) if isinstance(value, Mapping) else {}

    @property
    def env_name(self) -> str:
        """The env id as a folder name (rl_zoo3's convention: ``/`` becomes ``-``)."""
        return str(EnvironmentName(self.env_id))

    @property
    def key(self) -> str:
        """The run's folder relative to the runs folder."""
        return f"{self.name}/{self.env_name}/seed_{self.seed}"

    @property
    def eval_seed(self) -> int:
        """Seed of every evaluation of this run: the same start states at every evaluation
        (curves compare policies, not luck), shared by every algorithm of one seed index."""
        return self.seed + EVAL_SEED_OFFSET

    def identity(self) -> dict[str, Any]:
        """What must not change for a run folder to be resumed (the budget may grow); an
        episode log turned on half-way would number its episodes from the resume."""
        return {
            "name": self.name,
            "algo": self.algo,
            "env_id": self.env_id,
            "seed": self.seed,
            "eval_every": self.eval_every,
            "eval_episodes": self.eval_episodes,
            "hyperparams": self.hyperparams,
            "episode_log": self.episode_log,
        }

    def differences(self, record: Mapping[str, Any]) -> list[str]:
        """How a run folder's recorded configuration differs from this one, in the keys that
        must not change (empty when the folder can be resumed with this configuration). Keys
        newer than a folder's record count as their defaults (:data:`IDENTITY_DEFAULTS`), and
        so do hyper-parameters newer than it (:data:`RECORDED_BEFORE_HYPERPARAMS`). An env is
        named by its versioned id: a change to an env that can move a learning curve gets a new
        id, so the id is all a folder compares of it."""
        identity = self.identity()
        recorded_hyperparams = record.get("hyperparams")
        if self.algo == ALGO_NAME and isinstance(recorded_hyperparams, Mapping):
            # Only keys this spec sets: a record without one that the spec leaves out too was
            # written by the same code (no key, the same default).
            before = {k: v for k, v in RECORDED_BEFORE_HYPERPARAMS.items() if k in self.hyperparams}
            record = {**record, "hyperparams": {**before, **recorded_hyperparams}}
        found = []
        for key, value in identity.items():
            recorded = record.get(key, IDENTITY_DEFAULTS.get(key))
            if recorded != value:
                found.append(f"{key}: {recorded!r} in the folder, {value!r} in the spec")
        return found

    def record(self) -> dict[str, Any]:
        """The run's configuration as written to its folder."""
        return {
            **dataclasses.asdict(self),
            "key": self.key,
            "eval_seed": self.eval_seed,
        }


@dataclasses.dataclass(frozen=True)
class Spec:
    """A checked spec: the runs it describes and where they go."""

    path: Path
    name: str
    runs_dir: Path
    runs: tuple[RunConfig, ...]
    env_ids: tuple[str, ...]
    baseline_episodes: int
    max_retries: int
    # Env id -> the env_kwargs of its runs, those of its random-policy baseline.
    env_kwargs: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)


def deep_merge(base: Mapping[str, Any], update: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` updated key by key with ``update``; mappings present in both are merged
    recursively (so ``policy_kwargs: {batch_norm: false}`` keeps the entry's ``net_arch``)."""
    merged = copy.deepcopy(dict(base))
    for key, value in update.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def _hint(word: str, known: list[str]) -> str:
    close = difflib.get_close_matches(word, known, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


class _Checker:
    """Reads and checks one spec file, collecting every problem."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.file = str(path)
        self.problems: list[Problem] = []
        self._config_cache: dict[Path, dict[str, Any] | None] = {}
        self._checked_entries: set[tuple[str, Path, str]] = set()

    def problem(self, entry: str, key: str, message: str) -> None:
        self.problems.append(Problem(self.file, entry, key, message))

    def unknown_keys(self, entry: str, data: Mapping[str, Any], known: set[str]) -> None:
        for key in data:
            if key not in known:
                self.problem(
                    entry, str(key), f"unknown key; known: {sorted(known)}{_hint(str(key), known)}"
                )

    def positive_int(self, entry: str, key: str, value: Any) -> int | None:
        if not _is_int(value) or value <= 0:
            self.problem(entry, key, f"must be a positive integer, got {value!r}")
            return None
        return value

    # Sections -----------------------------------------------------------------------------

    def envs(self, value: Any) -> list[str]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not value:
            self.problem("envs", "-", f"must be a non-empty list of env ids or suites: {value!r}")
            return []
        ids: list[str] = []
        for item in value:
            if not isinstance(item, str):
                self.problem("envs", str(item), f"must be an env id or a suite, got {item!r}")
            elif item in SUITES:
                ids += SUITES[item]
            elif item in gym.registry:
                ids.append(item)
            else:
                known = [*SUITES, *gym.registry]
                self.problem(
                    "envs",
                    item,
                    f"not a registered env id nor a suite {sorted(SUITES)}{_hint(item, known)}",
                )
        return list(dict.fromkeys(ids))  # in order, without repeats

    def seeds(self, value: Any) -> list[int]:
        if _is_int(value) and value > 0:
            return list(range(value))
        if isinstance(value, list) and value and all(_is_int(s) and s >= 0 for s in value):
            if len(set(value)) != len(value):
                self.problem("seeds", "-", f"repeated seeds in {value}")
            return list(dict.fromkeys(value))
        self.problem(
            "seeds", "-", f"must be a count (2 means 0, 1) or a list of seeds >= 0: {value!r}"
        )
        return []

    def budget(self, value: Any, env_ids: list[str]) -> dict[str, int | None]:
        """Env id -> budget (None: the config entry's n_timesteps)."""
        if value is None:
            return dict.fromkeys(env_ids)
        if not isinstance(value, Mapping):
            steps = self.positive_int("budget", "-", value)
            return dict.fromkeys(env_ids, steps)
        default = value.get("default")
        if default is not None:
            default = self.positive_int("budget", "default", default)
        budgets = dict.fromkeys(env_ids, default)
        for key, steps in value.items():
            if key == "default":
                continue
            if key not in env_ids:
                self.problem(
                    "budget", str(key), f"not one of the spec's envs{_hint(str(key), env_ids)}"
                )
            else:
                budgets[key] = self.positive_int("budget", str(key), steps)
        return budgets

    def section(self, name: str, value: Any, defaults: Mapping[str, int]) -> dict[str, int]:
        """A mapping of positive integers (``eval``, ``baselines``) with defaults."""
        if value is None:
            return dict(defaults)
        if not isinstance(value, Mapping):
            self.problem(name, "-", f"must be a mapping with keys {sorted(defaults)}")
            return dict(defaults)
        self.unknown_keys(name, value, set(defaults))
        result = dict(defaults)
        for key in defaults:
            if key in value:
                result[key] = self.positive_int(name, key, value[key]) or defaults[key]
        return result

    def config(self, path: Path) -> dict[str, Any] | None:
        """The entries of a zoo config file (None, with a problem, when unreadable)."""
        if path not in self._config_cache:
            data = None
            try:
                data = yaml.safe_load(path.read_text())
            except (OSError, yaml.YAMLError) as exc:
                self.problem("algorithms", "config", f"cannot read {path}: {exc}")
            if data is not None and not isinstance(data, dict):
                self.problem("algorithms", "config", f"{path} is not a mapping of env ids")
                data = None
            self._config_cache[path] = data
        return self._config_cache[path]

    def algorithm(
        self, name: str, value: Any, env_ids: list[str]
    ) -> tuple[str, Path, dict[str, dict[str, Any]]] | None:
        """(rl_zoo3 algo, config path, env id -> merged entry) of one algorithm of the spec."""
        entry = f"algorithms.{name}"
        if value is None:
            value = {}
        if not isinstance(value, Mapping):
            self.problem(entry, "-", f"must be a mapping with keys {sorted(ALGO_KEYS)}")
            return None
        self.unknown_keys(entry, value, ALGO_KEYS)
        algo = value.get("algo", name)
        if not isinstance(algo, str) or algo not in ALGOS:
            key = "algo" if "algo" in value else "-"
            self.problem(
                entry,
                key,
                f"unknown algorithm {algo!r}; known: {sorted(ALGOS)}"
                + _hint(str(algo), list(ALGOS)),
            )
            return None
        config_value = value.get("config", str(CONFIG_DIR / f"{algo}.yml"))
        if not isinstance(config_value, str):
            self.problem(entry, "config", f"must be a path, got {config_value!r}")
            return None
        config_path = Path(config_value).expanduser()
        config = self.config(config_path)
        overrides = value.get("overrides") or {}
        if not isinstance(overrides, Mapping):
            self.problem(entry, "overrides", f"must be a mapping, got {overrides!r}")
            overrides = {}
        env_overrides = value.get("env_overrides") or {}
        if not isinstance(env_overrides, Mapping):
            self.problem(entry, "env_overrides", f"must be a mapping, got {env_overrides!r}")
            env_overrides = {}
        for env_id, item in env_overrides.items():
            if env_id not in env_ids:
                self.problem(
                    entry,
                    f"env_overrides.{env_id}",
                    f"not one of the spec's envs{_hint(str(env_id), env_ids)}",
                )
            elif not isinstance(item, Mapping):
                self.problem(entry, f"env_overrides.{env_id}", f"must be a mapping: {item!r}")
        if config is None:
            return None
        merged_entries: dict[str, dict[str, Any]] = {}
        for env_id in env_ids:
            if env_id not in config:
                self.problem(
                    entry,
                    "config",
                    f"{config_path} has no entry for {env_id!r} (add one, e.g. with "
                    "python -m ddpg_sb3.zoo generate-configs, or point config at another file)",
                )
                continue
            base = config[env_id]
            if (algo, config_path, env_id) not in self._checked_entries:
                self._checked_entries.add((algo, config_path, env_id))
                self.problems += check_entry(str(config_path), env_id, base, algo)
            if not isinstance(base, Mapping):
                continue
            extra = env_overrides.get(env_id)
            extra = extra if isinstance(extra, Mapping) else {}
            merged = deep_merge(deep_merge(base, overrides), extra)
            self.overrides_problems(entry, env_id, algo, merged, base, overrides, extra)
            merged_entries[env_id] = merged
        return algo, config_path, merged_entries

    def overrides_problems(
        self,
        entry: str,
        env_id: str,
        algo: str,
        merged: dict[str, Any],
        base: Mapping[str, Any],
        overrides: Mapping[str, Any],
        extra: Mapping[str, Any],
    ) -> None:
        """Problems of the merged entry caused by the spec's keys (those of the config entry
        itself were reported against the config file)."""
        if not overrides and not extra:
            return
        base_problems = {(p.key, p.message) for p in check_entry("", env_id, base, algo)}
        for problem in check_entry("", env_id, merged, algo):
            if (problem.key, problem.message) in base_problems:
                continue
            root = problem.key.split(".", 1)[0]
            key = (
                f"env_overrides.{env_id}.{problem.key}"
                if root in extra
                else f"overrides.{problem.key}"
            )
            self.problem(entry, key, f"{problem.message} (for {env_id})")

    def env_kwargs(
        self, runs: list[RunConfig], algorithms: Mapping[str, Any]
    ) -> dict[str, dict[str, Any]]:
        """Env id -> the env_kwargs of its runs (those of its first algorithm), with a problem
        for each algorithm that runs it with others: one random baseline per env id."""
        first: dict[str, RunConfig] = {}
        for run in runs:
            other = first.setdefault(run.env_id, run)
            if run.env_kwargs == other.env_kwargs or run.seed != other.seed:
                continue  # one problem per algorithm, not per seed
            self.problem(
                f"algorithms.{run.name}",
                _env_kwargs_key(algorithms.get(run.name), run.env_id),
                f"env_kwargs {run.env_kwargs!r} for {run.env_id}, but algorithms.{other.name} "
                f"runs it with {other.env_kwargs!r}: a runs folder normalizes each env by one "
                "random-policy baseline, measured with one env_kwargs; give these runs the same "
                "env_kwargs, or put them in another spec with another runs_dir",
            )
        return {env_id: run.env_kwargs for env_id, run in first.items()}

    # The whole file --------------------------------------------------------------------------

    def check(self, runs_dir: str | Path | None) -> Spec:
        try:
            data = yaml.safe_load(self.path.read_text())
        except (OSError, yaml.YAMLError) as exc:
            raise SpecError(
                [Problem(self.file, "-", "-", f"cannot read the spec: {exc}")]
            ) from None
        if not isinstance(data, dict):
            raise SpecError([Problem(self.file, "-", "-", "a spec must be a mapping of keys")])
        self.unknown_keys("-", data, TOP_KEYS)
        for key in ("algorithms", "envs"):
            if key not in data:
                self.problem("-", key, "missing")

        name = data.get("name", self.path.stem)
        if not isinstance(name, str) or not name or "/" in name:
            self.problem("-", "name", f"must be a non-empty string without '/', got {name!r}")
            name = self.path.stem
        env_ids = self.envs(data.get("envs", []))
        seeds = self.seeds(data.get("seeds", 1))
        budgets = self.budget(data.get("budget"), env_ids)
        evaluation = self.section("eval", data.get("eval"), DEFAULT_EVAL)
        baselines = self.section(
            "baselines", data.get("baselines"), {"episodes": DEFAULT_BASELINE_EPISODES}
        )
        device = data.get("device", "cpu")
        if not isinstance(device, str):
            self.problem("-", "device", f"must be a string like 'cpu' or 'cuda', got {device!r}")
        max_retries = data.get("max_retries", 2)
        if not _is_int(max_retries) or max_retries < 0:
            self.problem("-", "max_retries", f"must be an integer >= 0, got {max_retries!r}")
        episode_log = data.get("episode_log", False)
        if not isinstance(episode_log, bool):
            self.problem("-", "episode_log", f"must be true or false, got {episode_log!r}")
            episode_log = False

        algorithms = data.get("algorithms", {})
        if isinstance(algorithms, list):
            algorithms = dict.fromkeys(algorithms)
        if not isinstance(algorithms, Mapping) or not algorithms:
            self.problem("algorithms", "-", "must be a non-empty mapping (or list) of names")
            algorithms = {}
        runs: list[RunConfig] = []
        for algo_name, value in algorithms.items():
            if not isinstance(algo_name, str) or "/" in algo_name:
                self.problem("algorithms", str(algo_name), "a name must be a string without '/'")
                continue
            checked = self.algorithm(algo_name, value, env_ids)
            if checked is None:
                continue
            algo, config_path, entries = checked
            for env_id, merged in entries.items():
                budget = budgets.get(env_id) or merged.get("n_timesteps")
                if not isinstance(budget, (int, float)) or budget <= 0:
                    self.problem(
                        "budget", env_id, "no budget and no n_timesteps in the config entry"
                    )
                    continue
                hyperparams = {k: v for k, v in merged.items() if k != "n_timesteps"}
                for seed in seeds:
                    runs.append(
                        RunConfig(
                            name=algo_name,
                            algo=algo,
                            env_id=env_id,
                            seed=seed,
                            budget=int(budget),
                            eval_every=evaluation["every"],
                            eval_episodes=evaluation["episodes"],
                            hyperparams=hyperparams,
                            config_file=str(config_path),
                            device=device if isinstance(device, str) else "cpu",
                            episode_log=episode_log,
                        )
                    )
        # Env by env, seed by seed, every algorithm side by side: a sweep stopped half-way
        # leaves complete comparisons on the first tasks rather than one algorithm everywhere.
        names = list(algorithms)
        runs.sort(key=lambda r: (env_ids.index(r.env_id), seeds.index(r.seed), names.index(r.name)))
        env_kwargs = self.env_kwargs(runs, algorithms)
        if runs_dir is None:
            runs_dir = data.get("runs_dir", DEFAULT_RUNS_ROOT / name)
            if not isinstance(runs_dir, str | Path):
                self.problem("-", "runs_dir", f"must be a path, got {runs_dir!r}")
                runs_dir = DEFAULT_RUNS_ROOT / name
        if self.problems:
            raise SpecError(self.problems)
        return Spec(
            path=self.path,
            name=name,
            runs_dir=Path(runs_dir).expanduser().resolve(),
            runs=tuple(runs),
            env_ids=tuple(env_ids),
            baseline_episodes=baselines["episodes"],
            max_retries=int(max_retries),
            env_kwargs=env_kwargs,
        )


def _env_kwargs_key(value: Any, env_id: str) -> str:
    """The key of an algorithm entry that gives ``env_id`` its env_kwargs."""
    value = value if isinstance(value, Mapping) else {}
    extra = value.get("env_overrides")
    item = extra.get(env_id) if isinstance(extra, Mapping) else None
    if isinstance(item, Mapping) and "env_kwargs" in item:
        return f"env_overrides.{env_id}.env_kwargs"
    overrides = value.get("overrides")
    if isinstance(overrides, Mapping) and "env_kwargs" in overrides:
        return "overrides.env_kwargs"
    return "config"  # the config entry's, or none


def load_spec(path: str | Path, runs_dir: str | Path | None = None) -> Spec:
    """Reads and checks the spec file ``path``; ``runs_dir`` overrides its ``runs_dir``.

    Raises :class:`SpecError` listing every problem, each naming the file, entry and key.
    """
    register()  # ddpg_paper in rl_zoo3's ALGOS, ddpg_envs ids in gymnasium's registry
    return _Checker(Path(path)).check(runs_dir)
