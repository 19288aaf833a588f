# env_kwargs: constructor arguments of the env, passed by rl_zoo3 to gym.make (they override the
# registered ones). Here Jenga-v0 with the end-effector control mode and a fixed left target
# instead of its registered joint torques and middle target. The config check knows the env's
# constructor: a misspelled key or a wrong type stops the run before it starts.
ddpg_envs/Jenga-v0:
  n_timesteps: 1000000
  policy: PaperMlpPolicy
  batch_size: 64
  learning_starts: 100
  action_noise: {type: ornstein-uhlenbeck, sigma: 0.2, theta: 0.15, dt: 1.0}
  env_kwargs:
    control_mode: ee_delta
    target: left
    gravity_compensation: true
