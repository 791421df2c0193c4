"""The processes of ``stp agents``: one simulator process, one process per agent.

``python -m stp.runtime.procs sim SPEC.json`` and ``python -m stp.runtime.procs
agent ID SPEC.json`` are started by :mod:`stp.runtime.launcher`; ``SPEC.json`` is a
:class:`ProcSpec` written by the launcher (mode 0600: it holds the keys).

- **The simulator process** opens a Zenoh peer session listening on its endpoint,
  runs the scenario with our team's policy a :class:`stp.sim.remote.RemoteTeam`
  over :class:`~stp.runtime.sim_link.ZenohSimLink` (the opponents run in process),
  prints ``{"t": SECONDS}`` on stdout every simulated second and a final
  ``{"summary": ...}`` line, and tells every agent the run is over.
- **An agent process** opens a session listening on its own endpoint and
  connecting to the simulator's and the lower-id agents' (a full mesh of explicit
  endpoints; no scouting). It compiles the playbook itself (every robot carries its
  own copy; the playbook hash in the beacons keeps mismatched copies apart), runs
  one :class:`~stp.runtime.agent.Agent` on a :class:`~stp.sim.robot_impl.SimRobot`
  fed with the observations it receives, its team channel a
  :class:`~stp.runtime.zenoh_transport.ZenohTransport` on the shared session
  wrapped in :class:`~stp.runtime.liveness.PeerLiveness`, and answers every
  observation with its robot's command. A repeated observation (the simulator's
  re-send) is answered again without ticking again. Per tick it appends a record
  to ``agent-ID.jsonl`` in the run directory; at the end it prints ``{"summary": ...}``.
  It exits on the end of the run, or after ``idle_exit_s`` without observations.
- **An intruder** (``python -m stp.runtime.procs intruder SPEC``, ``stp agents
  --intruder``) knows the endpoints but no key, and floods every key expression
  with forged and junk frames and with replays of what it overheard
  (:func:`intruder_main`).
  Before it answers its first observation it waits until its session is connected
  to every other process of the run (at most ``start_timeout_s``), so that no
  agent starts playing before it can hear its team.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from stp.errors import ConfigError, STPError

__all__ = ["ProcSpec", "load_spec", "write_spec", "build_scenario", "record_of", "main",
           "SCENARIOS"]

SCENARIOS = ("attack", "match")
"""``attack``: the paper's attack (our robots 1..N, two scripted defenders);
``match``: N of ours against 5 scripted opponents from a kick-off formation."""


@dataclass(frozen=True, slots=True)
class ProcSpec:
    """What the launcher tells its children (one JSON file)."""

    playbook_file: str
    playbook: str
    robots: tuple[int, ...]
    scenario: str
    zone: int
    seed: int
    duration_s: float
    prefix: str
    endpoints: dict[str, str]
    """``"sim"`` and each robot id (as a string) -> its listen endpoint."""
    team_key: str
    """Hex of the team key (HMAC of the beacons)."""
    link_keys: dict[str, str]
    """Hex of each robot's link key (the simulator gets all, an agent its own)."""
    out_dir: str
    quorum: str = "roster"
    deadline_s: float = 0.5
    dead_after: int = 3
    start_timeout_s: float = 60.0
    peer_timeout_s: float = 0.5
    idle_exit_s: float = 30.0
    run_id: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


