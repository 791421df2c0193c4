"""The one message schema both transports carry, and its authenticated codec.

A robot broadcasts one :class:`Beacon` per control tick. The wire form is

``b"STP1" || HMAC-SHA256(team_key, b"STP1" || body) || body``

where ``body`` is compact JSON (sorted keys, no spaces) of the beacon's fields
under one-letter keys. Decoding checks the frame and the tag *before* it parses
anything, then validates every field (type, range, length, name syntax) and
refuses unknown keys. Nothing is ever unpickled or evaluated: a message is data.

Errors are values of :class:`DropKind`, raised inside :class:`MessageError`, so
that the receiver can count them (:mod:`stp.runtime.inbox`).
"""

from __future__ import annotations

import enum
import hashlib
import hmac
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from stp.errors import STPError
from stp.runtime._fast import checked

__all__ = [
    "MAGIC", "MAX_MESSAGE_BYTES", "TAG_BYTES", "DropKind", "MessageError", "LatchedEvent",
    "RoleProgress", "Beacon", "encode", "decode", "playbook_hash", "make_beacon", "make_progress",
    "make_event",
]

MAGIC = b"STP1"
TAG_BYTES = 32
MAX_MESSAGE_BYTES = 16384
"""Upper bound on a frame: an 11-robot cost matrix and a dozen latched events fit
in about 2 KiB; anything far larger is refused before it is parsed."""
MAX_ROBOTS = 32
MAX_EVENTS = 32
_INT_MAX = (1 << 53) - 1  # exact in JSON parsers that use doubles
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}\Z")
_HEX16 = re.compile(r"[0-9a-f]{16}\Z")


class DropKind(enum.Enum):
    """Why a received message was dropped."""

    MALFORMED = "malformed"
    """Not a frame, oversized, not JSON, or a field of the wrong type or range."""
    FORGED = "forged"
    """The HMAC tag does not match the team key."""
    REPLAYED = "replayed"
    """A sequence number already seen (or too old) for this sender and epoch, or an
    epoch older than the sender's latest."""
    WRONG_PLAYBOOK = "wrong_playbook"
    """Sent under a different playbook (hash mismatch)."""
    WRONG_TEAM = "wrong_team"
    """Addressed to another team."""
    UNKNOWN_SENDER = "unknown_sender"
    """A sender id outside the configured roster."""
    EQUIVOCATION = "equivocation"
    """A second, different vote from one sender for one cycle (kept: the first)."""


class MessageError(STPError):
    """A message that cannot be accepted; ``kind`` says why, ``detail`` where."""

    def __init__(self, kind: DropKind, detail: str) -> None:
        self.kind = kind
        self.detail = detail
        super().__init__(f"{kind.value} message: {detail}")


@dataclass(frozen=True, slots=True)
class LatchedEvent:
    """A tactic event (``emit pass(receiver)``), re-sent every cycle until the
    robots it concerns report it consumed. ``event_id`` is unique per sender and
    epoch; ``role`` is the role-index argument (``None``: no argument)."""

    event_id: int
    name: str
    role: int | None = None
    cycle: int = 0


@dataclass(frozen=True, slots=True)
class RoleProgress:
    """Where the sender's role stands: tactic index in the role's sequence, the
    state name, and when the role entered that state (``entered_ms``, milliseconds
    on the team's clock), so that a robot taking the role over continues from there,
    its ``after`` timers included (``docs/semantics.md``, "Events")."""

    role: int
    tactic: int
    state: str
    entered_ms: int


@dataclass(frozen=True, slots=True)
class Beacon:
    """What one robot tells its team each control tick.

    ``vote`` is the play it votes for in ``cycle`` (``None``: it abstains, but is
    heard); ``play`` is the play it is executing (``None``: the default play).
    ``assignment`` is its proposed role assignment for ``play``: the robot id per
    role index (``-1``: unfilled). ``costs`` is its cost matrix for that
    assignment, row per robot of ``cost_robots``, in integer millimetres or
    milliseconds (integers, so that averaging is exact and identical everywhere).
    """

    team: int
    sender: int
    epoch: int
    seq: int
    cycle: int
    playbook: str
    """First 16 hex digits of :func:`playbook_hash`."""
    vote: str | None = None
    play: str | None = None
    assignment: tuple[int, ...] = ()
    cost_robots: tuple[int, ...] = ()
    costs: tuple[tuple[int, ...], ...] = ()
    events: tuple[LatchedEvent, ...] = ()
    consumed: tuple[tuple[int, int, int], ...] = ()
    """Events this robot has consumed: ``(sender, epoch, event_id)``."""
    progress: RoleProgress | None = None


