"""``rare-play``: the share of the state space in which each play applies.

The measure (``docs/checker.md``, "rare-play"): the ball position uniform over the
field (the ``FIELD`` zone when the vocabulary has one, else the ball's range under
the domain constraints), possession and game state uniform over their members,
the number of active own robots uniform over ``1..team`` (a random subset),
opponents uniform over the field, each active with probability 1/2 (sic: an
estimate, there is no better prior), free predicates fair coins. Samples are drawn
from one seeded generator (:data:`SEED`, :data:`SAMPLES`), so the figures are
reproducible; each sample is a settled state evaluated by the fast evaluator.
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved
from stp.semantics.context import Context, EvalError
from stp.semantics.fast import compile_expr
from stp.semantics.plays import play_robots
from stp.world import BallState, GameState, Possession, RobotState, WorldState

from .findings import Finding, make

__all__ = ["play_shares", "rare_findings", "SAMPLES", "SEED", "RARE_SHARE", "field_box"]

SAMPLES = 2000
"""Samples per program: a share's standard error is at most 1.1 % (sqrt(0.25/2000))."""

SEED = 20170707
"""The sampler's seed (the RoboCup 2017 symposium date: any fixed number would do)."""

RARE_SHARE = 0.005
"""Plays applying in less than 0.5 % of the samples are flagged (a note)."""


def field_box(res: Resolved) -> tuple[float, float, float, float]:
    """``(x0, x1, y0, y1)`` of the field the ball is drawn from."""
    z = res.zones.get("FIELD")
    if isinstance(z, r.Polygon) and z.constant:
        pts = [v.value for v in z.vertices if isinstance(v, r.Const)]
        xs = [float(p[0]) for p in pts]  # type: ignore[index]
        ys = [float(p[1]) for p in pts]  # type: ignore[index]
        return min(xs), max(xs), min(ys), max(ys)
    for c in res.constraints:
        e = c.expr
        if isinstance(e, r.InZone) and isinstance(e.zone, r.Polygon) and e.zone.constant:
            pts = [v.value for v in e.zone.vertices if isinstance(v, r.Const)]
            xs = [float(p[0]) for p in pts]  # type: ignore[index]
            ys = [float(p[1]) for p in pts]  # type: ignore[index]
            return min(xs), max(xs), min(ys), max(ys)
    return -7.0, 7.0, -11.0, 11.0


def _free_preds(plays: list[r.Play]) -> list[str]:
    out: dict[str, None] = {}
    seen: set[int] = set()

    def walk(n: Any) -> None:
        if n is None or isinstance(n, str | int | float | bool | Fraction) or id(n) in seen:
            return
        if isinstance(n, tuple):
            for x in n:
                walk(x)
            return
        seen.add(id(n))
        if isinstance(n, r.Pred) and n.body is None:
            out[n.name] = None
        for s in getattr(n, "__slots__", ()):
            if s != "span":
                walk(getattr(n, s, None))

    for p in plays:
        walk(p.precondition)
    return list(out)


_CACHE: dict[Any, list[Context]] = {}
_CACHE_KEYS = 4
"""Samples kept for this many keys (the oldest goes first): ``stp lint playbooks/``
checks 5-a-side programs before and after the 11-a-side one, and drew the 5-a-side
sample twice when only the last key was kept."""


def samples(res: Resolved, plays: list[r.Play], n: int = SAMPLES,
            seed: int = SEED) -> list[Context]:
    """The seeded sample of settled contexts (shared between programs with the same
    team, field, game states and free predicates: ``stp lint`` draws it once)."""
    box = field_box(res)
    names = res.enums.get("GameState")
    free = _free_preds(plays)
    key = (res.team.own, res.team.opponents, box, tuple(names or ()), tuple(free), n, seed)
    hit = _CACHE.get(key)
    if hit is None:
        hit = _draw(res, box, names, free, n, seed)
        if len(_CACHE) >= _CACHE_KEYS:
            del _CACHE[next(iter(_CACHE))]
        _CACHE[key] = hit
    return hit


