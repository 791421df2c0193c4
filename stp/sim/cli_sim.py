"""``stp sim [PLAYBOOK] --scenario attack|5v5|11v11|file [--zone 1|2] [--setup FILE]
[--seed N] [--duration SECONDS] [--max-time SECONDS] [--force] [--record FILE]
[--png FILE.png [--png-time SECONDS]] [--html FILE] [--quiet]``.

Runs a scenario headless and prints a short summary (outcome, events, steps,
real-time factor both by the wall clock and by CPU time, and why these differ
from ``make bench``'s figure). On a terminal a progress bar with the time left is
drawn on stderr; when stderr is not a terminal, or with ``--quiet``, nothing is.
With ``--duration`` the run lasts that long even after an outcome; without it a
run ends at its outcome or at its scenario's time limit (the attack 60 s, the
matches 600 s; 120 s for a set-up file without one), or earlier at ``--max-time``.
Durations over :data:`MAX_DURATION_S` are refused unless ``--force`` is given.

Every output path (``--record``, ``--png``, ``--html``) is checked before the run
starts: a path that cannot be written is an error at once, worded
``PATH: cannot write the WHAT: REASON`` like a failure while writing.

PLAYBOOK: running plays needs the STP runtime, which does not exist yet (a later
issue). A playbook given here is compiled with :mod:`stp.lang` to validate it
(errors: exit 1, diagnostics on stderr; with ``--quiet`` only the errors); the
run then uses the built-in scripted behaviour, and says so on stderr and in the
recording's metadata (``playbook``, ``playbook_ran: false``).

Exit codes: 0 success; 1 bad input (a playbook with errors, a bad set-up file, an
unwritable output); 2 usage errors (bad options).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import Any

from stp.errors import STPError

__all__ = ["MAX_DURATION_S", "MAX_HTML_FRAMES", "add_arguments", "run"]

_PROG = "stp sim"

MAX_DURATION_S = 3600.0
"""The longest ``--duration`` / ``--max-time`` accepted without ``--force``: one
simulated hour, six 600 s matches. An estimate of what stays safe, from measured
sizes at the default 50 frames/s: a recording takes about 17 KB per simulated
second for the attack, 31 KB for the 5 v 5 match and 72 KB for 11 v 11, so an
hour is 60 to 260 MB on disk; the 11 v 11 scene (about 20x real time by CPU time
on the development VM) needs some 3 minutes of CPU for it. A mistyped duration
(``1e12``) is refused instead of filling the disk."""

MAX_HTML_FRAMES = 60_000
"""The most frames an HTML replay holds (20 minutes at 50 frames/s): the page
embeds every frame and a browser keeps them all in memory."""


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
    parser.add_argument("--max-time", type=_positive_float, default=None, metavar="SECONDS",
                        help="without --duration, stop after this much simulated time at the "
                             "latest (default: the scenario's own limit: attack 60 s, 5v5 and "
                             "11v11 600 s, a set-up file its time_limit_s or 120 s)")
    parser.add_argument("--force", action="store_true",
                        help=f"accept a --duration or --max-time over {MAX_DURATION_S:g} s")
    parser.add_argument("--record", metavar="FILE", default=None,
                        help="write a recording (gzip'd JSON lines, docs/recording-format.md)")
    parser.add_argument("--record-every", type=_positive_int, default=2, metavar="K",
                        help="record every K-th physics step (default 2, i.e. 50 frames/s)")
    parser.add_argument("--png", metavar="FILE.png", default=None,
                        help="draw a PNG snapshot (Fig. 4 style) of the moment --png-time; "
                             "the name must end in .png")
    parser.add_argument("--png-time", type=float, default=None, metavar="SECONDS",
                        help="the snapshot's time (default: the moment of the outcome, else the end)")
    parser.add_argument("--html", metavar="FILE", default=None,
                        help="write a self-contained HTML replay of the run")
    parser.add_argument("--quiet", action="store_true",
                        help="print nothing but errors (no summary, notes, warnings or progress)")


def _usage(msg: str) -> int:
    print(f"{_PROG}: error: {msg}", file=sys.stderr)
    return 2


def _check_playbook(path: str, quiet: bool) -> tuple[int, str | None]:
    """Compile the playbook; returns (exit code or 0, a description). With ``quiet``
    only the error diagnostics are printed."""
    try:
        from stp.lang.loader import compile_file
        from stp.lang.render import render_all
    except ImportError:  # pragma: no cover - the language ships with the package
        print(f"{_PROG}: error: the playbook language (stp.lang) is not available", file=sys.stderr)
        return 1, None
    from stp.diagnostics import Severity

    result = compile_file(path)
    shown_diags = [d for d in result.diagnostics if not quiet or d.severity >= Severity.ERROR]
    if shown_diags:
        sys.stderr.write(render_all(shown_diags, result.sources))
    if not result.ok:
        print(f"{_PROG}: the playbook `{path}` has errors; not running", file=sys.stderr)
        return 1, None
    names = [p.name for p in result.plays]
    shown = ", ".join(names[:6]) + (", ..." if len(names) > 6 else "")
    return 0, f"{len(names)} play{'s' if len(names) != 1 else ''}" + (f" ({shown})" if names else "")


def _check_outputs(args: argparse.Namespace) -> str | None:
    """The first problem with an output path, before anything runs."""
    from stp.sim._outputs import check_extension, check_writable

    if args.png is not None:
        bad = check_extension(args.png, "snapshot", ".png", "a PNG image")
        if bad is not None:
            return str(bad)
    outs = [(p, w) for p, w in ((args.record, "recording"), (args.png, "snapshot"),
                                (args.html, "replay page")) if p is not None]
    resolved = [Path(p).resolve() for p, _ in outs]
    if len(set(resolved)) < len(resolved):
        return "two outputs name the same file: " + ", ".join(p for p, _ in outs)
    for path, what in outs:
        problem = check_writable(path, what)
        if problem is not None:
            return str(problem)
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
    for opt, value in (("--duration", args.duration), ("--max-time", args.max_time)):
        if value is not None and value > MAX_DURATION_S and not args.force:
            return _usage(f"{opt} {value:g} is over the limit of {MAX_DURATION_S:g} s (one "
                          f"simulated hour); give --force to run that long anyway")
    problem = _check_outputs(args)
    if problem:
        print(f"{_PROG}: error: {problem}", file=sys.stderr)
        return 1

    meta: dict[str, str | int | float | bool | None] = {"behaviour": "scripted"}
    if args.playbook is not None:
        code, desc = _check_playbook(args.playbook, args.quiet)
        if code:
            return code
        meta.update({"playbook": args.playbook, "playbook_ran": False})
        if not args.quiet:
            print(f"{_PROG}: playbook `{args.playbook}` compiled: {desc}.\n"
                  f"{_PROG}: note: running plays needs the STP runtime (stp.runtime, a later "
                  f"issue); this run uses the built-in scripted behaviour.", file=sys.stderr)

    try:
        from stp.sim.env import SimEnv
        from stp.sim.runner import DEFAULT_CAP_S, run_simulation
        from stp.sim.scenarios import make_scenario

        try:
            scenario = make_scenario(args.scenario, zone=zone, setup=args.setup)
        except ImportError as exc:  # a part of the simulator missing from this install
            print(f"{_PROG}: error: scenario {args.scenario!r} is not available: {exc}",
                  file=sys.stderr)
            return 1
        env = SimEnv(scenario)
        limit = getattr(scenario, "time_limit_s", None)
        cap = args.max_time if args.max_time is not None else (
            DEFAULT_CAP_S if limit is None else limit)
        horizon = args.duration if args.duration is not None else (
            cap if limit is None else min(cap, limit))
        frames = horizon / (env.dt_s * args.record_every)
        if args.html is not None and frames > MAX_HTML_FRAMES:
            return _usage(f"an HTML replay of {horizon:g} s at --record-every "
                          f"{args.record_every} would hold {frames:.0f} frames, over the "
                          f"{MAX_HTML_FRAMES} a page can play; raise --record-every or run "
                          f"shorter")
        bar = _ProgressBar.for_terminal(horizon, quiet=args.quiet)
        try:
            result = run_simulation(
                env,
                seed=args.seed,
                duration_s=args.duration,
                record_path=args.record,
                sample_every=args.record_every,
                keep_frames=args.html is not None,
                snapshot_time_s=args.png_time,
                cap_s=cap,
                meta=meta,
                on_progress=None if bar is None else bar.update,
            )
        finally:
            if bar is not None:
                bar.close()
        written: list[str] = []
        try:
            _write_outputs(args, env, result, meta, written)
        except STPError as exc:  # the run is done: keep its summary, then say what failed
            if not args.quiet:
                _summary(args, result, written)
            print(f"{_PROG}: error: {exc}", file=sys.stderr)
            return 1
    except STPError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\n{_PROG}: interrupted" + (f"; the recording {args.record} ends with "
              f"'aborted'" if args.record else ""), file=sys.stderr)
        return 130
    except MemoryError:
        print(f"{_PROG}: error: out of memory; run shorter, or record with a larger "
              f"--record-every", file=sys.stderr)
        return 1

    if not args.quiet:
        _summary(args, result, written)
    return 0


def _write_outputs(args: argparse.Namespace, env: Any, result: Any,
                   meta: dict[str, str | int | float | bool | None], written: list[str]) -> None:
    """Write the snapshot and the replay page of a finished run (the recording was
    streamed during it), appending what was written to ``written``."""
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
            render_recording_png(Recording(header, (snap,), (), outcome=result.outcome,
                                           outcome_time_s=result.outcome_time_s), args.png)
            written.append(f"snapshot {args.png} (t = {snap.t_s:.2f} s)")
        if args.html is not None:
            from stp.sim.replay_html import write_replay_html

            rec = Recording(header, tuple(result.frames), tuple(result.events),
                            outcome=result.outcome, outcome_time_s=result.outcome_time_s)
            write_replay_html(rec, args.html)
            written.append(f"replay {args.html}")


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
    from stp.sim._machine import machine_description

    extra = [w for w, on in (("writing the recording", args.record is not None),
                             ("keeping every frame for --html", args.html is not None)) if on]
    print(f"speed     {rtf:.0f}x real time by the wall clock, {cpu_rtf:.0f}x by CPU time, "
          f"on {machine_description()}")
    print("          why `make bench` prints more: this figure includes "
          + ", ".join([f"taking a frame every {args.record_every} steps (true state and "
                       f"annotations)", *extra])
          + ";\n          `make bench` times env.step() alone (CPU time, no frames, best of 3 "
            "runs of several seeds)")
    for w in written:
        print(f"wrote     {w}")


class _ProgressBar:
    """A tqdm bar over simulated seconds, with the real-time factor and the time
    left; drawn on stderr only when stderr is a terminal."""

    MIN_INTERVAL_S = 0.5
    """Redraw at most this often."""

    def __init__(self, horizon_s: float) -> None:
        from tqdm import tqdm

        self._t0 = time.perf_counter()
        self._done = 0.0
        self._bar = tqdm(total=round(horizon_s, 2), unit="s", unit_scale=False, file=sys.stderr,
                         desc=f"{_PROG}: simulated", leave=False, dynamic_ncols=True,
                         mininterval=self.MIN_INTERVAL_S,
                         postfix="speed not yet measured",
                         bar_format="{desc} {n:.0f}/{total:.0f} s |{bar}| {percentage:3.0f}%"
                                    "{postfix}, {remaining} left")

    @classmethod
    def for_terminal(cls, horizon_s: float, *, quiet: bool) -> _ProgressBar | None:
        """A bar if one should be drawn: not with ``quiet``, only on a terminal, and
        only for runs long enough to need one (over 10 simulated seconds)."""
        if quiet or not sys.stderr.isatty() or horizon_s <= 10:
            return None
        return cls(horizon_s)

    def update(self, sim_time_s: float, horizon_s: float) -> None:
        """Advance to ``sim_time_s`` (the runner calls this every 100 steps)."""
        step = sim_time_s - self._done
        self._done = sim_time_s
        elapsed = time.perf_counter() - self._t0
        if elapsed > 0:
            self._bar.set_postfix_str(f"{sim_time_s / elapsed:.0f}x real time", refresh=False)
        self._bar.update(step)

    def close(self) -> None:
        """Remove the bar from the terminal."""
        self._bar.close()
