"""Training configurations: `train/*.yaml` -> `TrainConfig`, every key checked like a world file.

A config file has the top-level keys of `TrainConfig` and one section per settings class:

    seed: 0
    trials: 1000
    env:        {dt: 0.1, substeps: 4, time_limit_s: 0, qnet_torque_bound: 0.004}
    controller: {forward_torque: 0.012, ...}     # PotentialFieldConfig
    rewards:    {recipe: aligned, ...}           # RewardConfig
    learner:    {gamma: 0.7, lr: 0.001, ...}     # LearnerConfig

Omitted keys take the defaults documented on the dataclasses. The resolved config (every key) is
written beside each run as `config.yaml`. A `peer:` section (PeerConfig) makes the run a stock
learner's instead of the vector Q-net's (`pmrobot peer`).
"""

from __future__ import annotations

import dataclasses
import difflib
from dataclasses import dataclass, field, fields
from pathlib import Path

import yaml

from pmrobot.env.controller import CONTROLLER_FIELDS, CONTROLLER_KINDS, PotentialFieldConfig
from pmrobot.env.fields import TERRAIN_AT
from pmrobot.env.rewards import ENERGY_MEASURES, ENERGY_TERMS, OBJECTIVES, PROGRESS_POTENTIALS, RECIPES, RewardConfig
from pmrobot.env.settings import EnvConfig
from pmrobot.files.yamlread import FileProblems, Invalid, NodeReader, read_text
from pmrobot.learn.learner_config import AC_CRITICS, FIT_LOSSES, FIT_NETS, FIT_TARGETS, LEARNER_KINDS, SAFE_BACKUPS, LearnerConfig

PEER_ALGOS = ("none", "ppo", "dqn")
"""peer.algo: none (the vector Q-net), or a stock learner of Stable-Baselines3 on one objective (pmrobot.learn.peer)"""

CHOICES = {("peer", "algo"): PEER_ALGOS, ("peer", "objective"): OBJECTIVES, ("env", "field_terrain_at"): TERRAIN_AT, ("env", "energy_measure"): ENERGY_MEASURES, ("controller", "kind"): CONTROLLER_KINDS, ("controller", "field"): CONTROLLER_FIELDS, ("rewards", "recipe"): RECIPES, ("rewards", "energy_term"): ENERGY_TERMS, ("rewards", "progress"): PROGRESS_POTENTIALS, ("learner", "kind"): LEARNER_KINDS, ("learner", "fit_loss"): FIT_LOSSES, ("learner", "fit_targets"): FIT_TARGETS, ("learner", "fit_net"): FIT_NETS, ("learner", "safe_backup"): SAFE_BACKUPS, ("learner", "ac_critic"): AC_CRITICS}




@dataclass(frozen=True)
class PeerConfig:
    """A stock learner in place of the vector Q-net (`pmrobot peer`, pmrobot.learn.peer): Stable-Baselines3's
    PPO or DQN on one objective's reward alone, over the Q-net's torque grid, on the recipe's own
    environment. Stable-Baselines3's defaults, except where a key below says otherwise."""

    algo: str = "none"
    """none: the vector Q-net (every other key of this section unused); ppo or dqn"""
    objective: str = "safe"
    """the one objective whose reward the peer learns: energy, hasty or safe"""
    steps: int = 200_000
    """environment steps of training"""
    eval_every: int = 10_000
    """a greedy rollout from the world's start after every this many environment steps (the learning curve); 0: only at the end"""
    gamma: float = 0.99
    """the discount (Stable-Baselines3's default)"""
    ppo_batch_size: int = 256
    """PPO's minibatch (SB3's default 64; 256 takes a quarter of the gradient steps per 2048-step rollout)"""
    dqn_buffer_size: int = 200_000
    """DQN's replay buffer (SB3's default 1,000,000)"""
    dqn_exploration_fraction: float = 0.3
    """DQN: the share of the steps over which epsilon falls from 1 to 0.05 (SB3's default 0.1)"""


MAX_PEER_STEPS = 10_000_000
"""peer.steps: about 2 hours of PPO on one core (200k steps take about 2 minutes)"""
MAX_RANGE_BEAMS = 360
"""range-sensor beams: one a degree"""