ROBOT_FIELDS = ("id", "pos", "heading", "vel", "omega", "active", "has_ball")
"""The fields of :class:`~stp.world.RobotState` that :func:`_robot` sets (a test
checks they are all of them)."""

_SET = tuple(RobotState.__dict__[k].__set__ for k in ROBOT_FIELDS)
_NEW = RobotState.__new__


def _robot(i: int, pos: tuple[float, float], active: bool) -> RobotState:
    """``RobotState(i, pos, 0.0, active=active)``, built by its slots: the frozen
    dataclass's ``__init__`` (one ``object.__setattr__`` per field) took a third of
    the sampling's time (2,000 samples of up to 22 robots)."""
    rs = _NEW(RobotState)
    s_id, s_pos, s_heading, s_vel, s_omega, s_active, s_ball = _SET
    s_id(rs, i)
    s_pos(rs, pos)
    s_heading(rs, 0.0)
    s_vel(rs, (0.0, 0.0))
    s_omega(rs, 0.0)
    s_active(rs, active)
    s_ball(rs, False)
    return rs


def _draw(res: Resolved, box: tuple[float, float, float, float], names: Any, free: list[str],
          n: int, seed: int) -> list[Context]:
    rng = random.Random(seed)
    x0, x1, y0, y1 = box
    games = list(GameState)
    if names:
        games = [g for g in GameState if g.value in names]
    poss = list(Possession)
    out = []
    # rng.uniform(a, b) is a + (b - a) * rng.random(): written out, the same numbers
    # without a call each (2,000 samples of up to 23 positions)
    rnd = rng.random
    dx, dy = x1 - x0, y1 - y0
    n_own, n_opp = res.team.own, res.team.opponents
    for _ in range(n):
        k = rng.randint(1, max(1, n_own))
        active = set(rng.sample(range(n_own), k)) if n_own else set()
        own = tuple(_robot(i, (x0 + dx * rnd(), y0 + dy * rnd()), i in active)
                    for i in range(n_own))
        opp = tuple(_robot(i, (x0 + dx * rnd(), y0 + dy * rnd()), rnd() < 0.5)
                    for i in range(n_opp))
        world = WorldState(0.0, BallState((x0 + dx * rnd(), y0 + dy * rnd())), own, opp,
                           rng.choice(poss), rng.choice(games))
        out.append(Context(world, settled=True, facts={f: rng.random() < 0.5 for f in free}))
    return out


def play_shares(res: Resolved, plays: list[r.Play], n: int = SAMPLES) -> dict[str, float]:
    """Each play's share of the sampled states in which it applies."""
    from .boxes import BallFilter

    ctxs = samples(res, plays, n)
    nplay = [len(play_robots(res, c.world)) for c in ctxs]
    # the samples each play may apply in: a play is false where the ball is clearly
    # outside its ball box (``stp.checker.boxes``), so those samples are not evaluated
    flt = BallFilter([p.precondition for p in plays])
    where: list[list[int]] = [[] for _ in plays]
    for j, c in enumerate(ctxs):
        for i in flt.candidates(c.world.ball.pos):
            where[i].append(j)
    out: dict[str, float] = {}
    for i, p in enumerate(plays):
        f = compile_expr(p.precondition)
        hits = 0
        lo, hi = p.min_robots, p.max_robots
        for j in where[i]:
            if lo <= nplay[j] <= hi:
                try:  # a sample the precondition cannot be evaluated in is no hit
                    hits += bool(f(ctxs[j]))
                except EvalError:
                    continue
        out[p.name] = hits / len(ctxs) if ctxs else 0.0
    return out


def rare_findings(res: Resolved, plays: list[r.Play], shares: Mapping[str, float]
                  ) -> list[Finding]:
    """A ``rare-play`` note for each play applying in less than :data:`RARE_SHARE`."""
    out = []
    for p in plays:
        s = shares.get(p.name, 0.0)
        if s < RARE_SHARE:
            out.append(make(
                "rare-play", p.span,
                f"`{p.name}` applies in {s * 100:.2f} % of the sampled state space "
                f"(ball uniform over the field, other variables uniform; {SAMPLES} samples)",
                plays=(p.name,), data={"share": s}, key="rare"))
    return out
