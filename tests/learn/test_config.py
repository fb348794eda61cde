"""Training configurations: errors with line and key, the shipped files, the defaults, fuzzed documents."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmrobot.learn.config import ConfigError, TrainConfig, load_config, parse_config
from tests.paths import ROOT

SWEEPS = {p.name for p in (ROOT / "train").glob("*.yaml") if "\nconfigs:" in p.read_text(encoding="utf-8")}
"""the sweep files among train/*.yaml (tests/experiments/test_sweep.py loads them)"""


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
    assert any("learner.lr" in m and "YAML reads it as text" in m for m in messages)
    assert any("did you mean 'paper'?" in m for m in messages)
    with pytest.raises(ConfigError, match="must be in"):
        parse_config("learner: {gamma: 1.0}")
    with pytest.raises(ConfigError, match=r"learner.n_step: must be in \[1, 100\]"):
        parse_config("learner: {n_step: 0}")


@pytest.mark.parametrize("path", sorted(p for p in (ROOT / "train").glob("*.yaml") if p.name not in SWEEPS), ids=lambda p: p.name)
def test_shipped_configs_load(path):
    cfg = load_config(path)
    assert cfg.trials == 1000 and cfg.recipe in ("paper", "aligned")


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
