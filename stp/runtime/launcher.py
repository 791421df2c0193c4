"""``stp agents``' engine: start the processes, watch them, always clean up.

:func:`run_agents` compiles the playbook (so that errors are reported once, here),
picks free loopback ports, writes each child's spec, starts the simulator process
and one process per agent (:mod:`stp.runtime.procs`), each in its own process
group, and follows the simulator's progress lines. ``kills`` SIGKILLs an agent
process once the simulation reaches a time. Every child is stopped when the run
ends, fails or times out (``wall_timeout_s``): SIGTERM, then SIGKILL after two
seconds; nothing is left running. The result carries the children's summaries
and the agents' records, and :func:`stp.runtime.agents_stats.agreement_stats`
turns those into the agreement figures.

:func:`run_in_process` runs the same scenario and playbook with the agents in one
process over :class:`~stp.runtime.network.SimulatedNetwork` (``--transport sim``),
for comparison.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from stp.errors import CompileError, ConfigError
from stp.runtime.procs import ProcSpec, build_scenario, record_of, write_spec

__all__ = ["AgentsRun", "run_agents", "run_in_process", "free_ports", "resolve_playbook"]


@dataclass(frozen=True, slots=True)
class AgentsRun:
    """What a run produced."""

    playbook: str
    transport: str
    robots: tuple[int, ...]
    sim: dict[str, Any]
    """The simulator's summary (``t_s``, ``wall_s``, ``missed``, ``last_answered``, ``drops``...)."""
    agents: dict[int, dict[str, Any]]
    """Each agent's summary (absent for a killed agent)."""
    records: dict[int, list[dict[str, Any]]]
    killed: dict[int, float] = field(default_factory=dict)
    """Robot -> the simulated time at which its process was killed."""
    wall_s: float = 0.0


def free_ports(n: int) -> list[int]:
    """``n`` distinct free TCP ports on 127.0.0.1 (bound together, then released:
    another process may take one before the child binds it, which the child then
    reports as a busy port)."""
    socks = []
    try:
        for _ in range(n):
            s = socket.socket()
            s.bind(("127.0.0.1", 0))
            socks.append(s)
        return [int(s.getsockname()[1]) for s in socks]
    finally:
        for s in socks:
            s.close()


def resolve_playbook(path: str, name: str | None) -> tuple[Any, Any, str]:
    """Compile ``path`` and choose its playbook: ``(compile result, resolved, name)``."""
    from stp.lang import ir
    from stp.lang.loader import compile_file
    from stp.runtime.run import choose_playbook

    comp = compile_file(path)
    if not comp.ok:
        raise CompileError(comp.diagnostics)
    res = comp.resolved
    root = {pb.name for pb in comp.root.of_type(ir.Playbook)} if comp.root is not None else set()
    return comp, res, choose_playbook(res, root, name)


def _read_json_lines(path: Path) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    try:
        text = path.read_text()
    except OSError:
        return out
    for line in text.splitlines():
        try:
            v = json.loads(line)
        except ValueError:
            continue  # a line cut by a kill
        if isinstance(v, dict):
            out.append(v)
    return out


