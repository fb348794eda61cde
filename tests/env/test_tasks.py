"""Many tasks in one world: the tasks section's checks, the draws, reset's options, the fields' cache
and its memory bound, and the range sensor against analytic distances."""

import math
import re
import time

import gymnasium
import numpy as np
import pytest

import pmrobot  # noqa: F401  (registers pmrobot/World-v0)
from pmrobot.env.fields import FieldsTooLarge
from pmrobot.env.settings import EnvConfig
from pmrobot.env.tasks import TaskSet, task_set
from pmrobot.env.world_env import WorldEnv
from pmrobot.world.worldfile import WorldError, load_world, load_world_text

HEAD = """\
name: t
bounds: [[0, 0], [10, 10]]
start: {position: [1, 1]}
target: {position: [9, 9]}
regions:
  - {name: rock, kind: obstacle, polygon: [[4, 4], [6, 4], [6, 6], [4, 6]]}
"""
TASKS = """\
tasks:
  starts:
    - {name: sw, polygon: [[0.5, 0.5], [3, 0.5], [3, 3], [0.5, 3]], heading_deg: [0, 90]}
    - {name: se, circle: {center: [8, 1.5], radius: 0.8}, held_out: true}
  targets:
    - position: [9, 9]
    - {position: [2, 8.5], held_out: true}
    - {circle: {center: [8, 8], radius: 1}, count: 3}
"""


def _messages(text: str) -> list[str]:
    with pytest.raises(WorldError) as info:
        load_world_text(text, "w.yaml")
    return [str(p) for p in info.value.problems]


def test_the_paper_world_ships_with_tasks():
    tasks = load_world("paper").tasks
    assert [s.name for s in tasks.starts] == ["south-west", "west", "corner"]
    assert len(tasks.targets) >= 8 and sum(t.held_out for t in tasks.targets) >= 2
    assert all(x >= 6.67 and y >= 6.67 for t in tasks.targets for x, y in [t.position])  # the upper-right third
    assert all(x <= 3.34 and y <= 3.34 for s in tasks.starts for x, y in (s.shape.polygon or [s.shape.circle[0]]))


def test_target_areas_are_drawn_with_the_seed_and_the_counts_add_up():
    world = load_world_text(HEAD + TASKS)
    drawn = [t for t in world.tasks.targets if "draw" in t.origin]
    assert len(world.tasks.targets) == 5 and len(drawn) == 3
    assert all(math.dist(t.position, (8, 8)) <= 1 for t in drawn)
    assert load_world_text(HEAD + TASKS).tasks == world.tasks  # deterministic
    other = load_world_text(HEAD + TASKS.replace("tasks:\n", "tasks:\n  seed: 3\n"))
    assert [t.position for t in other.tasks.targets if "draw" in t.origin] != [t.position for t in drawn]
    combos = world.tasks.held_out_combinations()
    assert len(combos) == 5 + 1  # the held-out start with every target, the held-out target with the other start


@pytest.mark.parametrize("edit, fragment, line", [
    (("    - position: [9, 9]\n", "    - position: [9, 9]\n    - {position: [5, 5]}\n"), "tasks.targets[1].position: [5.0, 5.0] is inside obstacle 'rock'", 13),
    (("center: [8, 1.5]", "center: [9.5, 1.5]"), "tasks.starts[1]: the area reaches outside the bounds", 10),
    (("count: 3", "count: 10000"), "tasks.targets[2].count: must be in [1, 64], got 10000", 14),
    ((", held_out: true}\n  targets", "}\n  targets"), "", 0),  # the held-out target still holds something out
    (("{position: [2, 8.5], held_out: true}", "{position: [2, 8.5]}"), "", 0),
    (("heading_deg: [0, 90]", "heading_deg: [90, 0]"), "tasks.starts[0].heading_deg: [low, high] with low <= high", 9),
    (("name: se", "name: sw"), "duplicate start area name 'sw'", 10),
    (("held_out: true}\n  targets", "held_out: yes please}\n  targets"), "expected true or false", 10),
    (("count: 3", "count: 3, radius: 2"), "unknown key 'radius'", 14),
])
def test_a_bad_tasks_section_is_refused_with_line_and_key(edit, fragment, line):
    text = HEAD + TASKS.replace(*edit)
    assert edit[0] in HEAD + TASKS
    if not fragment:
        load_world_text(text)
        return
    messages = _messages(text)
    assert any(fragment in m for m in messages), messages
    assert any(m.startswith(f"w.yaml:{line}:") for m in messages), messages


