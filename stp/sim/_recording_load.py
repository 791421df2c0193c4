"""Loading and validating recordings (see :mod:`stp.sim.recording`, which
re-exports :func:`load_recording`). Files are parsed as JSON only and checked
field by field; every problem raises :class:`stp.errors.RecordingError` naming
the file, the line and what is wrong."""

from __future__ import annotations

import gzip
import json
import math
import os
import zlib
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from stp.errors import RecordingError
from stp.geometry import Disc, Polygon, Zone
from stp.sim._recording_model import (
    FIELD_KEYS,
    FORMAT_NAME,
    FORMAT_VERSION,
    Frame,
    RecordedEvent,
    Recording,
    RecordingHeader,
    RecordingSummary,
    Scalar,
)
from stp.world import BallState, GameState, Possession, RobotState, WorldState

__all__ = ["load_recording", "scan_recording"]

_MAX_LINE = 64 * 1024 * 1024
_MAX_COORD = 10_000.0
"""Largest magnitude (m, m/s) of a position, velocity or dimension; bigger values
are corrupt (and would make the pictures hang)."""
_ROBOT_FIELDS = 9  # id, x, y, heading, vx, vy, omega, active, has_ball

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


_DECODER = json.JSONDecoder(parse_constant=_reject_constant)
"""One decoder for every line (``json.loads`` with an option builds one per call)."""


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

    def coord(self, v: Any, what: str) -> float:
        x = self.num(v, what)
        if abs(x) > _MAX_COORD:
            raise self.fail(f"{what} is {x!r}, beyond +-{_MAX_COORD:g}: not a plausible value")
        return x

    def point(self, v: Any, what: str) -> tuple[float, float]:
        p = self.list_(v, what, 2)
        return (self.coord(p[0], f"{what}[0]"), self.coord(p[1], f"{what}[1]"))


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
            radius = v.coord(v.key(disc, "radius", f"zone {name!r} disc"), f"zone {name!r} radius")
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
    geometry = {k: v.coord(x, f"field {k}") for k, x in fld.items()}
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


_NUM = (float, int)  # exact types: a bool is not a number here


def _fast_robot(row: Any, rid: int) -> RobotState | None:
    """The robot of a well-formed row, checked with exact type tests (the common case,
    about 4x faster); ``None`` sends the row to the slow path, which names the fault."""
    if type(row) is not list or len(row) != _ROBOT_FIELDS or type(row[0]) is not int \
            or row[0] != rid:
        return None
    _, x, y, h, vx, vy, w, active, has_ball = row
    if type(x) not in _NUM or type(y) not in _NUM or type(h) not in _NUM \
            or type(vx) not in _NUM or type(vy) not in _NUM or type(w) not in _NUM \
            or type(active) is not bool or type(has_ball) is not bool:
        return None
    if not (abs(x) <= _MAX_COORD and abs(y) <= _MAX_COORD and abs(vx) <= _MAX_COORD
            and abs(vy) <= _MAX_COORD):
        return None
    return RobotState(id=rid, pos=(float(x), float(y)), heading=float(h),
                      vel=(float(vx), float(vy)), omega=float(w), active=active,
                      has_ball=has_ball)


def _parse_robots(v: _V, lst: Any, team: str, expected: Sequence[int]) -> tuple[RobotState, ...]:
    rows = v.list_(lst, f"robots of {team!r}", len(expected))
    out = []
    for row, rid in zip(rows, expected, strict=True):
        fast = _fast_robot(row, rid)
        if fast is not None:
            out.append(fast)
            continue
        r = v.list_(row, f"robot of {team!r}", _ROBOT_FIELDS)
        got = v.int_(r[0], f"{team!r} robot id")
        if got != rid:
            raise v.fail(f"{team!r} robot id {got} where the header says {rid}")
        n = [(v.num if i in (3, 6) else v.coord)(r[i], f"{team!r} robot {rid} field {i}")
             for i in range(1, 7)]  # headings and turn rates are not bounded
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
    b = [v.coord(x, "frame ball") for x in ball]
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


@dataclass(slots=True)
class _Read:
    """What one pass over a file found (the frames and events went to the callbacks)."""

    header: RecordingHeader
    frames: int
    events: int
    complete: bool
    outcome: str | None = None
    outcome_time_s: float | None = None
    outcome_known: bool = False


