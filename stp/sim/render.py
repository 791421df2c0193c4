"""PNG snapshots of one moment of a run, drawn the way the paper's Fig. 4 draws
an attack: the MSL field (lines, penalty and goal areas, centre circle, goals),
our robots black, the opponents red, the ball orange, role targets as crosses
(the AttackerMain's red, the others' blue), zones shaded, and role labels (AM,
AA, DM, ...) taken from the robots' annotations when present.

The field is drawn landscape: our goal on the left, +y (towards the opponent
goal) to the right and +x downwards: screen coordinates are ``(y, -x)``, a
proper rotation of the MSL axes, so nothing is mirrored.

matplotlib is imported lazily, only in this module, and draws on an Agg canvas
attached to each figure (no pyplot, no global backend change).

Annotation keys this module reads (all optional): ``role`` (role name, e.g.
``AttackerMain``), ``label`` (text drawn instead of the role's abbreviation),
``target_x`` / ``target_y`` (the role's target position, drawn as a cross) and
``zone`` (the name of a header zone the role is bound to, shaded).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from stp.errors import RecordingError
from stp.geometry import Polygon, Zone
from stp.sim._outputs import check_extension, write_error
from stp.sim.recording import DEFAULT_FIELD, Frame, Recording, Scalar

__all__ = ["ROLE_ABBREVIATIONS", "ROBOT_ID_FONT_PT", "REGION_COLOURS", "role_label",
           "zone_label_anchor", "clamp_to_view", "snapshot_title", "render_frame_png",
           "render_recording_png", "HASH_SALT"]

ROLE_ABBREVIATIONS: dict[str, str] = {
    "Goalkeeper": "GK",
    "AttackerMain": "AM",
    "AttackerAssist": "AA",
    "DefenderMain": "DM",
    "DefenderAssist": "DA",
    "Defender": "D",
}
"""The paper's short names for its role types."""

ROBOT_SIZE_M = 0.52
BALL_DIAMETER_M = 0.22
ROBOT_ID_FONT_PT = 9
"""The robot id inside its square: 9 pt bold is about 12 px at 100 dpi, readable in a
square of 0.52 m (some 23 px in the default 1200 x 800 picture)."""

_FIELD_GREEN = "#3c9a3c"
_RUNOFF_GREEN = "#348a34"
_OURS = "#111111"
_THEIRS = "#d01919"
_BALL = "#ff8c00"
_MAIN_TARGET = "#e41a1c"
_OTHER_TARGET = "#1f5fd1"
_INACTIVE = "#8a8a8a"

REGION_COLOURS = ("#e7298a", "#1f5fd1", "#ff7f00", "#6a3d9a", "#00a3a3", "#b15928", "#f0e442",
                  "#666666")
"""The colours of highlighted regions (``render_frame_png(regions=...)``), in order:
distinct from the field's greens, our black, their red and the ball's orange."""

HASH_SALT = "stp-snapshot"
"""matplotlib's ``svg.hashsalt`` while drawing: ids in an SVG would otherwise be random;
with it and no date or software metadata, the same picture gives the same bytes."""


def role_label(ann: Mapping[str, Scalar]) -> str | None:
    """The text drawn next to a robot: its ``label`` annotation, else its role's
    abbreviation (``AttackerMain`` -> ``AM``; unknown names use their capitals)."""
    label = ann.get("label")
    if isinstance(label, str) and label:
        return label
    role = ann.get("role")
    if not isinstance(role, str) or not role:
        return None
    if role in ROLE_ABBREVIATIONS:
        return ROLE_ABBREVIATIONS[role]
    caps = "".join(re.findall(r"[A-Z]", role))
    return caps if len(caps) >= 2 else role[:3]


def _scr(p: tuple[float, float]) -> tuple[float, float]:
    """MSL world (x across, y along) -> screen (along, up)."""
    return (p[1], -p[0])


def _target(ann: Mapping[str, Scalar]) -> tuple[float, float] | None:
    x, y = ann.get("target_x"), ann.get("target_y")
    ok = all(isinstance(v, int | float) and not isinstance(v, bool) for v in (x, y))
    if ok and math.isfinite(float(x)) and math.isfinite(float(y)):  # type: ignore[arg-type]
        return (float(x), float(y))  # type: ignore[arg-type]
    return None


