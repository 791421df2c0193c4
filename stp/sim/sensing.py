"""What each robot senses: a per-robot world model from the true state, with
seeded noise that grows with distance, latency, occlusion of the ball by robots
and missed ball detections.

- **Latency** is a delay line: a robot's world model at time ``t`` is built from
  the true state at ``t - latency`` (rounded to whole physics steps).
- **Noise** is Gaussian, one vector per robot and control tick from that robot's
  own random stream (drawn in blocks of ticks for speed), so a robot's noise does
  not depend on whether it or others were observed. As on real MSL teams, each
  robot localises itself and broadcasts its estimate: a robot's pose and velocity
  carry *its own* localisation noise, and its teammates see that same estimate.
  The ball and the opponents carry each observer's own vision noise, whose
  standard deviation grows linearly with the observer's distance to them
  (omnidirectional vision resolves less per metre further out), so two robots of
  a team see different worlds.
- **The ball is not always seen.** It is hidden when the line from the observer
  to it passes through another robot's body (a disc of half the footprint), and
  each tick it is missed with a probability that grows with distance (one
  uniform draw per robot and tick from that robot's *detection* stream, drawn
  whether used or not). A robot that does not see the ball keeps its last
  estimate, and ``world.ball.age_s`` says how old it is (0 when it was seen at
  this observation). ``docs/semantics.md`` says what predicates read then.
- **Sharing**: by default world models do *not* share ball estimates (each robot
  believes its own eyes; the runtime may fuse its teammates' estimates over its
  transport, using ``age_s``). ``SensingConfig(share_ball=True)`` makes a robot
  that does not see the ball take the estimate of the teammate nearest the ball
  that does, as MSL teams do over their network.
- **Frames**: a world model is in its team's frame. Ours are in the field frame;
  the opponents' are mirrored (``x, y -> -x, -y``, heading ``+ pi``), so that in
  every world model the robot's own goal is at ``y = -L/2`` and the skills and
  decision functions work unchanged for both teams. Commands from the opponents'
  frame are mirrored back by :class:`~stp.sim.env.SimEnv`.

Team possession and who holds the ball are not noisy (robots share them over the
team's network, and the handler's ball sensor is reliable).

The defaults are :data:`SENSING_DEFAULTS`; ``docs/simulator.md`` gives the source
or the reasoning for each.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields

import numpy as np

from stp.errors import ConfigError
from stp.sim._fast import ball_state, robot_state, twin_usable, world_state
from stp.sim.teams import Team
from stp.world import BallState, GameState, Possession, RobotState, WorldState

__all__ = ["SensingConfig", "SENSING_DEFAULTS", "Snapshot", "Sensing", "world_from_snapshot",
           "snapshot"]

_PI = math.pi
_TWO_PI = 2 * math.pi
_BLOCK = 64
"""Ticks of noise drawn at once per robot (the draws are the same as one per tick)."""


@dataclass(frozen=True, slots=True)
class SensingConfig:
    """Noise (standard deviations), latency, occlusion and missed detections of
    every robot's world model. ``SensingConfig.ideal()`` turns everything off.

    Sources (see the table in ``docs/simulator.md``): the *shape* -- ball and
    obstacle errors that grow with distance, shared localisation, ball sharing
    over the network -- is that of J. Silva, N. Lau, A. J. R. Neves, J. Rodrigues,
    J. L. Azevedo, "World modeling on an MSL robotic soccer team", Mechatronics
    21 (2011), a study of the CAMBADA team's omnidirectional vision. The
    magnitudes are estimates: decimetres at MSL distances, and a latency of the
    order of the Falcons' ball-tracker grouping window (``groupingDt`` 0.04 s,
    "a bit more than heartbeat duration", ``config/worldModelBallTrackerConfig.yaml``,
    Falcons-Robocup/code commit 77deeb42) plus a camera frame."""

    pos_noise_m: float = 0.05
    """Own localisation, position (estimate: a few cm on a line-based localisation)."""
    heading_noise_rad: float = 0.02
    """Own localisation and other robots' headings (estimate: about a degree)."""
    vel_noise_mps: float = 0.1
    """Velocity estimates of robots (estimate)."""
    ball_pos_noise_m: float = 0.03
    """Ball position error next to the observer (estimate)."""
    ball_vel_noise_mps: float = 0.1
    """Ball velocity error next to the observer (estimate)."""
    latency_s: float = 0.05
    """Age of the state a world model is built from (estimate, see above)."""
    ball_noise_per_m: float = 0.02
    """Growth of the ball position error per metre of distance: 0.13 m at 5 m,
    0.23 m at 10 m (estimate: decimetres at MSL distances)."""
    ball_vel_noise_per_m: float = 0.01
    """Growth of the ball velocity error per metre: 0.2 m/s at 10 m (estimate: the
    velocity of a filtered estimate, as CAMBADA's regression over several frames
    gives, not of one frame's difference)."""
    robot_pos_noise_m: float = 0.02
    """Position error of other robots (obstacles) next to the observer (estimate:
    the vocabularies' ``opponents ... sensed 0.02``; the error grows with distance)."""
    robot_noise_per_m: float = 0.03
    """Growth of that error per metre (estimate: obstacles are larger and less
    regular than the ball, so worse)."""
    ball_miss_prob: float = 0.02
    """Probability per control tick that a visible ball next to the observer is not
    detected (estimate)."""
    ball_miss_per_m: float = 0.01
    """Growth of that probability per metre: 0.12 at 10 m (estimate)."""
    occlusion: bool = True
    """Robots' bodies hide the ball from observers behind them."""
    share_ball: bool = False
    """A robot that does not see the ball takes the estimate of the teammate nearest
    the ball that sees it (off: the runtime's transport may do it)."""

    @classmethod
    def ideal(cls) -> SensingConfig:
        """No noise, no latency, no occlusion, no missed detections: every world
        model is the true state."""
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False, False)

    @classmethod
    def exact(cls) -> SensingConfig:
        """The same as :meth:`ideal` (its older name)."""
        return cls.ideal()

    @property
    def noisy(self) -> bool:
        """True if any noise is configured."""
        return any(v > 0 for v in (self.pos_noise_m, self.heading_noise_rad, self.vel_noise_mps,
                                   self.ball_pos_noise_m, self.ball_vel_noise_mps,
                                   self.ball_noise_per_m, self.ball_vel_noise_per_m,
                                   self.robot_pos_noise_m, self.robot_noise_per_m))

    @property
    def hides_ball(self) -> bool:
        """True if the ball can go unseen (occlusion or missed detections)."""
        return self.occlusion or self.ball_miss_prob > 0 or self.ball_miss_per_m > 0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in ("occlusion", "share_ball"):
                if not isinstance(v, bool):
                    raise ConfigError(f"sensing: {f.name} must be true or false, got {v!r}")
                continue
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and v >= 0
                                           and math.isfinite(v)):
                raise ConfigError(f"sensing: {f.name} must be a non-negative number, got {v!r}")
        for name in ("ball_miss_prob", "ball_miss_per_m"):
            if getattr(self, name) > 1:
                raise ConfigError(f"sensing: {name} must be at most 1, got {getattr(self, name)!r}")


