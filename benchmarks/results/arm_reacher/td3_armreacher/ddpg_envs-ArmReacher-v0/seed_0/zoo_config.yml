ddpg_envs/ArmReacher-v0:
  policy: MlpPolicy
  learning_starts: 10000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs:
    net_arch:
    - 400
    - 300
  n_envs: 20
  buffer_size: 100000
  batch_size: 128
  train_freq: 20
  gradient_steps: 10
  env_kwargs:
    goal_radius: 0.2
  n_timesteps: 3000000
