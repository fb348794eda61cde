"""Selectors over the learned behaviours: rules files parsed and refused, switching at the documented
distance, dwell time against chatter, weights, the Python policy API, evaluate and pareto."""

import json

import numpy as np
import pytest

import pmrobot
from pmrobot.cli import main
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.selection import (
    SITUATION,
    ConditionError,
    Fixed,
    Rule,
    Rules,
    RulesError,
    Weights,
    normalised,
    parse_condition,
    parse_rules,
)

pytestmark = pytest.mark.filterwarnings("ignore:.*reward returned by `step\\(\\)` must be a float")


def situation(**values):
    s = {name: 0.0 for name in SITUATION}
    s.update(values)
    return s


# -- conditions -------------------------------------------------------------------------------------


def test_conditions_parse_and_evaluate():
    c = parse_condition("danger_distance < 1.5 and speed >= 0.5 or time > 20")
    assert len(c.groups) == 2 and len(c.groups[0]) == 2  # and binds tighter than or
    assert c.holds(situation(danger_distance=1.0, speed=0.6))
    assert not c.holds(situation(danger_distance=1.0, speed=0.4))
    assert c.holds(situation(danger_distance=9.0, time=21.0))
    assert parse_condition("1.5 > danger_distance").holds(situation(danger_distance=1.0))  # number first
    assert parse_condition("energy_used != 0").holds(situation(energy_used=0.1))
    assert parse_condition("terrain_scale<=0.2").holds(situation(terrain_scale=0.2))  # no blanks needed
    assert parse_condition("target_distance == 2e0").holds(situation(target_distance=2.0))
    assert str(parse_condition("time > 3 or speed < 1")) == "time > 3 or speed < 1"


@pytest.mark.parametrize(
    ("text", "message", "offset"),
    [
        ("", "empty", 0),
        ("danger_dist < 1.5", "did you mean 'danger_distance'", 0),
        ("danger_distance < ", "expected a number after", 18),
        ("danger_distance", "expected a comparison such as", 0),
        ("danger_distance 1.5", "comparison operator", 16),
        ("danger_distance < 1.5 and", "after 'and'", 25),
        ("danger_distance < 1.5 speed > 1", "'and' or 'or'", 22),
        ("(danger_distance < 1.5)", "unexpected character '('", 0),
        ("danger_distance < 1.5 && speed > 1", "unexpected character '&'", 22),
        ("speed > fast", "a quantity and a number", 0),
        ("__import__('os') > 1", "unexpected character", 10),
    ],
)
def test_bad_conditions_say_where(text, message, offset):
    with pytest.raises(ConditionError, match=message.replace("(", r"\(").replace("'", "'")) as caught:
        parse_condition(text)
    assert caught.value.offset == offset


# -- rules files ------------------------------------------------------------------------------------

GOOD = """\
min_dwell_s: 1.0
rules:
  - {when: "danger_distance < 1.5", use: safe}
  - when: energy_used > 0.25 and time > 5
    use: energy
  - {use: hasty}
"""