def write_spec(spec: ProcSpec, path: Path) -> None:
    """Write ``spec`` to ``path``, readable by its owner only."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        json.dump(asdict(spec), f)


def load_spec(path: str) -> ProcSpec:
    """Read a spec; a broken one is a :class:`ConfigError` naming the file."""
    try:
        d = json.loads(Path(path).read_text())
        d["robots"] = tuple(int(x) for x in d["robots"])
        spec = ProcSpec(**d)
    except (OSError, ValueError, TypeError, KeyError) as exc:
        raise ConfigError(f"{path}: not a process spec ({exc})") from None
    if spec.scenario not in SCENARIOS:
        raise ConfigError(f"{path}: unknown scenario {spec.scenario!r}")
    return spec


def build_scenario(name: str, robots: int, zone: int = 1) -> Any:
    """The scenario of a run with our robots ``1..robots`` (see :data:`SCENARIOS`)."""
    from stp.sim.scenarios import Attack, Match

    if not isinstance(robots, int) or not 1 <= robots <= 11:
        raise ConfigError(f"--robots must be 1 to 11, got {robots!r}")
    ids = tuple(range(1, robots + 1))
    if name == "attack":
        return Attack(zone=zone, own_ids=ids)
    if name == "match":
        return Match(name="match", own_ids=ids)
    raise ConfigError(f"unknown scenario {name!r} (known: {', '.join(SCENARIOS)})")


def _emit(obj: Mapping[str, Any]) -> None:
    sys.stdout.write(json.dumps(obj, separators=(",", ":")) + "\n")
    sys.stdout.flush()


# --------------------------------------------------------------------- simulator


def sim_main(spec: ProcSpec) -> int:
    """Run the simulator process (see the module docstring)."""
    from stp.runtime.sim_link import ZenohSimLink
    from stp.runtime.zenoh_transport import open_peer_session
    from stp.sim.env import SimEnv
    from stp.sim.remote import RemoteTeam
    from stp.sim.runner import run_simulation

    scenario = build_scenario(spec.scenario, len(spec.robots), spec.zone)
    session = open_peer_session([spec.endpoints["sim"]], [])
    link = ZenohSimLink(session, spec.prefix, spec.robots)
    # one master link key per run: RemoteTeam derives each robot's (robot_key)
    team = RemoteTeam(link, bytes.fromhex(spec.link_keys["master"]), run_id=spec.run_id,
                      deadline_s=spec.deadline_s, dead_after=spec.dead_after,
                      start_timeout_s=spec.start_timeout_s)
    env = SimEnv(scenario, own_policy=team)
    wall0 = time.monotonic()
    record = spec.extra.get("record")

    def progress(t_s: float, horizon_s: float) -> None:
        _emit({"t": round(t_s, 3), "dead": sorted(team.dead)})

    try:
        result = run_simulation(env, seed=spec.seed, duration_s=spec.duration_s,
                                record_path=record if isinstance(record, str) else None,
                                on_progress=progress,
                                meta={"playbook": spec.playbook, "playbook_ran": True,
                                      "transport": "zenoh", "processes": len(spec.robots) + 1})
        team.finish()
        s = team.stats
        _emit({"summary": {
            "t_s": env.t_s, "wall_s": time.monotonic() - wall0, "ticks": s.ticks,
            "outcome": result.outcome, "answered": {str(k): v for k, v in s.answered.items()},
            "missed": {str(k): v for k, v in s.missed.items()},
            "last_answered": {str(k): v for k, v in s.last_answered.items()},
            "deaths": {str(k): v for k, v in s.deaths.items()},
            "drops": {k.value: v for k, v in s.drops.items()}, "resends": s.resends,
            "duplicates": s.duplicates,
            "wait_s": s.wait_s, "start_s": s.start_s, "overflow": link.overflow}})
    finally:
        link.close()
        session.close()
    return 0


# --------------------------------------------------------------------- agent


def record_of(tick: int, ann: Any) -> dict[str, Any]:
    """One control tick of one agent as a JSON-able record (the launcher's
    statistics read these): tick, time, cycle, play, vote, role, assignment and the
    tally of the cycle that ended in this tick (``[cycle, adopted, votes for
    plays, heard]``)."""
    t = ann.tally
    return {"n": tick, "t": ann.t_s, "c": ann.cycle, "p": ann.play, "v": ann.vote, "r": ann.role,
            "a": list(ann.assignment),
            "T": None if t is None else [t.cycle, t.adopted, sum(n for _, n in t.counts), t.heard]}


def agent_main(spec: ProcSpec, robot_id: int) -> int:
    """Run one agent process (see the module docstring)."""
    from stp.errors import CompileError
    from stp.lang import ir
    from stp.lang.loader import compile_file
    from stp.robot import Command
    from stp.runtime.agent import Agent, AgentConfig, decision_params
    from stp.runtime.agreement import QuorumMode
    from stp.runtime.inbox import Inbox
    from stp.runtime.liveness import PeerLiveness
    from stp.runtime.run import choose_playbook
    from stp.runtime.sim_link import ZenohRobotLink
    from stp.runtime.sim_team import annotation_fields
    from stp.runtime.zenoh_transport import ZenohTransport, open_peer_session
    from stp.sim.env import SimConfig
    from stp.sim.remote import (
        CommandMsg,
        EndOfRun,
        LinkError,
        Observation,
        decode_link,
        encode_command,
    )
    from stp.sim.robot_impl import SimRobot, skill_config_for

    if robot_id not in spec.robots:
        raise ConfigError(f"robot {robot_id} is not in the run's team {list(spec.robots)}")
    comp = compile_file(spec.playbook_file)
    if not comp.ok:
        raise CompileError(comp.diagnostics)
    res = comp.resolved
    root = {pb.name for pb in comp.root.of_type(ir.Playbook)} if comp.root is not None else set()
    pb = res.playbook(choose_playbook(res, root, spec.playbook))
    scenario = build_scenario(spec.scenario, len(spec.robots), spec.zone)
    skills = skill_config_for(SimpleNamespace(field=scenario.field, config=SimConfig()))
    key = bytes.fromhex(spec.team_key)
    cfg = AgentConfig(key=key, quorum=QuorumMode.parse(spec.quorum), team_seed=spec.seed)
    ep = spec.endpoints
    connect = [ep["sim"]] + [ep[str(i)] for i in spec.robots if i < robot_id]
    session = open_peer_session([ep[str(robot_id)]], connect)
    team_tr = ZenohTransport(robot_id, session=session, prefix=f"{spec.prefix}/team")
    link = ZenohRobotLink(session, spec.prefix, robot_id)
    robot = SimRobot(robot_id, skills)
    epoch = int(time.time() * 1000)
    agent = Agent(res, pb, robot, team_tr, cfg, roster=spec.robots, epoch=epoch,
                  decision_params=decision_params(comp.program))
    live = PeerLiveness(team_tr, Inbox(key, cfg.team, agent.node.config.playbook,
                                       frozenset(spec.robots), robot_id), spec.peer_timeout_s)
    agent.transport = live
    # start barrier: connected to the simulator and every teammate (or give up
    # waiting after start_timeout_s and play with whoever is there)
    expected = len(spec.robots) + (1 if "intruder" in ep else 0)
    barrier_end = time.monotonic() + spec.start_timeout_s
    while len(session.info.peers_zid()) < expected and time.monotonic() < barrier_end:
        time.sleep(0.02)
    time.sleep(0.05)  # the subscriptions' declarations follow the links
    keys = {robot_id: bytes.fromhex(spec.link_keys[str(robot_id)])}
    drops: dict[str, int] = {}
    run: int | None = None
    last_tick = -1
    last_cmd = Command()
    last_ann: tuple[tuple[str, Any], ...] = ()
    seq = 0
    ticks = answered_again = 0
    ended = False
    rec_path = Path(spec.out_dir) / f"agent-{robot_id}.jsonl"
    deadline = time.monotonic() + max(spec.idle_exit_s, spec.start_timeout_s)
    try:
        with rec_path.open("w", buffering=1) as rec:
            while not ended and time.monotonic() < deadline:
                for f in link.receive_wait(0.5):
                    try:
                        m = decode_link(f, keys)
                    except LinkError as exc:
                        drops[exc.kind.value] = drops.get(exc.kind.value, 0) + 1
                        continue
                    if isinstance(m, CommandMsg):
                        drops["malformed"] = drops.get("malformed", 0) + 1
                        continue
                    if run is None:
                        run = m.run
                    if m.run != run:
                        drops["wrong_run"] = drops.get("wrong_run", 0) + 1
                        continue
                    if isinstance(m, EndOfRun):
                        ended = True
                        break
                    assert isinstance(m, Observation)
                    deadline = time.monotonic() + spec.idle_exit_s
                    if m.tick < last_tick:
                        drops["replayed"] = drops.get("replayed", 0) + 1
                        continue
                    if m.tick > last_tick:
                        live.now_s = m.now_s
                        robot.observe(live.world(m.world, m.now_s))
                        ann = agent.tick(m.now_s)
                        last_cmd, last_tick = robot.command, m.tick
                        last_ann = tuple(annotation_fields(res, ann, robot.skill).items())
                        ticks += 1
                        rec.write(json.dumps(record_of(m.tick, ann), separators=(",", ":")) + "\n")
                    else:
                        answered_again += 1
                    seq += 1
                    link.send(encode_command(CommandMsg(robot_id, epoch, seq, m.tick, last_cmd,
                                                        last_ann), keys[robot_id]))
        _emit({"summary": {
            "robot": robot_id, "ticks": ticks, "ended": ended, "answered_again": answered_again,
            "team_drops": {k.value: v for k, v in agent.node.inbox.drops.items()},
            "team_accepted": agent.node.inbox.accepted, "link_drops": drops,
            "overflow": link.overflow, "plays": [[p.play, p.outcome] for p in agent.history]}})
    finally:
        link.close()
        team_tr.close()
        session.close()
    return 0


def intruder_main(spec: ProcSpec) -> int:
    """An outsider on the run's network: it knows the endpoints and the key
    expressions but no key. Every 50 ms of wall time it publishes, for every robot,
    a forged beacon, a forged command and a forged observation (tagged with a key of
    its own), junk bytes on each key, and every frame it overheard one second
    earlier, unchanged (replays). It runs until it is stopped, or until its parent
    (the launcher) is gone, or after ``start_timeout_s + 20 * duration_s``."""
    import secrets
    from collections import deque

    import zenoh

    from stp.robot import Command
    from stp.runtime.messages import Beacon, encode
    from stp.runtime.zenoh_transport import open_peer_session
    from stp.sim.remote import CommandMsg, Observation, encode_command, encode_observation
    from stp.world import BallState, WorldState

    ep = spec.endpoints
    session = open_peer_session([ep["intruder"]], [e for k, e in ep.items() if k != "intruder"])
    p = spec.prefix
    heard: deque[tuple[float, str, bytes]] = deque(maxlen=20000)

    def overhear(sample: Any) -> None:
        heard.append((time.monotonic(), str(sample.key_expr), bytes(sample.payload.to_bytes())))

    sub = session.declare_subscriber(f"{p}/**", overhear, allowed_origin=zenoh.Locality.REMOTE)
    bad = secrets.token_bytes(32)
    n = 0
    parent = os.getppid()
    end = time.monotonic() + spec.start_timeout_s + 20.0 * spec.duration_s
    try:
        while os.getppid() == parent and time.monotonic() < end:
            n += 1
            for i in spec.robots:
                session.put(f"{p}/team/{i}", encode(Beacon(0, i, 1 << 40, n, n // 2, "0" * 16), bad))
                session.put(f"{p}/cmd/{i}", encode_command(CommandMsg(i, 1 << 40, n, 0,
                                                                      Command((9.0, 9.0))), bad))
                w = WorldState(0.0, BallState((0.0, 0.0)), (), ())
                session.put(f"{p}/obs/{i}", encode_observation(Observation(0, i, 0, 0.0, w), bad))
                for key in (f"{p}/team/{i}", f"{p}/cmd/{i}", f"{p}/obs/{i}"):
                    session.put(key, b"\x00junk" * (n % 7))
            now = time.monotonic()
            while heard and now - heard[0][0] >= 1.0:
                _, key, data = heard.popleft()
                session.put(key, data)
            time.sleep(0.05)
    finally:
        sub.undeclare()
        session.close()
    return 0


def main(argv: list[str]) -> int:
    """``sim SPEC`` or ``agent ID SPEC``; errors are one line on stderr, exit 1."""
    try:
        if len(argv) == 2 and argv[0] == "sim":
            return sim_main(load_spec(argv[1]))
        if len(argv) == 2 and argv[0] == "intruder":
            return intruder_main(load_spec(argv[1]))
        if len(argv) == 3 and argv[0] == "agent":
            try:
                rid = int(argv[1])
            except ValueError:
                raise ConfigError(f"bad robot id {argv[1]!r}") from None
            return agent_main(load_spec(argv[2]), rid)
        print("usage: python -m stp.runtime.procs sim SPEC | agent ID SPEC", file=sys.stderr)
        return 2
    except STPError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
