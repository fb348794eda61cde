"""The reward vector `[r_energy, r_hasty, r_safe]`: small pure terms and two recipes.

`paper` is eqs. (5)-(8) as read (docs/learning.md, docs/deviations.md), every constant a setting. `aligned` is ours: the
same three intents, but each objective's undiscounted return equals, up to a constant, minus the
metric that judges it (energy spent, time taken, danger exposure), plus a bonus for arriving; no
positive per-step reward makes arriving a loss. The "progress" term in `aligned` telescopes to the
start's distance to the target, a constant: it guides the learner without changing what is best.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

OBJECTIVES = ("energy", "hasty", "safe")
"""Component order of every reward and Q vector, and the names used in logs."""

RECIPES = ("paper", "aligned")
ENERGY_TERMS = ("printed", "exp100")
PROGRESS_POTENTIALS = ("straight", "terrain", "field")


class StepOutcome(NamedTuple):
    """What one control step did: everything a reward term may look at (a NamedTuple: built every
    step, and a frozen dataclass costs several times as much to build)."""

    u_r: float
    u_l: float
    """commanded wheel torques, u_c + u_q"""
    dt: float
    target_distance_before: float
    target_distance: float
    """D [m] before and after the step"""
    obstacle_clearance: float
    """distance from the footprint's edge to the nearest obstacle [m], 0 in contact"""
    danger_distance: float
    """distance from the robot's centre to the nearest danger region [m], 0 inside"""
    reached: bool
    collided: bool
    """a contact with an obstacle or a wall began during the step"""
    potential_before: float = 0.0
    potential: float = 0.0
    """the energy and hasty objectives' progress potential before and after the step [m]: the target
    distance (`progress: straight`), that distance with terrain surcharges (`terrain`), or the terrain
    cost-to-go field (`field`); used by the aligned recipe"""
    travelled: float = 0.0
    """path length of the step [m]"""
    safe_potential_before: float = 0.0
    safe_potential: float = 0.0
    """the safe objective's progress potential before and after the step [m]: the target distance
    (`straight`, `terrain`) or the safe cost-to-go field (`field`); used by the aligned recipe"""
    exposure_ahead_before: float = 0.0
    exposure_ahead: float = 0.0
    """danger exposure along the straight line to the target (sensors.exposure_ahead) [m], before and
    after the step; the safe look-ahead of `progress: straight | terrain` (0 otherwise)"""
    slowness: float = 1.0
    """1/torque_scale of the ground under the wheels during the step (mean of the two wheels): the
    terrain field's price per metre there"""
    energy: float = 0.0
    """the step's increment of the energy metric (EnvConfig.energy_measure); used by the aligned recipe"""
    timed_out: bool = False
    """the time limit ends the episode with this step, short of the target"""
    stored: float = 0.0
    """the robot's kinetic energy after the step minus before it [J] (`rewards.energy_credits_motion`; 0 otherwise)"""
    nearest_before: float = 0.0
    nearest: float = 0.0
    """the nearest the robot's centre has come to danger this episode [m], before and after the step"""


