"""Another method's points for `pmrobot pareto --peer`: the JSON that `pmrobot envelope` writes,
read and checked (`load_peer`)."""

from __future__ import annotations

import json
from pathlib import Path

from pmrobot.experiments.fronts.front import METRICS


class PeerFileError(Exception):
    """A peer file that cannot be read, in one line naming it."""


def load_peer(path: str | Path) -> dict:
    """A peer method's points (JSON written by pmrobot envelope): {"method", "runs": [{"seed",
    "points": [{"label", "reached", "time_s", "energy", "exposure_m"}]}], ...}."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        method = str(data["method"])
        runs = []
        for run in data["runs"]:
            points = []
            for p in run["points"]:
                point = {"method": method, "kind": "peer", "label": str(p["label"]), "reached": bool(p["reached"])}
                point.update({k: float(p[k]) for k in METRICS})
                points.append(point)
            runs.append({"run": str(path), "seed": int(run["seed"]), "world": str(data.get("world", "")), "points": points})
    except OSError as exc:
        raise PeerFileError(f"{path}: cannot read the file: {exc.strerror or exc}") from None
    except (ValueError, KeyError, TypeError) as exc:
        raise PeerFileError(f"{path}: not a peer points file ({type(exc).__name__}: {exc})") from None
    return {"method": method, "runs": runs, "meta": {k: v for k, v in data.items() if k not in ("runs",)}}
