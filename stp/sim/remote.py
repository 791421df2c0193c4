"""The simulator's out-of-process interface: observations out, commands in.

A robot's software may run in another process (or on another machine). Then the
simulator sends each robot its world model every control tick and waits for the
robot's command. This module is the simulator's side of that exchange and the
message codec both sides use; it knows nothing of playbooks or of the runtime (the
runtime carries the frames over Zenoh, :mod:`stp.runtime.sim_link`). What carries
the bytes is a :class:`SimLink`, injected by the caller.

**Messages** (one frame each, the framing of the team's beacons,
:mod:`stp.runtime.messages`, with another magic and the robot id in clear)::

    b"SIM1" || robot_id (1 byte) || HMAC-SHA256(robot_key, b"SIM1" || robot_id || body) || body

``body`` is compact JSON with one-letter keys. The tag is checked first, with the
key of the robot the header names, before anything is parsed; then every field is
validated (unknown keys, wrong types, non-finite numbers and out-of-range values
are refused; the body's robot id must be the header's; nothing is evaluated). Every frame is authenticated with the
key of the robot it concerns, :func:`robot_key` of the run's link key, so that one
robot's process can neither command another robot nor feed it a forged world model.

- :class:`Observation` (simulator -> robot): run id, robot id, control tick ``n``,
  the simulation time of the tick and the robot's world model.
- :class:`CommandMsg` (robot -> simulator): robot id, the robot software's epoch
  (its start time; a restart starts a higher one), a sequence number, the tick it
  answers and the :class:`~stp.robot.Command`.
- :class:`EndOfRun` (simulator -> robot): the run is over.

**Clock.** The simulator drives time (:class:`RemoteTeam`). At control tick ``n`` it
sends every robot its observation and waits until the commands for ``n`` of all
*live* robots have arrived or ``deadline_s`` of wall time has passed, re-sending the
observation every ``resend_s`` to robots that have not answered; then it steps the
physics to tick ``n + 1``. A robot that missed ``dead_after`` deadlines in a row is
*dead*: the simulator stops waiting for it (it still sends it observations), and a
command that answers the current tick makes it live again. So a dead robot process
costs ``dead_after * deadline_s`` of wall time once and never stalls the run. A
robot without a command for the tick keeps its last one for ``watchdog_ticks - 1``
ticks, then stops (zero velocity, dribbler off), as a real robot's motor watchdog
does. The first tick waits up to ``start_timeout_s`` for every robot.
"""

from __future__ import annotations

import enum
import hashlib
import hmac
import json
import math
import re
import time
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from stp.errors import ConfigError, STPError
from stp.robot import Command
from stp.sim.recording import Scalar
from stp.sim.teams import Team
from stp.world import BallState, GameState, Possession, RobotState, WorldState

__all__ = [
    "LINK_MAGIC", "LinkDrop", "LinkError", "Observation", "CommandMsg", "EndOfRun", "robot_key",
    "encode_observation", "encode_command", "encode_end", "decode_link", "SimLink", "RemoteTeam",
    "RemoteStats", "MAX_LINK_BYTES", "MAX_SPEED_MPS", "MAX_OMEGA_RADPS", "MAX_KICK_MPS",
]

LINK_MAGIC = b"SIM1"
_TAG = 32
MAX_LINK_BYTES = 16384
"""Upper bound on a frame: an 11 v 11 world model is about 1.6 KiB."""
MAX_ROBOTS = 32
MAX_COORD_M = 1000.0
"""Positions and velocities beyond this are refused (far outside any field)."""
MAX_SPEED_MPS = 50.0
"""Commanded speed bound (sanity only, far beyond any robot: the physics applies the
robot's own limits, :class:`stp.sim.specs.RobotLimits`)."""
MAX_OMEGA_RADPS = 100.0
"""Commanded turn rate bound (sanity only, as :data:`MAX_SPEED_MPS`)."""
MAX_KICK_MPS = 50.0
"""Commanded kick speed bound (sanity only; the physics clamps to the robot's kicker)."""
_INT_MAX = (1 << 53) - 1


