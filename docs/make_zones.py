"""Draw the tu vocabulary's zones on the MSL field: docs/img/zones.png.

    .venv/bin/python docs/make_zones.py

The zones and points are read from the compiled ``tu`` vocabulary: the lowered,
exact shapes of ``stp/lang/prelude/tu.stp`` (docs/semantics.md, "Zones"), on the
22 x 14 m field of ``msl`` (MSL axes: x across, +y towards the opponent goal,
drawn upwards). Nothing is restated here.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

from stp.lang import ir  # noqa: E402
from stp.lang.ir import resolved as rv  # noqa: E402
from stp.lang.ir.resolve import resolve_expr  # noqa: E402
from stp.lang.loader import compile_file, prelude_path  # noqa: E402

_RESULT = compile_file(prelude_path("tu"))
_TU = _RESULT.resolved


def _num(name: str) -> float:
    v = resolve_expr(_RESULT.program, ir.Name(name))
    assert isinstance(v, rv.Const)
    return float(v.value)  # type: ignore[arg-type]


FIELD_LENGTH, FIELD_WIDTH = _num("FIELD_LENGTH"), _num("FIELD_WIDTH")
PENALTY_AREA_WIDTH, PENALTY_AREA_DEPTH = _num("PENALTY_AREA_WIDTH"), _num("PENALTY_AREA_DEPTH")
GOAL_AREA_WIDTH, GOAL_AREA_DEPTH = _num("GOAL_AREA_WIDTH"), _num("GOAL_AREA_DEPTH")
CIRCLERADIUS = _num("CIRCLERADIUS")
HL, HW = FIELD_LENGTH / 2, FIELD_WIDTH / 2


def _box(zone: str) -> tuple[float, float, float, float]:
    z = _TU.zones[zone]
    assert isinstance(z, rv.Polygon) and z.constant
    xs = [float(v.value[0]) for v in z.vertices]  # type: ignore[union-attr,index]
    ys = [float(v.value[1]) for v in z.vertices]  # type: ignore[union-attr,index]
    return min(xs), min(ys), max(xs), max(ys)


ZONES = {  # name: (x1, y1, x2, y2, colour), the lowered shapes of the tu vocabulary
    "ballZone1": (*_box("BALL_ZONE_1"), "tab:orange"),
    "ballZone2": (*_box("BALL_ZONE_2"), "tab:purple"),
    "ZONE_A": (*_box("ZONE_A"), "tab:blue"),
    "ZONE_B": (*_box("ZONE_B"), "tab:cyan"),
}


def _point(expr: object) -> tuple[float, float]:
    assert isinstance(expr, rv.Const) and isinstance(expr.value, tuple)
    return float(expr.value[0]), float(expr.value[1])


_ROLES = compile_file(Path(__file__).resolve().parents[1] / "playbooks" / "paper" / "table2.tu"
                      ).resolved.plays["AttackWithThree"].roles
TARGETS = {  # Table 2's role targets, resolved
    "Goalkeeper target (own goal)": _point(_ROLES[0].target),
    "PENALTYAREA_\nCORNER_LEFT": _point(_ROLES[2].target),
    "PENALTYAREA_\nCORNER_RIGHT": _point(_ROLES[3].target),
    "{0, -CIRCLERADIUS}": _point(_ROLES[4].target),
}


def draw(out: Path) -> None:
    """Write the picture to ``out``."""
    fig, ax = plt.subplots(figsize=(6.2, 8.6))
    ax.add_patch(Rectangle((-HW, -HL), FIELD_WIDTH, FIELD_LENGTH, color="#3a7d3a"))
    line = {"fill": False, "edgecolor": "white", "linewidth": 1.5}
    ax.add_patch(Rectangle((-HW, -HL), FIELD_WIDTH, FIELD_LENGTH, **line))
    ax.plot([-HW, HW], [0, 0], color="white", linewidth=1.5)
    ax.add_patch(Circle((0, 0), CIRCLERADIUS, **line))
    for sign in (1, -1):
        y0 = sign * HL
        ax.add_patch(Rectangle((-PENALTY_AREA_WIDTH / 2, min(y0, y0 - sign * PENALTY_AREA_DEPTH)),
                               PENALTY_AREA_WIDTH, PENALTY_AREA_DEPTH, **line))
        ax.add_patch(Rectangle((-GOAL_AREA_WIDTH / 2, min(y0, y0 - sign * GOAL_AREA_DEPTH)),
                               GOAL_AREA_WIDTH, GOAL_AREA_DEPTH, **line))
    for name, (x1, y1, x2, y2, colour) in ZONES.items():
        ax.add_patch(Rectangle((x1, y1), x2 - x1, y2 - y1, facecolor=colour, alpha=0.45,
                               edgecolor=colour, linewidth=2))
        ax.text((x1 + x2) / 2, (y1 + y2) / 2, f"{name}\n[{x1:g}, {x2:g}] x [{y1:g}, {y2:g}]",
                ha="center", va="center", fontsize=8, color="white", weight="bold")
    for name, (x, y) in TARGETS.items():
        ax.plot([x], [y], marker="x", markersize=10, mew=2.5, color="red")
        if x == 0:
            offset, ha = (6, 6), "left"
        else:  # the corner labels go inwards, below their crosses
            offset, ha = ((-6, -24), "right") if x > 0 else ((6, -24), "left")
        ax.annotate(name, (x, y), xytext=offset, textcoords="offset points", fontsize=7,
                    color="white", ha=ha)
    ax.annotate("opponent goal (+y)", (0, HL), xytext=(0, 8), textcoords="offset points",
                ha="center", fontsize=8)
    ax.set_xlim(-HW - 1, HW + 1)
    ax.set_ylim(-HL - 1, HL + 1.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), across; left of an attacker is -x")
    ax.set_ylabel("y (m), towards the opponent goal")
    ax.set_title("tu vocabulary: ball zones, AttackerAssist zones, Table 2 targets", fontsize=9)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    draw(Path(__file__).resolve().parent / "img" / "zones.png")
