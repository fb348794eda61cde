"""pmrobot: the vector Q-net of Kiguchi et al. (2003) on a pymunk differential-drive robot.

Data flows one way: world file -> `World` (plain data) -> `Simulation` (pymunk) -> sensors and
rewards -> environment -> learner -> training -> CLI.
"""

import gymnasium as _gymnasium

from .model import ReferenceModel
from .simulation import Simulation
from .world import Problem, Region, RobotParams, World, WorldError, load_world, load_world_text

__version__ = "0.1.0"


def load_policy(run_dir, selector="hasty"):
    """A trained run as `policy(obs, info) -> u_q` (see `pmrobot.policy`): `selector` is a behaviour's
    name, a rules file, three weights (energy, hasty, safe), or a `pmrobot.selection.Selector`."""
    from .policy import load_policy as load

    return load(run_dir, selector)




if "pmrobot/World-v0" not in _gymnasium.registry:
    _gymnasium.register(id="pmrobot/World-v0", entry_point="pmrobot.env:WorldEnv", vector_entry_point="pmrobot.vector:WorldVectorEnv")
__all__ = [
    "Problem",
    "ReferenceModel",
    "Region",
    "RobotParams",
    "Simulation",
    "World",
    "WorldError",
    "load_policy",
    "load_world",
    "load_world_text",
]
