ddpg_envs/Gripper-v0:
  policy: PaperMlpPolicy
  actor_learning_rate: 0.0001
  critic_learning_rate: 0.001
  gamma: 0.99
  tau: 0.005
  batch_size: 64
  buffer_size: 1000000
  learning_starts: 10000
  warmup: policy
  train_freq: 1
  gradient_steps: 1
  action_noise:
    type: ornstein-uhlenbeck
    sigma: 0.2
    theta: 0.15
    dt: 1.0
  target_batch_norm: batch
  actor_loss_batch_norm: batch
  actor_pre_tanh_l2: 0.01
  policy_kwargs:
    net_arch:
    - 400
    - 300
    batch_norm: false
    batch_norm_momentum: 0.1
    critic_weight_decay: 0.0
    critic_weight_decay_params: weights
    layer_norm: true
  n_timesteps: 50000
