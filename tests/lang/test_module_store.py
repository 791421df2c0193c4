"""Compilations that share a :data:`~stp.lang.loader.ModuleStore` (``stp lint`` gives
one to every file of a run) parse a shared import once, and compile exactly as they
would alone: same modules, same diagnostics, the import's own diagnostics included."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from stp.lang import loader
from stp.lang.loader import ModuleStore, compile_file

SHARED = """import "msl"
const LIMIT = 3
pred far = BALL_POS.y > 1
"""
"""What two playbooks both import."""


def _files(tmp_path: Path) -> list[Path]:
    (tmp_path / "shared.stp").write_text(SHARED, encoding="utf-8")
    out = []
    for name in ("a", "b"):
        p = tmp_path / f"{name}.stp"
        p.write_text(f'import "shared.stp"\nconst {name.upper()} = LIMIT + 1\n'
                     f'pred {name}_far = far && n_own_active >= {name.upper()}\n',
                     encoding="utf-8")
        out.append(p)
    return out


def test_a_store_shares_the_parse_and_changes_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    a, b = _files(tmp_path)
    alone = [compile_file(a), compile_file(b)]
    parsed: list[str] = []
    real_parse = loader._Loader.parse

    def parse(self: Any, text: str, display: str, real: str | None, dialect: str) -> Any:
        parsed.append(display)
        return real_parse(self, text, display, real, dialect)

    monkeypatch.setattr(loader._Loader, "parse", parse)
    monkeypatch.setenv("STP_NO_CACHE", "1")  # every vocabulary module is parsed, once
    store: ModuleStore = {}
    first = compile_file(a, store=store)
    n_first = len(parsed)
    second = compile_file(b, store=store)
    assert parsed[n_first:] == [str(b)]  # not shared.stp, not the msl vocabulary
    assert any(d.endswith("shared.stp") for d in parsed[:n_first])
    assert any(d.startswith("stp-prelude:") for d in parsed[:n_first])
    for x, y in zip(alone, (first, second), strict=True):
        assert y.ok and x.modules == y.modules and x.sources == y.sources
        assert [(d.code, str(d.span), d.message) for d in x.diagnostics] == \
            [(d.code, str(d.span), d.message) for d in y.diagnostics]


def test_stored_diagnostics_are_repeated(tmp_path: Path) -> None:
    # a parse error in the shared import is reported by every file that imports it
    a, b = _files(tmp_path)
    (tmp_path / "shared.stp").write_text(SHARED + "const = \n", encoding="utf-8")
    store: ModuleStore = {}
    alone = [compile_file(p) for p in (a, b)]
    shared = [compile_file(p, store=store) for p in (a, b)]
    assert any(k[0].endswith("shared.stp") and v[1] for k, v in store.items())
    for x, y in zip(alone, shared, strict=True):
        assert not x.ok
        assert [(d.code, str(d.span)) for d in x.diagnostics] == \
            [(d.code, str(d.span)) for d in y.diagnostics]
        assert "E010" in [d.code for d in y.diagnostics]


def test_a_cmd02_playbook_file_is_not_stored() -> None:
    root = Path(__file__).resolve().parents[2] / "playbooks" / "cmd02" / "main.plb"
    store: ModuleStore = {}
    first = compile_file(root, store=store)
    assert first.ok
    assert not any(k[0].endswith(".plb") for k in store)
    again = compile_file(root, store=store)
    assert again.modules == first.modules and again.sources == first.sources
