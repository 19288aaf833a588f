"""The keyword parameters of constructors, read from their signatures: what the zoo config
checker (:mod:`ddpg_sb3.zoo.validation`) accepts as keys and the harness
(:mod:`ddpg_sb3.bench.baselines`) compares ``env_kwargs`` with. The one walker of signatures.

A class means its ``__init__``, following ``**kwargs`` into the base classes as
``super().__init__(**kwargs)`` does; an env id means its entry point, and for a wrapper entry
point with ``**kwargs`` and an ``env_id`` argument (the pixel ids) the wrapped id's too.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
from collections.abc import Callable, Mapping
from collections.abc import Set as AbstractSet
from typing import Any

import gymnasium as gym
from gymnasium.envs.registration import load_env_creator


@dataclasses.dataclass(frozen=True)
class Parameters:
    """The keyword parameters of a callable."""

    types: dict[str, Any]  # name -> annotation (``Any`` when unknown)
    open_ended: bool  # takes **kwargs whose names cannot be known
    defaults: dict[str, Any] = dataclasses.field(default_factory=dict)  # where there is one

    def unknown(self, key: str) -> bool:
        return not self.open_ended and key not in self.types


def annotation(func: Callable[..., Any], param: inspect.Parameter) -> Any:
    """The annotation of one parameter, evaluated alone: ``typing.get_type_hints`` fails on a
    whole signature when one annotation has an unresolvable forward reference (SB3's ``GymEnv``
    refers to ``"VecEnv"``). ``Any`` when it cannot be evaluated."""
    found = param.annotation
    if found is param.empty:
        return Any
    if isinstance(found, str):  # modules with ``from __future__ import annotations``
        try:
            return eval(found, getattr(func, "__globals__", {}))
        except Exception:
            return Any
    return found


def parameters(func: Callable[..., Any], skip: AbstractSet[str] = frozenset()) -> Parameters:
    """Keyword parameters of ``func`` (see the module docstring), without those in ``skip``."""
    types: dict[str, Any] = {}
    defaults: dict[str, Any] = {}
    targets = (
        [c.__init__ for c in func.__mro__ if "__init__" in vars(c)]
        if isinstance(func, type)
        else [func]
    )
    for target in targets:
        open_ended = False
        for name, param in inspect.signature(target).parameters.items():
            if param.kind is param.VAR_KEYWORD:
                open_ended = True
            elif param.kind is not param.VAR_POSITIONAL and name not in skip:
                types.setdefault(name, annotation(target, param))
                if param.default is not param.empty:
                    defaults.setdefault(name, param.default)
        if not open_ended:
            return Parameters(types, open_ended=False, defaults=defaults)
    return Parameters(types, open_ended=True, defaults=defaults)


#: Keywords that ``gym.make`` takes itself, beside the entry point's.
GYM_MAKE_KEYWORDS: dict[str, Any] = {"max_episode_steps": int | None}


def env_parameters(env_id: str) -> Parameters | None:
    """Keyword parameters of the entry point of ``env_id``, their defaults overridden by the
    registered kwargs, and ``gym.make``'s ``max_episode_steps`` (default: the registered time
    limit); a wrapper's (see the module docstring) merged over its wrapped id's. None when the
    entry point is not importable here."""
    spec = gym.spec(env_id)
    creator = spec.entry_point
    if isinstance(creator, str):
        try:
            creator = load_env_creator(creator)
        except (ImportError, AttributeError):
            creator = None
    if creator is None:  # not importable here, or a vector-only registration
        return None
    found = parameters(creator, skip={"self"})
    # gym.make's own keyword: the time limit (HER setups shorten episodes with it).
    found = dataclasses.replace(
        found,
        types={**found.types, **GYM_MAKE_KEYWORDS},
        defaults={**found.defaults, **spec.kwargs, "max_episode_steps": spec.max_episode_steps},
    )
    inner_id = spec.kwargs.get("env_id")
    if found.open_ended and isinstance(inner_id, str) and inner_id in gym.registry:
        inner = env_parameters(inner_id)
        if inner is not None:
            return Parameters(
                {**inner.types, **found.types},
                inner.open_ended,
                {**inner.defaults, **found.defaults},
            )
    return found


def _as_json(value: Any) -> Any:
    """``value`` as a YAML or JSON record reads it back (tuples as lists)."""
    return json.loads(json.dumps(value, sort_keys=True, default=repr))


def builds_registered_env(env_id: str, env_kwargs: Mapping[str, Any] | None) -> bool:
    """Whether ``gym.make(env_id, **env_kwargs)`` builds the registered env: every key is a
    parameter whose registered value (its default, or the registration's kwargs) it repeats."""
    if not env_kwargs:
        return True
    found = env_parameters(env_id)
    if found is None:
        return False
    return all(
        key in found.defaults and _as_json(found.defaults[key]) == _as_json(value)
        for key, value in env_kwargs.items()
    )
