"""``stp sim PLAYBOOK``: the playbook's agents run our team (one per robot over a
simulated network), lint errors are refused unless --allow-unverified, and the
recording carries each robot's play, vote, role, tactic and state."""

from __future__ import annotations

from pathlib import Path

import pytest

from stp.sim.recording import load_recording
from tests._cli import run_stp as _stp

ROOT = Path(__file__).resolve().parents[2]
SECTION5 = str(ROOT / "playbooks" / "paper" / "section5.stp")


def test_section5_runs_its_agents_in_the_attack(in_tmp: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", SECTION5, "--seed", "1", "--duration", "3",
                          "--record", "r.rec")
    assert code == 0, err
    assert "running `section5` (AttackWithThree, AttackFromZone2, MSLDefault)" in err
    assert "behaviour agents (playbook `section5`" in out
    rec = load_recording(in_tmp / "r.rec")
    assert rec.header.meta["playbook_name"] == "section5" and rec.header.meta["verified"] is True
    last = rec.frames[-1].annotations
    assert set(last) == {1, 2, 3, 4}
    for ann in last.values():
        assert {"play", "vote", "role", "tactic", "state"} <= set(ann)
    anns = [a for f in rec.frames for a in f.annotations.values()]
    # the default play first, then the paper's play 1 (our ball in zone 1, 4 robots)
    assert {a["play"] for a in anns} == {None, "MSLDefault", "AttackWithThree"}
    assert {"Goalkeeper", "AttackerMain", "AttackerAssist", "DefenderMain"} <= {
        a.get("role") for a in anns}


def test_another_playbook_of_the_file_by_name(in_tmp: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _stp(capsys, "sim", SECTION5, "--playbook", "msl_default", "--duration", "1")
    assert code == 0, err and "running `msl_default`" in err
    code, _, err = _stp(capsys, "sim", SECTION5, "--playbook", "nope", "--duration", "1")
    assert code == 1 and "no playbook `nope`" in err and "section5" in err


def test_a_playbook_with_lint_errors_is_refused_unless_allowed(
        in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = str(ROOT / "tests" / "checker" / "fixtures" / "unsat_precondition.stp")
    code, out, err = _stp(capsys, "sim", bad, "--duration", "1", "--record", "x.rec")
    assert code == 1 and "has lint errors" in err and "--allow-unverified" in err
    assert "error[C101]" in err and not (in_tmp / "x.rec").exists()
    code, out, err = _stp(capsys, "sim", bad, "--duration", "1", "--record", "x.rec",
                          "--allow-unverified")
    assert code == 0, err
    assert "running `" in err and "unverified" in err
    assert load_recording(in_tmp / "x.rec").header.meta["verified"] is False


@pytest.mark.parametrize("scenario, n", [("5v5", 5), ("11v11", 11)])
def test_matches_run_the_agents(in_tmp: Path, capsys: pytest.CaptureFixture[str],
                                scenario: str, n: int) -> None:
    code, out, err = _stp(capsys, "sim", SECTION5, "--scenario", scenario, "--duration", "1",
                          "--record", "m.rec")
    assert code == 0, err
    ann = load_recording(in_tmp / "m.rec").frames[-1].annotations
    assert len(ann) == n and {a["play"] for a in ann.values()} == {"MSLDefault"}
    if n > 5:
        assert "teams of 5" in err  # the vocabulary's team is smaller than the scenario's


def test_a_set_up_file_with_a_playbook(in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (in_tmp / "s.json").write_text(
        '{"ball": {"holder": {"team": "ours", "id": 2}},'
        ' "ours": [{"id": 1, "pos": [0, -10.5]}, {"id": 2, "pos": [0, -5.37]},'
        ' {"id": 3, "pos": [3, -4]}, {"id": 4, "pos": [-3, -4]}],'
        ' "theirs": [{"id": 1, "pos": [0, 3]}], "opp_policy": "idle"}')
    code, out, err = _stp(capsys, "sim", SECTION5, "--setup", "s.json", "--duration", "1.5",
                          "--record", "s.rec")
    assert code == 0, err
    ann = load_recording(in_tmp / "s.rec").frames[-1].annotations
    # our ball in zone 1 with four robots: the team adopts the paper's play 1
    assert {a["play"] for a in ann.values()} == {"AttackWithThree"}


@pytest.mark.browser
def test_the_replay_shows_the_selected_robots_play_and_role(
        in_tmp: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import re

    from tests.sim._chromium import chromium_path, dump_dom

    if chromium_path() is None:
        pytest.skip("chromium is not installed (apt-get install chromium)")
    code, _, err = _stp(capsys, "sim", SECTION5, "--seed", "1", "--duration", "2",
                        "--html", "r.html")
    assert code == 0, err
    dom = dump_dom(in_tmp / "r.html", "t=1.5&robot=o2", budget_ms=800)
    m = re.search(r'<table id="ann">(.*?)</table>', dom, re.S)
    assert m, "no annotation panel"
    panel = m.group(1)
    for key, value in (("play", "MSLDefault"), ("role", "AttackerMain"), ("tactic", "AttackerMain")):
        assert f"<td>{key}</td><td>{value}</td>" in panel, panel
    assert "<td>vote</td>" in panel and "<td>state</td>" in panel
