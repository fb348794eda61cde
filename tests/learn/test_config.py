"""Training configurations: errors with line and key, the shipped files, the defaults, fuzzed documents."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmrobot.learn.config import ConfigError, TrainConfig, load_config, parse_config
from tests.paths import ROOT

SHIPPED = sorted([*(ROOT / "train").glob("*.yaml"), *(ROOT / "train" / "studies").glob("*/*.yaml")])
"""the recipes (train/*.yaml) and the studies' files (train/studies/*/*.yaml)"""
SWEEPS = {p for p in SHIPPED if "\nconfigs:" in p.read_text(encoding="utf-8")}
"""the sweep files among them (tests/experiments/test_sweep.py loads them)"""


_config_keys = st.sampled_from(["seed", "trials", "env", "learner", "rewards", "controller", "dt", "gamma", "recipe", "lr", "grid_size", "walls", "x"])


_config_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-5, 5000), st.floats(allow_nan=True), st.sampled_from(["paper", "aligned", "1e-3", "terrain"])),
    lambda inner: st.one_of(st.lists(inner, max_size=3), st.dictionaries(_config_keys, inner, max_size=5)),
    max_leaves=20,
)


def test_config_errors_name_line_and_key():
    with pytest.raises(ConfigError) as info:
        parse_config("trials: ten\nlearner:\n  gama: 0.9\n  lr: 1e-3\nrewards: {recipe: papr}\n", "c.yaml")
    messages = [str(p) for p in info.value.problems]
    assert any(m.startswith("c.yaml:1:9: trials: expected a number") for m in messages), messages
    assert any("c.yaml:3:3: learner.gama: unknown key 'gama'; did you mean 'gamma'?" in m for m in messages)
    assert any("did you mean 'paper'?" in m for m in messages)
    with pytest.raises(ConfigError, match="must be in"):
        parse_config("learner: {gamma: 1.0}")
    with pytest.raises(ConfigError, match=r"learner.n_step: must be in \[1, 100\]"):
        parse_config("learner: {n_step: 0}")


@pytest.mark.parametrize("path", [p for p in SHIPPED if p not in SWEEPS], ids=lambda p: p.name)
def test_shipped_configs_load(path):
    cfg = load_config(path)
    assert cfg.trials == {"general.yaml": 3000, "actor-critic.yaml": 4000}.get(path.name, 1000) and cfg.recipe in ("paper", "aligned")


def test_the_default_config_is_train_paper_yaml():
    assert load_config(ROOT / "train" / "paper.yaml") == TrainConfig()


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(_config_keys, _config_values, max_size=6))
def test_random_configs_never_crash_the_loader(doc):
    import yaml

    try:
        parse_config(yaml.safe_dump(doc))
    except ConfigError as exc:
        assert exc.problems and all(str(p) for p in exc.problems)


def test_exponents_without_a_decimal_point_or_sign_are_numbers_in_every_file(tmp_path):
    """YAML 1.1 reads 1e5 and 1.0e5 as text; world, config, sweep and rules files read them as
    numbers (as JSON and YAML 1.2 do), and a quoted one still says what to write."""
    from pmrobot.experiments.campaigns.sweepfile import load_sweep
    from pmrobot.learn.selection import parse_rules
    from pmrobot.world.worldfile import load_world_text
    from tests.paths import ROOT

    cfg = parse_config("trials: 1e1\nlearner: {lr: 1e-3, fit_lr: 2.0E-3}\nenv: {time_limit_min_s: 4.0e1}\n")
    assert (cfg.trials, cfg.learner.lr, cfg.learner.fit_lr, cfg.env.time_limit_min_s) == (10, 1e-3, 2e-3, 40.0)
    world = load_world_text("name: w\nbounds: [[0, 0], [1e1, 1.0e1]]\nstart: {position: [1, 1]}\ntarget: {position: [8, 8], radius: 3e-1}\n")
    assert world.bounds == ((0.0, 0.0), (10.0, 10.0)) and world.target_radius == 0.3
    assert parse_rules("min_dwell_s: 1e0\nrules:\n  - {use: safe}\n").min_dwell_s == 1.0
    (tmp_path / "c.yaml").write_text("trials: 2\n")
    (tmp_path / "s.yaml").write_text(f"name: s\nworlds: [{ROOT / 'worlds' / 'paper.yaml'}]\nconfigs: [c.yaml]\nseeds: [0]\ngrid:\n  learner.lr: [1e-3, 1.0e-2]\n")
    sweep = load_sweep(tmp_path / "s.yaml")
    assert [cell.config.learner.lr for cell in sweep.cells] == [1e-3, 1e-2]
    with pytest.raises(ConfigError, match=r"learner.lr: expected a number, got the text '1e-3' \(YAML reads it as text: write it unquoted, e.g. 1e5\)"):
        parse_config("learner: {lr: '1e-3'}")
