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

The keys, what each must be and their defaults are the fields of :class:`SpecFile` (and of
the sections it holds). Every problem is reported at once, each naming the file, the entry and
the key; the config entries and the merged overrides are checked with
:mod:`ddpg_sb3.zoo.validation`, the checks ``python -m ddpg_sb3.zoo train`` runs.
"""

from __future__ import annotations

import copy
import dataclasses
import types
import typing
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Annotated, Any

import gymnasium as gym
import yaml
from rl_zoo3.utils import ALGOS, EnvironmentName

from ddpg_envs import registry
from ddpg_sb3.multiseed import EVAL_SEED_OFFSET
from ddpg_sb3.problems import Problem, ProblemsError, did_you_mean
from ddpg_sb3.zoo.algos import ALGO_NAME, register
from ddpg_sb3.zoo.config_files import CONFIG_DIR
from ddpg_sb3.zoo.validation import accepts, check_entry, type_name

DEFAULT_RUNS_ROOT = Path("runs")
DEFAULT_BASELINE_EPISODES = 100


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


# The spec's shape: what each key must be, read by _Checker.read. A value that fits none of a
# key's types is a problem; null reads as the default where None is one of them, and a null
# section as one with every default.


@dataclasses.dataclass(frozen=True)
class Expect:
    """An annotation's marker: what a value must be, in words, and a test beyond its type."""

    text: str
    holds: Callable[[Any], bool] = lambda value: True


def _seeds_hold(value: int | list[int]) -> bool:
    return value > 0 if isinstance(value, int) else bool(value) and min(value) >= 0


PositiveInt = Annotated[int, Expect("a positive integer", lambda v: v > 0)]
NonNegativeInt = Annotated[int, Expect("an integer >= 0", lambda v: v >= 0)]
Name = Annotated[str, Expect("a non-empty string without '/'", lambda v: v != "" and "/" not in v)]
PathStr = Annotated[str, Expect("a path")]


@dataclasses.dataclass(frozen=True)
class EvalSection:
    """``eval``: every how many steps a run is evaluated, with how many episodes."""

    every: PositiveInt = 10_000
    episodes: PositiveInt = 5


@dataclasses.dataclass(frozen=True)
class BaselinesSection:
    """``baselines``: the random-policy episodes of an env the package's table lacks."""

    episodes: PositiveInt = DEFAULT_BASELINE_EPISODES


@dataclasses.dataclass(frozen=True)
class AlgorithmSection:
    """An entry of ``algorithms``."""

    algo: str | None = None  # default: the entry's name
    config: PathStr | None = None  # default: the package's <algo>.yml
    overrides: dict[str, Any] | None = None
    env_overrides: dict[str, dict[str, Any]] | None = None


@dataclasses.dataclass(frozen=True)
class SpecFile:
    """The keys of a spec file (the format: the module's docstring)."""

    algorithms: Annotated[
        dict[Name, AlgorithmSection], Expect("a non-empty mapping (or list) of names", bool)
    ]
    envs: Annotated[str | list, Expect("a non-empty list of env ids or suites", bool)]
    name: Name | None = None  # default: the file's stem
    runs_dir: PathStr | None = None  # default: runs/<name>
    seeds: Annotated[
        int | list[int],
        Expect("a count (2 means 0, 1) or a non-empty list of seeds >= 0", _seeds_hold),
    ] = 1
    budget: Annotated[  # default: the config entry's n_timesteps
        PositiveInt | dict[str, PositiveInt] | None,
        Expect("a positive integer or a mapping of env ids (or default) to positive integers"),
    ] = None
    eval: EvalSection = EvalSection()
    baselines: BaselinesSection = BaselinesSection()
    device: Annotated[str, Expect("a string like 'cpu' or 'cuda'")] = "cpu"
    max_retries: NonNegativeInt = 2
    episode_log: bool = False


_BAD = object()  # what _Checker.read returns for a value that does not fit (with a problem)
_WORDS = {bool: "true or false", int: "an integer", str: "a string", dict: "a mapping"}


