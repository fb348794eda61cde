"""A trained run as a policy for anyone's loop: `load_policy(RUN_DIR, selector=...)` gives
`policy(obs, info) -> u_q`, the Q-net's torque pair for WorldEnv's observation and info.

    policy = pmrobot.load_policy("runs/paper", selector="rules.yaml")   # or "safe", or (1, 2, 1)
    env = policy.make_env()            # the run's world and environment settings
    obs, info = env.reset()
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        if terminated or truncated:
            break
    policy.driving                     # the behaviour in charge at the last step

A policy sets `driving` on the environments it made (`make_env`): with the navigation controller's
`behaviour_fields`, the controller steers down the field of the behaviour in charge. In a loop over
an environment made otherwise, set `env.driving = policy.driving` after each call.

The policy keeps the episode's energy so far (for rules on `energy_used`); it starts again when it is
given the info of a reset (time 0), or on `reset()`. A fitted run chooses every `learner.action_hold`
calls, as it did in training, and returns the same torque pair in between.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.selection import Fixed, Selector, selector_from, situation


class Policy:
    def __init__(self, learner, selector: Selector, cfg, world):
        if not isinstance(selector, Fixed):
            from pmrobot.learn.build import require_values

            require_values(cfg, f"the selector {selector.name}")
        self.learner, self.selector, self.config, self.world = learner, selector, cfg, world
        self.energy_used = 0.0
        self._held, self._u_q = 0, None  # calls since the last choice, and that choice (the learner's hold)
        self._env: WorldEnv | None = None  # the last environment made, whose `driving` the policy sets

    @property
    def driving(self) -> str:
        return self.selector.driving

    def reset(self) -> None:
        self.selector.reset()
        self.energy_used = 0.0
        self._held, self._u_q = 0, None

    def __call__(self, obs, info: dict) -> np.ndarray:
        if info.get("time_s", 0.0) == 0.0:
            self.reset()
        else:
            self.energy_used += info.get("energy", 0.0)
        if self._u_q is not None and self._held < self.learner.hold:
            self._held += 1
            return self._u_q
        q = self.learner.q_grid(self.learner.state_inputs(np.asarray(obs)[None]))[0]
        u_q = self._u_q = self.learner.grid[self.selector.choose(q, situation(obs, info, self.energy_used))]
        self._held = 1
        if self._env is not None:
            self._env.driving = self.driving
        return u_q

    def make_env(self, **kwargs) -> WorldEnv:
        """A WorldEnv of the run's world and environment settings (kwargs: render_mode, overrides)."""
        env = WorldEnv(self.world, self.config.env, **kwargs)
        self._env = env
        return env


def load_policy(run_dir: str | Path, selector="hasty") -> Policy:
    """The run's final model (else its last checkpoint) driven by `selector`: a behaviour's name, a
    rules file, three weights (energy, hasty, safe), or a `pmrobot.learn.selection.Selector`."""
    from pmrobot.learn.build import load_learner

    cfg, env, learner = load_learner(Path(run_dir))
    return Policy(learner, selector_from(selector), cfg, env.world)
