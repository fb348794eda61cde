"""Where a run's bits part between machines: the same short fitted run (`train/learned.yaml`, paper
world, 90 trials, seed 7) with each numerical library held at another kernel by its own variable,
and a fingerprint of what it wrote (evals.csv and the net's weights). A fingerprint that moves with a
variable names a library whose kernel choice changes the run; on another machine that library picks
its kernel by that machine's instruction set. Each run starts with `PMROBOT_KERNELS=native`, so only
the variable named is set.

    python train/studies/reproducibility/kernels.py -o train/results/reproducibility
    python train/studies/reproducibility/kernels.py -o train/results/reproducibility --name kernels-avx512.md --cost 3 \
        --against train/results/reproducibility/kernels.md   # another machine, beside the first one's own run

On a machine with AVX-512 the hold's fingerprint is to equal the one an AVX2 machine kept: that is
the check that a run is the same on both.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
MOVED = ("ATEN_CPU_CAPABILITY", "MKL_CBWR", "NPY_DISABLE_CPU_FEATURES", "OPENBLAS_CORETYPE")
"""the variables the variants set: each run starts without any of them"""
VARIANTS = [
    ("the machine's own kernels", {}),
    ("torch's ATen at its scalar kernels", {"ATEN_CPU_CAPABILITY": "default"}),
    ("torch's ATen at AVX2", {"ATEN_CPU_CAPABILITY": "avx2"}),
    ("torch's ATen at AVX-512 (where the CPU has it)", {"ATEN_CPU_CAPABILITY": "avx512"}),
    ("MKL at its compatible branch", {"MKL_CBWR": "COMPATIBLE"}),
    ("MKL at its AVX branch", {"MKL_CBWR": "AVX"}),
    ("MKL at its AVX2 branch, strict", {"MKL_CBWR": "AVX2,STRICT"}),
    ("numpy without its AVX2 loops", {"NPY_DISABLE_CPU_FEATURES": "X86_V3"}),
    ("OpenBLAS at the Prescott (SSE3) kernel", {"OPENBLAS_CORETYPE": "Prescott"}),
    ("pmrobot's hold: ATen and MKL at AVX2, numpy's AVX-512 off", {"ATEN_CPU_CAPABILITY": "avx2", "MKL_CBWR": "AVX2",
                                                                   "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"}),
]


def fingerprint(run: Path) -> str:
    import torch

    digest = hashlib.sha256((run / "evals.csv").read_bytes())
    net = torch.load(run / "model.pt", weights_only=True)["net"]
    for name in sorted(net):
        digest.update(name.encode() + net[name].numpy().tobytes())
    return digest.hexdigest()[:16]


def last_safe(run: Path) -> str:
    lines = (run / "evals.csv").read_text().splitlines()
    head = lines[0].split(",")
    row = [line.split(",") for line in lines[1:] if line.split(",")[1] == "safe"][-1]
    return row[head.index("min_danger_distance_m")]


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def train_once(run: Path, env: dict) -> float:
    """Train the study's run into `run` with environment `env`; its wall time [s]."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pmrobot", "train", "paper", "--config", str(ROOT / "train" / "learned.yaml"), "--trials", "90",
                    "--seed", "7", "--out", str(run)], env=env, check=True, capture_output=True)
    return time.perf_counter() - start


def hold_cost(pairs: int, tmp: Path) -> tuple[float, list[float], list[float]]:
    """(median held / median native, held seconds, native seconds) over `pairs` alternating runs."""
    clean = {k: v for k, v in os.environ.items() if k not in (*MOVED, "PMROBOT_KERNELS")}
    held, native = [], []
    for i in range(pairs):
        held.append(train_once(tmp / f"held{i}", clean))
        native.append(train_once(tmp / f"native{i}", clean | {"PMROBOT_KERNELS": "native"}))
        print("cost pair", i, held[-1], native[-1], file=sys.stderr)
    return float(np.median(held) / np.median(native)), held, native


def other_machine(table: Path) -> tuple[str, str]:
    """(the fingerprint of its machine's own kernels, its machine) from a table this script wrote."""
    text = table.read_text(encoding="utf-8")
    machine = text.split("Machine: ", 1)[1].split(". Seconds", 1)[0]
    own = next(line for line in text.splitlines() if line.startswith("| the machine's own kernels |"))
    return own.split("`")[3], machine


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--out", type=Path, required=True)
    parser.add_argument("--name", default="kernels.md", help="the table's file name in --out (default kernels.md)")
    parser.add_argument("--cost", type=int, default=0, metavar="N",
                        help="then N alternating pairs of the run with the hold and with PMROBOT_KERNELS=native: the hold's cost as a ratio of medians")
    parser.add_argument("--against", type=Path, help="a table this script wrote on another machine: a column says which runs equal that machine's own")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, (label, variables) in enumerate(VARIANTS):
            env = {k: v for k, v in os.environ.items() if k not in MOVED}
            env.update(PMROBOT_KERNELS="native", **variables)
            run = Path(tmp) / f"run{i}"
            seconds = train_once(run, env)
            rows.append((label, " ".join(f"{k}={v}" for k, v in variables.items()) or "(none)", fingerprint(run), last_safe(run), seconds))
            print(rows[-1], file=sys.stderr)
        cost = hold_cost(args.cost, Path(tmp)) if args.cost else None
    import torch

    base = rows[0][2]
    other = other_machine(args.against) if args.against else None
    lines = [
        "# Where a run's bits part: the numerical libraries' kernels",
        "",
        "Made by `python train/studies/reproducibility/kernels.py -o train/results/reproducibility" + (f" --name {args.name}" if args.name != "kernels.md" else "")
        + (f" --cost {args.cost}" if args.cost else "") + (f" --against {args.against}" if args.against else "") + "`: `train/learned.yaml`, paper world, "
        "90 trials, seed 7, one library's kernel moved at a time. Fingerprint: sha256 of evals.csv and the net's weights (first 16 hex "
        "digits). Machine: " + f"{cpu_name()} ({platform.machine()}), {os.cpu_count()} cores, torch {torch.__version__} "
        f"(its own capability here: {torch.backends.cpu.get_cpu_capability()}). Seconds are wall time with other work running: read them "
        "as a rough cost only.",
        "",
        *([f"Beside `{args.against}`, made on {other[1]}: its machine's own kernels gave `{other[0]}`.", ""] if other else []),
        "| kernels | variables | fingerprint | same run as the machine's own | "
        + ("same run as the other machine's own | " if other else "") + "last safe greedy route, least distance from danger [m] | seconds |",
        "|---|---|---|---|" + ("---|" if other else "") + "---|---|",
    ]
    for label, variables, print_, safe, seconds in rows:
        beside = (" yes |" if print_ == other[0] else " **no** |") if other else ""
        lines.append(f"| {label} | `{variables}` | `{print_}` | {'yes' if print_ == base else '**no**'} |{beside} {safe} | {seconds:.0f} |")
    if cost:
        ratio, held, native = cost
        lines += ["", f"**The hold's cost**, `--cost {args.cost}`: {args.cost} alternating pairs of the run with the hold and with "
                  f"`PMROBOT_KERNELS=native`: median {np.median(held):.1f} s against {np.median(native):.1f} s, a ratio of {ratio:.2f} "
                  f"(held {', '.join(f'{t:.1f}' for t in held)}; native {', '.join(f'{t:.1f}' for t in native)} s)."]
    args.out.mkdir(parents=True, exist_ok=True)
    out = args.out / args.name
    tmp = out.with_suffix(".md.tmp")
    tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
    tmp.replace(out)
    print(out)


if __name__ == "__main__":
    main()
