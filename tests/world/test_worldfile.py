"""World files: good ones load, every kind of bad one gets its message with line and key path."""

import math
import textwrap

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmrobot.world.worldfile import WorldError, load_world, load_world_text
from tests.paths import ROOT, WORLDS

GOOD = textwrap.dedent(
    """\
    name: good
    bounds: [[0, 0], [10, 10]]
    start: {position: [1, 1], heading_deg: 45}
    target: {position: [9, 9], radius: 0.3}
    regions:
      - name: rock
        kind: obstacle
        polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]
      - name: ice
        kind: slippery
        circle: {center: [2.5, 6], radius: 1.0}
      - name: mud
        kind: danger
        polygon: [[6.5, 6], [8, 6], [8, 7.5], [6.5, 7.5]]
        torque_scale: 0.3
    """
)


def problems(text: str) -> list[str]:
    with pytest.raises(WorldError) as info:
        load_world_text(text, "w.yaml")
    return [str(p) for p in info.value.problems]


def test_good_world_loads_into_frozen_data():
    world = load_world_text(GOOD)
    assert world.name == "good" and world.start_heading_deg == 45
    assert [r.kind for r in world.regions] == ["obstacle", "slippery", "danger"]
    assert [r.torque_scale for r in world.regions] == [1.0, 0.8, 0.3]
    with pytest.raises(AttributeError):
        world.name = "other"