def _draw_field(ax: Any, fld: Mapping[str, float]) -> None:
    from matplotlib.patches import Arc, Circle, Rectangle

    half_l, half_w = fld["length_m"] / 2, fld["width_m"] / 2
    run = fld["runoff_m"]
    line: dict[str, Any] = {"fill": False, "edgecolor": "white", "linewidth": 1.6, "zorder": 2}
    ax.add_patch(
        Rectangle((-half_l - run, -half_w - run), 2 * (half_l + run), 2 * (half_w + run),
                  facecolor=_RUNOFF_GREEN, edgecolor="#555555", linewidth=2.0, zorder=0)
    )
    ax.add_patch(Rectangle((-half_l, -half_w), 2 * half_l, 2 * half_w, facecolor=_FIELD_GREEN,
                           edgecolor="none", zorder=0.5))
    ax.add_patch(Rectangle((-half_l, -half_w), 2 * half_l, 2 * half_w, **line))
    ax.plot([0, 0], [-half_w, half_w], color="white", linewidth=1.6, zorder=2)
    r = fld["centre_circle_radius_m"]
    ax.add_patch(Circle((0, 0), r, **line))
    ax.add_patch(Circle((0, 0), 0.08, color="white", zorder=2))
    for side in (-1, 1):
        for w_key, d_key in (("penalty_area_width_m", "penalty_area_depth_m"),
                             ("goal_area_width_m", "goal_area_depth_m")):
            w, d = fld[w_key], fld[d_key]
            x0 = side * half_l - (d if side > 0 else 0)
            ax.add_patch(Rectangle((x0, -w / 2), d, w, **line))
        gw, gd = fld["goal_width_m"], fld["goal_depth_m"]
        x0 = side * half_l + (0 if side > 0 else -gd)
        ax.add_patch(Rectangle((x0, -gw / 2), gd, gw, facecolor="#dddddd", edgecolor="white",
                               linewidth=2.0, hatch="///", zorder=1.5))
        for y in (-gw / 2, gw / 2):
            ax.add_patch(Circle((side * half_l, y), 0.06, color="white", zorder=3))
        # penalty mark (the header's distance if it has one)
        mark = fld.get("penalty_mark_distance_m", 3.0)
        ax.add_patch(Circle((side * (half_l - mark), 0), 0.06, color="white", zorder=2))
        # corner arcs
        for y in (-half_w, half_w):
            theta = {(-1, -1): 0, (-1, 1): 270, (1, -1): 90, (1, 1): 180}[(side, 1 if y > 0 else -1)]
            ax.add_patch(Arc((side * half_l, y), 1.5, 1.5, theta1=theta, theta2=theta + 90,
                             edgecolor="white", linewidth=1.4, zorder=2))


_LABEL_CLEARANCE_M = 0.45
"""How far (screen metres) a zone's name keeps from the centre of a robot or the
ball: a robot's half diagonal (0.37 m) plus a little."""


def _label_box(x: float, y: float, ha: str, va: str, text: str) -> tuple[float, float, float,
                                                                             float]:
    """The approximate extent of an 8 pt bold label in screen metres (0.17 m a
    character and 0.42 m high in the default picture)."""
    w, h = 0.17 * len(text) + 0.1, 0.42
    x0 = x if ha == "left" else (x - w if ha == "right" else x - w / 2)
    y0 = y - h if va == "top" else y
    return x0, x0 + w, y0, y0 + h


def zone_label_anchor(zone: Zone, obstacles: list[tuple[float, float]],
                      name: str = "") -> tuple[float, float, str, str, bool]:
    """Where a zone's name goes, in screen coordinates: ``(x, y, ha, va, clear)``.
    The candidates are inside the zone's corners and the middles of its top and
    bottom edges (of the bounding box, for a disc), in that order; the first whose
    label box keeps :data:`_LABEL_CLEARANCE_M` from every robot and the ball
    (``obstacles``, screen coordinates) wins with ``clear`` True. If none does, the
    one farthest from them is returned with ``clear`` False (the caller then draws
    the name under the robots, so that no robot is hidden)."""
    if isinstance(zone, Polygon):
        pts = [_scr(v) for v in zone.vertices]
        x0, x1 = min(p[0] for p in pts), max(p[0] for p in pts)
        y0, y1 = min(p[1] for p in pts), max(p[1] for p in pts)
    else:
        centre = _scr(zone.center)
        r = zone.radius * 0.7
        x0, x1, y0, y1 = centre[0] - r, centre[0] + r, centre[1] - r, centre[1] + r
    m = 0.15
    xm = (x0 + x1) / 2
    cands: list[tuple[float, float, str, str]] = [(x0 + m, y1 - m, "left", "top"), (x1 - m, y1 - m, "right", "top"),
             (x0 + m, y0 + m, "left", "bottom"), (x1 - m, y0 + m, "right", "bottom"),
             (xm, y1 - m, "center", "top"), (xm, y0 + m, "center", "bottom")]

    def clearance(c: tuple[float, float, str, str]) -> float:
        bx0, bx1, by0, by1 = _label_box(*c, name)
        return min((math.hypot(max(bx0 - ox, 0.0, ox - bx1), max(by0 - oy, 0.0, oy - by1))
                    for ox, oy in obstacles), default=math.inf)

    for cand in cands:
        if clearance(cand) >= _LABEL_CLEARANCE_M:
            return (*cand, True)
    return (*max(cands, key=clearance), False)


