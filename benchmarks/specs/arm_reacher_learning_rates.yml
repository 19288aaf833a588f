# Screen of one hypothesis about the 20-arm Reacher's slow start (benchmarks/results/arm_reacher:
# both seeds of the sources' recipe stay near random for 100-250 episodes, where the sources
# score +30 by episode 20-100): the recipe's Adam rate, 5e-5 for actor and critic, with 500
# gradient steps per episode, is too slow for a sparse +0.1 reward. The test: the Udacity
# template's rates (actor 1e-4, critic 1e-3, the rates of the DDPG paper) and nothing else
# changed; seeds 0 and 1, 110 episodes (2.2M arm-steps). Both end below the random policy, their
# actors saturated (benchmarks/results/arm_reacher/README.md). Same folder as the recipe's runs,
# so the report puts them side by side.
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_learning_rates.yml --num-cpus 2
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher
name: arm_reacher_learning_rates
runs_dir: benchmarks/results/arm_reacher
algorithms:
  ddpg_armreacher_template_lr:
    algo: ddpg_paper
    config: zoo_configs/ddpg_armreacher.yml
    overrides:  # the recipe's actor loss then (actor_pre_tanh_l2: 0.0), as the recipe's runs
      actor_learning_rate: 0.0001
      critic_learning_rate: 0.001
      actor_pre_tanh_l2: 0.0
      env_kwargs: {goal_radius: 0.2}
envs: [ddpg_envs/ArmReacher-v0]
seeds: [0, 1]
budget: 2200000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
