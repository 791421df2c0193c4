"""``stp sim [PLAYBOOK [--playbook NAME] [--allow-unverified]]
--scenario attack|5v5|11v11|file [--zone 1|2] [--setup FILE [--confirm]] [--seed N]
[--duration SECONDS] [--max-time SECONDS] [--force] [--record FILE]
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

PLAYBOOK: our team runs the playbook, one agent of the runtime per robot over a
simulated network. The simulator imports nothing of the runtime (DESIGN): ``stp``
(:mod:`stp.cli`) hands this module the runtime's factory with
:func:`register_playbook_runner`. The playbook is compiled (errors: exit 1,
diagnostics on stderr; with ``--quiet`` only the errors) and linted as ``stp lint``
would; a playbook with lint errors is refused unless ``--allow-unverified``. Which
playbook of the file runs: ``--playbook NAME``, else the only one the file itself
defines (``section5.stp``: ``section5``; its import defines ``msl_default``). A
set-up file may name a playbook (``"playbook"``); a PLAYBOOK on the command line
wins over it. Recordings carry each robot's play, vote, role, tactic and state.

``--confirm`` (with a set-up file that has ``expect``; ``--setup`` alone implies
``--scenario file``) runs until the situation has settled and says whether the
set-up's finding shows (:mod:`stp.sim.confirm`).

Exit codes: 0 success (with ``--confirm``: confirmed); 1 bad input (a playbook
with errors, a bad set-up file, an unwritable output; with ``--confirm``: not
confirmed); 2 usage errors (bad options; with ``--confirm`` every error that is
not a verdict).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import stp.sim.setup_file  # noqa: F401  (registers the set-up reader for --setup)
from stp.errors import STPError

__all__ = ["MAX_DURATION_S", "MAX_HTML_FRAMES", "add_arguments", "run", "register_playbook_runner",
           "PlaybookRunner"]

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


PlaybookRunner = Callable[..., Any]
"""``runner(path, playbook_name_or_None, allow_unverified=bool, lint=bool)`` (``lint``
false: do not lint, for ``--confirm``) returns an object
with ``policy`` (a :class:`~stp.sim.policy.TeamPolicy` for our team), ``playbook``
(the name that runs), ``plays``, ``team_size`` and ``errors`` (lint errors as text,
when allowed), or raises :class:`~stp.errors.STPError`."""

_RUNNERS: list[PlaybookRunner] = []


def register_playbook_runner(runner: PlaybookRunner) -> None:
    """Make ``stp sim PLAYBOOK`` run playbooks with ``runner`` (``stp.cli`` registers
    the runtime's :func:`stp.runtime.run.playbook_policy`; the last one registered
    is used)."""
    _RUNNERS.append(runner)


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
                        help="a playbook file our team runs (one agent per robot); refused if "
                             "`stp lint` finds errors in it, unless --allow-unverified")
    parser.add_argument("--playbook", dest="playbook_name", metavar="NAME", default=None,
                        help="which playbook of the file runs (default: the only one the file "
                             "itself defines; for playbooks/paper/section5.stp that is "
                             "`section5`, not the imported `msl_default`)")
    parser.add_argument("--allow-unverified", action="store_true",
                        help="run a playbook even if `stp lint` reports errors in it")
    parser.add_argument("--scenario", default=None, choices=("attack", "5v5", "11v11", "file"),
                        help="attack (default): the paper's attack from a ball zone; 5v5 / 11v11: "
                             "a match; file: the set-up in --setup (the default with --setup)")
    parser.add_argument("--zone", type=int, default=None, choices=(1, 2),
                        help="ball zone of the attack (default 1)")
    parser.add_argument("--setup", metavar="FILE", default=None,
                        help="JSON set-up file (implies --scenario file; may name a playbook)")
    parser.add_argument("--confirm", action="store_true",
                        help="with --setup: run until the situation has settled and say whether "
                             "the set-up's finding shows (exit 0 confirmed, 1 not, 2 errors)")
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
    if args.scenario is None:
        args.scenario = "file" if args.setup is not None else "attack"
    if args.zone is not None and args.scenario != "attack":
        return _usage("--zone only applies to --scenario attack")
    zone = 1 if args.zone is None else args.zone
    if args.scenario == "file" and args.setup is None:
        return _usage("--scenario file needs --setup FILE")
    if args.setup is not None and args.scenario != "file":
        return _usage("--setup is only used with --scenario file")
    if args.confirm and args.setup is None:
        return _usage("--confirm needs --setup FILE (a set-up with `expect`, as `stp lint "
                      "--witnesses DIR` writes them)")
    if args.confirm and args.duration is not None:
        return _usage("--confirm runs until the situation has settled; drop --duration")
    if args.png_time is not None and not (math.isfinite(args.png_time) and args.png_time >= 0):
        return _usage(f"--png-time must be a non-negative number of seconds, got {args.png_time}")
    if args.png_time is not None and args.png is None:
        return _usage("--png-time needs --png FILE")
    for opt, value in (("--duration", args.duration), ("--max-time", args.max_time)):
        if value is not None and value > MAX_DURATION_S and not args.force:
            return _usage(f"{opt} {value:g} is over the limit of {MAX_DURATION_S:g} s (one "
                          f"simulated hour); give --force to run that long anyway")
    bad_input = 2 if args.confirm else 1
    problem = _check_outputs(args)
    if problem:
        print(f"{_PROG}: error: {problem}", file=sys.stderr)
        return bad_input

    try:
        from stp.sim.scenarios import make_scenario

        try:
            scenario = make_scenario(args.scenario, zone=zone, setup=args.setup)
        except ImportError as exc:  # a part of the simulator missing from this install
            print(f"{_PROG}: error: scenario {args.scenario!r} is not available: {exc}",
                  file=sys.stderr)
            return bad_input
    except STPError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return bad_input
    expect = getattr(scenario, "expect", None)
    if args.confirm and expect is None:
        print(f"{_PROG}: error: {args.setup}: the set-up has no `expect` (what to confirm); "
              f"`stp lint --witnesses DIR` writes set-ups with one", file=sys.stderr)
        return 2

    playbook = args.playbook
    from_setup = getattr(scenario, "playbook", None)
    if playbook is None and from_setup is not None:
        playbook = from_setup[0]
        if not os.path.isabs(playbook):  # relative to the set-up file's folder
            playbook = os.path.relpath(os.path.join(os.path.dirname(os.path.abspath(args.setup)),
                                                    playbook))
        if args.playbook_name is None:
            args.playbook_name = from_setup[1]
    if args.playbook_name is not None and playbook is None:
        return _usage("--playbook NAME needs a PLAYBOOK file")
    if args.allow_unverified and playbook is None:
        return _usage("--allow-unverified needs a PLAYBOOK file")
    if args.confirm and playbook is None:
        return _usage("--confirm needs a playbook: give PLAYBOOK, or a set-up that names one")

    running = getattr(getattr(scenario, "start", None), "running", None)
    if running is not None and playbook is None:
        print(f"{_PROG}: error: {args.setup}: running.play: the set-up says the team is "
              f"running `{running}`, which needs a playbook's agents: give PLAYBOOK, or a "
              f"set-up that names one", file=sys.stderr)
        return bad_input
    meta: dict[str, str | int | float | bool | None] = {"behaviour": "scripted"}
    team: Any = None
    behaviour = "scripted"
    if playbook is not None:
        code, desc = _check_playbook(playbook, args.quiet)
        if code:
            return bad_input
        if not _RUNNERS:
            print(f"{_PROG}: error: running a playbook needs the STP runtime glue, which "
                  f"`stp` (stp.cli) registers; run this through the `stp` command",
                  file=sys.stderr)
            return bad_input
        try:
            # --confirm shows one of the checker's findings: its playbook has findings by
            # construction, so it is not linted again (nor refused)
            team = _RUNNERS[-1](playbook, args.playbook_name,
                                allow_unverified=args.allow_unverified or args.confirm,
                                lint=not args.confirm)
        except STPError as exc:
            print(f"{_PROG}: error: {exc}", file=sys.stderr)
            return bad_input
        if running is not None and running not in team.plays[:-1 if team.has_default else None]:
            print(f"{_PROG}: error: {args.setup}: running.play: `{running}` is not a play of "
                  f"playbook `{team.playbook}` ({', '.join(team.plays)}; not its default "
                  f"play, which is no play the team adopts)", file=sys.stderr)
            return bad_input
        behaviour = f"agents (playbook `{team.playbook}` of {playbook})"
        meta.update({"behaviour": "agents", "playbook": playbook,
                     "playbook_name": team.playbook, "playbook_ran": True,
                     "verified": not team.errors and not args.confirm})
        if not args.quiet:
            print(f"{_PROG}: playbook `{playbook}` compiled: {desc}; running `{team.playbook}` "
                  f"({', '.join(team.plays)}), one agent per robot", file=sys.stderr)
            if team.errors:
                sys.stderr.write(team.errors)
                print(f"{_PROG}: warning: running `{playbook}` unverified: `stp lint` reports "
                      f"the errors above (--allow-unverified)", file=sys.stderr)
            n_own = len(scenario.own_ids)
            if n_own > team.team_size:
                print(f"{_PROG}: note: the playbook's vocabulary has teams of {team.team_size}; "
                      f"the scenario has {n_own} robots of ours: plays are run with the first "
                      f"{team.team_size} (docs/semantics.md, play robots), the others get no role",
                      file=sys.stderr)

    try:
        from stp.sim.env import SimEnv
        from stp.sim.runner import DEFAULT_CAP_S, run_simulation

        env = SimEnv(scenario) if team is None else SimEnv(scenario, own_policy=team.policy)
        if args.confirm:
            return _confirm(args, env, expect, meta, behaviour)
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
                _summary(args, result, written, behaviour)
            print(f"{_PROG}: error: {exc}", file=sys.stderr)
            return 1
    except STPError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return bad_input
    except KeyboardInterrupt:
        print(f"\n{_PROG}: interrupted" + (f"; the recording {args.record} ends with "
              f"'aborted'" if args.record else ""), file=sys.stderr)
        return 130
    except MemoryError:
        print(f"{_PROG}: error: out of memory; run shorter, or record with a larger "
              f"--record-every", file=sys.stderr)
        return 1

    if not args.quiet:
        _summary(args, result, written, behaviour)
    return 0


def _confirm(args: argparse.Namespace, env: Any, expect: Any,
             meta: dict[str, str | int | float | bool | None], behaviour: str) -> int:
    """``--confirm``: the verdict (0 confirmed, 1 not), then the outputs asked for, of
    the same run up to the moment the verdict was read."""
    from stp.sim.confirm import confirm_run
    from stp.sim.runner import run_simulation

    try:
        res = confirm_run(env, expect, seed=args.seed)
    except ValueError as exc:
        print(f"{_PROG}: error: {exc}", file=sys.stderr)
        return 2
    check = expect.get("check")
    print(f"set-up    {args.setup}" + (f" ({check})" if check else "") + f", seed {args.seed}")
    print(f"team      {behaviour}")
    if res.settled_at_s is not None:
        hold = (f"hold timers run out by t = {res.settle_s:g} s" if res.settle_s > 0
                else "hold timers already run out")
        print(f"settled   {hold}; cycle {res.settled_cycle} voted at t = {res.settled_at_s:.2f} s, "
              f"decided at t = {res.decided_at_s:.2f} s")
    else:
        print(f"settled   no: no decision cycle was tallied by t = {res.end_s:.2f} s")
    for r in res.results:
        print(f"{'  ok' if r.holds else '  NOT':<10}{r.detail}")
    print("result    " + ("confirmed: the finding shows in the simulator" if res.confirmed
                          else "not confirmed: the finding does not show in the simulator"))
    if args.record is not None or args.html is not None or args.png is not None:
        meta = {**meta, "confirm": "confirmed" if res.confirmed else "not confirmed"}
        try:
            result = run_simulation(env, seed=args.seed, duration_s=max(res.end_s, env.dt_s),
                                    record_path=args.record, sample_every=args.record_every,
                                    keep_frames=args.html is not None,
                                    snapshot_time_s=args.png_time, meta=meta)
            written: list[str] = []
            _write_outputs(args, env, result, meta, written)
        except STPError as exc:
            print(f"{_PROG}: error: {exc}", file=sys.stderr)
            return 2
        for w in written:
            print(f"wrote     {w}")
    return 0 if res.confirmed else 1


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


def _summary(args: argparse.Namespace, result: object, written: list[str],
             behaviour: str = "scripted") -> None:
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
    print(f"scenario  {name}, seed {result.seed}, behaviour {behaviour}")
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
