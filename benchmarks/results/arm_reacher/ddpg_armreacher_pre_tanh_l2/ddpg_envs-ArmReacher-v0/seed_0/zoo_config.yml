ddpg_envs/ArmReacher-v0:
  n_envs: 20
  policy: PaperMlpPolicy
  actor_learning_rate: 5.0e-05
  critic_learning_rate: 5.0e-05
  gamma: 0.99
  tau: 0.001
  batch_size: 128
  buffer_size: 100000
  learning_starts: 128
  warmup: policy
  train_freq: 20
  gradient_steps: 10
  critic_max_grad_norm: 1.0
  actor_pre_tanh_l2: 0.01
  action_noise:
    type: ornstein-uhlenbeck
    sigma: 0.2
    theta: 0.15
    dt: 1.0
  policy_kwargs:
    net_arch:
    - 400
    - 300
    batch_norm: false
    critic_weight_decay: 0.0
  env_kwargs:
    goal_radius: 0.2
  n_timesteps: 5500000
