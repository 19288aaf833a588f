"""The random baseline of an env is measured on the env its runs train on (their ``env_kwargs``),
and a runs folder never normalizes one env id by a baseline of another variant of it."""

from __future__ import annotations

import io
import sys
from collections.abc import Callable
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from ddpg_sb3.bench import SpecError, load_spec, plan, run_sweep
from ddpg_sb3.bench.baselines import (
    random_baselines,
    random_policy_returns,
    runs_env_kwargs,
    write_random_baseline,
)
from ddpg_sb3.bench.report import write_report
from ddpg_sb3.bench.store import BaselineCache, RunStore

PENDULUM = "Pendulum-v1"  # PendulumEnv(g=10.0): gravity, a cheap constructor knob
WEAK_GRAVITY = {"g": 2.0}


def spec_problems(path: Path) -> list[str]:
    with pytest.raises(SpecError) as info:
        load_spec(path)
    return [str(p) for p in info.value.problems]


def plan_problems(path: Path) -> list[str]:
    with pytest.raises(SpecError) as info:
        plan(load_spec(path))
    return [str(p) for p in info.value.problems]


@pytest.fixture
def td3_spec(pendulum_spec: Callable[..., Path], tmp_path: Path) -> Callable[..., Path]:
    """The Pendulum spec with the given algorithm entries (each with the tiny td3 config), in
    the file ``file``."""

    def spec(file: str = "spec.yml", seeds: int = 1, **entries: dict[str, Any]) -> Path:
        config = str(tmp_path / "td3.yml")  # written by pendulum_spec
        algorithms = {name: {"algo": "td3", "config": config, **e} for name, e in entries.items()}
        path = pendulum_spec(algorithms=algorithms, seeds=seeds)
        return path.rename(path.with_name(file))

    return spec


def test_the_baseline_is_measured_with_the_env_kwargs(tmp_path: Path) -> None:
    default = BaselineCache(tmp_path / "default")
    weak = BaselineCache(tmp_path / "weak")
    write_random_baseline(PENDULUM, str(default.folder), 2)
    write_random_baseline(PENDULUM, str(weak.folder), 2, env_kwargs=WEAK_GRAVITY)
    plain, other = default.read(PENDULUM), weak.read(PENDULUM)
    assert plain is not None and other is not None
    assert plain["env_kwargs"] == {} and other["env_kwargs"] == WEAK_GRAVITY
    # The same seed and actions on another pendulum: other returns, those of that pendulum.
    assert other["returns"] != plain["returns"]
    assert other["returns"] == random_policy_returns(PENDULUM, 2, env_kwargs=WEAK_GRAVITY)


def test_arm_reacher_baseline_uses_the_goal_radius() -> None:
    # 2 episodes of 1000 steps: the default 0.2 m sphere is seldom reached at random, a 0.5 m
    # one often (+0.1 per step inside).
    default = random_policy_returns("ddpg_envs/ArmReacher-v0", 2)
    wide = random_policy_returns("ddpg_envs/ArmReacher-v0", 2, env_kwargs={"goal_radius": 0.5})
    assert sum(wide) > sum(default)


def test_runs_of_one_env_with_different_env_kwargs_are_refused(
    td3_spec: Callable[..., Path],
) -> None:
    gravity = {"overrides": {"env_kwargs": WEAK_GRAVITY}}
    (problem,) = spec_problems(td3_spec(seeds=2, td3={}, td3_weak=gravity))  # one, not per seed
    assert "entry 'algorithms.td3_weak': key 'overrides.env_kwargs'" in problem
    assert f"env_kwargs {WEAK_GRAVITY!r} for {PENDULUM}, but algorithms.td3 runs it with {{}}" in (
        problem
    )
    assert "another spec with another runs_dir" in problem
    per_env = {"env_overrides": {PENDULUM: {"env_kwargs": WEAK_GRAVITY}}}
    (problem,) = spec_problems(td3_spec(td3={}, td3_weak=per_env))
    assert f"key 'env_overrides.{PENDULUM}.env_kwargs'" in problem
    # The same env_kwargs in every algorithm: one variant of the task, one baseline.
    spec = load_spec(td3_spec(td3=gravity, td3_again=gravity))
    assert spec.env_kwargs == {PENDULUM: WEAK_GRAVITY}
    assert all(run.env_kwargs == WEAK_GRAVITY for run in spec.runs)
    assert load_spec(td3_spec(td3={})).env_kwargs == {PENDULUM: {}}


