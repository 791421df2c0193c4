"""Recording format: round trips, and clear errors for corrupt, foreign, truncated
and newer-version files."""

from __future__ import annotations

import gzip
import json
import math
import random
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stp.errors import RecordingError
from stp.sim.recording import (
    FORMAT_VERSION,
    Frame,
    RecordedEvent,
    RecordingWriter,
    load_recording,
    save_recording,
)
from stp.world import BallState, Possession, RobotState, WorldState
from tests.sim._recording_fixtures import make_events, make_frames, make_header


@pytest.fixture
def rec_path(tmp_path: Path) -> Path:
    p = tmp_path / "run.rec"
    save_recording(p, make_header(), make_frames(), make_events())
    return p


def _lines(p: Path) -> list[str]:
    return gzip.decompress(p.read_bytes()).decode().splitlines()


def _write_lines(p: Path, lines: list[str]) -> None:
    p.write_bytes(gzip.compress(("\n".join(lines) + "\n").encode()))


def _error(p: Path) -> str:
    with pytest.raises(RecordingError) as ei:
        load_recording(p)
    msg = str(ei.value)
    assert str(p) in msg, msg  # every message names the file
    return msg


def test_round_trip_is_exact(rec_path: Path) -> None:
    rec = load_recording(rec_path)
    assert rec.header == make_header()
    assert rec.frames == tuple(make_frames())
    assert rec.events == tuple(make_events())
    assert rec.complete
    assert rec.frames[70].state.own[3].active is False
    assert rec.frames[3].annotations[4]["note"] is None
    assert rec.frames[0].opponent_annotations == {7: {"role": "Defender"}}
    assert rec.header.frame_dt_s == pytest.approx(0.05)


def test_header_line_has_documented_shape(rec_path: Path) -> None:
    head = json.loads(_lines(rec_path)[0])
    assert head["type"] == "header" and head["format"] == "stp-recording"
    assert head["version"] == FORMAT_VERSION
    assert head["teams"]["ours"] == {"size": 4, "ids": [1, 2, 3, 4]}
    assert head["teams"]["theirs"] == {"size": 2, "ids": [7, 8]}
    assert head["seed"] == 42 and head["field"]["length_m"] == 22.0
    end = json.loads(_lines(rec_path)[-1])
    assert end == {"type": "end", "frames": 120, "events": 4, "outcome": None, "outcome_t": None}


def test_uncompressed_json_lines_load_too(rec_path: Path, tmp_path: Path) -> None:
    plain = tmp_path / "plain.jsonl"
    plain.write_text("\n".join(_lines(rec_path)) + "\n")
    assert load_recording(plain).frames == load_recording(rec_path).frames


def test_writer_samples_every_kth_step(tmp_path: Path) -> None:
    frames = make_frames(20)
    p = tmp_path / "s.rec"
    with RecordingWriter(p, make_header(sample_every=5)) as w:
        kept = [w.offer(step, f) for step, f in enumerate(frames)]
    assert kept.count(True) == 4
    rec = load_recording(p)
    assert [f.t_s for f in rec.frames] == [frames[i].t_s for i in (0, 5, 10, 15)]


def test_frame_at(rec_path: Path) -> None:
    rec = load_recording(rec_path)
    assert rec.frame_at(-1.0) is rec.frames[0]
    assert rec.frame_at(1.0).t_s == pytest.approx(1.0)
    assert rec.frame_at(1.02).t_s == pytest.approx(1.0)
    assert rec.frame_at(1e9) is rec.frames[-1]


def test_aborted_run_is_loadable_but_incomplete(tmp_path: Path) -> None:
    p = tmp_path / "aborted.rec"
    with pytest.raises(RuntimeError), RecordingWriter(p, make_header()) as w:
        for f in make_frames(3):
            w.write_frame(f)
        raise RuntimeError("physics exploded")
    rec = load_recording(p)
    assert not rec.complete and len(rec.frames) == 3
    assert json.loads(_lines(p)[-1])["aborted"] == "RuntimeError: physics exploded"