def _read(p: Path, allow_truncated: bool, on_frame: Callable[[Frame], None],
          on_event: Callable[[RecordedEvent], None]) -> _Read:
    """Read and validate ``p`` line by line, handing each frame and event to the
    callbacks and keeping nothing else: the memory used does not grow with the file."""
    header: RecordingHeader | None = None
    n_frames = n_events = 0
    end: dict[str, Any] | None = None
    end_v = _V(str(p))
    last_t = -math.inf
    try:
        for lineno, text in _open_lines(p):
            v = _V(f"{p}: line {lineno}")
            if end is not None:
                raise v.fail("data after the end line")
            try:
                obj = _DECODER.decode(text)
            except ValueError as exc:
                if header is None:
                    raise v.fail(f"not a recording: the first line is not JSON ({exc})") from None
                raise v.fail(f"corrupt line, not valid JSON ({exc})") from None
            except RecursionError:
                raise v.fail("JSON nested too deeply (not a recording, or a corrupt one)") from None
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
                n_frames += 1
                on_frame(f)
            elif kind == "event":
                n_events += 1
                on_event(_parse_event(v, d))
            elif kind == "end":
                end, end_v = d, v
                for what, n in (("frames", n_frames), ("events", n_events)):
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
        return _Read(header, n_frames, n_events, complete=False)
    if header is None:
        raise RecordingError(f"{p}: not a recording: no header line")
    if end is None:
        if not allow_truncated:
            raise RecordingError(
                f"{p}: truncated: the file ends after {n_frames} frames without its end line"
            )
        return _Read(header, n_frames, n_events, complete=False)
    outcome, outcome_t, known = _parse_outcome(end_v, end, header.version)
    return _Read(header, n_frames, n_events, complete=end.get("aborted") is None,
                 outcome=outcome, outcome_time_s=outcome_t, outcome_known=known)


class _TooMany(Exception):
    pass


def load_recording(path: str | os.PathLike[str], *, allow_truncated: bool = False,
                   max_frames: int | None = None) -> Recording:
    """Load and validate a recording. Raises :class:`RecordingError` (naming the file,
    the line and the problem) for a missing, empty, foreign, corrupt, truncated or
    newer-version file. With ``allow_truncated`` a file that ends early (no end line,
    or a damaged last line) loads with ``complete=False`` up to its last good line.
    With ``max_frames`` a file of more frames is refused as soon as it is seen to be
    (a clean error instead of exhausting the memory); :func:`scan_recording` reads
    any length in bounded memory."""
    p = Path(path)
    frames: list[Frame] = []
    events: list[RecordedEvent] = []

    def keep(f: Frame) -> None:
        if max_frames is not None and len(frames) >= max_frames:
            raise _TooMany
        frames.append(f)

    try:
        r = _read(p, allow_truncated, keep, events.append)
    except _TooMany:
        raise RecordingError(
            f"{p}: the recording holds more than {max_frames} frames, too many to load whole; "
            f"`stp replay --info` and `--png` read a recording of any length"
        ) from None
    except MemoryError:
        raise RecordingError(
            f"{p}: the recording is too large to load whole ({len(frames)} frames read when "
            f"the memory ran out); `stp replay --info` and `--png` read it in bounded memory"
        ) from None
    return Recording(r.header, tuple(frames), tuple(events), complete=r.complete, source=str(p),
                     outcome=r.outcome, outcome_time_s=r.outcome_time_s,
                     outcome_known=r.outcome_known)


def scan_recording(path: str | os.PathLike[str], *, allow_truncated: bool = False,
                   time_s: float | None = None) -> RecordingSummary:
    """Read a recording of any length in one pass and bounded memory (one frame at a
    time): what it holds, and the one frame at ``time_s`` (the last frame at or before
    it, the first if it is earlier; default the last frame). Validates every line as
    :func:`load_recording` does and raises the same errors."""
    p = Path(path)
    first: list[Frame] = []
    chosen: list[Frame] = []
    last_t: list[float] = []
    kinds: dict[str, int] = {}

    def frame(f: Frame) -> None:
        if not first:
            first.append(f)
        if last_t:
            last_t[0] = f.t_s
        else:
            last_t.append(f.t_s)
        if time_s is None or f.t_s <= time_s or not chosen:
            chosen[:] = [f]

    def event(e: RecordedEvent) -> None:
        kinds[e.kind] = kinds.get(e.kind, 0) + 1

    r = _read(p, allow_truncated, frame, event)
    return RecordingSummary(
        header=r.header, frames=r.frames, events=r.events, event_counts=dict(sorted(kinds.items())),
        first_t_s=first[0].t_s if first else None, last_t_s=last_t[0] if last_t else None,
        frame=chosen[0] if chosen else None, complete=r.complete, source=str(p),
        outcome=r.outcome, outcome_time_s=r.outcome_time_s, outcome_known=r.outcome_known,
    )


def _parse_outcome(v: _V, end: dict[str, Any], version: int) -> tuple[str | None, float | None, bool]:
    """The end line's ``outcome`` and ``outcome_t`` (version 2; optional in version 1)."""
    if "outcome" not in end and "outcome_t" not in end:
        if version >= 2:
            raise v.fail("the end line lacks the run's outcome ('outcome' and 'outcome_t')")
        return None, None, False
    outcome = v.key(end, "outcome", "end line")
    t = v.key(end, "outcome_t", "end line")
    if outcome is None and t is None:
        return None, None, True
    if outcome is None or t is None:
        raise v.fail("end line: 'outcome' and 'outcome_t' must both be null or both be given")
    name = v.str_(outcome, "end outcome")
    if not name:
        raise v.fail("end line: the outcome must not be an empty string")
    return name, v.num(t, "end outcome_t"), True
