# The pre-tanh penalty (PaperDDPG(actor_pre_tanh_l2=0.01), benchmarks/specs/pre_tanh_l2.yml) on
# the paper sweep's other tasks where ddpg_paper's actions sit at the bounds (swing-up,
# Cheetah: 80-100% of them) or its seeds disagree (Gripper 390 and 8, JengaTarget -2388 and
# -605), and on Walker, where ddpg_paper leads (a check that it does no harm). Seeds 0 and 1,
# the paper sweep's budget and evaluation: the sweep's ddpg_paper runs are the control (the
# harness reproduces them bit for bit: pre_tanh_l2.yml's recipe runs on FixedReacher).
#   python -m ddpg_sb3.bench run benchmarks/specs/pre_tanh_l2_tasks.yml --num-cpus 1
name: pre_tanh_l2_tasks
runs_dir: benchmarks/results/pre_tanh_l2_tasks
algorithms:
  ddpg_paper_pre_tanh_l2:
    algo: ddpg_paper
    overrides: {actor_pre_tanh_l2: 0.01}
envs: [ddpg_envs/CartpoleSwingup-v0, ddpg_envs/Gripper-v0, ddpg_envs/Walker-v0,
       ddpg_envs/Cheetah-v0, ddpg_envs/JengaTarget-v0]
seeds: [0, 1]
budget: 50000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
