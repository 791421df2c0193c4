"""Run a scenario headless, optionally recording it: the loop behind ``stp sim``.

:func:`run_simulation` steps a :class:`~stp.sim.env.SimEnv` for a fixed duration
(even past the outcome) or until the scenario's outcome (or its time limit, or a
cap), streams frames and referee events to a recording, keeps the frame for a
snapshot, and measures the real-time factor.

Annotations: a team policy may expose ``annotations(env, team) -> Mapping[int,
Mapping[str, scalar]]`` (per robot id: role, play, vote, tactic state, predicate
values, ``target_x``/``target_y``, ``zone`` ...); when it does, they are recorded
with every frame. The runtime's policy will fill them in; the scripted ones may.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from stp.errors import ConfigError
from stp.geometry import Zone
from stp.sim.recording import (
    FIELD_KEYS,
    Annotations,
    Frame,
    RecordedEvent,
    RecordingHeader,
    RecordingWriter,
    Scalar,
)

if TYPE_CHECKING:
    from stp.sim.env import SimEnv

__all__ = ["DEFAULT_CAP_S", "RunResult", "recorded_event", "header_for", "run_simulation"]

DEFAULT_CAP_S = 120.0
"""Without a duration, a run stops at its outcome, its scenario's time limit, or
after this many simulated seconds, whichever comes first."""


@dataclass(slots=True)
class RunResult:
    """What a run did."""

    seed: int
    steps: int
    sim_time_s: float
    wall_time_s: float
    outcome: str | None
    outcome_time_s: float | None
    events: list[RecordedEvent]
    frames_recorded: int = 0
    frames: list[Frame] = field(default_factory=list)
    snapshot: Frame | None = None
    stop_reason: str = "duration"
    cpu_time_s: float = 0.0
    """Process CPU time of the run (``time.process_time``), as ``make bench`` measures."""

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf

    @property
    def cpu_real_time_factor(self) -> float:
        """Simulated seconds per CPU second (the figure ``make bench`` prints)."""
        return self.sim_time_s / self.cpu_time_s if self.cpu_time_s > 0 else math.inf


def recorded_event(ev: Any) -> RecordedEvent:
    """A referee event (:class:`stp.sim.referee.Event`) as a recording event."""
    kind = ev.kind
    data = {str(k): v for k, v in dict(getattr(ev, "data", {}) or {}).items()}
    team = ev.team
    return RecordedEvent(
        t_s=float(ev.t_s),
        kind=str(getattr(kind, "value", kind)),
        team=None if team is None else str(getattr(team, "value", team)),
        robots=tuple(int(r) for r in ev.robots),
        data=data,
    )


def _scenario_zones(env: SimEnv) -> dict[str, Zone]:
    """Zones worth shading for this scenario: the paper's ball zones for an attack,
    plus those of a team policy with a ``zones(env, team) -> Mapping[str, Zone]``
    hook (field frame; the names its ``zone`` annotations use)."""
    from stp.sim.scenarios import ZONE_1, ZONE_2, Attack

    out: dict[str, Zone] = {}
    if isinstance(env.scenario, Attack):
        out = {"ballZone1": ZONE_1, "ballZone2": ZONE_2}
    pols = getattr(env, "policies", None) or getattr(env, "_policies", {})
    for team, pol in pols.items():
        hook = getattr(pol, "zones", None)
        if callable(hook):
            out.update({str(k): z for k, z in dict(hook(env, team)).items()})
    return out


def header_for(env: SimEnv, *, seed: int, sample_every: int,
               meta: Mapping[str, Scalar] | None = None) -> RecordingHeader:
    """The recording header describing ``env``'s run with ``seed``."""
    from stp.sim.teams import Team

    fld = env.field.to_dict()
    missing = [k for k in FIELD_KEYS if k not in fld]
    if missing:
        raise ConfigError(f"field geometry lacks {', '.join(missing)}")
    sc = env.scenario
    name = sc.name
    zone = getattr(sc, "zone", None)
    if isinstance(zone, int) and name == "attack":
        name = f"attack-zone{zone}"
    return RecordingHeader(
        scenario=name,
        own_ids=env.robot_ids(Team.OURS),
        opponent_ids=env.robot_ids(Team.THEIRS),
        dt_s=env.dt_s,
        sample_every=sample_every,
        seed=seed,
        field=fld,
        zones=_scenario_zones(env),
        meta=dict(meta or {}),
    )


def _annotator(env: SimEnv) -> Callable[[], tuple[Annotations, Annotations]]:
    from stp.sim.teams import Team

    # SimEnv keeps its policies private; a public ``policies`` mapping wins if it exists
    pols = getattr(env, "policies", None) or getattr(env, "_policies", {})
    hooks = {t: getattr(p, "annotations", None) for t, p in pols.items()}

    def annotate() -> tuple[Annotations, Annotations]:
        out: list[Annotations] = []
        for team in (Team.OURS, Team.THEIRS):
            hook = hooks.get(team)
            out.append(dict(hook(env, team)) if callable(hook) else {})
        return out[0], out[1]

    return annotate


