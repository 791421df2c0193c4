"""Scenarios: who plays, where everything starts (from seeded distributions), which
policies drive the teams, and when a run has an outcome.

- :class:`Attack` — the paper's Section 5: the ball in our zone 1 or 2 (exactly the
  tu vocabulary's ``ballZone1`` = x in [-7, 7], y in [-8, -3] and ``ballZone2`` =
  x in [-7, 7], y in [-2, 4]), four attackers (robot 1 the goalkeeper) against two
  scripted defenders. Outcome by the rules of ``docs/semantics.md``, "Attack
  outcomes" (:mod:`stp.sim.attack_outcome`): ``goal``, ``attempt``, ``possession``
  (four completed passes, or the time limit), ``lost``.
- :class:`Match` — N v N (default 5 v 5) from a kick-off formation; no outcome,
  runs to its time limit.
- :func:`eleven_v_eleven` — 11 v 11 on the 22 x 14 m field (the benchmark's crowd).
- :class:`FreeSetup` — a set-up read from a JSON file (:mod:`stp.sim.setup_file`).

A scenario's :meth:`place` draws from the run's placement stream only, so paired
runs (same seed, different policies) start identically.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from stp.errors import ConfigError
from stp.geometry import Polygon, rect
from stp.sim.attack_outcome import judge_attack, verdict_at_limit
from stp.sim.field import FieldGeometry, MSL_22x14
from stp.sim.referee import Event, EventKind, restart_after
from stp.sim.teams import Team
from stp.world import GameState, Vec

__all__ = ["RobotPlacement", "Placement", "Belief", "StartState", "Scenario", "Attack", "Match", "FreeSetup",
           "eleven_v_eleven", "ZONE_1", "ZONE_2", "attack_zone", "make_scenario", "SCENARIO_NAMES",
           "register_setup_loader"]

ZONE_1: Polygon = rect(-7.0, -8.0, 7.0, -3.0)
"""Ball zone 1 of the paper's Fig. 4a (the tu vocabulary's ``ballZone1``)."""
ZONE_2: Polygon = rect(-7.0, -2.0, 7.0, 4.0)
"""Ball zone 2 of the paper's Fig. 4a (the tu vocabulary's ``ballZone2``)."""


@dataclass(frozen=True, slots=True)
class RobotPlacement:
    """One robot's start: pose in the field frame."""

    team: Team
    id: int
    pos: Vec
    heading: float = 0.0


@dataclass(frozen=True, slots=True)
class Placement:
    """Where a run starts: the ball (position, velocity, optionally held by a robot
    given as ``(team, id)``) and every robot."""

    ball_pos: Vec
    robots: tuple[RobotPlacement, ...]
    ball_vel: Vec = (0.0, 0.0)
    holder: tuple[Team, int] | None = None


@dataclass(frozen=True, slots=True)
class Belief:
    """What one of our robots believes at the start, where it differs from what it
    senses: the ball's position and velocity, and opponents' positions (by id).
    The simulator turns each into a constant offset of that robot's sensing (the
    belief minus the truth at the start), kept for the run, as a calibration error
    would be; the vocabulary's ``sensed`` variables are exactly these. A robot may
    also not see the ball (``ball_age_s``)."""

    ball_pos: Vec | None = None
    ball_vel: Vec | None = None
    opponents: Mapping[int, Vec] = field(default_factory=dict)
    ball_age_s: float | None = None
    """The robot has not seen the ball for this long at the start and does not see it
    during the run: its estimate stays where it was (its belief, or the truth, at the
    start), and ``age_s`` grows from this value."""


@dataclass(frozen=True, slots=True)
class StartState:
    """The state a run starts in beyond the placement (set-up files, witnesses):

    - ``possession``: ``"ours"``, ``"theirs"`` or ``"none"``; ``None`` takes it from
      the placement's holder. A start possession without a holder is kept until a
      robot takes the ball, kicks it or loses it, or the ball leaves the field;
    - ``game``: the game state (ours); a set piece starts as the referee's restarts do
      (running once the ball is touched or moved, or at the set piece's timeout);
    - ``inactive``: robots, as ``(team, id)``, that take no part: every world model
      marks them inactive and their commands are ignored (they stand still);
    - ``beliefs``: our robots' own world models where they differ (:class:`Belief`);
    - ``hold_timers``: for policies with hysteresis timers: ``"run_out"`` (every held
      predicate whose body holds at the start has held long enough already), or a
      mapping from predicate names to ``"run_out"`` / ``"start"``; ``None`` (and
      ``"start"``): timers start at the first tick, as they would after a reset;
    - ``running``: for policies that run plays: the play the team has been running
      (adopted by the team, roles to be assigned) when the run starts; ``None``: none
      (robots start afresh). The simulator knows no plays: the policy checks the name."""

    possession: str | None = None
    game: GameState = GameState.RUNNING
    inactive: frozenset[tuple[Team, int]] = frozenset()
    beliefs: Mapping[int, Belief] = field(default_factory=dict)
    hold_timers: str | Mapping[str, str] | None = None
    running: str | None = None


