# One intervention on the critic's target only: ddpg_paper's default recipe with its TD target
# clipped to the returns a policy can get (rewards in [0, 1], gamma 0.99: [0, 100]; HER's DDPG
# clips the same way, Andrychowicz et al. 2017), on the swing-up seed of value_estimates.yml
# whose critic overestimated (seed 3: up to +144%, Q above 100 from 60k) and seed 2 (+23% in
# Table 1's final checkpoint), and on FixedReacher-v0 (rewards in [0, 1] too) seeds 3 (Table
# 1's collapse) and 2. Same seeds and spec values otherwise. The swing-up runs part from the
# unclipped ones at the first updates (the untrained critic's slightly negative targets meet
# the 0); FixedReacher-v0 seed 3's is the unclipped run step for step up to 30k.
#   python -m ddpg_sb3.bench run benchmarks/specs/target_bounds.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/target_bounds
name: target_bounds
runs_dir: benchmarks/results/target_bounds
algorithms:
  ddpg_paper:
    overrides: {target_q_bounds: [0.0, 100.0]}
envs: [ddpg_envs/CartpoleSwingup-v0, ddpg_envs/FixedReacher-v0]
seeds: [3, 2]
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