def test_nothing_held_out_or_nothing_to_train_on_is_refused():
    nothing_held = TASKS.replace(", held_out: true}", "}")
    assert any("nothing is held out" in m for m in _messages(HEAD + nothing_held))
    all_held = TASKS.replace("heading_deg: [0, 90]}", "heading_deg: [0, 90], held_out: true}")
    assert any("training needs at least one start area" in m for m in _messages(HEAD + all_held))


def test_ten_thousand_targets_are_refused_before_anything_is_drawn():
    start = "tasks:\n  starts:\n    - {name: a, circle: {center: [1.5, 1.5], radius: 0.5}, held_out: true}\n  targets:\n"
    listed = "".join(f"    - {{position: [{7 + (i % 100) / 50:.2f}, {7 + (i // 100) / 50:.2f}]}}\n" for i in range(10_000))
    began = time.perf_counter()
    with pytest.raises(WorldError, match="the file is"):  # 10,000 listed targets are past the file limit
        load_world_text(HEAD + start + listed)
    messages = _messages(HEAD + start + listed[: 70 * len("    - {position: [7.00, 7.00]}\n")])
    assert any("70 targets (limit 64)" in m for m in messages), messages
    messages = _messages(HEAD + start + "    - {circle: {center: [8, 8], radius: 1}, count: 10000}\n")
    assert any("count: must be in [1, 64], got 10000" in m for m in messages), messages
    assert time.perf_counter() - began < 10


def test_fields_that_would_not_fit_in_memory_are_refused_before_allocation():
    big = HEAD.replace("[[0, 0], [10, 10]]", "[[0, 0], [200, 200]]") + TASKS.replace("count: 3", "count: 60")
    world = load_world_text(big)
    began = time.perf_counter()
    with pytest.raises(FieldsTooLarge) as info:
        WorldEnv(world, EnvConfig(tasks=True))
    message = str(info.value.problems[0])
    assert "63 targets' cost-to-go fields would take" in message and "use at most" in message, message
    assert time.perf_counter() - began < 5  # nothing was solved


def test_check_world_finds_start_areas_without_room_and_targets_out_of_reach():
    walled = HEAD.replace("  - {name: rock", "  - {name: wall, kind: obstacle, polygon: [[6.5, 0], [7, 0], [7, 10], [6.5, 10]]}\n  - {name: rock")
    walled = walled.replace("target: {position: [9, 9]}", "target: {position: [2, 9]}")
    text = walled + TASKS.replace("[[0.5, 0.5], [3, 0.5], [3, 3], [0.5, 3]]", "[[4.2, 4.2], [5.8, 4.2], [5.8, 5.8], [4.2, 5.8]]")
    with pytest.raises(WorldError) as info:
        TaskSet(load_world_text(text, "w.yaml"))
    messages = [str(p) for p in info.value.problems]
    assert any("start area 'sw' has no room for the robot's footprint" in m and m.startswith("w.yaml:10:") for m in messages), messages
    assert any("target [2.0, 8.5] (tasks.targets[1]) cannot be reached from start area 'se'" in m for m in messages), messages


def test_draws_are_deterministic_keep_clear_and_training_never_sees_the_held_out_part():
    tasks = task_set(load_world("paper"))
    world = tasks.world
    a = [tasks.training_task(np.random.default_rng([7, t])) for t in range(200)]
    b = [tasks.training_task(np.random.default_rng([7, t])) for t in range(200)]
    assert a == b and len({t.start for t in a}) > 150
    held_targets = {t.position for t in world.tasks.targets if t.held_out}
    assert not any(t.held_out or t.target in held_targets or t.start_area == "corner" for t in a)
    for t in a:
        assert min(o.distance(t.start) for o in world.of_kind("obstacle")) >= world.robot.footprint_radius
        assert math.dist(t.start, t.target) > 2 * world.target_radius
        assert 0 <= t.heading_deg <= 90
    held = tasks.held_out_tasks(20, seed=0)
    assert len(held) == 20 and all(t.held_out for t in held) and held == tasks.held_out_tasks(20, seed=0)


