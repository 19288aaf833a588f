# Screen of one hypothesis about the 20-arm Reacher's slow start (benchmarks/results/arm_reacher:
# both seeds of the sources' recipe stay near random for 100-250 episodes, where the sources
# score +30 by episode 20-100): the recipe's Adam rate, 5e-5 for actor and critic, with 500
# gradient steps per episode, is too slow for a sparse +0.1 reward. The test: the Udacity
# template's rates (actor 1e-4, critic 1e-3, the rates of the DDPG paper) and nothing else
# changed, seeds 0-2, 275 episodes (5.5M arm-steps: a 100-episode window that begins by episode
# 175 ends by 275). Same folder as the recipe's runs, so the report puts them side by side.
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_learning_rates.yml --num-cpus 2
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher
name: arm_reacher_learning_rates
runs_dir: benchmarks/results/arm_reacher
algorithms:
  ddpg_armreacher_template_lr:
    algo: ddpg_paper
    config: zoo_configs/ddpg_armreacher.yml
    overrides:
      {actor_learning_rate: 0.0001, critic_learning_rate: 0.001, env_kwargs: {goal_radius: 0.2}}
envs: [ddpg_envs/ArmReacher-v0]
seeds: [0, 1, 2]
budget: 5500000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
