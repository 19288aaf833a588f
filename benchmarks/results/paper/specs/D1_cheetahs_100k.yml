# Subset of benchmarks/specs/paper.yml (same settings), run in its own runs folder and copied in.
# The five finished Cheetah-v0 runs at 100k were copied into the runs folder first, so the sweep
# skips them and runs SAC's Cheetah-v0 seed 1 and the six HardCheetah-v0 runs from step 0.
name: D1_cheetahs_100k
runs_dir: /work/runs_D
algorithms:
  sac: {}
  td3: {}
  ddpg_paper: {}
envs: [ddpg_envs/Cheetah-v0, ddpg_envs/HardCheetah-v0]
seeds: 2
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