def _unwrap(tp: Any) -> tuple[Any, list[Expect], tuple[Any, ...]]:
    """``tp`` without ``Annotated``, its markers, and its arms (several for a union)."""
    base, marks = tp, []
    if typing.get_origin(tp) is Annotated:
        base, marks = tp.__origin__, [m for m in tp.__metadata__ if isinstance(m, Expect)]
    union = typing.get_origin(base) in (typing.Union, types.UnionType)
    return base, marks, typing.get_args(base) if union else (base,)


def _expected(tp: Any) -> str:
    """What a value of the annotation ``tp`` must be, in words."""
    base, marks, arms = _unwrap(tp)
    if marks:
        return marks[0].text
    if dataclasses.is_dataclass(base):
        return f"a mapping with keys {sorted(f.name for f in dataclasses.fields(base))}"
    if len(arms) > 1:
        return " or ".join(_expected(arm) for arm in arms if arm is not type(None))
    return _WORDS.get(typing.get_origin(base) or base, type_name(base))


def _matches(arm: Any, value: Any) -> bool:
    """Whether ``value`` has the form of one arm of an annotation: a mapping (or null) for a
    section, a mapping for a dict (the members of both are read one by one), else the type
    and the markers."""
    base, marks, _ = _unwrap(arm)
    if dataclasses.is_dataclass(base):
        return value is None or isinstance(value, Mapping)
    if typing.get_origin(base) is dict:
        return isinstance(value, Mapping)
    return accepts(base, value) and all(mark.holds(value) for mark in marks)


def _own_entry(tp: Any, top: bool) -> bool:
    """Whether a value of the annotation ``tp`` is an entry of its own: a section, and at the
    top level a mapping or a list (entry 'eval', not key 'eval' of entry '-')."""
    kinds = {typing.get_origin(b) or b for b in (_unwrap(arm)[0] for arm in _unwrap(tp)[2])}
    return any(map(dataclasses.is_dataclass, kinds)) or (top and bool(kinds & {dict, list}))


def _join(entry: str, key: str) -> str:
    return key if entry in ("", "-") else f"{entry}.{key}" if key else entry


