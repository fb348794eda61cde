"""Where the repository's files are, whatever folder the suite runs from."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORLDS = sorted((ROOT / "worlds").glob("*.yaml"))
TRAIN = ROOT / "train"
PAPER = str(ROOT / "worlds" / "paper.yaml")
