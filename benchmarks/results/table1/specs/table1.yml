# The paper's Table 1 at its own scale for PaperDDPG's default recipe (ddpg_paper, whose actor
# loss carries the 0.01 pre-tanh penalty: benchmarks/results/reliability) and TD3 (the package's
# td3.yml) beside it: the 9 low-dimensional rows, 5 seeds (the paper used 5), 100k steps each.
# The "before" rows (ddpg_paper with the paper's actor loss, 2 seeds) are in
# benchmarks/results/paper.
# Runs go task by task and seed by seed, the tasks where seeds failed before first; the harness
# resumes and skips what is finished.
#   python -m ddpg_sb3.bench run benchmarks/specs/table1.yml --num-cpus 2
#   python -m ddpg_sb3.bench report benchmarks/results/table1
name: table1
runs_dir: benchmarks/results/table1
algorithms:
  ddpg_paper: {}
  td3: {}
envs: [ddpg_envs/FixedReacher-v0, ddpg_envs/CartpoleSwingup-v0, ddpg_envs/Gripper-v0,
       ddpg_envs/GripperRandom-v0, ddpg_envs/Walker-v0, ddpg_envs/Cheetah-v0, ddpg_envs/Reacher-v0,
       ddpg_envs/CartpoleBalance-v0, ddpg_envs/HardCheetah-v0]
seeds: 5
budget: 100000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
