"""``stp replay FILE [--html OUT] [--png OUT [--time SECONDS]] [--info]``.

Turns a recording (see ``docs/recording-format.md``) into a self-contained HTML
replay page and/or a PNG snapshot of one moment, or prints what it holds.
A corrupt, truncated or foreign file is reported with its name and the problem
(exit 1); bad options exit 2.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from typing import TYPE_CHECKING

from stp.errors import STPError

if TYPE_CHECKING:
    from stp.sim.recording import Recording

__all__ = ["add_arguments", "run"]

_PROG = "stp replay"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``stp replay``."""
    parser.add_argument("file", metavar="FILE", help="a recording written by `stp sim --record`")
    parser.add_argument("--html", metavar="OUT", default=None,
                        help="write a self-contained HTML replay page")
    parser.add_argument("--png", metavar="OUT", default=None, help="draw a snapshot of one moment")
    parser.add_argument("--time", type=float, default=None, metavar="SECONDS",
                        help="the snapshot's time (default: the last frame)")
    parser.add_argument("--allow-truncated", action="store_true",
                        help="replay a truncated recording up to its last good line")
    parser.add_argument("--info", action="store_true", help="print what the recording holds")


def _outcome_text(rec: Recording) -> str:
    if not rec.outcome_known:
        why = ("a version-1 file does not record it" if rec.header.version < 2
               else "the file ends without its end line")
        return f"unknown ({why})"
    if rec.outcome is None:
        return "none reached"
    return f"{rec.outcome} at t = {rec.outcome_time_s:.2f} s"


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
    from stp.sim.recording import load_recording

    try:
        rec = load_recording(args.file, allow_truncated=args.allow_truncated)
        if not rec.frames:
            print(f"{_PROG}: error: {args.file}: the recording has no frames", file=sys.stderr)
            return 1
        if not rec.complete:
            print(f"{_PROG}: warning: {args.file}: the run is incomplete (aborted or truncated)",
                  file=sys.stderr)
        if args.info:
            h = rec.header
            kinds = Counter(e.kind for e in rec.events)
            print(f"recording {args.file}: format version {h.version}, scenario {h.scenario}, "
                  f"seed {h.seed}")
            print(f"  {len(rec.frames)} frames, {rec.frames[0].t_s:.2f} to {rec.frames[-1].t_s:.2f} s "
                  f"(dt {h.dt_s} s, every {h.sample_every} steps); ours {list(h.own_ids)}, "
                  f"theirs {list(h.opponent_ids)}")
            print(f"  {len(rec.events)} events: "
                  + (", ".join(f"{k} {n}" for k, n in sorted(kinds.items())) or "none"))
            print(f"  outcome: {_outcome_text(rec)}")
            if h.meta:
                print("  meta: " + ", ".join(f"{k}={v}" for k, v in h.meta.items()))
        if args.html is not None:
            from stp.sim.replay_html import write_replay_html

            write_replay_html(rec, args.html)
            print(f"wrote {args.html} ({len(rec.frames)} frames, {rec.duration_s:.2f} s)")
        if args.png is not None:
            from stp.sim.render import render_recording_png

            end = rec.frames[-1].t_s
            if args.time is not None and args.time > end:
                print(f"{_PROG}: note: --time {args.time:g} is past the end of the recording "
                      f"(t = {end:.2f} s); drawing its last frame, t = {end:.2f} s",
                      file=sys.stderr)
            render_recording_png(rec, args.png, time_s=args.time)
            t = end if args.time is None else rec.frame_at(args.time).t_s
            print(f"wrote {args.png} (t = {t:.2f} s)")
    except STPError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return 1
    return 0
