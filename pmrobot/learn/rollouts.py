"""The rollout engine: episodes of one or more seeds side by side, each in its own environment,
through one batched learner (`run_programs`), and the episode record they fill (`Episode`).

`run_episode` is one seed's one episode; `evaluate_greedy` runs every behaviour greedily and the
controller alone. Training (`pmrobot.learn.training`) and the benchmarks drive episodes through here.
"""

from __future__ import annotations

import collections
import math
import signal
from dataclasses import dataclass, field

import numpy as np

from pmrobot.env.controller import steered_field
from pmrobot.env.rewards import OBJECTIVES
from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.backups import SAFE, safe_margin
from pmrobot.learn.learner import GridActing

METRIC_FIELDS = ("reached", "time_s", "energy", "danger_time_s", "min_danger_distance_m", "collisions", "path_length_m")


@dataclass
class Episode:
    """One trial's outcome; the trajectory only when recorded."""

    behaviour: str
    random: bool
    steps: int = 0
    returns: np.ndarray = field(default_factory=lambda: np.zeros(len(OBJECTIVES)))
    reached: bool = False
    time_s: float = 0.0
    energy: float = 0.0
    danger_time_s: float = 0.0
    min_danger_distance_m: float = math.inf
    collisions: int = 0
    path_length_m: float = 0.0
    exposure_m: float = 0.0  # path length weighted by e^(-d / safe_danger_length_m): metres as if at the danger's edge
    trajectory: dict | None = None
    top_action_share: float | None = None  # greedy episodes: the share of steps at the Q-net's most
    # common torque pair (1: one u_q throughout, so the controller does all the steering)
    in_charge_s: dict | None = None  # a selector's episode: seconds each behaviour drove
    switches: int = 0  # ... and how often the behaviour in charge changed

    def row(self, trial: int, with_random: bool = True) -> dict:
        out = {"trial": trial, "behaviour": self.behaviour}
        if with_random:
            out["random"] = int(self.random)
        out["steps"] = self.steps
        out.update({f"return_{o}": round(float(r), 6) for o, r in zip(OBJECTIVES, self.returns)})
        out.update({name: round(float(getattr(self, name)), 6) for name in METRIC_FIELDS})
        out["reached"] = int(self.reached)
        out["collisions"] = int(self.collisions)
        return out


@dataclass(frozen=True)
class EpisodeSpec:
    """What to run: behaviour index (None: the potential field alone) and mode — 'learn': Steps 1-8
    with exploration (`random`: uniform random torques instead); 'greedy': the behaviour's argmax,
    no noise, no learning; 'controller': the potential field alone (u_q = 0), as it steers while
    `behaviour` drives if one is given (`controller.behaviour_fields`)."""

    behaviour: int | None
    mode: str
    random: bool = False
    record: bool = False
    options: dict | None = None
    """the environment's reset options: the task (`{"start": [x, y, heading_deg], "target": [x, y]}`)"""
    constant: tuple[float, float] | None = None
    """'learn' only: drive this Q-net torque pair throughout instead of choosing (`learner.constant_trials`)"""


def episode_label(spec: EpisodeSpec) -> str:
    """'energy', 'hasty', 'safe'; 'potential_field' (the controller alone), or 'potential_field_safe'
    (the controller alone as it steers for the safe behaviour)."""
    if spec.behaviour is None:
        return "potential_field"
    name = OBJECTIVES[spec.behaviour]
    return f"potential_field_{name}" if spec.mode == "controller" else name