def test_reset_runs_the_task_asked_for_and_refuses_what_it_does_not_know():
    env = WorldEnv("paper")
    obs, info = env.reset(options={"start": [2.0, 2.5, 30.0], "target": [8.0, 9.2]})
    assert info["position"] == pytest.approx((2.0, 2.5)) and info["heading"] == pytest.approx(math.radians(30))
    assert obs[0] == pytest.approx(math.dist((2.0, 2.5), (8.0, 9.2)), abs=1e-5)
    assert env.world.target_position == (8.0, 9.2) and env.base_world.target_position == (9.0, 9.0)
    fields = env.fields
    env.reset()
    assert env.world.target_position == (9.0, 9.0) and env.fields is not fields
    env.reset(options={"target": [8.0, 9.2]})
    assert env.fields is fields  # solved once, then kept
    for bad, fragment in [({"start": [1, 1], "targte": [8, 9]}, "unknown reset option(s) 'targte'"),
                          ({"target": [4.2, 3.0]}, "inside obstacle 'rock'"), ({"start": [0.1, 5]}, "outside the bounds"),
                          ({"start": [1, 1], "position": [1, 1]}, "not both"), ({"target": [1, 2, 3]}, "expected 2 numbers")]:
        with pytest.raises(ValueError, match=re.escape(fragment)):
            env.reset(options=bad)


def test_with_tasks_a_plain_reset_draws_a_training_task_per_seed():
    first = [WorldEnv("paper", EnvConfig(tasks=True)).reset(seed=s)[1] for s in (0, 1, 0)]
    assert (first[0]["start"], first[0]["target"]) == (first[2]["start"], first[2]["target"])
    assert (first[0]["start"], first[0]["target"]) != (first[1]["start"], first[1]["target"])
    with pytest.raises(ValueError, match="has no tasks section"):
        WorldEnv("concave", EnvConfig(tasks=True))
    env = gymnasium.make("pmrobot/World-v0", world="paper", tasks=True, position_inputs=False)
    obs, info = env.reset(seed=0)
    assert obs.shape == (12,) and info["target"] == first[0]["target"]
    envs = gymnasium.make_vec("pmrobot/World-v0", num_envs=2, world="paper", tasks=True)
    _, infos = envs.reset(seed=0)
    assert tuple(infos["target"][0]) == first[0]["target"] and tuple(infos["target"][1]) == first[1]["target"]


BOX = """\
name: box
bounds: [[0, 0], [10, 8]]
start: {position: [3, 4]}
target: {position: [9, 1]}
regions:
  - {name: disc, kind: obstacle, circle: {center: [7, 4], radius: 1}}
  - {name: pool, kind: danger, circle: {center: [3, 7], radius: 0.5}}
"""


def test_the_range_sensor_reads_analytic_distances():
    env = WorldEnv(load_world_text(BOX), EnvConfig(range_beams=8, range_m=20.0, field_inputs=False))
    obs, _ = env.reset(options={"start": [3.0, 4.0, 0.0]})
    solid, danger = obs[-16:-8], obs[-8:]
    # Beam k at k x 45 degrees: east meets the disc at x = 6; north the wall at y = 8; west x = 0; south y = 0.
    diagonal_wall = min((10 - 3) / math.cos(math.pi / 4), (8 - 4) / math.sin(math.pi / 4))
    np.testing.assert_allclose(solid[[0, 2, 4, 6]], [3.0, 4.0, 3.0, 4.0], atol=1e-5)
    np.testing.assert_allclose(solid[1], diagonal_wall, atol=1e-5)
    np.testing.assert_allclose(danger[2], 7 - 0.5 - 4, atol=1e-5)  # north: the pool's edge at y = 6.5
    assert danger[0] == pytest.approx(20.0)  # nothing east: the reach
    obs, _ = env.reset(options={"start": [3.0, 7.2, 90.0]})  # in the pool: danger reads 0 on every beam
    assert np.all(obs[-8:] == 0.0)
    obs, _ = env.reset(options={"start": [4.5, 4.0, 0.0]})  # heading east, 1.5 m from the disc's edge
    assert obs[-16] == pytest.approx(1.5, abs=1e-5)
    short = WorldEnv(load_world_text(BOX), EnvConfig(range_beams=4, range_m=2.0))
    obs, _ = short.reset()
    np.testing.assert_allclose(obs[-8:-4], [2.0, 2.0, 2.0, 2.0], atol=1e-6)
    assert short.observation_space.contains(obs)

