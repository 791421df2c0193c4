"""Free set-ups read from a JSON file.

The file is parsed as JSON only (nothing in it is executed) and validated key by
key; every problem raises :class:`stp.errors.ConfigError` naming the file and the
offending key. Format (only ``ours`` is required)::

    {
      "name": "corner drill",                 // optional, default: the file name
      "field": "msl22x14",                    // or "msl18x12", or {"length_m": 20, ...}
      "ball": {"pos": [1.0, -2.0], "vel": [0, 0]},   // or {"holder": {"team": "ours", "id": 2}}
      "ours":   [{"id": 1, "pos": [0, -10.5], "heading": 1.5708}, ...],
      "theirs": [{"id": 1, "pos": [0, 5]}],
      "own_policy": "scripted",               // a policy name or null (see stp.sim.policy)
      "opp_policy": "defenders",
      "time_limit_s": 60,                     // or null
      "jitter_m": 0.0                         // seeded jitter of every start position
    }

Positions are metres in the field frame (+y towards the goal we attack),
headings radians from +x. JSON has no comments: the ``//`` notes above are for
the reader only.

Checks beyond types: a key may appear only once in an object; every robot (a
0.52 m square at its heading) and the ball must lie inside the run-off wall
without touching it, a goal post or a goal's net; robots must not overlap; a
ball with a ``holder`` starts in that robot's mouth: ``holder`` takes precedence
over ``pos``, and a ``pos`` given with it must lie within 0.5 m of that mouth (an
error otherwise, never silently ignored); ``vel`` with a ``holder`` is an error; policy
names must be known ones (:func:`stp.sim.policy.known_policies`); a loose ball must
not start inside a robot.

Beyond the placement (:mod:`stp.sim._setup_start`, ``docs/simulator.md``, "Set-up
files: the start state, world models, expectations"): ``possession``, ``game``,
a robot's ``active``, ``hold_timers``, ``sensing`` (``default`` / ``ideal``),
``world_models`` (our robots' own beliefs about the ball and the opponents),
``playbook``, ``expect`` (what ``stp sim --confirm`` checks), ``finding`` and
``notes``. :mod:`stp.sim.setup_write` writes set-ups.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

from stp.errors import ConfigError
from stp.sim._setup_start import (
    START_KEYS,
    check_notes,
    parse_expect,
    parse_finding,
    parse_playbook,
    parse_start,
)
from stp.sim.field import FieldGeometry
from stp.sim.placement import _FIELDS
from stp.sim.policy import known_policies
from stp.sim.scenarios import FreeSetup, Placement, RobotPlacement, register_setup_loader
from stp.sim.specs import BallSpec, HandlerSpec, PhysicsConfig, RobotSpec
from stp.sim.teams import Team
from stp.world import Vec

if TYPE_CHECKING:
    import pymunk

__all__ = ["load_setup", "parse_setup"]

_TOP = {"name", "field", "ball", "ours", "theirs", "own_policy", "opp_policy", "time_limit_s",
        "jitter_m", "format", "version"} | START_KEYS
_MAX_BYTES = 1_000_000
_NET_RADIUS_M = 0.02  # the net segments' radius in stp.sim.physics


class _DuplicateKey(Exception):
    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def _no_duplicates(pairs: Sequence[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise _DuplicateKey(k)
        out[k] = v
    return out


def _show(v: Any, n: int = 60) -> str:
    """``v`` as (truncated) JSON for an error message."""
    try:
        return json.dumps(v)[:n]
    except (RecursionError, ValueError, TypeError):
        return type(v).__name__


def load_setup(path: str | os.PathLike[str]) -> FreeSetup:
    """Read and validate a set-up file."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:  # bounded read: also safe on a device or a pipe
            raw = fh.read(_MAX_BYTES + 1)
        if len(raw) > _MAX_BYTES:
            raise ConfigError(f"{p}: set-up file is larger than {_MAX_BYTES} bytes")
        text = raw.decode("utf-8")
    except OSError as e:
        raise ConfigError(f"{p}: cannot read set-up file: {e.strerror or e}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{p}: set-up file is not UTF-8 text") from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_reject_constant)
    except json.JSONDecodeError as e:
        raise ConfigError(f"{p}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}") from None
    except _DuplicateKey as e:
        raise ConfigError(f"{p}: key '{e.key}': appears twice in the same object "
                          f"(JSON keys must be unique)") from None
    except ValueError as e:  # NaN / Infinity
        raise ConfigError(f"{p}: not valid JSON: {e}") from None
    except RecursionError:
        raise ConfigError(f"{p}: JSON nested too deeply") from None
    return parse_setup(data, str(p), default_name=p.stem)


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


