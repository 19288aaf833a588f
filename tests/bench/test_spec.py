"""Spec checks: every problem is reported before anything starts, naming file, entry and key."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from ddpg_sb3.bench import SUITES, SpecError, load_spec
from ddpg_sb3.bench.spec import CONFIG_DIR, deep_merge

REPO = Path(__file__).resolve().parents[2]


def problems(path: Path) -> list[str]:
    with pytest.raises(SpecError) as info:
        load_spec(path)
    return [str(p) for p in info.value.problems]


def test_valid_spec_expands_suites_seeds_budgets_and_overrides(
    write_yaml: Callable[[str, Any], Path], tmp_path: Path
) -> None:
    path = write_yaml(
        "ok.yml",
        {
            "algorithms": {
                "ddpg_paper": {"overrides": {"policy_kwargs": {"batch_norm": False}}},
                "td3_short": {"algo": "td3", "overrides": {"learning_starts": 1000}},
            },
            "envs": ["jenga", "ddpg_envs/CartpoleBalance-v0"],
            "seeds": [3, 5],
            "budget": {"default": 1000, "ddpg_envs/CartpoleBalance-v0": 2000},
            "eval": {"every": 500},
        },
    )
    spec = load_spec(path, runs_dir=tmp_path / "runs")
    assert spec.name == "ok" and spec.runs_dir == tmp_path / "runs"
    env_ids = [*SUITES["jenga"], "ddpg_envs/CartpoleBalance-v0"]
    assert list(spec.env_ids) == env_ids
    assert len(spec.runs) == 2 * len(env_ids) * 2
    paper = next(r for r in spec.runs if r.name == "ddpg_paper" and r.env_id == env_ids[-1])
    # Merged key by key: the config's net_arch and weight decay stay, batch_norm is the spec's.
    assert paper.hyperparams["policy_kwargs"]["batch_norm"] is False
    assert paper.hyperparams["policy_kwargs"]["net_arch"] == [400, 300]
    assert "n_timesteps" not in paper.hyperparams and paper.budget == 2000
    assert paper.config_file == str(CONFIG_DIR / "ddpg_paper.yml")
    td3 = next(r for r in spec.runs if r.name == "td3_short")
    assert td3.algo == "td3" and td3.hyperparams["learning_starts"] == 1000
    assert td3.budget == 1000 and td3.eval_every == 500 and td3.eval_episodes == 5
    assert {r.seed for r in spec.runs} == {3, 5}
    assert len({r.key for r in spec.runs}) == len(spec.runs)


def test_suites_come_from_the_registry() -> None:
    assert "ddpg_envs/CartpoleSwingup-v0" in SUITES["paper-lowdim"]
    assert "ddpg_envs/Jenga-v0" not in SUITES["paper-lowdim"]
    assert "ddpg_envs/CartpoleSwingupPixels-v0" in SUITES["paper-pixels"]
    assert {"ddpg_envs/Jenga-v0", "ddpg_envs/JengaTarget-v0"} <= set(SUITES["jenga"])
    assert set(SUITES["paper-lowdim"]) | set(SUITES["paper-pixels"]) <= set(SUITES["all"])
    assert len(SUITES["paper-lowdim"]) == 9  # the rows of the paper's Table 1


def test_every_problem_names_file_entry_and_key(write_yaml: Callable[[str, Any], Path]) -> None:
    path = write_yaml(
        "bad.yml",
        {
            "algorithm": {},  # typo of algorithms
            "algorithms": {
                "td4": {},
                "td3": {"overrides": {"learning_startz": 10}, "confg": "x"},
                "sac": {"overrides": {"policy_kwargs": {"net_arc": [1]}}},
            },
            "envs": ["ddpg_envs/CartpoleBalanse-v0", "paper-lowdim"],
            "seeds": [0, -1],
            "budget": {"ddpg_envs/Nope-v0": 10},
            "eval": {"every": 0, "episodez": 3},
        },
    )
    found = problems(path)
    text = "\n".join(found)
    assert all(line.startswith(f"{path}: entry ") for line in found)
    expected = [
        "entry '-': key 'algorithm': unknown key",
        "did you mean 'algorithms'?",
        "entry 'algorithms.td4': key '-': unknown algorithm 'td4'",
        "entry 'algorithms.td3': key 'confg': unknown key",
        "entry 'algorithms.td3': key 'overrides.learning_startz': unknown key for td3",
        "did you mean 'learning_starts'?",
        "entry 'algorithms.sac': key 'overrides.policy_kwargs.net_arc': unknown key",
        "entry 'envs': key 'ddpg_envs/CartpoleBalanse-v0': not a registered env id",
        "did you mean 'ddpg_envs/CartpoleBalance-v0'?",
        "entry 'seeds'",
        "entry 'budget': key 'ddpg_envs/Nope-v0': not one of the spec's envs",
        "entry 'eval': key 'every': must be a positive integer",
        "entry 'eval': key 'episodez': unknown key",
    ]
    for piece in expected:
        assert piece in text, f"{piece!r} not in:\n{text}"


def test_wrong_values_name_the_key_and_what_it_must_be(
    write_yaml: Callable[[str, Any], Path],
) -> None:
    env = "ddpg_envs/CartpoleBalance-v0"
    path = write_yaml(
        "bad.yml",
        {
            "name": "a/b",
            "runs_dir": 5,
            "device": 3,
            "max_retries": -1,
            "eval": [1],
            "baselines": {"episodes": 0},
            "budget": {"default": 0},
            "envs": [env],
            "algorithms": {
                "td3": {"overrides": [1], "env_overrides": {env: 3}},
                "sac": 5,
                "x/y": {},
            },
        },
    )
    text = "\n".join(problems(path))
    expected = [
        "entry '-': key 'name': must be a non-empty string without '/', got 'a/b'",
        "entry '-': key 'runs_dir': must be a path, got 5",
        "entry '-': key 'device': must be a string like 'cpu' or 'cuda', got 3",
        "entry '-': key 'max_retries': must be an integer >= 0, got -1",
        "entry 'eval': key '-': must be a mapping with keys ['episodes', 'every']",
        "entry 'baselines': key 'episodes': must be a positive integer, got 0",
        "entry 'budget': key 'default': must be a positive integer, got 0",
        "entry 'algorithms.td3': key 'overrides': must be a mapping, got [1]",
        f"entry 'algorithms.td3': key 'env_overrides.{env}': must be a mapping, got 3",
        "entry 'algorithms.sac': key '-': must be a mapping with keys",
        "entry 'algorithms': key 'x/y': a name must be a non-empty string without '/'",
    ]
    for piece in expected:
        assert piece in text, f"{piece!r} not in:\n{text}"


def test_problems_of_a_config_file_name_that_file(
    write_yaml: Callable[[str, Any], Path],
) -> None:
    config = write_yaml(
        "td3.yml",
        {"ddpg_envs/CartpoleBalance-v0": {"n_timesteps": 10, "policy": "MlpPolicy", "tau": "x"}},
    )
    path = write_yaml(
        "spec.yml",
        {
            "algorithms": {"td3": {"config": str(config)}},
            "envs": ["ddpg_envs/CartpoleBalance-v0", "ddpg_envs/Reacher-v0"],
        },
    )
    text = "\n".join(problems(path))
    assert f"{config}: entry 'ddpg_envs/CartpoleBalance-v0': key 'tau': wrong type" in text
    assert f"{path}: entry 'algorithms.td3': key 'config': {config} has no entry for" in text
    assert "'ddpg_envs/Reacher-v0'" in text


def test_missing_sections_and_unreadable_files(
    write_yaml: Callable[[str, Any], Path], tmp_path: Path
) -> None:
    text = "\n".join(problems(write_yaml("empty.yml", {"seeds": 2})))
    assert "key 'algorithms': missing" in text and "key 'envs': missing" in text
    with pytest.raises(SpecError, match="cannot read the spec"):
        load_spec(tmp_path / "absent.yml")
    with pytest.raises(SpecError, match="a spec must be a mapping"):
        load_spec(write_yaml("list.yml", [1, 2]))


def test_deep_merge_keeps_nested_keys_and_copies() -> None:
    base = {"policy_kwargs": {"net_arch": [400, 300], "batch_norm": True}, "tau": 0.001}
    merged = deep_merge(base, {"policy_kwargs": {"batch_norm": False}, "gamma": 0.9})
    assert merged == {
        "policy_kwargs": {"net_arch": [400, 300], "batch_norm": False},
        "tau": 0.001,
        "gamma": 0.9,
    }
    merged["policy_kwargs"]["net_arch"].append(1)
    assert base["policy_kwargs"]["net_arch"] == [400, 300]


def test_arm_reacher_solved_spec_is_valid(capsys: pytest.CaptureFixture[str]) -> None:
    """The spec of the real run, through the CLI's check (which creates nothing)."""
    from ddpg_sb3.bench.cli import main

    path = REPO / "benchmarks" / "specs" / "arm_reacher_solved.yml"
    runs_dir = REPO / "benchmarks" / "results" / "arm_reacher"
    existed = runs_dir.exists()
    main(["check", str(path)])
    assert f"{path}: OK, 2 runs in {runs_dir}" in capsys.readouterr().out
    assert runs_dir.exists() == existed
    spec = load_spec(path)
    assert spec.runs_dir == runs_dir
    for run in spec.runs:
        assert run.algo == "ddpg_paper" and run.episode_log
        assert run.budget == 500 * 1000 * 20  # 500 episodes of 1000 steps of the 20 arms
        h = run.hyperparams
        assert (h["n_envs"], h["batch_size"], h["buffer_size"]) == (20, 128, 100_000)
        assert (h["train_freq"], h["gradient_steps"], h["critic_max_grad_norm"]) == (20, 10, 1.0)
        assert (h["tau"], h["gamma"]) == (0.001, 0.99)
        assert h["action_noise"] == {
            "type": "ornstein-uhlenbeck",
            "sigma": 0.2,
            "theta": 0.15,
            "dt": 1.0,
        }
        assert h["policy_kwargs"]["critic_weight_decay"] == 0.0
    # The paper's recipe for the same id is left as it was.
    paper = yaml.safe_load((CONFIG_DIR / "ddpg_paper.yml").read_text())["ddpg_envs/ArmReacher-v0"]
    assert paper["batch_size"] == 64 and "critic_max_grad_norm" not in paper


