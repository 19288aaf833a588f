# The layer-norm screen's other half (benchmarks/specs/layer_norm.yml has the two rows whose
# seeds collapsed): ddpg_paper's default recipe with layer norm after every hidden layer of
# actor and critic (OpenAI baselines' DDPG), on the two controls (Cheetah, Walker) and the two
# gripper tasks, 4 seeds x 50k. The control is the reliability screen's ddpg_paper_pre_tanh_l2
# arm (benchmarks/results/reliability): the same recipe, seeds, budget and evaluation without
# layer norm. Controls first.
#   python -m ddpg_sb3.bench run benchmarks/specs/layer_norm_tasks.yml --num-cpus 1
#   python -m ddpg_sb3.bench report benchmarks/results/layer_norm_tasks
name: layer_norm_tasks
runs_dir: benchmarks/results/layer_norm_tasks
algorithms:
  ddpg_paper:
    overrides: {policy_kwargs: {layer_norm: true}}
envs: [ddpg_envs/Cheetah-v0, ddpg_envs/Walker-v0, ddpg_envs/Gripper-v0, ddpg_envs/GripperRandom-v0]
seeds: [0, 1, 2, 3]
budget: 50000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