class LinkDrop(enum.Enum):
    """Why a frame of the simulator link was dropped."""

    MALFORMED = "malformed"
    """Not a frame, oversized, not JSON, a field of the wrong type or range."""
    FORGED = "forged"
    """The tag does not match the key of the robot the frame names."""
    REPLAYED = "replayed"
    """An older epoch, tick or sequence number than already seen (a replay)."""
    LATE = "late"
    """A command for a tick the simulator has already stepped past."""
    WRONG_ROBOT = "wrong_robot"
    """A robot id that is not in the team, or not the receiving robot."""
    WRONG_RUN = "wrong_run"
    """An observation of another simulator run."""


class LinkError(STPError):
    """A link frame that cannot be accepted; ``kind`` says why, ``detail`` where."""

    def __init__(self, kind: LinkDrop, detail: str) -> None:
        self.kind = kind
        self.detail = detail
        super().__init__(f"{kind.value} link frame: {detail}")


@dataclass(frozen=True, slots=True)
class Observation:
    """Control tick ``tick`` for robot ``robot``: ``now_s`` is the simulation time
    of the tick (the agents' ``sim`` clock), ``world`` the robot's world model."""

    run: int
    robot: int
    tick: int
    now_s: float
    world: WorldState


@dataclass(frozen=True, slots=True)
class CommandMsg:
    """Robot ``robot``'s command answering control tick ``tick``."""

    robot: int
    epoch: int
    seq: int
    tick: int
    command: Command
    annotations: tuple[tuple[str, Scalar], ...] = ()
    """What the robot decided this tick, for recordings (play, vote, role, tactic,
    state...; :class:`stp.sim.recording.Frame`'s annotations)."""


@dataclass(frozen=True, slots=True)
class EndOfRun:
    """The simulator run ``run`` ended at tick ``tick``."""

    run: int
    robot: int
    tick: int


def robot_key(link_key: bytes, robot_id: int) -> bytes:
    """The key that authenticates the frames of ``robot_id``: HMAC-SHA256 of the
    run's link key over ``b"stp sim link robot <id>"`` (only the simulator and
    that robot's process hold it)."""
    if not isinstance(link_key, bytes) or len(link_key) < 8:
        raise ConfigError("the simulator link key must be at least 8 bytes")
    return hmac.new(link_key, b"stp sim link robot %d" % robot_id, hashlib.sha256).digest()


# --------------------------------------------------------------------- encoding


def _frame(key: bytes, d: dict[str, Any]) -> bytes:
    body = json.dumps(d, separators=(",", ":"), sort_keys=True, allow_nan=False).encode()
    head = LINK_MAGIC + bytes((d["s"],))
    return head + hmac.new(key, head + body, hashlib.sha256).digest() + body


def _robot_row(r: RobotState) -> list[Any]:
    return [r.id, r.pos[0], r.pos[1], r.heading, r.vel[0], r.vel[1], r.omega,
            int(r.active) | (int(r.has_ball) << 1)]


def _world(w: WorldState) -> dict[str, Any]:
    b = w.ball
    return {"t": w.t_s, "b": [b.pos[0], b.pos[1], b.vel[0], b.vel[1], b.age_s],
            "o": [_robot_row(r) for r in w.own], "p": [_robot_row(r) for r in w.opponents],
            "z": w.possession.value, "g": w.game.value}


def encode_observation(obs: Observation, key: bytes) -> bytes:
    """The authenticated frame of ``obs`` under the robot's key."""
    return _frame(key, {"y": "o", "r": obs.run, "s": obs.robot, "n": obs.tick, "t": obs.now_s,
                        "w": _world(obs.world)})


def encode_command(msg: CommandMsg, key: bytes) -> bytes:
    """The authenticated frame of ``msg`` under the robot's key."""
    c = msg.command
    d: dict[str, Any] = {"y": "c", "s": msg.robot, "e": msg.epoch, "q": msg.seq, "n": msg.tick,
                         "v": [c.vel[0], c.vel[1]], "o": c.omega, "f": c.kick_speed_mps,
                         "d": c.dribble}
    if msg.annotations:
        d["a"] = dict(msg.annotations)
    return _frame(key, d)


