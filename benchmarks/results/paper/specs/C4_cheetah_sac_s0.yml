# Subset of benchmarks/specs/paper.yml (same settings), run in its own runs folder and copied in.
name: C4_cheetah_sac_s0
runs_dir: /work/runs_X
algorithms:
  sac: {}
envs: [ddpg_envs/Cheetah-v0]
seeds: [0]
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