class Rollout:
    """One seed's running episode: its spec, the Episode being filled, and the last observation.
    `first`: the (observation, info) of a reset someone else made (an outside learner's loop, as
    `pmrobot.learn.peer` keeps its training episodes); else this resets the environment."""

    def __init__(self, env: WorldEnv, spec: EpisodeSpec, first: tuple | None = None):
        self.env, self.spec = env, spec
        self.episode = Episode(episode_label(spec), spec.random)
        if first is None:
            env.driving = OBJECTIVES[spec.behaviour] if spec.behaviour is not None else None
            first = env.reset(options=spec.options)
        self.obs, info = first
        self.info = info
        self._exposure_length = env.config.rewards.safe_danger_length_m
        self.episode.min_danger_distance_m = info["danger_distance"]
        self.position = info["position"]
        self._actions: collections.Counter | None = collections.Counter() if spec.mode == "greedy" else None
        self.track = (
            {"t": [0.0], "x": [self.position[0]], "y": [self.position[1]], "heading": [info["heading"]], "energy": [0.0],
             "terrain_r": [None], "terrain_l": [None], "u_r": [], "u_l": [], "u_cr": [], "u_cl": [], "rewards": []}
            if spec.record else None
        )  # t, x, y, heading, energy so far and terrain per state; torques and reward vectors per step

    def add(self, obs: np.ndarray, reward: np.ndarray, info: dict, u_q: np.ndarray) -> None:
        """One step's outcome; `u_q`, the Q-net's torques of the step, is tallied in greedy episodes."""
        ep = self.episode
        ep.steps += 1
        if self._actions is not None:
            self._actions[(float(u_q[0]), float(u_q[1]))] += 1
        ep.returns += reward
        ep.energy += info["energy"]
        ep.danger_time_s += self.env.config.dt if info["danger_distance"] == 0.0 else 0.0
        ep.min_danger_distance_m = min(ep.min_danger_distance_m, info["danger_distance"])
        position = info["position"]
        step = math.dist(self.position, position)
        ep.path_length_m += step
        ep.exposure_m += step * math.exp(-info["danger_distance"] / self._exposure_length)
        self.position, self.obs, self.info = position, obs, info
        if self.track is not None:
            track = self.track
            track["t"].append(info["time_s"])
            track["x"].append(position[0])
            track["y"].append(position[1])
            track["heading"].append(info["heading"])
            track["energy"].append(ep.energy)
            track["terrain_r"].append(info["terrain"][0])
            track["terrain_l"].append(info["terrain"][1])
            track["rewards"].append(np.asarray(reward, dtype=np.float64))
            for key, value in zip(("u_r", "u_l", "u_cr", "u_cl"), (*info["u"], *info["u_c"])):
                track[key].append(value)

    def finish(self, terminated: bool, info: dict) -> Episode:
        ep = self.episode
        ep.reached = bool(terminated)
        ep.time_s = info["time_s"]
        ep.collisions = info["collisions"]
        if self._actions:
            ep.top_action_share = max(self._actions.values()) / ep.steps
        ep.trajectory = {k: np.asarray(v) for k, v in self.track.items()} if self.track is not None else None
        return ep


class Interrupted(KeyboardInterrupt):
    """A run stopped by a signal: `signum` (SIGINT or SIGTERM); `now` if it stopped between two
    control steps (raised here, on the caller's `stop.now`), else at a trial's end (raised by training)."""

    def __init__(self, signum: int = signal.SIGINT, now: bool = False):
        super().__init__(signum, now)
        self.signum, self.now = signum, now


def run_programs(envs: list[WorldEnv], learner: GridActing | None, programs: list, stop=None) -> None:
    """Run seeds side by side: seed i steps `envs[i]` and learns in the learner's seed i.

    `programs[i]` is a generator that yields the EpisodeSpec to run next and is sent each finished
    Episode; a seed stops when its program ends. All seeds' Q-nets are evaluated and updated in one
    batched step; each seed's computation is the one it would do alone. `stop`: anything with a
    `now` attribute, checked before every step; once it is a signal number, Interrupted(now=True) is raised there.
    """
    seeds = len(envs)
    rollouts: list[Rollout | None] = [None] * seeds
    u_q = np.zeros((seeds, 2))
    obs = np.zeros((seeds, envs[0].observation_space.shape[0]), dtype=np.float32)

    def choose(i: int, q: np.ndarray | None, reward: float) -> np.ndarray:
        spec = rollouts[i].spec
        if spec.mode == "controller":
            return np.zeros(2)
        if spec.constant is not None:
            return np.asarray(spec.constant, dtype=float)
        if learner.holding(i):  # within the fitted learner's action hold
            return u_q[i]
        if spec.random:
            return learner.random_action(i)
        return learner.act(q[i], spec.behaviour, reward, i, spec.mode == "learn")

    def start(i: int, result: Episode | None) -> bool:
        """Begin seed i's next episode; False when its program has ended."""
        try:
            spec = next(programs[i]) if result is None else programs[i].send(result)
        except StopIteration:
            rollouts[i] = None
            return False
        rollouts[i] = Rollout(envs[i], spec)
        obs[i] = rollouts[i].obs
        return True

    def first_actions(started: list[int]) -> np.ndarray | None:
        """Choose the started seeds' first torques; returns every seed's Q-net inputs."""
        states = learner.state_inputs(obs) if learner is not None else None
        q = learner.q_grid(states) if learner is not None else None
        for i in started:
            u_q[i] = choose(i, q, 0.0)
        return states

    states = first_actions([i for i in range(seeds) if start(i, None)])
    mask = np.zeros((seeds, len(OBJECTIVES)), dtype=np.float32)
    rewards = np.zeros((seeds, len(OBJECTIVES)), dtype=np.float32)
    cfg = learner.cfg if learner is not None else None
    margins = np.zeros(seeds, dtype=np.float32) if cfg is not None and cfg.safe_backup == "maximin" else None
    learned = rewards.copy() if margins is not None else rewards  # what the learner learns from: the safe column its margin

    def margin_of(info: dict, before: dict, terminated: bool, truncated: bool) -> float:
        """The step's safety margin (`backups.safe_margin`); a run cut off by the time limit ends with at most its timeout margin."""
        margin = safe_margin(info["danger_distance"], info["collisions"] > before["collisions"], cfg.safe_margin_cap_m, cfg.safe_contact_margin,
                             info["danger_depth"], cfg.safe_inside_depth)
        return min(margin, cfg.safe_timeout_margin) if truncated and not terminated else margin
    while any(r is not None for r in rollouts):
        if stop is not None and stop.now:
            raise Interrupted(stop.now, now=True)
        terminal = np.zeros(seeds, dtype=bool)
        reached = np.zeros(seeds, dtype=bool)
        finished = np.zeros(seeds, dtype=bool)
        ended: dict[int, dict] = {}
        mask[:] = 0.0
        for i, rollout in enumerate(rollouts):
            if rollout is None:
                continue
            o, reward, terminated, truncated, info = rollout.env.step(u_q[i])
            if margins is not None:
                margins[i] = margin_of(info, rollout.info, terminated, truncated)
            rollout.add(o, reward, info, u_q[i])
            obs[i], rewards[i], terminal[i] = o, reward, terminated or (truncated and rollout.env.config.time_input)  # time left is seen: the limit ends it
            reached[i] = terminated
            if rollout.spec.mode == "learn":
                mask[i] = learner.masks[rollout.spec.behaviour]
            if terminated or truncated:
                ended[i], finished[i] = info, True
        next_states = learner.state_inputs(obs) if learner is not None else None
        if margins is not None:  # the safe objective learns its margin, not its reward (learner.safe_backup)
            learned[:] = rewards
            learned[:, SAFE] = margins
        q_next = learner.step(states, u_q, learned, next_states, terminal, mask, finished) if learner is not None else None
        states = next_states
        started = []
        for i, rollout in enumerate(rollouts):
            if rollout is None:
                continue
            if i in ended:
                if start(i, rollout.finish(bool(reached[i]), ended[i])):
                    started.append(i)
            else:
                behaviour = rollout.spec.behaviour
                u_q[i] = choose(i, q_next, float(rewards[i, behaviour]) if behaviour is not None else 0.0)
        if started:
            states = first_actions(started)  # with the weights after this step's update


