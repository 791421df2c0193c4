"""Recordings: the true state of a simulated run, frame by frame, with per-robot
annotations and the referee's event log.

The file format (``stp-recording`` version 2, documented in
``docs/recording-format.md``) is gzip-compressed JSON Lines: one JSON object per
line, each with a ``"type"``:

- ``header`` (first line): format name and version, field geometry, named zones,
  scenario, seed, physics step and sampling, team robot ids, free metadata;
- ``frame``: time, ball, every robot's pose, velocity, activity and ball
  holding, team possession, game state, and per-robot annotations;
- ``event``: one referee event (time, kind, team, robot ids, scalar data);
- ``end`` (last line): the number of frames and events written, so that a
  truncated file is recognised, and the run's outcome and its time (version 2;
  version-1 files load with the outcome unknown).

Files are only ever parsed as JSON and validated field by field; nothing in a
recording is executed. Every problem raises :class:`stp.errors.RecordingError`
naming the file, the line and what is wrong.
"""

from __future__ import annotations

import gzip
import json
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

from stp.errors import RecordingError
from stp.geometry import Polygon, Zone
from stp.sim._outputs import open_gzip_for_writing, write_error
from stp.sim._recording_load import load_recording, scan_recording
from stp.sim._recording_model import (
    DEFAULT_FIELD,
    FIELD_KEYS,
    FORMAT_NAME,
    FORMAT_VERSION,
    Annotations,
    Frame,
    RecordedEvent,
    Recording,
    RecordingHeader,
    RecordingSummary,
    Scalar,
)
from stp.world import RobotState

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "Scalar",
    "Annotations",
    "FIELD_KEYS",
    "DEFAULT_FIELD",
    "RecordingHeader",
    "RecordedEvent",
    "Frame",
    "Recording",
    "RecordingSummary",
    "RecordingWriter",
    "load_recording",
    "scan_recording",
    "save_recording",
    "header_to_json",
    "frame_to_json",
    "event_to_json",
]

# ----------------------------------------------------------------------------- encoding


def _zone_to_json(z: Zone) -> dict[str, Any]:
    if isinstance(z, Polygon):
        return {"polygon": [[float(x), float(y)] for x, y in z.vertices]}
    return {"disc": {"center": [float(z.center[0]), float(z.center[1])], "radius": float(z.radius)}}


def _robot_to_json(r: RobotState) -> list[Any]:
    return [
        int(r.id),
        float(r.pos[0]),
        float(r.pos[1]),
        float(r.heading),
        float(r.vel[0]),
        float(r.vel[1]),
        float(r.omega),
        bool(r.active),
        bool(r.has_ball),
    ]


def _ann_to_json(ann: Annotations, where: str) -> dict[str, dict[str, Scalar]]:
    out: dict[str, dict[str, Scalar]] = {}
    for rid, kv in ann.items():
        if not isinstance(rid, int) or isinstance(rid, bool):
            raise RecordingError(f"{where}: annotation robot id must be an int, got {rid!r}")
        d: dict[str, Scalar] = {}
        for k, v in kv.items():
            _check_scalar(k, v, f"{where}: annotation of robot {rid}")
            d[k] = v
        out[str(rid)] = d
    return out


def _check_scalar(key: object, value: object, where: str) -> None:
    if not isinstance(key, str) or not key:
        raise RecordingError(f"{where}: keys must be non-empty strings, got {key!r}")
    if value is not None and not isinstance(value, str | int | float | bool):
        raise RecordingError(
            f"{where}: value of {key!r} must be a JSON scalar (str, number, bool, null), "
            f"got {type(value).__name__}"
        )
    if isinstance(value, float) and not math.isfinite(value):
        raise RecordingError(f"{where}: value of {key!r} must be finite, got {value!r}")


def header_to_json(h: RecordingHeader) -> dict[str, Any]:
    """The header line's JSON object."""
    missing = [k for k in FIELD_KEYS if k not in h.field]
    if missing:
        raise RecordingError(f"header: field geometry lacks {', '.join(missing)}")
    for k, v in h.meta.items():
        _check_scalar(k, v, "header meta")
    return {
        "type": "header",
        "format": FORMAT_NAME,
        "version": h.version,
        "scenario": h.scenario,
        "seed": h.seed,
        "dt_s": h.dt_s,
        "sample_every": h.sample_every,
        "field": {k: float(v) for k, v in h.field.items()},
        "zones": {name: _zone_to_json(z) for name, z in h.zones.items()},
        "teams": {
            "ours": {"size": len(h.own_ids), "ids": list(h.own_ids)},
            "theirs": {"size": len(h.opponent_ids), "ids": list(h.opponent_ids)},
        },
        "meta": dict(h.meta),
    }


def frame_to_json(f: Frame) -> dict[str, Any]:
    """A frame line's JSON object."""
    s = f.state
    obj: dict[str, Any] = {
        "type": "frame",
        "t": float(s.t_s),
        "ball": [float(s.ball.pos[0]), float(s.ball.pos[1]), float(s.ball.vel[0]), float(s.ball.vel[1])],
        "ours": [_robot_to_json(r) for r in s.own],
        "theirs": [_robot_to_json(r) for r in s.opponents],
        "possession": s.possession.value,
        "game": s.game.value,
    }
    ann: dict[str, Any] = {}
    if f.annotations:
        ann["ours"] = _ann_to_json(f.annotations, f"frame at t={s.t_s}")
    if f.opponent_annotations:
        ann["theirs"] = _ann_to_json(f.opponent_annotations, f"frame at t={s.t_s}")
    if ann:
        obj["ann"] = ann
    return obj


