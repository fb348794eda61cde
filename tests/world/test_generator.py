"""pmrobot generate-worlds: generated worlds pass check-world, the same seed writes the same bytes, the
settings file is checked like every other file, and nothing a user made is overwritten unasked."""

import subprocess
import sys

import pytest

from pmrobot.env import generated
from pmrobot.env.generated import GenerationFailed, generate_worlds
from pmrobot.world.generator import (
    GeneratorError,
    GeneratorSettings,
    draw_world_text,
    load_generator_settings,
    parse_generator_settings,
    settings_yaml,
)
from pmrobot.world.worldfile import load_world_text
from tests.paths import ROOT


def run(*args: str, cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pmrobot.cli", *args], capture_output=True, text=True, cwd=cwd)


def test_generated_worlds_pass_check_world_and_the_same_seed_writes_the_same_bytes(tmp_path):
    proc = run("generate-worlds", "--count", "4", "--seed", "3", "-o", str(tmp_path / "a"), "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert "wrote 4 worlds" in proc.stdout and "drawn again" in proc.stdout
    files = sorted((tmp_path / "a").glob("*.yaml"))
    assert [f.name for f in files] == [f"gen-3-{i:04d}.yaml" for i in range(4)]
    check = run("check-world", *map(str, files))
    assert check.returncode == 0, check.stderr
    assert check.stdout.count(": ok: ") == 4 and "held-out combinations" in check.stdout
    again = run("generate-worlds", "--count", "4", "--seed", "3", "-o", str(tmp_path / "b"), "--quiet")
    assert again.returncode == 0
    assert all(f.read_bytes() == (tmp_path / "b" / f.name).read_bytes() for f in files)
    other = draw_world_text(GeneratorSettings(), 4, 0)
    assert other != files[0].read_text(), "another seed draws another world"


def test_every_world_has_each_kind_of_region_a_start_a_target_and_tasks():
    for world in generate_worlds(GeneratorSettings(), 3, 11):
        w = load_world_text(world.text)
        assert w.of_kind("obstacle") and w.of_kind("slippery") and w.of_kind("danger")
        assert w.tasks is not None and w.tasks.held_out_combinations()
        (x0, y0), (x1, y1) = w.bounds
        assert 8 <= x1 - x0 <= 16 and 8 <= y1 - y0 <= 12


def test_a_settings_file_gets_one_message_per_problem_and_the_defaults_file_is_the_defaults(tmp_path):
    with pytest.raises(GeneratorError) as err:
        parse_generator_settings("width_m: [8, 4]\nobstacle: [1, 2]\ndanger: [1.5, 2]\nheight_m: 10\nslippery: [0, 999]\n", "gen.yaml")
    text = "\n".join(map(str, err.value.problems))
    for said in ("gen.yaml:1:10: width_m: [low, high] within [4, 100] with low <= high, got [8, 4]",
                 "gen.yaml:2:1: obstacle: unknown key 'obstacle'; did you mean 'obstacles'?",
                 "gen.yaml:3:10: danger[0]: expected a whole number, got 1.5",
                 "gen.yaml:4:11: height_m: expected a list, got",
                 "gen.yaml:5:11: slippery: [low, high] within [0, 20]"):
        assert said in text, said
    assert len(err.value.problems) == 5
    assert load_generator_settings(ROOT / "worlds" / "generator" / "defaults.yaml") == GeneratorSettings()
    assert parse_generator_settings(settings_yaml(GeneratorSettings(obstacles=(0, 5)))) == GeneratorSettings(obstacles=(0, 5))
    bad = tmp_path / "bad.yaml"
    bad.write_text("danger_on_line: [0.2, 0.9]\n")
    proc = run("generate-worlds", "--count", "1", "-o", str(tmp_path / "out"), "--settings", str(bad))
    assert proc.returncode == 1 and "danger_on_line: [low, high] within [0, 0.6]" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()


def test_settings_that_leave_no_room_fail_with_the_reason(monkeypatch):
    monkeypatch.setattr(generated, "MAX_REDRAWS", 2)
    crowded = GeneratorSettings(width_m=(4, 4), height_m=(4, 4), obstacles=(20, 20), region_size_m=(3, 3), circle_share=(0, 0))
    with pytest.raises(GenerationFailed) as err:
        generate_worlds(crowded, 1, 0)
    assert "in all 3 draws of world 0" in str(err.value.problems[0])


def test_existing_files_are_not_overwritten_unasked(tmp_path):
    out = tmp_path / "gen"
    out.mkdir()
    mine = out / "gen-0-0001.yaml"
    mine.write_text("mine\n")
    proc = run("generate-worlds", "--count", "2", "-o", str(out), "--quiet")
    assert proc.returncode == 1 and "pass --force" in proc.stderr and mine.read_text() == "mine\n"
    assert not (out / "gen-0-0000.yaml").exists(), "nothing is written when any file is taken"
    assert run("generate-worlds", "--count", "2", "-o", str(out), "--quiet", "--force").returncode == 0
    assert mine.read_text() != "mine\n"
    proc = run("generate-worlds", "--count", "1", "-o", str(mine), "--quiet")
    assert proc.returncode == 1 and "is a file; give a folder" in proc.stderr and "Traceback" not in proc.stderr
