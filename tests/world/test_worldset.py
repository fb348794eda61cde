"""World sets (`pmrobot.world.worldset`): files, folders and world-set files name their worlds in
order; a bad entry, a world named twice, a set inside a set and an empty folder are refused with
the file, the line and what would work."""

import pytest

from pmrobot.world.worldfile import WorldError
from pmrobot.world.worldset import world_set_paths
from tests.paths import ROOT

WORLDS = ROOT / "worlds"


def test_a_folder_gives_its_worlds_in_name_order_and_a_set_file_its_entries(tmp_path):
    folder = tmp_path / "maps"
    folder.mkdir()
    for name in ("b", "a"):
        (folder / f"{name}.yaml").write_text((WORLDS / "paper.yaml").read_text())
    (folder / "notes.txt").write_text("not a world")
    assert [p.name for p in world_set_paths([folder])] == ["a.yaml", "b.yaml"]
    (tmp_path / "set.yaml").write_text("worlds:\n  - maps\n  - paper\n  - " + str(WORLDS / "gap.yaml") + "\n")
    paths = world_set_paths([tmp_path / "set.yaml"])
    assert [p.name for p in paths] == ["a.yaml", "b.yaml", "paper.yaml", "gap.yaml"]
    assert [p.name for p in world_set_paths(["paper", str(WORLDS / "gap.yaml")])] == ["paper.yaml", "gap.yaml"]


def test_bad_sets_are_refused_with_where_and_why(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(WorldError, match="holds no world files"):
        world_set_paths([tmp_path / "empty"])
    with pytest.raises(WorldError, match="named twice"):
        world_set_paths(["paper", str(WORLDS / "paper.yaml")])
    bad = tmp_path / "bad.yaml"
    bad.write_text("worlds:\n  - paper\n  - 3\n")
    with pytest.raises(WorldError) as caught:
        world_set_paths([bad])
    problem = caught.value.problems[0]
    assert (problem.line, problem.path) == (3, "worlds[1]") and "a world file, a folder" in problem.message
    (tmp_path / "outer.yaml").write_text("worlds:\n  - bad.yaml\n")
    with pytest.raises(WorldError, match="may not name another set file"):
        world_set_paths([tmp_path / "outer.yaml"])
    (tmp_path / "typo.yaml").write_text("worlds:\n  - papr\n")
    with pytest.raises(WorldError, match="did you mean 'paper'") as caught:
        world_set_paths([tmp_path / "typo.yaml"])
    assert caught.value.problems[0].line == 2
    (tmp_path / "none.yaml").write_text("worlds: []\n")
    with pytest.raises(WorldError, match="expected a list"):
        world_set_paths([tmp_path / "none.yaml"])
