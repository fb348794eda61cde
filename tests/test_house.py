"""The house's rules, checked on the code as it stands: every package ships, no module reaches for
another's private names, and the light layers stay light (the layer contracts themselves are
import-linter's, run by CI: `lint-imports`)."""

import ast
import glob
import re
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

from tests.paths import ROOT

FENCE = ROOT / "pmrobot" / "physics" / "chipmunk.py"  # the one module allowed pymunk's private handles


def test_every_package_folder_is_listed_for_the_wheel():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "pmrobot").rglob("__init__.py")}
    assert found - listed == set(), "packages the wheel would leave out"


def private_reaches(source: str) -> list[str]:
    """`x._name` for any x but self and cls, and `from m import _name`: a reach behind another
    module's (or library's) fence."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
            if not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls")):
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
        if isinstance(node, ast.ImportFrom):
            found += [f"line {node.lineno}: from {node.module} import {a.name}" for a in node.names if a.name.startswith("_")]
    return found


def test_the_scanner_finds_a_private_reach():
    assert private_reaches("def f(sim):\n    return sim._update_velocity\n") == ["line 2: sim._update_velocity"]
    assert private_reaches("from sys import _getframe\n") == ["line 1: from sys import _getframe"]
    assert private_reaches("class A:\n    def f(self):\n        return self._x\n") == []


def test_no_module_outside_the_fence_reaches_for_private_names():
    reaches = {
        str(path.relative_to(ROOT)): found
        for path in sorted((ROOT / "pmrobot").rglob("*.py"))
        if path != FENCE and (found := private_reaches(path.read_text(encoding="utf-8")))
    }
    assert reaches == {}


def imported_by(statement: str) -> set[str]:
    code = f"import sys; {statement}; print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] in ('pymunk', 'torch', 'matplotlib', 'pmrobot'))))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(out.split())


def test_importing_pmrobot_loads_no_layer():
    loaded = imported_by("import pmrobot")
    assert not {"pymunk", "torch", "matplotlib"} & loaded
    assert loaded == {"pmrobot", "pmrobot.kernels"}  # the kernels' hold, before numpy (pmrobot.kernels)


def test_the_learner_needs_neither_pymunk_nor_the_environment():
    loaded = imported_by("import pmrobot.learn.learner")
    assert "pymunk" not in loaded and not any(m.startswith("pmrobot.env") for m in loaded), loaded
    assert "torch" in loaded


def test_the_readme_stays_a_front_page():
    """Under 250 lines: the results as one short table, the details in docs/ (the README grew past 300 twice)."""
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) < 250, f"README.md is {len(lines)} lines: move details into docs/"


DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), *sorted((ROOT / "train" / "studies").glob("*/README.md"))]
_LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)]*)?\)")
_PATH = re.compile(r"(?<![\w/.-])((?:train|docs|worlds|tests|benchmarks|pmrobot)/[A-Za-z0-9_.,*{}/-]*[A-Za-z0-9_*}/])")


def missing_paths(doc: Path) -> list[str]:
    """The relative links and the repository paths (train/..., docs/..., worlds/..., tests/...,
    benchmarks/..., pmrobot/....py) that `doc` names and that do not exist. `{a,b}` and `*` are
    patterns; a path with a placeholder part in capitals (train/X.yaml, worlds/optima/WORLD.json) is
    an example, not a claim."""
    text = doc.read_text(encoding="utf-8")
    missing = [f"link {t}" for t in _LINK.findall(text) if not re.match(r"[a-z]+:", t) and not (doc.parent / t).exists()]
    for t in _PATH.findall(text):
        if t.startswith("pmrobot/") and not t.endswith((".py", "/")):
            continue  # pmrobot/World-v0 is a Gymnasium id
        if any(re.fullmatch(r"[A-Z]+(\.[a-z]+)?", part) for part in t.split("/")):
            continue
        if not glob.glob(str(ROOT / re.sub(r"\{[^}]*\}", "*", t))):
            missing.append(f"path {t}")
    return missing


def test_the_path_scanner_finds_a_missing_path(tmp_path):
    doc = tmp_path / "d.md"
    doc.write_text("see `train/no-such.yaml`, [x](nowhere.md), `train/X.yaml`, `worlds/{paper,gap}.yaml`, `pmrobot/World-v0`\n")
    assert missing_paths(doc) == ["link nowhere.md", "path train/no-such.yaml"]


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_path_the_docs_name_exists(doc):
    assert missing_paths(doc) == []


def test_results_page_is_one_short_page():
    """Under 300 lines: one table per question, the studies' READMEs hold the rest (it had grown to 1,409)."""
    lines = (ROOT / "docs" / "results.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) < 300, f"docs/results.md is {len(lines)} lines: move the detail into its study's README"


def test_train_holds_recipes_and_studies_apart():
    """train/*.yaml are the recipes a user trains with (configs, no sweep files); every study folder has
    a README with its question, its command and its answer."""
    assert not [p.name for p in (ROOT / "train").glob("*.yaml") if "\nconfigs:" in p.read_text(encoding="utf-8")]
    studies = sorted(p for p in (ROOT / "train" / "studies").iterdir() if p.is_dir())
    assert studies
    for study in studies:
        text = (study / "README.md").read_text(encoding="utf-8")
        for part in ("**Question.**", "**Command.**", "**Answer.**"):
            assert part in text, f"{study.name}/README.md has no {part}"
