# The 20-arm Reacher's PPO recipe, after the PPO agent of E. M. G. Prado, "Deep Reinforcement
# Learning Nanodegree Project 2 - Continuous Control" (solved in 342 episodes there, 2.5x less
# wall-clock time than that report's DDPG), for SB3's PPO. This file has that one entry only.
# Used by benchmarks/specs/arm_reacher_ppo.yml, or on its own:
#   ddpg-zoo train --algo ppo --env ddpg_envs/ArmReacher-v0 -conf zoo_configs/ppo_armreacher.yml
#
# From the report (its Table 1 and section 2.4): the 20 arms collect trajectories of 1000 steps
# side by side, then GAE (lambda 0.95, gamma 0.99) with normalized advantages, 10 epochs over
# them, clipping 0.1, gradient clipping 1.
# Where SB3's PPO differs from the report's, and what this file does:
# - Exploration: the report adds Ornstein-Uhlenbeck noise (theta 0.15, sigma 0.2) to the
#   actions; SB3's PPO samples a Gaussian with a learned, state-independent std. Its start
#   value is set to the OU process's stationary std, 0.2 / sqrt(1 - (1 - 0.15)^2) = 0.38
#   (log_std_init -0.97), instead of SB3's 1.0, which would explore twice as wide.
# - Rates and batches: the report's Adam rate 5e-5 with minibatches of 128 makes 1560
#   gradient steps per rollout of 20,000 samples; here minibatches of 1000 (200 steps per
#   rollout, 10 epochs) with SB3's rate 3e-4 (about the same step per sample: 5e-5 x 1000/128
#   is 3.9e-4), which is 8x cheaper on a CPU.
# - Entropy bonus: the report's 0.01, decayed by 0.995 per episode, is not an SB3 option (a
#   constant only); 0 here, SB3's default, as the learned std does the exploring.
# - Networks: SB3's separate 64-64 tanh actor and critic (the report's are 400-300-64).
# - Observations and rewards are normalized (VecNormalize), as rl_zoo3 does for PPO on MuJoCo.
ddpg_envs/ArmReacher-v0:
  # 500 episodes; SB3 counts every arm's step, so an episode of the 20 arms is 20,000 steps.
  n_timesteps: 10000000
  policy: MlpPolicy
  n_envs: 20
  normalize: true
  n_steps: 1000  # a whole episode of each arm per rollout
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