def run_episode(env: WorldEnv, learner: GridActing | None, behaviour: int | None, mode: str, random: bool = False, record: bool = False,
                options: dict | None = None) -> Episode:
    """One trial of one seed (see EpisodeSpec for the modes); `options`: the task, as reset takes it."""
    done: list[Episode] = []

    def program():
        done.append((yield EpisodeSpec(behaviour, mode, random, record, options)))

    run_programs([env], learner, [program()])
    return done[0]




def evaluate_greedy(env: WorldEnv, learner: GridActing, record: bool = False, options: dict | None = None) -> list[Episode]:
    """Greedy rollouts of every behaviour, then of the potential field alone; with
    `controller.behaviour_fields`, also of the controller alone as it steers for each behaviour whose
    field is not the default one ('potential_field_safe': what the safe behaviour owes its controller)."""
    episodes = [run_episode(env, learner, b, "greedy", record=record, options=options) for b in range(len(OBJECTIVES))]
    episodes.append(run_episode(env, None, None, "controller", record=record, options=options))
    controller = env.config.controller
    for b, name in enumerate(OBJECTIVES):
        if steered_field(controller, name) != steered_field(controller, None):
            episodes.append(run_episode(env, None, b, "controller", record=record, options=options))
    return episodes


def run_actions(env: WorldEnv, act, label: str, record: bool = False, driver=None, options: dict | None = None) -> Episode:
    """One episode of `act(obs, info) -> u_q` (anyone's controller of the Q-net's torques). With
    `driver() -> name` (the behaviour in charge after each act), the Episode's `in_charge_s` gives the
    time each drove and `switches` how often it changed; a recorded trajectory has `driving` per step."""
    rollout = Rollout(env, EpisodeSpec(None, "policy", record=record, options=options))
    in_charge: dict[str, float] = {}
    driving: list[str] = []
    previous, switches = None, 0
    while True:
        u_q = act(rollout.obs, rollout.info)
        if driver is not None:
            name = env.driving = driver()
            in_charge[name] = in_charge.get(name, 0.0) + env.config.dt
            switches += previous is not None and name != previous
            previous = name
            driving.append(name)
        obs, reward, terminated, truncated, info = env.step(u_q)
        rollout.add(obs, reward, info, u_q)
        if terminated or truncated:
            ep = rollout.finish(terminated, info)
            break
    ep.behaviour = label
    if driver is not None:
        ep.in_charge_s = {k: round(v, 6) for k, v in in_charge.items()}
        ep.switches = switches
        if ep.trajectory is not None:
            ep.trajectory["driving"] = np.asarray(driving)
    return ep


def run_policy(env: WorldEnv, policy, record: bool = False, label: str | None = None, options: dict | None = None) -> Episode:
    """One greedy episode driven by a `pmrobot.learn.policy.Policy` (a selector over the learned behaviours)."""
    return run_actions(env, policy, label or policy.selector.name, record, driver=lambda: policy.driving, options=options)