class _BeaconTwin:
    __slots__ = ("team", "sender", "epoch", "seq", "cycle", "playbook", "vote", "play",
                 "assignment", "cost_robots", "costs", "events", "consumed", "progress")

    def __init__(self, team: int, sender: int, epoch: int, seq: int, cycle: int, playbook: str,
                 vote: str | None, play: str | None, assignment: tuple[int, ...],
                 cost_robots: tuple[int, ...], costs: tuple[tuple[int, ...], ...],
                 events: tuple[LatchedEvent, ...], consumed: tuple[tuple[int, int, int], ...],
                 progress: RoleProgress | None) -> None:
        self.team = team
        self.sender = sender
        self.epoch = epoch
        self.seq = seq
        self.cycle = cycle
        self.playbook = playbook
        self.vote = vote
        self.play = play
        self.assignment = assignment
        self.cost_robots = cost_robots
        self.costs = costs
        self.events = events
        self.consumed = consumed
        self.progress = progress
        self.__class__ = Beacon  # type: ignore[assignment]


class _ProgressTwin:
    __slots__ = ("role", "tactic", "state", "entered_ms")

    def __init__(self, role: int, tactic: int, state: str, entered_ms: int) -> None:
        self.role = role
        self.tactic = tactic
        self.state = state
        self.entered_ms = entered_ms
        self.__class__ = RoleProgress  # type: ignore[assignment]


class _EventTwin:
    __slots__ = ("event_id", "name", "role", "cycle")

    def __init__(self, event_id: int, name: str, role: int | None, cycle: int) -> None:
        self.event_id = event_id
        self.name = name
        self.role = role
        self.cycle = cycle
        self.__class__ = LatchedEvent  # type: ignore[assignment]


make_beacon: Callable[[int, int, int, int, int, str, str | None, str | None, tuple[int, ...],
                       tuple[int, ...], tuple[tuple[int, ...], ...], tuple[LatchedEvent, ...],
                       tuple[tuple[int, int, int], ...], RoleProgress | None], Beacon] = checked(
    Beacon, _BeaconTwin, (0, 1, 2, 3, -4, "0123456789abcdef", "A", None, (1, -1), (1,), ((5,),),
                          (LatchedEvent(1, "e", 0, 2),), ((1, 2, 3),), RoleProgress(0, 1, "s", 5)))
"""``make_beacon(team, sender, epoch, seq, cycle, playbook, vote, play, assignment,
cost_robots, costs, events, consumed, progress)``: a :class:`Beacon`, every field
positional, built fast (:mod:`stp.runtime._fast`)."""
make_progress: Callable[[int, int, str, int], RoleProgress] = checked(
    RoleProgress, _ProgressTwin, (0, 1, "s", 5))
"""``make_progress(role, tactic, state, entered_ms)``: a :class:`RoleProgress`."""
make_event: Callable[[int, str, int | None, int], LatchedEvent] = checked(
    LatchedEvent, _EventTwin, (1, "e", None, 2))
"""``make_event(event_id, name, role, cycle)``: a :class:`LatchedEvent`."""


def playbook_hash(text: str | bytes) -> str:
    """The 16-hex-digit tag of a playbook: SHA-256 of its canonical form (the
    caller passes, e.g., the IR's JSON), truncated to 64 bits."""
    data = text.encode() if isinstance(text, str) else text
    return hashlib.sha256(data).hexdigest()[:16]


# --------------------------------------------------------------------- encoding


class _Mac:
    """HMAC-SHA256 (RFC 2104) under one key, with the keyed inner and outer SHA-256
    states computed once: a tag is two ``copy()`` s, two updates and two digests.
    It equals ``hmac.new(key, MAGIC + body, hashlib.sha256).digest()`` (tested)."""

    __slots__ = ("inner", "outer")

    def __init__(self, key: bytes) -> None:
        k = hashlib.sha256(key).digest() if len(key) > 64 else key
        k = k.ljust(64, b"\0")
        self.inner = hashlib.sha256(k.translate(_IPAD))
        self.inner.update(MAGIC)
        self.outer = hashlib.sha256(k.translate(_OPAD))

    def tag(self, body: bytes) -> bytes:
        """The tag of ``MAGIC + body``."""
        i = self.inner.copy()
        i.update(body)
        o = self.outer.copy()
        o.update(i.digest())
        return o.digest()


