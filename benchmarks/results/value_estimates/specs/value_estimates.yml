# Does ddpg_paper's critic overestimate before its policy degrades, or after? Reruns of
# Table 1 runs (same spec values, so the same evaluations on the same machine) whose evaluations
# now record the critic's Q(s, mu(s)) beside the discounted return that followed
# (value_estimate, value_realized): CartpoleSwingup-v0 seed 3 (best 0.95 of the planner, final
# 0.71) and seed 1 (stable, 0.98); FixedReacher-v0 seed 3 (collapsed to 161 in Table 1) and
# seed 1 (962).
#   python -m ddpg_sb3.bench run benchmarks/specs/value_estimates.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/value_estimates
name: value_estimates
runs_dir: benchmarks/results/value_estimates
algorithms:
  ddpg_paper: {}
envs: [ddpg_envs/CartpoleSwingup-v0, ddpg_envs/FixedReacher-v0]
seeds: [3, 1]
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
