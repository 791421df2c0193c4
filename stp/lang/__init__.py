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
    "Program": ("stp.lang.ir.program", "Program"),
    "parse": ("stp.lang.frontends.native", "parse"),
    "parse_expr": ("stp.lang.frontends.native", "parse_expr"),
    "print_module": ("stp.lang.ir.printer", "print_module"),
    "print_expr": ("stp.lang.ir.printer", "print_expr"),
    "check_modules": ("stp.lang.typecheck.check", "check_modules"),
    "lower_module": ("stp.lang.typecheck.check", "lower_module"),
    "Diagnostic": ("stp.diagnostics", "Diagnostic"),
    "Severity": ("stp.diagnostics", "Severity"),
    "Span": ("stp.diagnostics", "Span"),
    "render": ("stp.lang.render", "render"),
    "render_all": ("stp.lang.render", "render_all"),
    "dumps": ("stp.lang.ir.jsonform", "dumps"),
    "result_to_json": ("stp.lang.ir.jsonform", "result_to_json"),
    "detect_dialect": ("stp.lang.frontends.dialects", "detect"),
    "DIALECTS": ("stp.lang.frontends.dialects", "DIALECTS"),
}

if TYPE_CHECKING:
    from stp.diagnostics import Diagnostic, Severity, Span
    from stp.lang.frontends.dialects import DIALECTS
    from stp.lang.frontends.dialects import detect as detect_dialect
    from stp.lang.frontends.native import parse, parse_expr
    from stp.lang.ir.jsonform import dumps, result_to_json
    from stp.lang.ir.printer import print_expr, print_module
    from stp.lang.ir.program import Program
    from stp.lang.loader import CompileResult, compile_file, compile_text, parse_source
    from stp.lang.render import render, render_all
    from stp.lang.typecheck.check import check_modules, lower_module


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
