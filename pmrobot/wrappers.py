"""The public path of `pmrobot.env.wrappers`: adapters that open `WorldEnv` to other libraries' agents."""

from pmrobot.env.wrappers import DiscreteTorques, ScalarReward, torque_grid

__all__ = ["DiscreteTorques", "ScalarReward", "torque_grid"]
