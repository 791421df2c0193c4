"""What each robot senses: a per-robot world model from the true state, with
seeded noise and latency.

- **Latency** is a delay line: a robot's world model at time ``t`` is built from
  the true state at ``t - latency`` (rounded to whole physics steps).
- **Noise** is Gaussian, one vector per robot and control tick from that robot's
  own random stream (drawn in blocks of ticks for speed), so a robot's noise does
  not depend on whether it or others were observed. As on real MSL teams, each
  robot localises itself and broadcasts its estimate: a robot's pose and velocity
  carry *its own* localisation noise, and its teammates see that same estimate.
  The ball and the opponents carry each observer's own vision noise, so two
  robots of a team see slightly different worlds.
- **Frames**: a world model is in its team's frame. Ours are in the field frame;
  the opponents' are mirrored (``x, y -> -x, -y``, heading ``+ pi``), so that in
  every world model the robot's own goal is at ``y = -L/2`` and the skills and
  decision functions work unchanged for both teams. Commands from the opponents'
  frame are mirrored back by :class:`~stp.sim.env.SimEnv`.

Team possession and who holds the ball are not noisy (robots share them over the
team's network, and the handler's ball sensor is reliable).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from stp.sim._fast import ball_state, robot_state, world_state
from stp.sim.teams import Team
from stp.world import BallState, GameState, Possession, RobotState, WorldState

__all__ = ["SensingConfig", "Snapshot", "Sensing", "world_from_snapshot"]

_PI = math.pi
_TWO_PI = 2 * math.pi
_BLOCK = 64
"""Ticks of noise drawn at once per robot (the draws are the same as one per tick)."""


@dataclass(frozen=True, slots=True)
class SensingConfig:
    """Noise (standard deviations) and latency of every robot's world model.
    Defaults are of the order of MSL vision and localisation errors (a few cm, a
    degree); ``SensingConfig.exact()`` turns everything off."""

    pos_noise_m: float = 0.02
    heading_noise_rad: float = 0.01
    vel_noise_mps: float = 0.05
    ball_pos_noise_m: float = 0.03
    ball_vel_noise_mps: float = 0.1
    latency_s: float = 0.02

    @classmethod
    def exact(cls) -> SensingConfig:
        """No noise, no latency: every world model is the true state."""
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    @property
    def noisy(self) -> bool:
        """True if any noise is configured."""
        return any(v > 0 for v in (self.pos_noise_m, self.heading_noise_rad, self.vel_noise_mps,
                                   self.ball_pos_noise_m, self.ball_vel_noise_mps))


@dataclass(frozen=True, slots=True)
class Snapshot:
    """The true state at one moment, as raw numbers: ball ``(x, y, vx, vy)``, each
    robot ``(x, y, heading, vx, vy, omega)`` by world index, the holder's index
    (-1: nobody), the team in possession and the game state (``STOPPED`` while the
    ball is out of play)."""

    t_s: float
    ball: tuple[float, float, float, float]
    robots: tuple[tuple[float, float, float, float, float, float], ...]
    holder: int
    possession: Team | None
    game: GameState = GameState.RUNNING


def world_from_snapshot(snap: Snapshot, team: Team, robots: Sequence[tuple[Team, int]],
                        noise: Sequence[float] | None = None,
                        scales: tuple[float, float, float, float, float] = (0, 0, 0, 0, 0),
                        ) -> WorldState:
    """``team``'s world model from ``snap`` (mirrored for the opponents). ``robots``
    must be in (team, id) order within each team. ``noise`` holds
    ``5 * len(robots) + 4`` standard normal draws, scaled by ``scales`` =
    (position, heading, velocity, ball position, ball velocity)."""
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
    return WorldState(snap.t_s, BallState((bx, by), (bvx, bvy)), tuple(own), tuple(opp), pos,
                      snap.game)


class Sensing:
    """Per-robot world models for one run. ``robots`` lists ``(team, id)`` by world
    index, our team first, each team by id; ``rngs`` gives each robot its own
    random stream."""

    def __init__(self, config: SensingConfig, robots: Sequence[tuple[Team, int]], dt_s: float,
                 rngs: Sequence[np.random.Generator]) -> None:
        if len(rngs) != len(robots):
            raise ValueError("one random stream per robot is needed")
        for name in ("pos_noise_m", "heading_noise_rad", "vel_noise_mps", "ball_pos_noise_m",
                     "ball_vel_noise_mps", "latency_s"):
            v = getattr(config, name)
            if not (isinstance(v, (int, float)) and v >= 0 and math.isfinite(v)):
                from stp.errors import ConfigError
                raise ConfigError(f"sensing: {name} must be a non-negative number, got {v!r}")
        self.config = config
        self.robots = tuple(robots)
        self.rngs = list(rngs)
        self.latency_steps = int(round(config.latency_s / dt_s))
        self._scales = (config.pos_noise_m, config.heading_noise_rad, config.vel_noise_mps,
                        config.ball_pos_noise_m, config.ball_vel_noise_mps)
        self._noisy = config.noisy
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
        self._rows: list[list[list[float]]] = []
        """The block as Python floats (converted once per block, not once per tick)."""
        self._row = _BLOCK
        self._has = [False] * n

    def reset(self, step: int, snap: Snapshot) -> None:
        """Start with ``snap`` as the only (and oldest) known state."""
        self._row = _BLOCK
        self._line.clear()
        self._line.append((step, snap))
        self._current = snap

    def wants(self, step: int, control_every: int) -> bool:
        """True if the state at ``step`` will be needed by a later control tick."""
        return (step + self.latency_steps) % control_every == 0

    def push(self, step: int, snap: Snapshot) -> None:
        """Record the true state at ``step`` in the delay line."""
        self._line.append((step, snap))

    def tick(self, step: int) -> None:
        """A control tick at ``step``: pick the delayed state and draw every robot's noise."""
        want = step - self.latency_steps
        line = self._line
        while len(line) > 1 and line[1][0] <= want:
            line.popleft()
        self._current = line[0][1]
        if self._noisy:
            r = self._row
            if r == _BLOCK:
                for i, g in enumerate(self.rngs):
                    g.standard_normal(out=self._block[i])
                self._rows = self._block.tolist()  # [robot][tick] -> list of floats
                r = 0
            self._row = r + 1
        n = len(self.robots)
        self._views = [None] * n
        h = self._current.holder
        self._has = [j == h for j in range(n)]

    def view(self, i: int) -> WorldState:
        """The world model of the robot with world index ``i`` at the last tick."""
        v = self._views[i]
        if v is None:
            if self._current is None:
                raise RuntimeError("sensing used before reset")
            team = self.robots[i][0]
            if self._noisy:
                self._team_views(team)
                v = self._views[i]
                assert v is not None
            else:
                v = world_from_snapshot(self._current, team, self.robots)
                self._views[i] = v
        return v

    def _team_views(self, team: Team) -> None:
        """Build every world model of ``team`` for this tick (plain Python: on 2-vectors
        it beats numpy's per-call overhead)."""
        snap = self._current
        assert snap is not None
        n, k = len(self.robots), self._n_ours
        sp, sh, sv, sbp, sbv = self._scales
        r = self._row - 1
        ids, has, robots = self._ids, self._has, snap.robots
        mirror = team is Team.THEIRS
        m, hoff = (-1.0, _PI) if mirror else (1.0, 0.0)
        off, end = (k, n) if mirror else (0, k)
        oa, ob = (0, k) if mirror else (k, n)
        rows = self._rows
        noises = [rows[i][r] for i in range(off, end)]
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
        bx, by, bvx, bvy = snap.ball
        bx, by, bvx, bvy = m * bx, m * by, m * bvx, m * bvy
        qb = 5 * n
        views = self._views
        t_s, game = snap.t_s, snap.game
        bs, ws = ball_state, world_state
        for i, z in enumerate(noises, off):
            opp = tuple([rs(rid, (tx + sp * z[q], ty + sp * z[q + 1]),
                            (th + sh * z[q + 2]) % two_pi - pi,
                            (tvx + sv * z[q + 3], tvy + sv * z[q + 4]), w, True, hb)
                         for rid, tx, ty, th, tvx, tvy, w, hb, q in others])
            views[i] = ws(t_s, bs((bx + sbp * z[qb], by + sbp * z[qb + 1]),
                                  (bvx + sbv * z[qb + 2], bvy + sbv * z[qb + 3])),
                          own_t, opp, pos, game)
