# Subset of benchmarks/specs/paper.yml (same settings), run in its own runs folder and copied in.
name: C1_cheetah_ddpg
runs_dir: /work/runs_X
algorithms:
  ddpg_paper: {}
envs: [ddpg_envs/Cheetah-v0]
seeds: [0, 1]
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