def encode_end(msg: EndOfRun, key: bytes) -> bytes:
    """The authenticated frame of ``msg`` under the robot's key."""
    return _frame(key, {"y": "x", "r": msg.run, "s": msg.robot, "n": msg.tick})


# --------------------------------------------------------------------- decoding


def _bad(fld: str, what: str, got: object) -> LinkError:
    shown = repr(got)
    if len(shown) > 40:
        shown = shown[:37] + "..."
    return LinkError(LinkDrop.MALFORMED, f"field `{fld}`: expected {what}, got {shown}")


def _int(v: object, fld: str, lo: int, hi: int) -> int:
    if type(v) is not int or not lo <= v <= hi:
        raise _bad(fld, f"an integer in [{lo}, {hi}]", v)
    return v


def _num(v: object, fld: str, bound: float) -> float:
    if type(v) not in (int, float) or not math.isfinite(v) or abs(v) > bound:  # type: ignore[arg-type]
        raise _bad(fld, f"a finite number within +-{bound:g}", v)
    return float(v)  # type: ignore[arg-type]


def _robots(v: object, fld: str) -> tuple[RobotState, ...]:
    if not isinstance(v, list) or len(v) > MAX_ROBOTS:
        raise _bad(fld, f"a list of at most {MAX_ROBOTS} robots", v)
    out: list[RobotState] = []
    for row in v:
        if not isinstance(row, list) or len(row) != 8:
            raise _bad(fld, "[id, x, y, heading, vx, vy, omega, flags]", row)
        rid = _int(row[0], fld, 0, 255)
        x, y, h, vx, vy, om = (_num(row[k], fld, MAX_COORD_M) for k in range(1, 7))
        flags = _int(row[7], fld, 0, 3)
        out.append(RobotState(rid, (x, y), h, (vx, vy), om, bool(flags & 1), bool(flags & 2)))
    ids = [r.id for r in out]
    if ids != sorted(set(ids)):
        raise _bad(fld, "robots in increasing id order, each once", ids)
    return tuple(out)


def _decode_world(w: object) -> WorldState:
    if not isinstance(w, dict) or set(w) != {"t", "b", "o", "p", "z", "g"}:
        raise _bad("w", "a world model {t, b, o, p, z, g}", w)
    t = _num(w["t"], "w.t", 1e9)
    b = w["b"]
    if not isinstance(b, list) or len(b) != 5:
        raise _bad("w.b", "[x, y, vx, vy, age]", b)
    bx, by, bvx, bvy = (_num(b[k], "w.b", MAX_COORD_M) for k in range(4))
    age = _num(b[4], "w.b", 1e9)
    if age < 0:
        raise _bad("w.b", "a non-negative age", age)
    try:
        poss, game = Possession(w["z"]), GameState(w["g"])
    except (ValueError, TypeError):
        raise _bad("w.z/w.g", "a possession and a game state", [w["z"], w["g"]]) from None
    return WorldState(t, BallState((bx, by), (bvx, bvy), age), _robots(w["o"], "w.o"),
                      _robots(w["p"], "w.p"), poss, game)


_KEYS = {"o": {"y", "r", "s", "n", "t", "w"}, "c": {"y", "s", "e", "q", "n", "v", "o", "f", "d"},
         "x": {"y", "r", "s", "n"}}


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


