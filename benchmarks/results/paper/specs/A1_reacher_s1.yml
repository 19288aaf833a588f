# Subset of benchmarks/specs/paper.yml (same settings), run in its own runs folder and copied in.
name: A1_reacher_s1
runs_dir: /work/runs_X
algorithms:
  td3: {}
  sac: {}
envs: [ddpg_envs/Reacher-v0]
seeds: [1]
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