@dataclass(frozen=True)
class Scenario:
    """Base scenario: teams, field, policies, time limit. Subclasses define
    :meth:`place` and may define :meth:`outcome`."""

    name: str = "scenario"
    field: FieldGeometry = MSL_22x14
    own_ids: tuple[int, ...] = (1, 2, 3, 4, 5)
    opp_ids: tuple[int, ...] = (1, 2, 3, 4, 5)
    own_policy: str | None = "scripted"
    opp_policy: str | None = "defenders"
    time_limit_s: float | None = None

    def place(self, rng: np.random.Generator) -> Placement:
        """Draw a start from ``rng`` (the run's placement stream)."""
        raise NotImplementedError

    def outcome(self, log: Sequence[Event]) -> str | None:
        """The run's outcome so far, from its event log (``None``: undecided)."""
        return None

    def outcome_at_limit(self, log: Sequence[Event], t_s: float) -> str | None:
        """The outcome when the time limit is reached undecided (``None``: none)."""
        return None

    def restart(self, event: Event) -> tuple[float, Vec] | None:
        """After a ``goal`` or ``out`` event: ``(delay_s, ball position)`` at which
        play restarts, or ``None`` (the default: no restarts, the ball stays out)."""
        return None


def _heading_to(p: Vec, q: Vec) -> float:
    return math.atan2(q[1] - p[1], q[0] - p[0])


def _sample_free(rng: np.random.Generator, lo: Vec, hi: Vec, taken: list[Vec],
                 min_gap_m: float) -> Vec:
    """A uniform point of the box ``lo``-``hi`` at least ``min_gap_m`` from every taken
    point (rejection sampling; the boxes used here are roomy)."""
    for _ in range(200):
        p = (float(rng.uniform(lo[0], hi[0])), float(rng.uniform(lo[1], hi[1])))
        if all(math.dist(p, q) >= min_gap_m for q in taken):
            taken.append(p)
            return p
    raise ConfigError(f"could not place a robot in [{lo}, {hi}] with {min_gap_m} m clearance")


def _sample_near(rng: np.random.Generator, c: Vec, r_min: float, r_max: float, hw: float,
                 taken: list[Vec], min_gap_m: float) -> Vec:
    """A point ``r_min``-``r_max`` from ``c`` on the -y side of it (uniform in radius
    and angle), inside ``|x| <= hw``, clear of the taken points."""
    for _ in range(200):
        r = float(rng.uniform(r_min, r_max))
        a = float(rng.uniform(math.pi, 2 * math.pi))
        p = (c[0] + r * math.cos(a), c[1] + r * math.sin(a))
        if abs(p[0]) <= hw and all(math.dist(p, q) >= min_gap_m for q in taken):
            taken.append(p)
            return p
    raise ConfigError(f"could not place a robot near {c}")


