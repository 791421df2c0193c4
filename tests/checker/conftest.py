"""Shared helpers of the checker tests: compiled fixtures and shipped playbooks, checked once."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from stp.checker import CheckResult, check_resolved
from stp.lang.loader import CompileResult, compile_file

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SHIPPED = ("playbooks/paper/section5.stp", "playbooks/paper/table1.cmd",
           "playbooks/paper/table2.tu", "playbooks/paper/zone2.tu", "playbooks/cmd02/main.plb",
           "playbooks/native_demo.stp")


@cache
def checked(path: str) -> tuple[CompileResult, CheckResult]:
    """Compile and check a file (relative to the repository root), once per session."""
    p = Path(path)
    cr = compile_file(p if p.is_absolute() else ROOT / p)
    assert cr.ok, cr.render_diagnostics()
    return cr, check_resolved(cr.resolved)
