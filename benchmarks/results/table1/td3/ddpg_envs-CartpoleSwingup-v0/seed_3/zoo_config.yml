ddpg_envs/CartpoleSwingup-v0:
  policy: MlpPolicy
  learning_starts: 10000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs:
    net_arch:
    - 400
    - 300
  n_timesteps: 100000