@dataclass(frozen=True)
class TrainConfig:
    seed: int = 0
    """seeds the Q-net's initial weights and all exploration noise"""
    trials: int = 1000
    """trials (episodes) in all; the behaviours take turns (paper Fig. 3)"""
    eval_every: int = 30
    """greedy rollouts of every behaviour after every this many trials (learning curves); 0: never"""
    checkpoint_every: int = 50
    """write a checkpoint after every this many trials"""
    checkpoint_every_s: float = 60.0
    """and after the first trial to end this many seconds after the last checkpoint"""
    env: EnvConfig = field(default_factory=EnvConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    peer: PeerConfig = field(default_factory=PeerConfig)

    @property
    def recipe(self) -> str:
        return self.env.rewards.recipe


class ConfigError(FileProblems):
    """A training config could not be loaded; `problems` lists every reason."""


_ENV_FIELDS = tuple(f.name for f in fields(EnvConfig) if f.name not in ("controller", "rewards"))
_TOP_FIELDS = tuple(f.name for f in fields(TrainConfig) if f.name not in ("env", "learner", "peer"))
SECTIONS = {"env": EnvConfig, "controller": PotentialFieldConfig, "rewards": RewardConfig, "learner": LearnerConfig, "peer": PeerConfig}


def _read_fields(reader: NodeReader, cls, node: yaml.Node, section: str, names: tuple[str, ...]) -> dict:
    given = reader.keys(node, section, names)
    defaults = {f.name: f.default for f in fields(cls)}
    values = {}
    for name, value_node in given.items():
        path = f"{section}.{name}" if section else name
        default = defaults[name]
        try:
            if isinstance(default, bool):
                values[name] = reader.boolean(value_node, path)
            elif isinstance(default, int):
                values[name] = reader.integer(value_node, path)
            elif isinstance(default, float):
                values[name] = reader.number(value_node, path)
            else:
                text = reader.text(value_node, path)
                choices = CHOICES.get((section, name))
                if choices and text not in choices:
                    guess = difflib.get_close_matches(text, choices, n=1)
                    hint = f"; did you mean '{guess[0]}'?" if guess else ""
                    raise reader.fail(value_node, path, f"'{text}' is not one of {', '.join(choices)}{hint}")
                values[name] = text
        except Invalid:
            continue
    return values


# Upper limits, so that a value written by accident (a step of 1e-9 s, a grid of 2000) is refused
# before it allocates or runs for hours; each from measured costs (docs/worlds.md, "Limits").
MAX_TRIALS = 100_000
"""about 2 hours of the paper world on one core (a trial takes about 0.06 s)"""
MAX_SEEDS = 1_000
"""seeds in one `--seeds` or sweep list: each is a whole training run"""
MIN_DT, MAX_DT = 0.001, 1.0
"""the control step [s]: 1 ms keeps a 40 s episode at 40,000 steps and the dynamics cross-check at 20,000"""
MAX_SUBSTEPS = 64
MAX_GRID_SIZE = 21
"""441 torque pairs: the argmax costs a forward pass per pair, about 18 x the default 5 x 5 grid"""
MAX_HIDDEN = 1024
MAX_N_STEP = 100
MAX_REPLAY = 256
"""transitions per replayed update: 256 makes each step's forward pass about 250 times the paper's"""
MAX_REPLAY_CAPACITY = 2_000_000
"""transitions kept per seed: about 400 MB a seed"""
MAX_STORE_CAPACITY = 5_000_000
"""fitted: transitions stored per seed: about 1 GB a seed at 18 state inputs (see STORE_BYTES_LIMIT)"""
MAX_FIT_WORK = 200_000
"""fitted: fit_iterations x fit_batches per refit: about a minute of optimiser steps at a batch of 256"""
MAX_FIT_BATCH = 65_536
MAX_FIT_HIDDEN = 1024
MAX_FIT_LAYERS = 8
MAX_ACTION_HOLD = 100
MAX_AC_ROLLOUT = 1_000_000
MIN_FIELD_RESOLUTION_M = 0.005
MAX_FIELD_NODES = 20_000_000
"""about 5 GB and minutes to compute (250 bytes and 9 us per node, measured)"""


def _check_ranges(reader: NodeReader, cfg: TrainConfig, nodes: dict) -> None:
    checks = [
        ("trials", 1 <= cfg.trials <= MAX_TRIALS, f"must be in [1, {MAX_TRIALS:,}] (a trial takes about 0.06 s on the paper world; continue a longer run with --resume --trials)"),
        ("eval_every", cfg.eval_every >= 0, "must be 0 (never) or more"),
        ("checkpoint_every", cfg.checkpoint_every >= 1, "must be at least 1"),
        ("checkpoint_every_s", cfg.checkpoint_every_s > 0, "must be positive"),
        ("env.dt", MIN_DT <= cfg.env.dt <= MAX_DT, f"must be in [{MIN_DT:g}, {MAX_DT:g}] s (the paper's 0.1; below {MIN_DT:g} s an episode's steps outgrow memory and time)"),
        ("env.substeps", 1 <= cfg.env.substeps <= MAX_SUBSTEPS, f"must be in [1, {MAX_SUBSTEPS}]"),
        ("env.time_limit_s", cfg.env.time_limit_s >= 0, "must be 0 (automatic) or more"),
        ("env.time_limit_factor", cfg.env.time_limit_factor > 0, "must be positive"),
        ("env.time_limit_min_s", cfg.env.time_limit_min_s >= 0, "must be 0 or more"),
        ("env.field_resolution_m", cfg.env.field_resolution_m >= MIN_FIELD_RESOLUTION_M, f"must be at least {MIN_FIELD_RESOLUTION_M:g} m"),
        ("env.range_beams", 0 <= cfg.env.range_beams <= MAX_RANGE_BEAMS, f"must be in [0, {MAX_RANGE_BEAMS}] (two segment queries a beam and step)"),
        ("env.range_m", 0 < cfg.env.range_m <= 1000, "must be in (0, 1000] m"),
        ("env.input_distance_m", 0 <= cfg.env.input_distance_m <= 1000, "must be 0 (the world's diagonal) or a distance in (0, 1000] m"),
        ("env.field_max_nodes", 10_000 <= cfg.env.field_max_nodes <= MAX_FIELD_NODES, f"must be in [10,000, {MAX_FIELD_NODES:,}] (250 bytes and 9 us per node)"),
        ("env.field_margin_m", cfg.env.field_margin_m >= 0, "must be 0 or more"),
        ("env.field_danger_margin_m", cfg.env.field_danger_margin_m >= 0, "must be 0 or more"),
        ("env.qnet_torque_bound", cfg.env.qnet_torque_bound > 0, "must be positive"),
        ("env.motor_constant", cfg.env.motor_constant > 0, "must be positive [(N m)^2 / W]"),
        ("env.standby_power", cfg.env.standby_power >= 0, "must be 0 or more [W]"),
        ("env.standby_power", cfg.env.standby_power == 0 or cfg.env.energy_measure == "electrical", "counts only in joules: set env.energy_measure: electrical, or standby_power: 0"),
        ("rewards.energy_credits_motion", not cfg.env.rewards.energy_credits_motion or cfg.env.energy_measure == "electrical", "credits joules of motion: set env.energy_measure: electrical, or energy_credits_motion: false"),
        ("learner.gamma", 0 <= cfg.learner.gamma < 1, "must be in [0, 1)"),
        *((f"learner.gamma_{o}", 0 <= getattr(cfg.learner, f"gamma_{o}") < 1, "must be in [0, 1) (0: learner.gamma)") for o in ("energy", "hasty", "safe")),
        ("learner.lr", cfg.learner.lr > 0, "must be positive"),
        ("learner.lr_final_factor", 0 <= cfg.learner.lr_final_factor <= 1, "must be in [0, 1] (1: constant)"),
        ("learner.grid_size", 2 <= cfg.learner.grid_size <= MAX_GRID_SIZE, f"must be in [2, {MAX_GRID_SIZE}] ({MAX_GRID_SIZE}: {MAX_GRID_SIZE ** 2} torque pairs per argmax; the paper's 5)"),
        ("learner.hidden", 1 <= cfg.learner.hidden <= MAX_HIDDEN, f"must be in [1, {MAX_HIDDEN}] (the paper's 50)"),
        ("learner.sigma_max_factor", cfg.learner.sigma_max_factor >= 0, "must be 0 or more"),
        ("learner.target_tau", 0 <= cfg.learner.target_tau <= 1, "must be in [0, 1] (0: no target network)"),
        ("learner.n_step", 1 <= cfg.learner.n_step <= MAX_N_STEP, f"must be in [1, {MAX_N_STEP}] (steps summed before bootstrapping; 1: the paper's)"),
        ("learner.replay", 0 <= cfg.learner.replay <= MAX_REPLAY, f"must be in [0, {MAX_REPLAY}] (transitions per replayed update; 0: none)"),
        ("learner.replay_capacity", 1 <= cfg.learner.replay_capacity <= MAX_REPLAY_CAPACITY, f"must be in [1, {MAX_REPLAY_CAPACITY:,}] (about 200 bytes a transition per seed)"),
        ("learner.fit_every", cfg.learner.fit_every >= 1, "must be at least 1 (trials between refits)"),
        ("learner.fit_iterations", cfg.learner.fit_iterations >= 1, "must be at least 1"),
        ("learner.fit_batches", cfg.learner.fit_batches >= 1, "must be at least 1"),
        ("learner.fit_batches", cfg.learner.fit_iterations * cfg.learner.fit_batches <= MAX_FIT_WORK, f"fit_iterations x fit_batches must be at most {MAX_FIT_WORK:,} per refit (about a minute of optimiser steps)"),
        ("learner.fit_batch_size", 1 <= cfg.learner.fit_batch_size <= MAX_FIT_BATCH, f"must be in [1, {MAX_FIT_BATCH:,}]"),
        ("learner.fit_lr", cfg.learner.fit_lr > 0, "must be positive"),
        ("learner.fit_lr_final_factor", 0 <= cfg.learner.fit_lr_final_factor <= 1, "must be in [0, 1] (1: constant)"),
        ("learner.fit_hidden", 1 <= cfg.learner.fit_hidden <= MAX_FIT_HIDDEN, f"must be in [1, {MAX_FIT_HIDDEN}]"),
        ("learner.fit_layers", 1 <= cfg.learner.fit_layers <= MAX_FIT_LAYERS, f"must be in [1, {MAX_FIT_LAYERS}]"),
        ("learner.action_hold", 1 <= cfg.learner.action_hold <= MAX_ACTION_HOLD, f"must be in [1, {MAX_ACTION_HOLD}] control steps (1: chosen every step)"),
        ("learner.epsilon_start", 0 <= cfg.learner.epsilon_start <= 1, "must be in [0, 1]"),
        ("learner.epsilon_end", 0 <= cfg.learner.epsilon_end <= 1, "must be in [0, 1]"),
        ("learner.epsilon_fraction", 0 < cfg.learner.epsilon_fraction <= 1, "must be in (0, 1] (the share of the trials over which epsilon falls; 1: all)"),
        ("learner.n_step", cfg.learner.n_step == 1 or cfg.learner.kind == "online" or cfg.learner.safe_backup == "sum",
         "n-step targets of the fitted learner need learner.safe_backup sum (a maximin's least margin does not chain over holds)"),
        ("learner.random_segment", cfg.learner.random_segment == 0 or 1 <= cfg.learner.random_segment <= 100_000, "must be 0 (a fresh random torque every choice) or a mean of 1 to 100,000 choices"),
        ("learner.safe_margin_cap_m", 0 < cfg.learner.safe_margin_cap_m <= 1000, "must be in (0, 1000] m"),
        ("learner.safe_inside_depth", 0 <= cfg.learner.safe_inside_depth <= 100, "must be in [0, 100]: 0 leaves the margin at 0 inside danger, 1 makes it a signed distance"),
        ("learner.safe_contact_margin", -1000 <= cfg.learner.safe_contact_margin <= 0, "must be in [-1000, 0]: a contact is no safer than touching danger"),
        ("learner.safe_timeout_margin", -1000 <= cfg.learner.safe_timeout_margin <= 0, "must be in [-1000, 0]: a run that never arrives is no safer than touching danger"),
        ("learner.safe_backup", cfg.learner.safe_backup == "sum" or cfg.learner.kind == "fitted" or (cfg.learner.n_step == 1 and cfg.learner.replay == 0),
         "maximin with the online learner needs learner.n_step 1 and learner.replay 0 (its one-step target)"),
        ("learner.fit_target_pool", 256 <= cfg.learner.fit_target_pool <= MAX_STORE_CAPACITY, f"must be in [256, {MAX_STORE_CAPACITY:,}] transitions"),
        ("learner.trial_streams", not cfg.learner.trial_streams or cfg.learner.kind == "fitted", "needs learner.kind fitted (the online learner's net changes every step, so its trials cannot run side by side)"),
        ("learner.ac_hidden", 1 <= cfg.learner.ac_hidden <= MAX_FIT_HIDDEN, f"must be in [1, {MAX_FIT_HIDDEN}]"),
        ("learner.ac_layers", 1 <= cfg.learner.ac_layers <= MAX_FIT_LAYERS, f"must be in [1, {MAX_FIT_LAYERS}]"),
        ("learner.ac_lr", cfg.learner.ac_lr > 0, "must be positive"),
        ("learner.ac_rollout", 1 <= cfg.learner.ac_rollout <= MAX_AC_ROLLOUT, f"must be in [1, {MAX_AC_ROLLOUT:,}] steps (about 200 bytes each)"),
        ("learner.ac_epochs", 1 <= cfg.learner.ac_epochs <= 100, "must be in [1, 100]"),
        ("learner.ac_batch_size", 2 <= cfg.learner.ac_batch_size <= MAX_FIT_BATCH, f"must be in [2, {MAX_FIT_BATCH:,}]"),
        ("learner.ac_clip", 0 < cfg.learner.ac_clip < 1, "must be in (0, 1)"),
        ("learner.ac_gae_lambda", 0 <= cfg.learner.ac_gae_lambda <= 1, "must be in [0, 1]"),
        ("learner.ac_entropy", cfg.learner.ac_entropy >= 0, "must be 0 or more"),
        ("learner.ac_value_coef", cfg.learner.ac_value_coef > 0, "must be positive"),
        ("learner.ac_max_grad_norm", cfg.learner.ac_max_grad_norm > 0, "must be positive"),
        *((f"learner.{key}", cfg.learner.kind != "actor_critic" or ok, f"learner.kind actor_critic {why}") for key, ok, why in (
            ("random_trials", not cfg.learner.random_trials, "learns on-policy: set random_trials: false (every trial is a behaviour's own, exploring by its policy)"),
            ("constant_trials", not cfg.learner.constant_trials, "learns on-policy: set constant_trials: false"),
            ("safe_backup", cfg.learner.safe_backup == "sum", "learns the return of each objective's rewards: set safe_backup: sum"),
            ("n_step", cfg.learner.n_step == 1, "uses GAE(lambda) returns (learner.ac_gae_lambda): set n_step: 1"),
        )),
        ("peer.steps", 1 <= cfg.peer.steps <= MAX_PEER_STEPS, f"must be in [1, {MAX_PEER_STEPS:,}] environment steps (200,000 take about 2 minutes of PPO on one core)"),
        ("peer.eval_every", 0 <= cfg.peer.eval_every <= MAX_PEER_STEPS, "must be 0 (only at the end) or a number of environment steps"),
        ("peer.eval_every", cfg.peer.eval_every == 0 or cfg.peer.steps // cfg.peer.eval_every <= 10_000, "must leave at most 10,000 greedy rollouts (steps / eval_every)"),
        ("peer.gamma", 0 <= cfg.peer.gamma < 1, "must be in [0, 1)"),
        ("peer.ppo_batch_size", 2 <= cfg.peer.ppo_batch_size <= 2048, "must be in [2, 2048] (PPO's rollout is 2048 steps)"),
        ("peer.dqn_buffer_size", 1_000 <= cfg.peer.dqn_buffer_size <= MAX_REPLAY_CAPACITY, f"must be in [1,000, {MAX_REPLAY_CAPACITY:,}] transitions"),
        ("peer.dqn_exploration_fraction", 0 < cfg.peer.dqn_exploration_fraction <= 1, "must be in (0, 1]"),
        ("learner.store_capacity", 1 <= cfg.learner.store_capacity <= MAX_STORE_CAPACITY, f"must be in [1, {MAX_STORE_CAPACITY:,}] transitions per seed (about 200 bytes each)"),
    ]
    for path, ok, message in checks:
        if not ok:
            reader.report(nodes.get(path), path, message)


def _nodes_by_path(root: yaml.Node) -> dict[str, yaml.Node]:
    """'section.key' -> value node, for range messages."""
    out = {}
    if isinstance(root, yaml.MappingNode):
        for k, v in root.value:
            out[k.value] = v
            if isinstance(v, yaml.MappingNode):
                for k2, v2 in v.value:
                    out[f"{k.value}.{k2.value}"] = v2
    return out


def parse_config(text: str, filename: str = "<string>", base: TrainConfig | None = None) -> TrainConfig:
    """A TrainConfig from YAML text: `base` (default: the defaults) with the file's keys replaced."""
    reader = NodeReader(filename)
    base = base or TrainConfig()
    root = reader.compose(text, "the file is empty")
    if root is None and reader.problems and "empty" in reader.problems[0].message:
        reader.problems.clear()
        return base
    if root is None:
        raise ConfigError(reader.problems)
    try:
        top = reader.keys(root, "", _TOP_FIELDS + tuple(SECTIONS))
    except Invalid:
        raise ConfigError(reader.sorted_problems()) from None
    top_values = {}
    for name in _TOP_FIELDS:
        if name in top:
            try:
                read = reader.number if isinstance(getattr(base, name), float) else reader.integer
                top_values[name] = read(top[name], name)
            except Invalid:
                pass
    section_values = {}
    for section, cls in SECTIONS.items():
        if section in top:
            names = _ENV_FIELDS if section == "env" else tuple(f.name for f in fields(cls))
            try:
                section_values[section] = _read_fields(reader, cls, top[section], section, names)
            except Invalid:
                section_values[section] = {}
    env = dataclasses.replace(
        base.env,
        **section_values.get("env", {}),
        controller=dataclasses.replace(base.env.controller, **section_values.get("controller", {})),
        rewards=dataclasses.replace(base.env.rewards, **section_values.get("rewards", {})),
    )
    cfg = dataclasses.replace(base, **top_values, env=env, learner=dataclasses.replace(base.learner, **section_values.get("learner", {})),
                              peer=dataclasses.replace(base.peer, **section_values.get("peer", {})))
    _check_ranges(reader, cfg, _nodes_by_path(root))
    if reader.problems:
        raise ConfigError(reader.sorted_problems())
    return cfg


def load_config(path: str | Path) -> TrainConfig:
    return parse_config(read_text(path, ConfigError), str(path))


def config_to_dict(cfg: TrainConfig) -> dict:
    """The file form of a config: top-level keys and the four sections, every key present; the peer
    section only where it is not the default (a Q-net run's file is as it was before peers existed)."""
    out = {name: getattr(cfg, name) for name in _TOP_FIELDS}
    out["env"] = {name: getattr(cfg.env, name) for name in _ENV_FIELDS}
    out["controller"] = dataclasses.asdict(cfg.env.controller)
    out["rewards"] = dataclasses.asdict(cfg.env.rewards)
    out["learner"] = dataclasses.asdict(cfg.learner)
    if cfg.peer != PeerConfig():
        out["peer"] = dataclasses.asdict(cfg.peer)
    return out


def config_to_yaml(cfg: TrainConfig) -> str:
    return yaml.safe_dump(config_to_dict(cfg), sort_keys=False)


def parse_seeds(text: str) -> tuple[int, ...]:
    """'0-7', '0,3,5' or '2-4,9': distinct non-negative seeds in the order given (ValueError if not)."""
    seeds: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.strip().partition("-")
        try:
            first, last = int(lo), int(hi) if hi else int(lo)
        except ValueError:
            raise ValueError(f"{text!r} is not a list of seeds such as 0-7 or 0,3,5") from None
        if first < 0 or last < first:
            raise ValueError(f"{text!r} is not a list of seeds such as 0-7 or 0,3,5")
        if len(seeds) + last - first + 1 > MAX_SEEDS:
            raise ValueError(f"{text!r} names more than {MAX_SEEDS:,} seeds (limit {MAX_SEEDS:,}: each is a training run)")
        seeds += range(first, last + 1)
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"{text!r} names a seed twice")
    return tuple(seeds)
