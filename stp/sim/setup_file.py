"""Free set-ups read from a JSON file.

The file is parsed as JSON only (nothing in it is executed) and validated key by
key; every problem raises :class:`stp.errors.ConfigError` naming the file and the
offending key. Format (only ``ours`` is required)::

    {
      "name": "corner drill",                 // optional, default: the file name
      "field": "msl22x14",                    // or "msl18x12", or {"length_m": 20, ...}
      "ball": {"pos": [1.0, -2.0], "vel": [0, 0], "holder": {"team": "ours", "id": 2}},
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
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.sim.field import FieldGeometry, MSL_18x12, MSL_22x14
from stp.sim.scenarios import FreeSetup, Placement, RobotPlacement
from stp.sim.teams import Team
from stp.world import Vec

__all__ = ["load_setup", "parse_setup"]

_TOP = {"name", "field", "ball", "ours", "theirs", "own_policy", "opp_policy", "time_limit_s",
        "jitter_m", "format", "version"}
_FIELDS = {"msl22x14": MSL_22x14, "msl18x12": MSL_18x12}
_MAX_BYTES = 1_000_000


def load_setup(path: str | os.PathLike[str]) -> FreeSetup:
    """Read and validate a set-up file."""
    p = Path(path)
    try:
        if p.stat().st_size > _MAX_BYTES:
            raise ConfigError(f"{p}: set-up file is larger than {_MAX_BYTES} bytes")
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise ConfigError(f"{p}: cannot read set-up file: {e.strerror or e}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{p}: set-up file is not UTF-8 text") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise ConfigError(f"{p}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}") from None
    except RecursionError:
        raise ConfigError(f"{p}: JSON nested too deeply") from None
    return parse_setup(data, str(p), default_name=p.stem)


class _Ctx:
    def __init__(self, where: str) -> None:
        self.where = where

    def fail(self, key: str, msg: str) -> ConfigError:
        return ConfigError(f"{self.where}: key '{key}': {msg}")

    def number(self, v: Any, key: str, *, positive: bool = False, nonneg: bool = False) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(key, f"expected a number, got {json.dumps(v)}")
        if positive and not v > 0:
            raise self.fail(key, f"expected a positive number, got {v}")
        if nonneg and v < 0:
            raise self.fail(key, f"expected a non-negative number, got {v}")
        return float(v)

    def vec(self, v: Any, key: str) -> Vec:
        if not isinstance(v, list) or len(v) != 2:
            raise self.fail(key, f"expected [x, y], got {json.dumps(v)[:60]}")
        return (self.number(v[0], f"{key}[0]"), self.number(v[1], f"{key}[1]"))

    def obj(self, v: Any, key: str, allowed: set[str]) -> Mapping[str, Any]:
        if not isinstance(v, dict):
            raise self.fail(key, f"expected an object, got {json.dumps(v)[:60]}")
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
        raise c.fail("format", f"expected \"stp-setup\", got {json.dumps(top['format'])[:40]}")
    if "version" in top and top["version"] != 1:
        raise c.fail("version", f"only version 1 is known, got {json.dumps(top['version'])}")
    name = top.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise c.fail("name", "expected a non-empty string")
    geometry = _field(c, top.get("field", "msl22x14"))
    robots: list[RobotPlacement] = []
    ids: dict[Team, list[int]] = {Team.OURS: [], Team.THEIRS: []}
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
            r = c.obj(item, rk, {"id", "pos", "heading"})
            rid = r.get("id")
            if isinstance(rid, bool) or not isinstance(rid, int) or not 0 <= rid < 1000:
                raise c.fail(f"{rk}.id", f"expected an integer id 0-999, got {json.dumps(rid)}")
            if rid in ids[team]:
                raise c.fail(f"{rk}.id", f"robot id {rid} appears twice in '{key}'")
            if "pos" not in r:
                raise c.fail(f"{rk}.pos", "missing")
            pos = c.vec(r["pos"], f"{rk}.pos")
            _inside(c, geometry, pos, f"{rk}.pos")
            heading = c.number(r.get("heading", math.pi / 2 * team.sign), f"{rk}.heading")
            ids[team].append(rid)
            robots.append(RobotPlacement(team, rid, pos, heading))
    for a in range(len(robots)):
        for b in range(a):
            if math.dist(robots[a].pos, robots[b].pos) < 0.55:
                ra, rb = robots[a], robots[b]
                raise ConfigError(f"{where}: robots {ra.team.value} {ra.id} and {rb.team.value} "
                                  f"{rb.id} overlap (their centres are less than 0.55 m apart)")
    ball = c.obj(top.get("ball", {}), "ball", {"pos", "vel", "holder"})
    bpos = c.vec(ball["pos"], "ball.pos") if "pos" in ball else (0.0, 0.0)
    _inside(c, geometry, bpos, "ball.pos")
    bvel = c.vec(ball["vel"], "ball.vel") if "vel" in ball else (0.0, 0.0)
    holder = None
    if ball.get("holder") is not None:
        h = c.obj(ball["holder"], "ball.holder", {"team", "id"})
        try:
            team = Team(str(h.get("team")))
        except ValueError:
            raise c.fail("ball.holder.team", f"expected \"ours\" or \"theirs\", got "
                         f"{json.dumps(h.get('team'))}") from None
        if h.get("id") not in ids[team]:
            raise c.fail("ball.holder.id", f"no robot {json.dumps(h.get('id'))} in '{team.value}'")
        holder = (team, int(h["id"]))
    policies: dict[str, str | None] = {}
    for key, default in (("own_policy", "scripted"), ("opp_policy", "defenders")):
        v = top.get(key, default)
        if v is not None and (not isinstance(v, str) or not v):
            raise c.fail(key, f"expected a policy name or null, got {json.dumps(v)[:40]}")
        policies[key] = v
    tl = top.get("time_limit_s", 60.0)
    time_limit = None if tl is None else c.number(tl, "time_limit_s", positive=True)
    jitter = c.number(top.get("jitter_m", 0.0), "jitter_m", nonneg=True)
    return FreeSetup(name=name, field=geometry, own_ids=tuple(ids[Team.OURS]),
                     opp_ids=tuple(ids[Team.THEIRS]), own_policy=policies["own_policy"],
                     opp_policy=policies["opp_policy"], time_limit_s=time_limit,
                     placement=Placement(bpos, tuple(robots), bvel, holder), jitter_m=jitter)


def _field(c: _Ctx, v: Any) -> FieldGeometry:
    if isinstance(v, str):
        if v not in _FIELDS:
            raise c.fail("field", f"unknown field {json.dumps(v)} (known: {', '.join(_FIELDS)})")
        return _FIELDS[v]
    names = {f.name for f in fields(FieldGeometry)}
    obj = c.obj(v, "field", names)
    values = {k: c.number(x, f"field.{k}", positive=True) for k, x in obj.items()}
    try:
        return FieldGeometry(**values)
    except ConfigError as e:
        raise c.fail("field", str(e)) from None


def _inside(c: _Ctx, g: FieldGeometry, p: Vec, key: str) -> None:
    wx, wy = g.wall_half_extents
    if abs(p[0]) > wx - 0.3 or abs(p[1]) > wy - 0.3:
        raise c.fail(key, f"({p[0]}, {p[1]}) is outside the walls (|x| < {wx - 0.3}, "
                          f"|y| < {wy - 0.3})")
