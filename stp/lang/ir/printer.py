"""The pretty printer: IR -> canonical native ``stp`` text.

For any valid IR module ``m`` (including modules of the legacy front ends),
``native.parse(print_module(m))`` equals ``m``. Spans are not printed; leading
comments of items are. ``stp fmt`` is this printer applied to a parsed file.

>>> from fractions import Fraction
>>> from stp.lang import ir
>>> print_expr(ir.Arith(ir.ArithOp.SUB, ir.Name("a"), ir.Arith(ir.ArithOp.SUB, ir.Name("b"),
...            ir.NumLit(Fraction(1, 3)))))
'a - (b - 0.(3))'
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from fractions import Fraction

from stp.lang import ir
from stp.lang.keywords import RESERVED_WORDS

__all__ = ["print_module", "print_item", "print_expr", "format_number", "quote", "LINE_WIDTH",
           "RESERVED_NAMES", "PrintError"]

LINE_WIDTH = 100
"""Blocks that fit on one line of this width are printed on one line."""

RESERVED_NAMES = RESERVED_WORDS
"""Words that cannot be names (keywords, see :mod:`stp.lang.keywords`)."""

_IDENT = re.compile(r"[A-Za-z_][A-Za-z_0-9]*\Z")
_DOTTED = re.compile(r"[A-Za-z_][A-Za-z_0-9]*(\.[A-Za-z_][A-Za-z_0-9]*)*\Z")
_TYPE_NAMES = frozenset({"bool", "int", "real", "point", "zone", "role", "robot", "symbol"})
_EVENT_NEEDS_KEYWORD = frozenset({"succeeded", "failed", "event"})


class PrintError(ValueError):
    """The IR holds something no native text can express (a name that is not an
    identifier, a comment with a line break): it is not a valid IR module."""


def _ident(name: str, what: str = "name") -> str:
    if not _IDENT.match(name):
        raise PrintError(f"{what} `{name}` is not an identifier")
    if name in RESERVED_NAMES and what != "attribute":
        raise PrintError(f"`{name}` is a keyword and cannot be a name")
    return name


def _expr_name(name: str) -> str:
    _ident(name)
    if name in RESERVED_NAMES:
        raise PrintError(f"`{name}` is a reserved word and cannot be a name")
    return name


def quote(text: str, q: str = '"') -> str:
    """``text`` as a quoted literal (string ``"..."`` or symbol ``'...'``)."""
    out = [q]
    for c in text:
        if c == "\\":
            out.append("\\\\")
        elif c == q:
            out.append("\\" + q)
        elif c == "\n":
            out.append("\\n")
        elif c == "\t":
            out.append("\\t")
        elif c == "\r":
            out.append("\\r")
        elif not c.isprintable():
            out.append(f"\\u{ord(c):04x}" if ord(c) <= 0xFFFF else f"\\U{ord(c):08x}")
        else:
            out.append(c)
    out.append(q)
    return "".join(out)


def format_number(value: Fraction) -> str:
    """An exact number literal: ``2``, ``-0.25``, and repeating decimals such as
    ``0.(3)`` for values that have no finite decimal form."""
    sign = "-" if value < 0 else ""
    value = abs(value)
    whole, rem = divmod(value.numerator, value.denominator)
    if rem == 0:
        return f"{sign}{whole}"
    den = value.denominator
    digits: list[str] = []
    seen: dict[int, int] = {}
    while rem and rem not in seen:
        seen[rem] = len(digits)
        q, rem = divmod(rem * 10, den)
        digits.append(str(q))
    if not rem:
        return f"{sign}{whole}." + "".join(digits)
    start = seen[rem]
    return f"{sign}{whole}." + "".join(digits[:start]) + "(" + "".join(digits[start:]) + ")"


# ---------------------------------------------------------------------------
# Expressions

_OR, _AND, _NOT, _CMP, _SUM, _PRODUCT, _UNARY, _ATOM = range(8)


def print_expr(e: ir.Expr) -> str:
    """An expression in native syntax, with the parentheses its structure needs."""
    return _expr(e, 0)


def _expr(e: ir.Expr, min_prec: int) -> str:
    text, prec = _expr_prec(e)
    return f"({text})" if prec < min_prec else text


def _expr_prec(e: ir.Expr) -> tuple[str, int]:
    if isinstance(e, ir.NumLit):
        return format_number(e.value), (_UNARY if e.value < 0 else _ATOM)
    if isinstance(e, ir.BoolLit):
        return ("true" if e.value else "false"), _ATOM
    if isinstance(e, ir.Symbol):
        return quote(e.text, "'"), _ATOM
    if isinstance(e, ir.Name):
        return _expr_name(e.id), _ATOM
    if isinstance(e, ir.Attr):
        inner = _expr(e.value, _ATOM)
        if isinstance(e.value, ir.NumLit) and not inner.startswith("("):
            inner = f"({inner})"
        return f"{inner}.{_ident(e.attr, 'attribute')}", _ATOM
    if isinstance(e, ir.Call):
        return f"{_expr_name(e.func)}({', '.join(_expr(a, 0) for a in e.args)})", _ATOM
    if isinstance(e, ir.PointLit):
        return f"{{{_expr(e.x, 0)}, {_expr(e.y, 0)}}}", _ATOM
    if isinstance(e, ir.Count):
        return (f"count({_ident(e.var)} in {e.collection.value}: {_expr(e.condition, 0)})", _ATOM)
    if isinstance(e, ir.Not):
        operand = e.operand
        inner = _expr(operand, _NOT) if isinstance(operand, ir.Not) else _expr(operand, _UNARY)
        return f"!{inner}", _NOT
    if isinstance(e, ir.BoolOp):
        if len(e.operands) < 2:
            raise PrintError("a boolean operation needs at least two operands")
        if e.op is ir.BoolOperator.AND:
            return " && ".join(_expr(o, _NOT) for o in e.operands), _AND
        return " || ".join(_expr(o, _AND) for o in e.operands), _OR
    if isinstance(e, ir.Compare):
        return f"{_expr(e.left, _SUM)} {e.op.value} {_expr(e.right, _SUM)}", _CMP
    if isinstance(e, ir.InZone):
        return f"{_expr(e.point, _SUM)} in {_expr(e.zone, _SUM)}", _CMP
    if isinstance(e, ir.Arith):
        prec = _SUM if e.op in (ir.ArithOp.ADD, ir.ArithOp.SUB) else _PRODUCT
        return f"{_expr(e.left, prec)} {e.op.value} {_expr(e.right, prec + 1)}", prec
    if isinstance(e, ir.Neg):
        operand = e.operand
        inner = _expr(operand, _UNARY)
        if isinstance(operand, ir.NumLit) and not inner.startswith("("):
            inner = f"({inner})"
        return f"-{inner}", _UNARY
    raise PrintError(f"not an expression: {e!r}")


def _wrapped(prefix: str, e: ir.Expr, indent: str, suffix: str = "") -> str:
    """``prefix + expr + suffix``; a boolean operation too long for one line is
    broken before its operators, continuation lines indented under ``indent``."""
    one = prefix + print_expr(e) + suffix
    if len(indent) + len(one) <= LINE_WIDTH or not isinstance(e, ir.BoolOp):
        return one
    if e.op is ir.BoolOperator.AND:
        parts = [_expr(o, _NOT) for o in e.operands]
    else:
        parts = [_expr(o, _AND) for o in e.operands]
    cont = "\n" + indent + "    " + e.op.value + " "
    return prefix + cont.join(parts) + suffix


def _wrapped_names(head: str, members: Sequence[str]) -> list[str]:
    one = f"{head} {_names(members)}"
    if len(one) <= LINE_WIDTH:
        return [one]
    lines, line = [f"{head} {{"], "  "
    for k, m in enumerate(members):
        word = _ident(m, "member") + ("," if k < len(members) - 1 else "")
        if len(line) + len(word) + 1 > LINE_WIDTH and line.strip():
            lines.append(line.rstrip())
            line = "  "
        line += word + " "
    lines.append(line.rstrip())
    lines.append("}")
    return lines


# ---------------------------------------------------------------------------
# Declarations


def _type(t: ir.Type | None) -> str:
    if t is None:
        return "symbol"
    if isinstance(t, ir.BoolType):
        return "bool"
    if isinstance(t, ir.IntType | ir.RealType):
        word = "int" if isinstance(t, ir.IntType) else "real"
        if t.lo is None and t.hi is None:
            return word
        lo = "" if t.lo is None else format_number(Fraction(t.lo))
        hi = "" if t.hi is None else format_number(Fraction(t.hi))
        return f"{word}[{lo}..{hi}]"
    if isinstance(t, ir.PointType):
        return "point"
    if isinstance(t, ir.ZoneType):
        return "zone"
    if isinstance(t, ir.RoleRefType):
        return "role"
    if isinstance(t, ir.RobotType):
        return "robot"
    if isinstance(t, ir.EnumType):
        if t.name in _TYPE_NAMES:
            raise PrintError(f"an enum cannot be named `{t.name}`")
        return _ident(t.name, "enum")
    raise PrintError(f"not a type: {t!r}")


def _params(params: Sequence[ir.Param], always: bool = False) -> str:
    if not params and not always:
        return ""
    parts = []
    for p in params:
        text = f"{_ident(p.name, 'parameter')}: {_type(p.type)}"
        if p.default is not None:
            text += f" = {print_expr(p.default)}"
        parts.append(text)
    return "(" + ", ".join(parts) + ")"


def _args(args: Sequence[ir.Arg]) -> str:
    return ", ".join(
        (f"{_ident(a.name, 'argument')}: {print_expr(a.value)}" if a.name is not None
         else print_expr(a.value)) for a in args)


def _tactic_call(c: ir.TacticCall) -> str:
    name = _ident(c.tactic, "tactic")
    return f"{name}({_args(c.args)})" if c.args else name


def _block(head: str, clauses: list[str], indent: str, one_line_max: int = 4) -> list[str]:
    """``head { a; b }`` on one line when short, else one clause per line."""
    if not clauses:
        return [f"{indent}{head} {{ }}"]
    one = f"{indent}{head} {{ {'; '.join(clauses)} }}"
    if len(clauses) <= one_line_max and len(one) <= LINE_WIDTH and all("\n" not in c for c in clauses):
        return [one]
    return [f"{indent}{head} {{", *(f"{indent}  {c}" for c in clauses), f"{indent}}}"]


def _names(members: Sequence[str]) -> str:
    if not members:
        return "{ }"
    return "{ " + ", ".join(_ident(m, "member") for m in members) + " }"


def _binding(b: str) -> str:
    return b if _DOTTED.match(b) else quote(b)


def _shape(s: ir.Shape) -> str:
    if isinstance(s, ir.RectShape):
        return f"rect({print_expr(s.corner1)}, {print_expr(s.corner2)})"
    if isinstance(s, ir.PolygonShape):
        if len(s.vertices) < 3:
            raise PrintError("a polygon needs at least three vertices")
        return "polygon(" + ", ".join(print_expr(v) for v in s.vertices) + ")"
    if isinstance(s, ir.RotatedRectShape):
        parts = (s.center, s.length, s.width, s.angle)
        return "rotrect(" + ", ".join(print_expr(p) for p in parts) + ")"
    if isinstance(s, ir.DiscShape):
        return f"disc({print_expr(s.center)}, {print_expr(s.radius)})"
    raise PrintError(f"not a shape: {s!r}")


def _roletype(d: ir.RoleTypeDecl) -> list[str]:
    clauses = []
    if d.tactics:
        clauses.append("tactics " + ", ".join(_tactic_call(c) for c in d.tactics))
    if d.default_target is not None:
        clauses.append(f"target {print_expr(d.default_target)}")
    if d.default_zone is not None:
        clauses.append(f"zone {print_expr(d.default_zone)}")
    return _block(f"roletype {_ident(d.name)}", clauses, "")


def _trigger(t: ir.Trigger) -> str:
    if isinstance(t, ir.OnSkill):
        return f"on {t.outcome.value}"
    if isinstance(t, ir.OnEvent):
        name = _ident(t.event, "event")
        head = f"on event {name}" if name in _EVENT_NEEDS_KEYWORD else f"on {name}"
        return head + (" to me" if t.to_me else "")
    if isinstance(t, ir.OnTimeout):
        return f"after {format_number(t.seconds)}"
    if isinstance(t, ir.WhenCond):
        return f"when {print_expr(t.condition)}"
    raise PrintError(f"not a trigger: {t!r}")


def _state(s: ir.TacticState) -> list[str]:
    head = (f"{s.terminal.value} " if s.terminal is not None else "") + f"state {_ident(s.name)}"
    clauses = [f"let {_ident(b.name)} = {print_expr(b.value)}" for b in s.bindings]
    for em in s.emits:
        arg = f"({print_expr(em.arg)})" if em.arg is not None else ""
        clauses.append(f"emit {_ident(em.event, 'event')}{arg}")
    if s.action is not None:
        clauses.append(f"do {_ident(s.action.skill, 'skill')}({_args(s.action.args)})")
    for tr in s.transitions:
        clauses.append(f"{_trigger(tr.trigger)} -> {_ident(tr.target, 'state')}")
    if not clauses:
        return ["  " + head]
    return _block(head, clauses, "  ", one_line_max=1)


def _tactic(t: ir.Tactic) -> list[str]:
    lines = [f"tactic {_ident(t.name)}{_params(t.params)} {{", f"  initial {_ident(t.initial, 'state')}"]
    for s in t.states:
        lines.extend(_state(s))
    lines.append("}")
    return lines


def _role(r: ir.Role) -> list[str]:
    head = f"role {r.index} {_ident(r.name, 'role')}"
    if r.role_type is not None:
        head += f": {_ident(r.role_type, 'role type')}"
    clauses = []
    if r.tactics:
        clauses.append("tactics " + ", ".join(_tactic_call(c) for c in r.tactics))
    if r.target is not None:
        clauses.append(f"target {print_expr(r.target)}")
    if r.zone is not None:
        clauses.append(f"zone {print_expr(r.zone)}")
    if r.pinned_robot is not None:
        clauses.append(f"pin {r.pinned_robot}")
    if not clauses:
        return ["  " + head]
    return _block(head, clauses, "  ")


def _play(p: ir.Play) -> list[str]:
    lines = [f"play {_ident(p.name)} {{",
             *_wrapped("  pre ", p.precondition, "  ").split("\n"),
             *_wrapped("  inv ", p.invariant, "  ").split("\n"),
             f"  robots {p.min_robots}..{p.max_robots}"]
    if p.timeout_s is not None:
        lines.append(f"  timeout {format_number(p.timeout_s)}")
    if p.weight != 1:
        lines.append(f"  weight {format_number(p.weight)}")
    for d in p.done:
        lines.extend(_wrapped(f"  done {d.outcome.value} when ", d.condition, "  ").split("\n"))
    for o in p.opponent_roles:
        lines.append(f"  orole {o.index} = {_ident(o.function, 'function')}")
    if p.fixed_roles:
        perms = " ".join("(" + " ".join(str(i) for i in perm) + ")" for perm in p.fixed_roles)
        lines.append(f"  fixedroles {perms}")
    for r in p.roles:
        lines.extend(_role(r))
    lines.append("}")
    return lines


def _playbook(b: ir.Playbook) -> list[str]:
    lines = [f"playbook {_ident(b.name)} {{", f"  select {b.selection.value}"]
    if b.default_play is not None:
        lines.append(f"  default {_ident(b.default_play, 'play')}")
    if b.coverage is not None:
        lines.extend(_wrapped("  coverage ", b.coverage, "  ").split("\n"))
    for ref in b.plays:
        w = f" weight {format_number(ref.weight)}" if ref.weight is not None else ""
        lines.append(f"  play {_ident(ref.play, 'play')}{w}")
    lines.append("}")
    return lines


def _team(t: ir.TeamDecl) -> list[str]:
    lines = ["team {", f"  own {t.own}"]
    err = f" sensed {format_number(t.opponent_error)}" if t.opponent_error is not None else ""
    lines.append(f"  opponents {t.opponents}{err}")
    for o in t.outside:
        lines.append(f"  outside robot {o.robot}: {_ident(o.tactic, 'tactic')}")
    lines.append("}")
    return lines


def _item_lines(item: ir.Item) -> list[str]:
    if isinstance(item, ir.Import):
        return [f"import {quote(item.path)}"]
    if isinstance(item, ir.ConstDecl):
        return [f"const {_ident(item.name)} = {print_expr(item.value)}"]
    if isinstance(item, ir.EnumDecl):
        return _wrapped_names(f"enum {_ident(item.name)}", item.members)
    if isinstance(item, ir.GameStatesDecl):
        return _wrapped_names("gamestates", item.members)
    if isinstance(item, ir.StateVarDecl):
        b = f" = {_binding(item.binding)}" if item.binding is not None else ""
        e = f" sensed {format_number(item.sensed_error)}" if item.sensed_error is not None else ""
        return [f"state {_ident(item.name)}: {_type(item.type)}{b}{e}"]
    if isinstance(item, ir.PointDecl):
        return [f"point {_ident(item.name)} = {print_expr(item.value)}"]
    if isinstance(item, ir.ZoneDecl):
        return [f"zone {_ident(item.name)} = {_shape(item.shape)}"]
    if isinstance(item, ir.PredicateDecl):
        text = f"pred {_ident(item.name)}{_params(item.params)}"
        hold = f" hold {format_number(item.hold_s)}" if item.hold_s is not None else ""
        if item.body is not None:
            text = _wrapped(text + " = ", item.body, "", hold)
        else:
            text += hold
        return text.split("\n")
    if isinstance(item, ir.ConstraintDecl):
        return _wrapped(f"constraint {_ident(item.name)}: ", item.expr, "").split("\n")
    if isinstance(item, ir.SkillDecl):
        out = ""
        if item.outcomes is not None:
            out = " outcomes " + (", ".join(o.value for o in item.outcomes) if item.outcomes
                                  else "none")
        return [f"skill {_ident(item.name)}{_params(item.params, always=True)}{out}"]
    if isinstance(item, ir.TeamDecl):
        return _team(item)
    if isinstance(item, ir.DecisionDecl):
        return [f"decision {_ident(item.name)}{_params(item.params, always=True)} -> {_type(item.returns)}"]
    if isinstance(item, ir.RoleTypeDecl):
        return _roletype(item)
    if isinstance(item, ir.SettingDecl):
        return [f"setting {_ident(item.name)} = {print_expr(item.value)}"]
    if isinstance(item, ir.Tactic):
        return _tactic(item)
    if isinstance(item, ir.Play):
        return _play(item)
    if isinstance(item, ir.Playbook):
        return _playbook(item)
    raise PrintError(f"not an item: {item!r}")


def _comment_lines(comments: Sequence[str]) -> list[str]:
    out = []
    for c in comments:
        if "\n" in c or "\r" in c or c != c.rstrip():
            raise PrintError(f"comment {c!r} has a line break or trailing blanks")
        out.append(f"# {c}" if c else "#")
    return out


def print_item(item: ir.Item) -> str:
    """One item (with its leading comments) in native syntax, without a final newline."""
    return "\n".join(_comment_lines(item.comments) + _item_lines(item))


def print_module(m: ir.Module, trailing_comments: Sequence[str] = (),
                 header_comments: Sequence[str] = ()) -> str:
    """The canonical native text of a module. Items keep their order and their
    leading comments; single-line items of one kind are grouped, blocks are set
    apart by blank lines. ``header_comments`` open the file (followed by a blank
    line), ``trailing_comments`` go after the last item."""
    out: list[str] = []
    if header_comments:
        out.extend(_comment_lines(header_comments))
    prev_kind: type | None = None
    prev_multi = False
    for item in m.items:
        lines = _comment_lines(item.comments)
        body = _item_lines(item)
        multi = len(body) > 1
        if out and (multi or prev_multi or type(item) is not prev_kind or lines):
            out.append("")
        out.extend(lines)
        out.extend(body)
        prev_kind, prev_multi = type(item), multi
    if trailing_comments:
        if out:
            out.append("")
        out.extend(_comment_lines(trailing_comments))
    return "\n".join(out) + "\n" if out else ""
