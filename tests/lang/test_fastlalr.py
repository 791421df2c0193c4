"""The fast LALR driver gives lark's own trees (tokens, types, positions, spans),
and gives up on every input lark rejects."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from lark import Token, Tree
from lark.exceptions import UnexpectedInput

from stp.lang.frontends._fastlalr import Bail, FastLALR
from stp.lang.frontends._legacy import ensure_final_newline
from stp.lang.frontends._syntax import get_parser
from stp.lang.ir.printer import print_module
from stp.testing import modules

ROOT = Path(__file__).resolve().parents[2]
SEARCHED = ("playbooks", "tests/fixtures", "tests/lang/fixtures", "stp/lang/prelude")
GRAMMARS = {".stp": "stp", ".tu": "tu", ".cmd": "cmd", ".ply": "cmd02"}


def _files() -> list[Path]:
    out: list[Path] = []
    for folder in SEARCHED:
        base = ROOT / folder
        if base.is_dir():
            out.extend(p for p in sorted(base.rglob("*")) if p.suffix in GRAMMARS and p.is_file())
    return out


FILES = _files()


def _key(node: Any) -> Any:
    """Everything lark's tree says, positions included."""
    if isinstance(node, Token):
        return (node.type, str(node), node.line, node.column, node.end_line, node.end_column,
                node.start_pos, node.end_pos)
    assert isinstance(node, Tree)
    meta = node._meta
    where = None if meta is None or meta.empty else (
        meta.line, meta.column, meta.end_line, meta.end_column, meta.start_pos, meta.end_pos)
    return (str(node.data), where, tuple(_key(c) for c in node.children))


def _both(grammar: str, text: str) -> tuple[Any, Any]:
    parser = get_parser(grammar)
    try:
        ref = _key(parser.parse(text))
    except UnexpectedInput:
        ref = None
    try:
        got = _key(FastLALR(parser).parse(text))
    except Bail:
        got = None
    return ref, got


def _text(path: Path) -> str | None:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None
    return text if path.suffix == ".stp" else ensure_final_newline(text)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_same_tree_as_lark(path: Path) -> None:
    text = _text(path)
    if text is None:
        pytest.skip("not UTF-8")
    ref, got = _both(GRAMMARS[path.suffix], text)
    assert got == ref


@pytest.mark.parametrize("path", FILES[::3], ids=lambda p: str(p.relative_to(ROOT)))
def test_prefixes_rejected_like_lark(path: Path) -> None:
    text = _text(path)
    if text is None:
        pytest.skip("not UTF-8")
    for k in range(1, 12):
        ref, got = _both(GRAMMARS[path.suffix], text[: len(text) * k // 12])
        assert got == ref


@pytest.mark.parametrize("text", [
    "", "# only a comment\n", "play zonex { }", "playbook", "const X = 1e5e5",
    "tactic T { successstate s }", "tactic T { success state s }", "pred p = a->b",
    "const A = \"x\ny\"", "const A = 'a\\'b'", "const A = --1", "const A = 1 ..",
    "const A = 0.(3)\r\nconst B = 2", "role", "\x00", "const A = 1 # c\n# d",
])
def test_edge_cases_like_lark(text: str) -> None:
    ref, got = _both("stp", text)
    assert got == ref


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(modules())
def test_generated_modules_like_lark(module: Any) -> None:
    ref, got = _both("stp", print_module(module))
    assert got == ref


def test_fast_path_can_be_switched_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """``STP_NO_FAST_PARSE=1`` makes every parse go through lark's own loop (what
    ``make test``'s second language run uses); the result is the same."""
    from stp.lang.frontends import _syntax
    from stp.lang.frontends.native import parse

    text = "const A = 1\npred p = A > 0 && true\n"
    fast = parse(text, "x.stp")
    monkeypatch.setattr(_syntax, "FastLALR", None)  # any use of the fast path would fail
    monkeypatch.setattr(_syntax, "_FAST", {})
    monkeypatch.setenv("STP_NO_FAST_PARSE", "1")
    assert _syntax.fast_parse_disabled()
    assert _syntax._fast_parser("stp", "start", _syntax.get_parser("stp")) is None
    assert parse(text, "x.stp") == fast
    monkeypatch.setenv("STP_NO_FAST_PARSE", "0")
    assert not _syntax.fast_parse_disabled()