def test_clockwise_polygons_are_stored_counter_clockwise():
    world = load_world_text(GOOD.replace("[[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "[[4, 5.5], [5.5, 5.5], [5.5, 4], [4, 4]]"))
    rock = world.regions[0].polygon
    assert sum(rock[i][0] * rock[(i + 1) % 4][1] - rock[(i + 1) % 4][0] * rock[i][1] for i in range(4)) > 0


def test_defaults():
    world = load_world_text("name: d\nbounds: [[0, 0], [5, 5]]\nstart: {position: [1, 1]}\ntarget: {position: [4, 4]}\n")
    assert world.start_heading_deg == 0 and world.target_radius == 0.3 and world.regions == ()
    assert world.robot.mass == 25.5 and world.robot.footprint_radius == 0.25


@pytest.mark.parametrize("path", WORLDS, ids=lambda p: p.name)
def test_every_shipped_world_loads(path):
    assert load_world(path).name == path.stem


BAD = [
    # (what, edit of GOOD as (old, new), expected message fragment, line, key path)
    ("yaml syntax", ("bounds: [[0, 0], [10, 10]]", "bounds: [[0, 0], [10, 10]"), "YAML syntax error", 3, ""),
    ("missing key", ("bounds: [[0, 0], [10, 10]]\n", ""), "missing required key 'bounds'", 1, ""),
    (
        "unknown key",
        ("start: {position: [1, 1], heading_deg: 45}", "start: {position: [1, 1], heading: 45}"),
        "unknown key 'heading'; did you mean 'heading_deg'?",
        3,
        "start.heading",
    ),
    ("unknown top key", ("name: good", "name: good\nregion: []"), "did you mean 'regions'?", 2, "region"),
    ("number as string", ("radius: 0.3}", "radius: '0.3'}"), "expected a number, got the text '0.3'", 4, "target.radius"),
    ("quoted exponent", ("radius: 0.3}", "radius: '3e-1'}"), "YAML reads it as text: write it unquoted, e.g. 1e5", 4, "target.radius"),
    (
        "bool for number",
        ("heading_deg: 45", "heading_deg: yes"),
        "expected a number, got the boolean yes",
        3,
        "start.heading_deg",
    ),
    ("nan", ("heading_deg: 45", "heading_deg: .nan"), "must be a finite number", 3, "start.heading_deg"),
    ("inf", ("[[6.5, 6], [8, 6]", "[[6.5, 6], [.inf, 6]"), "must be a finite number", 14, "regions[2].polygon[1][0]"),
    (
        "two vertices",
        ("polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "polygon: [[4, 4], [5.5, 4]]"),
        "at least 3 vertices, got 2",
        8,
        "regions[0].polygon",
    ),
    (
        "zero area",
        ("polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "polygon: [[4, 4], [5, 5], [6, 6]]"),
        "zero area",
        8,
        "regions[0].polygon",
    ),
    (
        "bow-tie, signed area cancels",  # zero signed area and a crossing: the crossing is the cause
        ("polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "polygon: [[4, 4], [5, 5], [5, 4], [4, 5]]"),
        "intersects itself: edge [4.0, 4.0]->[5.0, 5.0] meets edge [5.0, 4.0]->[4.0, 5.0]",
        8,
        "regions[0].polygon",
    ),
    (
        "collinear, edges overlap",  # every edge overlaps the closing one: collinear is the cause
        ("polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "polygon: [[4, 4], [6, 4], [5, 4]]"),
        "zero area (its vertices are collinear)",
        8,
        "regions[0].polygon",
    ),
    (
        "self-intersecting",
        ("polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "polygon: [[4, 4], [5.5, 5.5], [5.5, 4], [4, 5]]"),
        "intersects itself",
        8,
        "regions[0].polygon",
    ),
    (
        "repeated vertex",
        ("polygon: [[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "polygon: [[4, 4], [5.5, 4], [5.5, 4], [4, 5.5]]"),
        "repeats the vertex before it",
        8,
        "regions[0].polygon[2]",
    ),
    (
        "both shapes",
        (
            "circle: {center: [2.5, 6], radius: 1.0}",
            "circle: {center: [2.5, 6], radius: 1.0}\n    polygon: [[1, 1], [2, 1], [2, 2]]",
        ),
        "a polygon or a circle, not both",
        11,
        "regions[1].circle",
    ),
    ("no shape", ("    circle: {center: [2.5, 6], radius: 1.0}\n", ""), "needs a 'polygon' or a 'circle'", 9, "regions[1]"),
    (
        "outside bounds",
        ("[[6.5, 6], [8, 6], [8, 7.5], [6.5, 7.5]]", "[[6.5, 6], [11, 6], [8, 7.5], [6.5, 7.5]]"),
        "outside the bounds",
        12,
        "regions[2]",
    ),
    (
        "circle outside",
        ("center: [2.5, 6], radius: 1.0", "center: [0.5, 6], radius: 1.0"),
        "reaches outside the bounds",
        9,
        "regions[1]",
    ),
    (
        "start in obstacle",
        ("start: {position: [1, 1]", "start: {position: [4.5, 4.5]"),
        "overlaps obstacle 'rock'",
        3,
        "start.position",
    ),
    (
        "start touching obstacle",
        ("start: {position: [1, 1]", "start: {position: [3.9, 4.5]"),
        "overlaps obstacle 'rock'",
        3,
        "start.position",
    ),
    (
        "target in obstacle",
        ("target: {position: [9, 9]", "target: {position: [5, 5]"),
        "inside obstacle 'rock'",
        4,
        "target.position",
    ),
    (
        "start in target",
        ("target: {position: [9, 9]", "target: {position: [1.2, 1.1]"),
        "already inside the target",
        3,
        "start.position",
    ),
    ("duplicate names", ("name: mud", "name: ice"), "duplicate region name 'ice' (first at line 9)", 12, "regions[2].name"),
    ("torque scale > 1", ("torque_scale: 0.3", "torque_scale: 1.5"), "must be in (0, 1]", 15, "regions[2].torque_scale"),
    ("torque scale 0", ("torque_scale: 0.3", "torque_scale: 0"), "must be in (0, 1]", 15, "regions[2].torque_scale"),
    (
        "torque scale on obstacle",
        ("kind: obstacle", "kind: obstacle\n    torque_scale: 0.5"),
        "obstacles are solid",
        8,
        "regions[0].torque_scale",
    ),
    ("bad kind", ("kind: danger", "kind: dangr"), "did you mean 'danger'?", 13, "regions[2].kind"),
    ("bad name", ("name: good", "name: Good World"), "must be lower-case", 1, "name"),
    ("duplicate key", ("name: good", "name: good\nname: other"), "duplicate key 'name'", 2, "name"),
    ("bounds inverted", ("bounds: [[0, 0], [10, 10]]", "bounds: [[10, 10], [0, 0]]"), "must be above and right", 2, "bounds"),
    ("point of 3", ("position: [9, 9]", "position: [9, 9, 9]"), "expected a point [x, y], got a list of 3", 4, "target.position"),
    ("robot override", ("name: good", "name: good\nrobot: {mass: -1}"), "must be greater than 0", 2, "robot.mass"),
    ("robot unknown", ("name: good", "name: good\nrobot: {masss: 30}"), "did you mean 'mass'?", 2, "robot.masss"),
    ("regions not a list", ("regions:\n", "regions: 5\nold_regions:\n"), "expected a list, got the number 5", 5, "regions"),
    ("name not text", ("name: mud", "name: no"), "expected text, got the boolean no (quote it)", 12, "regions[2].name"),
]


@pytest.mark.parametrize("what,edit,fragment,line,path", BAD, ids=[b[0] for b in BAD])
def test_bad_world_gets_one_clear_message(what, edit, fragment, line, path):
    old, new = edit
    assert old in GOOD, f"test edit {what!r} does not apply"
    found = problems(GOOD.replace(old, new, 1))
    matching = [p for p in found if fragment in p]
    assert matching, f"no message containing {fragment!r} in {found}"
    message = matching[0]
    assert message.startswith(f"w.yaml:{line}:"), message
    if path:
        assert f": {path}: " in message, message


def test_every_problem_is_reported_not_just_the_first():
    text = (
        GOOD.replace("heading_deg: 45", "heading_deg: x")
        .replace("kind: danger", "kind: lava")
        .replace("radius: 0.3", "radius: -1")
    )
    found = problems(text)
    assert len(found) == 3, found
    assert [int(p.split(":")[1]) for p in found] == sorted(int(p.split(":")[1]) for p in found)


def test_empty_and_non_mapping_documents():
    assert "empty" in problems("")[0]
    assert "expected a mapping, got a list" in problems("- 1\n- 2\n")[0]
    assert "YAML syntax error" in problems("a: 1\n---\nb: 2\n")[0]


def test_unreadable_files(tmp_path):
    with pytest.raises(WorldError, match="cannot read the file"):
        load_world(tmp_path / "missing.yaml")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00name")
    with pytest.raises(WorldError, match="not UTF-8"):
        load_world(binary)


def test_concave_polygon_is_accepted():
    world = load_world_text(GOOD.replace("[[4, 4], [5.5, 4], [5.5, 5.5], [4, 5.5]]", "[[4, 4], [6, 4], [6, 6], [5, 5], [4, 6]]"))
    assert len(world.regions[0].polygon) == 5


# -- property-based: whatever the document, the loader either loads it or says why, never crashes --

_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["obstacle", "slippery", "danger", "1e5", ".nan", "0x1F", "2001-13-45"]),
)
_keys = st.sampled_from(
    [
        "name",
        "bounds",
        "start",
        "target",
        "regions",
        "robot",
        "position",
        "radius",
        "kind",
        "polygon",
        "circle",
        "center",
        "heading_deg",
        "torque_scale",
        "mass",
        "x",
    ]
)
_values = st.recursive(
    _scalars, lambda inner: st.one_of(st.lists(inner, max_size=5), st.dictionaries(_keys, inner, max_size=6)), max_leaves=30
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(_keys, _values, max_size=8))
def test_random_documents_never_crash_the_loader(doc):
    import yaml

    text = yaml.safe_dump(doc)
    try:
        load_world_text(text)
    except WorldError as exc:
        assert exc.problems and all(str(p) for p in exc.problems)


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("{}[]:,-#&*!|>'\"%@` \n\tab01.e")), max_size=80))
def test_random_text_never_crashes_the_loader(text):
    try:
        load_world_text(text)
    except WorldError as exc:
        assert exc.problems


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_perturbed_good_world_never_crashes_the_loader(data):
    lines = GOOD.splitlines()
    i = data.draw(st.integers(0, len(lines) - 1))
    replacement = data.draw(
        st.sampled_from(["", "  - x", "kind: [1]", "polygon: {}", "radius: .inf", "    circle: 3", "name: 7", lines[i] + "]"])
    )
    lines[i] = replacement
    try:
        load_world_text("\n".join(lines))
    except WorldError as exc:
        assert exc.problems


def test_shipped_worlds_by_name_from_any_folder(tmp_path, monkeypatch, capsys):
    import gymnasium

    from pmrobot.cli import main
    from pmrobot.world.worldfile import shipped_worlds

    monkeypatch.chdir(tmp_path)
    names = list(shipped_worlds())
    assert {"paper", "concave", "gap", "narrow", "large", "trap", "many", "crossing", "overlap"} <= set(names)
    env = gymnasium.make("pmrobot/World-v0")  # the default world, found from an empty folder
    assert env.unwrapped.world.name == "paper"
    assert load_world("paper") == load_world("paper.yaml") == load_world(shipped_worlds()["paper"])
    assert main(["worlds"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in listed] == names
    assert main(["check-world", "papr"]) == 1
    err = capsys.readouterr().err
    assert "did you mean 'paper'?" in err and "Traceback" not in err
    (tmp_path / "paper.yaml").write_text((ROOT / "worlds" / "concave.yaml").read_text())
    assert load_world("paper.yaml").name == "concave"  # a file of that name here comes first
    assert load_world("paper").name == "paper"


def test_pmrobot_train_takes_a_shipped_worlds_name(tmp_path, monkeypatch):
    from pmrobot.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["train", "paper", "--trials", "1", "--out", "run", "--quiet"]) == 0
    assert (tmp_path / "run" / "world.yaml").read_text() == (ROOT / "worlds" / "paper.yaml").read_text()


# -- limits and large polygons ----------------------------------------------------------------------

def _brute_self_intersection(polygon):
    """Every pair of edges tested exactly: what `self_intersection` computed before its box filter."""
    from pmrobot.world import geometry as g

    n = len(polygon)
    edges = [(polygon[i], polygon[(i + 1) % n]) for i in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            (a, b), (c, d) = edges[i], edges[j]
            if j == i + 1 or (i == 0 and j == n - 1):
                shared, p, q = (b, a, d) if j == i + 1 else (a, b, c)
                if g._orientation(p, shared, q) == 0 and (p[0] - shared[0]) * (q[0] - shared[0]) + (p[1] - shared[1]) * (q[1] - shared[1]) > 0:
                    return i, j
                continue
            if g.segments_intersect(a, b, c, d):
                return i, j
    return None


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4).map(float), st.integers(0, 4).map(float)), min_size=3, max_size=9))
def test_the_box_filter_finds_the_same_first_crossing(polygon):
    from pmrobot.world.geometry import self_intersection

    assert self_intersection(polygon) == _brute_self_intersection(polygon)


