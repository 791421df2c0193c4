"""`stp sim` and `stp replay`: the issue's exact commands, and their errors."""

from __future__ import annotations

import gzip
import struct
from pathlib import Path

import pytest

from stp.sim.recording import load_recording
from tests._cli import run_stp as _stp


def test_issue_commands(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--scenario", "attack", "--zone", "1", "--seed", "1",
                          "--duration", "30", "--record", "x.rec", "--png", "x.png")
    assert code == 0, err
    assert "outcome" in out and "events" in out and "real time" in out and "steps     3000" in out
    rec = load_recording(in_tmp / "x.rec")
    assert rec.complete and rec.header.seed == 1 and rec.header.scenario == "attack-zone1"
    assert rec.header.own_ids == (1, 2, 3, 4) and len(rec.header.opponent_ids) == 2
    assert rec.frames[0].t_s == 0.0 and rec.frames[-1].t_s == pytest.approx(30.0)
    assert len(rec.frames) == 1501  # every 2nd step of 3000, plus the start
    assert {"ballZone1", "ballZone2"} <= set(rec.header.zones)  # + the scripted support zones
    assert rec.header.zones["ballZone1"].contains(rec.frames[0].state.ball.pos)
    png = (in_tmp / "x.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (1200, 800)

    code, out, err = _stp(capsys, "replay", "x.rec", "--html", "x.html")
    assert code == 0, err
    page = (in_tmp / "x.html").read_text()
    assert "<canvas" in page and '"scenario":"attack-zone1"' in page
    assert page.count('"kind":') == len(rec.events)


def test_attack_without_duration_ends_at_its_outcome(in_tmp: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--seed", "1", "--record", "a.rec", "--max-time", "40")
    assert code == 0, err
    rec = load_recording(in_tmp / "a.rec")
    if "stopped: outcome" in out:
        assert rec.frames[-1].t_s < 40.0
        # the run stopped on the step at which the outcome was reached
        assert f"at t = {rec.frames[-1].t_s:.2f} s" in out
    else:
        assert "stopped: cap" in out or "stopped: time limit" in out
        assert rec.frames[-1].t_s == pytest.approx(40.0)


def test_same_seed_same_recording(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for name in ("a.rec", "b.rec"):
        assert _stp(capsys, "sim", "--seed", "7", "--zone", "2", "--duration", "5",
                    "--record", name)[0] == 0
    a, b = load_recording(in_tmp / "a.rec"), load_recording(in_tmp / "b.rec")
    assert a.frames == b.frames and a.events == b.events
    assert _stp(capsys, "sim", "--seed", "8", "--zone", "2", "--duration", "5",
                "--record", "c.rec")[0] == 0
    assert load_recording(in_tmp / "c.rec").frames != a.frames


def test_html_and_png_time_from_sim(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--scenario", "5v5", "--duration", "2", "--html", "m.html",
                          "--png", "m.png", "--png-time", "1.0", "--record-every", "5")
    assert code == 0, err
    assert "snapshot m.png (t = 1.00 s)" in out
    assert (in_tmp / "m.html").stat().st_size > 10_000


@pytest.mark.parametrize(
    "argv",
    [
        ["sim", "--zone", "3"],
        ["sim", "--scenario", "5v5", "--zone", "2"],
        ["sim", "--duration", "-1"],
        ["sim", "--duration", "soon"],
        ["sim", "--seed", "x"],
        ["sim", "--scenario", "chess"],
        ["sim", "--scenario", "file"],
        ["sim", "--setup", "s.json", "--scenario", "attack"],
        ["sim", "--confirm"],
        ["sim", "--playbook", "section5"],
        ["sim", "--allow-unverified"],
        ["sim", "--png-time", "3"],
        ["sim", "--record-every", "0"],
        ["replay", "x.rec"],
    ],
)
def test_bad_options_exit_2(in_tmp: Path, capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    code, out, err = _stp(capsys, *argv)
    assert code == 2 and "error" in err and "Traceback" not in err


def test_unwritable_output_exits_1(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _stp(capsys, "sim", "--duration", "1", "--record", "no/such/dir/x.rec")
    assert code == 1 and "does not exist" in err


def test_bad_setup_file_exits_1(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("stp.sim.setup_file", reason="set-up files (stp.sim.setup_file) not there yet")
    (in_tmp / "s.json").write_text('{"ball": [0, "far"]}')
    code, _, err = _stp(capsys, "sim", "--scenario", "file", "--setup", "s.json", "--duration", "1")
    assert code == 1 and "s.json" in err and "Traceback" not in err
    code, _, err = _stp(capsys, "sim", "--scenario", "file", "--setup", "missing.json")
    assert code == 1 and "missing.json" in err


def test_playbook_with_errors_exits_1(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (in_tmp / "bad.stp").write_text("this is not {{ a playbook\n")
    code, out, err = _stp(capsys, "sim", "bad.stp", "--duration", "1", "--record", "x.rec")
    assert code == 1 and "bad.stp:1:1" in err and "not running" in err
    assert not (in_tmp / "x.rec").exists()


_MINIMAL_PLAYBOOK = """\
state ourBall: bool
tactic Wait {
  state waiting { after 1 -> done }
  success state done
}
play JustWait {
  pre ourBall
  role 0 main { tactics Wait; target {0, 0} }
}
"""


def test_valid_playbook_runs_its_agents(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (in_tmp / "mini.stp").write_text(_MINIMAL_PLAYBOOK)
    code, out, err = _stp(capsys, "sim", "mini.stp", "--duration", "1", "--record", "x.rec")
    assert code == 0, err
    assert "compiled: 1 play (JustWait); running `mini`" in err
    assert "behaviour agents (playbook `mini` of mini.stp)" in out
    rec = load_recording(in_tmp / "x.rec")
    meta = rec.header.meta
    assert meta["playbook_ran"] is True and meta["playbook"] == "mini.stp"
    assert meta["playbook_name"] == "mini" and meta["verified"] is True


def test_replay_of_a_foreign_file_exits_1(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (in_tmp / "x.rec").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(64))
    code, _, err = _stp(capsys, "replay", "x.rec", "--html", "x.html")
    assert code == 1 and "x.rec" in err and "PNG" in err and not (in_tmp / "x.html").exists()
    (in_tmp / "t.rec").write_bytes(gzip.compress(b'{"type":"header"'))
    code, _, err = _stp(capsys, "replay", "t.rec", "--html", "x.html")
    assert code == 1 and "t.rec" in err


def test_replay_png_and_info(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _stp(capsys, "sim", "--duration", "3", "--record", "r.rec")[0] == 0
    code, out, err = _stp(capsys, "replay", "r.rec", "--png", "r.png", "--time", "1.5", "--info")
    assert code == 0, err
    assert "scenario attack-zone1" in out and "wrote r.png (t = 1.50 s)" in out
    assert (in_tmp / "r.png").read_bytes()[:4] == b"\x89PNG"


def test_good_setup_file_runs(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("stp.sim.setup_file", reason="set-up files (stp.sim.setup_file) not there yet")
    (in_tmp / "s.json").write_text(
        '{"name": "drill", "ball": {"pos": [1.0, -2.0]},'
        ' "ours": [{"id": 1, "pos": [0, -10.5], "heading": 1.5708}, {"id": 5, "pos": [1, -4]}],'
        ' "theirs": [{"id": 3, "pos": [0, 3]}]}'
    )
    code, out, err = _stp(capsys, "sim", "--scenario", "file", "--setup", "s.json",
                          "--duration", "2", "--record", "s.rec")
    assert code == 0, err
    rec = load_recording(in_tmp / "s.rec")
    assert rec.header.own_ids == (1, 5) and rec.header.opponent_ids == (3,)
    assert rec.frames[0].state.ball.pos == (1.0, -2.0)
    assert rec.frames[-1].t_s == pytest.approx(2.0)


def test_replay_truncated_recording(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _stp(capsys, "sim", "--duration", "2", "--record", "r.rec")[0] == 0
    lines = gzip.decompress((in_tmp / "r.rec").read_bytes()).splitlines(keepends=True)
    (in_tmp / "cut.rec").write_bytes(gzip.compress(b"".join(lines[: len(lines) // 2])))
    code, _, err = _stp(capsys, "replay", "cut.rec", "--html", "c.html")
    assert code == 1 and "truncated" in err and "cut.rec" in err
    code, out, err = _stp(capsys, "replay", "cut.rec", "--html", "c.html", "--allow-truncated")
    assert code == 0 and "incomplete" in err and (in_tmp / "c.html").exists()
