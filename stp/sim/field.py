"""Field geometry of the Middle Size League, in metres.

Axes as everywhere in the toolkit: origin at the centre spot, +y towards the
opponent goal (the goal *we* attack), x across the field. The field's length runs
along y and its width along x, so the 22 x 14 m field spans
``x in [-7, 7]``, ``y in [-11, 11]``.

Where the numbers come from (every one is listed with its source in
``docs/simulator.md``, "Field", and ``tests/sim/test_field.py`` checks the presets
against those cited values):

- The MSL rulebook's field table (Law 1; "Middle Size Robot League Rules and
  Regulations", MSL Technical Committee, e.g. version 19.1 of 2017-12-31, and the
  later editions on https://msl.robocup.org/rules) names the dimensions with
  letters A (length) to L. Its text could not be read through the project's
  search tool beyond the title page, so each number is taken from a public MSL
  team's configuration that quotes those letters:
- the Falcons' open code, ``config/cEnvironment14x22.yaml`` (repository
  Falcons-Robocup/code, commits 073b99f5 and dca3ffdf): length 22 (A), width 14
  (B), goal area 0.75 (F) and penalty area 2.25 (E) beyond the posts, penalty spot
  3.0 (I), centre circle radius 2.0 (H/2), goal posts 1.2 m from the goal's
  centre line (a 2.4 m goal between the posts), posts 0.125 m wide, goal 0.6 m
  deep; so the penalty area is 2 x (1.2 + 2.25) = 6.9 m and the goal area
  2 x (1.2 + 0.75) = 3.9 m wide;
- ``config/cEnvironment12x18.yaml`` (commit 073b99f5) for the 18 x 12 m field:
  the same offsets with posts 1.0 m from the centre line (a 2 m goal, areas 6.5 m
  and 3.5 m wide) and a 1.5 m safety boundary;
- the run-off area of 1.5 m: "a green zone with a width of at least 1.5 meters"
  (R. Soetens, B. Cunha, J. L. Azevedo, "Tutorial: Requirements for RoboCup MSL",
  April 2016), the Falcons' 22 x 14 m file (073b99f5) agreeing; the line width
  12.5 cm from the same tutorial.

The vocabularies (``stp/lang/prelude/msl.stp``, ``msl18.stp``) state the same
numbers as constants, and a test checks that they equal these presets (one
source: this module; :meth:`FieldGeometry.from_constants` builds a geometry from
a vocabulary's constants).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from fractions import Fraction

from stp.errors import ConfigError
from stp.geometry import Disc, Polygon, rect
from stp.world import Vec

__all__ = ["FieldGeometry", "MSL_22x14", "MSL_18x12", "CONSTANT_NAMES"]


@dataclass(frozen=True, slots=True)
class FieldGeometry:
    """The dimensions of one field (metres). Frozen; compare with ``==``."""

    length_m: float = 22.0
    """Touch-line length, along y (goal line to goal line)."""
    width_m: float = 14.0
    """Goal-line length, along x."""
    penalty_area_width_m: float = 6.9
    """Penalty area extent along x (2.25 m beyond each post of a 2.4 m goal)."""
    penalty_area_depth_m: float = 2.25
    """Penalty area extent from the goal line into the field (along y)."""
    goal_area_width_m: float = 3.9
    """Goal area extent along x (0.75 m beyond each post)."""
    goal_area_depth_m: float = 0.75
    """Goal area extent from the goal line into the field."""
    centre_circle_radius_m: float = 2.0
    """Radius of the centre circle."""
    goal_width_m: float = 2.4
    """Inner width of a goal, between the posts (the Falcons' ``goalPostOffset``
    1.2 m on each side of the centre line)."""
    goal_depth_m: float = 0.6
    """Depth of a goal behind the goal line (where the net back stands)."""
    post_radius_m: float = 0.0625
    """Goal posts are modelled as discs of this radius (0.125 m posts)."""
    penalty_mark_distance_m: float = 3.0
    """Distance of the penalty mark from the goal line."""
    runoff_m: float = 1.5
    """Width of the run-off area between the field lines and the wall."""
    line_width_m: float = 0.125
    """Width of the painted lines (drawing only)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not v > 0:
                raise ConfigError(f"field geometry: {f.name} must be a positive number, got {v!r}")
        if self.goal_width_m >= self.width_m or self.penalty_area_width_m >= self.width_m:
            raise ConfigError("field geometry: goal and penalty area must be narrower than the field")
        if self.goal_area_width_m > self.penalty_area_width_m:
            raise ConfigError("field geometry: the goal area must fit in the penalty area")
        if self.penalty_area_depth_m * 2 >= self.length_m:
            raise ConfigError("field geometry: penalty areas overlap")

    # ------------------------------------------------------------------ derived numbers

    @property
    def half_length_m(self) -> float:
        """Half the length: the goal lines are at ``y = +-half_length_m``."""
        return self.length_m / 2

    @property
    def half_width_m(self) -> float:
        """Half the width: the touch lines are at ``x = +-half_width_m``."""
        return self.width_m / 2

    @property
    def wall_half_extents(self) -> Vec:
        """Half extents ``(x, y)`` of the rectangle bounded by the run-off wall."""
        return (self.half_width_m + self.runoff_m, self.half_length_m + self.runoff_m)

    def goal_centre(self, side: int) -> Vec:
        """Centre of the goal line on ``side`` (+1: the goal we attack, -1: ours)."""
        return (0.0, _side(side) * self.half_length_m)

    def post_centres(self, side: int) -> tuple[Vec, Vec]:
        """Centres of the two posts of the goal on ``side`` (left, right)."""
        y = _side(side) * self.half_length_m
        x = self.goal_width_m / 2 + self.post_radius_m
        return ((-x, y), (x, y))

    def penalty_area(self, side: int) -> Polygon:
        """The penalty area in front of the goal on ``side``."""
        return self._box(side, self.penalty_area_width_m, self.penalty_area_depth_m)

    def goal_area(self, side: int) -> Polygon:
        """The goal area in front of the goal on ``side``."""
        return self._box(side, self.goal_area_width_m, self.goal_area_depth_m)

    def goal_box(self, side: int) -> Polygon:
        """The inside of the goal on ``side``, behind the goal line."""
        s = _side(side)
        y0 = s * self.half_length_m
        return rect(-self.goal_width_m / 2, y0, self.goal_width_m / 2, y0 + s * self.goal_depth_m)

    def centre_circle(self) -> Disc:
        """The centre circle."""
        return Disc((0.0, 0.0), self.centre_circle_radius_m)

    def field_rect(self) -> Polygon:
        """The field inside its lines."""
        return rect(-self.half_width_m, -self.half_length_m, self.half_width_m, self.half_length_m)

    def half(self, side: int) -> Polygon:
        """Our half (``side=-1``, y <= 0) or theirs (``side=+1``)."""
        s = _side(side)
        return rect(-self.half_width_m, 0.0, self.half_width_m, s * self.half_length_m)

    def penalty_mark(self, side: int) -> Vec:
        """The penalty mark in front of the goal on ``side``."""
        s = _side(side)
        return (0.0, s * (self.half_length_m - self.penalty_mark_distance_m))

    def in_field(self, p: Vec, margin_m: float = 0.0) -> bool:
        """True if ``p`` is inside the field lines grown by ``margin_m``."""
        return (abs(p[0]) <= self.half_width_m + margin_m
                and abs(p[1]) <= self.half_length_m + margin_m)

    def to_dict(self) -> dict[str, float]:
        """All dimensions by field name (what a recording header stores)."""
        return {f.name: float(getattr(self, f.name)) for f in fields(self)}

    def _box(self, side: int, width: float, depth: float) -> Polygon:
        s = _side(side)
        y0 = s * self.half_length_m
        return rect(-width / 2, y0, width / 2, y0 - s * depth)

    # ------------------------------------------------------------------ construction

    @classmethod
    def from_constants(cls, consts: Mapping[str, float], *, base: FieldGeometry | None = None,
                       ) -> FieldGeometry:
        """Build a geometry from the vocabulary's constants (``FIELD_LENGTH``,
        ``FIELD_WIDTH``, ... see :data:`CONSTANT_NAMES`). ``FIELD_LENGTH`` and
        ``FIELD_WIDTH`` are required; the others default to ``base`` (the 22 x 14 m
        field's numbers). Unknown constants are ignored (a vocabulary defines many
        more than geometry); a constant with a non-numeric value is a
        :class:`~stp.errors.ConfigError`."""
        for req in ("FIELD_LENGTH", "FIELD_WIDTH"):
            if req not in consts:
                raise ConfigError(f"field constants: {req} is missing")
        values: dict[str, float] = {}
        for name, attr in CONSTANT_NAMES.items():
            if name not in consts:
                continue
            v = consts[name]
            if isinstance(v, bool):
                raise ConfigError(f"field constants: {name} must be a number, got {v!r}")
            try:
                fv = float(v)
            except (TypeError, ValueError):
                raise ConfigError(f"field constants: {name} must be a number, got {v!r}") from None
            if attr in values and values[attr] != fv:
                raise ConfigError(f"field constants: {name} = {fv} contradicts another name for {attr}")
            values[attr] = fv
        return replace(base if base is not None else cls(), **values)


    @staticmethod
    def vocabulary_constants(path: str | os.PathLike[str]) -> dict[str, float]:
        """The numeric constants a native vocabulary file (and what it imports)
        declares, evaluated exactly and returned as floats; constants that are not
        numbers (points) are left out. Compile errors raise
        :class:`~stp.errors.ConfigError` with the rendered diagnostics."""
        from stp.lang import ir
        from stp.lang.loader import compile_file

        res = compile_file(path, "stp")
        if not res.ok:
            raise ConfigError(f"{path}: the vocabulary does not compile:\n"
                              f"{res.render_diagnostics()}")
        decls = {n: d for n, d in res.vocabulary.items() if isinstance(d, ir.ConstDecl)}
        done: dict[str, Fraction | None] = {}

        def ev(e: object, depth: int = 0) -> Fraction | None:
            if depth > 100:
                return None
            if isinstance(e, ir.NumLit):
                return Fraction(e.value)
            if isinstance(e, ir.Neg):
                v = ev(e.operand, depth + 1)
                return None if v is None else -v
            if isinstance(e, ir.Name):
                if e.id not in done:
                    d = decls.get(e.id)
                    done[e.id] = None if d is None else ev(d.value, depth + 1)
                return done[e.id]
            if isinstance(e, ir.Arith):
                a, b = ev(e.left, depth + 1), ev(e.right, depth + 1)
                if a is None or b is None:
                    return None
                op = e.op
                if op is ir.ArithOp.ADD:
                    return a + b
                if op is ir.ArithOp.SUB:
                    return a - b
                if op is ir.ArithOp.MUL:
                    return a * b
                return None if b == 0 else a / b
            return None

        out: dict[str, float] = {}
        for name in decls:
            v = ev(ir.Name(name))
            if v is not None:
                out[name] = float(v)
        return out


