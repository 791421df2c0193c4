"""The run's outcome in recordings (format version 2, version 1 still read), in
`stp replay --info` and the replay page's banner; snapshot times past the end or
negative; the summary's wall-clock and CPU real-time factors."""

from __future__ import annotations

import gzip
import json
import re
from pathlib import Path

import pytest

from stp.errors import RecordingError
from stp.sim.recording import FORMAT_VERSION, Recording, load_recording, save_recording
from stp.sim.replay_html import replay_data, write_replay_html
from tests._cli import run_stp as _stp
from tests.sim._chromium import chromium_path, dump_dom
from tests.sim._recording_fixtures import make_events, make_frames, make_header


def _lines(p: Path) -> list[dict[str, object]]:
    return [json.loads(ln) for ln in gzip.decompress(p.read_bytes()).decode().splitlines()]


def _rewrite(p: Path, lines: list[dict[str, object]]) -> None:
    p.write_bytes(gzip.compress(("\n".join(json.dumps(o) for o in lines) + "\n").encode()))


@pytest.fixture
def rec_path(tmp_path: Path) -> Path:
    p = tmp_path / "o.rec"
    save_recording(p, make_header(), make_frames(40), make_events()[:2], outcome="goal",
                   outcome_time_s=1.5)
    return p


# ------------------------------------------------------------------ format


def test_outcome_round_trips_in_the_end_line(rec_path: Path) -> None:
    assert FORMAT_VERSION == 2
    end = _lines(rec_path)[-1]
    assert end == {"type": "end", "frames": 40, "events": 2, "outcome": "goal", "outcome_t": 1.5}
    rec = load_recording(rec_path)
    assert (rec.outcome, rec.outcome_time_s, rec.outcome_known) == ("goal", 1.5, True)


def test_no_outcome_is_null(tmp_path: Path) -> None:
    p = tmp_path / "n.rec"
    save_recording(p, make_header(), make_frames(3))
    rec = load_recording(p)
    assert rec.outcome is None and rec.outcome_time_s is None and rec.outcome_known


def test_version_1_file_without_outcome_still_loads(rec_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    lines = _lines(rec_path)
    lines[0]["version"] = 1
    for k in ("outcome", "outcome_t"):
        del lines[-1][k]
    _rewrite(rec_path, lines)
    rec = load_recording(rec_path)
    assert rec.header.version == 1 and rec.complete and len(rec.frames) == 40
    assert rec.outcome is None and not rec.outcome_known
    code, out, _ = _stp(capsys, "replay", str(rec_path), "--info")
    assert code == 0 and "outcome: unknown (a version-1 file does not record it)" in out


@pytest.mark.parametrize("end, message", [
    ({"outcome": "goal", "outcome_t": None}, "both be null or both be given"),
    ({"outcome": 3, "outcome_t": 1.0}, "end outcome must be a string"),
    ({"outcome": "goal", "outcome_t": "late"}, "end outcome_t must be a number"),
    ({}, "lacks the run's outcome"),
])
def test_bad_outcome_in_a_version_2_file(rec_path: Path, end: dict[str, object], message: str) -> None:
    lines = _lines(rec_path)
    lines[-1] = {"type": "end", "frames": 40, "events": 2, **end}
    _rewrite(rec_path, lines)
    with pytest.raises(RecordingError, match=re.escape(message)) as e:
        load_recording(rec_path)
    assert f"line {len(lines)}" in str(e.value)


def test_truncated_file_has_an_unknown_outcome(rec_path: Path) -> None:
    lines = _lines(rec_path)[:-1]
    _rewrite(rec_path, lines)
    rec = load_recording(rec_path, allow_truncated=True)
    assert not rec.complete and not rec.outcome_known


def test_stp_sim_records_its_outcome(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--seed", "1", "--record", "a.rec", "--max-time", "40")
    assert code == 0, err
    m = re.search(r"outcome   (\w+) at t = ([\d.]+) s", out)
    assert m, out
    rec = load_recording(in_tmp / "a.rec")
    assert rec.outcome == m.group(1) and f"{rec.outcome_time_s:.2f}" == m.group(2)
    code, info, _ = _stp(capsys, "replay", "a.rec", "--info")
    assert code == 0 and f"outcome: {m.group(1)} at t = {m.group(2)} s" in info


def test_info_shows_the_outcome(rec_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _stp(capsys, "replay", str(rec_path), "--info")
    assert code == 0 and "outcome: goal at t = 1.50 s" in out


def test_page_data_carries_the_outcome(rec_path: Path) -> None:
    d = replay_data(load_recording(rec_path))
    assert d["outcome"] == {"name": "goal", "t": 1.5} and d["outcome_known"] is True


# ------------------------------------------------------------------ snapshot times


def test_png_time_past_the_end_says_what_it_drew(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--duration", "2", "--png", "x.png", "--png-time", "999",
                          "--record", "x.rec")
    assert code == 0, err
    assert "--png-time 999 is past the end of the run (t = 2.00 s)" in err and "t = 2.00 s" in err
    assert "snapshot x.png (t = 2.00 s)" in out
    code, out, err = _stp(capsys, "replay", "x.rec", "--png", "y.png", "--time", "999")
    assert code == 0 and "--time 999 is past the end of the recording (t = 2.00 s)" in err
    assert "wrote y.png (t = 2.00 s)" in out and (in_tmp / "y.png").exists()
    code, out, err = _stp(capsys, "replay", "x.rec", "--png", "z.png", "--time", "1")
    assert code == 0 and "past the end" not in err and "t = 1.00 s" in out


@pytest.mark.parametrize("argv", [
    ["sim", "--duration", "1", "--png", "x.png", "--png-time", "-3"],
    ["replay", "x.rec", "--png", "y.png", "--time", "-1"],
])
def test_negative_snapshot_times_are_refused(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                             argv: list[str]) -> None:
    save_recording(in_tmp / "x.rec", make_header(), make_frames(3))
    code, _, err = _stp(capsys, *argv)
    assert code == 2 and "non-negative" in err and "Traceback" not in err
    assert not (in_tmp / "x.png").exists() and not (in_tmp / "y.png").exists()


# ------------------------------------------------------------------ real-time factor


def test_summary_labels_wall_clock_and_cpu_time(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--duration", "1")
    assert code == 0, err
    assert re.search(r"in [\d.]+ s wall clock, [\d.]+ s CPU", out), out
    assert re.search(r"\d+x real time by the wall clock, \d+x by CPU time", out), out


# ------------------------------------------------------------------ the page's banner


@pytest.mark.browser
@pytest.mark.skipif(chromium_path() is None, reason="chromium is not installed")
def test_banner_tells_last_event_from_outcome(tmp_path: Path) -> None:
    rec = Recording(make_header(), tuple(make_frames(200)), tuple(make_events()),
                    outcome="goal", outcome_time_s=6.0)
    page = write_replay_html(rec, tmp_path / "p.html")

    def banner(t: float) -> str:
        m = re.search(r'id="banner"[^>]*>([^<]*)<', dump_dom(page, f"t={t}", budget_ms=500))
        assert m is not None
        return m.group(1)

    assert banner(2.1) == "last event: pass (ours)"
    assert banner(4.5) == ""  # events show for 1.5 s
    assert banner(6.5) == "OUTCOME: GOAL at 6.00 s"
    assert banner(9.0) == "OUTCOME: GOAL at 6.00 s"
    title = re.search(r'<header id="title">(.*?)</header>', dump_dom(page, "", budget_ms=300), re.S)
    assert title is not None and "outcome: goal at 6.00 s" in title.group(1)