class _Ctx:
    def __init__(self, where: str) -> None:
        self.where = where

    def fail(self, key: str, msg: str) -> ConfigError:
        return ConfigError(f"{self.where}: key '{key}': {msg}")

    def number(self, v: Any, key: str, *, positive: bool = False, nonneg: bool = False) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(key, f"expected a number, got {_show(v)}")
        if positive and not v > 0:
            raise self.fail(key, f"expected a positive number, got {v}")
        if nonneg and v < 0:
            raise self.fail(key, f"expected a non-negative number, got {v}")
        return float(v)

    def vec(self, v: Any, key: str) -> Vec:
        if not isinstance(v, list) or len(v) != 2:
            raise self.fail(key, f"expected [x, y], got {_show(v)}")
        return (self.number(v[0], f"{key}[0]"), self.number(v[1], f"{key}[1]"))

    def obj(self, v: Any, key: str, allowed: set[str]) -> Mapping[str, Any]:
        if not isinstance(v, dict):
            raise self.fail(key, f"expected an object, got {_show(v)}")
        for k in v:
            if k not in allowed:
                raise self.fail(f"{key}.{k}" if key else k,
                                f"unknown key (expected one of: {', '.join(sorted(allowed))})")
        return v


def parse_setup(data: Any, where: str = "<set-up>", default_name: str = "file") -> FreeSetup:
    """Validate already-parsed JSON ``data``; ``where`` names it in errors."""
    c = _Ctx(where)
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: a set-up must be a JSON object, got {type(data).__name__}")
    top = c.obj(data, "", _TOP)
    if "format" in top and top["format"] != "stp-setup":
        raise c.fail("format", f"expected \"stp-setup\", got {_show(top['format'], 40)}")
    if "version" in top and top["version"] != 1:
        raise c.fail("version", f"only version 1 is known, got {_show(top['version'])}")
    name = top.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise c.fail("name", "expected a non-empty string")
    geometry = _field(c, top.get("field", "msl22x14"))
    obstacles = _Obstacles(geometry)
    robots: list[RobotPlacement] = []
    ids: dict[Team, list[int]] = {Team.OURS: [], Team.THEIRS: []}
    inactive: set[tuple[Team, int]] = set()
    if "ours" not in top:
        raise c.fail("ours", "missing (a list of our robots)")
    for team, key in ((Team.OURS, "ours"), (Team.THEIRS, "theirs")):
        lst = top.get(key, [])
        if not isinstance(lst, list):
            raise c.fail(key, "expected a list of robots")
        if team is Team.OURS and not lst:
            raise c.fail(key, "at least one robot is needed")
        for k, item in enumerate(lst):
            rk = f"{key}[{k}]"
            r = c.obj(item, rk, {"id", "pos", "heading", "active"})
            rid = r.get("id")
            if isinstance(rid, bool) or not isinstance(rid, int) or not 0 <= rid < 1000:
                raise c.fail(f"{rk}.id", f"expected an integer id 0-999, got {_show(rid)}")
            if rid in ids[team]:
                raise c.fail(f"{rk}.id", f"robot id {rid} appears twice in '{key}'")
            if "pos" not in r:
                raise c.fail(f"{rk}.pos", "missing")
            pos = c.vec(r["pos"], f"{rk}.pos")
            heading = c.number(r.get("heading", math.pi / 2 * team.sign), f"{rk}.heading")
            obstacles.check(c, f"{rk}.pos", pos, heading=heading)
            active = r.get("active", True)
            if not isinstance(active, bool):
                raise c.fail(f"{rk}.active", f"expected true or false, got {_show(active)}")
            if not active:
                inactive.add((team, rid))
            ids[team].append(rid)
            robots.append(RobotPlacement(team, rid, pos, heading))
    for a in range(len(robots)):
        for b in range(a):
            if math.dist(robots[a].pos, robots[b].pos) < 0.55:
                ra, rb = robots[a], robots[b]
                raise ConfigError(f"{where}: robots {ra.team.value} {ra.id} and {rb.team.value} "
                                  f"{rb.id} overlap (their centres are less than 0.55 m apart)")
    ball = c.obj(top.get("ball", {}), "ball", {"pos", "vel", "holder"})
    if ball.get("holder") is not None and "vel" in ball:
        raise c.fail("ball.vel", "a held ball moves with its holder; give ball.vel only "
                     "without ball.holder")
    bpos = c.vec(ball["pos"], "ball.pos") if "pos" in ball else (0.0, 0.0)
    obstacles.check(c, "ball.pos", bpos)
    bvel = c.vec(ball["vel"], "ball.vel") if "vel" in ball else (0.0, 0.0)
    holder = None
    if ball.get("holder") is not None:
        h = c.obj(ball["holder"], "ball.holder", {"team", "id"})
        try:
            team = Team(str(h.get("team")))
        except ValueError:
            raise c.fail("ball.holder.team", f"expected \"ours\" or \"theirs\", got "
                         f"{_show(h.get('team'))}") from None
        if h.get("id") not in ids[team]:
            raise c.fail("ball.holder.id", f"no robot {_show(h.get('id'))} in '{team.value}'")
        holder = (team, int(h["id"]))
        if "pos" in ball:
            _near_mouth(c, next(r for r in robots if (r.team, r.id) == holder), bpos)
    else:
        _ball_clear(c, robots, bpos)
    policies: dict[str, str | None] = {}
    for key, default in (("own_policy", "scripted"), ("opp_policy", "defenders")):
        v = top.get(key, default)
        known = ", ".join(known_policies())
        if v is not None and (not isinstance(v, str) or not v):
            raise c.fail(key, f"expected a policy name or null, got {_show(v, 40)} "
                         f"(known policies: {known})")
        if v is not None and v not in known_policies():
            raise c.fail(key, f"unknown policy {_show(v, 40)} (known policies: {known}; "
                         f"or null for none)")
        policies[key] = v
    tl = top.get("time_limit_s", 60.0)
    time_limit = None if tl is None else c.number(tl, "time_limit_s", positive=True)
    jitter = c.number(top.get("jitter_m", 0.0), "jitter_m", nonneg=True)
    start, sensing = parse_start(c, top, robots, inactive, holder)
    expect = parse_expect(c, top.get("expect"), set(ids[Team.OURS]))
    playbook = parse_playbook(c, top.get("playbook"))
    parse_finding(c, top.get("finding"))
    check_notes(c, top.get("notes"))
    return FreeSetup(name=name, field=geometry, own_ids=tuple(ids[Team.OURS]),
                     opp_ids=tuple(ids[Team.THEIRS]), own_policy=policies["own_policy"],
                     opp_policy=policies["opp_policy"], time_limit_s=time_limit,
                     placement=Placement(bpos, tuple(robots), bvel, holder), jitter_m=jitter,
                     start=start, sensing_model=sensing, expect=expect, playbook=playbook)


