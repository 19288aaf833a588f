ddpg_envs/Cheetah-v0:
  policy: MlpPolicy
  learning_starts: 10000
  n_timesteps: 100000
