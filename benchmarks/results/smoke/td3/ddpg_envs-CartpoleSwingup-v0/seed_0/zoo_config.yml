ddpg_envs/CartpoleSwingup-v0:
  policy: MlpPolicy
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs:
    net_arch:
    - 400
    - 300
  buffer_size: 10000
  n_timesteps: 3000
