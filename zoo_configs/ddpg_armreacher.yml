# The 20-arm Reacher's own DDPG recipe (the Udacity Deep Reinforcement Learning Nanodegree's
# project 2, "Continuous Control"), for ddpg_paper (PaperDDPG). It is not the paper's recipe,
# which stays in ddpg_paper.yml's entry for the same id; this file has that one entry only.
# Used by benchmarks/specs/arm_reacher_pre_tanh_l2.yml, or on its own:
#   ddpg-zoo check zoo_configs/ddpg_armreacher.yml
#   ddpg-zoo train --algo ddpg_paper --env ddpg_envs/ArmReacher-v0 \
#       -conf zoo_configs/ddpg_armreacher.yml
#
# Where the values come from: Table 1 of E. M. G. Prado, "Deep Reinforcement Learning
# Nanodegree Project 2 - Continuous Control" (batch 128, replay 100,000, gradient clipping 1,
# Adam lr 5e-5, tau 1e-3, gamma 0.99, 10 updates every 20 steps, 1000-step episodes; networks
# "as the paper's", 400-300, fan-in and +-3e-3 initialization, described without batch norm;
# OU theta 0.15, sigma 0.2) and I. Masmitja, "Continuous control project (Reacher)" (the
# Udacity DDPG template with critic gradient clipping and 10 updates after every 20 time
# steps, "the only change we made"). Both report +30 over 100 episodes after about 100
# episodes.
#
# Learning rates: 5e-5 for the actor and the critic, Prado's Table 1. Masmitja states none;
# the Udacity template (ddpg-pendulum) has actor 1e-4 and critic 1e-3, the paper's values:
# that alternative is one override away
# (overrides: {critic_learning_rate: 0.001, actor_learning_rate: 0.0001}). The stated number
# wins over the template's, as the batch, buffer and update schedule here are Prado's too.
# Prado clips the actor's gradients as well; PaperDDPG clips the critic's only (Masmitja
# names the critic).
ddpg_envs/ArmReacher-v0:
  # 300 episodes. SB3 counts every arm's step: one step of the 20 arms is 20 timesteps, so an
  # episode (1000 steps of 20 arms) is 20,000 timesteps.
  n_timesteps: 6000000
  n_envs: 20  # 20 arms side by side, each its own env and goal, one agent and one buffer
  policy: PaperMlpPolicy
  actor_learning_rate: 0.00005
  critic_learning_rate: 0.00005
  gamma: 0.99
  tau: 0.001
  batch_size: 128
  buffer_size: 100000  # transitions of all arms together, as the sources' shared memory
  # Updates begin once the memory holds a batch (Prado), i.e. after the first 20 steps;
  # the policy plus noise acts from the start (the sources have no random warm-up).
  learning_starts: 128
  warmup: policy
  train_freq: 20  # steps of the 20 arms (400 transitions) between updates ...
  gradient_steps: 10  # ... 10 gradient steps each time
  critic_max_grad_norm: 1.0
  # The one departure from the sources: PaperDDPG's default L2 penalty on the actor's pre-tanh
  # outputs. With the sources' loss (-mean Q, actor_pre_tanh_l2: 0.0) the actor saturates at
  # +-1 and seeds sit near random for 100-250 episodes or never solve; with it, 3 of 3 seeds
  # solve (benchmarks/results/arm_reacher).
  actor_pre_tanh_l2: 0.01
  # One OU process per arm, reset at its episode end; the paper's discrete process (dt 1).
  action_noise: {type: ornstein-uhlenbeck, sigma: 0.2, theta: 0.15, dt: 1.0}
  policy_kwargs:
    net_arch: [400, 300]
    batch_norm: false  # neither source has batch norm
    critic_weight_decay: 0.0  # no L2 (the template's WEIGHT_DECAY = 0)
