"""Pass env arguments from YAML (``env_kwargs``): train ``ddpg_paper`` on ``Jenga-v0`` with the
settings of ``examples/zoo_env_kwargs.yml``, then show that the run's env was built with them.

    python examples/zoo_env_kwargs.py --n-timesteps 300    # a smoke run

From the shell, the same file works with ``python -m ddpg_sb3.zoo train --algo ddpg_paper
--env ddpg_envs/Jenga-v0 -conf examples/zoo_env_kwargs.yml``; ``--env-kwargs key:value`` on the
command line overrides the file.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from huggingface_sb3 import EnvironmentName
from rl_zoo3.utils import ALGOS, create_test_env, get_saved_hyperparams

from ddpg_sb3.zoo import cli

CONFIG = Path(__file__).resolve().with_suffix(".yml")
ENV = "ddpg_envs/Jenga-v0"


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--n-timesteps", type=int, default=-1, help="-1: the YAML's n_timesteps")
    parser.add_argument("--log-folder", default="logs")
    args = parser.parse_args()

    argv = ["--algo", "ddpg_paper", "--env", ENV, "-conf", str(CONFIG), "-f", args.log_folder]
    argv += ["-n", str(args.n_timesteps), "--eval-freq", "-1", "--num-threads", "1", "-P"]
    if args.n_timesteps > 0:
        argv += ["-params", "buffer_size:10000"]  # a smoke run needs no 1e6 buffer
    run_dir = cli.train(argv)
    assert run_dir is not None

    # rl_zoo3 saved the env_kwargs with the run: enjoy and record-video rebuild the same env.
    hyperparams, stats_path = get_saved_hyperparams(str(run_dir / EnvironmentName(ENV)))
    env_kwargs = hyperparams.pop("env_kwargs")
    print(f"saved env_kwargs: {env_kwargs}")
    env = create_test_env(
        ENV,
        stats_path=stats_path,
        should_render=False,
        hyperparams=hyperparams,
        env_kwargs=env_kwargs,
    )
    jenga = env.envs[0].unwrapped  # type: ignore[attr-defined]
    model = ALGOS["ddpg_paper"].load(
        run_dir / f"{EnvironmentName(ENV)}.zip", env=env, buffer_size=1
    )
    print(f"env built with control_mode={jenga.robot.control_mode!r}, target={jenga.target!r}")
    print(f"action space {env.action_space} (ee_delta: an x, y, z end-effector move)")
    print(f"model acts: {model.predict(env.reset(), deterministic=True)[0]}")
    env.close()


if __name__ == "__main__":
    main()
