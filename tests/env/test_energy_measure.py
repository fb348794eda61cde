"""The energy measures: torque-seconds (the paper's) and the motors' electrical energy, by hand and on
straight runs, where only the electrical one makes driving faster cost more per metre."""

import dataclasses

import numpy as np
import pytest

from pmrobot.env.controller import PotentialFieldConfig
from pmrobot.env.rewards import electrical_energy
from pmrobot.env.settings import EnvConfig, economical_speed, plain_energy_per_metre
from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.config import ConfigError, parse_config
from pmrobot.physics.reference import steady_speed
from pmrobot.world.worldfile import load_world_text

STRAIGHT = """
name: straight
bounds: [[0, 0], [14, 4]]
start: {position: [1, 2], heading_deg: 0}
target: {position: [11.6, 2], radius: 0.3}
regions: []
"""


def test_electrical_energy_by_hand():
    # k = 90, r = 0.05, K = 0.15: torque 0.9 N m, shaft 0.9 x 1 / 0.05 = 18 W, copper 0.81 / 0.15 = 5.4 W a wheel
    assert electrical_energy(0.01, 0.01, 1.0, 1.0, 0.1, 90.0, 0.05, 0.15) == pytest.approx(2 * 23.4 * 0.1)
    # braking returns nothing: shaft -18 W + copper 5.4 W is below zero, so that wheel counts 0
    assert electrical_energy(-0.01, 0.01, 1.0, 1.0, 0.1, 90.0, 0.05, 0.15) == pytest.approx(23.4 * 0.1)
    assert electrical_energy(0.0, 0.0, 1.0, 1.0, 0.1, 90.0, 0.05, 0.15) == 0.0


def straight_run(measure: str, torque: float, standby: float = 0.0) -> tuple[float, float, list]:
    """The robot on a straight, both wheels at `torque` (the controller alone, aligned): (time, energy, per-step infos)."""
    world = load_world_text(STRAIGHT)
    cfg = EnvConfig(energy_measure=measure, standby_power=standby, time_limit_s=60.0, controller=PotentialFieldConfig(forward_torque=torque))
    env = WorldEnv(world, cfg)
    env.reset(seed=0)
    infos, done = [], False
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        infos.append(info)
        done = terminated or truncated
    assert terminated and all(i["u"] == pytest.approx((torque, torque)) for i in infos)
    return infos[-1]["time_s"], sum(i["energy"] for i in infos), infos


def test_only_electrical_energy_makes_faster_cost_more():
    """The issue's table, in the environment: 10.6 m from rest at 0.008 and at 0.016 per wheel."""
    slow, fast = straight_run("torque", 0.008), straight_run("torque", 0.016)
    assert fast[0] < 0.6 * slow[0]
    assert fast[1] / slow[1] < 1.06  # torque-seconds: twice the speed for 5 % more
    slow, fast = straight_run("electrical", 0.008), straight_run("electrical", 0.016)
    assert fast[1] / slow[1] > 1.8  # joules: friction and copper both grow with the speed


def test_plain_energy_per_metre_is_the_steady_cruise():
    cfg = EnvConfig(energy_measure="electrical")
    world = load_world_text(STRAIGHT)
    cruise, _ = steady_speed(world.robot, 0.012, 0.012)
    _, _, infos = straight_run("electrical", 0.012)
    last = infos[-20:]  # settled at the cruising speed
    per_metre = sum(i["energy"] for i in last) / (cruise * len(last) * cfg.dt)
    assert per_metre == pytest.approx(plain_energy_per_metre(cfg, world.robot, cruise), rel=0.01)
    torque = dataclasses.replace(cfg, energy_measure="torque")
    assert plain_energy_per_metre(torque, world.robot, cruise) == pytest.approx(2 * 0.0479 / (90 * 0.05))


def test_a_standby_draw_makes_a_crawl_cost_more_than_a_brisk_pace():
    """With 30 W drawn whenever the robot is on, the straight's energy is least near the economical
    speed (0.77 m/s): both a crawl and the fastest pace cost more, and each step pays 30 W x dt."""
    world = load_world_text(STRAIGHT)
    cfg = EnvConfig(energy_measure="electrical", standby_power=30.0)
    assert economical_speed(cfg, world.robot) == pytest.approx(0.770, abs=0.001)
    assert economical_speed(dataclasses.replace(cfg, standby_power=0.0), world.robot) == float("inf")
    runs = {torque: straight_run("electrical", torque, 30.0) for torque in (0.004, 0.008, 0.016)}
    crawl, brisk, fast = (runs[t][1] for t in (0.004, 0.008, 0.016))
    assert brisk < 0.8 * crawl and brisk < 0.9 * fast
    time_s, total, infos = runs[0.008]
    without = sum(i["energy"] for i in straight_run("electrical", 0.008)[2])
    assert total - without == pytest.approx(30.0 * 0.1 * len(infos))
    assert len(infos) * 0.1 == pytest.approx(time_s)


@pytest.mark.parametrize("text, message", [
    ("env:\n  energy_measure: joules\n", "torque, electrical"),
    ("env:\n  motor_constant: 0\n", "must be positive"),
    ("env:\n  standby_power: 30\n", "energy_measure: electrical"),
    ("env:\n  energy_measure: electrical\n  standby_power: -1\n", "must be 0 or more"),
    ("rewards:\n  energy_credits_motion: true\n", "credits joules of motion"),
])
def test_energy_settings_are_checked(text, message):
    with pytest.raises(ConfigError) as info:
        parse_config(text, "c.yaml")
    assert message in str(info.value.problems[0]) and info.value.problems[0].line == text.count("\n")  # the last key
    assert len(info.value.problems) == 1


def test_crediting_motion_changes_the_energy_return_by_the_kinetic_energy_only():
    """rewards.energy_credits_motion: the same straight run, the energy rewards summed differ by the
    kinetic energy at the end (from rest), (m + 2 I_w / r^2) v^2 / 2, in the reward's unit; the other
    objectives' rewards do not change."""
    world = load_world_text(STRAIGHT)

    def run(credit: bool):
        rewards = dataclasses.replace(EnvConfig().rewards, recipe="aligned", energy_credits_motion=credit)
        env = WorldEnv(world, EnvConfig(energy_measure="electrical", standby_power=30.0, time_limit_s=60.0, rewards=rewards))
        env.reset(seed=0)
        total, done = np.zeros(3), False
        while not done:
            _, reward, terminated, truncated, info = env.step(np.zeros(2))
            total += reward
            done = terminated or truncated
        return total, env

    plain, _ = run(False)
    credited, env = run(True)
    robot, units = world.robot, env.config.rewards
    speed = float(np.hypot(*env._readout.velocity))
    kinetic = 0.5 * (robot.mass + 2 * robot.wheel_inertia / robot.wheel_radius**2) * speed**2
    step = units.reference_speed * env.config.dt
    assert credited[0] - plain[0] == pytest.approx(kinetic / (units.energy_per_metre * step), rel=0.01)
    assert credited[1:] == pytest.approx(plain[1:])
