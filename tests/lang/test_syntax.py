"""The shared lark helper: parser table cache and lark errors in words."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.lang.frontends import _syntax
from stp.lang.frontends.native import parse


@pytest.fixture
def fresh(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_syntax, "_PARSERS", {})


def test_tables_are_cached_by_content(fresh: None, tmp_path: Path,
                                      monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STP_CACHE_DIR", str(tmp_path / "cache"))
    assert parse("const A = 1", "t.stp")[1] == []
    files = list((tmp_path / "cache").glob("stp-start-*.lark-cache"))
    assert len(files) == 1
    monkeypatch.setattr(_syntax, "_PARSERS", {})
    assert parse("const A = 2", "t.stp")[1] == []  # loaded from the cache


def test_unwritable_cache_dir_is_ignored(fresh: None, tmp_path: Path,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("STP_CACHE_DIR", str(blocker / "cache"))
    m, diags = parse("const A = 1", "t.stp")
    assert diags == [] and len(m.items) == 1


def test_corrupt_cache_is_ignored(fresh: None, tmp_path: Path,
                                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STP_CACHE_DIR", str(tmp_path))
    parse("const A = 1", "t.stp")
    (cache,) = tmp_path.glob("*.lark-cache")
    cache.write_bytes(b"garbage\n\x00\x01")
    monkeypatch.setattr(_syntax, "_PARSERS", {})
    m, diags = parse("const A = 1", "t.stp")
    assert diags == [] and len(m.items) == 1


def test_describe_terminal_uses_words() -> None:
    p = _syntax.get_parser("stp")
    assert _syntax.describe_terminal(p, "NUMBER") == "a number"
    assert _syntax.describe_terminal(p, "LPAR") == "`(`"
    assert _syntax.describe_terminal(p, "$END") == "end of file"
    assert _syntax.describe_terminal(p, "CMPOP", {"CMPOP": "a comparison"}) == "a comparison"


def test_syntax_problem_and_recursion_become_diagnostics() -> None:
    def build(tree: object) -> None:
        raise _syntax.SyntaxProblem("bad thing", None)

    value, diags = _syntax.parse_text("stp", "const A = 1", "t.stp", build)
    assert value is None and [(d.code, d.message) for d in diags] == [("E014", "bad thing")]

    def deep(tree: object) -> None:
        raise RecursionError

    value, diags = _syntax.parse_text("stp", "const A = 1", "t.stp", deep)
    assert value is None and diags[0].code == "E013"
