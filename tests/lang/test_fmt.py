"""``stp fmt``: canonical rewrite, ``--check``, comments kept, exit codes."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.cli import main
from stp.lang.cli_fmt import format_text
from stp.lang.frontends.native import parse

MESSY = """# The header of the file.

import   "msl"
# about the play
play  P{pre ourBall&&ballZone1 ; inv ourBall  # keep the ball
 role 0 keeper :Goalkeeper{pin 1}
 role 1 main : AttackerMain
}
const A=1
const B = 0.50
# trailing words
"""

CANONICAL = """# The header of the file.

import "msl"

# about the play
# keep the ball
play P {
  pre ourBall && ballZone1
  inv ourBall
  robots 1..2
  role 0 keeper: Goalkeeper { pin 1 }
  role 1 main: AttackerMain
}

const A = 1
const B = 0.5

# trailing words
"""


def test_format_text_is_canonical_and_idempotent() -> None:
    out, diags = format_text(MESSY, "m.stp")
    assert diags == []
    assert out == CANONICAL
    assert format_text(CANONICAL, "m.stp") == (CANONICAL, [])
    assert parse(out, "m.stp")[0] == parse(MESSY, "m.stp")[0]


def test_fmt_rewrites_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "m.stp"
    f.write_text(MESSY, encoding="utf-8")
    assert main(["fmt", str(f)]) == 0
    assert f.read_text(encoding="utf-8") == CANONICAL
    assert "reformatted" in capsys.readouterr().out
    assert main(["fmt", str(f)]) == 0
    assert capsys.readouterr().out == ""


def test_check_reports_without_writing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    messy, clean = tmp_path / "a.stp", tmp_path / "b.stp"
    messy.write_text(MESSY, encoding="utf-8")
    clean.write_text(CANONICAL, encoding="utf-8")
    assert main(["fmt", "--check", str(messy), str(clean)]) == 1
    out = capsys.readouterr()
    assert f"would reformat {messy}" in out.out and str(clean) not in out.out
    assert "1 file would be reformatted" in out.err
    assert messy.read_text(encoding="utf-8") == MESSY
    assert main(["fmt", "--check", str(clean)]) == 0


def test_syntax_errors_exit_1_with_location(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bad.stp"
    f.write_text("play P {\n  pre &&\n}\n", encoding="utf-8")
    assert main(["fmt", str(f)]) == 1
    err = capsys.readouterr().err
    assert "error[E010]: expected an expression, found `&&`" in err
    assert f"{f}:2:7" in err
    assert f.read_text(encoding="utf-8") == "play P {\n  pre &&\n}\n"


def test_unreadable_and_foreign_files_exit_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fmt", str(tmp_path / "missing.stp")]) == 1
    assert "E002" in capsys.readouterr().err
    binary = tmp_path / "bin.stp"
    binary.write_bytes(b"play \xff\xfe")
    assert main(["fmt", str(binary)]) == 1
    assert "E001" in capsys.readouterr().err
    legacy = tmp_path / "t.tu"
    legacy.write_text("P\nPRECOND ourBall\n", encoding="utf-8")
    assert main(["fmt", str(legacy)]) == 1
    assert "stp compile" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["fmt"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["fmt", "--frobnicate", "x.stp"])
    assert exc.value.code == 2
    capsys.readouterr()


def test_crlf_and_lone_carriage_returns() -> None:
    out, diags = format_text("# head\r\n\r\nconst A = 1  # one\r\n", "c.stp")
    assert diags == [] and out == "# head\n\n# one\nconst A = 1\n"
    out, diags = format_text("# a\rconst X = 1\nconst Y = 2 # b\r\n", "c.stp")
    assert diags == [] and out == "# a const X = 1\n# b\nconst Y = 2\n"


@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.text(alphabet=st.sampled_from(list("const A=1#\r\n\t play P{pre x}'\"\\.(),;-!&|ab\x0c")),
               max_size=80))
def test_format_text_never_raises(text: str) -> None:
    out, diags = format_text(text, "fuzz.stp")
    if out is not None:
        assert format_text(out, "fuzz.stp") == (out, [])


def test_fmt_writes_through_a_symlink(tmp_path: Path) -> None:
    target = tmp_path / "real.stp"
    target.write_text(MESSY, encoding="utf-8")
    link = tmp_path / "link.stp"
    link.symlink_to(target)
    assert main(["fmt", str(link)]) == 0
    assert link.is_symlink() and target.read_text(encoding="utf-8") == CANONICAL


def test_fmt_stdin_to_stdout(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    import io
    import sys

    class _In:
        buffer = io.BytesIO(MESSY.encode("utf-8"))

    out = io.BytesIO()

    class _Out:
        buffer = out

        @staticmethod
        def flush() -> None:
            pass

    monkeypatch.setattr(sys, "stdin", _In)
    monkeypatch.setattr(sys, "stdout", _Out)
    assert main(["fmt", "-"]) == 0
    assert out.getvalue().decode("utf-8") == CANONICAL


def test_fmt_recurses_into_folders(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "a" / "b").mkdir(parents=True)
    (tmp_path / ".hidden").mkdir()
    files = [tmp_path / "top.stp", tmp_path / "a" / "b" / "deep.stp"]
    for f in files:
        f.write_text(MESSY, encoding="utf-8")
    (tmp_path / "a" / "table.tu").write_text("not native", encoding="utf-8")
    (tmp_path / ".hidden" / "skip.stp").write_text(MESSY, encoding="utf-8")
    assert main(["fmt", str(tmp_path)]) == 0
    assert all(f.read_text(encoding="utf-8") == CANONICAL for f in files)
    assert (tmp_path / ".hidden" / "skip.stp").read_text(encoding="utf-8") == MESSY


def test_fmt_keeps_bom_and_crlf(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "win.stp"
    f.write_bytes(b"\xef\xbb\xbf" + MESSY.replace("\n", "\r\n").encode("utf-8"))
    assert main(["fmt", str(f)]) == 0
    assert f.read_bytes() == b"\xef\xbb\xbf" + CANONICAL.replace("\n", "\r\n").encode("utf-8")
    assert main(["fmt", "--check", str(f)]) == 0  # now canonical, endings and BOM included


def test_fmt_says_when_it_changes_line_endings(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "mac.stp"
    f.write_bytes(CANONICAL.replace("\n", "\r").encode("utf-8"))
    assert main(["fmt", str(f)]) == 0
    assert "lone carriage returns (CR line endings) were changed to LF" in capsys.readouterr().out
    assert f.read_text(encoding="utf-8") == CANONICAL