def test_episode_log_is_checked_and_old_folders_resume_without_it(
    write_yaml: Callable[[str, Any], Path],
) -> None:
    base = {"algorithms": {"td3": {}}, "envs": ["ddpg_envs/CartpoleBalance-v0"]}
    text = "\n".join(problems(write_yaml("bad.yml", {**base, "episode_log": "yes"})))
    assert "key 'episode_log': must be true or false, got 'yes'" in text
    (plain,) = load_spec(write_yaml("plain.yml", base)).runs
    (logged,) = load_spec(write_yaml("logged.yml", {**base, "episode_log": True})).runs
    assert not plain.episode_log and logged.episode_log
    # A folder recorded before the key existed had no log: it resumes without one ...
    old = {k: v for k, v in plain.record().items() if k != "episode_log"}
    assert plain.differences(old) == []
    # ... and not with one, which would number its episodes from the resume.
    (difference,) = logged.differences(old)
    assert difference.startswith("episode_log: False in the folder, True in the spec")


def test_folders_recorded_before_the_pre_tanh_default_resume_only_when_it_is_pinned(
    write_yaml: Callable[[str, Any], Path],
) -> None:
    """ddpg_paper's configs spell out actor_pre_tanh_l2 since its default became 0.01; folders
    recorded before have no such key and ran with 0.0."""
    base = {"envs": ["ddpg_envs/CartpoleBalance-v0"]}
    pinned_spec = {**base, "algorithms": {"ddpg_paper": {"overrides": {"actor_pre_tanh_l2": 0.0}}}}
    (pinned,) = load_spec(write_yaml("pinned.yml", pinned_spec)).runs
    (default,) = load_spec(
        write_yaml("default.yml", {**base, "algorithms": {"ddpg_paper": {}}})
    ).runs
    assert default.hyperparams["actor_pre_tanh_l2"] == 0.01
    record = pinned.record()
    old = {**record, "hyperparams": dict(record["hyperparams"])}
    del old["hyperparams"]["actor_pre_tanh_l2"]
    assert pinned.differences(old) == []
    (difference,) = default.differences(old)
    assert difference.startswith("hyperparams:") and "'actor_pre_tanh_l2': 0.01" in difference