def _ball_clear(c: _Ctx, robots: list[RobotPlacement], p: Vec) -> None:
    """A loose ball must not start inside a robot's body (a 0.52 m square at its
    heading; the ball's radius around ``p``)."""
    half = RobotSpec().size_m / 2
    r = BallSpec().radius_m
    for rb in robots:
        # the ball's centre in the robot's frame, against the square grown by the radius
        dx, dy = p[0] - rb.pos[0], p[1] - rb.pos[1]
        ch, sh = math.cos(rb.heading), math.sin(rb.heading)
        u, v = dx * ch + dy * sh, -dx * sh + dy * ch
        ex, ey = max(abs(u) - half, 0.0), max(abs(v) - half, 0.0)
        if ex * ex + ey * ey < r * r:
            raise c.fail("ball.pos", f"({p[0]}, {p[1]}): the ball would overlap robot "
                         f"{rb.team.value} {rb.id} (give ball.holder to start it in a mouth)")


def _field(c: _Ctx, v: Any) -> FieldGeometry:
    if isinstance(v, str):
        if v not in _FIELDS:
            raise c.fail("field", f"unknown field {_show(v)} (known: {', '.join(_FIELDS)})")
        return _FIELDS[v]
    names = {f.name for f in fields(FieldGeometry)}
    obj = c.obj(v, "field", names)
    values = {k: c.number(x, f"field.{k}", positive=True) for k, x in obj.items()}
    for k, x in values.items():
        if x > 1000:
            raise c.fail(f"field.{k}", f"expected at most 1000 m, got {x}")
    try:
        return FieldGeometry(**values)
    except ConfigError as e:
        raise c.fail("field", str(e)) from None