_IPAD = bytes(x ^ 0x36 for x in range(256))
_OPAD = bytes(x ^ 0x5C for x in range(256))
_macs: dict[bytes, _Mac] = {}


def _mac(key: bytes) -> _Mac:
    m = _macs.get(key)
    if m is None:
        if len(_macs) >= 64:
            _macs.clear()
        m = _macs[key] = _Mac(bytes(key))
    return m


def _tag(key: bytes, body: bytes) -> bytes:
    return _mac(key).tag(body)


_jstr = json.encoder.encode_basestring_ascii  # what json.dumps uses (ensure_ascii)
_jint = int.__repr__  # raises TypeError for anything that is not an int


def _ints_json(xs: tuple[int, ...]) -> str:
    return "[" + ",".join(map(_jint, xs)) + "]"


def _body(msg: Beacon) -> str:
    """The beacon's compact JSON, written field by field in sorted key order: the
    same text as :func:`_body_json` (tested), several times faster."""
    head, mid, tail = _body_parts(msg)
    return head + _jint(msg.cycle) + mid + _jint(msg.seq) + tail


def _body_parts(msg: Beacon) -> tuple[str, str, str]:
    """:func:`_body` cut around the digits of the cycle and the sequence number: the
    text up to ``"c":``, from there up to ``"q":``, and the rest (``c`` sorts before
    ``q``, and every body has both)."""
    a = msg.assignment
    head = '{"a":' + _ints_json(a) + ',"c":' if a else '{"c":'
    p = [',"e":' + _jint(msg.epoch)]
    g = msg.progress
    if g is not None:
        p.append(f',"g":[{_jint(g.role)},{_jint(g.tactic)},{_jstr(g.state)},'
                 f'{_jint(g.entered_ms)}]')
    p.append(',"h":' + _jstr(msg.playbook))
    if msg.consumed:
        p.append(',"k":[' + ",".join(map(_ints_json, msg.consumed)) + "]")
    if msg.cost_robots:
        p.append(',"m":[' + ",".join(map(_ints_json, msg.costs)) + "]")
    if msg.play is not None:
        p.append(',"p":' + _jstr(msg.play))
    p.append(',"q":')
    mid = "".join(p)
    p = []
    if msg.cost_robots:
        p.append(',"r":' + _ints_json(msg.cost_robots))
    p.append(',"s":' + _jint(msg.sender))
    p.append(',"t":' + _jint(msg.team))
    if msg.vote is not None:
        p.append(',"v":' + _jstr(msg.vote))
    if msg.events:
        p.append(',"x":[' + ",".join(
            f'[{_jint(ev.event_id)},{_jstr(ev.name)},'
            f'{"null" if ev.role is None else _jint(ev.role)},{_jint(ev.cycle)}]'
            for ev in msg.events) + "]")
    p.append("}")
    return head, mid, "".join(p)


def encode(msg: Beacon, key: bytes) -> bytes:
    """The authenticated wire form of ``msg`` under ``key``.

    When the body has the shape of a frame decoded before (:data:`_shapes`), what
    :func:`decode` returns for this frame is known here without reading the frame
    back, and goes in the decode cache (:func:`_seed`): in one process, the first
    receiver of a teammate's next beacon does not cut the frame's shape out again."""
    try:
        head, mid, tail, shape = _parts(msg)
        cycle, seq = msg.cycle, msg.seq
        body = (head + _jint(cycle) + mid + _jint(seq) + tail).encode()
    except (TypeError, AttributeError):  # not the schema's types: json decides
        body = _body_json(msg)
        return MAGIC + _tag(key, body) + body
    data = MAGIC + _tag(key, body) + body
    if _shapes and type(seq) is int and type(cycle) is int:
        _seed(data, key, shape, seq, cycle)
    return data


_parts_seen: dict[int, tuple[Beacon, str, str, str, bytes]] = {}
"""Per sender id: the last beacon :func:`_parts` cut, with its parts and shape."""


