"""``stp agents PLAYBOOK [--playbook NAME] [--robots N] [--transport zenoh|sim]
[--duration SECONDS] [--scenario attack|match] [--zone 1|2] [--seed S]
[--quorum roster|heard] [--kill ID@SECONDS]... [--deadline SECONDS] [--intruder]
[--record FILE] [--json]``.

Runs the playbook with one process per agent and one simulator process, talking
over Zenoh on loopback (``--transport zenoh``, the default; peer mode, explicit
endpoints, no scouting), or with the agents in this process over the simulated
network (``--transport sim``, for comparison). Prints the run's agreement
statistics: decision cycles agreed and split, fallbacks to the default play,
messages dropped by kind, deadlines the agents missed, and, for each agent killed
with ``--kill``, how many decision cycles the survivors took to reassign its role.
See ``docs/runtime.md``, "Agents in their own processes".

Exit codes: 0 success; 1 bad input (a playbook with errors, a failed run); 2 usage
errors.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from stp.errors import CompileError, STPError

__all__ = ["add_arguments", "run", "MAX_AGENTS_DURATION_S", "summarise", "format_summary"]

MAX_AGENTS_DURATION_S = 3600.0
"""The longest ``--duration`` accepted (the limit of ``stp sim``)."""


def _duration(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not (math.isfinite(v) and 0 < v <= MAX_AGENTS_DURATION_S):
        raise argparse.ArgumentTypeError(
            f"expected seconds in (0, {MAX_AGENTS_DURATION_S:g}], got {text!r}")
    return v


def _kill(text: str) -> tuple[int, float]:
    rid, sep, t = text.partition("@")
    try:
        if not sep:
            raise ValueError
        r, s = int(rid), float(t)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected ROBOT@SECONDS (e.g. 3@5), got {text!r}") from None
    if not math.isfinite(s) or s < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative time, got {text!r}")
    return r, s


def _nonneg_int(text: str) -> int:
    try:
        v = int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return v


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp agents``."""
    parser.add_argument("playbook_file", metavar="PLAYBOOK", help="the playbook file to run")
    parser.add_argument("--playbook", default=None, metavar="NAME",
                        help="which playbook of the file (default: the file's own, e.g. "
                             "section5 for section5.stp)")
    parser.add_argument("--robots", type=int, default=5, choices=range(1, 12), metavar="N",
                        help="our robots, ids 1..N, one agent process each (default 5)")
    parser.add_argument("--transport", default="zenoh", choices=("zenoh", "sim"),
                        help="zenoh (default): one process per agent over Zenoh on loopback; "
                             "sim: every agent in this process over the simulated network")
    parser.add_argument("--duration", type=_duration, default=10.0, metavar="SECONDS",
                        help="simulated seconds to run (default 10)")
    parser.add_argument("--scenario", default="attack", choices=("attack", "match"),
                        help="attack (default): the paper's attack against two scripted "
                             "defenders; match: against five scripted opponents")
    parser.add_argument("--zone", type=int, default=1, choices=(1, 2),
                        help="ball zone of the attack (default 1)")
    parser.add_argument("--seed", type=_nonneg_int, default=0, help="the run's seed (default 0)")
    parser.add_argument("--quorum", default="roster", choices=("roster", "heard"),
                        help="quorum mode of the vote (default roster)")
    parser.add_argument("--kill", type=_kill, action="append", default=[], metavar="ID@SECONDS",
                        help="SIGKILL robot ID's agent process once the simulation reaches "
                             "SECONDS (zenoh only; repeatable)")
    parser.add_argument("--deadline", type=_duration, default=0.5, metavar="SECONDS",
                        help="wall time the simulator waits for a tick's commands (default 0.5)")
    parser.add_argument("--intruder", action="store_true",
                        help="add a process that knows the endpoints but no key and floods "
                             "every channel with forged and junk frames and replays (zenoh only)")
    parser.add_argument("--record", metavar="FILE", default=None,
                        help="write a recording with every robot's play, vote, role, tactic "
                             "and state (docs/recording-format.md; `stp replay` shows it)")
    parser.add_argument("--json", action="store_true", help="print the statistics as JSON")


