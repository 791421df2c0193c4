"""Reading cmd02 tactic parameters against their kinds, and converting the 2002
small-size coordinates (millimetres, x along the field) into the IR's metres
and MSL axes.

**Axes.** The 2002 frame has x along the field towards the opponent goal and y
across it (to the attacker's left); the IR has y towards the opponent goal and x
across (to the attacker's right). The mapping is the quarter turn

    2002 (x, y) mm  ->  IR (-y * MM, x * MM)

a rotation (determinant +1), not a reflection, so left stays left and angles
keep their sense: a 2002 direction ``a`` (radians from +x) becomes
``a + CMD02_ANGLE_OFFSET`` (a quarter turn). ``MM`` and ``CMD02_ANGLE_OFFSET``
are constants of the cmd02 vocabulary (``stp/lang/prelude/cmd02.stp``): with
``MM = 0.001`` the field keeps its real 2002 size in metres (2.8 x 2.3 m); a
larger ``MM`` scales the plays onto a bigger field. The front end never bakes
the scale into the numbers, it writes ``k * MM``.

**Coordinates** ``[{] [flags] x y [}]``. The flags are read as the release's
parser reads them: a side letter first (``A`` absolute, ``B`` ball side, ``S``
strong side, ``O`` ball side unless the ball is central, ``G`` the GUI side),
then an origin letter (``A`` absolute, ``B`` the ball), then ``d`` (recompute
every frame). The issue text lists the origin first; the combinations that only
make sense in that order (``AS``, ``AO``, ``BS``, ``BO``) are read that way. A
coordinate becomes ``BALL_POS + side_ball({x, y})`` and so on, wrapped in
``dynamic(...)`` when the ``d`` flag is set.

**Regions** ``{R c1 c2 w}`` (the segment c1-c2 widened by w on each side) become
``seg_region(c1, c2, w)``, and ``{C c r}`` becomes ``circle_region(c, r)``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from stp.diagnostics import Span
from stp.lang import ir
from stp.lang.frontends._legacy import fraction_of, number
from stp.lang.frontends._syntax import SyntaxProblem, Token, Tree, span_of

__all__ = ["ParamSpec", "TACTICS", "LENGTH_PREDICATES", "ParamReader", "length", "point"]

MM = "MM"
ANGLE_OFFSET = "CMD02_ANGLE_OFFSET"

_SIDES = {"A": None, "B": "side_ball", "S": "side_strong", "O": "side_ball_or_strong",
          "G": "side_gui"}


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """One parameter of a cmd02 tactic: ``kind`` is ``coord``, ``region``,
    ``length`` (millimetres), ``int``, ``number`` (no unit), ``word`` or ``dir``
    (an angle with flags)."""

    name: str
    kind: str
    optional: bool = False


def _p(name: str, kind: str, optional: bool = False) -> ParamSpec:
    return ParamSpec(name, kind, optional)


TACTICS: dict[str, tuple[ParamSpec, ...]] = {
    "active_def": (_p("target", "coord", True),),
    "block": (_p("dist_min", "length"), _p("dist_max", "length"), _p("prefside", "int")),
    "mark": (_p("opponent", "int"), _p("mode", "word", True)),
    "defend_line": (_p("p1", "coord"), _p("p2", "coord"), _p("dist_min", "length"),
                    _p("dist_max", "length")),
    "defend_lane": (_p("p1", "coord"), _p("p2", "coord")),
    "defend_point": (_p("center", "coord"), _p("dist_min", "length"), _p("dist_max", "length")),
    "shoot": (_p("mode", "word", True), _p("receiver", "int", True)),
    "dribble_to_shoot": (_p("region", "region"),),
    "spin_to_region": (_p("region", "region"),),
    "position_for_pass": (_p("region", "region"),),
    "position_for_start": (_p("position", "coord"), _p("facing", "dir", True)),
    "position_for_kick": (),
    "position_for_penalty": (),
    "position_for_loose_ball": (_p("region", "region"),),
    "stop": (),
    # further tactics of the 2002 release
    "goalie": (),
    "pass": (_p("receiver", "int"),),
    "receive_pass": (),
    "receive_deflection": (),
    "steal": (_p("target", "coord", True),),
    "clear": (),
    "charge_ball": (),
    "dribble_to_region": (_p("region", "region"),),
    "position_for_rebound": (_p("region", "region"),),
    "position_for_deflection": (_p("region", "region"),),
    "position": (_p("position", "coord"), _p("facing", "dir", True)),
    "dribble_to_position": (_p("position", "coord"), _p("facing", "dir", True)),
    "velocity": (_p("vx", "length"), _p("vy", "length"), _p("va", "number")),
    "success": (),
    "complete": (),
}
"""The parameter kinds of every cmd02 tactic, as ``cmd02.stp`` declares them."""

LENGTH_PREDICATES = frozenset({"ball_x_gt", "ball_x_lt", "ball_absy_gt", "ball_absy_lt"})
"""Predicates whose argument is a length in millimetres (converted like coordinates)."""


def length(value: Fraction, span: Span | None = None) -> ir.Expr:
    """A 2002 length in millimetres as an IR expression in metres (``k * MM``)."""
    if value == 0:
        return ir.NumLit(Fraction(0), span=span)
    return ir.Arith(ir.ArithOp.MUL, number(value, span), ir.Name(MM, span=span), span=span)


def point(x_mm: Fraction, y_mm: Fraction, span: Span | None = None) -> ir.PointLit:
    """A 2002 point (x along the field, y across) as an IR point in MSL axes."""
    return ir.PointLit(length(-y_mm, span), length(x_mm, span), span=span)


_FLAGS = re.compile(r"^(?:([ABSOG])?([AB])?|([AB])([SO]))(d)?$")
_GLUED = re.compile(r"^([ABSOGd]{0,3}?)([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)$")


def _flags(word: str) -> tuple[str | None, bool, bool] | None:
    """``(side function, ball origin, dynamic)`` of a flag word, or ``None``."""
    m = _FLAGS.match(word)
    if m is None or not word:
        return None
    side, origin, origin_first, side_second, dyn = m.groups()
    if origin_first is not None:
        side, origin = side_second, origin_first
    return _SIDES.get(side or "A"), origin == "B", dyn == "d"


Element = Token | Tree


class ParamReader:
    """Reads a tactic line's parameter elements (words, numbers, ``{...}`` groups)
    one kind at a time; raises :class:`SyntaxProblem` (code ``E033``) with the
    span of the offending element."""

    def __init__(self, elements: Sequence[Element], path: str, where: Span | None) -> None:
        self.path = path
        self.where = where
        self.items = self._split(elements)
        self.pos = 0

    def _split(self, elements: Sequence[Element]) -> list[Element]:
        out: list[Element] = []
        for el in elements:
            if isinstance(el, Token) and el.type == "COMMA":
                continue
            if isinstance(el, Token) and el.type == "WORD":
                m = _GLUED.match(str(el))
                if m and m.group(1) and _flags(m.group(1)) is not None:
                    out.append(Token("WORD", m.group(1), line=el.line, column=el.column,
                                     end_line=el.end_line, end_column=el.end_column))
                    out.append(Token("NUMBER", m.group(2), line=el.line, column=el.column,
                                     end_line=el.end_line, end_column=el.end_column))
                    continue
            out.append(el)
        return out

    # -- stream helpers
    def done(self) -> bool:
        """No element left."""
        return self.pos >= len(self.items)

    def peek(self) -> Element | None:
        """The next element, if any."""
        return self.items[self.pos] if self.pos < len(self.items) else None

    def span(self, el: Element | None = None) -> Span | None:
        """The span of ``el`` (default: the next element, else the whole line)."""
        el = self.peek() if el is None else el
        return span_of(el, self.path) if el is not None else self.where

    def fail(self, message: str, el: Element | None = None, *notes: str) -> SyntaxProblem:
        """A problem at ``el`` (default: the next element)."""
        return SyntaxProblem(message, self.span(el), "E033", tuple(notes))

    def _describe(self, el: Element | None) -> str:
        if el is None:
            return "end of line"
        if isinstance(el, Tree):
            return "a `{...}` group"
        return f"`{el}`"

    def take_number(self, what: str) -> tuple[Fraction, Span | None]:
        """The next element as a number."""
        el = self.peek()
        if not (isinstance(el, Token) and el.type == "NUMBER"):
            raise self.fail(f"expected {what}, found {self._describe(el)}")
        self.pos += 1
        sp = span_of(el, self.path)
        return fraction_of(str(el), sp), sp

    # -- kinds
    def read(self, spec: ParamSpec) -> ir.Expr:
        """The next parameter of kind ``spec.kind`` as an IR expression."""
        kind = spec.kind
        if kind == "coord":
            return self.coord()
        if kind == "region":
            return self.region()
        if kind == "dir":
            return self.direction()
        if kind == "word":
            el = self.peek()
            if not (isinstance(el, Token) and el.type == "WORD"):
                raise self.fail(f"expected a word for `{spec.name}`, found {self._describe(el)}")
            self.pos += 1
            return ir.Symbol(str(el), span=span_of(el, self.path))
        value, sp = self.take_number(f"a number for `{spec.name}`")
        if kind == "length":
            return length(value, sp)
        if kind == "int" and value.denominator != 1:
            raise self.fail(f"`{spec.name}` must be a whole number, found {value}",
                            self.items[self.pos - 1])
        return number(value, sp)

    def coord(self) -> ir.Expr:
        """A coordinate ``[{] [flags] x y [}]``."""
        el = self.peek()
        if isinstance(el, Tree):
            self.pos += 1
            inner = ParamReader(el.children, self.path, span_of(el, self.path))
            expr = inner.coord()
            if not inner.done():
                raise inner.fail(f"unexpected {inner._describe(inner.peek())} in a coordinate",
                                 None, "help: a coordinate is `{[flags] x y}`")
            return expr
        start = self.span()
        flags: tuple[str | None, bool, bool] = (None, False, False)
        if isinstance(el, Token) and el.type == "WORD":
            parsed = _flags(str(el))
            if parsed is None:
                raise self.fail(
                    f"expected a coordinate `[flags] x y`, found `{el}`", el,
                    "help: flags are a side letter (A, B, S, O), an origin letter (A, B) "
                    "and `d`, written together, e.g. `BBd`")
            flags = parsed
            self.pos += 1
        x, _ = self.take_number("the x coordinate (mm)")
        y, end = self.take_number("the y coordinate (mm)")
        sp = _join(start, end)
        return _apply_flags(point(x, y, sp), flags, sp)

    def region(self) -> ir.Expr:
        """A region ``{R coord coord width}`` or ``{C coord radius}``."""
        el = self.peek()
        if isinstance(el, Tree):
            self.pos += 1
            inner = ParamReader(el.children, self.path, span_of(el, self.path))
            expr = inner.region()
            if not inner.done():
                raise inner.fail(f"unexpected {inner._describe(inner.peek())} in a region")
            return expr
        start = self.span()
        if not (isinstance(el, Token) and el.type == "WORD" and str(el)[:1] in ("R", "C")):
            raise self.fail(f"expected a region `{{R c1 c2 width}}` or `{{C c radius}}`, "
                            f"found {self._describe(el)}")
        shape, rest = str(el)[0], str(el)[1:]
        self.pos += 1
        if rest:  # flags of the first coordinate written against the letter (`RB`)
            self.items.insert(self.pos, Token("WORD", rest, line=el.line, column=(el.column or 0) + 1,
                                              end_line=el.end_line, end_column=el.end_column))
        if shape == "R":
            p1 = self.coord()
            p2 = self.coord()
            w, end = self.take_number("the region's width (mm)")
            return ir.Call("seg_region", (p1, p2, length(w, end)), span=_join(start, end))
        c = self.coord()
        r, end = self.take_number("the circle's radius (mm)")
        return ir.Call("circle_region", (c, length(r, end)), span=_join(start, end))

    def direction(self) -> ir.Expr:
        """A facing ``[flags] angle`` (radians in the 2002 frame)."""
        el = self.peek()
        start = self.span()
        flags: tuple[str | None, bool, bool] = (None, False, False)
        if isinstance(el, Token) and el.type == "WORD":
            parsed = _flags(str(el))
            if parsed is None:
                raise self.fail(f"expected a direction `[flags] angle`, found `{el}`")
            flags = parsed
            self.pos += 1
        a, end = self.take_number("an angle (radians)")
        sp = _join(start, end)
        offset = ir.Name(ANGLE_OFFSET, span=sp)
        angle: ir.Expr = offset if a == 0 else ir.Arith(ir.ArithOp.ADD, number(a, sp), offset,
                                                         span=sp)
        side, _ball_origin, dyn = flags  # a ball origin means nothing for a direction
        if side is not None:
            angle = ir.Call(side + "_angle", (angle,), span=sp)
        if dyn:
            angle = ir.Call("dynamic_angle", (angle,), span=sp)
        return angle

    def generic(self) -> ir.Expr:
        """A parameter of an unknown tactic: a number (unconverted), a word, or a
        group read as a region or a coordinate."""
        el = self.peek()
        if isinstance(el, Tree):
            first = el.children[0] if el.children else None
            if isinstance(first, Token) and first.type == "WORD" and str(first)[:1] in "RC" \
                    and _flags(str(first)) is None:
                return self.region()
            return self.coord()
        assert el is not None
        self.pos += 1
        sp = span_of(el, self.path)
        if el.type == "NUMBER":
            return number(fraction_of(str(el), sp), sp)
        return ir.Symbol(str(el), span=sp)


def _apply_flags(p: ir.Expr, flags: tuple[str | None, bool, bool], sp: Span | None) -> ir.Expr:
    side, ball_origin, dyn = flags
    expr = p
    if side is not None:
        expr = ir.Call(side, (expr,), span=sp)
    if ball_origin:
        expr = ir.Arith(ir.ArithOp.ADD, ir.Name("BALL_POS", span=sp), expr, span=sp)
    if dyn:
        expr = ir.Call("dynamic", (expr,), span=sp)
    return expr


def _join(a: Span | None, b: Span | None) -> Span | None:
    if a is None or b is None:
        return a or b
    return Span(a.file, a.line, a.column, b.end_line, b.end_column)
