"""``stp lint --witnesses DIR`` writes a set-up file per finding with a witness, and
``stp sim --setup F --confirm`` confirms each in the simulator with the playbook's
agents (issue 8, section 6): the shipped fixtures and playbooks, every check that
has witnesses; a set-up whose expectation is wrong is not confirmed."""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from stp.checker.findings import make
from stp.checker.witness import Witness
from stp.checker.witness_files import CONFIRMABLE, setup_for_pair
from stp.cli import main
from stp.lang.loader import compile_file
from stp.sim.setup_write import place_validly, write_setup
from stp.world import BallState, Possession, RobotState, WorldState

from .conftest import FIXTURES, ROOT

# one shipped example per check that has witnesses (the rest run in the slow test)
EXAMPLES = {
    "precondition-overlap": "C103-precondition-overlap-Zone1Attack-AnyAttack-",
    "shadowed-play": "C104-shadowed-play-Zone1Attack-AnyAttack-",
    "coverage-gap": "C105-coverage-gap-AttackWithThree-AttackFromZone2-",
    "invariant-not-implied": "C106-invariant-not-implied-NeedsEyes-",
    "transient-gap": "C110-transient-gap-Fragile-",
    "boundary-only": "C111-boundary-only-",
    "starved-role": "C301-starved-role-Lonely-",
    "consensus-fragility": "C401-consensus-fragility-AttackWithThree-",
}


