"""pmrobot.kernels: importing pmrobot holds torch's, MKL's and numpy's kernels at AVX2 (before they
load), leaves a variable the user set, and leaves all alone with PMROBOT_KERNELS=native or when numpy
has loaded first."""

import json
import os
import subprocess
import sys

from pmrobot.kernels import PINS

REPORT = "import json, os; import pmrobot; print(json.dumps({k: os.environ.get(k) for k in NAMES}))"
TORCH = "import json, os; import pmrobot, torch; print(json.dumps(torch.backends.cpu.get_cpu_capability()))"


def held(first: str = "", script: str = REPORT, **env):
    clean = {k: v for k, v in os.environ.items() if k not in PINS and k != "PMROBOT_KERNELS"}
    out = subprocess.run([sys.executable, "-c", first + script.replace("NAMES", repr(list(PINS)))], env=clean | env, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def test_importing_pmrobot_holds_the_kernels_at_avx2():
    assert held() == PINS
    assert held(script=TORCH) in ("AVX2", "DEFAULT")  # never AVX512, whatever this machine has


def test_a_variable_the_user_set_is_kept_and_native_leaves_all_alone():
    assert held(ATEN_CPU_CAPABILITY="default")["ATEN_CPU_CAPABILITY"] == "default"
    assert all(held(PMROBOT_KERNELS="native")[k] is None for k in PINS)


def test_too_late_once_numpy_has_loaded():
    assert all(held(first="import numpy; ")[k] is None for k in PINS)
