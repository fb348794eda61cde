import pmrobot  # noqa: F401, I001  (first: it holds the kernels, pmrobot.kernels, before numpy or torch load, so that the
# suite runs the kernels a user's `pmrobot` command runs, and the learning pin holds on AVX-512 machines too)
from pathlib import Path

import pytest

from tests.paths import ROOT


@pytest.fixture
def paper_path() -> Path:
    return ROOT / "worlds" / "paper.yaml"
