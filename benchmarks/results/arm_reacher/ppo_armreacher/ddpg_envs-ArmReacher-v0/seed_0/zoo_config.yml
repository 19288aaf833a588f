ddpg_envs/ArmReacher-v0:
  policy: MlpPolicy
  n_envs: 20
  normalize: true
  n_steps: 1000
  batch_size: 1000
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.1
  max_grad_norm: 1.0
  ent_coef: 0.0
  policy_kwargs:
    log_std_init: -0.97
  env_kwargs:
    goal_radius: 0.2
  n_timesteps: 5000000
