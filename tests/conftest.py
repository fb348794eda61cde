from pathlib import Path

import pytest

from tests.paths import ROOT


@pytest.fixture
def paper_path() -> Path:
    return ROOT / "worlds" / "paper.yaml"
