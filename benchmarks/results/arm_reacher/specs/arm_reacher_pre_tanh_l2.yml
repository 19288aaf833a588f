# Screen of one hypothesis about the 20-arm Reacher's slow start and seed 0's plateau
# (benchmarks/results/arm_reacher): the actor saturates. With the Udacity template's learning
# rates every action of both seeds sits at +-1 after 100 episodes while the critic asks for
# smaller actions (arm_reacher_learning_rates.yml), and the recipe's unsolved seed ended
# saturated on the second joint. The test: the sources' recipe plus PaperDDPG's default L2
# penalty on the actor's pre-tanh outputs (actor_pre_tanh_l2: 0.01, which lifted the failing
# seeds of FixedReacher and the swing-up: benchmarks/results/reliability), nothing else changed;
# seeds 0-2, 275 episodes (5.5M arm-steps: a 100-episode window that begins by episode 175 ends
# by 275). Same folder as the recipe's runs, so the report puts them side by side.
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_pre_tanh_l2.yml --num-cpus 2
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher
name: arm_reacher_pre_tanh_l2
runs_dir: benchmarks/results/arm_reacher
algorithms:
  ddpg_armreacher_pre_tanh_l2:
    algo: ddpg_paper
    config: zoo_configs/ddpg_armreacher.yml
    overrides: {actor_pre_tanh_l2: 0.01, env_kwargs: {goal_radius: 0.2}}
envs: [ddpg_envs/ArmReacher-v0]
seeds: [0, 1, 2]
budget: 5500000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
