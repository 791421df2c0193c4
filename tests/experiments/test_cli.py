"""``stp experiment``: every output written, byte-identical for --jobs 1 and 2, the
replay command, lint first, clear errors for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stp.cli import main

SMALL = ["--attacks", "2", "--zones", "1", "--seed", "5", "--set", "time_limit_s=5",
         "--set", "resamples=99", "--quiet"]
FILES = ("attacks.csv", "fig5.png", "fig5.svg", "fig4.png", "report.md", "report.html")


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    a = tmp_path_factory.mktemp("j1")
    b = tmp_path_factory.mktemp("j2")
    assert main(["experiment", "attacks", *SMALL, "--jobs", "1", "--out", str(a)]) == 0
    assert main(["experiment", "attacks", *SMALL, "--jobs", "2", "--out", str(b)]) == 0
    return a, b


def test_outputs_identical_for_any_jobs(two_runs: tuple[Path, Path]) -> None:
    a, b = two_runs
    for name in FILES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    ja, jb = (json.loads((d / "results.json").read_text()) for d in (a, b))
    assert ja["zones"] == jb["zones"]
    assert ja["config"]["identity"] == jb["config"]["identity"]
    svg = (a / "fig5.svg").read_text()
    assert "<dc:date>" not in svg and "Matplotlib v" not in svg


def test_results_json_has_what_the_issue_lists(two_runs: tuple[Path, Path]) -> None:
    doc = json.loads((two_runs[0] / "results.json").read_text())
    cfg = doc["config"]
    for key in ("seed", "attacks", "zones", "identity", "playbook_digests", "environment"):
        assert key in cfg
    env = cfg["environment"]
    assert {"versions", "git_commit", "git_dirty", "platform", "cpu"} <= set(env)
    z = doc["zones"]["1"]
    assert set(z["stp"]) == {"goal", "attempt", "possession", "lost"}
    assert sum(z["stp"].values()) == 2 == sum(z["default"].values())
    t = z["tests"]
    for key in ("goals_and_attempts_p", "lost_p", "table_p"):
        assert 0 <= t[key] <= 1
    for key in ("goals_and_attempts", "lost", "table"):
        assert {"name", "statistic", "p", "p_adjusted", "resamples", "seed"} <= set(t[key])
    assert t["table"]["resamples"] == 99
    report = (two_runs[0] / "report.md").read_text()
    assert "The paper's claim" in report and "![" in report
    assert "Fig. 5 values are not available to us" in report
    assert "Results before and after each fix" in report and "(this run)" in report
    rows = (two_runs[0] / "attacks.csv").read_text().splitlines()
    assert rows[0].startswith("zone,attack,arm,seed,outcome") and len(rows) == 5


def test_replay_command(two_runs: tuple[Path, Path], tmp_path: Path,
                        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "replay", str(two_runs[0]), "--attack", "1", "--arm", "stp",
                 "--out", str(tmp_path)]) == 0
    assert (tmp_path / "replay-z1-a1-stp.html").stat().st_size > 1000
    assert (tmp_path / "replay-z1-a1-stp.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["experiment", "replay", str(two_runs[0]), "--attack", "7"]) == 1
    assert "no stored attack 7" in capsys.readouterr().err


def test_a_different_configuration_in_the_same_folder_is_refused(
        two_runs: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    args = [a if a != "5" else "6" for a in SMALL]
    assert main(["experiment", "attacks", *args, "--out", str(two_runs[0])]) == 1
    assert "different configuration" in capsys.readouterr().err


@pytest.mark.parametrize(("extra", "message"), [
    (["--set", "nonsense=1"], "expected KEY=VALUE"),
    (["--set", "packet_loss=2"], "packet_loss must be a number"),
    (["--zones", "3"], "zones must be"),
    (["--set", "stp=playbooks/msl_default.stp:nope"], "no playbook 'nope'"),
    (["--set", "stp=missing.stp:x"], "no such playbook file"),
])
def test_bad_settings_are_clear_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                       extra: list[str], message: str) -> None:
    assert main(["experiment", "attacks", *SMALL, *extra, "--out", str(tmp_path)]) == 1
    assert message in capsys.readouterr().err


def test_bad_config_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "c.json"
    f.write_text("{\n  \"seed\": ,\n}")
    assert main(["experiment", "attacks", "--config", str(f), "--out", str(tmp_path)]) == 1
    assert "c.json:2:" in capsys.readouterr().err


def test_lint_errors_stop_the_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.stp"
    bad.write_text('import "msl"\n\nplaybook broken {\n  select priority\n  default MSLDefault\n'
                   '  play NoSuchPlay\n}\n')
    assert main(["experiment", "attacks", *SMALL, "--set", f"stp={bad}:broken",
                 "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "error" in err.lower()
