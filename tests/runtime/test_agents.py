"""``stp agents``: one simulator process and one process per agent over Zenoh on
loopback. The default run executes the command shown in docs/runtime.md: five agent
processes, one killed mid-run, and an intruder flooding every channel with forged,
junk and replayed frames; the survivors keep playing and reassign its role within
the stated bound of decision cycles, and every bad frame is dropped and counted.
Every process is gone afterwards, also when a run fails. Ports are chosen free;
every wait has a timeout."""

from __future__ import annotations

import json
import os
import re
import shlex
import tempfile
from pathlib import Path

import pytest

from stp.errors import ConfigError
from stp.runtime.agents_stats import reassignment_bound_cycles
from stp.runtime.clock import DEFAULT_DECISION_RATE_HZ
from stp.runtime.liveness import PEER_TIMEOUT_S
from stp.runtime.zenoh_transport import zenoh_available

pytestmark = pytest.mark.skipif(not zenoh_available(), reason="eclipse-zenoh not installed")

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "runtime.md"
BOUND = reassignment_bound_cycles(PEER_TIMEOUT_S, DEFAULT_DECISION_RATE_HZ)


def _docs_command() -> list[str]:
    m = re.search(r"^(stp agents .*--kill.*)$", DOC.read_text(), re.M)
    assert m is not None, "docs/runtime.md shows an `stp agents` command with --kill"
    return shlex.split(m.group(1))[2:]