def run_simulation(
    env: SimEnv,
    *,
    seed: int,
    duration_s: float | None = None,
    record_path: str | os.PathLike[str] | None = None,
    sample_every: int = 2,
    keep_frames: bool = False,
    snapshot_time_s: float | None = None,
    cap_s: float = DEFAULT_CAP_S,
    meta: Mapping[str, Scalar] | None = None,
    progress: bool = False,
    on_progress: Callable[[float, float], None] | None = None,
    annotate: Callable[[SimEnv], tuple[Annotations, Annotations]] | None = None,
) -> RunResult:
    """Reset ``env`` with ``seed`` and run it.

    With ``duration_s`` the run lasts exactly that long (rounded to whole steps),
    outcome or not; without it, it stops at the outcome, the scenario's time limit
    or ``cap_s``. Frames (every ``sample_every``-th step, plus the last step) go to
    ``record_path`` if given and to ``RunResult.frames`` if ``keep_frames``; the
    frame at ``snapshot_time_s`` is kept as ``snapshot`` (default: the step at which
    the outcome was reached, or the last step if there was none).
    ``progress`` writes a progress line to stderr (callers pass it only on a TTY);
    ``on_progress(sim_time_s, horizon_s)``, if given, is called every 100 steps
    (``stp sim`` draws its progress bar with it).
    ``annotate(env) -> (ours, theirs)`` supplies each frame's annotations; by default
    they come from the team policies' ``annotations(env, team)`` hooks, if any.
    """
    if duration_s is not None and not (math.isfinite(duration_s) and duration_s > 0):
        raise ConfigError(f"duration must be a positive number of seconds, got {duration_s}")
    if sample_every < 1:
        raise ConfigError(f"sample_every must be >= 1, got {sample_every}")
    env.reset(seed=seed)
    dt = env.dt_s
    limit = getattr(env.scenario, "time_limit_s", None)
    if duration_s is not None:
        max_steps = max(1, round(duration_s / dt))
    else:
        horizon = cap_s if limit is None else min(limit, cap_s)
        max_steps = max(1, round(horizon / dt))
    header = header_for(env, seed=seed, sample_every=sample_every, meta=meta)
    writer = RecordingWriter(record_path, header) if record_path is not None else None
    annotations = _annotator(env) if annotate is None else (lambda: annotate(env))
    result = RunResult(seed, 0, 0.0, 0.0, None, None, [])
    snap_step = None if snapshot_time_s is None else max(0, round(snapshot_time_s / dt))

    def take() -> Frame:
        ours, theirs = annotations()
        return Frame(env.true_state(), ours, theirs)

    records = writer is not None or keep_frames
    t0 = time.perf_counter()
    c0 = time.process_time()
    next_progress = t0 + 0.5
    try:
        first = take()
        if writer is not None:
            writer.write_frame(first)
        if keep_frames:
            result.frames.append(first)
        result.frames_recorded = 1
        if snap_step == 0:
            result.snapshot = first
        step = 0
        stop = "duration" if duration_s is not None else "cap"
        while step < max_steps:
            r = env.step()
            step = r.step
            for ev in r.events:
                rev = recorded_event(ev)
                result.events.append(rev)
                if writer is not None:
                    writer.write_event(rev)
            decided = r.outcome is not None and result.outcome is None
            if decided:
                result.outcome, result.outcome_time_s = r.outcome, r.t_s
                if writer is not None:
                    writer.set_outcome(r.outcome, r.t_s)
            done = duration_s is None and (r.terminated or r.truncated)
            last = done or step >= max_steps
            # frames are built only for a reader: the recording, kept frames, the snapshot
            sampled = records and (step % sample_every == 0 or last)
            snap_here = step == snap_step or (snap_step is None and decided)
            if sampled or snap_here or (last and result.snapshot is None):
                frame = take()
                if sampled:
                    if writer is not None:
                        writer.write_frame(frame)
                    if keep_frames:
                        result.frames.append(frame)
                    result.frames_recorded += 1
                if snap_here or (last and result.snapshot is None):
                    result.snapshot = frame
            if on_progress is not None and step % 100 == 0:
                on_progress(step * dt, max_steps * dt)
            if progress and step % 200 == 0:
                now = time.perf_counter()
                if now >= next_progress:
                    next_progress = now + 0.5
                    total = max_steps * dt
                    sys.stderr.write(f"\r  t = {step * dt:7.2f} / {total:.2f} s   "
                                     f"{step * dt / (now - t0):6.0f}x real time ")
                    sys.stderr.flush()
            if done:
                stop = "outcome" if r.terminated else "time limit"
                break
        result.stop_reason = stop
    except BaseException:
        if writer is not None:
            writer.close(aborted="the run failed")
        raise
    finally:
        if progress:
            sys.stderr.write("\r" + " " * 60 + "\r")
            sys.stderr.flush()
    result.wall_time_s = time.perf_counter() - t0
    result.cpu_time_s = time.process_time() - c0
    result.steps = step
    result.sim_time_s = step * dt
    if writer is not None:
        writer.close()
    return result
