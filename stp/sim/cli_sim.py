"""``stp sim [PLAYBOOK] --scenario attack|5v5|11v11|file [--zone 1|2] [--setup FILE]
[--seed N] [--duration SECONDS] [--record FILE] [--png FILE] [--html FILE]``.

Runs a scenario headless and prints a short summary (outcome, events, steps,
real-time factor both by the wall clock and by CPU time, the latter being what
``make bench`` reports); a progress line is shown for long runs when stderr is a
terminal. With ``--duration`` the run lasts that long even after an outcome;
without it an attack ends at its outcome (other scenarios at their time limit),
and every run is capped at ``--max-time`` simulated seconds.

PLAYBOOK: running plays needs the STP runtime, which does not exist yet (a later
issue). A playbook given here is compiled with :mod:`stp.lang` to validate it
(errors: exit 1, diagnostics on stderr); the run then uses the built-in scripted
behaviour, and says so on stderr and in the recording's metadata
(``playbook``, ``playbook_ran: false``).

Exit codes: 0 success; 1 bad input (a playbook with errors, a bad set-up file, an
unwritable output); 2 usage errors (bad options).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from stp.errors import STPError

__all__ = ["add_arguments", "run"]

_PROG = "stp sim"


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text!r}")
    return v


def _seed(text: str) -> int:
    try:
        v = int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer seed, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer seed, got {text!r}")
    return v


def _positive_int(text: str) -> int:
    try:
        v = int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return v


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp sim``."""
    parser.add_argument("playbook", nargs="?", metavar="PLAYBOOK", default=None,
                        help="a playbook to validate (running plays needs the runtime, a later "
                             "issue; the run uses the built-in scripted behaviour)")
    parser.add_argument("--scenario", default="attack", choices=("attack", "5v5", "11v11", "file"),
                        help="attack (default): the paper's attack from a ball zone; 5v5 / 11v11: "
                             "a match; file: the set-up in --setup")
    parser.add_argument("--zone", type=int, default=None, choices=(1, 2),
                        help="ball zone of the attack (default 1)")
    parser.add_argument("--setup", metavar="FILE", default=None,
                        help="JSON set-up file (with --scenario file)")
    parser.add_argument("--seed", type=_seed, default=0, help="the run's seed (default 0)")
    parser.add_argument("--duration", type=_positive_float, default=None, metavar="SECONDS",
                        help="run this long, even after an outcome (default: until the outcome)")
    parser.add_argument("--max-time", type=_positive_float, default=120.0, metavar="SECONDS",
                        help="without --duration, stop after this much simulated time (default 120)")
    parser.add_argument("--record", metavar="FILE", default=None,
                        help="write a recording (gzip'd JSON lines, docs/recording-format.md)")
    parser.add_argument("--record-every", type=_positive_int, default=2, metavar="K",
                        help="record every K-th physics step (default 2, i.e. 50 frames/s)")
    parser.add_argument("--png", metavar="FILE", default=None,
                        help="draw a snapshot (Fig. 4 style) of the moment --png-time")
    parser.add_argument("--png-time", type=float, default=None, metavar="SECONDS",
                        help="the snapshot's time (default: the moment of the outcome, else the end)")
    parser.add_argument("--html", metavar="FILE", default=None,
                        help="write a self-contained HTML replay of the run")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")


def _usage(msg: str) -> int:
    print(f"{_PROG}: error: {msg}", file=sys.stderr)
    return 2


def _check_playbook(path: str) -> tuple[int, str | None]:
    """Compile the playbook; returns (exit code or 0, a description)."""
    try:
        from stp.lang.loader import compile_file
        from stp.lang.render import render_all
    except ImportError:  # pragma: no cover - the language ships with the package
        print(f"{_PROG}: error: the playbook language (stp.lang) is not available", file=sys.stderr)
        return 1, None
    result = compile_file(path)
    if result.diagnostics:
        sys.stderr.write(render_all(result.diagnostics, result.sources))
    if not result.ok:
        print(f"{_PROG}: the playbook `{path}` has errors; not running", file=sys.stderr)
        return 1, None
    names = [p.name for p in result.plays]
    shown = ", ".join(names[:6]) + (", ..." if len(names) > 6 else "")
    return 0, f"{len(names)} play{'s' if len(names) != 1 else ''}" + (f" ({shown})" if names else "")


def _check_output(path: str | None, what: str) -> str | None:
    if path is None:
        return None
    parent = Path(path).resolve().parent
    if not parent.is_dir():
        return f"cannot write the {what} `{path}`: the directory {parent} does not exist"
    if Path(path).is_dir():
        return f"cannot write the {what} `{path}`: it is a directory"
    return None


