"""The simulator never imports the runtime (DESIGN.md: data flows one way)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SIM = Path(__file__).resolve().parents[2] / "stp" / "sim"


def test_no_sim_module_names_the_runtime() -> None:
    pat = re.compile(r"^\s*(from|import)\s+stp\.runtime", re.M)
    offenders = [p.name for p in SIM.rglob("*.py") if pat.search(p.read_text())]
    assert offenders == []


def test_importing_the_simulator_loads_no_runtime_module() -> None:
    code = ("import sys, stp.sim.env, stp.sim.runner, stp.sim.cli_sim; "
            "print([m for m in sys.modules if m.startswith('stp.runtime')])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