def _draw_zone(ax: Any, zone: Zone, color: str, alpha: float, name: str | None,
               obstacles: list[tuple[float, float]]) -> None:
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as MplPolygon

    if isinstance(zone, Polygon):
        pts = [_scr(v) for v in zone.vertices]
        ax.add_patch(MplPolygon(pts, closed=True, facecolor=color, alpha=alpha, edgecolor=color,
                                linewidth=1.2, zorder=1))
    else:
        c = _scr(zone.center)
        ax.add_patch(Circle(c, zone.radius, facecolor=color, alpha=alpha, edgecolor=color, zorder=1))
    if name:  # in a corner clear of the robots, on a dark backing; never over a robot
        x, y, ha, va, clear = zone_label_anchor(zone, obstacles, name)
        ax.text(x, y, name, color="white", fontsize=8, ha=ha, va=va, zorder=8.5 if clear else 1.2,
                fontweight="bold", gid=f"zone-label:{name}",
                bbox={"boxstyle": "round,pad=0.12", "facecolor": "#1d4d1d", "alpha": 0.55,
                      "edgecolor": "none"})


def _draw_robot(ax: Any, pos: tuple[float, float], heading: float, color: str,
                label: str | None, rid: int, has_ball: bool, edge: str = "white") -> None:
    from matplotlib.patches import Rectangle
    from matplotlib.transforms import Affine2D

    sx, sy = _scr(pos)
    s = ROBOT_SIZE_M
    screen_heading = heading - math.pi / 2  # the same rotation as _scr
    rect = Rectangle((sx - s / 2, sy - s / 2), s, s, facecolor=color, edgecolor=edge,
                     linewidth=0.8 if edge == "white" else 2.0, zorder=5)
    rect.set_transform(Affine2D().rotate_around(sx, sy, screen_heading) + ax.transData)
    ax.add_patch(rect)
    hx, hy = math.cos(screen_heading), math.sin(screen_heading)
    # the heading as a tick from the front edge outwards, so it never crosses the id
    ax.plot([sx + hx * s * 0.5, sx + hx * s * 0.95], [sy + hy * s * 0.5, sy + hy * s * 0.95],
            color="white" if not has_ball else _BALL, linewidth=2.0, zorder=6,
            solid_capstyle="butt")
    ax.text(sx, sy, str(rid), color="white", fontsize=ROBOT_ID_FONT_PT, fontweight="bold",
            ha="center", va="center", zorder=7, gid=f"robot-id:{rid}")
    if label:
        ax.text(sx + 0.35, sy + 0.35, label, color=color, fontsize=10, fontweight="bold",
                ha="left", va="bottom", zorder=8,
                bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "alpha": 0.8,
                      "edgecolor": "none"})


def clamp_to_view(p: tuple[float, float], view: tuple[float, float, float, float]) -> tuple[
        tuple[float, float], str | None]:
    """``p`` (screen coordinates) moved onto the rectangle ``view = (x0, x1, y0, y1)``
    if it lies outside, with the edge it was moved to (``left``, ``right``,
    ``bottom``, ``top``; the farther overshoot wins at a corner), else ``None``."""
    x0, x1, y0, y1 = view
    x, y = p
    over = {"left": x0 - x, "right": x - x1, "bottom": y0 - y, "top": y - y1}
    edge, amount = max(over.items(), key=lambda kv: kv[1])
    if amount <= 0:
        return p, None
    return (min(max(x, x0), x1), min(max(y, y0), y1)), edge


