# The 20-arm Reacher's "solved" run (benchmarks/specs/arm_reacher_solved.yml) on the first
# version of ArmReacher-v0, whose goal region had a radius of 0.1 m (the default until commit
# 016fd7e; now 0.2 m, Unity's 0.21 of the reach). Kept as the measurement that led to the
# change: seed 0, 200 episodes, same recipe. The goal radius is pinned here (env_kwargs), so
# that resuming it runs the task it ran; its checkpoints stay on the machine that ran it.
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_goal_0.1.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher_goal_0.1
name: arm_reacher_goal_0.1
runs_dir: benchmarks/results/arm_reacher_goal_0.1
algorithms:
  ddpg_armreacher:
    algo: ddpg_paper
    config: zoo_configs/ddpg_armreacher.yml
    overrides: {actor_pre_tanh_l2: 0.0, env_kwargs: {goal_radius: 0.1}}  # the loss it ran with
envs: [ddpg_envs/ArmReacher-v0]
seeds: [0]
budget: 10000000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
