"""Recordings: the true state of a simulated run, frame by frame, with per-robot
annotations and the referee's event log.

The file format (``stp-recording`` version 1, documented in
``docs/recording-format.md``) is gzip-compressed JSON Lines: one JSON object per
line, each with a ``"type"``:

- ``header`` (first line): format name and version, field geometry, named zones,
  scenario, seed, physics step and sampling, team robot ids, free metadata;
- ``frame``: time, ball, every robot's pose, velocity, activity and ball
  holding, team possession, game state, and per-robot annotations;
- ``event``: one referee event (time, kind, team, robot ids, scalar data);
- ``end`` (last line): the number of frames and events written, so that a
  truncated file is recognised.

Files are only ever parsed as JSON and validated field by field; nothing in a
recording is executed. Every problem raises :class:`stp.errors.RecordingError`
naming the file, the line and what is wrong.
"""

from __future__ import annotations

import gzip
import json
import math
import os
import zlib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from dataclasses import field as dc_field
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from stp.errors import RecordingError
from stp.geometry import Disc, Polygon, Zone
from stp.world import BallState, GameState, Possession, RobotState, WorldState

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
    "RecordingWriter",
    "load_recording",
    "save_recording",
]

FORMAT_NAME = "stp-recording"
FORMAT_VERSION = 1

Scalar = str | int | float | bool | None
"""A JSON scalar: the values an annotation or an event datum may take."""

Annotations = Mapping[int, Mapping[str, Scalar]]
"""Per-robot annotations: robot id -> (key -> JSON scalar)."""

FIELD_KEYS: tuple[str, ...] = (
    "length_m",
    "width_m",
    "penalty_area_width_m",
    "penalty_area_depth_m",
    "goal_area_width_m",
    "goal_area_depth_m",
    "centre_circle_radius_m",
    "goal_width_m",
    "goal_depth_m",
    "runoff_m",
)
"""The field dimensions every header carries (metres; length along y, width along x).
A header may carry more numeric dimensions (e.g. ``post_radius_m``); they are kept."""

DEFAULT_FIELD: dict[str, float] = {
    "length_m": 22.0,
    "width_m": 14.0,
    "penalty_area_width_m": 6.5,
    "penalty_area_depth_m": 2.25,
    "goal_area_width_m": 3.5,
    "goal_area_depth_m": 0.75,
    "centre_circle_radius_m": 2.0,
    "goal_width_m": 2.0,
    "goal_depth_m": 0.6,
    "runoff_m": 1.5,
}
"""The MSL 22 x 14 m field, used when a header is built without explicit geometry."""

_MAX_LINE = 64 * 1024 * 1024
_ROBOT_FIELDS = 9  # id, x, y, heading, vx, vy, omega, active, has_ball


# ----------------------------------------------------------------------------- data


@dataclass(frozen=True, slots=True)
class RecordingHeader:
    """What a recording is about. ``dt_s`` is the physics step; frames are taken
    every ``sample_every`` steps. ``zones`` are named regions the renderer shades
    (the scenario's ball zones, the roles' zones); annotations may refer to them
    by name under the key ``zone``."""

    scenario: str
    own_ids: tuple[int, ...]
    opponent_ids: tuple[int, ...]
    dt_s: float = 0.01
    sample_every: int = 1
    seed: int | None = None
    field: Mapping[str, float] = dc_field(default_factory=lambda: dict(DEFAULT_FIELD))
    zones: Mapping[str, Zone] = dc_field(default_factory=dict)
    meta: Mapping[str, Scalar] = dc_field(default_factory=dict)
    version: int = FORMAT_VERSION

    @property
    def frame_dt_s(self) -> float:
        """Time between two recorded frames."""
        return self.dt_s * self.sample_every


@dataclass(frozen=True, slots=True)
class RecordedEvent:
    """One referee event: time, kind (``goal``, ``pass``, ``shot`` ...), the team
    it concerns (``ours``/``theirs`` or ``None``), the robots involved and free
    scalar data."""

    t_s: float
    kind: str
    team: str | None = None
    robots: tuple[int, ...] = ()
    data: Mapping[str, Scalar] = dc_field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class Frame:
    """The true state at one moment, as seen from our team, plus annotations for
    our robots (``annotations``) and the opponents (``opponent_annotations``)."""

    state: WorldState
    annotations: Annotations = dc_field(default_factory=dict)
    opponent_annotations: Annotations = dc_field(default_factory=dict)

    @property
    def t_s(self) -> float:
        """The frame's time."""
        return self.state.t_s


