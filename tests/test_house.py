"""The house's rules, checked on the code as it stands: every package ships, no module reaches for
another's private names, and the light layers stay light (the layer contracts themselves are
import-linter's, run by CI: `lint-imports`)."""

import ast
import subprocess
import sys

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
    assert loaded == {"pmrobot"}


def test_the_learner_needs_neither_pymunk_nor_the_environment():
    loaded = imported_by("import pmrobot.learn.learner")
    assert "pymunk" not in loaded and not any(m.startswith("pmrobot.env") for m in loaded), loaded
    assert "torch" in loaded


def test_the_readme_stays_a_front_page():
    """Under 250 lines: the results as one short table, the details in docs/ (the README grew past 300 twice)."""
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) < 250, f"README.md is {len(lines)} lines: move details into docs/"
