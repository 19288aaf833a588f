"""Stable-Baselines3 integration: the paper's DDPG recipe, zoo-style training, benchmarks."""