@dataclass(frozen=True)
class RewardConfig:
    recipe: str = "paper"
    """'paper' (eqs. 5-8 as read) or 'aligned' (ours)"""
    # -- paper ---------------------------------------------------------------------------
    energy_term: str = "exp100"
    """r1's torque term: 'printed' 4/(1+100 e^(|u_r|+|u_l|)) (flat: varies by 0.0016 over the sensible
    range) or 'exp100' 4/(1+e^(100(|u_r|+|u_l|)))"""
    torque_limit: float = 0.04
    """P = overpower_penalty when |u_r| or |u_l| exceeds this (eq. 6)"""
    overpower_penalty: float = -10.0
    obstacle_amplitude: float = 10.0
    """r_obs = -amplitude e^(-obstacle_decay d_obs) when close; the paper prints 100"""
    obstacle_decay: float = 5.0
    """[1/m]"""
    obstacle_close_m: float = 0.5
    """r_obs applies its penalty within this clearance, else +obstacle_far_reward"""
    obstacle_far_reward: float = 1.0
    danger_amplitude: float = 100.0
    """r3's -amplitude e^(-danger_decay d_da) (eq. 8)"""
    danger_decay: float = 5.0
    """[1/m]"""
    hasty_gain: float = 4.0
    """r2 = hasty_gain (v_tar + e^-D) + r_obs (eq. 7)"""
    # -- aligned ---------------------------------------------------------------------------
    reference_speed: float = 0.0
    """[m/s] progress is counted in steps at this speed; 0: the potential field's cruising speed
    on plain ground (1.13 m/s with the defaults)"""
    energy_per_metre: float = 0.0
    """commanded torque-seconds per metre on plain ground at steady state; 0: the robot's 2c/(k r)
    (0.0213 for the paper's robot)"""
    arrival_bonus: float = 10.0
    """added to every objective on reaching the target"""
    collision_penalty: float = 5.0
    """subtracted from every objective when a contact begins"""
    timeout_penalty: float = 0.0
    """aligned recipe: subtracted from every objective when the time limit ends an episode short of the
    target (0: none; a crawl that never arrives otherwise costs nothing)"""
    safe_danger_cost: float = 5.0
    """safe's cost per step's length of path (at the reference speed) at the danger boundary and
    inside; decays as e^(-d/safe_danger_length_m) outside. Per metre, not per second: passing the
    danger quickly is not safer"""
    safe_danger_length_m: float = 1.0
    safe_lookahead: bool = True
    """aligned, `progress: straight | terrain`: safe's potential also counts the danger exposure along the
    straight line to the target, so that the danger ahead is seen before it is near (the `field`
    potential holds the exposure of the whole route already)"""
    safe_dwell_cost: bool = False
    """aligned: inside danger a step costs safe at least the exposure of a step at the reference
    speed, so that lingering there pays as if crossing at cruising speed (the exposure is otherwise
    per metre of path, and a robot that stops in the mud pays nothing while its danger time grows)"""
    energy_credits_motion: bool = False
    """aligned, electrical energy only: the energy objective is credited the kinetic energy a step
    stores and charged what it releases (potential-based shaping: a return changes by the kinetic
    energy at the end, less that at the start, nothing else). Without it a step that speeds the
    robot up pays at once for what it buys later"""
    safe_approach_cost: float = 0.0
    """aligned: safe also pays this many reference steps for every metre by which the episode's nearest
    approach to danger shrinks (a return of minus cost x (the start's danger distance - the episode's
    minimum distance from danger): the safe score itself, as a sum of steps); 0: none"""
    safe_length_cost: bool = False
    """aligned: safe also pays the terrain price of its path (1/torque_scale per metre), so that its
    reward is minus the safe field's own cost per step: zero along the safe field's descent at any
    speed, negative off it, and its return minus the safe field's cost of the path taken (exposure
    plus priced length). False: safe pays the exposure only, and with gamma < 1 the field's priced
    length in its progress pays it to hurry"""
    progress: str = "field"
    """aligned: the potentials whose decrease counts as progress (each telescopes to a constant over a
    trial: potential-based shaping). 'field' (default): the cost-to-go fields of `pmrobot.env.fields`,
    which see obstacles, terrain and danger along the route the robot can take; 'terrain': the
    straight-line distance to the target with each metre of slippery or danger ground on it counted
    as 1/torque_scale metres; 'straight': the plain distance to the target"""


# -- terms ------------------------------------------------------------------------------------


ENERGY_MEASURES = ("torque", "electrical")


def energy(u_r: float, u_l: float, dt: float) -> float:
    """Commanded torque spent in a step, (|u_r| + |u_l|) dt: the 'torque' energy metric's increment."""
    return (abs(u_r) + abs(u_l)) * dt


def electrical_energy(u_r: float, u_l: float, speed_r: float, speed_l: float, dt: float, drive_gain: float, wheel_radius: float, motor_constant: float) -> float:
    """The motors' electrical energy over a step [J], the 'electrical' metric's increment: per wheel
    max(0, k u w + (k u)^2 / K) dt, shaft power at the wheel's mean angular speed w = speed / r over
    the step (its ground speed [m/s]; slip is not modelled) plus copper loss. Nothing is regenerated
    when a motor brakes. At a steady speed v both terms grow with v, so that faster costs more per metre."""
    total = 0.0
    for u, speed in ((u_r, speed_r), (u_l, speed_l)):
        torque = drive_gain * u
        total += max(0.0, torque * speed / wheel_radius + torque * torque / motor_constant)
    return total * dt


