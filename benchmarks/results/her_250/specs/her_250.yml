# her.yml's ddpg_paper + HER on GripperGoal-v0 with 250-step episodes (5 s) instead of the
# registered 1000 (20 s): HER setups train on short episodes (the HER paper's Fetch tasks: 50
# steps), which give 4x as many starts and goals in the same steps. The one change is the time
# limit (gym.make's max_episode_steps, through env_kwargs), so this is its own runs folder.
#   python -m ddpg_sb3.bench run benchmarks/specs/her_250.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/her_250
name: her_250
runs_dir: benchmarks/results/her_250
algorithms:
  ddpg_paper:
    overrides: {env_kwargs: {max_episode_steps: 250}}
envs: [ddpg_envs/GripperGoal-v0]
seeds: 2
budget: 200000
eval: {every: 10000, episodes: 10}
baselines: {episodes: 20}
