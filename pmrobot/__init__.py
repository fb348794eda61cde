"""pmrobot: the vector Q-net of Kiguchi et al. (2003) on a pymunk differential-drive robot.

The package is a house of layers; data flows one way, and each layer imports only those below it:

    files        atomic writes; YAML read with line numbers (every problem with file:line:column)
    world        world files -> `World` (frozen dataclasses), polygon geometry, the schema
    physics      the paper's state-space model (the reference), the robot in pymunk, their cross-check
    env          `WorldEnv`: sensors, rewards, cost-to-go fields, the controller, rendering, wrappers
    learn        the vector Q-net and its learner, configs, rollouts, training, run folders, selectors
    experiments  evaluation, Pareto fronts, sweeps and reports, benchmarks, animation, the MORL peer
    cli          the `pmrobot` command

Importing `pmrobot` registers the Gymnasium id `pmrobot/World-v0` and nothing heavier: the names
below load their layer on first use.
"""

from pmrobot import kernels as _kernels

_kernels.hold()  # before numpy and torch load: the same run on every x86-64 machine (pmrobot.kernels)

import gymnasium as _gymnasium  # noqa: E402

__version__ = "0.1.0"

_PUBLIC = {
    "ReferenceModel": "pmrobot.physics.reference",
    "Simulation": "pmrobot.physics.simulation",
    "Problem": "pmrobot.world",
    "Region": "pmrobot.world",
    "RobotParams": "pmrobot.world",
    "World": "pmrobot.world",
    "WorldError": "pmrobot.world",
    "load_world": "pmrobot.world",
    "load_world_text": "pmrobot.world",
}


def __getattr__(name: str):
    if name in _PUBLIC:
        import importlib

        value = getattr(importlib.import_module(_PUBLIC[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'pmrobot' has no attribute {name!r}")


def load_policy(run_dir, selector="hasty"):
    """A trained run as `policy(obs, info) -> u_q` (see `pmrobot.learn.policy`): `selector` is a
    behaviour's name, a rules file, three weights (energy, hasty, safe), or a
    `pmrobot.learn.selection.Selector`."""
    from pmrobot.learn.policy import load_policy as load

    return load(run_dir, selector)


if "pmrobot/World-v0" not in _gymnasium.registry:
    _gymnasium.register(id="pmrobot/World-v0", entry_point="pmrobot.env:WorldEnv", vector_entry_point="pmrobot.env:WorldVectorEnv")

__all__ = ["load_policy", *sorted(_PUBLIC)]
