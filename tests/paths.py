"""Where the repository's files are, whatever folder the suite runs from."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORLDS = sorted((ROOT / "worlds").glob("*.yaml"))
TRAIN = ROOT / "train"
PAPER = str(ROOT / "worlds" / "paper.yaml")


def config_file(name: str) -> Path:
    """A shipped training config by name: a recipe (train/NAME.yaml), or a study's own (train/studies/*/NAME.yaml)."""
    recipe = TRAIN / f"{name}.yaml"
    return recipe if recipe.exists() else next((TRAIN / "studies").glob(f"*/{name}.yaml"))