def torque_reward(u_r: float, u_l: float, reading: str) -> float:
    """Eq. (6)'s first term, in the reading chosen."""
    total = abs(u_r) + abs(u_l)
    if reading == "printed":
        return 4.0 / (1.0 + 100.0 * math.exp(total))
    return 4.0 / (1.0 + math.exp(min(100.0 * total, 700.0)))


def overpower(u_r: float, u_l: float, limit: float, penalty: float) -> float:
    """P of eq. (6)."""
    return penalty if abs(u_r) > limit or abs(u_l) > limit else 0.0


def obstacle_reward(clearance: float, close: float, amplitude: float, decay: float, far_reward: float) -> float:
    """r_obs: a penalty growing towards contact when close, a reward for keeping away."""
    return -amplitude * math.exp(-decay * clearance) if clearance < close else far_reward


def target_attraction(distance: float) -> float:
    """e^(-D)."""
    return math.exp(-distance)


def approach_speed(before: float, after: float, dt: float) -> float:
    """v_tar = -dD/dt [m/s]."""
    return (before - after) / dt


def danger_penalty(distance: float, amplitude: float, decay: float) -> float:
    """Eq. (8)'s -amplitude e^(-decay d_da), d_da the distance to the danger region (0 inside)."""
    return -amplitude * math.exp(-decay * distance)


# -- recipes ----------------------------------------------------------------------------------


def paper_rewards(cfg: RewardConfig, o: StepOutcome) -> tuple[float, float, float]:
    r_obs = obstacle_reward(o.obstacle_clearance, cfg.obstacle_close_m, cfg.obstacle_amplitude, cfg.obstacle_decay, cfg.obstacle_far_reward)
    attraction = target_attraction(o.target_distance)
    r_energy = (
        torque_reward(o.u_r, o.u_l, cfg.energy_term) + r_obs + attraction + overpower(o.u_r, o.u_l, cfg.torque_limit, cfg.overpower_penalty)
    )
    r_hasty = cfg.hasty_gain * (approach_speed(o.target_distance_before, o.target_distance, o.dt) + attraction) + r_obs
    r_safe = danger_penalty(o.danger_distance, cfg.danger_amplitude, cfg.danger_decay) + r_obs + attraction
    return r_energy, r_hasty, r_safe


def aligned_rewards(cfg: RewardConfig, o: StepOutcome) -> tuple[float, float, float]:
    """Per step, in units of one step's travel at the reference speed on plain ground:

    - energy: progress - energy spent as metres of plain-ground driving (return: (P0 - E/energy_per_metre)/step)
    - hasty:  progress - 1                  (return: P0/step - steps taken)
    - safe:   safe progress - danger exposure (return: S0/step - the path integral of safe_danger_cost e^(-d/length)/step);
              with safe_length_cost also - the terrain-priced length (return: S0/step - the safe field's cost of the path)
    with P0, S0 the start's potentials (see RewardConfig.progress); progress is a potential's decrease
    each + arrival_bonus on arrival and - collision_penalty per contact begun.
    """
    step = cfg.reference_speed * o.dt
    progress = (o.potential_before - o.potential) / step
    spent = (o.energy - o.stored) / cfg.energy_per_metre / step
    path = max(o.travelled, step) if cfg.safe_dwell_cost and o.danger_distance <= 0.0 else o.travelled
    exposure = cfg.safe_danger_cost * math.exp(-o.danger_distance / cfg.safe_danger_length_m) * path / step
    if cfg.safe_length_cost:
        exposure += o.slowness * o.travelled / step
    if cfg.safe_approach_cost:
        exposure += cfg.safe_approach_cost * (o.nearest_before - o.nearest)
    safe_progress = (o.safe_potential_before - o.safe_potential) / step
    if cfg.safe_lookahead:
        safe_progress += cfg.safe_danger_cost * (o.exposure_ahead_before - o.exposure_ahead) / step
    common = (cfg.arrival_bonus if o.reached else 0.0) - (cfg.collision_penalty if o.collided else 0.0) - (cfg.timeout_penalty if o.timed_out else 0.0)
    return progress - spent + common, progress - 1.0 + common, safe_progress - exposure + common


def reward_vector(cfg: RewardConfig, outcome: StepOutcome) -> np.ndarray:
    """[r_energy, r_hasty, r_safe] as float32."""
    terms = paper_rewards(cfg, outcome) if cfg.recipe == "paper" else aligned_rewards(cfg, outcome)
    return np.asarray(terms, dtype=np.float32)