def _stop(procs: Sequence[subprocess.Popen[bytes]]) -> None:
    for p in procs:
        if p.poll() is None:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(p.pid, signal.SIGTERM)
    end = time.monotonic() + 2.0
    for p in procs:
        try:
            p.wait(timeout=max(0.05, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(p.pid, signal.SIGKILL)
            p.wait(timeout=5)


def run_agents(playbook_file: str, *, playbook: str | None = None, robots: int = 5,
               scenario: str = "attack", zone: int = 1, seed: int = 0, duration_s: float = 10.0,
               quorum: str = "roster", kills: Mapping[int, float] | None = None,
               deadline_s: float = 0.5, dead_after: int = 3, peer_timeout_s: float = 0.5,
               start_timeout_s: float = 60.0, wall_timeout_s: float | None = None,
               workdir: str | None = None, intruder: bool = False,
               record: str | None = None) -> AgentsRun:
    """Run the simulator and ``robots`` agent processes over Zenoh on loopback;
    ``intruder`` adds :func:`stp.runtime.procs.intruder_main`'s process; ``record``
    is a recording the simulator process writes (with every robot's annotations)."""
    from stp.runtime.agreement import QuorumMode
    from stp.sim.remote import robot_key

    QuorumMode.parse(quorum)
    build_scenario(scenario, robots, zone)  # bad options fail here, not in a child
    path = str(Path(playbook_file).resolve())
    _, _, name = resolve_playbook(path, playbook)
    ids = tuple(range(1, robots + 1))
    kills = dict(kills or {})
    for rid, t in kills.items():
        if rid not in ids:
            raise ConfigError(f"--kill: robot {rid} is not in the team {list(ids)}")
        if not 0 <= t < duration_s:
            raise ConfigError(f"--kill: time {t} s is outside the run (0 to {duration_s} s)")
    if wall_timeout_s is None:
        wall_timeout_s = start_timeout_s + 30.0 + duration_s * 20.0
    rec = _check_output(record)
    ports = free_ports(robots + 2)
    endpoints = {"sim": f"tcp/127.0.0.1:{ports[0]}"}
    endpoints.update({str(i): f"tcp/127.0.0.1:{p}" for i, p in zip(ids, ports[1:-1], strict=True)})
    if intruder:
        endpoints["intruder"] = f"tcp/127.0.0.1:{ports[-1]}"
    run_id = secrets.randbits(48)
    master = secrets.token_bytes(32)
    base = dict(playbook_file=path, playbook=name, robots=ids, scenario=scenario, zone=zone,
                seed=seed, duration_s=duration_s, prefix=f"stp/agents/{run_id:x}",
                endpoints=endpoints, team_key=secrets.token_bytes(32).hex(), quorum=quorum,
                deadline_s=deadline_s, dead_after=dead_after, start_timeout_s=start_timeout_s,
                peer_timeout_s=peer_timeout_s, run_id=run_id,
                extra={"record": rec} if rec is not None else {})
    tmp = tempfile.TemporaryDirectory(prefix="stp-agents-", dir=workdir)
    out = Path(tmp.name)
    procs: list[subprocess.Popen[bytes]] = []
    by_robot: dict[int, subprocess.Popen[bytes]] = {}
    killed: dict[int, float] = {}
    wall0 = time.monotonic()
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    try:
        sim_spec = ProcSpec(**base, link_keys={"master": master.hex()},  # type: ignore[arg-type]
                            out_dir=str(out))
        write_spec(sim_spec, out / "sim.json")

        def start(args: list[str], name: str) -> subprocess.Popen[bytes]:
            with (out / f"{name}.out").open("wb") as so, (out / f"{name}.err").open("wb") as se:
                p = subprocess.Popen([sys.executable, "-m", "stp.runtime.procs", *args],
                                     stdin=subprocess.DEVNULL, stdout=so, stderr=se, env=env,
                                     start_new_session=True)
            procs.append(p)
            return p

        sim = start(["sim", str(out / "sim.json")], "sim")
        for i in ids:
            spec = ProcSpec(**base,  # type: ignore[arg-type]
                            link_keys={str(i): robot_key(master, i).hex()}, out_dir=str(out))
            write_spec(spec, out / f"agent-{i}.json")
            by_robot[i] = start(["agent", str(i), str(out / f"agent-{i}.json")], f"agent-{i}")
        if intruder:
            write_spec(ProcSpec(**base, link_keys={}, out_dir=str(out)),  # type: ignore[arg-type]
                       out / "intruder.json")
            start(["intruder", str(out / "intruder.json")], "intruder")
        sim_t = 0.0
        while sim.poll() is None:
            if time.monotonic() - wall0 > wall_timeout_s:
                raise ConfigError(f"the run did not finish within {wall_timeout_s:.0f} s of wall "
                                  f"time (simulated {sim_t:.1f} of {duration_s} s)")
            for r in _read_json_lines(out / "sim.out"):
                if "t" in r:
                    sim_t = max(sim_t, float(r["t"]))
            for rid, t in kills.items():
                if rid not in killed and sim_t >= t:
                    by_robot[rid].kill()
                    killed[rid] = sim_t
            for rid, p in by_robot.items():
                if rid not in killed and p.poll() not in (None, 0):
                    raise ConfigError(f"agent {rid} failed: {_tail(out / f'agent-{rid}.err')}")
            time.sleep(0.05)
        if sim.returncode != 0:
            raise ConfigError(f"the simulator process failed: {_tail(out / 'sim.err')}")
        # the agents end on the simulator's end-of-run message
        end = time.monotonic() + 15.0
        for rid, p in by_robot.items():
            if rid not in killed:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    p.wait(timeout=max(0.1, end - time.monotonic()))
        summary = [r["summary"] for r in _read_json_lines(out / "sim.out") if "summary" in r]
        if not summary:
            raise ConfigError(f"the simulator process printed no summary: {_tail(out / 'sim.err')}")
        agents: dict[int, dict[str, Any]] = {}
        for i in ids:
            s = [r["summary"] for r in _read_json_lines(out / f"agent-{i}.out") if "summary" in r]
            if s:
                agents[i] = s[-1]
        records = {i: _read_json_lines(out / f"agent-{i}.jsonl") for i in ids}
        return AgentsRun(name, "zenoh", ids, summary[-1], agents, records, killed,
                         time.monotonic() - wall0)
    finally:
        _stop(procs)
        tmp.cleanup()


def _check_output(path: str | None) -> str | None:
    """``path`` made absolute, if its directory exists and is writable; else a
    :class:`ConfigError` worded like ``stp sim``'s."""
    if path is None:
        return None
    p = Path(path).resolve()
    if p.is_dir():
        raise ConfigError(f"{path}: cannot write the recording: it is a directory")
    if not p.parent.is_dir():
        raise ConfigError(f"{path}: cannot write the recording: no such directory {p.parent}")
    if not os.access(p.parent, os.W_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise ConfigError(f"{path}: cannot write the recording: permission denied")
    return str(p)


def _tail(path: Path, lines: int = 3) -> str:
    try:
        text = path.read_text(errors="replace").strip().splitlines()
    except OSError:
        return "(no output)"
    return " | ".join(text[-lines:]) or "(no output)"


def run_in_process(playbook_file: str, *, playbook: str | None = None, robots: int = 5,
                   scenario: str = "attack", zone: int = 1, seed: int = 0,
                   duration_s: float = 10.0, quorum: str = "roster",
                   record: str | None = None) -> AgentsRun:
    """The same run with the agents in this process over ``SimulatedNetwork``."""
    from stp.runtime.agent import AgentConfig
    from stp.runtime.agreement import QuorumMode
    from stp.runtime.sim_team import AgentTeam
    from stp.sim.env import SimEnv

    sc = build_scenario(scenario, robots, zone)
    comp, res, name = resolve_playbook(playbook_file, playbook)
    cfg = AgentConfig(key=secrets.token_bytes(32), quorum=QuorumMode.parse(quorum), team_seed=seed)
    team = AgentTeam(res, res.playbook(name), cfg, program=comp.program)
    from stp.sim.runner import run_simulation

    rec = _check_output(record)
    env = SimEnv(sc, own_policy=team)
    wall0 = time.monotonic()
    result = run_simulation(env, seed=seed, duration_s=duration_s, record_path=rec,
                            meta={"playbook": name, "playbook_ran": True, "transport": "sim"})
    ids = tuple(sorted(team.agents))
    records: dict[int, list[dict[str, Any]]] = {i: [] for i in ids}
    for n, tick in enumerate(team.log):
        for i, ann in tick.items():
            records[i].append(record_of(n, ann))
    agents = {i: {"robot": i, "ticks": len(records[i]),
                  "team_drops": {k.value: v for k, v in a.node.inbox.drops.items()},
                  "team_accepted": a.node.inbox.accepted, "link_drops": {}}
              for i, a in team.agents.items()}
    wall = time.monotonic() - wall0
    sim: dict[str, Any] = {"t_s": env.t_s, "wall_s": wall, "ticks": len(team.log),
                           "outcome": result.outcome,
                           "missed": {}, "last_answered": {}, "deaths": {}, "drops": {},
                           "resends": 0}
    return AgentsRun(name, "sim", ids, sim, agents, records, {}, wall)

