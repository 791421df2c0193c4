"""`stp replay` and `stp sim --setup` on bad files: deeply nested JSON, random
bytes, mutated recordings and set-ups. Always exit 0 or 1, never a traceback,
and an error is one line naming the file."""

from __future__ import annotations

import gzip
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.cli import main
from stp.errors import RecordingError
from stp.sim.recording import load_recording, save_recording
from tests.sim._recording_fixtures import make_events, make_frames, make_header

_FUZZ = settings(max_examples=40, deadline=None,
                 suppress_health_check=[HealthCheck.function_scoped_fixture])


def _valid_recording_text(tmp: Path) -> bytes:
    p = tmp / "valid.rec"
    save_recording(p, make_header(), make_frames(6), make_events()[:2], outcome="goal",
                   outcome_time_s=0.2)
    return gzip.decompress(p.read_bytes())


def _stp(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    _, err = capsys.readouterr()
    return code, err


def _check_outcome(code: int, err: str, path: Path, prog: str) -> None:
    assert code in (0, 1), (code, err)
    assert "Traceback" not in err
    if code == 1:
        errors = [ln for ln in err.splitlines() if ln.startswith(f"{prog}: error:")]
        assert len(errors) == 1 and str(path) in errors[0], err
        assert all(ln.startswith(f"{prog}: ") for ln in err.splitlines()), err


# ------------------------------------------------------------------ deep nesting


def test_deep_gzip_header_is_a_recording_error(tmp_path: Path) -> None:
    p = tmp_path / "deep.rec"
    p.write_bytes(gzip.compress(('{"type":"header","x":' + "[" * 100_000 + "]" * 100_000 + "}\n").encode()))
    with pytest.raises(RecordingError, match=r"deep\.rec: line 1: JSON nested too deeply"):
        load_recording(p)


def test_deep_uncompressed_line_2_is_a_recording_error(tmp_path: Path) -> None:
    header = _valid_recording_text(tmp_path).split(b"\n")[0]
    p = tmp_path / "deep2.rec"
    p.write_bytes(header + b"\n" + b"[" * 50_000 + b"]" * 50_000 + b"\n")
    with pytest.raises(RecordingError, match=r"deep2\.rec: line 2: JSON nested too deeply"):
        load_recording(p)
    # also with allow_truncated the header is kept and the damaged line dropped
    assert not load_recording(p, allow_truncated=True).complete


def test_deep_recording_through_the_cli_exits_1_without_traceback(tmp_path: Path) -> None:
    """The review's exact command, in a fresh interpreter."""
    p = tmp_path / "deep.rec"
    p.write_bytes(gzip.compress(('{"type":"header","x":' + "[" * 100_000 + "]" * 100_000 + "}\n").encode()))
    proc = subprocess.run([sys.executable, "-c", "import sys; from stp.cli import main; "
                           "sys.exit(main(sys.argv[1:]))", "replay", str(p), "--info"],
                          capture_output=True, text=True, timeout=60, check=False)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().count("\n") == 0 and "line 1" in proc.stderr and "deep.rec" in proc.stderr


# ------------------------------------------------------------------ fuzzing


@_FUZZ
@given(data=st.binary(min_size=0, max_size=600))
def test_replay_random_bytes(tmp_path: Path, capsys: pytest.CaptureFixture[str], data: bytes) -> None:
    p = tmp_path / "r.rec"
    p.write_bytes(data)
    code, err = _stp(capsys, "replay", str(p), "--info")
    _check_outcome(code, err, p, "stp replay")
    assert code == 1  # random bytes are never a recording


def _mutate(base: bytes, edits: list[tuple[int, int, bytes]]) -> bytes:
    out = bytearray(base)
    for pos, delete, insert in edits:
        k = pos % (len(out) + 1)
        out[k:k + delete] = insert
    return bytes(out)


_EDITS = st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 4),
                            st.sampled_from([b"", b"[", b"{", b"}", b"\n", b'"', b"0", b"-1e999",
                                             b"null", b"NaN", b"\x00", b"\xff", b"true", b","])),
                  min_size=1, max_size=4)


@_FUZZ
@given(edits=_EDITS, compress=st.booleans())
def test_replay_mutated_recordings(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                   edits: list[tuple[int, int, bytes]], compress: bool) -> None:
    text = _valid_recording_text(tmp_path)
    base = gzip.compress(text) if compress else text
    p = tmp_path / "m.rec"
    p.write_bytes(_mutate(base, edits))
    code, err = _stp(capsys, "replay", str(p), "--info")
    _check_outcome(code, err, p, "stp replay")
    code, err = _stp(capsys, "replay", str(p), "--info", "--allow-truncated")
    _check_outcome(code, err, p, "stp replay")


_SETUP = json.dumps({"ours": [{"id": 1, "pos": [0, -5], "heading": 1.57}],
                     "theirs": [{"id": 1, "pos": [0, 5]}],
                     "ball": {"pos": [0.5, -3.0], "vel": [0, 1]},
                     "own_policy": "idle", "opp_policy": "idle", "time_limit_s": 1}).encode()


@_FUZZ
@given(data=st.one_of(st.binary(max_size=300), _EDITS.map(lambda e: _mutate(_SETUP, e))))
def test_sim_setup_bad_files(tmp_path: Path, capsys: pytest.CaptureFixture[str], data: bytes) -> None:
    p = tmp_path / "s.json"
    p.write_bytes(data)
    code, err = _stp(capsys, "sim", "--scenario", "file", "--setup", str(p), "--duration", "0.02",
                     "--quiet")
    _check_outcome(code, err, p, "stp sim")


# ------------------------------------------------------------------ implausible numbers


def _edited(tmp: Path, edit: object) -> Path:
    lines = [json.loads(ln) for ln in _valid_recording_text(tmp).decode().splitlines()]
    edit(lines)  # type: ignore[operator]
    p = tmp / "e.rec"
    p.write_bytes(gzip.compress(("\n".join(json.dumps(o) for o in lines) + "\n").encode()))
    return p


@pytest.mark.parametrize("edit, message", [
    (lambda L: L[0]["zones"].__setitem__("z", {"disc": {"center": [0, 0], "radius": 1e300}}),
     "line 1: zone 'z' radius is 1e+300"),
    (lambda L: L[0]["field"].__setitem__("length_m", 1e12), "line 1: field length_m is"),
    (lambda L: L[1].__setitem__("ball", [1e300, 0, 0, 0]), "line 2: frame ball is 1e+300"),
    (lambda L: L[1]["ours"][0].__setitem__(1, -1e9), "line 2: 'ours' robot 1 field 1 is"),
])
def test_implausible_coordinates_are_refused(tmp_path: Path, edit: object, message: str) -> None:
    """Such values used to make the PNG renderer hang; they are corrupt anyway."""
    with pytest.raises(RecordingError, match=re.escape(message)):
        load_recording(_edited(tmp_path, edit))


def test_headings_are_not_bounded(tmp_path: Path) -> None:
    p = _edited(tmp_path, lambda L: L[1]["ours"][0].__setitem__(3, 123456.0))
    assert load_recording(p).frames[0].state.own[0].heading == 123456.0
