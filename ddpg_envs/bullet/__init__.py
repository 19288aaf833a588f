"""PyBullet tasks: the Franka Panda Jenga family of the project report *Analysis and Empirical
Evaluation of Deep Deterministic Policy Gradient in a Continuous Environment*.

Layout as panda-gym's: :mod:`.sim` owns one PyBullet server, :mod:`.robot` the Panda arm,
:mod:`.scene` the table and the blocks, :mod:`.task` the observation, reward, success and episode
end, :mod:`.jenga` the Gymnasium envs that compose them.
"""

from ddpg_envs.bullet.jenga import JengaEnv, JengaPlaceEnv

__all__ = ["JengaEnv", "JengaPlaceEnv"]