CONSTANT_NAMES: dict[str, str] = {
    "FIELD_LENGTH": "length_m",
    "FIELD_WIDTH": "width_m",
    "PENALTY_AREA_WIDTH": "penalty_area_width_m",
    "PENALTY_AREA_LENGTH": "penalty_area_depth_m",
    "PENALTY_AREA_DEPTH": "penalty_area_depth_m",
    "GOAL_AREA_WIDTH": "goal_area_width_m",
    "GOAL_AREA_LENGTH": "goal_area_depth_m",
    "GOAL_AREA_DEPTH": "goal_area_depth_m",
    "CIRCLERADIUS": "centre_circle_radius_m",
    "CENTER_CIRCLE_RADIUS": "centre_circle_radius_m",
    "CENTRE_CIRCLE_RADIUS": "centre_circle_radius_m",
    "GOAL_WIDTH": "goal_width_m",
    "GOAL_DEPTH": "goal_depth_m",
    "GOAL_POST_RADIUS": "post_radius_m",
    "PENALTY_MARK_DISTANCE": "penalty_mark_distance_m",
    "RUNOFF": "runoff_m",
    "RUNOFF_WIDTH": "runoff_m",
    "FIELD_BORDER": "runoff_m",
    "LINE_WIDTH": "line_width_m",
}
"""Vocabulary constant name -> :class:`FieldGeometry` attribute. Several spellings
map to one attribute (the MSL rules and team code use both)."""


def _side(side: int) -> int:
    if side not in (1, -1):
        raise ValueError(f"side must be +1 (their goal) or -1 (our goal), got {side!r}")
    return side


MSL_22x14 = FieldGeometry()
"""The current MSL field: 22 x 14 m, a 2.4 m goal, areas 6.9 x 2.25 m and 3.9 x 0.75 m."""

MSL_18x12 = FieldGeometry(length_m=18.0, width_m=12.0, goal_width_m=2.0, penalty_area_width_m=6.5,
                          goal_area_width_m=3.5)
"""The smaller MSL field: 18 x 12 m, a 2 m goal, areas 6.5 x 2.25 m and 3.5 x 0.75 m (the
same offsets from the posts as on the large field)."""
