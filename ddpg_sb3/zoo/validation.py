"""Checks a zoo YAML file before rl_zoo3 sees it: unknown keys, wrong types, unregistered ids.

rl_zoo3 reads a hyper-parameter file, removes the keys it handles itself (``n_timesteps``,
``n_envs``, ``normalize``, ``env_kwargs``, ``noise_type``, ...) and passes the rest to the
algorithm's constructor, so a typo surfaces as a ``TypeError`` deep inside SB3 after the env was
built, or not at all (a misspelled ``env_kwargs`` key of an env with ``**kwargs``). Here the valid
keys are derived from the same places rl_zoo3 sends them:

- entry keys: rl_zoo3's own keys (:data:`ZOO_KEYS`) plus the parameters of the algorithm's
  ``__init__``, minus those rl_zoo3 passes itself (``env``, ``seed``, ``device``, ...);
- ``policy_kwargs``: the parameters of the policy class the entry's ``policy`` names;
- ``replay_buffer_kwargs``: the parameters of the replay buffer class;
- ``env_kwargs``: the parameters of the env's entry point;

and the types from their annotations (``int``, ``float | Schedule``, ``list[int] | None``, ...),
read with the YAML conversions rl_zoo3 applies (``"lin_1e-3"`` schedules, lists for tuples).
Values the constructors reject themselves with a clear message (``learning_rate`` for
``ddpg_paper``, a rate string not of the form ``lin_<x>``) are left to them.

Every problem names the file, the entry and the key (:class:`ddpg_sb3.problems.Problem`);
:class:`ConfigError` lists all of them. The signatures are read by :mod:`ddpg_sb3.signatures`.
"""

from __future__ import annotations

import collections.abc
import dataclasses
import inspect
import re
import types
import typing
from pathlib import Path
from typing import Any

import gymnasium as gym
import rl_zoo3.exp_manager
import yaml
from rl_zoo3.utils import ALGOS, get_class_by_name
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.buffers import ReplayBuffer

from ddpg_sb3.problems import Problem, ProblemsError, did_you_mean
from ddpg_sb3.signatures import Parameters, env_parameters, parameters
from ddpg_sb3.zoo.algos import ALGO_NAME, NORMAL_NOISE, OU_NOISE, noise_mapping_errors
from ddpg_sb3.zoo.config_files import TASK_RECIPE_FILES