def summarise(run_: Any) -> dict[str, Any]:
    """The statistics of an :class:`~stp.runtime.launcher.AgentsRun` as a JSON-able dict."""
    from collections import Counter

    from stp.runtime.agents_stats import agreement_stats, reassignment, reassignment_bound_cycles
    from stp.runtime.clock import DEFAULT_DECISION_RATE_HZ
    from stp.runtime.liveness import PEER_TIMEOUT_S

    team: Counter[str] = Counter()
    link: Counter[str] = Counter(run_.sim.get("drops", {}))
    for a in run_.agents.values():
        team.update(a.get("team_drops", {}))
        link.update(a.get("link_drops", {}))
    kills = []
    bound = reassignment_bound_cycles(PEER_TIMEOUT_S, DEFAULT_DECISION_RATE_HZ)
    for rid, t in sorted(run_.killed.items()):
        last = int(run_.sim.get("last_answered", {}).get(str(rid), -1))
        ra = reassignment(run_.records, rid, last,
                          [i for i in run_.robots if i not in run_.killed])
        kills.append({"robot": rid, "killed_at_s": t, "last_tick": last, "reassigned_tick": ra.tick,
                      "cycles": ra.cycles, "bound_cycles": bound, "relapses": ra.relapses})
    sim = run_.sim
    return {"playbook": run_.playbook, "transport": run_.transport, "robots": list(run_.robots),
            "simulated_s": sim.get("t_s"), "wall_s": run_.wall_s, "start_s": sim.get("start_s", 0.0),
            "outcome": sim.get("outcome"), "agreement": _agreement(agreement_stats(run_.records)),
            "dropped": {"team": dict(sorted(team.items())), "link": dict(sorted(link.items()))},
            "missed_deadlines": dict(sorted(sim.get("missed", {}).items())), "kills": kills}


def _agreement(st: Any) -> dict[str, Any]:
    return dict(st.as_dict())


def _drops(d: dict[str, int]) -> str:
    return ", ".join(f"{k} {v}" for k, v in d.items() if v) or "none"


def format_summary(s: dict[str, Any], scenario: str, seed: int) -> str:
    """The text report of :func:`summarise`'s dict."""
    a = s["agreement"]
    how = ("1 simulator process + {n} agent processes over Zenoh (tcp on 127.0.0.1, peer mode, "
           "no scouting)" if s["transport"] == "zenoh" else
           "{n} agents in one process over the simulated network").format(n=len(s["robots"]))
    lines = [
        f"stp agents: playbook {s['playbook']}, {how}",
        f"scenario {scenario}, seed {seed}: {s['simulated_s']:.1f} s simulated in "
        f"{s['wall_s']:.1f} s wall (of which {s['start_s']:.1f} s starting); "
        f"outcome {s['outcome'] or 'none'}",
        f"decision cycles: {a['cycles']} tallied; agreed {a['agreed']}, split {a['split']}, "
        f"a play beside the default play {a['mixed']}",
        f"fallbacks to the default play: {a['fallback']} cycles without a majority; "
        f"{a['no_play']} cycles in which no play was voted for",
        "plays adopted by every agent (cycles): "
        + (", ".join(f"{k} {v}" for k, v in a["adopted"].items()) or "none"),
        f"messages dropped: team beacons {_drops(s['dropped']['team'])}; simulator link "
        f"{_drops(s['dropped']['link'])}",
        "deadlines missed: " + (", ".join(f"robot {k}: {v} ticks"
                                          for k, v in s["missed_deadlines"].items()) or "none"),
    ]
    for k in s["kills"]:
        took = ("not reassigned before the end" if k["cycles"] is None
                else f"roles reassigned {k['cycles']} decision cycles after its last command")
        lines.append(f"killed: robot {k['robot']} at {k['killed_at_s']:.1f} s; {took} "
                     f"(bound {k['bound_cycles']}); it held a role again in {k['relapses']} ticks")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run ``stp agents``."""
    from stp.runtime.launcher import run_agents, run_in_process

    try:
        if args.transport == "sim":
            if args.kill or args.intruder:
                print("stp agents: error: --kill and --intruder need --transport zenoh",
                      file=sys.stderr)
                return 2
            r = run_in_process(args.playbook_file, playbook=args.playbook, robots=args.robots,
                               scenario=args.scenario, zone=args.zone, seed=args.seed,
                               duration_s=args.duration, quorum=args.quorum,
                               record=args.record)
        else:
            from stp.runtime.zenoh_transport import zenoh_available

            if not zenoh_available():
                print("stp agents: error: --transport zenoh needs the `zenoh` extra "
                      "(pip install 'stp-toolkit[zenoh]')", file=sys.stderr)
                return 1
            r = run_agents(args.playbook_file, playbook=args.playbook, robots=args.robots,
                           scenario=args.scenario, zone=args.zone, seed=args.seed,
                           duration_s=args.duration, quorum=args.quorum, kills=dict(args.kill),
                           deadline_s=args.deadline, intruder=args.intruder,
                           record=args.record)
    except CompileError as exc:
        from stp.lang.render import render_all

        sys.stderr.write(render_all(exc.diagnostics))
        return 1
    except STPError as exc:
        print(f"stp agents: error: {exc}", file=sys.stderr)
        return 1
    s = summarise(r)
    if args.json:
        print(json.dumps(s, indent=1, sort_keys=True))
    else:
        print(format_summary(s, f"{args.scenario}" + (f" zone {args.zone}"
                                                       if args.scenario == "attack" else ""),
                             args.seed))
    return 0