def _near_mouth(c: _Ctx, r: RobotPlacement, p: Vec) -> None:
    reach = RobotSpec().size_m / 2 + BallSpec().radius_m + HandlerSpec().hold_gap_m
    mouth = (r.pos[0] + reach * math.cos(r.heading), r.pos[1] + reach * math.sin(r.heading))
    d = math.dist(mouth, p)
    if d > 0.5:
        raise c.fail("ball.pos", f"the ball has a holder ({r.team.value} {r.id}), so it starts in "
                     f"that robot's mouth at ({mouth[0]:.2f}, {mouth[1]:.2f}), {d:.2f} m from "
                     f"ball.pos; drop ball.pos or move it there")


class _Obstacles:
    """The field's static shapes (wall, posts, nets) as in :mod:`stp.sim.physics`,
    for an exact overlap test of a start position."""

    def __init__(self, g: FieldGeometry) -> None:
        import pymunk  # here: the checker imports this module's neighbours without pymunk

        self.g = g
        self.space = pymunk.Space()
        st = self.space.static_body
        wx, wy = g.wall_half_extents
        wall_r = PhysicsConfig().wall_radius_m
        corners = [(-wx, -wy), (wx, -wy), (wx, wy), (-wx, wy)]
        self.shapes: dict[pymunk.Shape, str] = {}
        for k in range(4):
            self.shapes[pymunk.Segment(st, corners[k], corners[(k + 1) % 4], wall_r)] = "the wall"
        gw, hl = g.goal_width_m / 2 + g.post_radius_m, g.half_length_m
        for side in (1, -1):
            goal = "the goal we attack" if side > 0 else "our goal"
            for c in g.post_centres(side):
                self.shapes[pymunk.Circle(st, g.post_radius_m, c)] = f"a post of {goal}"
            yb = side * (hl + g.goal_depth_m)
            for a, b in (((-gw, side * hl), (-gw, yb)), ((-gw, yb), (gw, yb)),
                         ((gw, yb), (gw, side * hl))):
                self.shapes[pymunk.Segment(st, a, b, _NET_RADIUS_M)] = f"the net of {goal}"
        self.space.add(*self.shapes)

    def check(self, c: _Ctx, key: str, p: Vec, *, heading: float | None = None) -> None:
        """Fail unless a robot (``heading`` given) or the ball at ``p`` is clear of
        every static shape and inside the wall."""
        wx, wy = self.g.wall_half_extents
        if not (abs(p[0]) < wx and abs(p[1]) < wy):
            raise c.fail(key, f"({p[0]}, {p[1]}) is outside the walls (|x| < {wx}, |y| < {wy})")
        import pymunk

        body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body.position = p
        shape: pymunk.Shape
        if heading is None:
            what = "the ball"
            shape = pymunk.Circle(body, BallSpec().radius_m)
        else:
            what = "the robot"
            body.angle = heading
            shape = pymunk.Poly.create_box(body, (RobotSpec().size_m,) * 2)
        hits = {self.shapes[h.shape] for h in self.space.shape_query(shape)
                if h.shape in self.shapes and h.contact_point_set.points}
        if hits:
            names = [n for n in dict.fromkeys(self.shapes.values()) if n in hits]
            raise c.fail(key, f"({p[0]}, {p[1]}): {what} would overlap {' and '.join(names)}")


register_setup_loader("file", load_setup)
