from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
WORLDS = sorted((ROOT / "worlds").glob("*.yaml"))


@pytest.fixture
def paper_path() -> Path:
    return ROOT / "worlds" / "paper.yaml"
