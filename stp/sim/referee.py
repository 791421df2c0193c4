"""The referee: turns what happens to the ball into a per-run event log.

Events: goals; ball out of play; kicks, and among them shots (a kick whose path
meets the goal mouth within the ball's rolling reach) and passes (a kick towards
a teammate); completed passes; interceptions (an opponent takes a pass or shot);
captures, losses and tackles; possession changes; the 3 m carrying limit.

The referee keeps the team possession (:class:`~stp.sim.possession.PossessionTracker`)
and the game state (:class:`stp.world.GameState`, the vocabulary's ``gamestates``, in
our team's view). Its per-step work is one bounds check on the ball position.

**Restarts** (in scenarios that restart play, such as a match; the MSL rules follow
FIFA Laws 15-17 and 8): when the ball goes out the game is ``stopped``; after the
scenario's delay the ball is placed and the game state names the restart and the
team that takes it, which is the team that did *not* touch the ball last (the last
touch includes deflections off any part of a robot):

- over a touch line: a throw-in (``throwin_*``), the ball where it crossed,
  :data:`SET_PIECE_INSET_M` inside the touch line (a robot takes it from the field:
  a ball on the line goes out again at the first touch);
- over a goal line, last touched by the attackers: a goal kick (``goalkick_*``) for
  the defending team, the ball at the front corner of its goal area on the side
  where it crossed (FIFA Law 16: anywhere in the goal area);
- over a goal line, last touched by the defenders: a corner kick (``corner_*``),
  the ball :data:`SET_PIECE_INSET_M` inside both lines at the corner on that side
  (0.71 m from the corner, inside the rules' 0.75 m corner arc);
- after a goal: a kick-off (``kickoff_*``) for the team that conceded, at the centre;
- nobody touched it: a dropped ball where it crossed, moved onto the field.

The set-piece state lasts until a robot touches the ball, the ball has moved
``set_piece_move_m`` from its spot, or ``set_piece_timeout_s`` passed; then the
game is ``running``. A ball that comes back onto the field after going out (off
the wall) is not in play again until a restart.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from stp.sim.field import FieldGeometry
from stp.sim.possession import PossessionConfig, PossessionTracker
from stp.sim.specs import PhysicsEvent
from stp.sim.teams import Team
from stp.world import GameState, Vec

__all__ = ["EventKind", "Event", "RefereeConfig", "Referee", "restart_after", "SET_PIECE_INSET_M"]

SET_PIECE_INSET_M = 0.5
"""Throw-ins and corners are placed this far inside the lines (estimate; see above)."""

Scalar = bool | int | float | str


class EventKind(enum.StrEnum):
    """What happened."""

    GOAL = "goal"
    """The whole ball crossed a goal line between the posts; ``team`` scored."""
    OUT = "out"
    """The whole ball left the field elsewhere; ``team`` touched it last."""
    KICK = "kick"
    """A robot of ``team`` kicked the ball (every kick, shots and passes too)."""
    SHOT = "shot"
    """A kick whose path meets the goal line it attacks within the goal mouth widened by
    ``RefereeConfig.shot_window_m`` each side (``data['on_target']``: inside the
    posts), within rolling reach, with no teammate in the lane before the goal."""
    PASS = "pass"
    """A kick towards a teammate (within ``pass_lane_m`` of its line, ahead, within
    reach); ``robots`` = (kicker, intended receiver)."""
    PASS_COMPLETED = "pass_completed"
    """A teammate of the kicker took the kicked ball (a pass, or a kick that was not
    recognised as one: ``data['announced']`` says which); ``robots`` = (kicker,
    receiver)."""
    INTERCEPTION = "interception"
    """``team`` took the other team's kicked ball in flight (``data['of']``: pass,
    shot or kick); ``robots`` = (interceptor, kicker)."""
    CAPTURE = "capture"
    """A robot took the ball into its handler."""
    LOSS = "loss"
    """The holder lost the ball without kicking (``data['reason']``)."""
    TACKLE = "tackle"
    """``team`` took the ball from a holder; ``robots`` = (tackler, previous holder)."""
    POSSESSION = "possession"
    """Team possession changed; ``team`` is the new one (``None``: nobody's)."""
    CARRY_LIMIT = "carry_limit"
    """A robot carried the ball further than the rules' 3 m limit."""
    RESTART = "restart"
    """Play restarted with the ball placed at ``data['x_m'], data['y_m']``;
    ``data['game']`` is the game state (ours), ``team`` the team that takes it
    (scenarios that restart play, such as a match)."""
    RUNNING = "running"
    """A set piece was taken (or timed out): the game is running again."""


@dataclass(frozen=True, slots=True)
class Event:
    """One logged event. ``team`` is ``"ours"``/``"theirs"`` or ``None``; ``robots``
    are robot ids within their teams (see :class:`EventKind` for their order)."""

    t_s: float
    kind: EventKind
    team: str | None = None
    robots: tuple[int, ...] = ()
    data: Mapping[str, Scalar] = field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class RefereeConfig:
    """How the referee classifies kicks."""

    pass_lane_m: float = 1.0
    """A teammate within this distance of the kick's line (ahead of it, where its
    current velocity takes it by the time the ball arrives) is the pass's receiver."""
    shot_window_m: float = 0.5
    """A kick towards their goal line counts as a shot when its path crosses the line
    within this distance outside either post (``data['on_target']`` says whether it
    is inside the posts), so that a shot aimed at the goal that goes wide is an
    attempt, not a lost ball (``docs/semantics.md``, "Attack outcomes"). Estimate:
    the shooting skill kicks within 0.04 rad of its aim (``shoot_aim_tolerance_rad``,
    :mod:`stp.sim.skills._common`), 0.3 m at 8 m, plus the shooter's own localisation
    and heading error (``SensingConfig``): about half a metre."""
    reach_margin_m: float = 1.0
    """A pass or shot counts if the ball's rolling reach plus this covers the distance."""
    possession: PossessionConfig = field(default_factory=PossessionConfig)
    set_piece_move_m: float = 0.5
    """A set piece is taken once the ball has moved this far from its spot (estimate)."""
    set_piece_timeout_s: float = 7.0
    """A set piece nobody takes turns into running play after this long (estimate,
    of the order of the MSL referee's restart timeout)."""


class Referee:
    """Watches one run. ``robots`` lists ``(team, id)`` by world index."""

    def __init__(self, geometry: FieldGeometry, robots: Sequence[tuple[Team, int]],
                 ball_radius_m: float, rolling_decel_mps2: float,
                 config: RefereeConfig | None = None, *,
                 reach: Callable[[float], float] | None = None) -> None:
        self.geometry = geometry
        self.robots = tuple(robots)
        self.config = config if config is not None else RefereeConfig()
        self.possession = PossessionTracker(self.config.possession)
        self._r = ball_radius_m
        self._decel = rolling_decel_mps2
        self._reach = reach if reach is not None else (
            lambda v: v * v / (2 * rolling_decel_mps2))
        """How far a ball kicked at a speed travels (the physics' ball model)."""
        self._hw, self._hl = geometry.half_width_m, geometry.half_length_m
        self.log: list[Event] = []
        self.ball_in_play = True
        self.game = GameState.RUNNING
        """The game state, our team's view."""
        self.goals: dict[Team, int] = {Team.OURS: 0, Team.THEIRS: 0}
        self._pending: tuple[Team, int, str] | None = None  # (team, kicker index, "pass"/"shot"/"kick")
        self._last_touch = -1
        self._set_piece: tuple[float, Vec] | None = None  # (since, spot)

    def reset(self, holder: int = -1, game: GameState = GameState.RUNNING) -> None:
        """Start a new run (``holder``: the index of a robot holding the ball, or -1;
        ``game``: the starting game state, ours)."""
        self.log.clear()
        self.ball_in_play = True
        self.game = game
        self._set_piece = None
        self.goals = {Team.OURS: 0, Team.THEIRS: 0}
        self._pending = None
        self._last_touch = holder
        self.possession.reset(self.robots[holder][0] if holder >= 0 else None)

    # ------------------------------------------------------------------ helpers

    def _emit(self, t: float, kind: EventKind, team: Team | None, robots: tuple[int, ...] = (),
              **data: Scalar) -> None:
        self.log.append(Event(t, kind, None if team is None else team.value, robots, data))

    def _possession_changed(self, t: float) -> None:
        team = self.possession.team
        self._emit(t, EventKind.POSSESSION, team, (),
                   in_flight=self.possession.in_flight)

    # ------------------------------------------------------------------ inputs

    def on_physics(self, t: float, ev: PhysicsEvent, ball: tuple[float, float, float, float],
                   robots: Sequence[Sequence[float]]) -> None:
        """Handle one ball-handler event; ``robots`` are the robots' states
        ``(x, y, heading, vx, vy, omega)`` by index."""
        team, rid = self.robots[ev.robot]
        self._last_touch = ev.robot
        if ev.kind == "capture":
            self._emit(t, EventKind.CAPTURE, team, (rid,))
            pend, self._pending = self._pending, None
            if pend is not None:
                pteam, kicker, what = pend
                kid = self.robots[kicker][1]
                if pteam is team and kicker != ev.robot and what != "shot":
                    self._emit(t, EventKind.PASS_COMPLETED, team, (kid, rid),
                               announced=what == "pass")
                elif pteam is not team:
                    self._emit(t, EventKind.INTERCEPTION, team, (rid, kid), of=what)
            if self.possession.on_capture(team):
                self._possession_changed(t)
        elif ev.kind == "kick":
            what = self._classify_kick(t, ev.robot, ball, robots)
            self._pending = (team, ev.robot, what)
            if self.possession.on_kick(team):
                self._possession_changed(t)
        elif ev.kind == "release":
            if ev.reason in ("kick", "tackled", "placed"):
                return
            self._emit(t, EventKind.LOSS, team, (rid,), reason=ev.reason)
            if self.possession.on_loss():
                self._possession_changed(t)
        elif ev.kind == "tackle":
            victim = self.robots[int(ev.value)][1]
            self._emit(t, EventKind.TACKLE, team, (rid, victim))
        elif ev.kind == "carry_limit":
            self._emit(t, EventKind.CARRY_LIMIT, team, (rid,), distance_m=round(ev.value, 3))

    def _classify_kick(self, t: float, i: int, ball: tuple[float, float, float, float],
                       robots: Sequence[Sequence[float]]) -> str:
        team, rid = self.robots[i]
        x0, y0, vx, vy = ball
        speed = math.hypot(vx, vy)
        self._emit(t, EventKind.KICK, team, (rid,), speed_mps=round(speed, 3))
        if speed <= 0.0:
            return "kick"
        reach = self._reach(speed) + self.config.reach_margin_m
        ux, uy = vx / speed, vy / speed
        best, best_perp, best_along = -1, self.config.pass_lane_m, math.inf
        for j, (tm, _) in enumerate(self.robots):
            if j == i or tm is not team:
                continue
            rx, ry, _, rvx, rvy, _ = robots[j]
            # where the teammate will be when the ball gets there (passes lead a runner)
            along0 = (rx - x0) * ux + (ry - y0) * uy
            ahead = max(0.0, min(along0 / speed, 3.0))
            dx, dy = rx + rvx * ahead - x0, ry + rvy * ahead - y0
            along = dx * ux + dy * uy
            perp = abs(dx * uy - dy * ux)
            if 0 < along <= reach and perp <= best_perp:
                best, best_perp, best_along = j, perp, along
        y_goal = team.sign * self._hl
        if vy * team.sign > 0:
            s = (y_goal - y0) / vy
            x_at = x0 + vx * s
            half = self.geometry.goal_width_m / 2
            if (abs(x_at) < half + self.config.shot_window_m and s * speed <= reach
                    and best_along >= s * speed):
                self._emit(t, EventKind.SHOT, team, (rid,), x_at_goal_m=round(x_at, 3),
                           on_target=abs(x_at) < half)
                return "shot"
        if best >= 0:
            self._emit(t, EventKind.PASS, team, (rid, self.robots[best][1]))
            return "pass"
        return "kick"

    def check_ball(self, t: float, x: float, y: float, last_touch: int | None = None) -> bool:
        """Per-step check of the ball position; True if the ball just went out or in.
        ``last_touch`` is the world index of the robot that touched the ball last
        (the physics', deflections included); without it, the last handler event's."""
        r = self._r
        if -self._hw - r <= x <= self._hw + r and -self._hl - r <= y <= self._hl + r:
            return False
        if not self.ball_in_play:
            return False
        self.ball_in_play = False
        self.game = GameState.STOPPED
        self._set_piece = None
        toucher = self._last_touch if last_touch is None else last_touch
        tteam = self.robots[toucher][0] if toucher >= 0 else None
        trobots = (self.robots[toucher][1],) if toucher >= 0 else ()
        if abs(x) < self.geometry.goal_width_m / 2 and abs(y) > self._hl + r:
            scorer = Team.OURS if y > 0 else Team.THEIRS
            self.goals[scorer] += 1
            self._emit(t, EventKind.GOAL, scorer, trobots,
                       last_touch="" if tteam is None else tteam.value)
        else:
            where = "touch line" if abs(x) > self._hw + r else "goal line"
            self._emit(t, EventKind.OUT, tteam, trobots, line=where, x_m=round(x, 3),
                       y_m=round(y, 3))
        self._pending = None
        if self.possession.on_out():
            self._possession_changed(t)
        return True

    def on_restart(self, t: float, pos: tuple[float, float],
                   game: GameState = GameState.DROPPED_BALL) -> None:
        """The ball was put back into play at ``pos`` (nobody's) for the set piece
        ``game`` (ours)."""
        self._pending = None
        self.ball_in_play = True
        self.game = game
        self._set_piece = (t, pos)
        self._last_touch = -1
        v = game.value
        team = Team.OURS if v.endswith("_ours") else Team.THEIRS if v.endswith("_theirs") else None
        self._emit(t, EventKind.RESTART, team, (), x_m=round(pos[0], 3), y_m=round(pos[1], 3),
                   game=v)
        if self.possession.on_out():
            self._possession_changed(t)

    def start_set_piece(self, t: float, pos: tuple[float, float]) -> None:
        """A run that starts in a set piece (a set-up's game state): it is taken, and
        the game runs, as after :meth:`on_restart` (no restart event: the ball was
        never out)."""
        self._set_piece = (t, pos)

    @property
    def in_set_piece(self) -> bool:
        """True between a restart and the moment the set piece is taken."""
        return self._set_piece is not None

    def set_piece_tick(self, t: float, ball: Vec, touched: bool) -> None:
        """Control-rate check during a set piece: once a robot touched the ball, the
        ball moved far enough, or the time ran out, the game is running."""
        sp = self._set_piece
        if sp is None:
            return
        since, (px, py) = sp
        cfg = self.config
        if (touched or math.hypot(ball[0] - px, ball[1] - py) >= cfg.set_piece_move_m
                or t - since >= cfg.set_piece_timeout_s):
            self._set_piece = None
            self.game = GameState.RUNNING
            self._emit(t, EventKind.RUNNING, None, ())

    def on_tick(self, t: float, ball_speed_mps: float) -> None:
        """Control-rate check: a pass or shot that has come to rest has ended."""
        if self.possession.in_flight and self.possession.on_ball_speed(ball_speed_mps):
            self._pending = None
            self._possession_changed(t)


def restart_after(geometry: FieldGeometry, event: Event) -> tuple[GameState, Vec]:
    """The restart the MSL rules give after a ``goal`` or ``out`` event: the game
    state (our view) and where the ball is placed (see the module docstring)."""
    g = geometry
    hw, hl = g.half_width_m, g.half_length_m
    if event.kind is EventKind.GOAL:
        return (GameState.KICKOFF_THEIRS if event.team == Team.OURS.value
                else GameState.KICKOFF_OURS, (0.0, 0.0))
    if event.kind is not EventKind.OUT:
        raise ValueError(f"no restart after a {event.kind.value!r} event")
    x, y = float(event.data.get("x_m", 0.0)), float(event.data.get("y_m", 0.0))
    sx = 1.0 if x >= 0 else -1.0
    sy = 1.0 if y >= 0 else -1.0
    toucher = event.team
    if toucher is None:
        return GameState.DROPPED_BALL, (max(-hw + 0.5, min(hw - 0.5, x)),
                                        max(-hl + 0.5, min(hl - 0.5, y)))
    taker = "theirs" if toucher == Team.OURS.value else "ours"
    if event.data.get("line") == "touch line":
        inset = SET_PIECE_INSET_M
        return GameState(f"throwin_{taker}"), (sx * (hw - inset),
                                               max(-hl + inset, min(hl - inset, y)))
    # over a goal line: the end at sy is defended by ours at y < 0, theirs at y > 0
    defender = "theirs" if sy > 0 else "ours"
    if taker == defender:
        return (GameState(f"goalkick_{taker}"),
                (sx * g.goal_area_width_m / 2, sy * (hl - g.goal_area_depth_m)))
    return GameState(f"corner_{taker}"), (sx * (hw - SET_PIECE_INSET_M),
                                          sy * (hl - SET_PIECE_INSET_M))
