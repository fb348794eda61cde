"""The optimum beside the behaviours: finding the one of a run's world and torque box, the gaps, and
the check that nothing beats it. No CasADi needed."""

import json

import pytest

from pmrobot.env.settings import EnvConfig
from pmrobot.experiments.optimum.gaps import OptimumFileError, beaten, fingerprint, gaps, optimum_for, shipped_optima, summary
from pmrobot.world.worldfile import load_world, world_path

OPTIMUM = {
    "energy": {"reached": True, "time_s": 30.0, "energy": 0.20, "danger_time_s": 0.5, "min_danger_distance_m": 0.0, "collisions": 0},
    "hasty": {"reached": True, "time_s": 8.0, "energy": 0.26, "danger_time_s": 0.0, "min_danger_distance_m": 0.1, "collisions": 0},
    "safe": {"reached": True, "time_s": 40.0, "energy": 0.30, "danger_time_s": 0.0, "min_danger_distance_m": 2.0, "collisions": 0},
}


def row(time_s, energy, d, danger=0.0, reached=True):
    return {"reached": reached, "time_s": time_s, "energy": energy, "min_danger_distance_m": d, "danger_time_s": danger}


def test_gaps_are_positive_where_a_row_falls_short():
    g = gaps({"energy": row(16.0, 0.22, 0.3), "safe": row(18.0, 0.33, 1.5, 0.2), "lost": row(40.0, 0.5, 0.0, reached=False)}, OPTIMUM)
    assert g["energy"]["energy_pct"] == pytest.approx(10.0)
    assert g["energy"]["time_pct"] == pytest.approx(100.0)
    assert g["safe"]["safe_distance_m"] == pytest.approx(0.5) and g["safe"]["safe_danger_s"] == pytest.approx(0.2)
    assert "lost" not in g  # a rollout that does not arrive has no gap
    assert beaten(g) == []


def test_a_row_better_than_the_optimum_is_flagged():
    g = gaps({"hasty": row(7.5, 0.3, 0.2), "safe": row(30.0, 0.3, 2.2)}, OPTIMUM)
    flagged = beaten(g)
    assert any(f.startswith("hasty time_pct") for f in flagged) and any(f.startswith("safe safe_distance_m") for f in flagged)
    assert beaten(gaps({"hasty": row(7.9, 0.3, 0.2)}, OPTIMUM)) == []  # within the 2 % tolerance


def test_the_shipped_optimum_is_found_by_geometry_and_torque_box():
    paper = load_world(world_path("paper"))
    if not any(p.stem == "paper" for p in shipped_optima()):
        pytest.skip("no shipped optimum of the paper world")
    found = optimum_for(paper, EnvConfig())
    assert found is not None and found["fingerprint"] == fingerprint(paper)
    assert set(summary(found)) == {"energy", "hasty", "safe"}
    assert optimum_for(paper, EnvConfig(qnet_torque_bound=0.006)) is None  # another torque box: another optimum
    assert optimum_for(paper, EnvConfig(energy_measure="electrical")) is None  # another energy measure: another optimum


def test_an_optimum_names_its_energy_measure(tmp_path):
    paper = load_world(world_path("paper"))
    path = tmp_path / "opt.json"
    document = {"world": "paper", "fingerprint": fingerprint(paper), "dt": 0.1, "settings": {"torque_bound": 0.016}, **OPTIMUM}
    path.write_text(json.dumps(document))  # written before the measure was recorded: torque-seconds
    assert optimum_for(paper, EnvConfig(), path)["source"] == str(path)
    with pytest.raises(OptimumFileError, match="torque energy measure"):
        optimum_for(paper, EnvConfig(energy_measure="electrical"), path)
    path.write_text(json.dumps({**document, "energy_measure": "electrical", "motor_constant": 0.15}))
    assert optimum_for(paper, EnvConfig(energy_measure="electrical"), path) is not None
    with pytest.raises(OptimumFileError):
        optimum_for(paper, EnvConfig(energy_measure="electrical", motor_constant=0.3), path)


def test_another_worlds_optimum_is_refused_in_one_sentence(tmp_path):
    paper, gap = load_world(world_path("paper")), load_world(world_path("gap"))
    path = tmp_path / "opt.json"
    path.write_text(json.dumps({"world": "gap", "fingerprint": fingerprint(gap), "dt": 0.1, "settings": {"torque_bound": 0.016}, **OPTIMUM}))
    with pytest.raises(OptimumFileError, match="not of this run's world 'paper'"):
        optimum_for(paper, EnvConfig(), path)
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(OptimumFileError, match="not a readable optimum file"):
        optimum_for(paper, EnvConfig(), tmp_path / "bad.json")


def test_the_fingerprint_ignores_name_and_place_but_not_geometry():
    text = world_path("paper").read_text()
    from pmrobot.world.worldfile import load_world_text

    a = load_world_text(text, "a.yaml")
    b = load_world_text(text.replace("name: paper", "name: renamed", 1), "b.yaml")
    c = load_world_text(text.replace("radius: 0.3", "radius: 0.35", 1), "c.yaml")
    assert fingerprint(a) == fingerprint(b) != fingerprint(c)
