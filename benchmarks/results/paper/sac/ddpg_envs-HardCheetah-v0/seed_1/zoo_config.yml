ddpg_envs/HardCheetah-v0:
  policy: MlpPolicy
  learning_starts: 10000
  n_timesteps: 100000
