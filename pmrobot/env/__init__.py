"""The environment layer: `WorldEnv` (`world_env`), its settings (`settings`), what the robot senses
(`sensors`), the rewards (`rewards`), the cost-to-go fields (`fields`), the controller u_c
(`controller`), N robots behind Gymnasium's vector interface (`vector_env`), frames and world
drawings (`render`, `drawing`), and adapters for other libraries' agents (`wrappers`)."""

from pmrobot.env.settings import EnvConfig
from pmrobot.env.vector_env import WorldVectorEnv
from pmrobot.env.world_env import WorldEnv

__all__ = ["EnvConfig", "WorldEnv", "WorldVectorEnv"]