def run(args: argparse.Namespace) -> int:
    """Run ``stp sim``; returns the exit code."""
    if args.zone is not None and args.scenario != "attack":
        return _usage("--zone only applies to --scenario attack")
    zone = 1 if args.zone is None else args.zone
    if args.scenario == "file" and args.setup is None:
        return _usage("--scenario file needs --setup FILE")
    if args.setup is not None and args.scenario != "file":
        return _usage("--setup is only used with --scenario file")
    if args.png_time is not None and not (math.isfinite(args.png_time) and args.png_time >= 0):
        return _usage(f"--png-time must be a non-negative number of seconds, got {args.png_time}")
    if args.png_time is not None and args.png is None:
        return _usage("--png-time needs --png FILE")
    for path, what in ((args.record, "recording"), (args.png, "snapshot"), (args.html, "replay page")):
        problem = _check_output(path, what)
        if problem:
            print(f"{_PROG}: error: {problem}", file=sys.stderr)
            return 1

    meta: dict[str, str | int | float | bool | None] = {"behaviour": "scripted"}
    if args.playbook is not None:
        code, desc = _check_playbook(args.playbook)
        if code:
            return code
        meta.update({"playbook": args.playbook, "playbook_ran": False})
        if not args.quiet:
            print(f"{_PROG}: playbook `{args.playbook}` compiled: {desc}.\n"
                  f"{_PROG}: note: running plays needs the STP runtime (stp.runtime, a later "
                  f"issue); this run uses the built-in scripted behaviour.", file=sys.stderr)

    try:
        from stp.sim.env import SimEnv
        from stp.sim.runner import run_simulation
        from stp.sim.scenarios import make_scenario

        try:
            scenario = make_scenario(args.scenario, zone=zone, setup=args.setup)
        except ImportError as exc:  # a part of the simulator missing from this install
            print(f"{_PROG}: error: scenario {args.scenario!r} is not available: {exc}",
                  file=sys.stderr)
            return 1
        env = SimEnv(scenario)
        result = run_simulation(
            env,
            seed=args.seed,
            duration_s=args.duration,
            record_path=args.record,
            sample_every=args.record_every,
            keep_frames=args.html is not None,
            snapshot_time_s=args.png_time,
            cap_s=args.max_time,
            meta=meta,
            progress=not args.quiet and sys.stderr.isatty(),
        )
        written: list[str] = []
        if args.record is not None:
            written.append(f"recording {args.record} ({result.frames_recorded} frames)")
        if args.png is not None or args.html is not None:
            from stp.sim.recording import Recording
            from stp.sim.runner import header_for

            header = header_for(env, seed=args.seed, sample_every=args.record_every, meta=meta)
            if args.png is not None:
                from stp.sim.render import render_recording_png

                snap = result.snapshot
                assert snap is not None
                if args.png_time is not None and args.png_time > result.sim_time_s and not args.quiet:
                    print(f"{_PROG}: note: --png-time {args.png_time:g} is past the end of the run "
                          f"(t = {result.sim_time_s:.2f} s); drawing its last moment, "
                          f"t = {snap.t_s:.2f} s", file=sys.stderr)
                render_recording_png(Recording(header, (snap,), ()), args.png)
                written.append(f"snapshot {args.png} (t = {snap.t_s:.2f} s)")
            if args.html is not None:
                from stp.sim.replay_html import write_replay_html

                rec = Recording(header, tuple(result.frames), tuple(result.events),
                                outcome=result.outcome, outcome_time_s=result.outcome_time_s)
                write_replay_html(rec, args.html)
                written.append(f"replay {args.html}")
    except STPError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return 1

    if not args.quiet:
        _summary(args, result, written)
    return 0


def _summary(args: argparse.Namespace, result: object, written: list[str]) -> None:
    from collections import Counter

    from stp.sim.runner import RunResult

    assert isinstance(result, RunResult)
    name = args.scenario + (f" zone {args.zone or 1}" if args.scenario == "attack" else "")
    outcome = result.outcome or "none"
    if result.outcome_time_s is not None:
        outcome += f" at t = {result.outcome_time_s:.2f} s"
    counts = Counter(e.kind for e in result.events)
    ev = ", ".join(f"{k} {n}" for k, n in sorted(counts.items())) or "none"
    rtf = result.real_time_factor
    cpu_rtf = result.cpu_real_time_factor
    print(f"scenario  {name}, seed {result.seed}, behaviour scripted")
    print(f"outcome   {outcome}  (stopped: {result.stop_reason})")
    print(f"events    {len(result.events)}: {ev}")
    goals = Counter(e.team for e in result.events if e.kind == "goal")
    if goals:
        print(f"goals     ours {goals.get('ours', 0)}, theirs {goals.get('theirs', 0)}")
    print(f"steps     {result.steps} ({result.sim_time_s:.2f} s simulated) in "
          f"{result.wall_time_s:.2f} s wall clock, {result.cpu_time_s:.2f} s CPU")
    print(f"speed     {rtf:.0f}x real time by the wall clock, {cpu_rtf:.0f}x by CPU time "
          f"(`make bench` reports CPU time)")
    for w in written:
        print(f"wrote     {w}")
