# Goal-conditioned GripperGoal-v0 with HER (SB3's HerReplayBuffer: the "future" strategy, 4
# relabelled goals per transition, as the HER paper, Andrychowicz et al. 2017): PaperDDPG's
# default recipe on PaperMultiInputPolicy, TD3 and SAC (the package's td3.yml and sac.yml), on
# the registered id (1000-step episodes, the sparse 0/1 reward of the box within 5 cm of the
# goal). The success rate (the box within the goal radius at an episode's last step) is the
# task's score. JengaPlace-v0 is not here: under the recipes' exploration the target block never
# moves (benchmarks/results/her/diagnostics), so HER has no relabelled goal to learn from.
#   python -m ddpg_sb3.bench run benchmarks/specs/her.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/her
name: her
runs_dir: benchmarks/results/her
algorithms:
  ddpg_paper: {}
  td3: {}
  sac: {}
envs: [ddpg_envs/GripperGoal-v0]
seeds: 2
budget: 200000
eval: {every: 10000, episodes: 10}
baselines: {episodes: 20}