# Keys rl_zoo3's ExperimentManager consumes itself, with the YAML types it accepts.
ZOO_KEYS: dict[str, Any] = {
    "n_timesteps": int | float,
    "n_envs": int,
    "normalize": bool | dict,
    "env_kwargs": dict,
    "monitor_kwargs": dict,
    "frame_stack": int,
    "env_wrapper": str | list | dict | None,
    "vec_env_wrapper": str | list | dict | None,
    "callback": str | list | dict | None,
    "noise_type": str | None,
    "noise_std": float,
}
REQUIRED_KEYS = ("n_timesteps", "policy")
# Constructor parameters rl_zoo3 fills from the command line: a YAML value would be passed twice.
PASSED_BY_ZOO = {
    "env": "the environment comes from --env",
    "seed": "set it with --seed",
    "verbose": "set it with --verbose",
    "device": "set it with --device",
    "tensorboard_log": "set it with -tb/--tensorboard-log",
    "_init_setup_model": "private to SB3",
}
# The schedule strings rl_zoo3 (and PaperDDPG) turn into linear schedules.
SCHEDULE_RE = re.compile(r"^lin_[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
NOISE_TYPES = (NORMAL_NOISE, OU_NOISE)
# Entries rl_zoo3 looks up besides env ids.
SPECIAL_ENTRIES = ("default", "atari")
# Parameters of these constructors that SB3 fills itself.
SPACES = {"self", "observation_space", "action_space"}
POLICY_POSITIONAL = {*SPACES, "lr_schedule"}
BUFFER_POSITIONAL = {*SPACES, "buffer_size", "device", "n_envs", "optimize_memory_usage", "env"}


class ConfigError(ProblemsError):
    """A zoo config file has problems; ``problems`` lists them all."""

    what = "zoo config"


def type_name(tp: Any) -> str:
    """A readable name of an annotation."""
    if tp is type(None):
        return "null"
    if isinstance(tp, type) and not typing.get_args(tp):
        return tp.__name__
    return str(tp).replace("typing.", "").replace("collections.abc.", "")


def accepts(tp: Any, value: Any) -> bool:
    """Whether the YAML value ``value`` fits the annotation ``tp`` (after rl_zoo3's conversions:
    lists become tuples, ``"lin_<x>"`` strings become schedules). Annotations that YAML cannot
    express (a class, an object) reject every value; unknown typing constructs accept all."""
    if tp is Any or tp is inspect.Parameter.empty:
        return True
    if isinstance(tp, typing.TypeVar):
        return tp.__bound__ is None or accepts(tp.__bound__, value)
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        return any(accepts(arg, value) for arg in args)
    if origin is typing.Literal:
        return value in args
    if tp is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if tp is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if origin is collections.abc.Callable or tp is collections.abc.Callable:
        # A schedule: rl_zoo3 and PaperDDPG read "lin_<initial value>".
        return isinstance(value, str) and SCHEDULE_RE.match(value) is not None
    if origin is type:
        return False  # a class: YAML holds no classes (rl_zoo3 converts only specific keys)
    if origin in (tuple, list, collections.abc.Sequence) or tp in (tuple, list):
        if not isinstance(value, list):
            return False
        if origin is tuple and args and args[-1] is not Ellipsis:
            return len(value) == len(args) and all(map(accepts, args, value))
        return not args or all(accepts(args[0], v) for v in value)
    if origin in (dict, collections.abc.Mapping) or tp in (dict, collections.abc.Mapping):
        if not isinstance(value, dict):
            return False
        return len(args) != 2 or all(accepts(args[1], v) for v in value.values())
    if isinstance(tp, type):
        return isinstance(value, tp)  # str, bool, None (NoneType), ...
    return True


def _type_problem(tp: Any, value: Any) -> str:
    return f"wrong type: expected {type_name(tp)}, got {type(value).__name__} {value!r}"


def _value_problem(tp: Any, value: Any) -> str | None:
    """What is wrong with the YAML ``value`` for the annotation ``tp``; None when nothing."""
    if isinstance(value, str) and accepts(tp, "lin_0.001") and not SCHEDULE_RE.match(value):
        # Where a schedule is accepted, a "lin_" string is one, as is a string of no other type.
        if value.startswith("lin_") or not accepts(tp, value):
            return f"a schedule string must look like 'lin_0.001', got {value!r}"
    return None if accepts(tp, value) else _type_problem(tp, value)


def _zoo_eval(expression: str) -> Any:
    """``expression`` evaluated as rl_zoo3 evaluates ``replay_buffer_class``."""
    return eval(expression, vars(rl_zoo3.exp_manager))


@dataclasses.dataclass
class _EntryChecker:
    """Checks one entry (a mapping) of one file for one algorithm."""

    file: str
    entry: str
    algo: str
    algo_class: type[BaseAlgorithm]
    hyperparams: dict[str, Any]
    problems: list[Problem] = dataclasses.field(default_factory=list)

    def problem(self, key: str, message: str) -> None:
        self.problems.append(Problem(self.file, self.entry, key, message))

    def check(self) -> list[Problem]:
        skip = {"self", "policy_kwargs", *PASSED_BY_ZOO}
        accepted = {**parameters(self.algo_class, skip=skip).types, **ZOO_KEYS}
        for key in REQUIRED_KEYS:
            if key not in self.hyperparams:
                self.problem(key, "missing (rl_zoo3 needs it)")
        for key, value in self.hyperparams.items():
            key = str(key)
            special = getattr(self, f"check_{key}", None)
            if key in PASSED_BY_ZOO:
                self.problem(key, f"not allowed in a config: {PASSED_BY_ZOO[key]}")
            elif special is not None:
                special(value)
            elif key not in accepted:
                hint = did_you_mean(key, accepted)
                self.problem(key, f"unknown key for {self.algo} ({self.algo_class.__name__}){hint}")
            elif (problem := _value_problem(accepted[key], value)) is not None:
                self.problem(key, problem)
        if "noise_type" in self.hyperparams and "noise_std" not in self.hyperparams:
            self.problem("noise_std", "missing: rl_zoo3 needs it with noise_type")
        return self.problems

    def resolve_policy(self, name: str) -> type | None:
        if "." not in name:
            return self.algo_class.policy_aliases.get(name)
        try:
            return get_class_by_name(name)
        except (ImportError, AttributeError, ValueError):
            return None

    def check_policy(self, value: Any) -> None:
        if not isinstance(value, str):
            self.problem("policy", _type_problem(str, value))
        elif self.resolve_policy(value) is None:
            known = sorted(self.algo_class.policy_aliases)
            self.problem(
                "policy",
                f"unknown policy {value!r} for {self.algo}; known: {known} or a dotted class path",
            )

    def check_policy_kwargs(self, value: Any) -> None:
        # The entry's policy (check_policy reports it when it does not resolve).
        name = self.hyperparams.get("policy")
        policy = self.resolve_policy(name) if isinstance(name, str) else None
        accepted = None if policy is None else parameters(policy, skip=POLICY_POSITIONAL)
        note = " (write a YAML mapping, not a string to eval)"
        self._check_kwargs("policy_kwargs", value, accepted, getattr(policy, "__name__", ""), note)

    def check_replay_buffer_class(self, value: Any) -> None:
        if not isinstance(value, str):
            self.problem("replay_buffer_class", _type_problem(str, value))
            return
        try:
            buffer = _zoo_eval(value)
        except Exception as exc:
            self.problem("replay_buffer_class", f"rl_zoo3 cannot evaluate {value!r}: {exc}")
            return
        if not (isinstance(buffer, type) and issubclass(buffer, ReplayBuffer)):
            self.problem("replay_buffer_class", f"{value!r} is not a replay buffer class")

    def check_replay_buffer_kwargs(self, value: Any) -> None:
        name = self.hyperparams.get("replay_buffer_class")
        try:
            buffer = _zoo_eval(name) if isinstance(name, str) else ReplayBuffer
        except Exception:  # reported by check_replay_buffer_class
            buffer = None
        accepted = parameters(buffer, skip=BUFFER_POSITIONAL) if isinstance(buffer, type) else None
        self._check_kwargs("replay_buffer_kwargs", value, accepted, getattr(buffer, "__name__", ""))

    def check_env_kwargs(self, value: Any) -> None:
        accepted = env_parameters(self.entry) if self.entry in gym.registry else None
        self._check_kwargs("env_kwargs", value, accepted, self.entry)

    def _check_kwargs(
        self, key: str, value: Any, accepted: Parameters | None, owner: str, note: str = ""
    ) -> None:
        """A mapping of keyword arguments for ``owner``, whose parameters are ``accepted``
        (None where they cannot be known: then only the mapping is checked)."""
        if not isinstance(value, dict):
            self.problem(key, _type_problem(dict, value) + note)
            return
        if accepted is None:
            return
        for name, item in value.items():
            if accepted.unknown(name):
                hint = did_you_mean(str(name), accepted.types)
                self.problem(f"{key}.{name}", f"unknown key for {owner}{hint}")
            elif (problem := _value_problem(accepted.types.get(name, Any), item)) is not None:
                self.problem(f"{key}.{name}", problem)

    def check_action_noise(self, value: Any) -> None:
        if self.algo != ALGO_NAME:
            self.problem(
                "action_noise",
                "plain rl_zoo3 passes this value unconverted: use noise_type and noise_std",
            )
        elif value is None or value == "paper":
            return
        elif not isinstance(value, dict):
            self.problem(
                "action_noise",
                f"wrong type: expected a mapping like {{type: {OU_NOISE}, sigma: 0.2}}, 'paper' "
                f"or null, got {type(value).__name__} {value!r}",
            )
        else:
            for message in noise_mapping_errors(value):
                self.problem("action_noise", message)

    def check_noise_type(self, value: Any) -> None:
        if value is not None and value not in NOISE_TYPES:
            self.problem("noise_type", f"must be one of {NOISE_TYPES} or null, got {value!r}")
        elif value == OU_NOISE and self.algo == ALGO_NAME:
            self.problem(
                "noise_type",
                "rl_zoo3 builds this OU noise with dt=0.01, not the paper's dt=1: leave "
                "action_noise out (PaperDDPG's default) or write "
                f"action_noise: {{type: {OU_NOISE}, sigma: 0.2}}",
            )


def check_entry(file: str, entry: str, hyperparams: Any, algo: str) -> list[Problem]:
    """Problems of one entry of ``file`` for ``algo`` (a key of rl_zoo3's ``ALGOS``)."""
    if entry not in gym.registry and entry not in SPECIAL_ENTRIES:
        hint = did_you_mean(entry, gym.registry)
        return [Problem(file, entry, "-", f"{entry!r} is not a registered environment id{hint}")]
    if not isinstance(hyperparams, dict):
        message = f"an entry must be a mapping of keys, got {type(hyperparams).__name__}"
        return [Problem(file, entry, "-", message)]
    return _EntryChecker(file, entry, algo, ALGOS[algo], hyperparams).check()


def load_config(path: str | Path) -> dict[str, Any]:
    """The entries of a zoo YAML file; :class:`ConfigError` when it cannot be read as one."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError([Problem(str(path), "-", "-", f"cannot read the file: {exc}")]) from None
    if not isinstance(data, dict):
        raise ConfigError(
            [Problem(str(path), "-", "-", "the file must be a mapping of env ids to entries")]
        )
    return data


def validate_config(
    path: str | Path, algo: str, entries: list[str] | None = None
) -> dict[str, Any]:
    """Checks every entry of the zoo YAML file ``path`` (or only ``entries``) for ``algo``;
    returns the entries, raises :class:`ConfigError` listing every problem."""
    if algo not in ALGOS:
        message = f"unknown algorithm {algo!r}; known: {sorted(ALGOS)}{did_you_mean(algo, ALGOS)}"
        raise ConfigError([Problem(str(path), "-", "-", message)])
    data = load_config(path)
    problems: list[Problem] = []
    for entry, hyperparams in data.items():
        if entries is None or entry in entries:
            problems += check_entry(str(path), str(entry), hyperparams, algo)
    if problems:
        raise ConfigError(problems)
    return data


def algo_of(path: str | Path) -> str:
    """The algorithm a config file is for, from its name (``zoo_configs/td3.yml`` -> ``td3``,
    ``ddpg_armreacher.yml`` -> ``ddpg_paper``: see ``config_files.TASK_RECIPE_FILES``)."""
    stem = Path(path).stem
    return TASK_RECIPE_FILES.get(stem, stem)