def _parts(msg: Beacon) -> tuple[str, str, str, bytes]:
    """:func:`_body_parts` of ``msg`` and its shape (the parts joined, as bytes).

    A robot's beacons differ from tick to tick mostly in the sequence number and
    the cycle, which the parts leave out: when every other field of ``msg`` is the
    very object the sender's last beacon had (``is``), the parts are that beacon's.
    Only beacons whose fields cannot change under the same identity are kept
    (:func:`_fixed`): tuples of ints, strings and the frozen message records, held
    alive here, so an identical object is an equal value and writes the same text."""
    sender = msg.sender
    if type(sender) is int:
        seen = _parts_seen.get(sender)
        if seen is not None:
            p = seen[0]
            if (msg.assignment is p.assignment and msg.progress is p.progress
                    and msg.vote is p.vote and msg.play is p.play and msg.events is p.events
                    and msg.consumed is p.consumed and msg.epoch is p.epoch
                    and msg.playbook is p.playbook and msg.team is p.team
                    and msg.cost_robots is p.cost_robots and msg.costs is p.costs):
                return seen[1], seen[2], seen[3], seen[4]
    head, mid, tail = _body_parts(msg)
    shape = (head + mid + tail).encode()
    if type(sender) is int and _fixed(msg):
        if len(_parts_seen) >= 256:
            _parts_seen.clear()
        _parts_seen[sender] = (msg, head, mid, tail, shape)
    return head, mid, tail, shape


def _fixed(msg: Beacon) -> bool:
    """Every field of ``msg`` that :func:`_body_parts` wrote is immutable: its
    sequences are tuples (of tuples), its events and progress the frozen records
    (whose fields the body wrote as ints and strings)."""
    return (type(msg.assignment) is tuple and type(msg.cost_robots) is tuple
            and type(msg.costs) is tuple and all(type(r) is tuple for r in msg.costs)
            and type(msg.consumed) is tuple and all(type(c) is tuple for c in msg.consumed)
            and type(msg.events) is tuple and all(type(e) is LatchedEvent for e in msg.events)
            and (msg.progress is None or type(msg.progress) is RoleProgress))


def _seed(data: bytes, key: bytes, shape: bytes, seq: int, cycle: int) -> None:
    """Cache what :func:`decode` returns for ``data``, a frame :func:`encode` has just
    written under ``key`` whose body is ``shape`` with the digits of ``cycle`` and
    ``seq`` put back after ``"c":`` and ``"q":``, when :func:`_decode_like` would
    return it (else nothing: ``decode`` decides when the frame arrives).

    Why it is :func:`_decode_like`'s answer: ``shape`` is in :data:`_shapes`, so an
    earlier body of this shape passed :func:`_shape`'s checks. That body was
    ``shape`` with two integers put in, so ``shape`` has no backslash or white space
    and names ``"c":`` and ``"q":`` once each (cutting digits out between a colon
    and a comma cannot form either key); putting in the digits of two ints (no
    quote, letter or colon) keeps that, so :func:`_shape` of ``data`` finds the keys
    where :func:`encode` put the digits. An int in the ranges checked below has at
    most 16 digits, and a comma follows them (``"e"`` comes after ``c``, ``"s"``
    after ``q``), so :data:`_JSON_INT` matches them whole: :func:`_shape` returns
    ``(shape, seq, cycle)``. The tag is the one :func:`_decode_like` computes (the
    same function of the same key and body), and the length is checked as there."""
    like = _shapes.get((shape, key))
    if (like is None or len(data) > MAX_MESSAGE_BYTES
            or not (0 <= seq <= _INT_MAX and -_INT_MAX <= cycle <= _INT_MAX)):
        return
    if len(_cache) >= DECODE_CACHE:
        _cache.clear()
    _cache[(data, key)] = make_beacon(
        like.team, like.sender, like.epoch, seq, cycle, like.playbook, like.vote, like.play,
        like.assignment, like.cost_robots, like.costs, like.events, like.consumed,
        like.progress)