@dataclass(frozen=True)
class Attack(Scenario):
    """An attack from ball zone 1 or 2 (paper, Section 5)."""

    name: str = "attack"
    zone: int = 1
    own_ids: tuple[int, ...] = (1, 2, 3, 4)
    opp_ids: tuple[int, ...] = (1, 2)
    time_limit_s: float | None = 60.0
    passes_for_possession: int = 4
    """Completed passes after which the attack counts as ``possession`` (paper: 4)."""
    touchline_margin_m: float = 1.0
    """The ball starts at least this far inside the touch lines. A ball nearer the
    line than about a robot's footprint plus its mouth offset (0.52 + 0.37 m) is
    pushed out by the first robot that reaches it from the field side, which is no
    test of a play (before this margin, 21 of 22 attacks whose ball started within
    1.5 m of a touch line were lost). Estimate: 1 m, about that distance."""

    def __post_init__(self) -> None:
        if self.zone not in (1, 2):
            raise ConfigError(f"attack zone must be 1 or 2, got {self.zone!r}")
        if len(self.own_ids) < 1 or len(self.opp_ids) < 1:
            raise ConfigError("an attack needs robots on both teams")
        m = self.touchline_margin_m
        if isinstance(m, bool) or not isinstance(m, int | float) or not 0 <= m < 5:
            raise ConfigError(f"touchline_margin_m must be a number in [0, 5) m, got {m!r}")

    def place(self, rng: np.random.Generator) -> Placement:
        """The ball lies loose, uniform in the zone but ``touchline_margin_m`` inside
        the touch lines (the paper's attacks start as the AttackerMain intercepts it,
        Fig. 4b). Our keeper (first id) stands 0.5 m in front of our goal line; the
        next attacker (the AttackerMain) 1-2.5 m from the ball on our side of it
        (uniform in radius and angle); the other
        attackers uniform in the band from 0.5 m beyond our penalty area to 2 m
        beyond the ball (at most 3 m from their goal line), 0.5 m inside the touch
        lines; the defenders uniform 3-7 m goal-side of the ball (at most 1 m from
        their goal line), within 4 m across (defending between the ball and their
        goal). Everything keeps 0.8 m from everything else. The draw uses only the
        placement stream, so every arm of an experiment starts alike for a seed."""
        g = self.field
        zone = attack_zone(self.zone)
        (x0, y0), (x1, y1) = zone.vertices[0], zone.vertices[2]
        hw, hl = g.half_width_m - 0.5, g.half_length_m
        # the zones are the 22 x 14 m field's; on a smaller field, their part on it
        bw, bl = g.half_width_m - max(0.11, self.touchline_margin_m), g.half_length_m - 0.11
        x0, x1, y0, y1 = max(x0, -bw), min(x1, bw), max(y0, -bl), min(y1, bl)
        ball = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
        taken: list[Vec] = [ball]
        robots: list[RobotPlacement] = []
        keeper = (0.0, -hl + 0.5)
        taken.append(keeper)
        robots.append(RobotPlacement(Team.OURS, self.own_ids[0], keeper, math.pi / 2))
        lo_y = -hl + g.penalty_area_depth_m + 0.5
        for k, rid in enumerate(self.own_ids[1:]):
            if k == 0:
                p = _sample_near(rng, ball, 1.0, 2.5, hw, taken, 0.8)
            else:
                p = _sample_free(rng, (-hw, lo_y), (hw, min(ball[1] + 2.0, hl - 3.0)), taken, 0.8)
            robots.append(RobotPlacement(Team.OURS, rid, p, _heading_to(p, ball)))
        for rid in self.opp_ids:
            lo = (max(-hw, ball[0] - 4.0), ball[1] + 3.0)
            hi = (min(hw, ball[0] + 4.0), min(ball[1] + 7.0, hl - 1.0))
            p = _sample_free(rng, lo, hi, taken, 0.8)
            robots.append(RobotPlacement(Team.THEIRS, rid, p, _heading_to(p, ball)))
        return Placement(ball, tuple(robots))

    def outcome(self, log: Sequence[Event]) -> str | None:
        """``goal`` / ``attempt`` / ``possession`` / ``lost`` by the rules of
        ``docs/semantics.md``, "Attack outcomes" (:func:`stp.sim.attack_outcome.judge_attack`)."""
        return judge_attack(log, self.passes_for_possession).outcome

    def outcome_at_limit(self, log: Sequence[Event], t_s: float) -> str | None:
        """At the time limit an undecided attack is ``possession`` (ours; see
        :func:`stp.sim.attack_outcome.verdict_at_limit`)."""
        return verdict_at_limit(log, t_s, self.passes_for_possession).outcome


def attack_zone(zone: int) -> Polygon:
    """Ball zone 1 or 2."""
    if zone == 1:
        return ZONE_1
    if zone == 2:
        return ZONE_2
    raise ConfigError(f"attack zone must be 1 or 2, got {zone!r}")


_FORMATION: tuple[Vec, ...] = ((0.0, -10.5), (-2.5, -7.0), (2.5, -7.0), (-3.0, -2.5), (3.0, -2.5),
                               (0.0, -4.5), (-5.0, -5.0), (5.0, -5.0), (-1.5, -1.0), (1.5, -1.0),
                               (0.0, -8.5))
"""Kick-off formation for our half of the 22 x 14 field (keeper first), scaled to
other fields."""