def _draw_goal_notes(ax: Any, fld: Mapping[str, float]) -> None:
    """Say which goal is whose, in the run-off beside each goal, and the direction
    of play (towards +y, the opponent goal, to the right)."""
    half_l = fld["length_m"] / 2
    run = fld["runoff_m"]
    for side, text in ((-1, "our goal"), (1, "their goal")):
        x = side * (half_l + fld["goal_depth_m"] + (run - fld["goal_depth_m"]) / 2)
        ax.text(x, 0, text, color="white", fontsize=9, fontweight="bold", rotation=90,
                ha="center", va="center", zorder=3, gid=f"goal-note:{text}")
    y = fld["width_m"] / 2 + run / 2  # the run-off above the field
    ax.annotate("", xy=(2.2, y), xytext=(-2.2, y), zorder=3,
                arrowprops={"arrowstyle": "->", "color": "white", "linewidth": 1.4})
    ax.text(0, y + 0.05, "we attack", color="white", fontsize=8, ha="center", va="bottom",
            zorder=3, gid="direction-note")


def snapshot_title(recording: Recording, frame: Frame) -> str:
    """The picture's title: scenario, seed, the frame's time and the run's outcome."""
    h = recording.header
    seed = "" if h.seed is None else f", seed {h.seed}"
    if not recording.outcome_known:
        outcome = "outcome unknown"
    elif recording.outcome is None:
        outcome = "no outcome reached"
    else:
        outcome = f"outcome: {recording.outcome} at t = {recording.outcome_time_s:.2f} s"
    return f"{h.scenario}{seed}, t = {frame.t_s:.2f} s; {outcome}"


def render_frame_png(
    frame: Frame,
    out_path: str | os.PathLike[str],
    *,
    field: Mapping[str, float] | None = None,
    zones: Mapping[str, Zone] | None = None,
    title: str | None = None,
    size_px: tuple[int, int] = (1200, 800),
    dpi: int = 100,
    regions: Sequence[tuple[str, Zone]] = (),
    caption: Sequence[str] = (),
    show_inactive: bool = False,
) -> Path:
    """Draw ``frame`` on the field and write a PNG of exactly ``size_px`` pixels.
    ``zones`` are shaded: zones named in a robot's ``zone`` annotation strongly, the
    others (e.g. the scenario's ball zones) lightly. ``regions`` (label, zone) are
    highlighted, one colour of :data:`REGION_COLOURS` per label, the label drawn
    on the first zone that has it (the checker's gap boxes and changed regions); ``caption`` lines go under the title; with ``show_inactive``,
    inactive robots are drawn grey (a witness's active flags). Returns the output path."""
    import matplotlib

    with matplotlib.rc_context({"svg.hashsalt": HASH_SALT, "font.family": "DejaVu Sans"}):
        return _render_frame_png(frame, out_path, field, zones, title, size_px, dpi, regions,
                                 caption, show_inactive)


