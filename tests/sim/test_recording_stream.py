"""The streaming loader (issue 11, point 12): `stp replay --info` and a PNG at one
time read a recording one frame at a time, in bounded memory; a recording too long
to load whole gives a clean message."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from stp.errors import RecordingError
from stp.sim.recording import load_recording, save_recording, scan_recording
from tests._cli import run_stp as _stp
from tests.sim._big_recording import write_big_recording
from tests.sim._recording_fixtures import make_events, make_frames, make_header

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def rec_path(tmp_path: Path) -> Iterator[Path]:
    p = tmp_path / "r.rec"
    save_recording(p, make_header(), make_frames(120), make_events(), outcome="goal",
                   outcome_time_s=4.0)
    yield p


def test_scan_agrees_with_the_whole_load(rec_path: Path) -> None:
    whole = load_recording(rec_path)
    for t in (None, -1.0, 0.0, 0.07, 2.5, 5.95, 1e9):
        s = scan_recording(rec_path, time_s=t)
        assert s.frames == len(whole.frames) and s.events == len(whole.events)
        assert s.first_t_s == whole.frames[0].t_s and s.last_t_s == whole.frames[-1].t_s
        want = whole.frames[-1] if t is None else whole.frame_at(t)
        assert s.frame == want, t
        assert (s.outcome, s.outcome_time_s, s.outcome_known, s.complete) == (
            whole.outcome, whole.outcome_time_s, whole.outcome_known, whole.complete)
    kinds: dict[str, int] = {}
    for e in whole.events:
        kinds[e.kind] = kinds.get(e.kind, 0) + 1
    assert dict(scan_recording(rec_path).event_counts) == kinds


def test_scan_reports_the_same_errors(tmp_path: Path, rec_path: Path) -> None:
    import gzip

    lines = gzip.decompress(rec_path.read_bytes()).splitlines(keepends=True)
    bad = tmp_path / "bad.rec"
    forged = list(lines)
    forged[30] = forged[30].replace(b'"ours":[[1,', b'"ours":[[9,')
    bad.write_bytes(gzip.compress(b"".join(forged)))
    with pytest.raises(RecordingError, match=r"bad\.rec: line 31: 'ours' robot id 9"):
        scan_recording(bad)
    cut = tmp_path / "cut.rec"
    cut.write_bytes(gzip.compress(b"".join(lines[:50])))
    with pytest.raises(RecordingError, match="truncated"):
        scan_recording(cut)
    s = scan_recording(cut, allow_truncated=True)
    assert not s.complete and not s.outcome_known and s.frames > 0


def test_info_and_png_do_not_load_the_whole_file(rec_path: Path, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str],
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    import stp.sim.recording

    def no_whole_load(*_a: object, **_k: object) -> None:
        raise AssertionError("--info / --png must stream the recording")

    monkeypatch.setattr(stp.sim.recording, "load_recording", no_whole_load)
    png = tmp_path / "x.png"
    code, out, err = _stp(capsys, "replay", str(rec_path), "--info", "--png", str(png),
                          "--time", "2.5")
    assert code == 0, err
    assert "120 frames, 0.00 to 5.95 s" in out and "outcome: goal at t = 4.00 s" in out
    assert "wrote" in out and "(t = 2.50 s)" in out and png.read_bytes()[:4] == b"\x89PNG"


def test_too_many_frames_for_a_page_is_a_clean_error(rec_path: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str],
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(RecordingError, match="more than 50 frames"):
        load_recording(rec_path, max_frames=50)
    monkeypatch.setattr("stp.sim.cli_sim.MAX_HTML_FRAMES", 50)
    code, _, err = _stp(capsys, "replay", str(rec_path), "--html", str(tmp_path / "x.html"))
    assert code == 1 and "more than 50 frames" in err and "--info" in err
    assert "Traceback" not in err and not (tmp_path / "x.html").exists()


def test_running_out_of_memory_is_a_clean_error(rec_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    import stp.sim._recording_load as loader

    def exhausted(*_a: object) -> None:
        raise MemoryError

    monkeypatch.setattr(loader, "_parse_frame", exhausted)
    with pytest.raises(RecordingError, match="too large to load whole"):
        load_recording(rec_path)
    code, _, err = _stp(capsys, "replay", str(rec_path), "--info")
    assert code == 1 and "out of memory" in err and "Traceback" not in err


def test_replay_checks_its_outputs_before_reading(rec_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _stp(capsys, "replay", str(rec_path), "--png", "x.jpg")
    assert code == 1 and "x.jpg: cannot write the snapshot" in err and "`.png`" in err
    code, _, err = _stp(capsys, "replay", str(rec_path), "--html", "no/such/x.html")
    assert code == 1 and "no/such/x.html: cannot write the replay page" in err


# The child's own peak: VmHWM of /proc/self/status belongs to the process image
# after exec. (ru_maxrss does not: Linux carries the parent's high-water mark across
# the fork and exec, so a pytest process grown to 400 MB by earlier slow tests made
# this child look as large.)
_PEAK = """
import resource, sys
from stp.cli import main
rc = main(sys.argv[1:])
try:
    with open("/proc/self/status") as f:
        kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
except (OSError, StopIteration):
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print("PEAK_KB", kb, file=sys.stderr)
sys.exit(rc)
"""


@pytest.mark.slow
def test_info_and_png_of_a_long_recording_in_bounded_memory(tmp_path: Path) -> None:
    # 400,000 frames (2.2 simulated hours at 50 frames/s). Loaded whole they take
    # over 1 GB of memory (about 3 KB a frame); streamed, the process stays near
    # its start-up size (matplotlib and numpy included)
    big = tmp_path / "big.rec"
    n = write_big_recording(big, 400_000)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run(
        [sys.executable, "-c", _PEAK, "replay", str(big), "--info", "--png",
         str(tmp_path / "x.png"), "--time", "5000"],
        capture_output=True, text=True, env=env, timeout=1800, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert f"{n} frames, 0.00 to {(n - 1) * 0.02:.2f} s" in proc.stdout
    assert "(t = 5000.00 s)" in proc.stdout
    peak_mb = int(proc.stderr.split("PEAK_KB")[1].split()[0]) / 1024
    assert peak_mb < 300, f"peak resident memory {peak_mb:.0f} MB"