class _Checker:
    """Reads and checks one spec file, collecting every problem."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.file = str(path)
        self.problems: list[Problem] = []
        self._config_cache: dict[Path, dict[str, Any] | None] = {}
        self._checked_entries: set[tuple[str, Path, str]] = set()

    def problem(self, entry: str, key: str, message: str) -> None:
        self.problems.append(Problem(self.file, entry, key or "-", message))

    # The shape: one reader for every annotation of the dataclasses above ---------------------

    def read(self, tp: Any, value: Any, entry: str, key: str) -> Any:
        """``value`` of the key ``key`` of ``entry`` read as the annotation ``tp``: sections as
        their dataclasses, mappings member by member; ``_BAD`` when it does not fit."""
        if _own_entry(tp, top=entry == "-"):
            entry, key = _join(entry, key), ""
        _, marks, arms = _unwrap(tp)
        arm = next((arm for arm in arms if _matches(arm, value)), None)
        if arm is None or not all(mark.holds(value) for mark in marks):
            self.problem(entry, key, f"must be {_expected(tp)}, got {value!r}")
            return _BAD
        arm = _unwrap(arm)[0]
        if dataclasses.is_dataclass(arm):
            return self.section(arm, value or {}, entry)
        if typing.get_origin(arm) is not dict:
            return value
        key_type, item_type = typing.get_args(arm)
        members = {}
        for name, item in value.items():
            where = _join(key, str(name))
            if not _matches(key_type, name):
                self.problem(entry, where, f"a name must be {_expected(key_type)}")
            elif (member := self.read(item_type, item, entry, where)) is not _BAD:
                members[name] = member
        return members

    def section(self, cls: type, value: Mapping[Any, Any], entry: str) -> Any:
        """The dataclass ``cls`` read from ``value``; ``_BAD`` when a required key is missing
        or does not fit (keys that do not fit otherwise keep their defaults)."""
        fields = dataclasses.fields(cls)
        known = [field.name for field in fields]
        for key in value:
            if key not in known:
                hint = did_you_mean(str(key), known)
                self.problem(entry, str(key), f"unknown key; known: {sorted(known)}{hint}")
        hints = typing.get_type_hints(cls, include_extras=True)
        read = {}
        for field in fields:
            if field.name in value:
                member = self.read(hints[field.name], value[field.name], entry, field.name)
                if member is not _BAD:
                    read[field.name] = member
            elif field.default is dataclasses.MISSING:
                self.problem(entry, field.name, "missing")
        if any(f.name not in read and f.default is dataclasses.MISSING for f in fields):
            return _BAD
        return cls(**read)

    # What the shape cannot say ----------------------------------------------------------------

    def envs(self, value: str | list[Any]) -> list[str]:
        ids: list[str] = []
        for item in [value] if isinstance(value, str) else value:
            if not isinstance(item, str):
                self.problem("envs", str(item), f"must be an env id or a suite, got {item!r}")
            elif item in SUITES:
                ids += SUITES[item]
            elif item in gym.registry:
                ids.append(item)
            else:
                hint = did_you_mean(item, [*SUITES, *gym.registry])
                self.problem(
                    "envs", item, f"not a registered env id nor a suite {sorted(SUITES)}{hint}"
                )
        return list(dict.fromkeys(ids))  # in order, without repeats

    def budget(self, value: int | dict[str, int] | None, env_ids: list[str]) -> dict[str, Any]:
        """Env id -> budget (None: the config entry's n_timesteps)."""
        if not isinstance(value, dict):
            return dict.fromkeys(env_ids, value)
        for key in value:
            if key != "default" and key not in env_ids:
                self.problem(
                    "budget", key, f"not one of the spec's envs{did_you_mean(key, env_ids)}"
                )
        return {env_id: value.get(env_id, value.get("default")) for env_id in env_ids}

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
        self, name: str, section: AlgorithmSection, env_ids: list[str]
    ) -> tuple[str, Path, dict[str, dict[str, Any]]] | None:
        """(rl_zoo3 algo, config path, env id -> merged entry) of one algorithm of the spec."""
        entry = f"algorithms.{name}"
        algo = name if section.algo is None else section.algo
        if algo not in ALGOS:
            self.problem(
                entry,
                "-" if section.algo is None else "algo",
                f"unknown algorithm {algo!r}; known: {sorted(ALGOS)}{did_you_mean(algo, ALGOS)}",
            )
            return None
        default_config = str(CONFIG_DIR / f"{algo}.yml")
        config_path = Path(section.config if section.config is not None else default_config)
        config_path = config_path.expanduser()
        config = self.config(config_path)
        overrides = section.overrides or {}
        env_overrides = section.env_overrides or {}
        for env_id in env_overrides:
            if env_id not in env_ids:
                self.problem(
                    entry,
                    f"env_overrides.{env_id}",
                    f"not one of the spec's envs{did_you_mean(env_id, env_ids)}",
                )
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
            extra = env_overrides.get(env_id, {})
            merged = deep_merge(deep_merge(base, overrides), extra)
            if overrides or extra:  # the merged entry's problems that the spec's keys cause
                known = {(p.key, p.message) for p in check_entry("", env_id, base, algo)}
                for problem in check_entry("", env_id, merged, algo):
                    if (problem.key, problem.message) not in known:
                        root = problem.key.split(".", 1)[0]
                        where = f"env_overrides.{env_id}" if root in extra else "overrides"
                        self.problem(
                            entry, f"{where}.{problem.key}", f"{problem.message} (for {env_id})"
                        )
            merged_entries[env_id] = merged
        return algo, config_path, merged_entries

    def env_kwargs(
        self, runs: list[RunConfig], algorithms: Mapping[str, AlgorithmSection]
    ) -> dict[str, dict[str, Any]]:
        """Env id -> the env_kwargs of its runs (those of its first algorithm), with a problem
        for each algorithm that runs it with others: one random baseline per env id."""
        first: dict[str, RunConfig] = {}
        for run in runs:
            other = first.setdefault(run.env_id, run)
            if run.env_kwargs == other.env_kwargs or run.seed != other.seed:
                continue  # one problem per algorithm, not per seed
            section = algorithms[run.name]
            extra = (section.env_overrides or {}).get(run.env_id, {})
            key = (
                f"env_overrides.{run.env_id}.env_kwargs"
                if "env_kwargs" in extra
                else "overrides.env_kwargs"
                if "env_kwargs" in (section.overrides or {})
                else "config"  # the config entry's, or none
            )
            self.problem(
                f"algorithms.{run.name}",
                key,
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
        listed = data.get("algorithms")
        if isinstance(listed, list) and all(isinstance(name, str) for name in listed):
            data["algorithms"] = dict.fromkeys(listed)  # names only: every default
        spec = self.section(SpecFile, data, "-")
        if spec is _BAD:
            raise SpecError(self.problems)
        name = self.path.stem if spec.name is None else spec.name
        env_ids = self.envs(spec.envs)
        seeds = spec.seeds if isinstance(spec.seeds, list) else list(range(spec.seeds))
        if len(set(seeds)) != len(seeds):
            self.problem("seeds", "-", f"repeated seeds in {seeds}")
            seeds = list(dict.fromkeys(seeds))
        budgets = self.budget(spec.budget, env_ids)
        runs: list[RunConfig] = []
        for algo_name, section in spec.algorithms.items():
            checked = self.algorithm(algo_name, section, env_ids)
            if checked is None:
                continue
            algo, config_path, entries = checked
            for env_id, merged in entries.items():
                budget = budgets[env_id] or merged.get("n_timesteps")
                if not isinstance(budget, (int, float)) or budget <= 0:
                    self.problem(
                        "budget", env_id, "no budget and no n_timesteps in the config entry"
                    )
                    continue
                hyperparams = {k: v for k, v in merged.items() if k != "n_timesteps"}
                runs += [
                    RunConfig(
                        name=algo_name,
                        algo=algo,
                        env_id=env_id,
                        seed=seed,
                        budget=int(budget),
                        eval_every=spec.eval.every,
                        eval_episodes=spec.eval.episodes,
                        hyperparams=hyperparams,
                        config_file=str(config_path),
                        device=spec.device,
                        episode_log=spec.episode_log,
                    )
                    for seed in seeds
                ]
        # Env by env, seed by seed, every algorithm side by side: a sweep stopped half-way
        # leaves complete comparisons on the first tasks rather than one algorithm everywhere.
        names = list(spec.algorithms)
        runs.sort(key=lambda r: (env_ids.index(r.env_id), seeds.index(r.seed), names.index(r.name)))
        env_kwargs = self.env_kwargs(runs, spec.algorithms)
        if runs_dir is None:
            runs_dir = DEFAULT_RUNS_ROOT / name if spec.runs_dir is None else spec.runs_dir
        if self.problems:
            raise SpecError(self.problems)
        return Spec(
            path=self.path,
            name=name,
            runs_dir=Path(runs_dir).expanduser().resolve(),
            runs=tuple(runs),
            env_ids=tuple(env_ids),
            baseline_episodes=spec.baselines.episodes,
            max_retries=spec.max_retries,
            env_kwargs=env_kwargs,
        )


def load_spec(path: str | Path, runs_dir: str | Path | None = None) -> Spec:
    """Reads and checks the spec file ``path``; ``runs_dir`` overrides its ``runs_dir``.

    Raises :class:`SpecError` listing every problem, each naming the file, entry and key.
    """
    register()  # ddpg_paper in rl_zoo3's ALGOS, ddpg_envs ids in gymnasium's registry
    return _Checker(Path(path)).check(runs_dir)
