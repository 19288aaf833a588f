# TD3 and SAC on the 20-arm Reacher beside its sources' DDPG and PPO (benchmarks/results/arm_reacher),
# scored as the sources score it ("solved" at the first 100-episode window that averages +30).
# Both with the update schedule of the DDPG recipe (zoo_configs/ddpg_armreacher.yml: the 20 arms
# side by side, one shared buffer of 1e5, batch 128, 10 gradient steps every 20 steps of the
# arms) and SB3's own values otherwise (the entries of zoo_configs/td3.yml and sac.yml: 400-300
# networks for TD3, Gaussian exploration noise 0.1, policy delay 2 and target smoothing; SAC's
# entropy tuning, 256-256 networks, learning rate 3e-4). One seed each, 150 episodes (3M arm-steps).
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_td3_sac.yml --num-cpus 2
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher
name: arm_reacher_td3_sac
runs_dir: benchmarks/results/arm_reacher
algorithms:
  td3_armreacher:
    algo: td3
    overrides: &schedule
      n_envs: 20
      buffer_size: 100000
      batch_size: 128
      train_freq: 20
      gradient_steps: 10
      env_kwargs: {goal_radius: 0.2}
  sac_armreacher:
    algo: sac
    overrides: *schedule
envs: [ddpg_envs/ArmReacher-v0]
seeds: [0]
budget: 3000000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