def decode_link(data: bytes, keys: Mapping[int, bytes]) -> Observation | CommandMsg | EndOfRun:
    """Check and parse one link frame. ``keys`` holds the key of every robot the
    receiver accepts frames of (one robot's process: its own; the simulator: every
    robot of the team). Raises :class:`LinkError`: ``malformed``, ``wrong_robot``
    (a robot without a key here) or ``forged``. Replay and lateness are the
    receiver's checks, which need its state."""
    if not isinstance(data, bytes | bytearray | memoryview):
        raise LinkError(LinkDrop.MALFORMED, f"expected bytes, got {type(data).__name__}")
    data = bytes(data)
    if len(data) > MAX_LINK_BYTES:
        raise LinkError(LinkDrop.MALFORMED, f"{len(data)} bytes, more than {MAX_LINK_BYTES}")
    h = len(LINK_MAGIC) + 1
    if len(data) < h + _TAG + 2 or not data.startswith(LINK_MAGIC):
        raise LinkError(LinkDrop.MALFORMED, "not a SIM1 frame")
    rid = data[h - 1]
    tag, body = data[h:h + _TAG], data[h + _TAG:]
    key = keys.get(rid)
    if key is None:
        raise LinkError(LinkDrop.WRONG_ROBOT, f"robot {rid} is not served here")
    if not hmac.compare_digest(tag, hmac.new(key, data[:h] + body, hashlib.sha256).digest()):
        raise LinkError(LinkDrop.FORGED, f"tag does not match robot {rid}'s key")
    try:
        d = json.loads(body, parse_constant=_no_constant)
    except (ValueError, RecursionError) as exc:
        raise LinkError(LinkDrop.MALFORMED, f"body is not JSON ({exc})") from None
    if not isinstance(d, dict):
        raise _bad("(body)", "an object", d)
    if d.get("s") != rid or type(d.get("s")) is not int:
        raise _bad("s", f"the header's robot id {rid}", d.get("s"))
    kind = d.get("y")
    if kind not in _KEYS:
        raise _bad("y", "o, c or x", kind)
    if set(d) - ({"a"} if kind == "c" else set()) != _KEYS[kind]:
        raise LinkError(LinkDrop.MALFORMED, f"fields {sorted(d)}, expected {sorted(_KEYS[kind])}")
    tick = _int(d["n"], "n", 0, _INT_MAX)
    if kind == "o":
        return Observation(_int(d["r"], "r", 0, _INT_MAX), rid, tick, _num(d["t"], "t", 1e9),
                           _decode_world(d["w"]))
    if kind == "x":
        return EndOfRun(_int(d["r"], "r", 0, _INT_MAX), rid, tick)
    v = d["v"]
    if not isinstance(v, list) or len(v) != 2:
        raise _bad("v", "[vx, vy]", v)
    vx, vy = _num(v[0], "v", MAX_SPEED_MPS), _num(v[1], "v", MAX_SPEED_MPS)
    om = _num(d["o"], "o", MAX_OMEGA_RADPS)
    kick = _num(d["f"], "f", MAX_KICK_MPS)
    if kick < 0:
        raise _bad("f", "a non-negative kick speed", kick)
    if type(d["d"]) is not bool:
        raise _bad("d", "a boolean", d["d"])
    return CommandMsg(rid, _int(d["e"], "e", 0, _INT_MAX), _int(d["q"], "q", 0, _INT_MAX), tick,
                      Command((vx, vy), om, kick, d["d"]), _annotations(d.get("a", {})))


MAX_ANNOTATIONS = 64
"""Annotation entries one command may carry (a play's predicates and a dozen fields)."""
_ANN_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_:.\-]{0,79}\Z")


def _annotations(a: object) -> tuple[tuple[str, Scalar], ...]:
    if not isinstance(a, dict) or len(a) > MAX_ANNOTATIONS:
        raise _bad("a", f"an object of at most {MAX_ANNOTATIONS} annotations", a)
    out: list[tuple[str, Scalar]] = []
    for k, v in a.items():
        if not _ANN_KEY.match(k):
            raise _bad("a", "annotation names", k)
        if isinstance(v, str):
            if len(v) > 80:
                raise _bad("a", "strings of at most 80 characters", v)
        elif type(v) is int:
            if abs(v) > _INT_MAX:
                raise _bad("a", "exact integers", v)
        elif type(v) is float:
            if not math.isfinite(v):
                raise _bad("a", "finite numbers", v)
        elif v is not None and type(v) is not bool:
            raise _bad("a", "scalars (string, number, boolean, null)", v)
        out.append((k, v))
    return tuple(sorted(out))