@dataclass(frozen=True, slots=True)
class Recording:
    """A loaded recording. ``complete`` is False when the run was aborted (the
    writer closed on an exception) or, with ``allow_truncated``, the file ended
    early."""

    header: RecordingHeader
    frames: tuple[Frame, ...]
    events: tuple[RecordedEvent, ...]
    complete: bool = True
    source: str = "<memory>"

    @property
    def duration_s(self) -> float:
        """Time from the first to the last frame."""
        return self.frames[-1].t_s - self.frames[0].t_s if self.frames else 0.0

    def frame_at(self, t_s: float) -> Frame:
        """The last frame at or before ``t_s`` (the first frame if ``t_s`` is earlier)."""
        if not self.frames:
            raise RecordingError(f"{self.source}: the recording has no frames")
        lo, hi = 0, len(self.frames) - 1
        if t_s <= self.frames[0].t_s:
            return self.frames[0]
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if self.frames[mid].t_s <= t_s:
                lo = mid
            else:
                hi = mid - 1
        return self.frames[lo]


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
    the ``end`` line; if the ``with`` block raised, the end line says ``aborted``.
    """

    def __init__(self, path: str | os.PathLike[str], header: RecordingHeader) -> None:
        if header.sample_every < 1:
            raise RecordingError(f"sample_every must be >= 1, got {header.sample_every}")
        self.path = Path(path)
        self.header = header
        self.frames_written = 0
        self.events_written = 0
        self._own = tuple(header.own_ids)
        self._theirs = tuple(header.opponent_ids)
        line = _dumps(header_to_json(header), "header")
        self._buf: list[str] = []
        try:
            # level 1: ~4x faster than the default for ~10 % more bytes; a recording is
            # written while the simulation runs
            self._fh: gzip.GzipFile | None = gzip.GzipFile(self.path, "wb", compresslevel=1)
        except OSError as exc:
            raise RecordingError(f"{self.path}: cannot write the recording: {exc.strerror}") from None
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
                raise RecordingError(f"{self.path}: cannot write the recording: {exc}") from None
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

    def close(self, *, aborted: str | None = None) -> None:
        """Write the end line and close the file (idempotent)."""
        if self._fh is None:
            return
        end: dict[str, Any] = {"type": "end", "frames": self.frames_written, "events": self.events_written}
        if aborted is not None:
            end["aborted"] = aborted
        self._write(_dumps(end, "end"))
        self._flush()
        fh, self._fh = self._fh, None
        fh.close()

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
) -> None:
    """Write a whole recording at once."""
    with RecordingWriter(path, header) as w:
        for f in frames:
            w.write_frame(f)
        for e in events:
            w.write_event(e)


# ----------------------------------------------------------------------------- loader

_MAGIC = {
    b"\x89PNG": "a PNG image",
    b"%PDF": "a PDF document",
    b"PK\x03\x04": "a zip archive",
    b"\xff\xd8\xff": "a JPEG image",
    b"GIF8": "a GIF image",
    b"<!DO": "an HTML page",
    b"<htm": "an HTML page",
    b"\x80\x04": "a Python pickle (never loaded)",
    b"\x80\x05": "a Python pickle (never loaded)",
}


def _sniff(head: bytes) -> str | None:
    for magic, what in _MAGIC.items():
        if head.startswith(magic):
            return what
    return None


def _is_text(head: bytes) -> bool:
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError as exc:
        if exc.start < len(head) - 3:  # only a multi-byte character cut at the end is fine
            return False
        text = head[: exc.start].decode("utf-8")
    return all(c.isprintable() or c in "\t\r\n" for c in text)


def _open_lines(path: Path) -> Iterator[tuple[int, str]]:
    try:
        with open(path, "rb") as raw:
            head = raw.read(512)
    except OSError as exc:
        raise RecordingError(f"{path}: cannot read the recording: {exc.strerror}") from None
    if not head:
        raise RecordingError(f"{path}: the file is empty, not a recording")
    what = _sniff(head)
    if what is not None:
        raise RecordingError(f"{path}: not a recording: this file is {what}")
    if head.startswith(b"\x1f\x8b"):
        stream: IO[bytes] = gzip.open(path, "rb")  # type: ignore[assignment]  # noqa: SIM115
    elif _is_text(head):
        stream = open(path, "rb")  # noqa: SIM115 -- uncompressed JSON Lines are accepted too
    else:
        raise RecordingError(
            f"{path}: not a recording: expected gzip-compressed JSON Lines "
            f"(an {FORMAT_NAME} file), found binary data starting {head[:8]!r}"
        )
    lineno = 0
    try:
        with stream:
            while True:
                try:
                    raw_line = stream.readline(_MAX_LINE + 1)
                except EOFError:
                    raise RecordingError(
                        f"{path}: truncated: the compressed stream ends after line {lineno}"
                    ) from None
                except (OSError, zlib.error) as exc:
                    raise RecordingError(
                        f"{path}: corrupt compressed data after line {lineno}: {exc}"
                    ) from None
                if not raw_line:
                    return
                lineno += 1
                if len(raw_line) > _MAX_LINE:
                    raise RecordingError(f"{path}: line {lineno}: longer than {_MAX_LINE} bytes")
                try:
                    text = raw_line.decode("utf-8")
                except UnicodeDecodeError:
                    raise RecordingError(
                        f"{path}: line {lineno}: not UTF-8 text; the file is corrupt or not a recording"
                    ) from None
                if text.strip():
                    yield lineno, text
    except OSError as exc:
        raise RecordingError(f"{path}: cannot read the recording: {exc}") from None


def _reject_constant(name: str) -> Any:
    raise ValueError(f"non-finite number {name}")


class _V:
    """Validation helpers bound to a location, raising RecordingError."""

    def __init__(self, where: str) -> None:
        self.where = where

    def fail(self, msg: str) -> RecordingError:
        return RecordingError(f"{self.where}: {msg}")

    def obj(self, v: Any, what: str) -> dict[str, Any]:
        if not isinstance(v, dict):
            raise self.fail(f"{what} must be an object, got {_kind(v)}")
        return v

    def key(self, d: Mapping[str, Any], k: str, what: str) -> Any:
        if k not in d:
            raise self.fail(f"{what} lacks the key {k!r}")
        return d[k]

    def num(self, v: Any, what: str) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise self.fail(f"{what} must be a number, got {_kind(v)}")
        return float(v)

    def int_(self, v: Any, what: str) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(f"{what} must be an integer, got {_kind(v)}")
        return v

    def str_(self, v: Any, what: str) -> str:
        if not isinstance(v, str):
            raise self.fail(f"{what} must be a string, got {_kind(v)}")
        return v

    def bool_(self, v: Any, what: str) -> bool:
        if not isinstance(v, bool):
            raise self.fail(f"{what} must be true or false, got {_kind(v)}")
        return v

    def list_(self, v: Any, what: str, n: int | None = None) -> list[Any]:
        if not isinstance(v, list):
            raise self.fail(f"{what} must be a list, got {_kind(v)}")
        if n is not None and len(v) != n:
            raise self.fail(f"{what} must have {n} items, got {len(v)}")
        return v

    def scalars(self, v: Any, what: str) -> dict[str, Scalar]:
        d = self.obj(v, what)
        for k, x in d.items():
            if not k:
                raise self.fail(f"{what} has an empty key")
            if x is not None and not isinstance(x, str | int | float | bool):
                raise self.fail(f"{what}: {k!r} must be a JSON scalar, got {_kind(x)}")
        return d

    def point(self, v: Any, what: str) -> tuple[float, float]:
        p = self.list_(v, what, 2)
        return (self.num(p[0], f"{what}[0]"), self.num(p[1], f"{what}[1]"))


def _kind(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return f"a boolean ({str(v).lower()})"
    if isinstance(v, int | float):
        return f"a number ({v!r})"
    if isinstance(v, str):
        return f"a string ({v[:40]!r})"
    if isinstance(v, list):
        return f"a list of {len(v)} items"
    if isinstance(v, dict):
        return "an object"
    return type(v).__name__


def _parse_zone(v: _V, name: str, obj: Any) -> Zone:
    d = v.obj(obj, f"zone {name!r}")
    try:
        if "polygon" in d:
            pts = v.list_(d["polygon"], f"zone {name!r} polygon")
            return Polygon(tuple(v.point(p, f"zone {name!r} vertex") for p in pts))
        if "disc" in d:
            disc = v.obj(d["disc"], f"zone {name!r} disc")
            radius = v.num(v.key(disc, "radius", f"zone {name!r} disc"), f"zone {name!r} radius")
            if radius <= 0:
                raise v.fail(f"zone {name!r}: radius must be positive, got {radius}")
            return Disc(v.point(v.key(disc, "center", f"zone {name!r} disc"), f"zone {name!r} center"), radius)
    except ValueError as exc:
        raise v.fail(f"zone {name!r}: {exc}") from None
    raise v.fail(f"zone {name!r} must have a 'polygon' or a 'disc'")


def _parse_header(v: _V, d: dict[str, Any]) -> RecordingHeader:
    fmt = d.get("format")
    if fmt != FORMAT_NAME:
        raise v.fail(f"not a recording: the first line has format {fmt!r}, expected {FORMAT_NAME!r}")
    if d.get("type") != "header":
        raise v.fail(f"the first line must be the header (type 'header'), got type {d.get('type')!r}")
    version = v.int_(v.key(d, "version", "header"), "header version")
    if version > FORMAT_VERSION:
        raise v.fail(
            f"recording format version {version} is newer than this stp supports "
            f"(version {FORMAT_VERSION}); upgrade stp to read it"
        )
    if version < 1:
        raise v.fail(f"invalid recording format version {version}")
    fld = v.obj(v.key(d, "field", "header"), "header field")
    for k in FIELD_KEYS:
        v.key(fld, k, "header field")
    geometry = {k: v.num(x, f"field {k}") for k, x in fld.items()}
    for k in FIELD_KEYS:
        x = geometry[k]
        if x <= 0:
            raise v.fail(f"field {k} must be positive, got {x}")
    teams = v.obj(v.key(d, "teams", "header"), "header teams")
    ids: dict[str, tuple[int, ...]] = {}
    for team in ("ours", "theirs"):
        t = v.obj(v.key(teams, team, "header teams"), f"team {team!r}")
        lst = v.list_(v.key(t, "ids", f"team {team!r}"), f"team {team!r} ids")
        ids[team] = tuple(v.int_(i, f"team {team!r} id") for i in lst)
        size = v.int_(v.key(t, "size", f"team {team!r}"), f"team {team!r} size")
        if size != len(ids[team]):
            raise v.fail(f"team {team!r}: size {size} but {len(ids[team])} ids")
        if len(set(ids[team])) != len(ids[team]):
            raise v.fail(f"team {team!r}: duplicate robot ids {list(ids[team])}")
    dt = v.num(v.key(d, "dt_s", "header"), "header dt_s")
    if dt <= 0:
        raise v.fail(f"header dt_s must be positive, got {dt}")
    every = v.int_(v.key(d, "sample_every", "header"), "header sample_every")
    if every < 1:
        raise v.fail(f"header sample_every must be >= 1, got {every}")
    seed = d.get("seed")
    if seed is not None:
        seed = v.int_(seed, "header seed")
    zones_obj = v.obj(d.get("zones", {}), "header zones")
    zones = {name: _parse_zone(v, name, z) for name, z in zones_obj.items()}
    return RecordingHeader(
        scenario=v.str_(v.key(d, "scenario", "header"), "header scenario"),
        own_ids=ids["ours"],
        opponent_ids=ids["theirs"],
        dt_s=dt,
        sample_every=every,
        seed=seed,
        field=geometry,
        zones=zones,
        meta=v.scalars(d.get("meta", {}), "header meta"),
        version=version,
    )


def _parse_robots(v: _V, lst: Any, team: str, expected: Sequence[int]) -> tuple[RobotState, ...]:
    rows = v.list_(lst, f"robots of {team!r}", len(expected))
    out = []
    for row, rid in zip(rows, expected, strict=True):
        r = v.list_(row, f"robot of {team!r}", _ROBOT_FIELDS)
        got = v.int_(r[0], f"{team!r} robot id")
        if got != rid:
            raise v.fail(f"{team!r} robot id {got} where the header says {rid}")
        n = [v.num(r[i], f"{team!r} robot {rid} field {i}") for i in range(1, 7)]
        out.append(
            RobotState(
                id=rid,
                pos=(n[0], n[1]),
                heading=n[2],
                vel=(n[3], n[4]),
                omega=n[5],
                active=v.bool_(r[7], f"{team!r} robot {rid} active"),
                has_ball=v.bool_(r[8], f"{team!r} robot {rid} has_ball"),
            )
        )
    return tuple(out)


def _parse_ann(v: _V, obj: Any, team: str, ids: Sequence[int]) -> dict[int, Mapping[str, Scalar]]:
    d = v.obj(obj, f"annotations of {team!r}")
    out: dict[int, Mapping[str, Scalar]] = {}
    for k, kv in d.items():
        try:
            rid = int(k)
        except ValueError:
            raise v.fail(f"annotations of {team!r}: {k!r} is not a robot id") from None
        if rid not in ids:
            raise v.fail(f"annotations of {team!r}: robot {rid} is not in the team {list(ids)}")
        out[rid] = v.scalars(kv, f"annotations of {team!r} robot {rid}")
    return out


def _parse_frame(v: _V, d: dict[str, Any], h: RecordingHeader) -> Frame:
    t = v.num(v.key(d, "t", "frame"), "frame t")
    ball = v.list_(v.key(d, "ball", "frame"), "frame ball", 4)
    b = [v.num(x, "frame ball") for x in ball]
    poss = v.str_(v.key(d, "possession", "frame"), "frame possession")
    game = v.str_(v.key(d, "game", "frame"), "frame game")
    try:
        possession = Possession(poss)
    except ValueError:
        raise v.fail(f"unknown possession {poss!r}; expected one of {[p.value for p in Possession]}") from None
    try:
        game_state = GameState(game)
    except ValueError:
        raise v.fail(f"unknown game state {game!r}") from None
    state = WorldState(
        t_s=t,
        ball=BallState((b[0], b[1]), (b[2], b[3])),
        own=_parse_robots(v, v.key(d, "ours", "frame"), "ours", h.own_ids),
        opponents=_parse_robots(v, v.key(d, "theirs", "frame"), "theirs", h.opponent_ids),
        possession=possession,
        game=game_state,
    )
    ann = v.obj(d.get("ann", {}), "frame ann")
    for k in ann:
        if k not in ("ours", "theirs"):
            raise v.fail(f"frame ann: unknown team {k!r} (expected 'ours' or 'theirs')")
    return Frame(
        state,
        _parse_ann(v, ann.get("ours", {}), "ours", h.own_ids),
        _parse_ann(v, ann.get("theirs", {}), "theirs", h.opponent_ids),
    )


def _parse_event(v: _V, d: dict[str, Any]) -> RecordedEvent:
    team = d.get("team")
    if team is not None:
        team = v.str_(team, "event team")
    return RecordedEvent(
        t_s=v.num(v.key(d, "t", "event"), "event t"),
        kind=v.str_(v.key(d, "kind", "event"), "event kind"),
        team=team,
        robots=tuple(v.int_(i, "event robot") for i in v.list_(d.get("robots", []), "event robots")),
        data=v.scalars(d.get("data", {}), "event data"),
    )


def load_recording(path: str | os.PathLike[str], *, allow_truncated: bool = False) -> Recording:
    """Load and validate a recording. Raises :class:`RecordingError` (naming the file,
    the line and the problem) for a missing, empty, foreign, corrupt, truncated or
    newer-version file. With ``allow_truncated`` a file that ends early (no end line,
    or a damaged last line) loads with ``complete=False`` up to its last good line."""
    p = Path(path)
    header: RecordingHeader | None = None
    frames: list[Frame] = []
    events: list[RecordedEvent] = []
    end: dict[str, Any] | None = None
    last_t = -math.inf
    lines = _open_lines(p)
    try:
        for lineno, text in lines:
            v = _V(f"{p}: line {lineno}")
            if end is not None:
                raise v.fail("data after the end line")
            try:
                obj = json.loads(text, parse_constant=_reject_constant)
            except ValueError as exc:
                if header is None:
                    raise v.fail(f"not a recording: the first line is not JSON ({exc})") from None
                raise v.fail(f"corrupt line, not valid JSON ({exc})") from None
            d = v.obj(obj, "a line" if header is not None else "not a recording: the first line")
            if header is None:
                header = _parse_header(v, d)
                continue
            kind = d.get("type")
            if kind == "frame":
                f = _parse_frame(v, d, header)
                if f.t_s < last_t:
                    raise v.fail(f"frame time {f.t_s} goes back (previous {last_t})")
                last_t = f.t_s
                frames.append(f)
            elif kind == "event":
                events.append(_parse_event(v, d))
            elif kind == "end":
                end = d
                for what, n in (("frames", len(frames)), ("events", len(events))):
                    want = v.int_(v.key(d, what, "end line"), f"end {what}")
                    if want != n:
                        raise v.fail(f"the end line counts {want} {what} but the file holds {n}")
            elif kind == "header":
                raise v.fail("a second header")
            else:
                raise v.fail(f"unknown line type {kind!r} (expected 'frame', 'event' or 'end')")
    except RecordingError:
        if not allow_truncated or header is None:
            raise
        return Recording(header, tuple(frames), tuple(events), complete=False, source=str(p))
    if header is None:
        raise RecordingError(f"{p}: not a recording: no header line")
    if end is None:
        if not allow_truncated:
            raise RecordingError(
                f"{p}: truncated: the file ends after {len(frames)} frames without its end line"
            )
        return Recording(header, tuple(frames), tuple(events), complete=False, source=str(p))
    aborted = end.get("aborted")
    return Recording(header, tuple(frames), tuple(events), complete=aborted is None, source=str(p))