def _body_json(msg: Beacon) -> bytes:
    """The body by :func:`json.dumps` (the reference for :func:`_body`)."""
    d: dict[str, Any] = {"t": msg.team, "s": msg.sender, "e": msg.epoch, "q": msg.seq,
                         "c": msg.cycle, "h": msg.playbook}
    if msg.vote is not None:
        d["v"] = msg.vote
    if msg.play is not None:
        d["p"] = msg.play
    if msg.assignment:
        d["a"] = list(msg.assignment)
    if msg.cost_robots:
        d["r"] = list(msg.cost_robots)
        d["m"] = [list(row) for row in msg.costs]
    if msg.events:
        d["x"] = [[ev.event_id, ev.name, ev.role, ev.cycle] for ev in msg.events]
    if msg.consumed:
        d["k"] = [list(c) for c in msg.consumed]
    if msg.progress is not None:
        d["g"] = [msg.progress.role, msg.progress.tactic, msg.progress.state,
                  msg.progress.entered_ms]
    return json.dumps(d, separators=(",", ":"), sort_keys=True).encode()


def decode(data: bytes, key: bytes) -> Beacon:
    """Check and parse one frame; raises :class:`MessageError` (``MALFORMED`` or
    ``FORGED``). Replay, team and playbook checks are the receiver's
    (:class:`stp.runtime.inbox.Inbox`), since they need its state.

    Decoding is a pure function of the bytes and the key, so results are memoised
    (:data:`DECODE_CACHE` frames): in one process, the agents of a simulated team
    receive the same frame and check it once. Failures are not cached.

    A frame not seen before whose tag is right and whose body differs from an
    accepted one only in the digits of its sequence number and cycle (a robot's
    next beacon, as a rule) is not parsed again: :func:`_decode_like` proves it
    equal to what :func:`_decode` returns (tested against it)."""
    if type(data) is not bytes:
        if not isinstance(data, bytes | bytearray | memoryview):
            raise MessageError(DropKind.MALFORMED, f"expected bytes, got {type(data).__name__}")
        data = bytes(data)
    hit = _cache.get((data, key))
    if hit is not None:
        return hit
    msg = _decode_like(data, key)
    if msg is None:
        msg = _decode(data, key)
        shape = _shape(data)
        if shape is not None:
            if len(_shapes) >= DECODE_CACHE:
                _shapes.clear()
            _shapes[(shape[0], key)] = msg
    if len(_cache) >= DECODE_CACHE:
        _cache.clear()
    _cache[(data, key)] = msg
    return msg


DECODE_CACHE = 256
"""Frames whose decoded beacons are kept (a few control ticks of an 11-robot team);
as many body shapes (:func:`_shape`)."""
_cache: dict[tuple[bytes, bytes], Beacon] = {}
_shapes: dict[tuple[bytes, bytes], Beacon] = {}
"""(body shape, key) -> the beacon decoded from a frame of that shape."""
_JSON_INT = re.compile(rb"-?(?:0|[1-9][0-9]{0,15})(?=[,}])")
"""A JSON integer of at most 16 digits (below 2**53) ending a member of the object."""
_SEQ, _CYC = b'"q":', b'"c":'
_NOT_PLAIN = re.compile(rb"[\\ \t\n\r]")
"""A backslash or JSON white space."""


def _shape(data: bytes) -> tuple[bytes, int, int] | None:
    """The frame's body with the digits of its ``q`` (sequence number) and ``c``
    (cycle) members cut out, and those two integers; ``None`` unless the body is
    UTF-8 JSON text that starts with ``{"``, has no backslash and no white space
    (the encoder writes neither), names each of the two keys exactly once and gives
    each a plain JSON integer ended by ``,`` or ``}``.

    Without backslashes no string holds a quote or an escaped key (``"\\u0071"`` is
    ``"q"`` too), and without white space every key is followed at once by its
    colon; so ``"q":`` in the body is the key ``q`` and nothing else, the body is
    the shape with the two integers put back after the two keys, and two bodies of
    one shape differ only in them."""
    body = data[len(MAGIC) + TAG_BYTES:]
    if not body.startswith(b'{"') or _NOT_PLAIN.search(body) is not None:
        return None
    qi = body.find(_SEQ)
    ci = body.find(_CYC)
    if qi < 0 or ci < 0 or body.find(_SEQ, qi + 1) >= 0 or body.find(_CYC, ci + 1) >= 0:
        return None
    mq = _JSON_INT.match(body, qi + 4)
    mc = _JSON_INT.match(body, ci + 4)
    if mq is None or mc is None:
        return None
    if ci < qi:  # the encoder's sorted keys put `c` first
        a0, a1, b0, b1 = ci + 4, mc.end(), qi + 4, mq.end()
    else:
        a0, a1, b0, b1 = qi + 4, mq.end(), ci + 4, mc.end()
    return body[:a0] + body[a1:b0] + body[b1:], int(mq.group()), int(mc.group())


