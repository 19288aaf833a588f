# Subset of benchmarks/specs/paper_pixels.yml (same settings), run in its own runs folder and copied in.
name: B1_pixels_s1
runs_dir: /work/runs_X
algorithms:
  ddpg_paper: {}
envs: [ddpg_envs/FixedReacherPixels-v0]
seeds: [1]
budget: 50000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