def _leftovers(marker: str) -> list[str]:
    """Processes whose command line names ``marker`` (the run's directory)."""
    out = []
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            cmd = (p / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if marker in cmd and int(p.name) != os.getpid():
            out.append(f"{p.name}: {cmd}")
    return out


def _run_cli(args: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    from stp.cli import main

    rc = main(["agents", *args, "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    return json.loads(out)


def _check_kill_run(s: dict, killed: int, robots: int) -> None:
    a = s["agreement"]
    assert s["transport"] == "zenoh" and s["robots"] == list(range(1, robots + 1))
    assert a["cycles"] >= 0.9 * s["simulated_s"] * DEFAULT_DECISION_RATE_HZ
    assert a["split"] == 0  # roster quorum: never two plays in one cycle
    assert a["agreed"] >= 0.8 * a["cycles"], a
    (k,) = s["kills"]
    assert k["robot"] == killed and k["bound_cycles"] == BOUND
    # the survivors agree on an assignment without the dead robot within the bound
    assert k["cycles"] is not None and k["cycles"] <= BOUND, k
    assert k["relapses"] == 0
    # the dead robot missed every tick after its death; nobody else was declared dead
    missed = {int(r): n for r, n in s["missed_deadlines"].items()}
    ticks = round(s["simulated_s"] * 20)
    assert missed[killed] >= ticks - 1 - k["last_tick"]
    assert all(n <= 0.05 * ticks for r, n in missed.items() if r != killed), missed


def test_the_documented_command_with_a_killed_agent(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    args = _docs_command()
    assert "--kill" in args and "--robots" in args
    assert "--intruder" in args
    s = _run_cli(args, capsys)
    robots = int(args[args.index("--robots") + 1])
    killed = int(args[args.index("--kill") + 1].split("@")[0])
    _check_kill_run(s, killed, robots)
    # the intruder's forged, junk and replayed frames reached the agents and the
    # simulator over Zenoh and were each dropped and counted
    for side in ("team", "link"):
        d = s["dropped"][side]
        assert d.get("forged", 0) > 0 and d.get("malformed", 0) > 0 and d.get("replayed", 0) > 0, d
    assert _leftovers(str(tmp_path)) == []


def test_a_failing_run_leaves_no_process(tmp_path: Path) -> None:
    from stp.runtime.launcher import run_agents

    with pytest.raises(ConfigError, match="did not finish"):
        run_agents(str(ROOT / "playbooks/paper/section5.stp"), robots=3, duration_s=3600.0,
                   wall_timeout_s=4.0, workdir=str(tmp_path))
    assert _leftovers(str(tmp_path)) == []
    assert list(tmp_path.iterdir()) == []  # the run's directory (keys included) is removed


def test_bad_options_fail_before_any_process_starts(tmp_path: Path) -> None:
    from stp.runtime.launcher import run_agents

    pb = str(ROOT / "playbooks/paper/section5.stp")
    with pytest.raises(ConfigError, match="--kill"):
        run_agents(pb, robots=3, kills={7: 1.0}, workdir=str(tmp_path))
    with pytest.raises(ConfigError, match="--kill"):
        run_agents(pb, robots=3, duration_s=2.0, kills={2: 5.0}, workdir=str(tmp_path))
    with pytest.raises(ConfigError, match="quorum"):
        run_agents(pb, quorum="most", workdir=str(tmp_path))
    with pytest.raises(ConfigError, match="playbook"):
        run_agents(pb, playbook="nosuch", workdir=str(tmp_path))
    assert list(tmp_path.iterdir()) == []


def test_cli_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    from stp.cli import main

    for bad in (["--kill", "3"], ["--duration", "-1"], ["--robots", "0"], ["--kill", "x@1"]):
        with pytest.raises(SystemExit) as exc:
            main(["agents", "playbooks/paper/section5.stp", *bad])
        assert exc.value.code == 2
    assert main(["agents", "playbooks/paper/section5.stp", "--transport", "sim", "--kill",
                 "2@1"]) == 2
    assert main(["agents", "playbooks/paper/section5.stp", "--transport", "sim",
                 "--intruder"]) == 2
    capsys.readouterr()


def test_a_playbook_with_errors_is_exit_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                          ) -> None:
    from stp.cli import main

    bad = tmp_path / "bad.stp"
    bad.write_text("playbook x { select priority play Nope }\n")
    assert main(["agents", str(bad), "--duration", "1"]) == 1
    assert "error" in capsys.readouterr().err


@pytest.mark.slow
def test_longer_run_killing_the_lowest_id_robot(capsys: pytest.CaptureFixture[str],
                                                monkeypatch: pytest.MonkeyPatch,
                                                tmp_path: Path) -> None:
    """Robot 1 (the goalkeeper, pinned in the default play, and the robot whose
    proposal the others follow under lowest-id agreement) dies: robot 2's proposal
    takes over."""
    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    rec = tmp_path / "run.jsonl.gz"
    s = _run_cli(["playbooks/paper/section5.stp", "--robots", "5", "--duration", "12",
                  "--kill", "1@5", "--seed", "2", "--record", str(rec)], capsys)
    _check_kill_run(s, 1, 5)
    # the recording shows every live robot's play, role, tactic and state; after the
    # kill robot 1 has none and a survivor holds the goalkeeper's role
    from stp.sim.recording import load_recording

    r = load_recording(rec)
    first, last = r.frames[5], r.frames[-1]
    assert set(first.annotations) == {1, 2, 3, 4, 5}
    assert set(last.annotations) == {2, 3, 4, 5}
    assert all(a["play"] and a["tactic"] and a["state"] for a in last.annotations.values())
    assert "Goalkeeper" in {a.get("role") for a in last.annotations.values()}
    rec.unlink()
    assert s["dropped"]["team"] == {}, s["dropped"]  # nothing forged or malformed on loopback
    assert _leftovers(str(tmp_path)) == []


@pytest.mark.slow
def test_zenoh_and_in_process_runs_agree_alike(capsys: pytest.CaptureFixture[str],
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    """The same scenario over Zenoh processes and over the in-process network: both
    agree in (nearly) every cycle and never split."""
    monkeypatch.chdir(ROOT)
    args = ["playbooks/paper/section5.stp", "--robots", "5", "--duration", "10", "--seed", "1"]
    z = _run_cli(args, capsys)
    s = _run_cli([*args, "--transport", "sim"], capsys)
    for run in (z, s):
        a = run["agreement"]
        assert a["split"] == 0 and a["agreed"] >= 0.9 * a["cycles"], a
    assert z["agreement"]["cycles"] == s["agreement"]["cycles"]
