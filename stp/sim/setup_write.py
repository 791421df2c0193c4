"""Writing set-up files (:mod:`stp.sim.setup_file` reads them): physically valid
placements for situations other tools describe, such as the checker's witnesses.

:func:`place_validly` takes a set-up as JSON data in which some robots are
*movable* (the situation does not constrain where they stand) and returns it with
every robot clear of the walls, posts, nets, the ball and each other: movable
robots stay where they are if that is valid, else move to the nearest valid spot
on a 0.25 m grid (inactive ones first to the run-off area beside the field, where
robots wait that take no part); robots that are not movable keep their place,
and every problem with them is reported instead (overlapping, inside a post...).
:func:`write_setup` validates the data with the reader and writes it.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.sim.placement import (
    BALL_GAP_M,
    CLEARANCE_M,
    ROBOT_GAP_M,
    PlacementBounds,
    placement_bounds,
)
from stp.sim.setup_file import _FIELDS, _Obstacles, parse_setup
from stp.sim.specs import BallSpec, HandlerSpec, RobotSpec

__all__ = ["ROBOT_GAP_M", "BALL_GAP_M", "CLEARANCE_M", "Problem", "PlacementBounds",
           "placement_bounds", "place_validly", "holder_pose", "write_setup"]

_GRID_M = 0.25
_MAX_RING = 40  # rings of the search: up to 10 m away


def holder_pose(ball: tuple[float, float], heading: float) -> tuple[float, float]:
    """Where a robot facing ``heading`` stands to hold the ball at ``ball`` in its mouth."""
    reach = RobotSpec().size_m / 2 + BallSpec().radius_m + HandlerSpec().hold_gap_m
    return (ball[0] - reach * math.cos(heading), ball[1] - reach * math.sin(heading))


def _obstacles(data: Mapping[str, Any]) -> _Obstacles:
    f = data.get("field", "msl22x14")
    geometry = _FIELDS[f] if isinstance(f, str) else parse_setup(
        {"field": f, "ours": [{"id": 0, "pos": [0, 0]}]}).field
    return _Obstacles(geometry)


def _over_a_line(obs: _Obstacles, pos: tuple[float, float]) -> str | None:
    """Which line the ball at ``pos`` has wholly crossed (out of play, FIFA Law 9, as
    :meth:`stp.sim.referee.Referee.check_ball` calls it), or ``None``."""
    r = BallSpec().radius_m
    if abs(pos[0]) > obs.g.half_width_m + r:
        return "touch line"
    if abs(pos[1]) > obs.g.half_length_m + r:
        return "goal line"
    return None


def _static(obs: _Obstacles, pos: tuple[float, float], heading: float | None = None
            ) -> str | None:
    """What of the field's static shapes a robot (``heading`` given) or the ball at
    ``pos`` touches, or ``None``."""

    class _C:
        where = "placement"

        def fail(self, key: str, msg: str) -> ConfigError:
            return ConfigError(msg)

    try:
        obs.check(_C(), "pos", pos, heading=heading)  # type: ignore[arg-type]
    except ConfigError as e:
        return str(e)
    return None


Problem = tuple[tuple[str, int] | None, str]
"""A placement problem: the robot (``None``: the ball) and what is wrong."""


def place_validly(data: Mapping[str, Any], movable: Iterable[tuple[str, int]], *,
                  ball_movable: bool = False,
                  accept: Callable[[dict[str, Any]], bool] | None = None,
                  ) -> tuple[dict[str, Any], list[Problem]]:
    """``data`` (a set-up object) with its movable robots (``("ours", id)`` /
    ``("theirs", id)``) placed validly; also the problems of what is not movable
    (empty: the set-up is valid). With ``ball_movable``, a loose ball that touches
    the wall, a post or a net moves up to 0.5 m towards the centre spot first.
    With ``accept``, a movable robot's spot is the nearest valid one at which
    ``accept`` holds of the set-up (the robots placed so far where they stand; a
    tool that must not change what the set-up shows passes its own test)."""
    out = json.loads(json.dumps(data))
    obs = _obstacles(out)
    mov = set(movable)
    ball = out.get("ball", {})
    holder = ball.get("holder")
    hkey = (holder["team"], holder["id"]) if holder else None
    bpos = tuple(ball.get("pos", (0.0, 0.0)))
    problems: list[Problem] = []
    if not holder:
        why = _static(obs, bpos)
        if why is not None and ball_movable:
            d = math.hypot(*bpos)
            for k in range(1, 11):
                f = max(0.0, 1 - 0.05 * k / d) if d > 0 else 0.0
                q = (round(bpos[0] * f, 3), round(bpos[1] * f, 3))
                if _static(obs, q) is None:
                    bpos, why = q, None
                    ball["pos"] = list(q)
                    break
        if why is not None:
            problems.append((None, f"the ball at ({bpos[0]:g}, {bpos[1]:g}): {why}"))
    over = _over_a_line(obs, bpos) if out.get("game", "running") == "running" else None
    if over is not None:
        problems.append((None, f"the ball at ({bpos[0]:g}, {bpos[1]:g}) is wholly over the "
                               f"{over}: the referee stops the running game at once"))
    placed: list[tuple[tuple[str, int], tuple[float, float]]] = []
    robots = [(team, r) for team in ("ours", "theirs") for r in out.get(team, [])]

    def conflict(key: tuple[str, int], p: tuple[float, float], heading: float) -> str | None:
        bad = _static(obs, p, heading)
        if bad is not None:
            return bad
        for other, q in placed:
            if math.dist(p, q) < ROBOT_GAP_M:
                return f"it would overlap {other[0]} {other[1]} ({math.dist(p, q):.2f} m apart)"
        if key != hkey and math.dist(p, bpos) < BALL_GAP_M:
            return f"it would touch the ball ({math.dist(p, bpos):.2f} m from it)"
        return None

    # robots that are not movable first, in file order: they keep their places
    for team, r in robots:
        key = (team, r["id"])
        if key in mov:
            continue
        p = (float(r["pos"][0]), float(r["pos"][1]))
        why = conflict(key, p, float(r.get("heading", 0.0)))
        if why is not None:
            problems.append((key, f"{team} {r['id']} at ({p[0]:g}, {p[1]:g}), where the "
                                  f"situation puts it: {why}"))
        placed.append((key, p))
    wx, wy = obs.g.wall_half_extents
    hw = obs.g.half_width_m
    for team, r in robots:
        key = (team, r["id"])
        if key not in mov:
            continue
        heading = float(r.get("heading", 0.0))
        start = (float(r["pos"][0]), float(r["pos"][1]))
        if r.get("active", True) is False:
            # beside the field, in the run-off area: robots that take no part wait there
            side = -1.0 if team == "ours" else 1.0
            start = (side * (hw + (wx - hw) / 2), start[1])
        def test(k: tuple[str, int], p: tuple[float, float], h: float,
                 r: dict[str, Any] = r) -> str | None:
            bad = conflict(k, p, h)
            if bad is not None or accept is None:
                return bad
            was, r["pos"] = r["pos"], [round(p[0], 3), round(p[1], 3)]
            ok = accept(out)
            r["pos"] = was
            return None if ok else "it would change what the set-up shows"

        spot = _search(start, heading, key, test, (wx, wy))
        if spot is None:
            problems.append((key, f"{team} {r['id']}: no free spot within "
                                  f"{_MAX_RING * _GRID_M:g} m"))
            spot = start
        r["pos"] = [round(spot[0], 3), round(spot[1], 3)]
        placed.append((key, spot))
    return out, problems


def _search(start: tuple[float, float], heading: float, key: tuple[str, int], conflict: Any,
            wall: tuple[float, float]) -> tuple[float, float] | None:
    """The nearest spot to ``start`` on a grid around it without a conflict."""
    if conflict(key, start, heading) is None:
        return start
    for ring in range(1, _MAX_RING + 1):
        cands = []
        for i in range(-ring, ring + 1):
            for j in range(-ring, ring + 1):
                if max(abs(i), abs(j)) != ring:
                    continue
                p = (start[0] + i * _GRID_M, start[1] + j * _GRID_M)
                if abs(p[0]) < wall[0] and abs(p[1]) < wall[1]:
                    cands.append((math.hypot(i, j), i, j, p))
        for _d, _i, _j, p in sorted(cands):
            if conflict(key, p, heading) is None:
                return p
    return None


def write_setup(path: str | os.PathLike[str], data: Mapping[str, Any]) -> Path:
    """Validate ``data`` as a set-up file (:func:`stp.sim.setup_file.parse_setup`) and
    write it as JSON (keys in a fixed order, so equal data gives equal bytes)."""
    p = Path(path)
    parse_setup(json.loads(json.dumps(data)), str(p), default_name=p.stem)
    text = json.dumps(data, indent=2)
    # a pair of numbers on one line: [x, y]
    text = _PAIR.sub(lambda m: f"[{m.group(1)}, {m.group(2)}]", text)
    p.write_text(text + "\n", encoding="utf-8")
    return p


_PAIR = re.compile(r"\[\s*(-?[0-9][0-9.eE+-]*),\s*(-?[0-9][0-9.eE+-]*)\s*\]")