def test_polygon_distances_by_edge_are_the_same_bits():
    from pmrobot.world.geometry import PolygonDistances

    rng = np.random.default_rng(0)
    for n in (16, 40, 300):
        polygon = [(math.cos(2 * math.pi * i / n) * (1 + 0.3 * rng.random()), math.sin(2 * math.pi * i / n)) for i in range(n)]
        distances, points = PolygonDistances(polygon), rng.uniform(-2, 2, (2000, 2))
        _, d, inside = distances._edges(points)
        np.testing.assert_array_equal(distances(points), np.where(inside, 0.0, d.min(axis=1)))


def test_one_points_signed_distance_is_the_same_bits_as_the_arrays():
    from pmrobot.world.worldfile import load_world, shipped_worlds

    rng = np.random.default_rng(1)
    for path in shipped_worlds().values():
        for region in load_world(path).regions:
            outline = region.polygon if region.circle is None else [np.subtract(region.circle[0], region.circle[1]), np.add(region.circle[0], region.circle[1])]
            (x0, y0), (x1, y1) = np.min(outline, axis=0) - 0.5, np.max(outline, axis=0) + 0.5
            points = np.column_stack([rng.uniform(x0, x1, 300), rng.uniform(y0, y1, 300)])
            many = region.signed_distances(points)
            one = np.array([region.signed_distance(tuple(p)) for p in points])
            assert (many < 0).any() and (many > 0).any()  # points inside and out
            np.testing.assert_array_equal(one, many)


