"""``stp replay FILE [--html OUT] [--png OUT [--time SECONDS]] [--info]``.

Turns a recording (see ``docs/recording-format.md``) into a self-contained HTML
replay page and/or a PNG snapshot of one moment, or prints what it holds.
A corrupt, truncated or foreign file is reported with its name and the problem
(exit 1); bad options exit 2. ``--info`` and ``--png`` read the recording one
frame at a time, so a recording of any length (gigabytes) needs little memory;
``--html`` embeds every frame in the page and refuses recordings of more than
:data:`stp.sim.cli_sim.MAX_HTML_FRAMES` frames. Output paths are checked before
the recording is read.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from typing import TYPE_CHECKING

from stp.errors import STPError

if TYPE_CHECKING:
    from stp.sim.recording import Recording, RecordingSummary

__all__ = ["add_arguments", "run"]

_PROG = "stp replay"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp replay``."""
    parser.add_argument("file", metavar="FILE", help="a recording written by `stp sim --record`")
    parser.add_argument("--html", metavar="OUT", default=None,
                        help="write a self-contained HTML replay page")
    parser.add_argument("--png", metavar="OUT.png", default=None,
                        help="draw a PNG snapshot of one moment (the name must end in .png)")
    parser.add_argument("--time", type=float, default=None, metavar="SECONDS",
                        help="the snapshot's time (default: the last frame)")
    parser.add_argument("--allow-truncated", action="store_true",
                        help="replay a truncated recording up to its last good line")
    parser.add_argument("--info", action="store_true", help="print what the recording holds")


def _outcome_text(rec: Recording | RecordingSummary) -> str:
    if not rec.outcome_known:
        why = ("a version-1 file does not record it" if rec.header.version < 2
               else "the file ends without its end line")
        return f"unknown ({why})"
    if rec.outcome is None:
        return "none reached"
    return f"{rec.outcome} at t = {rec.outcome_time_s:.2f} s"


def _summary_of(rec: Recording, time_s: float | None) -> RecordingSummary:
    """The summary of a recording already in memory (as a scan would give it)."""
    from stp.sim.recording import RecordingSummary

    kinds = Counter(e.kind for e in rec.events)
    frame = None
    if rec.frames:
        frame = rec.frames[-1] if time_s is None else rec.frame_at(time_s)
    return RecordingSummary(
        header=rec.header, frames=len(rec.frames), events=len(rec.events),
        event_counts=dict(sorted(kinds.items())),
        first_t_s=rec.frames[0].t_s if rec.frames else None,
        last_t_s=rec.frames[-1].t_s if rec.frames else None, frame=frame,
        complete=rec.complete, source=rec.source, outcome=rec.outcome,
        outcome_time_s=rec.outcome_time_s, outcome_known=rec.outcome_known)


def _print_info(path: str, s: RecordingSummary) -> None:
    h = s.header
    print(f"recording {path}: format version {h.version}, scenario {h.scenario}, seed {h.seed}")
    print(f"  {s.frames} frames, {s.first_t_s:.2f} to {s.last_t_s:.2f} s "
          f"(dt {h.dt_s} s, every {h.sample_every} steps); ours {list(h.own_ids)}, "
          f"theirs {list(h.opponent_ids)}")
    print(f"  {s.events} events: "
          + (", ".join(f"{k} {n}" for k, n in s.event_counts.items()) or "none"))
    print(f"  outcome: {_outcome_text(s)}")
    if h.meta:
        print("  meta: " + ", ".join(f"{k}={v}" for k, v in h.meta.items()))


def run(args: argparse.Namespace) -> int:
    """Run ``stp replay``; returns the exit code."""
    if args.html is None and args.png is None and not args.info:
        print(f"{_PROG}: error: nothing to do: give --html OUT, --png OUT or --info",
              file=sys.stderr)
        return 2
    if args.time is not None and (args.png is None or not math.isfinite(args.time)):
        print(f"{_PROG}: error: --time needs --png OUT and a finite number of seconds",
              file=sys.stderr)
        return 2
    if args.time is not None and args.time < 0:
        print(f"{_PROG}: error: --time must be a non-negative number of seconds, got {args.time}",
              file=sys.stderr)
        return 2
    from stp.sim._outputs import check_extension, check_writable
    from stp.sim.cli_sim import MAX_HTML_FRAMES
    from stp.sim.recording import load_recording, scan_recording

    for out, what in ((args.png, "snapshot"), (args.html, "replay page")):
        problem = None
        if out is not None and what == "snapshot":
            problem = check_extension(out, what, ".png", "a PNG image")
        if out is not None and problem is None:
            problem = check_writable(out, what)
        if problem is not None:
            print(f"{_PROG}: error: {problem}", file=sys.stderr)
            return 1
    try:
        rec: Recording | None = None
        if args.html is not None:  # a page holds every frame: load them, up to a limit
            rec = load_recording(args.file, allow_truncated=args.allow_truncated,
                                 max_frames=MAX_HTML_FRAMES)
            summary = _summary_of(rec, args.time)
        else:  # --info and --png read the file one frame at a time
            summary = scan_recording(args.file, allow_truncated=args.allow_truncated,
                                     time_s=args.time)
        if summary.frames == 0 or summary.frame is None:
            print(f"{_PROG}: error: {args.file}: the recording has no frames", file=sys.stderr)
            return 1
        if not summary.complete:
            print(f"{_PROG}: warning: {args.file}: the run is incomplete (aborted or truncated)",
                  file=sys.stderr)
        if args.info:
            _print_info(args.file, summary)
        if rec is not None:
            from stp.sim.replay_html import write_replay_html

            write_replay_html(rec, args.html)
            print(f"wrote {args.html} ({len(rec.frames)} frames, {rec.duration_s:.2f} s)")
        if args.png is not None:
            from stp.sim.render import render_recording_png

            end = summary.last_t_s
            assert end is not None
            if args.time is not None and args.time > end:
                print(f"{_PROG}: note: --time {args.time:g} is past the end of the recording "
                      f"(t = {end:.2f} s); drawing its last frame, t = {end:.2f} s",
                      file=sys.stderr)
            render_recording_png(summary.snapshot(), args.png)
            print(f"wrote {args.png} (t = {summary.frame.t_s:.2f} s)")
    except STPError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return 1
    except MemoryError:
        print(f"{_PROG}: error: {args.file}: out of memory reading the recording", file=sys.stderr)
        return 1
    return 0