def _render_frame_png(frame: Frame, out_path: str | os.PathLike[str],  # noqa: C901
                      field: Mapping[str, float] | None, zones: Mapping[str, Zone] | None,
                      title: str | None, size_px: tuple[int, int], dpi: int,
                      regions: Sequence[tuple[str, Zone]], caption: Sequence[str],
                      show_inactive: bool) -> Path:
    # the Agg canvas is attached to this figure only: no pyplot, no global backend switch
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fld = dict(DEFAULT_FIELD)
    fld.update(field or {})
    zones = dict(zones or {})
    w, h = size_px
    if w < 100 or h < 100:
        raise ValueError(f"a snapshot needs at least 100 x 100 pixels, got {w} x {h}")
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    head = (0.06 if title else 0.0) + 0.035 * len(caption)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0 - head))
    ax.set_aspect("equal")
    ax.axis("off")
    half_l = fld["length_m"] / 2 + fld["runoff_m"] + 0.3
    half_w = fld["width_m"] / 2 + fld["runoff_m"] + 0.3
    ax.set_xlim(-half_l, half_l)
    ax.set_ylim(-half_w, half_w)
    fig.set_facecolor("white")
    _draw_field(ax, fld)

    state = frame.state
    bound = {v for a in frame.annotations.values() if isinstance(v := a.get("zone"), str)}
    obstacles = [_scr(r.pos) for r in (*state.own, *state.opponents) if r.active]
    obstacles.append(_scr(state.ball.pos))
    obstacles += [_scr(t) for a in frame.annotations.values() if (t := _target(a)) is not None]
    for name, zone in zones.items():
        strong = name in bound
        _draw_zone(ax, zone, _OTHER_TARGET if strong else "#f2f2a0", 0.35 if strong else 0.22, name,
                   obstacles)
    colour_of: dict[str, str] = {}  # one colour per label, the label on its first zone only
    for name, zone in regions:
        first = name not in colour_of
        if first:
            colour_of[name] = REGION_COLOURS[len(colour_of) % len(REGION_COLOURS)]
        _draw_zone(ax, zone, colour_of[name], 0.4, name if first else None, obstacles)
    _draw_goal_notes(ax, fld)
    view = (-half_l + 0.4, half_l - 0.4, -half_w + 0.4, half_w - 0.4)  # a marker stays whole
    for rid, ann in frame.annotations.items():
        t = _target(ann)
        if t is None:
            continue
        main = ann.get("role") == "AttackerMain"
        (tx, ty), edge = clamp_to_view(_scr(t), view)
        # a target off the picture: its line ends at the edge, under an arrowhead
        marker = "x" if edge is None else {"left": "<", "right": ">", "bottom": "v",
                                           "top": "^"}[edge]
        ax.plot([tx], [ty], marker=marker, markersize=12 if edge is None else 10,
                markeredgewidth=3 if edge is None else 1,
                color=_MAIN_TARGET if main else _OTHER_TARGET, zorder=4,
                gid=f"target:{rid}" + ("" if edge is None else ":off-picture"))
        r = state.robot(rid)
        if r is not None:
            sx, sy = _scr(r.pos)
            ax.plot([sx, tx], [sy, ty], color=_MAIN_TARGET if main else _OTHER_TARGET,
                    linewidth=0.8, linestyle=":", zorder=4)
    for r in state.own:
        if r.active:
            _draw_robot(ax, r.pos, r.heading, _OURS, role_label(frame.annotations.get(r.id, {})),
                        r.id, r.has_ball)
    for r in state.opponents:
        if r.active:
            _draw_robot(ax, r.pos, r.heading, _THEIRS,
                        role_label(frame.opponent_annotations.get(r.id, {})), r.id, r.has_ball)
    if show_inactive:  # in a row in the run-off below the field: where they are does not count
        y = -fld["width_m"] / 2 - fld["runoff_m"] / 2
        for side, robots, edge in ((-1, state.own, _OURS), (1, state.opponents, _THEIRS)):
            off = [r for r in robots if not r.active]
            if not off:
                continue
            x0 = side * 2.0
            ax.text(x0, y, "inactive:", color="white", fontsize=8, ha="right", va="center",
                    zorder=3)
            for k, r in enumerate(off):
                _draw_robot(ax, (-y, x0 + 0.45 + 0.7 * k), math.pi / 2, _INACTIVE, None, r.id,
                            False, edge=edge)
    from matplotlib.patches import Circle

    bx, by = _scr(state.ball.pos)
    ax.add_patch(Circle((bx, by), BALL_DIAMETER_M / 2 * 1.6, facecolor=_BALL, edgecolor="black",
                        linewidth=0.8, zorder=9))
    ax.text(-half_l + 0.4, -half_w + 0.35,
            f"t = {state.t_s:.2f} s   possession: {state.possession.value}   {state.game.value}",
            color="white", fontsize=9, zorder=10)
    if title:
        fig.text(0.5, 1.0 - 0.03, title, ha="center", va="center", fontsize=12)
    for i, line in enumerate(caption):
        fig.text(0.01, 1.0 - (0.06 if title else 0.0) - 0.035 * i - 0.0175, line, ha="left",
                 va="center", fontsize=9)
    out = Path(out_path)
    bad_name = check_extension(out, "snapshot", ".png", "a PNG image")
    if bad_name is not None:
        raise bad_name
    try:
        # fixed metadata (no matplotlib version, no time): the same frame gives the same bytes
        fig.savefig(out, dpi=dpi, format="png", facecolor=fig.get_facecolor(),
                    metadata={"Software": None, "Title": title or ""})
    except OSError as exc:
        raise write_error(out, "snapshot", exc) from None
    return out


def render_recording_png(
    recording: Recording,
    out_path: str | os.PathLike[str],
    *,
    time_s: float | None = None,
    size_px: tuple[int, int] = (1200, 800),
    dpi: int = 100,
) -> Path:
    """Draw the frame of ``recording`` at ``time_s`` (default: the last frame), with
    the header's field and zones."""
    if not recording.frames:
        raise RecordingError(f"{recording.source}: the recording has no frames to draw")
    frame = recording.frames[-1] if time_s is None else recording.frame_at(time_s)
    h = recording.header
    return render_frame_png(frame, out_path, field=h.field, zones=h.zones,
                            title=snapshot_title(recording, frame), size_px=size_px, dpi=dpi)