def _circle_world(n: int, r: float = 1.5) -> str:
    ring = ", ".join(f"[{5 + r * math.cos(2 * math.pi * i / n):.6f}, {5 + r * math.sin(2 * math.pi * i / n):.6f}]" for i in range(n))
    return f"""name: cad
bounds: [[0, 0], [10, 10]]
start: {{position: [1, 1], heading_deg: 45}}
target: {{position: [9, 9], radius: 0.3}}
regions:
  - {{name: ice, kind: slippery, polygon: [{ring}]}}
"""


def test_a_cad_circle_is_simplified_within_a_millimetre():
    from pmrobot.world.worldfile import SIMPLIFY_TOLERANCE_M

    text = _circle_world(3000)
    world = load_world_text(text)
    kept = world.regions[0].polygon
    assert 50 < len(kept) < 300
    # every vertex drawn lies within the tolerance of the kept outline
    drawn = [(5 + 1.5 * math.cos(2 * math.pi * i / 3000), 5 + 1.5 * math.sin(2 * math.pi * i / 3000)) for i in range(3000)]
    from pmrobot.world.geometry import distance_to_polygon

    assert max(distance_to_polygon(p, kept) for p in drawn[::7]) <= SIMPLIFY_TOLERANCE_M + 1e-6


def test_polygons_of_256_vertices_or_fewer_are_read_as_written():
    world = load_world_text(_circle_world(256))
    assert len(world.regions[0].polygon) == 256


def test_a_polygon_that_stays_too_large_after_simplifying_is_refused():
    # a star of 2,400 points whose every vertex matters: nothing within a millimetre to drop
    n = 2400
    ring = ", ".join(f"[{5 + (1.5 if i % 2 else 1.0) * math.cos(2 * math.pi * i / n):.6f}, {5 + (1.5 if i % 2 else 1.0) * math.sin(2 * math.pi * i / n):.6f}]" for i in range(n))
    text = _circle_world(3).replace(_circle_world(3).split("polygon: [")[1].split("]}")[0], ring)
    with pytest.raises(WorldError, match=r"2,400 vertices, 2,400 after simplifying within 1 mm \(limit 2,000\)"):
        load_world_text(text)