# --------------------------------------------------------------------- the simulator's side


class SimLink(Protocol):
    """What carries the simulator's frames (the runtime's Zenoh link, or a test's
    in-process queue)."""

    def send_to(self, robot_id: int, data: bytes) -> None:
        """Send ``data`` to the process of robot ``robot_id`` (best effort)."""
        ...

    def receive_wait(self, timeout_s: float) -> list[bytes]:
        """Wait up to ``timeout_s`` for at least one frame from the robots, then
        return every frame that arrived."""
        ...


@dataclass(slots=True)
class RemoteStats:
    """What the simulator saw of its remote robots."""

    ticks: int = 0
    answered: Counter[int] = field(default_factory=Counter)
    """Ticks whose command arrived in time, per robot."""
    missed: Counter[int] = field(default_factory=Counter)
    """Ticks stepped without the robot's command, per robot."""
    last_answered: dict[int, int] = field(default_factory=dict)
    """The last tick each robot answered in time."""
    deaths: Counter[int] = field(default_factory=Counter)
    """Times each robot was declared dead (``dead_after`` missed deadlines in a row)."""
    drops: Counter[LinkDrop] = field(default_factory=Counter)
    duplicates: int = 0
    """Second answers to a tick already answered (the reply to a re-sent
    observation crossing the first reply): expected, not an error."""
    resends: int = 0
    wait_s: float = 0.0
    """Wall time spent waiting for commands (the first tick's wait included)."""
    start_s: float = 0.0
    """Wall time the first tick waited (the robots' processes starting)."""


_STOP = Command()


