"""The referee: turns what happens to the ball into a per-run event log.

Events: goals; ball out of play; kicks, and among them shots (a kick whose path
meets the goal mouth within the ball's rolling reach) and passes (a kick towards
a teammate); completed passes; interceptions (an opponent takes a pass or shot);
captures, losses and tackles; possession changes; the 3 m carrying limit.

The referee keeps the team possession (:class:`~stp.sim.possession.PossessionTracker`).
Its per-step work is one bounds check on the ball position.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from stp.sim.field import FieldGeometry
from stp.sim.physics import PhysicsEvent
from stp.sim.possession import PossessionConfig, PossessionTracker
from stp.sim.teams import Team

__all__ = ["EventKind", "Event", "RefereeConfig", "Referee"]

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
    """A kick whose path meets the goal mouth it attacks, within rolling reach, with
    no teammate in the lane before the goal."""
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
    """Play restarted with the ball placed at ``data['x_m'], data['y_m']`` (scenarios
    with a simplified referee, such as a match)."""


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
    reach_margin_m: float = 1.0
    """A pass or shot counts if the ball's rolling reach plus this covers the distance."""
    possession: PossessionConfig = field(default_factory=PossessionConfig)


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
        self.goals: dict[Team, int] = {Team.OURS: 0, Team.THEIRS: 0}
        self._pending: tuple[Team, int, str] | None = None  # (team, kicker index, "pass"/"shot"/"kick")
        self._last_touch = -1

    def reset(self, holder: int = -1) -> None:
        """Start a new run (``holder``: the index of a robot holding the ball, or -1)."""
        self.log.clear()
        self.ball_in_play = True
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
            if (abs(x_at) < self.geometry.goal_width_m / 2 and s * speed <= reach
                    and best_along >= s * speed):
                self._emit(t, EventKind.SHOT, team, (rid,), x_at_goal_m=round(x_at, 3))
                return "shot"
        if best >= 0:
            self._emit(t, EventKind.PASS, team, (rid, self.robots[best][1]))
            return "pass"
        return "kick"

    def check_ball(self, t: float, x: float, y: float) -> bool:
        """Per-step check of the ball position; True if the ball just went out or in."""
        r = self._r
        if -self._hw - r <= x <= self._hw + r and -self._hl - r <= y <= self._hl + r:
            if not self.ball_in_play and abs(x) < self._hw and abs(y) < self._hl:
                self.ball_in_play = True
            return False
        if not self.ball_in_play:
            return False
        self.ball_in_play = False
        toucher = self._last_touch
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

    def on_restart(self, t: float, pos: tuple[float, float]) -> None:
        """The ball was put back into play at ``pos`` (nobody's)."""
        self._pending = None
        self.ball_in_play = True
        self._emit(t, EventKind.RESTART, None, (), x_m=round(pos[0], 3), y_m=round(pos[1], 3))
        if self.possession.on_out():
            self._possession_changed(t)

    def on_tick(self, t: float, ball_speed_mps: float) -> None:
        """Control-rate check: a pass or shot that has come to rest has ended."""
        if self.possession.in_flight and self.possession.on_ball_speed(ball_speed_mps):
            self._pending = None
            self._possession_changed(t)
