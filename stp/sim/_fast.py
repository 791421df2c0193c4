"""Fast constructors for the value objects built at every control tick.

:class:`~stp.world.RobotState`, :class:`~stp.world.BallState` and
:class:`~stp.world.WorldState` are frozen slotted dataclasses; their generated
``__init__`` sets each field through ``object.__setattr__``, which costs about a
microsecond per object, and the sensing builds a few dozen of them per control
tick (the skills one :class:`~stp.robot.Command` per robot, which is one too).
The constructors here build the *same* objects twice as fast: a private "twin"
class with the same slots assigns the fields directly, then the instance's class
is switched to the real one (CPython allows this between classes with the same
slot layout). The result is an ordinary instance of the real class (equal,
same hash, same repr, still frozen).

The trick relies on the classes' fields; at import the module checks that they
are exactly the expected ones (no ``__post_init__``, no extra fields) and that a
twin-built object equals a normally built one, and otherwise falls back to the
classes' own constructors, so a change to :mod:`stp.world` or :mod:`stp.robot`
can never make these build something different.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from stp.robot import Command
from stp.world import BallState, GameState, Possession, RobotState, Vec, WorldState

__all__ = ["robot_state", "ball_state", "world_state", "command", "FAST", "twin_usable"]


class _RobotTwin:
    __slots__ = ("id", "pos", "heading", "vel", "omega", "active", "has_ball")

    def __init__(self, id: int, pos: Vec, heading: float, vel: Vec, omega: float,  # noqa: A002
                 active: bool, has_ball: bool) -> None:
        self.id = id
        self.pos = pos
        self.heading = heading
        self.vel = vel
        self.omega = omega
        self.active = active
        self.has_ball = has_ball
        self.__class__ = RobotState  # type: ignore[assignment]


class _BallTwin:
    __slots__ = ("pos", "vel", "age_s")

    def __init__(self, pos: Vec, vel: Vec, age_s: float = 0.0) -> None:
        self.pos = pos
        self.vel = vel
        self.age_s = age_s
        self.__class__ = BallState  # type: ignore[assignment]


class _WorldTwin:
    __slots__ = ("t_s", "ball", "own", "opponents", "possession", "game")

    def __init__(self, t_s: float, ball: BallState, own: tuple[RobotState, ...],
                 opponents: tuple[RobotState, ...], possession: Possession,
                 game: GameState) -> None:
        self.t_s = t_s
        self.ball = ball
        self.own = own
        self.opponents = opponents
        self.possession = possession
        self.game = game
        self.__class__ = WorldState  # type: ignore[assignment]


class _CommandTwin:
    __slots__ = ("vel", "omega", "kick_speed_mps", "dribble")

    def __init__(self, vel: Vec, omega: float, kick_speed_mps: float, dribble: bool) -> None:
        self.vel = vel
        self.omega = omega
        self.kick_speed_mps = kick_speed_mps
        self.dribble = dribble
        self.__class__ = Command  # type: ignore[assignment]


def twin_usable(real: type, twin: type, sample: tuple[Any, ...]) -> bool:
    """True if ``twin`` builds exactly what ``real`` does: the same fields as slots, in
    the same order, no ``__post_init__``, and on ``sample`` an object of ``real``
    equal to, hashing and printing like the one ``real(*sample)`` builds. Modules
    with a twin of their own use it this way."""
    try:
        names = tuple(f.name for f in dataclasses.fields(real))
        if (names != getattr(twin, "__slots__", None) or tuple(getattr(real, "__slots__", ())) != names
                or hasattr(real, "__post_init__")):
            return False
        a, b = twin(*sample), real(*sample)
        return type(a) is real and a == b and hash(a) == hash(b) and repr(a) == repr(b)
    except Exception:  # pragma: no cover - any surprise: use the real constructor
        return False


_rs_ok = twin_usable(RobotState, _RobotTwin, (3, (1.0, 2.0), 0.5, (0.1, 0.2), 0.3, True, False))
_bs_ok = twin_usable(BallState, _BallTwin, ((1.0, 2.0), (0.1, 0.2)))
_ws_ok = twin_usable(WorldState, _WorldTwin, (
    1.0, BallState((1.0, 2.0)), (RobotState(1, (0.0, 0.0), 0.0),), (), Possession.OURS,
    GameState.RUNNING))
_cm_ok = twin_usable(Command, _CommandTwin, ((1.0, 2.0), 0.5, 3.0, False))

FAST: bool = _rs_ok and _bs_ok and _ws_ok and _cm_ok
"""True if the fast constructors are in use (they are on CPython with the current
:mod:`stp.world` and :mod:`stp.robot`)."""

robot_state: Callable[[int, Vec, float, Vec, float, bool, bool], RobotState] = (
    _RobotTwin if _rs_ok else RobotState)  # type: ignore[assignment]
"""``robot_state(id, pos, heading, vel, omega, active, has_ball)``: a RobotState
(all fields positional)."""
command: Callable[[Vec, float, float, bool], Command] = (
    _CommandTwin if _cm_ok else Command)  # type: ignore[assignment]
"""``command(vel, omega, kick_speed_mps, dribble)``: a Command (all fields positional;
``Command()``'s defaults are ``(0.0, 0.0), 0.0, 0.0, False``)."""
ball_state: Callable[..., BallState] = (
    _BallTwin if _bs_ok else BallState)  # type: ignore[assignment]
"""``ball_state(pos, vel[, age_s])``: a BallState."""
world_state: Callable[[float, BallState, tuple[RobotState, ...], tuple[RobotState, ...],
                       Possession, GameState], WorldState] = (
    _WorldTwin if _ws_ok else WorldState)  # type: ignore[assignment]
"""``world_state(t_s, ball, own, opponents, possession, game)``: a WorldState (all
fields positional)."""
