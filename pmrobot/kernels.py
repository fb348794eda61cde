"""The same run on every x86-64 machine: the numerical libraries' kernels held at one instruction set.

Torch (ATen's vectorised kernels and MKL) and numpy (its SIMD loops for tanh, exp and the like) pick
their code paths at load time by the CPU's instruction set, and an AVX-512 path sums and rounds in
another order than the AVX2 one. A fitted run's safe route turns such a last-bit difference into
tenths of a metre, so the same seed gave other routes on two machines. Importing `pmrobot` (before
numpy or torch load) holds all three at AVX2, which every x86-64 server of the last decade has:

    ATEN_CPU_CAPABILITY=avx2         torch's ATen kernels (`torch.backends.cpu.get_cpu_capability()`)
    MKL_CBWR=AVX2                    MKL's conditional numerical reproducibility branch
    NPY_DISABLE_CPU_FEATURES=X86_V4  numpy's AVX-512 loops off, its AVX2 ones kept (numpy >= 2.4 groups
                                     them so; before, by the AVX512_* names)

A variable the user has set is left as it is, and `PMROBOT_KERNELS=native` leaves all three alone.
On a machine without AVX2 each library falls back to what it has (and runs may differ there); on
other architectures the variables mean nothing. They act only if pmrobot is imported before numpy
and torch: the `pmrobot` command always is, and `held()` says whether a process got them.
Measured in docs/reproducibility.md: which of them change a run, and what holding them costs.
"""

from __future__ import annotations

import os
import sys
from importlib import metadata


def _numpy_avx512() -> str:
    """numpy's names for its AVX-512 loops, as the installed numpy spells them (read without importing it)"""
    try:
        major, minor = (int(part) for part in metadata.version("numpy").split(".")[:2])
    except (metadata.PackageNotFoundError, ValueError):
        major, minor = 0, 0
    if (major, minor) >= (2, 4):
        return "X86_V4 AVX512_ICL AVX512_SPR"
    return "AVX512F AVX512CD AVX512_KNL AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX512_SPR"


PINS = {"ATEN_CPU_CAPABILITY": "avx2", "MKL_CBWR": "AVX2", "NPY_DISABLE_CPU_FEATURES": _numpy_avx512()}
"""each library's variable and the value that holds it at AVX2"""
OPT_OUT = "PMROBOT_KERNELS"


def hold() -> bool:
    """Set the variables in PINS that the user has not set, unless PMROBOT_KERNELS=native or numpy or
    torch has already loaded (too late: they read them at load). Returns whether they were set."""
    if os.environ.get(OPT_OUT, "").strip().lower() == "native" or "numpy" in sys.modules or "torch" in sys.modules:
        return False
    for name, value in PINS.items():
        os.environ.setdefault(name, value)
    return True


def held() -> dict[str, str | None]:
    """The variables as this process has them (None: unset, the library's own choice)."""
    return {name: os.environ.get(name) for name in PINS}