SENSING_DEFAULTS = SensingConfig()
"""The default sensing model, one named constant for the vocabulary's declared
sensing errors to equal (``docs/simulator.md``, "Sensing")."""


@dataclass(frozen=True, slots=True)
class Snapshot:
    """The true state at one moment, as raw numbers: ball ``(x, y, vx, vy)``, each
    robot ``(x, y, heading, vx, vy, omega)`` by world index, the holder's index
    (-1: nobody), the team in possession and the game state (ours, as the
    referee declares it; mirrored for the opponents' world models)."""

    t_s: float
    ball: tuple[float, float, float, float]
    robots: tuple[tuple[float, float, float, float, float, float], ...]
    holder: int
    possession: Team | None
    game: GameState = GameState.RUNNING


class _SnapshotTwin:
    """:class:`Snapshot`'s fast constructor (see :mod:`stp.sim._fast`): the
    environment makes one per control tick."""

    __slots__ = ("t_s", "ball", "robots", "holder", "possession", "game")

    def __init__(self, t_s: float, ball: tuple[float, float, float, float],
                 robots: tuple[tuple[float, float, float, float, float, float], ...],
                 holder: int, possession: Team | None, game: GameState) -> None:
        self.t_s = t_s
        self.ball = ball
        self.robots = robots
        self.holder = holder
        self.possession = possession
        self.game = game
        self.__class__ = Snapshot  # type: ignore[assignment]