def event_to_json(e: RecordedEvent) -> dict[str, Any]:
    """An event line's JSON object."""
    for k, v in e.data.items():
        _check_scalar(k, v, f"event {e.kind!r} at t={e.t_s}")
    return {
        "type": "event",
        "t": e.t_s,
        "kind": e.kind,
        "team": e.team,
        "robots": list(e.robots),
        "data": dict(e.data),
    }


def _dumps(obj: Mapping[str, Any], where: str) -> str:
    try:
        return json.dumps(obj, allow_nan=False, separators=(",", ":"))
    except ValueError as exc:  # NaN or infinity somewhere in the state
        raise RecordingError(f"{where}: cannot record a non-finite number ({exc})") from None
    except TypeError as exc:
        raise RecordingError(f"{where}: cannot record this value ({exc})") from None


# ----------------------------------------------------------------------------- writer


class RecordingWriter:
    """Streams a recording to ``path`` (gzip'd JSON Lines).

    Use as a context manager; call :meth:`offer` every physics step (it keeps
    every ``header.sample_every``-th step) or :meth:`write_frame` to write a frame
    unconditionally, and :meth:`write_event` for each referee event. Closing writes
    the ``end`` line, with the outcome given to :meth:`set_outcome` (if any); if the
    ``with`` block raised, the end line says ``aborted``.
    """

    def __init__(self, path: str | os.PathLike[str], header: RecordingHeader) -> None:
        if header.sample_every < 1:
            raise RecordingError(f"sample_every must be >= 1, got {header.sample_every}")
        self.path = Path(path)
        self.header = header
        self.frames_written = 0
        self.events_written = 0
        self.outcome: str | None = None
        self.outcome_time_s: float | None = None
        self._own = tuple(header.own_ids)
        self._theirs = tuple(header.opponent_ids)
        line = _dumps(header_to_json(header), "header")
        self._buf: list[str] = []
        # level 1: ~4x faster than the default for ~10 % more bytes; a recording is
        # written while the simulation runs. No file name and mtime 0 in the gzip
        # header: the same run gives the same bytes under any name, at any time.
        fh, self._raw = open_gzip_for_writing(self.path, "recording", compresslevel=1)
        self._fh: gzip.GzipFile | None = fh
        self._write(line)

    def _write(self, line: str) -> None:
        if self._fh is None:
            raise RecordingError(f"{self.path}: the recording is already closed")
        self._buf.append(line)
        if len(self._buf) >= 128:
            self._flush()

    def _flush(self) -> None:
        if self._buf and self._fh is not None:
            try:
                self._fh.write(("\n".join(self._buf) + "\n").encode("utf-8"))
            except OSError as exc:
                raise write_error(self.path, "recording", exc) from None
            self._buf.clear()

    def offer(self, step: int, frame: Frame) -> bool:
        """Write ``frame`` if ``step`` is a multiple of ``sample_every``; returns whether
        it was written."""
        if step % self.header.sample_every:
            return False
        self.write_frame(frame)
        return True

    def write_frame(self, frame: Frame) -> None:
        """Write one frame. Its robots must be the header's, in the header's order."""
        s = frame.state
        if tuple(r.id for r in s.own) != self._own or tuple(r.id for r in s.opponents) != self._theirs:
            raise RecordingError(
                f"{self.path}: frame at t={s.t_s}: robot ids "
                f"{[r.id for r in s.own]}/{[r.id for r in s.opponents]} differ from the header's "
                f"{list(self._own)}/{list(self._theirs)}"
            )
        self._write(_dumps(frame_to_json(frame), f"{self.path}: frame at t={s.t_s}"))
        self.frames_written += 1

    def write_event(self, event: RecordedEvent) -> None:
        """Write one referee event."""
        self._write(_dumps(event_to_json(event), f"{self.path}: event {event.kind!r}"))
        self.events_written += 1

    def set_outcome(self, outcome: str | None, time_s: float | None) -> None:
        """Record the run's outcome (``None``: none) and when it was reached; it is
        written in the end line."""
        if (outcome is None) != (time_s is None):
            raise RecordingError(f"{self.path}: an outcome needs its time and vice versa")
        if outcome is not None and (not isinstance(outcome, str) or not outcome):
            raise RecordingError(f"{self.path}: the outcome must be a non-empty string")
        self.outcome = outcome
        self.outcome_time_s = None if time_s is None else float(time_s)

    def close(self, *, aborted: str | None = None) -> None:
        """Write the end line and close the file (idempotent)."""
        if self._fh is None:
            return
        end: dict[str, Any] = {"type": "end", "frames": self.frames_written, "events": self.events_written,
                               "outcome": self.outcome, "outcome_t": self.outcome_time_s}
        if aborted is not None:
            end["aborted"] = aborted
        self._write(_dumps(end, "end"))
        self._flush()
        fh, self._fh = self._fh, None
        try:
            fh.close()
            self._raw.close()
        except OSError as exc:
            raise write_error(self.path, "recording", exc) from None

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close(aborted=None if exc_type is None else f"{exc_type.__name__}: {exc}")


def save_recording(
    path: str | os.PathLike[str],
    header: RecordingHeader,
    frames: Iterable[Frame],
    events: Iterable[RecordedEvent] = (),
    *,
    outcome: str | None = None,
    outcome_time_s: float | None = None,
) -> None:
    """Write a whole recording at once (with its outcome, if any)."""
    with RecordingWriter(path, header) as w:
        w.set_outcome(outcome, outcome_time_s)
        for f in frames:
            w.write_frame(f)
        for e in events:
            w.write_event(e)