def _run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:
            code = int(exc.code or 0)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def witnesses(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("witnesses")
    # in a process of its own, as `stp lint` runs: z3's choice of model depends on
    # the queries a process asked before (docs/checker.md, "Determinism"), so an
    # in-process run's witnesses depend on which tests ran first
    proc = subprocess.run([sys.executable, "-m", "stp.cli", "lint", str(FIXTURES),
                           str(ROOT / "playbooks"), "--witnesses", str(d)],
                          cwd=ROOT, capture_output=True, text=True, timeout=900, check=False)
    code, err = proc.returncode, proc.stderr
    assert code in (0, 1), err
    assert f"set-up files to {d}" in err
    return d


def _index(d: Path) -> list[dict[str, Any]]:
    return list(json.loads((d / "index.json").read_text())["setups"])


def test_every_witness_gets_a_valid_set_up(witnesses: Path) -> None:
    index = _index(witnesses)
    assert {e["check"] for e in index} >= set(EXAMPLES)
    assert all(e["check"] in CONFIRMABLE for e in index)
    problems = [e for e in index if e["problem"]]
    # every witness of one world gets a set-up; a consensus pair may not (docs/checker.md)
    assert [e for e in problems if e["check"] != "consensus-fragility"] == []
    reasons = ("in weights mode each robot's vote is a weighted draw",
               "the pair exists only with one robot active", "votes (by the reference "
               "evaluator) are the same", "cannot be placed validly")
    odd = [(e["plays"], e["problem"]) for e in problems
           if not any(r in e["problem"] for r in reasons)]
    assert odd == []
    files = sorted(p.name for p in witnesses.glob("C*.json"))
    assert files == sorted(e["file"] for e in index if e["file"])
    for name in files:
        data = json.loads((witnesses / name).read_text())
        assert data["format"] == "stp-setup" and data["expect"]["claims"]
        assert data["playbook"]["file"].startswith("..") or Path(data["playbook"]["file"]).is_absolute()


def _example(d: Path, prefix: str) -> Path:
    found = sorted(d.glob(prefix + "*.json"))
    assert found, prefix
    return found[0]


@pytest.mark.parametrize("check", sorted(EXAMPLES))
def test_the_example_of_each_check_is_confirmed(witnesses: Path, check: str) -> None:
    f = _example(witnesses, EXAMPLES[check])
    code, out, err = _run("sim", "--setup", str(f), "--confirm")
    assert code == 0, out + err
    assert "result    confirmed" in out and f"({check})" in out


@pytest.mark.slow
def test_every_set_up_is_confirmed(witnesses: Path) -> None:
    failed = []
    for f in sorted(witnesses.glob("C*.json")):
        code, out, err = _run("sim", "--setup", str(f), "--confirm")
        if code != 0:
            failed.append((f.name, out[-600:], err[-300:]))
    assert failed == []


def test_a_pair_while_a_play_runs_starts_the_team_in_it(witnesses: Path, tmp_path: Path) -> None:
    """table1 (priority): while the team runs a play, one robot keeps it (its
    invariant holds in its view) and the other votes for another play. The set-up
    says which play the team is running (``running``); the agents start in it."""
    index = _index(witnesses)
    running = [e for e in index if e["check"] == "consensus-fragility" and e["file"]
               and "while the team runs" in e["message"]]
    assert running, [e["problem"] for e in index if e["check"] == "consensus-fragility"]
    f = witnesses / running[0]["file"]
    data = json.loads(f.read_text())
    play = data["running"]["play"]
    votes = [c["vote"] for c in data["expect"]["claims"]]
    assert play in votes and len(set(votes)) == 2
    rec = tmp_path / "run.rec"
    code, out, err = _run("sim", "--setup", str(f), "--confirm", "--record", str(rec))
    assert code == 0, out + err
    assert f"votes `{play}`" in out
    from stp.sim.recording import load_recording

    # the robot that keeps runs the play from the first tick (the other, whose
    # invariant fails, leaves it at once); an unprimed team starts in the default play
    # or none, until its first tally
    def first_plays(path: Path) -> dict[int, Any]:
        frame = next(fr for fr in load_recording(path).frames if fr.annotations)
        return {i: a.get("play") for i, a in frame.annotations.items()}

    keeper = [c["robots"][0] for c in data["expect"]["claims"] if c["vote"] == play]
    assert keeper and first_plays(rec)[keeper[0]] == play
    data.pop("running")
    data["playbook"]["file"] = str((f.parent / data["playbook"]["file"]).resolve())
    g = write_setup(tmp_path / "not-running.json", data)
    _run("sim", "--setup", str(g), "--confirm", "--record", str(tmp_path / "run2.rec"))
    assert play not in first_plays(tmp_path / "run2.rec").values()


def test_a_running_play_that_is_not_in_the_playbook_is_an_error(witnesses: Path,
                                                                 tmp_path: Path) -> None:
    f = _example(witnesses, EXAMPLES["consensus-fragility"])
    data = json.loads(f.read_text())
    data["running"] = {"play": "NoSuchPlay"}
    g = write_setup(f.with_name("bad-running.json"), data)
    code, _out, err = _run("sim", "--setup", str(g), "--confirm")
    g.unlink()
    assert code == 2 and "running.play" in err and "`NoSuchPlay` is not a play" in err
    data["running"] = {"plays": "x"}
    (tmp_path / "bad2.json").write_text(json.dumps(data))
    code, _out, err = _run("sim", "--setup", str(tmp_path / "bad2.json"), "--confirm")
    assert code == 2 and "running.plays" in err and "unknown key" in err


def test_a_wrong_expectation_is_not_confirmed(witnesses: Path, tmp_path: Path) -> None:
    data = json.loads(_example(witnesses, EXAMPLES["shadowed-play"]).read_text())
    claim = data["expect"]["claims"][-1]
    assert claim["play"] == "AnyAttack"
    claim["play"] = "Zone1Attack"  # the shadowed play: the team never runs it
    data["playbook"]["file"] = str(FIXTURES / "overlap_shadowed.stp")
    f = write_setup(tmp_path / "wrong.json", data)
    code, out, _err = _run("sim", "--setup", str(f), "--confirm")
    assert code == 1 and "NOT" in out and "runs `AnyAttack`" in out
    assert "result    not confirmed" in out


def test_confirm_usage_errors_exit_2(witnesses: Path, tmp_path: Path) -> None:
    assert _run("sim", "--confirm")[0] == 2
    plain = tmp_path / "plain.json"
    plain.write_text('{"ours": [{"id": 1, "pos": [0, -5]}]}')
    code, _, err = _run("sim", "--setup", str(plain), "--confirm")
    assert code == 2 and "no `expect`" in err
    code, _, err = _run("sim", "--setup", str(tmp_path / "missing.json"), "--confirm")
    assert code == 2 and "missing.json" in err
    f = _example(witnesses, EXAMPLES["coverage-gap"])
    assert _run("sim", "--setup", str(f), "--confirm", "--duration", "3")[0] == 2


def test_confirm_records_the_run_it_judged(witnesses: Path, tmp_path: Path) -> None:
    from stp.sim.recording import load_recording

    f = _example(witnesses, EXAMPLES["precondition-overlap"])
    code, out, err = _run("sim", "--setup", str(f), "--confirm", "--record", str(tmp_path / "c.rec"))
    assert code == 0, out + err
    rec = load_recording(tmp_path / "c.rec")
    assert rec.header.meta["confirm"] == "confirmed"
    assert "AnyAttack" in {a.get("play") for fr in rec.frames for a in fr.annotations.values()}


def test_witness_files_are_the_same_in_two_runs(tmp_path: Path) -> None:
    import subprocess
    import sys

    # separate processes, as `stp lint` runs (within one process that has built other
    # z3 terms, z3 may pick another, equally valid witness: docs/checker.md)
    fixture = str(FIXTURES / "overlap_shadowed.stp")
    for d in ("a", "b"):
        proc = subprocess.run([sys.executable, "-m", "stp.cli", "lint", fixture, "--witnesses",
                               str(tmp_path / d)], capture_output=True, text=True, check=False)
        assert proc.returncode in (0, 1), proc.stderr
    a = {p.name: p.read_bytes() for p in (tmp_path / "a").iterdir()}
    b = {p.name: p.read_bytes() for p in (tmp_path / "b").iterdir()}
    assert a == b and len(a) >= 3


def _world(ball: tuple[float, float]) -> WorldState:
    own = tuple(RobotState(i, p, 1.5708) for i, p in enumerate(
        ((0.0, -10.0), (-3.0, -7.0), (3.0, -7.0), (-5.0, -4.0), (5.0, -4.0))))
    opp = tuple(RobotState(i, p, -1.5708) for i, p in enumerate(
        ((0.0, 10.0), (-3.0, 7.0), (3.0, 7.0), (-5.0, 4.0), (5.0, 4.0))))
    return WorldState(0.0, BallState(ball), own, opp, Possession.OURS)


def test_a_consensus_pair_shows_the_disagreement(tmp_path: Path) -> None:
    """Two robots at the same moment: robot 1 believes the ball at y = -3.1 (zone 1:
    the paper's play 1 applies), robot 2 at y = -2.9 (between the zones: nothing
    applies). The set-up gives each its own world model; both keep their vote."""
    path = ROOT / "playbooks" / "paper" / "section5.stp"
    cr = compile_file(path)
    res = cr.resolved
    free = frozenset({("own", 0), ("own", 3), ("own", 4)} | {("opp", i) for i in range(5)})
    wa = Witness(_world((1.0, -3.1)), free_robots=free)
    wb = Witness(_world((1.0, -2.9)), free_robots=free)
    f = make("precondition-overlap", None, "robots 1 and 2 disagree", plays=("AttackWithThree",),
             data={"playbook": "section5"})
    sd = setup_for_pair(res, f, str(path), (1, wa), (2, wb))
    assert not isinstance(sd, str)
    assert sd.data["world_models"]["2"]["ball"]["pos"] == [1.0, -2.9]
    data, problems = place_validly(sd.data, sd.movable)
    assert problems == []
    claims = data["expect"]["claims"]
    assert claims[0]["robots"] == [1] and claims[0]["vote"] == "AttackWithThree"
    assert claims[1]["robots"] == [2] and claims[1]["vote"] is None
    setup = write_setup(tmp_path / "pair.json", data)
    code, out, err = _run("sim", "--setup", str(setup), "--confirm")
    assert code == 0, out + err
    assert "robot 1 votes `AttackWithThree`" in out and "robot 2 votes no play" in out


def test_the_checker_doc_example_is_what_the_commands_print(tmp_path: Path) -> None:
    import re
    import subprocess
    import sys

    doc = (ROOT / "docs" / "checker.md").read_text()
    block = re.search(r"```text\n\$ stp lint (\S+) --witnesses \S+\n"
                      r"\$ stp sim --setup \S+/(\S+) --confirm\n(.*?)```", doc, re.S)
    assert block, "the --witnesses example of docs/checker.md"
    fixture, name, shown = block.groups()
    proc = subprocess.run([sys.executable, "-m", "stp.cli", "lint", fixture, "--witnesses",
                           str(tmp_path)], cwd=ROOT, capture_output=True, text=True, check=False)
    assert proc.returncode in (0, 1), proc.stderr
    assert (tmp_path / name).exists()
    code, out, _err = _run("sim", "--setup", str(tmp_path / name), "--confirm")
    assert code == 0
    for line in shown.splitlines():
        assert line in out, line


def test_a_pair_in_the_data_renders_as_json() -> None:
    from stp.checker.report import render_json

    w = Witness(_world((1.0, -3.1)))
    f = make("precondition-overlap", None, "a pair", plays=("AttackWithThree",),
             data={"witness_pair": ((1, w), (2, w))})
    out = json.loads(render_json([f], {}))
    pair = out["diagnostics"][0]["data"]["witness_pair"]
    assert pair[0][0] == 1 and pair[1][1]["ball"]["pos"] == [1.0, -3.1]
