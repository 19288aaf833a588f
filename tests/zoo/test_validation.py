"""Bad configs stop before training with an error naming the file, the entry and the key."""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import ddpg_envs  # noqa: F401
from ddpg_sb3 import PaperDDPG
from ddpg_sb3.zoo.algos import ALGO_NAME, register
from ddpg_sb3.zoo.validation import ConfigError, Problem, accepts, validate_config

register()

REPO = Path(__file__).resolve().parents[2]
ENV = "ddpg_envs/CartpoleSwingup-v0"
GOOD = {"n_timesteps": 1000, "policy": "PaperMlpPolicy"}


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.yml"
    path.write_text(textwrap.dedent(text))
    return path


def problems(path: Path, algo: str = ALGO_NAME) -> list[Problem]:
    with pytest.raises(ConfigError) as info:
        validate_config(path, algo)
    # The message carries every problem with its file, entry and key.
    for problem in info.value.problems:
        assert str(problem) in str(info.value)
        assert str(path) in str(problem) and repr(problem.entry) in str(problem)
    return info.value.problems


def only(found: list[Problem], key: str) -> Problem:
    assert [p.key for p in found] == [key], found
    return found[0]


@pytest.mark.parametrize(
    ("line", "key", "words"),
    [
        ("batch_sise: 64", "batch_sise", ["unknown key", "did you mean 'batch_size'"]),
        ("tau: fast", "tau", ["wrong type", "float", "str"]),
        ("batch_size: 6.5", "batch_size", ["wrong type", "int"]),
        ("train_freq: [1, 2]", "train_freq", ["wrong type"]),
        ("actor_learning_rate: lin_x", "actor_learning_rate", ["lin_0.001"]),
        ("seed: 3", "seed", ["--seed"]),
        ("n_envs: two", "n_envs", ["wrong type"]),
        ("policy_kwargs: 'dict(batch_norm=False)'", "policy_kwargs", ["mapping"]),
        ("policy_kwargs: {batch_norm: 1}", "policy_kwargs.batch_norm", ["wrong type", "bool"]),
        (
            "policy_kwargs: {net_arc: [64]}",
            "policy_kwargs.net_arc",
            ["unknown key", "PaperMlpPolicy"],
        ),
        ("env_kwargs: {colour: red}", "env_kwargs.colour", ["unknown key", ENV]),
        ("env_kwargs: {sparse: 3}", "env_kwargs.sparse", ["wrong type", "bool"]),
        ("noise_type: ornstein-uhlenbeck\n          noise_std: 0.2", "noise_type", ["dt=0.01"]),
        ("action_noise: {type: ornstein-uhlenbeck, mu: 1}", "action_noise", ["unknown key 'mu'"]),
        ("action_noise: 0.2", "action_noise", ["wrong type"]),
        ("policy: NoSuchPolicy", "policy", ["unknown policy"]),
    ],
)
def test_bad_key_is_named(tmp_path: Path, line: str, key: str, words: list[str]) -> None:
    path = write(
        tmp_path,
        f"""\
        {ENV}:
          n_timesteps: 1000
          policy: PaperMlpPolicy
          {line}
        """,
    )
    problem = only(problems(path), key)
    assert problem.file == str(path) and problem.entry == ENV
    for word in words:
        assert word in problem.message, problem


def test_unregistered_id_is_named(tmp_path: Path) -> None:
    path = write(
        tmp_path, "ddpg_envs/CartpoleSwingp-v0:\n  n_timesteps: 10\n  policy: PaperMlpPolicy\n"
    )
    problem = only(problems(path), "-")
    assert problem.entry == "ddpg_envs/CartpoleSwingp-v0"
    assert "not a registered environment id" in problem.message
    assert "did you mean 'ddpg_envs/CartpoleSwingup-v0'" in problem.message