@dataclass(frozen=True)
class Match(Scenario):
    """N v N from a kick-off formation, each robot jittered by up to 0.5 m; the
    ball at the centre spot (jittered by up to 0.1 m). Both teams run the scripted
    team behaviour by default."""

    name: str = "match"
    opp_policy: str | None = "scripted"
    time_limit_s: float | None = 600.0
    restart_delay_s: float = 2.0
    """Play restarts this long after the ball went out or into a goal."""

    def __post_init__(self) -> None:
        if not 1 <= len(self.own_ids) <= len(_FORMATION) or not 1 <= len(self.opp_ids) <= len(
                _FORMATION):
            raise ConfigError(f"a match has 1 to {len(_FORMATION)} robots per team")

    def place(self, rng: np.random.Generator) -> Placement:
        """Formation plus jitter (see the class docstring)."""
        g = self.field
        sx, sy = g.half_width_m / 7.0, g.half_length_m / 11.0
        robots: list[RobotPlacement] = []
        for team, ids in ((Team.OURS, self.own_ids), (Team.THEIRS, self.opp_ids)):
            m = team.sign
            for k, rid in enumerate(ids):
                fx, fy = _FORMATION[k]
                jx, jy = rng.uniform(-0.5, 0.5, size=2).tolist() if k else (0.0, 0.0)
                p = (m * (fx * sx + jx), m * (fy * sy + jy))
                robots.append(RobotPlacement(team, rid, p, m * math.pi / 2))
        b = rng.uniform(-0.1, 0.1, size=2).tolist()
        return Placement((b[0], b[1]), tuple(robots))

    def restart(self, event: Event) -> tuple[float, Vec] | None:
        """Play restarts as the MSL rules say (:func:`stp.sim.referee.restart_after`:
        throw-in, goal kick or corner to the team that did not touch the ball last,
        kick-off after a goal), ``restart_delay_s`` after the ball went out."""
        if event.kind is EventKind.GOAL or event.kind is EventKind.OUT:
            return (self.restart_delay_s, restart_after(self.field, event)[1])
        return None


def eleven_v_eleven(field: FieldGeometry = MSL_22x14) -> Match:
    """An 11 v 11 match scene (for the benchmark)."""
    ids = tuple(range(1, 12))
    return Match(name="11v11", field=field, own_ids=ids, opp_ids=ids)


@dataclass(frozen=True)
class FreeSetup(Scenario):
    """A fixed set-up (typically read from a file by :func:`stp.sim.setup_file.load_setup`),
    optionally jittered: every robot and the ball move by up to ``jitter_m``."""

    name: str = "file"
    placement: Placement = field(default_factory=lambda: Placement((0.0, 0.0), ()))
    jitter_m: float = 0.0
    own_policy: str | None = "scripted"
    opp_policy: str | None = "defenders"
    start: StartState = field(default_factory=StartState)
    """Possession, game state, inactive robots, beliefs, hold timers at the start."""
    sensing_model: str = "default"
    """``"default"``: the simulator's sensing model; ``"ideal"``: every world model is
    the true state (plus the beliefs' offsets)."""
    expect: Mapping[str, Any] | None = None
    """What ``stp sim --confirm`` checks (:mod:`stp.sim.confirm`), or ``None``."""
    playbook: tuple[str, str | None] | None = None
    """The playbook the set-up is about: (path, playbook name or ``None``); a relative
    path is relative to the set-up file's folder."""

    def place(self, rng: np.random.Generator) -> Placement:
        """The set-up's placement, jittered if configured."""
        p = self.placement
        if self.jitter_m <= 0:
            return p
        j = self.jitter_m
        robots = []
        for r in p.robots:
            dx, dy = rng.uniform(-j, j, size=2).tolist()
            robots.append(RobotPlacement(r.team, r.id, (r.pos[0] + dx, r.pos[1] + dy), r.heading))
        bx, by = rng.uniform(-j, j, size=2).tolist()
        ball = p.ball_pos if p.holder is not None else (p.ball_pos[0] + bx, p.ball_pos[1] + by)
        return Placement(ball, tuple(robots), p.ball_vel, p.holder)


SCENARIO_NAMES = ("attack", "5v5", "11v11", "file")
"""Names accepted by :func:`make_scenario`."""

_SETUP_LOADERS: dict[str, Callable[[str], Scenario]] = {}


def register_setup_loader(name: str, loader: Callable[[str], Scenario]) -> None:
    """Make :func:`make_scenario` build scenario ``name`` from a path with ``loader``
    (:mod:`stp.sim.setup_file` registers ``"file"`` when it is imported, which the
    package's ``__init__`` does; a registry, so that this module need not import the
    set-up file reader, which imports this module)."""
    _SETUP_LOADERS[name] = loader


def make_scenario(name: str, *, zone: int = 1, setup: str | None = None,
                  field: FieldGeometry = MSL_22x14) -> Scenario:
    """A scenario by name: ``attack`` (with ``zone``), ``5v5``, ``11v11`` or ``file``
    (with ``setup``, a JSON set-up path)."""
    if name == "attack":
        return Attack(zone=zone, field=field)
    if name == "5v5":
        return Match(name="5v5", field=field)
    if name == "11v11":
        return eleven_v_eleven(field)
    if name == "file":
        if setup is None:
            raise ConfigError("scenario 'file' needs a set-up file")
        loader = _SETUP_LOADERS.get("file")
        if loader is None:  # pragma: no cover - stp.sim's __init__ registers it
            raise ConfigError("no set-up file loader is registered (import stp.sim)")
        return loader(setup)
    raise ConfigError(f"unknown scenario {name!r} (known: {', '.join(SCENARIO_NAMES)})")