def test_a_rules_file_parses():
    rules = parse_rules(GOOD, "r.yaml")
    assert rules.min_dwell_s == 1.0
    assert [r.use for r in rules.rules] == ["safe", "energy", "hasty"]
    assert rules.rules[-1].when is None
    assert rules.wanted(situation(danger_distance=1.0)) == "safe"
    assert rules.wanted(situation(danger_distance=3.0, energy_used=0.3, time=6)) == "energy"
    assert rules.wanted(situation(danger_distance=3.0)) == "hasty"
    assert parse_rules("rules:\n  - {use: safe}\n").min_dwell_s == 0.5  # the documented default


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "r.yaml:1:1: the file is empty"),
        ("rules: [\n", "r.yaml:2:1: YAML syntax error"),
        ("- {use: safe}\n", "r.yaml:1:1: expected a mapping, got a list"),
        ("min_dwell_s: 1\n", "r.yaml:1:1: missing required key 'rules'"),
        ("rule:\n  - {use: safe}\n", "r.yaml:1:1: rule: unknown key 'rule'; did you mean 'rules'?"),
        ("rules: safe\n", "r.yaml:1:8: rules: expected a list, got the text 'safe'"),
        ("rules: []\n", "r.yaml:1:8: rules: the list is empty"),
        ("rules:\n  - {use: hastey}\n", "r.yaml:2:11: rules[0].use: unknown behaviour 'hastey' (did you mean 'hasty'?"),
        ("rules:\n  - {when: 'time > 1'}\n  - {use: safe}\n", "r.yaml:2:5: rules[0]: missing required key 'use'"),
        ("rules:\n  - {use: safe, if: 'time > 1'}\n", "r.yaml:2:17: rules[0].if: unknown key 'if'"),
        ("rules:\n  - {when: 'time > 1', use: safe}\n", "r.yaml:2:5: rules[0]: the last rule must have no 'when'"),
        ("rules:\n  - {use: safe}\n  - {use: hasty}\n", "r.yaml:3:5: rules[1]: never reached: rules[0] has no 'when'"),
        ("rules:\n  - {when: \"danger_dist < 1\", use: safe}\n  - {use: hasty}\n", "r.yaml:2:13: rules[0].when: unknown quantity 'danger_dist'"),
        ("rules:\n  - {when: time >, use: safe}\n  - {use: hasty}\n", "r.yaml:2:18: rules[0].when: expected a number after '>'"),
        ("rules:\n  - {when: 3, use: safe}\n  - {use: hasty}\n", "r.yaml:2:12: rules[0].when: expected text, got the number 3"),
        ("min_dwell_s: -1\nrules:\n  - {use: safe}\n", "r.yaml:1:14: min_dwell_s: must be 0 or more"),
        ("min_dwell_s: soon\nrules:\n  - {use: safe}\n", "r.yaml:1:14: min_dwell_s: expected a number"),
        ("rules:\n  - !!python/object/apply:os.system ['echo hi']\n", "r.yaml:2:5"),
    ],
)
def test_bad_rules_files_are_refused_with_file_line_column(text, expected):
    with pytest.raises(RulesError) as caught:
        parse_rules(text, "r.yaml")
    assert str(caught.value.problems[0]).startswith(expected), str(caught.value)


def test_every_problem_of_a_rules_file_is_reported():
    text = "rules:\n  - {when: 'danger_dist < 1', use: safe}\n  - {use: hastey}\n"
    with pytest.raises(RulesError) as caught:
        parse_rules(text, "r.yaml")
    assert [p.line for p in caught.value.problems] == [2, 3]


