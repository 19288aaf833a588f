"""Gymnasium environments for the task family of the DDPG paper (Lillicrap et al., 2016).

Importing this package registers every id of :data:`ddpg_envs.registry.ENV_TABLE` under the
namespace ``ddpg_envs``; importing it again is harmless. Simulators are imported only when an env
is made, so ``import ddpg_envs`` stays cheap.
"""

from ddpg_envs.registry import ENV_TABLE, NAMESPACE, env_ids, register_all

__version__ = "0.1.0"
__all__ = ["ENV_TABLE", "NAMESPACE", "env_ids", "register_all"]

register_all()