class RemoteTeam:
    """A team policy (:class:`stp.sim.policy.TeamPolicy`) whose robots are driven by
    other processes over ``link``; see the module docstring for the clock."""

    def __init__(self, link: SimLink, link_key: bytes, *, run_id: int, deadline_s: float = 0.5,
                 dead_after: int = 3, watchdog_ticks: int = 2, start_timeout_s: float = 60.0,
                 resend_s: float = 0.05, clock: Callable[[], float] = time.monotonic) -> None:
        for name, v in (("deadline_s", deadline_s), ("start_timeout_s", start_timeout_s),
                        ("resend_s", resend_s)):
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ConfigError(f"{name} must be a positive number of seconds, got {v!r}")
        for name, n in (("dead_after", dead_after), ("watchdog_ticks", watchdog_ticks)):
            if not isinstance(n, int) or n < 1:
                raise ConfigError(f"{name} must be a positive integer, got {n!r}")
        self.link = link
        self.link_key = link_key
        self.run_id = run_id
        self.deadline_s = float(deadline_s)
        self.dead_after = dead_after
        self.watchdog_ticks = watchdog_ticks
        self.start_timeout_s = float(start_timeout_s)
        self.resend_s = float(resend_s)
        self.clock = clock
        self.ids: tuple[int, ...] = ()
        self.keys: dict[int, bytes] = {}
        self.stats = RemoteStats()
        self._last: dict[int, Command] = {}
        self._since: dict[int, int] = {}
        self._streak: dict[int, int] = {}
        self._dead: set[int] = set()
        self._seen: dict[int, tuple[int, int]] = {}
        self._tick = -1
        self._ann: dict[int, dict[str, Scalar]] = {}
        self._got_ann: dict[int, tuple[tuple[str, Scalar], ...]] = {}

    def reset(self, env: Any, team: Team, rng: Any) -> None:
        """A new run: the robots of ``team``, their keys, fresh statistics."""
        self.ids = tuple(env.robot_ids(team))
        self.keys = {i: robot_key(self.link_key, i) for i in self.ids}
        self.stats = RemoteStats()
        self._last = {i: _STOP for i in self.ids}
        self._since = {i: 0 for i in self.ids}
        self._streak = {i: 0 for i in self.ids}
        self._dead = set()
        self._seen = {}
        self._tick = -1
        self._ann = {}
        self._got_ann = {}

    @property
    def dead(self) -> frozenset[int]:
        """The robots the simulator currently does not wait for."""
        return frozenset(self._dead)

    def _accept(self, frames: list[bytes], tick: int, got: dict[int, Command]) -> None:
        for f in frames:
            try:
                m = decode_link(f, self.keys)
            except LinkError as exc:
                self.stats.drops[exc.kind] += 1
                continue
            if not isinstance(m, CommandMsg):
                self.stats.drops[LinkDrop.MALFORMED] += 1
                continue
            prev = self._seen.get(m.robot)
            if prev is not None and (m.epoch, m.seq) <= prev:
                self.stats.drops[LinkDrop.REPLAYED] += 1
                continue
            self._seen[m.robot] = (m.epoch, m.seq)
            if m.tick <= self.stats.last_answered.get(m.robot, -1) or (m.tick == tick
                                                                        and m.robot in got):
                self.stats.duplicates += 1
            elif m.tick < tick:
                self.stats.drops[LinkDrop.LATE] += 1
            elif m.tick > tick:
                self.stats.drops[LinkDrop.MALFORMED] += 1  # answers a tick not yet sent
            else:
                got[m.robot] = m.command
                self._got_ann[m.robot] = m.annotations

    def act(self, env: Any, team: Team) -> dict[int, Command]:
        """Send this tick's observations, collect the commands (see the clock)."""
        tick = self._tick = self._tick + 1
        self.stats.ticks += 1
        now = float(env.t_s)
        frames = {i: encode_observation(Observation(self.run_id, i, tick, now, env.observe(i, team)),
                                        self.keys[i]) for i in self.ids}
        for i in self.ids:
            self.link.send_to(i, frames[i])
        got: dict[int, Command] = {}
        t0 = self.clock()
        limit = t0 + (self.start_timeout_s if tick == 0 else self.deadline_s)
        next_resend = t0 + self.resend_s
        while True:
            waiting = [i for i in self.ids if i not in got and i not in self._dead]
            if not waiting:
                break
            t = self.clock()
            if t >= limit:
                break
            if t >= next_resend:
                for i in waiting:
                    self.link.send_to(i, frames[i])
                    self.stats.resends += 1
                next_resend = t + self.resend_s
            self._accept(self.link.receive_wait(max(0.0, min(limit, next_resend) - t)), tick, got)
        # commands already in the queue for dead robots (they answer; no waiting)
        self._accept(self.link.receive_wait(0.0), tick, got)
        waited = self.clock() - t0
        self.stats.wait_s += waited
        if tick == 0:
            self.stats.start_s = waited
        out: dict[int, Command] = {}
        self._ann = {i: dict(self._got_ann.get(i, ())) for i in sorted(got)}
        self._got_ann = {}
        for i in self.ids:
            c = got.get(i)
            if c is not None:
                self._last[i], self._since[i], self._streak[i] = c, 0, 0
                self._dead.discard(i)
                self.stats.answered[i] += 1
                self.stats.last_answered[i] = tick
                out[i] = c
                continue
            self.stats.missed[i] += 1
            self._since[i] += 1
            self._streak[i] += 1
            if self._streak[i] >= self.dead_after and i not in self._dead:
                self._dead.add(i)
                self.stats.deaths[i] += 1
            out[i] = self._last[i] if self._since[i] < self.watchdog_ticks else _STOP
        return out

    def annotations(self, env: Any, team: Team) -> dict[int, dict[str, Scalar]]:
        """The annotations of the robots that answered the last tick (the runner's
        recording hook): a robot whose command did not arrive has none."""
        return self._ann

    def finish(self, repeats: int = 3) -> None:
        """Tell every robot the run is over (sent ``repeats`` times against loss)."""
        for _ in range(repeats):
            for i in self.ids:
                self.link.send_to(i, encode_end(EndOfRun(self.run_id, i, max(self._tick, 0)),
                                                self.keys[i]))
