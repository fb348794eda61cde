"""pmrobot: the vector Q-net of Kiguchi et al. (2003) on a pymunk differential-drive robot.

Data flows one way: world file -> `World` (plain data) -> `Simulation` (pymunk) -> sensors and
rewards -> environment -> learner -> training -> CLI.
"""

from .model import ReferenceModel
from .simulation import Simulation
from .world import Problem, Region, RobotParams, World, WorldError, load_world, load_world_text

__version__ = "0.1.0"

import gymnasium as _gymnasium

if "pmrobot/World-v0" not in _gymnasium.registry:
    _gymnasium.register(id="pmrobot/World-v0", entry_point="pmrobot.env:WorldEnv")
__all__ = [
    "Problem",
    "ReferenceModel",
    "Region",
    "RobotParams",
    "Simulation",
    "World",
    "WorldError",
    "load_world",
    "load_world_text",
]