def test_stock_algorithm_keys_come_from_its_constructor(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        f"""\
        {ENV}:
          n_timesteps: 1000
          policy: MlpPolicy
          policy_delay: 2
          target_policy_noise: 0.2
          actor_learning_rate: 0.001
        """,
    )
    # SB3's DDPG fixes TD3's policy_delay and target_policy_noise; actor_learning_rate is
    # ddpg_paper's only.
    assert [p.key for p in problems(path, "ddpg")] == [
        "policy_delay",
        "target_policy_noise",
        "actor_learning_rate",
    ]
    assert [p.key for p in problems(path, "td3")] == ["actor_learning_rate"]


def test_schedule_strings_are_checked_where_rl_zoo3_converts_them(tmp_path: Path) -> None:
    path = write(
        tmp_path, f"{ENV}:\n  n_timesteps: 1000\n  policy: MlpPolicy\n  learning_rate: lin_x\n"
    )
    problem = only(problems(path, "td3"), "learning_rate")
    assert "a schedule string must look like 'lin_0.001'" in problem.message
    path.write_text(
        f"{ENV}:\n  n_timesteps: 1000\n  policy: MlpPolicy\n  learning_rate: lin_1e-3\n"
    )
    validate_config(path, "td3")


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"learning_rate": 0.001}, "pass actor_learning_rate and critic_learning_rate"),
        ({"actor_learning_rate": "fast"}, "must look like 'lin_1e-4', got 'fast'"),
    ],
)
def test_what_paper_ddpg_checks_is_left_to_it(
    tmp_path: Path, kwargs: dict[str, object], words: str
) -> None:
    """PaperDDPG's own checks, with their own clear messages, stop the run when the model is
    built, before any step; the config check does not repeat them."""
    lines = "".join(f"\n  {key}: {value}" for key, value in kwargs.items())
    validate_config(
        write(tmp_path, f"{ENV}:\n  n_timesteps: 1000\n  policy: PaperMlpPolicy{lines}\n"),
        ALGO_NAME,
    )
    with pytest.raises((TypeError, ValueError), match=re.escape(words)):
        PaperDDPG("PaperMlpPolicy", ENV, **kwargs)


def test_missing_required_keys(tmp_path: Path) -> None:
    path = write(tmp_path, f"{ENV}:\n  batch_size: 64\n")
    assert sorted(p.key for p in problems(path)) == ["n_timesteps", "policy"]


def test_annotation_reading() -> None:
    assert accepts(int | None, None) and not accepts(int, True) and accepts(float, 3)
    assert accepts(int | tuple[int, str], [4, "episode"]) and not accepts(tuple[int, str], [4])
    assert accepts(dict[str, list[int]], {"pi": [64, 64]}) and not accepts(list[int], [1.5])


def test_cli_stops_before_training(tmp_path: Path) -> None:
    path = write(tmp_path, f"{ENV}:\n  n_timesteps: 1000\n  policy: PaperMlpPolicy\n  gama: 0.9\n")
    logs = tmp_path / "logs"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "ddpg_sb3.zoo",
            "train",
            "--algo",
            ALGO_NAME,
            "--env",
            ENV,
            "-conf",
            str(path),
            "-f",
            str(logs),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2
    assert f"{path}: entry '{ENV}': key 'gama': unknown key" in result.stderr
    assert "did you mean 'gamma'" in result.stderr
    assert "Traceback" not in result.stderr
    assert not logs.exists()  # rl_zoo3 never started: no run folder, no env, no model


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["check", "--algo", "tdd3", "FILE"], "unknown algorithm 'tdd3'"),
        (["train", "--algo", ALGO_NAME, "--env", ENV, "-conf", "MISSING"], "cannot read the file"),
    ],
)
def test_cli_bad_algorithm_or_file_is_named(tmp_path: Path, args: list[str], message: str) -> None:
    path = write(tmp_path, f"{ENV}:\n  n_timesteps: 1000\n  policy: PaperMlpPolicy\n")
    args = [{"FILE": str(path), "MISSING": str(tmp_path / "none.yml")}.get(a, a) for a in args]
    result = subprocess.run(
        [sys.executable, "-m", "ddpg_sb3.zoo", *args],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode != 0
    assert message in result.stderr
    assert "Traceback" not in result.stderr
