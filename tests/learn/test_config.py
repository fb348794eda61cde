"""Training configurations: errors with line and key, the shipped files, the defaults, fuzzed documents."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmrobot.learn.config import ConfigError, TrainConfig, load_config, parse_config
from tests.paths import ROOT

TINY = TrainConfig(trials=6, eval_every=3, checkpoint_every=2)
PAPER = str(ROOT / "worlds" / "paper.yaml")
SWEEPS = ("ablation.yaml", "worlds.yaml", "inputs.yaml", "recipe-steps.yaml", "danger-margin.yaml")
REFERENCE_RUNS = {
    # (steps, return_energy, return_hasty, return_safe, energy) of trials 1-6, seed 0, recorded with the
    # code that made the README's tables. A change that moves them changes what training computes: it
    # needs a reason, and the tables rerun (pmrobot sweep train/ablation.yaml && pmrobot report runs/ablation;
    # pmrobot sweep train/worlds.yaml && pmrobot report runs/worlds).
    "paper": [
        (221, 387.234515, 719.809946, -7569.453399, 0.350675),
        (200, 288.561205, 670.840189, -7271.777145, 0.412653),
        (137, 182.031904, 609.740826, -4187.587429, 0.350252),
        (160, 241.819561, 643.920322, -4890.351233, 0.342093),
        (159, 236.830272, 640.047306, -5223.425456, 0.350305),
        (164, 252.695379, 651.526786, -5094.543685, 0.341624),
    ],
    "aligned-straight": [  # the aligned recipe before the cost-to-go fields: the ablation's figures
        (200, 54.112975, -1.467851, 128.509382, 0.346606),
        (130, 56.263643, 68.863964, 124.911652, 0.342241),
        (207, 55.279736, -8.735829, 127.240101, 0.343163),
        (161, 50.240473, 37.087165, 125.029086, 0.354832),
        (158, 55.844768, 40.730955, 125.836738, 0.342927),
        (159, 56.480553, 39.19988, 124.908548, 0.340126),
    ],
    "aligned": [  # a controller per behaviour, safe's length cost, wheel-priced fields, danger margin (docs/results.md)
        (140, 3.43927, -26.428019, -62.567379, 0.264319),
        (98, -0.222122, 15.571981, -56.323034, 0.273106),
        (177, -19.886015, -63.428019, 4.740063, 0.320299),
        (112, 2.443098, 1.528971, -52.82013, 0.266606),
        (115, 1.26842, -1.428019, -53.369085, 0.269529),
        (143, -32.554866, -39.428019, -5.928783, 0.326704),
    ],
}
PREVIOUS_ALIGNED = {
    # train/aligned.yaml as it was at an earlier commit: the settings added since, turned off, and what
    # trials 1-6 computed then. Training with them off is that recipe step for step, so the sweeps made
    # with it stand for that arm (docs/results.md).
    "4f529a9": (  # one controller for all behaviours: the recipe-steps sweep's behaviour_fields=false arm
        {"field_terrain_at": "centre", "field_danger_margin_m": 0.0, "behaviour_fields": False, "safe_length_cost": False},
        [
            (136, 2.534655, -25.263915, 29.778639, 0.259683),
            (99, -0.382795, 11.803732, 28.135486, 0.266848),
            (140, 3.319281, -29.2198, 35.082037, 0.257906),
            (110, 0.981686, 0.795029, 33.680294, 0.263552),
            (111, 1.678918, -0.214684, 36.230638, 0.261855),
            (111, 0.601467, -0.170737, 37.243596, 0.264547),
        ],
    ),
    "e735cd0": (  # no danger margin: the previous worlds sweep ("without the danger margin")
        {"field_danger_margin_m": 0.0},
        [
            (138, 3.199198, -25.835891, -67.164338, 0.261516),
            (99, 0.599309, 13.194827, -67.397126, 0.267829),
            (177, -21.029275, -64.804782, 4.637874, 0.319739),
            (111, 2.036905, 1.195218, -59.224719, 0.26438),
            (113, 1.666486, -0.804782, -58.566208, 0.265269),
            (145, -24.894527, -32.819255, 3.120989, 0.328981),
        ],
    ),
}
CORRIDOR = """
name: corridor
bounds: [[0, 0], [6, 2]]
start: {position: [0.6, 1], heading_deg: 0}
target: {position: [5.4, 1], radius: 0.3}
regions: []
"""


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
