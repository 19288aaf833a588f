# One intervention on the networks only: ddpg_paper's default recipe with layer norm after every
# hidden layer of actor and critic (OpenAI baselines' DDPG), on the two Table 1 rows whose seeds
# collapsed (FixedReacher-v0 seed 3: the critic diverged; CartpoleSwingup-v0 seed 3: within-
# range overestimation before a collapse) and two seeds each that did not. Same seeds, budget
# and evaluation as table1.yml, whose ddpg_paper runs are the control; seeds 3 and 0 first.
#   python -m ddpg_sb3.bench run benchmarks/specs/layer_norm.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/layer_norm
name: layer_norm
runs_dir: benchmarks/results/layer_norm
algorithms:
  ddpg_paper:
    overrides: {policy_kwargs: {layer_norm: true}}
envs: [ddpg_envs/FixedReacher-v0, ddpg_envs/CartpoleSwingup-v0]
seeds: [3, 0, 1, 2]
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
