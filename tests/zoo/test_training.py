"""The zoo as a library: ``training.train`` with keyword arguments returns its own run folder,
``evaluate`` reads the final model from it, and the main job's module needs no CLI."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from ddpg_sb3.zoo import training

CONFIG = """\
Pendulum-v1:
  n_timesteps: 50
  policy: MlpPolicy
  learning_starts: 100
  buffer_size: 100
  policy_kwargs: {net_arch: [8]}
"""


def test_train_returns_each_runs_own_folder(tmp_path: Path) -> None:
    conf = tmp_path / "td3.yml"
    conf.write_text(CONFIG)
    runs = [
        training.train(
            "td3", "Pendulum-v1", log_folder=tmp_path, conf_file=conf, eval_freq=-1, seed=seed
        )
        for seed in (0, 1)
    ]
    assert runs == [tmp_path / "td3" / "Pendulum-v1_1", tmp_path / "td3" / "Pendulum-v1_2"]
    assert all((run / "Pendulum-v1.zip").is_file() for run in runs)
    returns, lengths = training.evaluate(runs[1], "td3", "Pendulum-v1", 1, seed=0)
    assert len(returns) == 1 and lengths == [200]


def test_the_main_job_imports_neither_the_cli_nor_rl_zoo3s_scripts() -> None:
    code = (
        "import sys, ddpg_sb3.zoo.main_job\n"
        "names = {'ddpg_sb3.zoo.cli', 'ddpg_sb3.zoo.scripts', 'rl_zoo3.train'}\n"
        "loaded = names & set(sys.modules)\n"
        "assert not loaded, loaded"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