snapshot: Callable[[float, tuple[float, float, float, float],
                    tuple[tuple[float, float, float, float, float, float], ...], int,
                    Team | None, GameState], Snapshot] = (
    _SnapshotTwin if twin_usable(Snapshot, _SnapshotTwin, (
        1.0, (1.0, 2.0, 0.0, 0.0), ((0.0, 1.0, 0.5, 0.0, 0.0, 0.0),), 0, Team.OURS,
        GameState.RUNNING)) else Snapshot)  # type: ignore[assignment]
"""``snapshot(t_s, ball, robots, holder, possession, game)``: a :class:`Snapshot`
(all fields positional), built as fast as :mod:`stp.sim._fast` builds world states."""


_FLIP_GAME: dict[GameState, GameState] = {}
for _g in GameState:
    _v = _g.value
    _FLIP_GAME[_g] = (GameState(_v[:-5] + "_theirs") if _v.endswith("_ours")
                      else GameState(_v[:-7] + "_ours") if _v.endswith("_theirs") else _g)


def world_from_snapshot(snap: Snapshot, team: Team, robots: Sequence[tuple[Team, int]],
                        noise: Sequence[float] | None = None,
                        scales: tuple[float, float, float, float, float] = (0, 0, 0, 0, 0),
                        ) -> WorldState:
    """``team``'s world model from ``snap`` (mirrored for the opponents). ``robots``
    must be in (team, id) order within each team. ``noise`` holds
    ``5 * len(robots) + 4`` standard normal draws, scaled by ``scales`` =
    (position, heading, velocity, ball position, ball velocity): a plain,
    distance-independent reference (the simulator's own models are built by
    :class:`Sensing`)."""
    mirror = team is Team.THEIRS
    own: list[RobotState] = []
    opp: list[RobotState] = []
    holder = snap.holder
    if noise is None:
        for i, (tm, rid) in enumerate(robots):
            x, y, h, vx, vy, w = snap.robots[i]
            if mirror:
                x, y, vx, vy, h = -x, -y, -vx, -vy, h + _PI
            (own if tm is team else opp).append(
                RobotState(rid, (x, y), (h + _PI) % _TWO_PI - _PI, (vx, vy), w, True, holder == i))
        bx, by, bvx, bvy = snap.ball
    else:
        sp, sh, sv, sbp, sbv = scales
        k = 0
        for i, (tm, rid) in enumerate(robots):
            x, y, h, vx, vy, w = snap.robots[i]
            x += sp * noise[k]
            y += sp * noise[k + 1]
            h += sh * noise[k + 2]
            vx += sv * noise[k + 3]
            vy += sv * noise[k + 4]
            k += 5
            if mirror:
                x, y, vx, vy, h = -x, -y, -vx, -vy, h + _PI
            (own if tm is team else opp).append(
                RobotState(rid, (x, y), (h + _PI) % _TWO_PI - _PI, (vx, vy), w, True, holder == i))
        bx, by, bvx, bvy = snap.ball
        bx += sbp * noise[k]
        by += sbp * noise[k + 1]
        bvx += sbv * noise[k + 2]
        bvy += sbv * noise[k + 3]
    if mirror:
        bx, by, bvx, bvy = -bx, -by, -bvx, -bvy
    pos = Possession.NONE if snap.possession is None else snap.possession.possession(team)
    game = _FLIP_GAME[snap.game] if mirror else snap.game
    return WorldState(snap.t_s, BallState((bx, by), (bvx, bvy)), tuple(own), tuple(opp), pos, game)


