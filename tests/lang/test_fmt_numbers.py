"""``stp fmt`` never writes numbers that would not compile again; E124's wording."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.cli import main
from stp.lang.cli_fmt import format_text
from stp.lang.loader import compile_text


@pytest.mark.parametrize("literal", ["1e-300", "1e-80", "1e90",
                                     "1." + "0" * 90 + "1"])
def test_fmt_refuses_numbers_that_would_not_compile(literal: str, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    text = f"const A   = {literal}\n"
    out, diags = format_text(text, "a.stp")
    assert out is None
    assert [d.code for d in diags] == ["E015"]
    assert diags[0].span is not None and (diags[0].span.line, diags[0].span.column) == (1, 13)
    f = tmp_path / "a.stp"
    f.write_text(text)
    assert main(["fmt", str(f)]) == 1
    assert f.read_text() == text
    assert "E015" in capsys.readouterr().err


def test_fmt_keeps_small_exact_numbers() -> None:
    out, diags = format_text("const A = 1e-30\nconst B = 0.5e3\n", "a.stp")
    assert diags == []
    assert out is not None and "const B = 500" in out
    assert compile_text(out, "a.stp", use_cache=False).ok


@pytest.mark.parametrize(("literal", "words"), [
    ("1e-300", "is too small to keep exactly"),
    ("1e90", "is too large to keep exactly"),
    ("1." + "0" * 90 + "1", "has too many digits to keep exactly"),
])
def test_e124_says_what_is_wrong(literal: str, words: str) -> None:
    result = compile_text(f"const A = {literal}\n", "a.stp", use_cache=False)
    [d] = result.diagnostics
    assert d.code == "E124" and words in d.message