def test_writer_rejects_bad_values(tmp_path: Path) -> None:
    good = make_frames(1)[0]
    with RecordingWriter(tmp_path / "w.rec", make_header()) as w:
        nan_state = WorldState(0.0, BallState((math.nan, 0.0)), good.state.own, good.state.opponents)
        with pytest.raises(RecordingError, match="non-finite"):
            w.write_frame(Frame(nan_state))
        with pytest.raises(RecordingError, match="JSON scalar"):
            w.write_frame(Frame(good.state, {2: {"target": (1.0, 2.0)}}))  # type: ignore[dict-item]
        with pytest.raises(RecordingError, match="robot ids"):
            w.write_frame(Frame(WorldState(0.0, good.state.ball, good.state.own[:2], ())))
        with pytest.raises(RecordingError, match="JSON scalar"):
            w.write_event(RecordedEvent(0.0, "goal", data={"where": [1, 2]}))  # type: ignore[dict-item]


# ------------------------------------------------------------------ foreign files


def test_png_is_not_a_recording(tmp_path: Path) -> None:
    p = tmp_path / "x.rec"
    p.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(100))
    assert "PNG image" in _error(p)


def test_random_bytes_are_not_a_recording(tmp_path: Path) -> None:
    p = tmp_path / "noise.rec"
    p.write_bytes(random.Random(7).randbytes(4096).replace(b"\x1f", b"\x00"))
    assert "not a recording" in _error(p)


def test_gzip_of_random_bytes(tmp_path: Path) -> None:
    p = tmp_path / "noise.rec.gz"
    p.write_bytes(gzip.compress(random.Random(8).randbytes(2000)))
    msg = _error(p)
    assert "not a recording" in msg or "corrupt" in msg or "UTF-8" in msg


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        ('{"hello": "world"}\n', "format None"),
        ('[1, 2, 3]\n', "not a recording"),
        ('"just a string"\n', "must be an object"),
        ('{\n  "format": "stp-recording"\n}\n', "first line is not JSON"),
        ('{"type": "header", "format": "other-tool", "version": 1}\n', "'other-tool'"),
        ("", "empty"),
    ],
)
def test_json_of_another_shape(tmp_path: Path, content: str, expected: str) -> None:
    p = tmp_path / "other.json"
    p.write_text(content)
    assert expected in _error(p)


def test_missing_file_and_directory(tmp_path: Path) -> None:
    assert "cannot read" in _error(tmp_path / "nope.rec")
    assert "cannot read" in _error(tmp_path)


# ------------------------------------------------------------------ damaged files


