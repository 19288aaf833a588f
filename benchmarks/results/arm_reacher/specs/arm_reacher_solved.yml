# Issue 12, item 5: the 20-arm Reacher (SPEC section 5) with its sources' own DDPG recipe
# (zoo_configs/ddpg_armreacher.yml: 20 arms, batch 128, buffer 1e5, critic gradient clipping 1,
# 10 updates every 20 steps, lr 5e-5; the file says where each value comes from), scored as
# the sources score it: each training episode's score (exploration noise included) averaged
# over the 20 arms, "solved" at the first episode count at which the 100-episode moving
# average reaches +30 (ddpg_envs.mujoco.arm_reacher.episodes_to_solve). The sources got there
# in about 100 episodes. episode_log writes every training episode to episodes.csv in the run
# folder as it happens; the report adds the episodes until solved.
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_solved.yml
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher
#
# Budget: SB3 and this harness count env steps over all of a run's envs (num_timesteps: one
# step of the 20 arms is 20), so one episode (1000 steps of 20 arms) is 20,000 steps and
# 10,000,000 is 500 episodes. Measured on the busy 2-core machine (nice 19, 3 episodes): about
# 4 s per episode (1000 steps of 20 arms and 500 gradient steps of batch 128), so about 35
# minutes per seed when a core is free, longer beside other jobs. Evaluations (5 deterministic
# episodes of one arm) every 10 episodes, each followed by a checkpoint (a resume loses at most
# 10 episodes; the episode log resumes with the run).
name: arm_reacher_solved
runs_dir: benchmarks/results/arm_reacher
algorithms:
  ddpg_armreacher:
    algo: ddpg_paper
    config: zoo_configs/ddpg_armreacher.yml
  # The Udacity template's learning rates instead of seed 003's (see the config's comment):
  # ddpg_armreacher_template_lr:
  #   algo: ddpg_paper
  #   config: zoo_configs/ddpg_armreacher.yml
  #   overrides: {actor_learning_rate: 0.0001, critic_learning_rate: 0.001}
envs: [ddpg_envs/ArmReacher-v0]
seeds: 2
budget: 10000000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 20}
episode_log: true