def test_rules_cli_refusal_is_one_line_per_problem_exit_1(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("rules:\n  - {when: 'speed >> 1', use: safe}\n  - {use: hasty}\n")
    run = tmp_path / "no-run"
    assert main(["evaluate", str(run), "--selector", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert main(["evaluate", str(run), "--weights", "1,1"]) == 1
    assert "weights are 3 numbers" in capsys.readouterr().err


# -- selectors --------------------------------------------------------------------------------------


def test_fixed_is_the_behaviours_argmax():
    q = np.array([[0.1, 0.9, 0.2], [0.8, 0.1, 0.0], [0.0, 0.2, 0.3]])
    assert [Fixed(b).choose(q, situation()) for b in ("energy", "hasty", "safe")] == [1, 0, 2]
    with pytest.raises(ValueError, match="one of"):
        Fixed("calm")


def test_a_rule_switches_at_the_documented_distance():
    rules = Rules([Rule("safe", parse_condition("danger_distance < 1.5")), Rule("hasty")], min_dwell_s=0.0)
    q = np.zeros((3, 4))
    drivers = []
    for step, d in enumerate([3.0, 2.0, 1.6, 1.5, 1.49, 1.0, 1.2, 1.5, 2.0]):
        rules.choose(q, situation(danger_distance=d, time=0.1 * step))
        drivers.append(rules.driving)
    assert drivers == ["hasty"] * 4 + ["safe"] * 3 + ["hasty"] * 2
    assert rules.switches == 2


def test_dwell_time_holds_chatter_down():
    rules = Rules([Rule("safe", parse_condition("danger_distance < 1.5")), Rule("hasty")], min_dwell_s=1.0)
    q = np.zeros((3, 4))
    distances = [1.4, 1.6] * 50  # the condition flips every step for 10 s
    for step, d in enumerate(distances):
        rules.choose(q, situation(danger_distance=d, time=0.1 * step))
    assert rules.switches <= 10  # at most one change a second (100 without the dwell)
    free = Rules([Rule("safe", parse_condition("danger_distance < 1.5")), Rule("hasty")], min_dwell_s=0.0)
    for step, d in enumerate(distances):
        free.choose(q, situation(danger_distance=d, time=0.1 * step))
    assert free.switches == 99


def test_weights_normalise_each_component_over_the_grid():
    q = np.array([[100.0, 101.0, 99.0], [0.001, 0.0, 0.003], [5.0, 5.0, 5.0]])
    n = normalised(q)
    np.testing.assert_allclose(n, [[0.5, 1.0, 0.0], [1 / 3, 0.0, 1.0], [0.0, 0.0, 0.0]])
    assert Weights([1, 1, 0]).choose(q, situation()) == 1  # 1.0 + 0.0 beats 0.0 + 1.0 only by order: a tie
    assert Weights([1, 2, 0]).choose(q, situation()) == 2  # the small-scaled hasty weighs as much as its weight says
    assert Weights([2, 2, 2]).weights.tolist() == pytest.approx([1 / 3] * 3)
    for bad in ([1, 1], [-1, 1, 1], [0, 0, 0], [1, float("nan"), 1]):
        with pytest.raises(ValueError, match="weights are 3 numbers"):
            Weights(bad)


# -- on a trained run -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from pmrobot.learn.training import train

    folder = tmp_path_factory.mktemp("sel") / "run"
    train("paper", TrainConfig(trials=3, eval_every=0), folder)
    return folder


def test_one_hot_weights_and_fixed_policies_drive_as_the_behaviours(run):
    from pmrobot.learn.build import load_learner
    from pmrobot.learn.rollouts import evaluate_greedy, run_policy

    _, env, learner = load_learner(run)
    greedy = {ep.behaviour: ep for ep in evaluate_greedy(env, learner, record=True)}
    for i, b in enumerate(("energy", "hasty", "safe")):
        one_hot = [0.0, 0.0, 0.0]
        one_hot[i] = 1.0
        for spec in (b, one_hot):
            policy = pmrobot.load_policy(run, selector=spec)
            ep = run_policy(policy.make_env(), policy, record=True)
            np.testing.assert_array_equal(ep.trajectory["x"], greedy[b].trajectory["x"])
            np.testing.assert_array_equal(ep.returns, greedy[b].returns)
            assert ep.switches == 0


def test_the_policy_api_runs_in_a_users_loop(run, tmp_path):
    rules = tmp_path / "near.yaml"
    rules.write_text("min_dwell_s: 0\nrules:\n  - {when: 'target_distance < 6', use: energy}\n  - {use: hasty}\n")
    policy = pmrobot.load_policy(run, selector=str(rules))
    env = policy.make_env()
    obs, info = env.reset()
    drivers, distances = [], []
    for _ in range(400):
        u_q = policy(obs, info)
        assert env.action_space.contains(u_q.astype(np.float32))
        drivers.append(policy.driving)
        assert env.driving == policy.driving  # the controller knows who drives (behaviour_fields)
        distances.append(info["target_distance"])
        obs, reward, terminated, truncated, info = env.step(u_q)
        if terminated or truncated:
            break
    switch = drivers.index("energy")
    assert distances[switch] < 6 <= distances[switch - 1]  # switched at the first step within 6 m
    assert policy.energy_used > 0
    env.reset()
    obs, info = env.reset()
    policy(obs, info)
    assert policy.energy_used == 0.0 and policy.driving == "hasty"  # a new episode starts afresh


def test_evaluate_with_a_selector_reports_who_drove(run, tmp_path, capsys):
    rules = tmp_path / "near.yaml"
    rules.write_text("rules:\n  - {when: 'target_distance < 6', use: safe}\n  - {use: hasty}\n")
    assert main(["evaluate", str(run), "--selector", str(rules), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    sel = result["selector"]
    assert sel["name"] == "near" and sel["kind"] == "rules"
    assert set(sel["in_charge_s"]) <= {"hasty", "safe"}
    assert sum(sel["in_charge_s"].values()) == pytest.approx(sel["time_s"])
    assert sel["switches"] >= 1 and "exposure_m" in sel
    assert json.loads((run / "evaluation.json").read_text())["selector"]["name"] == "near"
    assert main(["evaluate", str(run), "--weights", "1,0,0"]) == 0
    out = capsys.readouterr().out
    assert "weights 1,0,0 (weights): in charge weights" in out
    assert (run / "trajectories.png").exists()