def _decode_like(data: bytes, key: bytes) -> Beacon | None:
    """What :func:`_decode` returns for ``data``, if ``data`` has the tag of ``key``
    and the shape of a body decoded before (:data:`_shapes`); ``None``: decode it.

    Why it is equal: that earlier body parsed to an object that :func:`_validate`
    accepted. This body is the same text but for the two integers, so it parses to
    the same object but for ``q`` and ``c``, and every check of ``_validate`` but
    their ranges, checked here, passes as before. The frame is checked as any
    other: its own tag, its own bytes; nothing is taken on trust from the sender."""
    if not _shapes or len(data) > MAX_MESSAGE_BYTES or not data.startswith(MAGIC):
        return None
    shape = _shape(data)
    if shape is None:
        return None
    like = _shapes.get((shape[0], key))
    if like is None:
        return None
    seq, cycle = shape[1], shape[2]
    if not (0 <= seq <= _INT_MAX and -_INT_MAX <= cycle <= _INT_MAX):
        return None
    tag = data[len(MAGIC):len(MAGIC) + TAG_BYTES]
    if not hmac.compare_digest(tag, _tag(key, data[len(MAGIC) + TAG_BYTES:])):
        return None  # forged: _decode says so
    return make_beacon(like.team, like.sender, like.epoch, seq, cycle, like.playbook, like.vote,
                       like.play, like.assignment, like.cost_robots, like.costs, like.events,
                       like.consumed, like.progress)


def _decode(data: bytes, key: bytes) -> Beacon:
    if len(data) > MAX_MESSAGE_BYTES:
        raise MessageError(DropKind.MALFORMED, f"{len(data)} bytes, more than {MAX_MESSAGE_BYTES}")
    if len(data) < len(MAGIC) + TAG_BYTES + 2 or not data.startswith(MAGIC):
        raise MessageError(DropKind.MALFORMED, "not an STP1 frame")
    tag, body = data[len(MAGIC):len(MAGIC) + TAG_BYTES], data[len(MAGIC) + TAG_BYTES:]
    if not hmac.compare_digest(tag, _tag(key, body)):
        raise MessageError(DropKind.FORGED, "authentication tag does not match the team key")
    try:
        d = _DECODER.decode(body.decode(json.detect_encoding(body), "surrogatepass"))
    except (ValueError, RecursionError) as exc:
        raise MessageError(DropKind.MALFORMED, f"body is not JSON ({exc})") from None
    return _validate(d)


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


_DECODER = json.JSONDecoder(parse_constant=_no_constant)
"""What ``json.loads(body, parse_constant=_no_constant)`` builds at every call."""


_KEYS = frozenset("tseqchvparmxkg")


def _bad(field: str, what: str, got: object) -> MessageError:
    shown = repr(got)
    if len(shown) > 40:
        shown = shown[:37] + "..."
    return MessageError(DropKind.MALFORMED, f"field `{field}`: expected {what}, got {shown}")


def _int(d: dict[str, Any], k: str, lo: int, hi: int) -> int:
    v = d.get(k)
    if type(v) is not int or not lo <= v <= hi:
        raise _bad(k, f"an integer in [{lo}, {hi}]", v)
    return v


def _name(v: object, field: str) -> str:
    if type(v) is str and v in _good_names:
        return v
    if not isinstance(v, str) or not _NAME.match(v):
        raise _bad(field, "an identifier", v)
    if len(_good_names) < 1024:
        _good_names.add(v)
    return v


_good_names: set[object] = set()
"""Names that passed :data:`_NAME` (a team sends the same few every tick)."""
_good_hashes: set[str] = set()
"""Playbook hashes that passed :data:`_HEX16`."""


def _ints(v: object, field: str, lo: int, hi: int, max_len: int) -> tuple[int, ...]:
    if not isinstance(v, list) or len(v) > max_len:
        raise _bad(field, f"a list of at most {max_len} integers", v)
    for x in v:
        if type(x) is not int or not lo <= x <= hi:
            raise _bad(field, f"integers in [{lo}, {hi}]", x)
    return tuple(v)


