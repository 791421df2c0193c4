"""Two robots' world states at the same moment, as z3 terms (``docs/checker.md``,
"Robots that disagree").

:class:`Views` holds two copies of the world encoding (:class:`~stp.checker.encode.Encoding`,
view 1 unprefixed, view 2 prefixed ``view2:``) in one incremental solver. The two
views are equal in everything the vocabulary does not declare ``sensed``; a sensed
value may differ, and by how much is chosen per query by an assumption literal:

- ``skew`` (``consensus-fragility``): each robot's value lies within ``k`` standard
  errors of the truth, and the second robot's clock is ``clock_skew_s`` behind, so
  its ball estimate is also up to ``ball_speed_mps * clock_skew_s`` away (per axis)
  and its opponents up to ``robot_speed_mps * clock_skew_s``. The truth of the ball
  position is a variable of its own (:attr:`Views.truth`), so that the share of the
  field is measured where the ball really is;
- ``noise`` (``chattering``): one robot at two moments, the ball standing still:
  each value within ``k`` standard errors of the truth;
- ``scaled``: the views differ by at most ``m`` standard errors per sensed value
  (``m`` set per query: :meth:`Views.scaled`), to measure a play's margin.

Bounds are per coordinate (the simulator draws each axis's error independently).
A sensed ``int`` differs by whole steps (``floor(k * e)`` each way); a sensed
``bool`` or enum may take any value. Membership of a point in a zone a decision
function returns is a free boolean in each view (untied: an over-approximation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.lang.typecheck._types import INT, POINT, REAL

from .encode import Encoding, RobotSlot, q
from .witness import Witness, from_model
from .z3fast import And, Or

__all__ = ["ConsensusSettings", "Views", "DEFAULT_K", "DEFAULT_CLOCK_SKEW_S",
           "DEFAULT_BALL_SPEED_MPS", "DEFAULT_ROBOT_SPEED_MPS", "DEFAULT_WARN_SHARE",
           "parse_settings", "SETTING_KEYS"]

DEFAULT_K = Fraction(2)
"""Each sensed value lies within this many standard errors of the truth (issue 8: "k
stated, 2 by default"; about 95 % of a Gaussian error per axis)."""

DEFAULT_CLOCK_SKEW_S = Fraction(1, 100)
"""How far apart two robots' world-model snapshots of "the same moment" may be: 10 ms.
Estimate: NTP/PTP over a robot team's (wireless) LAN keeps clocks within a few
milliseconds (``stp/runtime/clock.py``, ``synced``); 10 ms covers that with room."""

DEFAULT_BALL_SPEED_MPS = Fraction(10)
"""The fastest ball: 10 m/s, the simulator's kick-speed cap (``docs/simulator.md``,
"Kicker"; itself an estimate there, as no MSL team file gives a speed in m/s)."""

DEFAULT_ROBOT_SPEED_MPS = Fraction(18, 10)
"""The fastest robot: 1.8 m/s forward, the simulator's limit from Falcons
``VelocityControl.yaml`` (``docs/simulator.md``, robot limits)."""

DEFAULT_WARN_SHARE = Fraction(1, 10)
"""``consensus-fragility`` is a warning when a pair's share of the field exceeds this
(issue 8: "say 10 % of the field")."""

SETTING_KEYS = frozenset({"k", "clock-skew-s", "ball-speed-mps", "robot-speed-mps",
                          "warn-share"})


@dataclass(frozen=True, slots=True)
class ConsensusSettings:
    """The sensing and clock assumptions of the consensus checks (``[tool.stp.consensus]``)."""

    k: Fraction = DEFAULT_K
    clock_skew_s: Fraction = DEFAULT_CLOCK_SKEW_S
    ball_speed_mps: Fraction = DEFAULT_BALL_SPEED_MPS
    robot_speed_mps: Fraction = DEFAULT_ROBOT_SPEED_MPS
    warn_share: Fraction = DEFAULT_WARN_SHARE

    @property
    def ball_travel_m(self) -> Fraction:
        """How far the ball may move during the clock skew (per axis)."""
        return self.ball_speed_mps * self.clock_skew_s

    @property
    def robot_travel_m(self) -> Fraction:
        """How far a robot may move during the clock skew (per axis)."""
        return self.robot_speed_mps * self.clock_skew_s

    def to_json(self) -> dict[str, float]:
        """As JSON (in a finding's ``data``)."""
        return {"k": float(self.k), "clock_skew_s": float(self.clock_skew_s),
                "ball_speed_mps": float(self.ball_speed_mps),
                "robot_speed_mps": float(self.robot_speed_mps),
                "warn_share": float(self.warn_share)}


def parse_settings(table: Any, where: str) -> ConsensusSettings:
    """The settings of a ``consensus`` configuration table; raises ``ValueError`` with
    the key at fault (the caller adds the file)."""
    if not isinstance(table, dict):
        raise ValueError(f"{where} must be a table")
    unknown = set(table) - SETTING_KEYS
    if unknown:
        raise ValueError(f"{where}: unknown key `{sorted(unknown)[0]}` "
                         f"(keys: {', '.join(sorted(SETTING_KEYS))})")
    vals: dict[str, Fraction] = {}
    for key, attr in (("k", "k"), ("clock-skew-s", "clock_skew_s"),
                      ("ball-speed-mps", "ball_speed_mps"),
                      ("robot-speed-mps", "robot_speed_mps"), ("warn-share", "warn_share")):
        if key not in table:
            continue
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) \
                or v < 0:
            raise ValueError(f"{where}.{key} must be a non-negative number, not `{v!r}`")
        if key == "warn-share" and v > 1:
            raise ValueError(f"{where}.{key} is a share of the field, between 0 and 1")
        if key == "k" and v == 0:
            raise ValueError(f"{where}.k must be positive")
        vals[attr] = Fraction(str(v)) if isinstance(v, float) else Fraction(v)
    return ConsensusSettings(**vals)


