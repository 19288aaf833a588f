"""Stable-Baselines3 integration: the paper's DDPG recipe, zoo-style training, benchmarks."""

from ddpg_sb3.buffers import PixelReplayBuffer
from ddpg_sb3.ddpg import PaperDDPG
from ddpg_sb3.noise import paper_action_noise
from ddpg_sb3.policies import PaperCnnPolicy, PaperMlpPolicy, PaperMultiInputPolicy, PaperPolicy

__all__ = [
    "PaperCnnPolicy",
    "PaperDDPG",
    "PaperMlpPolicy",
    "PaperMultiInputPolicy",
    "PaperPolicy",
    "PixelReplayBuffer",
    "paper_action_noise",
]