def _validate(d: object) -> Beacon:
    if type(d) is not dict:
        raise _bad("(body)", "an object", d)
    if not _KEYS.issuperset(d):
        extra = set(d) - _KEYS
        raise MessageError(DropKind.MALFORMED, f"unknown field(s) {sorted(extra)}")
    get = d.get
    team, sender, epoch, seq, cycle = get("t"), get("s"), get("e"), get("q"), get("c")
    # the five header integers in one test (each one again, for the message, if not)
    if not (type(team) is int and type(sender) is int and type(epoch) is int
            and type(seq) is int and type(cycle) is int and 0 <= team <= 255
            and 0 <= sender <= 255 and 0 <= epoch <= _INT_MAX and 0 <= seq <= _INT_MAX
            and -_INT_MAX <= cycle <= _INT_MAX):
        team = _int(d, "t", 0, 255)
        sender = _int(d, "s", 0, 255)
        epoch = _int(d, "e", 0, _INT_MAX)
        seq = _int(d, "q", 0, _INT_MAX)
        cycle = _int(d, "c", -_INT_MAX, _INT_MAX)
    h = get("h")
    if not (type(h) is str and h in _good_hashes):
        if not isinstance(h, str) or not _HEX16.match(h):
            raise _bad("h", "16 lower-case hex digits", h)
        if len(_good_hashes) < 64:
            _good_hashes.add(h)
    v = get("v")
    vote = None if v is None and "v" not in d else _name(v, "v")
    p = get("p")
    play = None if p is None and "p" not in d else _name(p, "p")
    a = get("a")
    assignment = () if a is None and "a" not in d else _ints(a, "a", -1, 255, MAX_ROBOTS)
    cost_robots: tuple[int, ...] = ()
    costs: tuple[tuple[int, ...], ...] = ()
    if ("r" in d) != ("m" in d):
        raise MessageError(DropKind.MALFORMED, "fields `r` and `m` come together")
    if "r" in d:
        cost_robots = _ints(d["r"], "r", 0, 255, MAX_ROBOTS)
        m = d["m"]
        if not isinstance(m, list) or len(m) != len(cost_robots):
            raise _bad("m", f"{len(cost_robots)} rows", m)
        rows = tuple(_ints(row, "m", 0, 10**9, MAX_ROBOTS) for row in m)
        if len({len(r) for r in rows}) > 1:
            raise MessageError(DropKind.MALFORMED, "field `m`: rows of different lengths")
        costs = rows
    events: list[LatchedEvent] = []
    if "x" in d:
        x = d["x"]
        if not isinstance(x, list) or len(x) > MAX_EVENTS:
            raise _bad("x", f"a list of at most {MAX_EVENTS} events", x)
        for ev in x:
            if not isinstance(ev, list) or len(ev) != 4:
                raise _bad("x", "[id, name, role|null, cycle]", ev)
            eid, name, role, ecyc = ev
            if type(eid) is not int or not 0 <= eid <= _INT_MAX:
                raise _bad("x", "an event id", eid)
            if role is not None and (type(role) is not int or not 0 <= role < MAX_ROBOTS):
                raise _bad("x", "a role index or null", role)
            if type(ecyc) is not int or abs(ecyc) > _INT_MAX:
                raise _bad("x", "a cycle number", ecyc)
            events.append(make_event(eid, _name(name, "x"), role, ecyc))
    consumed: list[tuple[int, int, int]] = []
    if "k" in d:
        k = d["k"]
        if not isinstance(k, list) or len(k) > MAX_EVENTS * MAX_ROBOTS:
            raise _bad("k", "a list of consumed events", k)
        for c in k:
            t = _ints(c, "k", 0, _INT_MAX, 3)
            if len(t) != 3:
                raise _bad("k", "[sender, epoch, event id]", c)
            consumed.append((t[0], t[1], t[2]))
    progress = None
    if "g" in d:
        g = d["g"]
        if not isinstance(g, list) or len(g) != 4:
            raise _bad("g", "[role, tactic, state, entered ms]", g)
        r, tac, st, ent = g
        if type(r) is not int or not 0 <= r < MAX_ROBOTS or type(tac) is not int or not 0 <= tac < 256:
            raise _bad("g", "role and tactic indices", g)
        if type(ent) is not int or abs(ent) > _INT_MAX:
            raise _bad("g", "the state's entry time in milliseconds", g)
        progress = make_progress(r, tac, _name(st, "g"), ent)
    return make_beacon(team, sender, epoch, seq, cycle, h, vote, play, assignment, cost_robots,
                       costs, tuple(events), tuple(consumed), progress)

