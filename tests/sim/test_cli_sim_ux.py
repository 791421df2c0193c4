"""`stp sim` as a user meets it (issue 11, points 11 to 15 and 19): outputs checked
before the run, one wording for write errors, the progress bar, the duration limit,
--quiet, the time limits and clamping notes, the snapshot's extension, the speed
line."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from stp.cli import main
from stp.sim.recording import load_recording
from tests._cli import run_stp as _stp

# ----------------------------------------------------------------------------- outputs


@pytest.mark.parametrize("opt,what", [("--png", "snapshot"), ("--record", "recording"),
                                      ("--html", "replay page")])
def test_an_unwritable_output_fails_before_the_run(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                                   monkeypatch: pytest.MonkeyPatch, opt: str,
                                                   what: str) -> None:
    # /sys refuses new files even to root (the tests may run as root, where a
    # read-only mode bit would not stop the write); a run that started would fail
    # this test through the patched runner
    if not Path("/sys").is_dir():
        pytest.skip("needs Linux's /sys")
    import stp.sim.runner

    def no_run(*_a: object, **_k: object) -> None:
        raise AssertionError("the run started before the outputs were checked")

    monkeypatch.setattr(stp.sim.runner, "run_simulation", no_run)
    name = "/sys/stp-test.png" if opt == "--png" else "/sys/stp-test.out"
    code, out, err = _stp(capsys, "sim", "--duration", "200", opt, name)
    assert code == 1 and out == ""
    assert f"stp sim: error: {name}: cannot write the {what}: Permission denied" in err


def test_write_errors_share_one_wording(tmp_path: Path) -> None:
    from stp.sim.recording import Recording, RecordingWriter
    from stp.sim.render import render_frame_png
    from stp.sim.replay_html import write_replay_html
    from tests.sim._recording_fixtures import make_frames, make_header

    missing = tmp_path / "no" / "such"
    rec = Recording(make_header(), tuple(make_frames(5)), ())
    with pytest.raises(Exception, match=r"^.*/no/such/x\.rec: cannot write the recording: "):
        RecordingWriter(missing / "x.rec", make_header())
    with pytest.raises(Exception, match=r"^.*/no/such/x\.png: cannot write the snapshot: "):
        render_frame_png(rec.frames[0], missing / "x.png")
    with pytest.raises(Exception, match=r"^.*/no/such/x\.html: cannot write the replay page: "):
        write_replay_html(rec, missing / "x.html")


@pytest.mark.parametrize("name", ["x.jpg", "x.PNG.svg", "snapshot"])
def test_png_with_another_extension_is_refused(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                               name: str) -> None:
    code, out, err = _stp(capsys, "sim", "--duration", "1", "--png", name)
    assert code == 1 and "must end in `.png`" in err and f"{name}: cannot write the snapshot" in err
    assert not (in_tmp / name).exists()


def test_png_extension_any_case_is_accepted(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--duration", "1", "--png", "x.PNG")
    assert code == 0, err
    assert (in_tmp / "x.PNG").read_bytes()[:4] == b"\x89PNG"


def test_render_refuses_another_extension(tmp_path: Path) -> None:
    from stp.errors import RecordingError
    from stp.sim.render import render_frame_png
    from tests.sim._recording_fixtures import make_frames

    with pytest.raises(RecordingError, match="must end in `.png`"):
        render_frame_png(make_frames(1)[0], tmp_path / "x.jpg")
    assert not (tmp_path / "x.jpg").exists()


def test_two_outputs_on_one_file_are_refused(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _stp(capsys, "sim", "--duration", "1", "--record", "a.png", "--png", "a.png")
    assert code == 1 and "same file" in err


def test_the_output_check_leaves_no_file(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a failure after the check (a bad set-up file) must not leave an empty output behind
    (in_tmp / "s.json").write_text("{}")
    code, _, err = _stp(capsys, "sim", "--scenario", "file", "--setup", "s.json",
                        "--record", "x.rec", "--png", "x.png")
    assert code == 1
    assert not (in_tmp / "x.rec").exists() and not (in_tmp / "x.png").exists()


# ----------------------------------------------------------------------------- long runs


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_with_time_left_on_a_terminal(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    from stp.sim.cli_sim import _ProgressBar

    term = _Terminal()
    monkeypatch.setattr("sys.stderr", term)
    monkeypatch.setattr(_ProgressBar, "MIN_INTERVAL_S", 0.0)  # draw every update
    assert main(["sim", "--duration", "20"]) == 0
    shown = term.getvalue()
    assert "stp sim: simulated" in shown and "left" in shown and "/20 s" in shown
    assert "real time" in shown  # the speed so far, after the first update


def test_no_progress_when_not_a_terminal(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--duration", "20")
    assert code == 0 and err == "" and "scenario" in out


def test_quiet_prints_nothing_even_on_a_terminal(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    term = _Terminal()
    monkeypatch.setattr("sys.stderr", term)
    assert main(["sim", "--duration", "20", "--quiet", "--record", "q.rec"]) == 0
    assert term.getvalue() == "" and capsys.readouterr().out == ""
    assert load_recording(in_tmp / "q.rec").complete


_WARNED = """\
state ourBall: bool
tactic Wait {
  state waiting { after 1 -> done }
  success state done
}
play JustWait {
  pre ourBall
  robots 0..1
  role 0 main { tactics Wait; target {0, 0} }
}
"""


def test_quiet_hides_compile_warnings_but_not_errors(in_tmp: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    (in_tmp / "w.stp").write_text(_WARNED)
    code, _, err = _stp(capsys, "sim", "w.stp", "--duration", "1")
    assert code == 0 and "warning[W105]" in err  # the warning exists without --quiet
    code, out, err = _stp(capsys, "sim", "w.stp", "--duration", "1", "--quiet")
    assert code == 0 and out == "" and err == ""
    (in_tmp / "bad.stp").write_text("this is not {{ a playbook\n")
    code, _, err = _stp(capsys, "sim", "bad.stp", "--duration", "1", "--quiet")
    assert code == 1 and "bad.stp:1:1" in err


@pytest.mark.parametrize("opt", ["--duration", "--max-time"])
def test_durations_over_the_limit_need_force(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                             opt: str) -> None:
    from stp.sim.cli_sim import MAX_DURATION_S

    code, out, err = _stp(capsys, "sim", opt, "1e12", "--record", "big.rec")
    assert code == 2 and "over the limit of 3600 s" in err and "--force" in err
    assert not (in_tmp / "big.rec").exists()
    assert MAX_DURATION_S == 3600.0  # docs/simulator.md and the help text name this number
    code, _, err = _stp(capsys, "sim", opt, "3600.5", "--force", "--scenario", "attack")
    if opt == "--max-time":  # the attack still ends at its outcome or its 60 s limit
        assert code == 0, err


def test_html_of_too_many_frames_is_refused_before_the_run(in_tmp: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _stp(capsys, "sim", "--scenario", "5v5", "--duration", "1500", "--html", "x.html")
    assert code == 2 and "frames" in err and "--record-every" in err
    assert not (in_tmp / "x.html").exists()


def test_matches_run_their_600_s_by_default(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    import stp.sim.runner

    seen: dict[str, object] = {}
    real = stp.sim.runner.run_simulation

    def spy(env: object, **kw: object) -> object:
        seen.update(kw)
        kw["duration_s"] = 0.5  # the cap is what is checked; do not run 600 s here
        return real(env, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(stp.sim.runner, "run_simulation", spy)
    assert _stp(capsys, "sim", "--scenario", "5v5")[0] == 0
    assert seen["cap_s"] == 600.0 and seen["duration_s"] is None
    assert _stp(capsys, "sim", "--scenario", "5v5", "--max-time", "30")[0] == 0
    assert seen["cap_s"] == 30.0


def test_png_time_past_the_end_says_it_is_clamped(in_tmp: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", "--duration", "2", "--png", "x.png", "--png-time", "1000")
    assert code == 0, err
    assert "--png-time 1000 is past the end of the run" in err and "t = 2.00 s" in err
    assert "snapshot x.png (t = 2.00 s)" in out


def test_replay_time_past_the_end_says_it_is_clamped(in_tmp: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    assert _stp(capsys, "sim", "--duration", "2", "--record", "r.rec")[0] == 0
    code, out, err = _stp(capsys, "replay", "r.rec", "--png", "r.png", "--time", "1e9")
    assert code == 0, err
    assert "--time 1e+09 is past the end of the recording" in err and "wrote r.png (t = 2.00 s)" in out


# ----------------------------------------------------------------------------- speed


def test_summary_names_the_machine_and_explains_the_benchmark(
        in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import platform

    code, out, _ = _stp(capsys, "sim", "--duration", "1", "--record", "r.rec")
    assert code == 0
    speed = out[out.index("speed"):]
    assert f"host {platform.node()}" in speed and "cores" in speed and "load" in speed
    assert "why `make bench` prints more" in speed and "writing the recording" in speed
    assert "env.step() alone" in speed


# ----------------------------------------------------------------------------- the README


def test_the_readme_sim_and_replay_commands_run(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import shlex

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    block = readme.split("## The command line", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    commands = [line.split("#", 1)[0].replace("[PLAYBOOK]", "").split()
                for line in block.splitlines() if line.startswith(("stp sim", "stp replay"))]
    assert len(commands) >= 3
    for argv in commands:
        code, out, err = _stp(capsys, *argv[1:])
        assert code == 0, f"{shlex.join(argv)}: {err}"
    assert (in_tmp / "t5.png").read_bytes()[:4] == b"\x89PNG"


def test_an_interrupted_run_says_so_and_its_recording_is_marked(
        in_tmp: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    from stp.sim.env import SimEnv

    real_step = SimEnv.step
    calls = [0]

    def step(self: SimEnv, *a: object, **k: object) -> object:
        calls[0] += 1
        if calls[0] == 150:
            raise KeyboardInterrupt
        return real_step(self, *a, **k)  # type: ignore[arg-type]

    monkeypatch.setattr(SimEnv, "step", step)
    code, out, err = _stp(capsys, "sim", "--duration", "5", "--record", "i.rec")
    assert code == 130 and "interrupted" in err and "Traceback" not in err and out == ""
    rec = load_recording(in_tmp / "i.rec")
    assert not rec.complete and len(rec.frames) > 50


def test_running_out_of_memory_in_a_run_is_a_clean_error(
        in_tmp: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    from stp.sim.env import SimEnv

    def step(self: SimEnv, *a: object, **k: object) -> object:
        raise MemoryError

    monkeypatch.setattr(SimEnv, "step", step)
    code, _, err = _stp(capsys, "sim", "--duration", "5")
    assert code == 1 and "out of memory" in err and "Traceback" not in err


def test_a_write_failing_after_the_run_keeps_the_summary(
        in_tmp: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    # the disk fills up after the check: the summary of the finished run still shows
    import stp.sim.render
    from stp.sim._outputs import write_error

    def full(_rec: object, path: object, **_k: object) -> None:
        raise write_error(path, "snapshot", OSError(28, "No space left on device"))

    monkeypatch.setattr(stp.sim.render, "render_recording_png", full)
    code, out, err = _stp(capsys, "sim", "--duration", "1", "--record", "r.rec", "--png", "x.png")
    assert code == 1
    assert "outcome" in out and "wrote     recording r.rec" in out
    assert "stp sim: error: x.png: cannot write the snapshot: No space left on device" in err