def test_a_cached_baseline_with_other_env_kwargs_is_refused(
    td3_spec: Callable[..., Path],
) -> None:
    plain = td3_spec("plain.yml", td3={})
    weak = td3_spec("weak.yml", td3={"overrides": {"env_kwargs": WEAK_GRAVITY}})
    cache = BaselineCache(load_spec(plain).runs_dir / "baselines")
    # A record written before the key existed was measured with none: fine without env_kwargs.
    cache.write(PENDULUM, {"env": PENDULUM, "episodes": 2, "mean": -1200.0})
    assert len(plan(load_spec(plain))) == 1
    (problem,) = plan_problems(weak)
    assert f"entry 'baselines': key '{PENDULUM}'" in problem
    assert (
        f"the runs folder holds a random baseline of {PENDULUM} measured with env_kwargs {{}}"
        in problem
    )
    assert str(cache.path(PENDULUM)) in problem and "use another runs_dir" in problem
    # And the other way round.
    cache.write(PENDULUM, {"env": PENDULUM, "episodes": 2, "mean": -1100.0, "env_kwargs": {"g": 2}})
    assert len(plan(load_spec(weak))) == 1
    (problem,) = plan_problems(plain)
    assert "measured with env_kwargs {'g': 2}" in problem and "the spec's runs use {}" in problem
    # The report does not reuse it for runs of the default pendulum either.
    with pytest.raises(ValueError, match="was measured with env_kwargs"):
        random_baselines([PENDULUM], cache.folder, 2, {PENDULUM: {}})


class _Ref:
    """A finished task's object ref: hashable, as Ray's (run_sweep keys a dict by them)."""

    def __init__(self, value: Any) -> None:
        self.value = value


class _FakeRay:
    """Ray's calls run_sweep makes, run in this process at once (a local Ray takes seconds)."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple[Any, ...], dict[str, Any]]] = []

    def is_initialized(self) -> bool:
        return True  # so run_sweep neither starts nor stops it

    def remote(self, **options: Any) -> Callable[[Callable[..., Any]], Any]:
        def wrap(function: Callable[..., Any]) -> Any:
            def call(*args: Any, **kwargs: Any) -> _Ref:
                self.calls.append((function.__name__, args, kwargs))
                return _Ref(function(*args, **kwargs))

            return SimpleNamespace(remote=call)

        return wrap

    def wait(
        self, refs: list[_Ref], num_returns: int, timeout: float
    ) -> tuple[list[_Ref], list[_Ref]]:
        return refs[:num_returns], refs[num_returns:]

    def get(self, ref: _Ref) -> Any:
        return ref.value


def test_the_sweep_measures_the_baseline_with_the_spec_env_kwargs(
    td3_spec: Callable[..., Path], monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = load_spec(td3_spec(td3={"overrides": {"env_kwargs": WEAK_GRAVITY}}))
    (run,) = spec.runs
    store = RunStore(spec.runs_dir / run.key)  # finished: only the baseline is left to do
    store.write_config(run.record(), "test")
    store.mark_done({"steps": run.budget})
    fake = _FakeRay()
    monkeypatch.setitem(sys.modules, "ray", fake)
    assert run_sweep(spec, out=io.StringIO()).ok
    assert [(name, kwargs) for name, _, kwargs in fake.calls] == [
        ("write_random_baseline", {"env_kwargs": WEAK_GRAVITY})
    ]
    record = BaselineCache(spec.runs_dir / "baselines").read(PENDULUM)
    assert record is not None and record["env_kwargs"] == WEAK_GRAVITY
    assert record["returns"] == random_policy_returns(PENDULUM, 2, env_kwargs=WEAK_GRAVITY)


def test_the_report_measures_a_missing_baseline_with_the_runs_env_kwargs(
    td3_spec: Callable[..., Path],
) -> None:
    spec = load_spec(td3_spec(td3={"overrides": {"env_kwargs": WEAK_GRAVITY}}))
    (run,) = spec.runs
    store = RunStore(spec.runs_dir / run.key)
    store.write_config(run.record(), "test")
    for step, value in ((0, -1200.0), (400, -300.0)):
        row = {"algo": run.name, "env": PENDULUM, "seed": 0, "step": step, "return": value}
        store.append_evaluation(
            {**row, "return_std": 1.0, "episodes": 2, "episode_length": 200, "wall_time_s": 1}
        )
    store.mark_done({"steps": run.budget})
    assert runs_env_kwargs([store.folder]) == {PENDULUM: WEAK_GRAVITY}
    write_report(spec.runs_dir, reps=20, baseline_episodes=2)
    record = BaselineCache(spec.runs_dir / "baselines").read(PENDULUM)
    assert record is not None and record["env_kwargs"] == WEAK_GRAVITY
    # Runs of one env with two variants in one folder have no baseline to share.
    other = RunStore(spec.runs_dir / "td3_default" / "Pendulum-v1" / "seed_0")
    other.write_config({**run.record(), "hyperparams": {}}, "test")
    with pytest.raises(ValueError, match="runs of Pendulum-v1 use different env_kwargs"):
        runs_env_kwargs([store.folder, other.folder])


def test_a_run_evaluates_on_the_env_its_env_kwargs_make(
    td3_spec: Callable[..., Path], tmp_path: Path
) -> None:
    """The config's env_kwargs reach the evaluation env too (rl_zoo3 alone gives them to the
    training env only), gym.make's time limit among them."""
    from ddpg_sb3.bench import execute_run

    spec = td3_spec(short={"overrides": {"env_kwargs": {"max_episode_steps": 50}}})
    (run,) = load_spec(spec).runs
    execute_run(run, str(tmp_path / "run"))
    rows = RunStore(tmp_path / "run").evaluations()
    assert rows and all(r["episode_length"] == 50.0 for r in rows)  # Pendulum's own limit: 200