def _abs_le(a: Any, b: Any, bound: Any) -> z3.BoolRef:
    return And(a - b <= bound, b - a <= bound)


class Views:
    """Two views of one world, in one solver (see the module's docstring)."""

    def __init__(self, res: Resolved, settings: ConsensusSettings, timeout_ms: int,
                 first: Encoding | None = None) -> None:
        self.res = res
        self.settings = settings
        # view 1 may be the play-logic checks' encoding (its terms are made already)
        if first is not None and (first.prefix or first.transient):
            first = None
        self.e = (first or Encoding(res), Encoding(res, prefix="view2:"))
        self.s = z3.Solver()
        self.s.set("timeout", timeout_ms)
        self.s.set("random_seed", 0)
        self.timeout_ms = timeout_ms
        self.skew = z3.Bool("__views_skew")
        self.noise = z3.Bool("__views_noise")
        self.scaled_lit = z3.Bool("__views_scaled")
        self.m = z3.Real("__views_m")
        self.truth: tuple[z3.ArithRef, z3.ArithRef] | None = None
        self.ball: r.StateVar | None = None
        for sv in res.state.values():
            if isinstance(sv, r.StateVar) and sv.binding == "ball.pos" and sv.ty == POINT:
                self.ball = sv
        self.queries = 0
        self._tied = False
        self._free_tied: set[Any] = set()
        self._rdom: list[Any] | None = None
        self._sides = [0, 0]
        self._lits: dict[Any, z3.BoolRef] = {}

    # -- the sensed values ------------------------------------------------------------
    def sensed(self) -> list[tuple[str, Fraction]]:
        """The sensed values by name, with their standard errors (for reports)."""
        out: list[tuple[str, Fraction]] = []
        seen: set[str] = set()
        for sv in self.res.state.values():
            if isinstance(sv, r.StateVar) and sv.sensed_error is not None \
                    and sv.binding not in seen:
                seen.add(sv.binding)
                out.append((sv.name, sv.sensed_error))
        if self.res.team.opponents and self.res.team.opponent_error is not None:
            out.append(("opponents", self.res.team.opponent_error))
        return out

    def reads_sensed(self, e: r.Expr) -> bool:
        """Whether ``e`` can differ between the two views: it reads a sensed value,
        an opponent, or something free in each view (a decision-made zone)."""
        seen: set[int] = set()
        stack: list[Any] = [e]
        while stack:
            x = stack.pop()
            if x is None or isinstance(x, str | int | float | bool | Fraction) or id(x) in seen:
                continue
            if isinstance(x, tuple):
                stack.extend(x)
                continue
            seen.add(id(x))
            if isinstance(x, r.StateVar) and x.sensed_error is not None:
                return True
            if isinstance(x, r.Count) and x.collection.value != "own":
                return True
            if isinstance(x, r.OpaqueZone | r.Decision):
                return True
            for name in getattr(x, "__slots__", ()):
                if name != "span":
                    stack.append(getattr(x, name, None))
        return False

    def touch(self, e: r.Expr) -> None:
        """Encode ``e`` in both views (so that its free values exist in both, tied)."""
        for enc in self.e:
            enc.expr(e)

    def finish(self) -> None:
        """Assert the domains and the ties (after every term of the queries has been
        encoded in both views, so that their free values exist)."""
        e1, e2 = self.e
        if not self._tied:
            self.s.add(e1.domain(), e2.domain())
            st = self.settings
            k = st.k
            for sv in _unique(self.res):
                a, b = e1.state_var(sv), e2.state_var(sv)
                err = sv.sensed_error
                if err is None:
                    self.s.add(*_eq(a, b))
                    continue
                if sv.ty == POINT:
                    if sv.binding == "ball.pos":
                        tx, ty = z3.Real("__truth.ball.x"), z3.Real("__truth.ball.y")
                        self.truth = (tx, ty)
                        for i, t in enumerate((tx, ty)):
                            self.s.add(z3.Implies(self.skew, And(
                                _abs_le(a[i], t, q(k * err)),
                                _abs_le(b[i], t, q(k * err + st.ball_travel_m)))))
                            self.s.add(z3.Implies(self.noise, And(
                                _abs_le(a[i], t, q(k * err)), _abs_le(b[i], t, q(k * err)))))
                    else:
                        for i in range(2):
                            self._bound(a[i], b[i], err, False)
                    for i in range(2):
                        self.s.add(z3.Implies(self.scaled_lit,
                                              _abs_le(a[i], b[i], self.m * q(err))))
                elif sv.ty in (REAL, INT):
                    self._bound(a, b, err, sv.ty == INT)
                    self.s.add(z3.Implies(self.scaled_lit, _abs_le(a, b, self.m * q(err))))
                # a sensed bool or enum: any value in each view
            for s1, s2 in zip(e1.own, e2.own, strict=True):
                self.s.add(*_slot_eq(s1, s2, True))
            err = self.res.team.opponent_error
            for s1, s2 in zip(e1.opponents, e2.opponents, strict=True):
                self.s.add(*_slot_eq(s1, s2, err is None))
                if err is not None:
                    for a, b in ((s1.x, s2.x), (s1.y, s2.y)):
                        self.s.add(z3.Implies(self.skew, _abs_le(
                            a, b, q(2 * k * err + st.robot_travel_m))))
                        self.s.add(z3.Implies(self.noise, _abs_le(a, b, q(2 * k * err))))
                        self.s.add(z3.Implies(self.scaled_lit, _abs_le(a, b, self.m * q(err))))
            self._tied = True
        for key, v1 in e1.free_items():
            if key in self._free_tied or key[0] == "zone":
                continue
            v2 = e2.free.get(key)
            if v2 is None:
                continue
            self._free_tied.add(key)
            if isinstance(v1, RobotSlot):
                self.s.add(*_slot_eq(v1, v2, True))
            else:
                self.s.add(*_eq(v1, v2))
        for i, enc in enumerate(self.e):
            side = enc.side_constraints()
            if len(side) > self._sides[i]:
                self.s.add(*side[self._sides[i]:])
                self._sides[i] = len(side)

    def _bound(self, a: Any, b: Any, err: Fraction, integer: bool) -> None:
        k = self.settings.k
        if integer:
            steps = 2 * math.floor(k * err)
            self.s.add(z3.Implies(Or(self.skew, self.noise), _abs_le(a, b, q(steps))))
        else:
            self.s.add(z3.Implies(Or(self.skew, self.noise), _abs_le(a, b, q(2 * k * err))))

    def ball_at(self) -> tuple[z3.ArithRef, z3.ArithRef] | None:
        """Where the ball really is: the truth when the ball is sensed, else the
        (shared) ball of view 1; ``None`` without a ball."""
        self.finish()
        if self.truth is not None:
            return self.truth
        if self.ball is not None:
            v = self.e[0].state_var(self.ball)
            return (v[0], v[1])
        return None

    def truth_of(self, model: z3.ModelRef) -> tuple[float, float] | None:
        """Where ``model`` puts the ball really (:attr:`truth`), ``None`` when the
        ball is not sensed (or the model leaves it free)."""
        if self.truth is None:
            return None
        from .witness import model_value

        x, y = (model_value(model, t) for t in self.truth)
        if x is None or y is None:
            return None
        return (round(float(x), 4), round(float(y), 4))

    def calm(self) -> z3.BoolRef:
        """Every sensed value but the ball's position equal in both views: tried first
        for witnesses, so that a pair differs only where the finding needs it."""
        e1, e2 = self.e
        out: list[Any] = []
        for sv in _unique(self.res):
            if sv.sensed_error is not None and sv.binding != "ball.pos" and sv.ty in (
                    POINT, REAL, INT):
                out += _eq(e1.state_var(sv), e2.state_var(sv))
        for s1, s2 in zip(e1.opponents, e2.opponents, strict=True):
            out += [s1.x == s2.x, s1.y == s2.y]
        return And(out) if out else z3.BoolVal(True)

    def calm_lit(self) -> z3.BoolRef:
        """The literal of :meth:`calm`, its term built once (a rebuilt term is the
        same z3 term while the first is asserted, so this changes no z3 state)."""
        hit = self._lits.get("calm")
        return hit if hit is not None else self.lit("calm", self.calm())

    # -- witnesses that a simulator set-up can show --------------------------------
    def placeable(self) -> z3.BoolRef:
        """A literal for "the set-up of the pair can be placed as the model says":
        the ball where it really is (:meth:`ball_at`: the truth, which both robots'
        estimates lie near), every robot of ours and view 1's opponents within
        :func:`stp.sim.placement.placement_bounds` of the set-up's field, robots
        apart from each other and a robot that does not hold the ball clear of it
        (per axis: ``|dx| >= gap`` or ``|dy| >= gap``, which implies the distance), a
        robot that holds it facing it along an axis with the ball in its mouth.
        A pair's set-up places the truth and view 1's opponents; each robot's own
        ball estimate, and B's opponents, are its world model
        (``stp.checker.witness_files.setup_for_pair``). Witness choice only:
        asked for first and dropped where no such pair exists (the pair is then
        reported unplaceable, never missed)."""
        hit = self._lits.get("placeable")
        if hit is not None:
            return hit
        from stp.sim.placement import placement_bounds

        b = placement_bounds()
        e1 = self.e[0]
        out: list[Any] = []
        slots = list(e1.own) + list(e1.opponents)
        for s in slots:
            out += [s.x <= q(_fr(b.robot_x)), s.x >= -q(_fr(b.robot_x)),
                    s.y <= q(_fr(b.robot_y)), s.y >= -q(_fr(b.robot_y))]
        # a centimetre over each gap: the placement compares float distances
        gap = q(_fr(b.robot_gap_m) + Fraction(1, 100))
        for i, s in enumerate(slots):
            for t in slots[i + 1:]:
                out.append(_apart(s.x, s.y, t.x, t.y, gap))
        at = self.ball_at()
        if at is not None:
            bx, by = at
            out += [bx <= q(_fr(b.ball_x)), bx >= -q(_fr(b.ball_x)),
                    Or(_abs_le(by, 0, q(_fr(b.ball_y))),
                          And(_abs_le(by, 0, q(_fr(b.ball_y_line))),
                                 Or(bx >= q(_fr(b.goal_clear_x)),
                                       bx <= -q(_fr(b.goal_clear_x)))))]
            bgap = q(_fr(b.ball_gap_m) + Fraction(1, 100))
            reach = q(_fr(b.holder_reach_m))
            for s in slots:
                out.append(Or(s.has_ball, _apart(s.x, s.y, bx, by, bgap)))
                # a holder faces the ball along an axis, the ball in its mouth (the
                # set-up starts a held ball there)
                out.append(z3.Implies(s.has_ball, Or(
                    And(s.x == bx - reach, s.y == by), And(s.x == bx + reach, s.y == by),
                    And(s.y == by - reach, s.x == bx), And(s.y == by + reach, s.x == bx))))
        # a team holding the ball has it (the set-up reader refuses a holder whose team
        # does not; a vocabulary without `possession` gives the witness none)
        poss = next((sv for sv in _unique(self.res) if sv.binding == "possession"), None)
        names = list(self.res.enums.get(poss.ty.enum or "", ())) if poss is not None else []
        pv = e1.state_var(poss) if poss is not None else None
        for side, team in ((e1.own, "ours"), (e1.opponents, "theirs")):
            has = (pv == names.index(team)) if pv is not None and team in names else None
            for s in side:
                out.append(z3.Implies(s.has_ball, has) if has is not None else z3.Not(s.has_ball))
        return self.lit("placeable", And(out) if out else z3.BoolVal(True))

    def two_voters(self) -> z3.BoolRef:
        """A literal for "at least two robots of ours are active": the two robots of a
        pair both vote. Robots are shared by the views (only sensed values differ),
        so without it z3 may choose a pair with one active robot, whose second voter
        a set-up would have to switch on, changing the robot count both views see
        (and with it, often, what they select). Witness choice only, like
        :meth:`placeable`."""
        hit = self._lits.get("two_voters")
        if hit is not None:
            return hit
        own = self.e[0].own
        if len(own) < 2:
            return self.lit("two_voters", z3.BoolVal(False))
        return self.lit("two_voters", z3.Sum([z3.If(s.active, 1, 0) for s in own]) >= 2)

    def spots(self) -> list[z3.BoolRef]:
        """One literal per robot slot of view 1: "this robot stands at its default
        spot" (``stp.checker.witness``), so that robots the pair does not need
        somewhere stay where a witness marks them free (and a set-up may move them).
        The views tie every robot's position, so without these z3 gives each a value."""
        from .witness import default_spot

        out: list[z3.BoolRef] = []
        for side, slots in (("own", self.e[0].own), ("opp", self.e[0].opponents)):
            for s in slots:
                hit = self._lits.get(("spot", side, s.index))
                if hit is None:  # the term is built once (as in :meth:`calm_lit`)
                    sx, sy = default_spot(side, s.index)
                    hit = self.lit(("spot", side, s.index),
                                   And(s.x == q(_fr(sx)), s.y == q(_fr(sy))))
                out.append(hit)
        return out

    def robust_domain(self) -> list[Any]:
        """Both views' domain constraints at the margin."""
        if self._rdom is None:
            self._rdom = [enc.robust(c.expr) for enc in self.e for c in self.res.constraints]
        return self._rdom

    # -- queries ----------------------------------------------------------------------
    def check(self, *conds: Any, lits: tuple[z3.BoolRef, ...] = ()) -> z3.CheckSatResult:
        """Check with ``conds`` asserted in a scope and ``lits`` assumed (the ties
        chosen by a literal among them); ``unknown`` is returned, never raised."""
        self.finish()
        if not conds:
            self.queries += 1
            return self.s.check(*lits)
        self.s.push()
        try:
            self.s.add(*conds)
            self.queries += 1
            return self.s.check(*lits)
        finally:
            self.s.pop()

    def model(self, *conds: Any) -> z3.ModelRef | None:
        """A model of ``conds`` (``None`` when unsat or unknown)."""
        self.finish()
        self.s.push()
        try:
            self.s.add(*conds)
            self.queries += 1
            if self.s.check() != z3.sat:
                return None
            return self.s.model()
        finally:
            self.s.pop()

    def lit(self, key: Any, term: Any) -> z3.BoolRef:
        """An assumption literal that implies ``term``, asserted once per key: queries
        that reuse a big condition (a pair's, checked cell by cell) pass the literal."""
        hit = self._lits.get(key)
        if hit is None:
            hit = z3.Bool(f"__views_lit{len(self._lits)}")
            self.finish()
            self.s.add(z3.Implies(hit, term))
            self._lits[key] = hit
        return hit

    def witnesses(self, model: z3.ModelRef, boundary_only: bool) -> tuple[Witness, Witness]:
        """The two views of a model as witnesses."""
        return (from_model(self.e[0], model, boundary_only=boundary_only),
                from_model(self.e[1], model, boundary_only=boundary_only))

    def scaled(self, m: Fraction) -> z3.BoolRef:
        """The ``scaled`` ties with ``m`` standard errors (a condition for :meth:`check`)."""
        return And(self.scaled_lit, self.m == q(m))


def _unique(res: Resolved) -> list[r.StateVar]:
    out: dict[str, r.StateVar] = {}
    for sv in res.state.values():
        if isinstance(sv, r.StateVar):
            prev = out.get(sv.binding)
            # several names may bind one field: the sensed declaration wins
            if prev is None or (prev.sensed_error is None and sv.sensed_error is not None):
                out[sv.binding] = sv
    return list(out.values())


def _fr(v: float) -> Fraction:
    return Fraction(str(v))


def _apart(x1: Any, y1: Any, x2: Any, y2: Any, gap: Any) -> z3.BoolRef:
    return Or(x1 - x2 >= gap, x2 - x1 >= gap, y1 - y2 >= gap, y2 - y1 >= gap)


def _eq(a: Any, b: Any) -> list[z3.BoolRef]:
    if isinstance(a, tuple):
        return [a[0] == b[0], a[1] == b[1]]
    return [a == b]


def _slot_eq(a: RobotSlot, b: RobotSlot, with_pos: bool) -> list[z3.BoolRef]:
    out = [a.vx == b.vx, a.vy == b.vy, a.heading == b.heading, a.active == b.active,
           a.has_ball == b.has_ball]
    if with_pos:
        out += [a.x == b.x, a.y == b.y]
    return out
