"""The playbook language: front ends (native ``stp``, ``tu``, ``cmd``, ``cmd02``),
the typed IR (:mod:`stp.lang.ir`), the type checker, the printer and the driver.

Typical use::

    from stp.lang import compile_file
    result = compile_file("playbooks/paper/table2.tu")
    if not result.ok:
        print(result.render_diagnostics())
    play = result.play("AttackWithThree")

Names are loaded lazily so that ``import stp.lang`` stays cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__all__ = [
    "compile_file", "compile_text", "parse_source", "CompileResult", "Program",
    "parse", "parse_expr", "print_module", "print_expr", "check_modules", "lower_module",
    "Diagnostic", "Severity", "Span", "render", "render_all", "dumps", "result_to_json",
    "detect_dialect", "DIALECTS",
]

_LAZY = {
    "compile_file": ("stp.lang.loader", "compile_file"),
    "compile_text": ("stp.lang.loader", "compile_text"),
    "parse_source": ("stp.lang.loader", "parse_source"),
    "CompileResult": ("stp.lang.loader", "CompileResult"),
    "Program": ("stp.lang.program", "Program"),
    "parse": ("stp.lang.native", "parse"),
    "parse_expr": ("stp.lang.native", "parse_expr"),
    "print_module": ("stp.lang.printer", "print_module"),
    "print_expr": ("stp.lang.printer", "print_expr"),
    "check_modules": ("stp.lang.check", "check_modules"),
    "lower_module": ("stp.lang.check", "lower_module"),
    "Diagnostic": ("stp.diagnostics", "Diagnostic"),
    "Severity": ("stp.diagnostics", "Severity"),
    "Span": ("stp.diagnostics", "Span"),
    "render": ("stp.lang.render", "render"),
    "render_all": ("stp.lang.render", "render_all"),
    "dumps": ("stp.lang.json_ir", "dumps"),
    "result_to_json": ("stp.lang.json_ir", "result_to_json"),
    "detect_dialect": ("stp.lang.dialects", "detect"),
    "DIALECTS": ("stp.lang.dialects", "DIALECTS"),
}

if TYPE_CHECKING:
    from stp.diagnostics import Diagnostic, Severity, Span
    from stp.lang.check import check_modules, lower_module
    from stp.lang.dialects import DIALECTS
    from stp.lang.dialects import detect as detect_dialect
    from stp.lang.json_ir import dumps, result_to_json
    from stp.lang.loader import CompileResult, compile_file, compile_text, parse_source
    from stp.lang.native import parse, parse_expr
    from stp.lang.printer import print_expr, print_module
    from stp.lang.program import Program
    from stp.lang.render import render, render_all


def __getattr__(name: str) -> Any:
    try:
        module, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'stp.lang' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
