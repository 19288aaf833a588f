# PPO on the 20-arm Reacher beside its sources' DDPG (benchmarks/results/arm_reacher), scored as
# the sources score it (each training episode's score averaged over the 20 arms; "solved" at
# the first 100-episode window that averages +30: ddpg_envs.mujoco.arm_reacher). The recipe is
# zoo_configs/ppo_armreacher.yml (after the PPO agent of E. M. G. Prado's report, which solved
# it in 342 episodes; the file says what follows the report and what SB3 does instead).
# Seeds 0-2, 250 episodes (5M arm-steps).
#   python -m ddpg_sb3.bench run benchmarks/specs/arm_reacher_ppo.yml --num-cpus 2
#   python -m ddpg_sb3.bench report benchmarks/results/arm_reacher
name: arm_reacher_ppo
runs_dir: benchmarks/results/arm_reacher
algorithms:
  ppo_armreacher:
    algo: ppo
    config: zoo_configs/ppo_armreacher.yml
    overrides: {env_kwargs: {goal_radius: 0.2}}
envs: [ddpg_envs/ArmReacher-v0]
seeds: [0, 1, 2]
budget: 5000000
eval: {every: 200000, episodes: 5}
baselines: {episodes: 200}
episode_log: true
