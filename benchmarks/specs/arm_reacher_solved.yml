# The 20-arm Reacher (the Udacity Deep Reinforcement Learning Nanodegree's benchmark, as the
# project reports of E. M. G. Prado and I. Masmitja describe it) with its sources' own DDPG recipe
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
# 10,000,000 is 500 episodes. Measured here: about 5 s per episode (1000 steps of 20 arms and
# 500 gradient steps of batch 128) on a free core, so about 40 minutes per seed; several times
# longer at nice 19 beside other jobs. Evaluations (5 deterministic episodes of one arm) every
# 10 episodes, each followed by a checkpoint (a resume loses at most 10 episodes; the episode
# log resumes with the run).
#
# The goal radius is pinned (env_kwargs; 0.2 m is also the env's default since commit 016fd7e),
# so that this folder's runs stay one task should the default change again. The first version's
# 0.1 m goal has its own spec and folder: benchmarks/specs/arm_reacher_goal_0.1.yml.
name: arm_reacher_solved
runs_dir: benchmarks/results/arm_reacher
algorithms:
  ddpg_armreacher:
    algo: ddpg_paper
    config: zoo_configs/ddpg_armreacher.yml
    # The sources' actor loss, which these runs had (the config adds PaperDDPG's pre-tanh
    # penalty since: benchmarks/specs/arm_reacher_pre_tanh_l2.yml).
    overrides: {actor_pre_tanh_l2: 0.0, env_kwargs: {goal_radius: 0.2}}
  # The Udacity template's learning rates instead of Prado's (see the config's comment):
  # ddpg_armreacher_template_lr:
  #   algo: ddpg_paper
  #   config: zoo_configs/ddpg_armreacher.yml
  #   overrides:
  #     {actor_learning_rate: 0.0001, critic_learning_rate: 0.001, actor_pre_tanh_l2: 0.0,
  #      env_kwargs: {goal_radius: 0.2}}
envs: [ddpg_envs/ArmReacher-v0]
seeds: 2
budget: 10000000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