class Sensing:
    """Per-robot world models for one run. ``robots`` lists ``(team, id)`` by world
    index, our team first, each team by id; ``rngs`` gives each robot its own
    noise stream and ``detect_rngs`` its own detection stream (missed ball
    detections; without it, no detection is missed). ``body_radius_m`` is the
    radius of the disc that hides the ball behind a robot."""

    def __init__(self, config: SensingConfig, robots: Sequence[tuple[Team, int]], dt_s: float,
                 rngs: Sequence[np.random.Generator],
                 detect_rngs: Sequence[np.random.Generator] | None = None, *,
                 body_radius_m: float = 0.26) -> None:
        if len(rngs) != len(robots) or (detect_rngs is not None and len(detect_rngs) != len(robots)):
            raise ValueError("one random stream per robot is needed")
        if not isinstance(config, SensingConfig):
            raise ConfigError(f"sensing: expected a SensingConfig, got {type(config).__name__}")
        self.config = c = config
        self.robots = tuple(robots)
        self.rngs = list(rngs)
        self.detect_rngs = list(detect_rngs) if detect_rngs is not None else None
        self.latency_steps = int(round(c.latency_s / dt_s))
        self._noisy = c.noisy
        self._hides = c.hides_ball
        self._miss = self.detect_rngs is not None and (c.ball_miss_prob > 0 or c.ball_miss_per_m > 0)
        self._occ_r2 = body_radius_m * body_radius_m
        self._k = 5 * len(self.robots) + 4
        self._line: deque[tuple[int, Snapshot]] = deque()
        self._current: Snapshot | None = None
        n = len(self.robots)
        self._views: list[WorldState | None] = [None] * n
        self._ids = [rid for _, rid in self.robots]
        self._n_ours = sum(1 for t, _ in self.robots if t is Team.OURS)
        if self.robots[: self._n_ours] != tuple(r for r in self.robots if r[0] is Team.OURS):
            raise ValueError("robots must list our team first")
        self._block = np.empty((n, _BLOCK, self._k))
        self._rows: list[list[float]] = []
        """This tick's row of the block as Python floats, per robot (converted per
        tick: a whole block at once cost more, and a run mostly ends mid-block)."""
        self._row = _BLOCK
        self._ublock = np.empty((n, _BLOCK))
        self._urows: list[list[float]] = []
        self._has = [False] * n
        self._ticked = -1
        self._last_ball: list[tuple[float, float, float, float] | None] = [None] * n
        """Each robot's last ball estimate (its team's frame) and when it was made."""
        self._last_seen = [0.0] * n
        self._seen: list[bool] = [True] * n
        self._ball_now: list[tuple[tuple[float, float, float, float], float]] = []

    def reset(self, step: int, snap: Snapshot) -> None:
        """Start with ``snap`` as the only (and oldest) known state, and make the
        world models of ``step`` at once (so that they are valid before the first
        control tick; that tick then uses them, drawing nothing twice)."""
        self._row = _BLOCK
        self._line.clear()
        self._line.append((step, snap))
        self._current = snap
        self._ticked = -1
        n = len(self.robots)
        self._last_ball = [None] * n
        self._last_seen = [snap.t_s] * n
        self.tick(step)

    def wants(self, step: int, control_every: int) -> bool:
        """True if the state at ``step`` will be needed by a later control tick."""
        return (step + self.latency_steps) % control_every == 0

    def push(self, step: int, snap: Snapshot) -> None:
        """Record the true state at ``step`` in the delay line."""
        self._line.append((step, snap))

    def tick(self, step: int) -> None:
        """A control tick at ``step``: pick the delayed state and draw every robot's
        noise and detection numbers (a second call for the same step does nothing)."""
        if step == self._ticked:
            return
        self._ticked = step
        want = step - self.latency_steps
        line = self._line
        while len(line) > 1 and line[1][0] <= want:
            line.popleft()
        self._current = cur = line[0][1]
        r = self._row
        if r == _BLOCK:
            if self._noisy:
                for i, g in enumerate(self.rngs):
                    g.standard_normal(out=self._block[i])
            if self._miss:
                assert self.detect_rngs is not None
                for i, g in enumerate(self.detect_rngs):
                    g.random(out=self._ublock[i])
                self._urows = self._ublock.tolist()
            r = 0
        self._row = r + 1
        if self._noisy:
            self._rows = self._block[:, r].tolist()  # [robot] -> this tick's floats
        n = len(self.robots)
        self._views = [None] * n
        h = cur.holder
        self._has = [j == h for j in range(n)]
        if self._hides:
            self._detect(cur, r)
        self._balls(cur)

    def _detect(self, snap: Snapshot, r: int) -> None:
        """Which robots see the ball at this tick (true positions)."""
        c = self.config
        bx, by = snap.ball[0], snap.ball[1]
        robots = snap.robots
        occ, r2 = c.occlusion, self._occ_r2
        p0, p1 = c.ball_miss_prob, c.ball_miss_per_m
        urows = self._urows if self._miss else None
        holder = snap.holder
        seen = []
        for i, rb in enumerate(robots):
            if i == holder:
                seen.append(True)
                continue
            ox, oy = rb[0], rb[1]
            dx, dy = bx - ox, by - oy
            d2 = dx * dx + dy * dy
            ok = True
            if urows is not None and urows[i][r] < p0 + p1 * math.sqrt(d2):
                ok = False
            elif occ and d2 > 0.0:
                for j, rj in enumerate(robots):
                    if j == i:
                        continue
                    qx, qy = rj[0] - ox, rj[1] - oy
                    t = qx * dx + qy * dy
                    if 0.0 < t < d2:
                        cross = qx * dy - qy * dx
                        if cross * cross < r2 * d2:
                            ok = False
                            break
            seen.append(ok)
        self._seen = seen

    def _balls(self, snap: Snapshot) -> None:
        """Every robot's ball estimate and its age at this tick (kept whether or not
        anyone looks, so that a robot's memory does not depend on who observed it)."""
        c = self.config
        n, k = len(self.robots), self._n_ours
        robots = snap.robots
        t_s = snap.t_s
        qb = 5 * n
        rows = self._rows if self._noisy else None
        sbp, sbv, kbp, kbv = (c.ball_pos_noise_m, c.ball_vel_noise_mps, c.ball_noise_per_m,
                              c.ball_vel_noise_per_m)
        seen, last, last_t = self._seen, self._last_ball, self._last_seen
        est: list[tuple[float, float, float, float] | None] = [None] * n
        for i in range(n):
            m = -1.0 if i >= k else 1.0
            bx, by, bvx, bvy = snap.ball
            bx, by, bvx, bvy = m * bx, m * by, m * bvx, m * bvy
            if seen[i]:
                if rows is not None:
                    z = rows[i]
                    d = _hypot(bx - m * robots[i][0], by - m * robots[i][1])
                    e_p, e_v = sbp + kbp * d, sbv + kbv * d
                    b = (bx + e_p * z[qb], by + e_p * z[qb + 1], bvx + e_v * z[qb + 2],
                         bvy + e_v * z[qb + 3])
                else:
                    b = (bx, by, bvx, bvy)
                est[i] = b
                last[i], last_t[i] = b, t_s
        if c.share_ball:
            bx, by = snap.ball[0], snap.ball[1]
            for lo, hi in ((0, k), (k, n)):
                best, bb = math.inf, None
                for j in range(lo, hi):
                    if est[j] is not None:
                        dj = _hypot(bx - robots[j][0], by - robots[j][1])
                        if dj < best:
                            best, bb = dj, est[j]
                if bb is not None:
                    for i in range(lo, hi):
                        if est[i] is None:
                            est[i] = bb
        out: list[tuple[tuple[float, float, float, float], float]] = []
        for i in range(n):
            now = est[i]
            if now is not None:
                out.append((now, 0.0))
                continue
            prev = last[i]
            if prev is None:  # never seen since reset: the truth at reset
                m = -1.0 if i >= k else 1.0
                bx, by, bvx, bvy = snap.ball
                prev = (m * bx, m * by, m * bvx, m * bvy)
                last[i], last_t[i] = prev, t_s
            out.append((prev, t_s - last_t[i]))
        self._ball_now = out

    def sees_ball(self, i: int) -> bool:
        """True if the robot with world index ``i`` saw the ball at the last tick."""
        return not self._hides or self._seen[i]

    def view(self, i: int) -> WorldState:
        """The world model of the robot with world index ``i`` at the last tick."""
        v = self._views[i]
        if v is None:
            if self._current is None:
                raise RuntimeError("sensing used before reset")
            self._team_views(self.robots[i][0])
            v = self._views[i]
            assert v is not None
        return v

    def _team_views(self, team: Team) -> None:
        """Build every world model of ``team`` for this tick (plain Python: on 2-vectors
        it beats numpy's per-call overhead)."""
        snap = self._current
        assert snap is not None
        c = self.config
        n, k = len(self.robots), self._n_ours
        ids, has, robots = self._ids, self._has, snap.robots
        mirror = team is Team.THEIRS
        m, hoff = (-1.0, _PI) if mirror else (1.0, 0.0)
        off, end = (k, n) if mirror else (0, k)
        oa, ob = (0, k) if mirror else (k, n)
        noisy = self._noisy
        zero = [0.0] * self._k
        noises = self._rows[off:end] if noisy else [zero] * (end - off)
        sp, sh, sv = c.pos_noise_m, c.heading_noise_rad, c.vel_noise_mps
        srp, krp = c.robot_pos_noise_m, c.robot_noise_per_m
        rs = robot_state
        two_pi, pi = _TWO_PI, _PI
        # the truth in this team's frame, heading shifted by +pi for the wrap below
        others = [(ids[j], m * x, m * y, h + hoff + pi, m * vx, m * vy, w, has[j], 5 * j)
                  for j, (x, y, h, vx, vy, w) in enumerate(robots[oa:ob], oa)]
        # each robot's self-estimate comes from its own stream; teammates share it
        own = []
        for j, z in enumerate(noises, off):
            x, y, h, vx, vy, w = robots[j]
            q = 5 * j
            own.append(rs(ids[j], (m * x + sp * z[q], m * y + sp * z[q + 1]),
                          (h + hoff + pi + sh * z[q + 2]) % two_pi - pi,
                          (m * vx + sv * z[q + 3], m * vy + sv * z[q + 4]), w, True, has[j]))
        own_t = tuple(own)
        pos = Possession.NONE if snap.possession is None else snap.possession.possession(team)
        views = self._views
        t_s = snap.t_s
        game = _FLIP_GAME[snap.game] if mirror else snap.game
        bs, ws = ball_state, world_state
        balls = self._ball_now
        for i, z in enumerate(noises, off):
            if krp > 0.0:
                x, y = m * robots[i][0], m * robots[i][1]
                hyp = _hypot
                opp_l = []
                for rid, tx, ty, th, tvx, tvy, w, hb, q in others:
                    e = srp + krp * hyp(tx - x, ty - y)
                    opp_l.append(rs(rid, (tx + e * z[q], ty + e * z[q + 1]),
                                    (th + sh * z[q + 2]) % two_pi - pi,
                                    (tvx + sv * z[q + 3], tvy + sv * z[q + 4]), w, True, hb))
                opp = tuple(opp_l)
            else:
                opp = tuple([rs(rid, (tx + srp * z[q], ty + srp * z[q + 1]),
                                (th + sh * z[q + 2]) % two_pi - pi,
                                (tvx + sv * z[q + 3], tvy + sv * z[q + 4]), w, True, hb)
                             for rid, tx, ty, th, tvx, tvy, w, hb, q in others])
            b, age = balls[i]
            ball = bs((b[0], b[1]), (b[2], b[3])) if age == 0.0 else bs(
                (b[0], b[1]), (b[2], b[3]), age)
            views[i] = ws(t_s, ball, own_t, opp, pos, game)


_hypot = math.hypot