def test_truncated_compressed_stream(rec_path: Path) -> None:
    data = rec_path.read_bytes()
    rec_path.write_bytes(data[: len(data) // 2])
    assert "truncated" in _error(rec_path)


def test_missing_end_line_is_truncation(rec_path: Path) -> None:
    _write_lines(rec_path, _lines(rec_path)[:-1])
    assert "truncated" in _error(rec_path)
    partial = load_recording(rec_path, allow_truncated=True)
    assert not partial.complete and len(partial.frames) == 120


def test_cut_mid_line(rec_path: Path) -> None:
    lines = _lines(rec_path)
    rec_path.write_bytes(gzip.compress(("\n".join(lines[:50]) + "\n" + lines[50][:30]).encode()))
    assert "not valid JSON" in _error(rec_path)
    partial = load_recording(rec_path, allow_truncated=True)
    assert len(partial.frames) == 49 and not partial.complete


def test_corrupt_compressed_bytes(rec_path: Path) -> None:
    data = bytearray(rec_path.read_bytes())
    for i in range(len(data) // 3, len(data) // 3 + 40):
        data[i] ^= 0x5A
    rec_path.write_bytes(bytes(data))
    msg = _error(rec_path)
    assert any(w in msg for w in ("corrupt", "truncated", "not valid JSON", "UTF-8")), msg


def test_newer_version(rec_path: Path) -> None:
    lines = _lines(rec_path)
    head = json.loads(lines[0])
    head["version"] = FORMAT_VERSION + 1
    _write_lines(rec_path, [json.dumps(head), *lines[1:]])
    msg = _error(rec_path)
    assert "newer" in msg and f"version {FORMAT_VERSION + 1}" in msg and "line 1" in msg


def _edit_frame(p: Path, idx: int, edit: object) -> None:
    lines = _lines(p)
    obj = json.loads(lines[idx])
    edit(obj)  # type: ignore[operator]
    lines[idx] = json.dumps(obj)
    _write_lines(p, lines)


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (lambda o: o.__setitem__("possession", "maybe"), "unknown possession 'maybe'"),
        (lambda o: o["ours"][1].__setitem__(0, 99), "robot id 99"),
        (lambda o: o["ours"].pop(), "must have 4 items"),
        (lambda o: o["ball"].__setitem__(0, "far"), "must be a number"),
        (lambda o: o["ours"][0].__setitem__(7, 1), "must be true or false"),
        (lambda o: o["ann"]["ours"].__setitem__("9", {}), "robot 9 is not in the team"),
        (lambda o: o["ann"]["ours"]["2"].__setitem__("pos", [1, 2]), "JSON scalar"),
        (lambda o: o.__setitem__("type", "blob"), "unknown line type 'blob'"),
    ],
)
def test_bad_frame_contents(rec_path: Path, edit: object, expected: str) -> None:
    _edit_frame(rec_path, 5, edit)
    msg = _error(rec_path)
    assert expected in msg and "line 6:" in msg, msg


def test_time_going_back(rec_path: Path) -> None:
    _edit_frame(rec_path, 5, lambda o: o.__setitem__("t", 99.0))
    msg = _error(rec_path)
    assert "frame time 0.25 goes back (previous 99.0)" in msg and "line 7:" in msg, msg


def test_nan_in_file_is_rejected(rec_path: Path) -> None:
    lines = _lines(rec_path)
    lines[3] = lines[3].replace('"t":0.1', '"t":NaN', 1)
    _write_lines(rec_path, lines)
    assert "non-finite" in _error(rec_path)


def test_end_count_mismatch(rec_path: Path) -> None:
    lines = _lines(rec_path)
    del lines[10]
    _write_lines(rec_path, lines)
    assert "end line counts 120 frames but the file holds 119" in _error(rec_path)


def test_bad_header_team(rec_path: Path) -> None:
    _edit_frame(rec_path, 0, lambda o: o["teams"]["ours"].__setitem__("size", 3))
    assert "size 3 but 4 ids" in _error(rec_path)


# ------------------------------------------------------------------ property

_coord = st.floats(-20, 20, allow_nan=False, allow_infinity=False)


@settings(max_examples=25, deadline=None)
@given(
    xs=st.lists(st.tuples(_coord, _coord, _coord), min_size=1, max_size=4),
    ann=st.dictionaries(st.text(min_size=1, max_size=8),
                        st.one_of(st.none(), st.booleans(), st.integers(-10**9, 10**9),
                                  _coord, st.text(max_size=20)), max_size=5),
)
def test_round_trip_property(tmp_path_factory: pytest.TempPathFactory,
                             xs: list[tuple[float, float, float]],
                             ann: dict[str, object]) -> None:
    own = tuple(RobotState(i, (x, y), h, vel=(y, x)) for i, (x, y, h) in enumerate(xs))
    state = WorldState(0.5, BallState(xs[0][:2], xs[-1][:2]), own, (), Possession.THEIRS)
    frame = Frame(state, {0: ann})  # type: ignore[dict-item]
    header = make_header(own_ids=tuple(range(len(xs))), opponent_ids=())
    p = tmp_path_factory.mktemp("prop") / "p.rec"
    save_recording(p, header, [frame])
    assert load_recording(p).frames == (frame,)
