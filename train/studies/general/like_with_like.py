"""The general policy and each world's own runs compared like with like: each behaviour's absolute
figure on the nine shipped worlds (energy, time [s], least distance from danger [m]), its gap to the
same reference optimum, and its margin over its own recipe's best constant only. The two recipes'
constants differ: `train/general.yaml` solves its fields at 0.06 m, `train/learned.yaml` at 0.05 m,
and the safe constant's route moves with the spacing (train/results/peers/constant-spread.md).

An absolute figure is the recipe's own constant moved by the kept margin (the constant is the same
on every seed, so the mean moves with it and the interval keeps its width; energy and time margins
are in % of the constant). Reads the kept tables, trains nothing:

    python train/studies/general/like_with_like.py > train/results/general/like-with-like.md
"""

from __future__ import annotations

import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
RESULTS = ROOT / "train" / "results"
WORLDS = ("paper", "gap", "crossing", "concave", "large", "many", "narrow", "overlap", "trap")
NUMBER = re.compile(r"([+-]?\d+(?:\.\d+)?) ± (\d+(?:\.\d+)?)")


def table_rows(path: Path, first: str) -> dict[str, list[str]]:
    """The rows of the Markdown table whose header starts with `first`, by their first cell."""
    rows, inside = {}, False
    for line in path.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| " + first):
            inside = True
            continue
        if inside and line.startswith("|---"):
            continue
        if inside and line.startswith("|"):
            rows[cells[0]] = cells
        elif inside:
            break
    return rows


def pair(text: str) -> tuple[float, float]:
    m = NUMBER.search(text)
    return float(m.group(1)), float(m.group(2))


def constants() -> dict[tuple[str, str], dict[str, float]]:
    """(world, recipe) -> the best constants' figures at the recipe's own spacing (marked *)."""
    out = {}
    for line in (RESULTS / "peers" / "constant-spread.md").read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 4 or cells[1] not in ("learned", "general"):
            continue
        shipped = next(c for c in cells[3:] if c.endswith("*"))
        out.setdefault((cells[0], cells[1]), {})[cells[2]] = float(re.match(r"[\d.]+", shipped).group(0))
    return out


def optimum(world: str) -> dict:
    data = json.loads((ROOT / "worlds" / "optima" / f"{world}-learned.json").read_text())
    return {"energy": data["energy"]["energy"], "hasty": data["hasty"]["time_s"], "safe": data["safe"]["min_danger_distance_m"]}


def main() -> None:
    const = constants()
    own = table_rows(RESULTS / "safe-backup" / "fresh-nine-bar.md", "arm | energy over its constant")
    general = table_rows(RESULTS / "general" / "report-shipped.md", "world | runs")
    print("# The general policy beside each world's own runs, like with like\n")
    print("Made by `python train/studies/general/like_with_like.py` from `train/results/safe-backup/fresh-nine-bar.md` (each world's "
          "own `train/learned.yaml` runs, fresh seeds 50-54), `train/results/general/report-shipped.md` (`train/general.yaml` across "
          "200 maps, seeds 60-64) and `train/results/peers/constant-spread.md` (each recipe's best constants at its own spacing). "
          "Mean ± 95 % CI over the seeds, n = 5 each (many: the general policy's arriving 3). Absolute figures first, then the gap to "
          "the same optimum (`worlds/optima/<world>-learned.json`), then the margin over the recipe's own constant, which is not the "
          "other recipe's.\n")
    print("| world | behaviour | own: constant | own: absolute | own: to the optimum | own: over its constant | general: constant | "
          "general: absolute | general: to the optimum | general: over its constant | optimum |")
    print("|" + "---|" * 11)
    for world in WORLDS:
        best = optimum(world)
        o_cells, g_cells = own[f"{world}-learned"], general[world]
        for b, o_text, g_text in (("energy", o_cells[1], g_cells[4]), ("hasty", o_cells[2], g_cells[7]), ("safe", o_cells[3], g_cells[10])):
            row = [world, b]
            for recipe, text in (("learned", o_text), ("general", g_text)):
                c = const[(world, recipe)][b]
                m, ci = pair(text)
                if b == "safe":
                    absolute, width, gap = c + m, ci, best[b] - (c + m)
                    row += [f"{c:.2f} m", f"{absolute:.2f} ± {width:.2f} m", f"{gap:+.2f} m nearer", f"{m:+.2f} ± {ci:.2f} m"]
                else:
                    absolute, width = c * (1 - m / 100), c * ci / 100
                    gap = 100 * (absolute - best[b]) / best[b]
                    unit, digits = ("", 4) if b == "energy" else (" s", 2)
                    row += [f"{c:.{digits}f}{unit}", f"{absolute:.{digits}f} ± {width:.{digits}f}{unit}", f"{gap:+.1f} % above", f"{m:+.1f} ± {ci:.1f} %"]
            row.append(f"{best[b]:.4f}" if b == "energy" else f"{best[b]:.2f}{' s' if b == 'hasty' else ' m'}")
            print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
