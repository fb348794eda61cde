"""Fuzzed world files and configs, extreme values on purpose, each loaded and stepped or refused
with problems: never a traceback, never past the memory limit or the time budget (the run is its
own process: tests/fuzz_inputs.py sets the limit)."""

import subprocess
import sys

from tests.paths import ROOT


def test_fuzzed_worlds_and_configs_load_and_step_or_are_refused():
    proc = subprocess.run([sys.executable, str(ROOT / "tests" / "fuzz_inputs.py"), "60"], capture_output=True, text=True, timeout=240, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    stepped, refused = (int(w) for w in proc.stdout.split()[1::2][:2])
    assert stepped > 0 and refused > 0, proc.stdout  # both ways out were taken
