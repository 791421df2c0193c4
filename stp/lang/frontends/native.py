"""The native ``stp`` front end: text -> :class:`stp.lang.ir.Module`.

Only syntax: names stay unresolved (the type checker resolves them). Numbers
become exact :class:`~fractions.Fraction` values from the literal's decimal text.
The language is described in ``docs/language.md``; the grammar is
``stp/lang/frontends/grammars/stp.lark``.

>>> m, diags = parse("const CIRCLERADIUS = 2", "x.stp")
>>> m.items[0].name, m.items[0].value.value, diags
('CIRCLERADIUS', Fraction(2, 1), [])
"""

from __future__ import annotations

import re
from collections.abc import Callable
from fractions import Fraction
from typing import Any

from stp.diagnostics import Diagnostic, Span
from stp.lang import ir
from stp.lang.frontends._syntax import (
    CODE_TOO_DEEP,
    SyntaxProblem,
    Token,
    Tree,
    parse_text,
    span_of,
)
from stp.lang.keywords import RESERVED_WORDS

__all__ = ["parse", "parse_expr", "WORDS", "GROUPS", "parse_number", "unescape", "SHAPES",
           "TYPE_NAMES", "leading_comments", "file_comments", "MAX_EXPR_DEPTH",
           "MAX_NUMBER_DIGITS", "NumberTooLarge"]

WORDS = {
    "TERMINAL": "`success` or `failure`",
    "CMPOP": "a comparison (`<`, `<=`, `==`...)",
    "ADDOP": "`+` or `-`",
    "MULOP": "`*` or `/`",
    "MINUS": "`-`",
}
"""Terminal names of the native grammar in words, for syntax errors."""

_EXPR_START = frozenset({"NAME", "NUMBER", "SYMBOL", "LPAR", "MINUS", "BANG", "TRUE", "FALSE",
                         "COUNT", "LBRACE"})
_BINOP = frozenset({"CMPOP", "ADDOP", "MULOP", "IN", "DOT", "__ANON_2", "__ANON_3"})
_ITEM_START = frozenset({"IMPORT", "CONST", "ENUM", "GAMESTATES", "STATE", "POINT", "ZONE", "PRED",
                         "CONSTRAINT", "SKILL", "DECISION", "ROLETYPE", "SETTING", "TACTIC", "PLAY",
                         "PLAYBOOK"})
GROUPS = (
    ("an expression", frozenset({"NAME", "NUMBER", "LPAR"}), _EXPR_START),
    ("a number", frozenset({"NUMBER", "MINUS"}), frozenset({"NUMBER", "MINUS"})),
    ("a play clause (`pre`, `inv`, `robots`, `role`...)", frozenset({"PRE", "INV", "ROBOTS"}),
     frozenset({"PRE", "INV", "ROBOTS", "TIMEOUT", "WEIGHT", "DONE", "OROLE", "FIXEDROLES", "ROLE",
                "SEMICOLON"})),
    ("a state clause (`do`, `on`, `after`, `when`, `let`, `emit`)", frozenset({"DO", "ON", "LET"}),
     frozenset({"DO", "ON", "AFTER", "WHEN", "LET", "EMIT", "SEMICOLON"})),
    ("a role clause (`tactics`, `target`, `zone`, `pin`)", frozenset({"TACTICS", "TARGET", "PIN"}),
     frozenset({"TACTICS", "TARGET", "ZONE", "PIN", "SEMICOLON"})),
    ("a playbook clause (`select`, `default`, `coverage`, `play`)",
     frozenset({"SELECT", "DEFAULT", "COVERAGE"}),
     frozenset({"SELECT", "DEFAULT", "COVERAGE", "PLAY", "SEMICOLON"})),
    ("a tactic clause (`initial`, `state`, `success state`...)", frozenset({"INITIAL", "STATE"}),
     frozenset({"INITIAL", "STATE", "TERMINAL", "SEMICOLON"})),
    ("a declaration (`play`, `tactic`, `pred`, `const`, `import`...)",
     frozenset({"IMPORT", "PLAY", "TACTIC"}), _ITEM_START),
    ("an operator", frozenset({"CMPOP", "ADDOP", "MULOP"}), _BINOP),
)
"""Groups of terminals described by one word in syntax errors."""

MAX_EXPR_DEPTH = 200
"""Expressions nested deeper than this are refused (``E013``): every later pass
walks expressions recursively."""

SHAPES = {"rect": 2, "polygon": -1, "rotrect": 4, "disc": 2}
"""Zone shape constructors and their argument counts (-1: three or more)."""

TYPE_NAMES = ("bool", "int", "real", "point", "zone", "role", "robot", "symbol")
"""Built-in type names; any other type name refers to an enum."""

_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", "\\": "\\", "'": "'", '"': '"'}


_OUTCOME_ORDER = (ir.SkillOutcome.SUCCEEDED, ir.SkillOutcome.FAILED)
_OUTCOME_WORDS = frozenset({"succeeded", "failed", "none"})


def unescape(quoted: str) -> str:
    """The text of a quoted string or symbol literal (``\\n``, ``\\t``, ``\\r``,
    ``\\\\``, quote escapes, ``\\uXXXX``, ``\\UXXXXXXXX``)."""
    body = quoted[1:-1]
    if "\\" not in body:
        return body
    out: list[str] = []
    i = 0
    while i < len(body):
        c = body[i]
        if c == "\\" and i + 1 < len(body):
            nxt = body[i + 1]
            width = 4 if nxt == "u" else 8 if nxt == "U" else 0
            digits = body[i + 2:i + 2 + width]
            if width and re.fullmatch(r"[0-9a-fA-F]+", digits) and len(digits) == width \
                    and int(digits, 16) <= 0x10FFFF:
                out.append(chr(int(digits, 16)))
                i += 2 + width
                continue
            out.append(_ESCAPES.get(nxt, nxt))
            i += 2
            continue
        out.append(c)
        i += 1
    return "".join(out)


MAX_NUMBER_DIGITS = 400
"""Number literals with more digits, or an exponent beyond +-MAX_NUMBER_DIGITS, are
refused (``E124``): nothing on a field needs them and exact arithmetic on them is slow."""


class NumberTooLarge(ValueError):
    """A number literal beyond :data:`MAX_NUMBER_DIGITS`."""


def parse_number(text: str) -> Fraction:
    """The exact value of a number literal: ``12``, ``0.5``, ``1e-3``, or a repeating
    decimal ``0.1(6)`` (= 1/6). Raises :class:`NumberTooLarge` for literals with
    more than :data:`MAX_NUMBER_DIGITS` digits or such an exponent."""
    if text.isdigit() and len(text) <= MAX_NUMBER_DIGITS:
        return Fraction(int(text))
    mantissa, _, exponent = text.lower().partition("e")
    # the exponent's digits without sign and leading zeros (int() of thousands of digits raises)
    digits = exponent.lstrip("+-").lstrip("0")
    if len(mantissa) > MAX_NUMBER_DIGITS + 4 or len(digits) > 3 or (
            digits and int(digits) > MAX_NUMBER_DIGITS):
        shown = text if len(text) <= 40 else text[:37] + "..."
        raise NumberTooLarge(f"the number `{shown}` is too large to handle exactly")
    m = re.fullmatch(r"(\d+)\.(\d*)\((\d+)\)", text)
    if m is None:
        if len(exponent) > 8 and exponent.lstrip("+-").isdigit():  # leading zeros: drop them
            sign = "-" if exponent.startswith("-") else ""
            return Fraction(f"{mantissa}e{sign}{digits or '0'}")
        return Fraction(text)
    whole, fixed, period = m.groups()
    value = Fraction(int(whole)) + (Fraction(int(fixed), 10 ** len(fixed)) if fixed else 0)
    repeat = Fraction(int(period), 10 ** len(period) - 1) / 10 ** len(fixed)
    return value + repeat


class _Builder:
    """Turns the lark tree of one file into IR nodes."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.depth = 0

    def span(self, node: Tree | Token) -> Span | None:
        return span_of(node, self.file)

    def problem(self, message: str, node: Tree | Token | None, *notes: str) -> SyntaxProblem:
        return SyntaxProblem(message, self.span(node) if node is not None else None, notes=notes)

    # ---------------------------------------------------------------- helpers

    @staticmethod
    def trees(node: Tree, data: str | None = None) -> list[Tree]:
        return [c for c in node.children if isinstance(c, Tree) and (data is None or c.data == data)]

    @staticmethod
    def tokens(node: Tree, kind: str | None = None) -> list[Token]:
        return [c for c in node.children if isinstance(c, Token) and (kind is None or c.type == kind)]

    def number(self, token: Token) -> Fraction:
        try:
            return parse_number(str(token))
        except NumberTooLarge as exc:
            raise SyntaxProblem(str(exc), self.span(token), code="E124",
                                notes=(f"note: at most {MAX_NUMBER_DIGITS} digits and an exponent "
                                       f"of at most {MAX_NUMBER_DIGITS}",)) from None

    def signed(self, node: Tree) -> Fraction:
        toks = self.tokens(node)
        value = self.number(toks[-1])
        return -value if toks[0].type == "MINUS" else value

    def integer(self, node: Tree, what: str) -> int:
        value = self.signed(node)
        if value.denominator != 1:
            raise self.problem(f"{what} must be a whole number, found `{value}`", node)
        return int(value)

    # ---------------------------------------------------------------- module

    def module(self, tree: Tree) -> tuple[ir.Item, ...]:
        items: list[ir.Item] = []
        for child in tree.children:
            assert isinstance(child, Tree)
            items.append(self.item(child))
        return tuple(items)

    def item(self, t: Tree) -> ir.Item:
        method: Callable[[Tree], ir.Item] = getattr(self, "i_" + str(t.data))
        return method(t)

    def i_import_(self, t: Tree) -> ir.Item:
        return ir.Import(unescape(str(t.children[0])), span=self.span(t))

    def i_const_decl(self, t: Tree) -> ir.Item:
        name, value = t.children
        return ir.ConstDecl(str(name), self.expr(value), span=self.span(t))

    def names(self, t: Tree) -> tuple[str, ...]:
        lists = self.trees(t, "name_list")
        return tuple(str(n) for n in lists[0].children) if lists else ()

    def i_enum_decl(self, t: Tree) -> ir.Item:
        return ir.EnumDecl(str(t.children[0]), self.names(t), span=self.span(t))

    def i_gamestates_decl(self, t: Tree) -> ir.Item:
        return ir.GameStatesDecl(self.names(t), span=self.span(t))

    def i_statevar_decl(self, t: Tree) -> ir.Item:
        binding: str | None = None
        for b in self.trees(t, "binding"):
            inner = b.children[0]
            if isinstance(inner, Token):
                binding = unescape(str(inner))
            else:
                binding = ".".join(str(x) for x in inner.children)
        typ = self.type_(self.trees(t, "type")[0])
        if typ is None:
            raise self.problem("a state variable cannot have type `symbol`", t)
        sensed = self.sensed(t)
        return ir.StateVarDecl(str(t.children[0]), typ, binding, sensed, span=self.span(t))

    def sensed(self, t: Tree) -> Fraction | None:
        found = self.trees(t, "sensed")
        if not found:
            return None
        value = self.signed(found[0].children[0])
        if value < 0:
            raise self.problem(f"a sensing error must not be negative, found `{value}`", found[0])
        return value

    def i_point_decl(self, t: Tree) -> ir.Item:
        name, value = t.children
        return ir.PointDecl(str(name), self.expr(value), span=self.span(t))

    def i_zone_decl(self, t: Tree) -> ir.Item:
        name, shape = t.children
        assert isinstance(shape, Tree)
        return ir.ZoneDecl(str(name), self.shape(shape), span=self.span(t))

    def shape(self, t: Tree) -> ir.Shape:
        kind = str(t.children[0])
        lists = self.trees(t, "expr_list")
        args = [self.expr(a) for a in lists[0].children] if lists else []
        sp = self.span(t)
        if kind not in SHAPES:
            raise self.problem(f"unknown zone shape `{kind}`", t.children[0],
                               "help: a zone is rect(c1, c2), polygon(p1, p2, p3, ...), "
                               "rotrect(centre, length, width, angle) or disc(centre, radius)")
        want = SHAPES[kind]
        if (want >= 0 and len(args) != want) or (want < 0 and len(args) < 3):
            need = f"{want}" if want >= 0 else "at least 3"
            raise self.problem(f"`{kind}` takes {need} arguments, found {len(args)}", t)
        if kind == "rect":
            return ir.RectShape(args[0], args[1], span=sp)
        if kind == "polygon":
            return ir.PolygonShape(tuple(args), span=sp)
        if kind == "rotrect":
            return ir.RotatedRectShape(args[0], args[1], args[2], args[3], span=sp)
        return ir.DiscShape(args[0], args[1], span=sp)

    def i_pred_decl(self, t: Tree) -> ir.Item:
        name = str(t.children[0])
        params: tuple[ir.Param, ...] = ()
        body: ir.Expr | None = None
        hold: Fraction | None = None
        for c in t.children[1:]:
            if isinstance(c, Tree) and c.data == "params":
                params = self.params(c)
            elif isinstance(c, Tree) and c.data == "hold":
                hold = self.signed(c.children[0])
            else:
                body = self.expr(c)
        return ir.PredicateDecl(name, params, body, hold, span=self.span(t))

    def i_constraint_decl(self, t: Tree) -> ir.Item:
        name, value = t.children
        return ir.ConstraintDecl(str(name), self.expr(value), span=self.span(t))

    def opt_params(self, t: Tree) -> tuple[ir.Param, ...]:
        ps = self.trees(t, "params")
        return self.params(ps[0]) if ps else ()

    def i_skill_decl(self, t: Tree) -> ir.Item:
        outcomes: tuple[ir.SkillOutcome, ...] | None = None
        for o in self.trees(t, "outcomes"):
            words = [str(w) for w in o.children]
            if words == ["none"]:
                outcomes = ()
                continue
            found: list[ir.SkillOutcome] = []
            for w, tok in zip(words, o.children, strict=True):
                if w not in _OUTCOME_WORDS or w == "none":
                    raise self.problem(
                        f"unknown skill outcome `{w}`", tok,
                        "help: a skill's outcomes are `succeeded`, `failed`, both "
                        "(`outcomes succeeded, failed`) or `none` (it runs until pre-empted)")
                outcome = ir.SkillOutcome(w)
                if outcome in found:
                    raise self.problem(f"skill outcome `{w}` given twice", tok)
                found.append(outcome)
            outcomes = tuple(sorted(found, key=_OUTCOME_ORDER.index))
        return ir.SkillDecl(str(t.children[0]), self.opt_params(t), outcomes, span=self.span(t))

    def i_team_decl(self, t: Tree) -> ir.Item:
        own: int | None = None
        opponents: int | None = None
        error: Fraction | None = None
        outside: list[ir.OutsideRobot] = []
        for c in self.trees(t):
            kind = str(c.data)
            if kind == "team_own":
                if own is not None:
                    raise self.problem("`own` given twice", c)
                own = self.integer(c.children[0], "a team size")
            elif kind == "team_opponents":
                if opponents is not None:
                    raise self.problem("`opponents` given twice", c)
                opponents = self.integer(c.children[0], "a team size")
                error = self.sensed(c)
            elif kind == "team_outside":
                robot = self.integer(c.children[0], "a robot id")
                outside.append(ir.OutsideRobot(robot, str(c.children[1]), span=self.span(c)))
        if own is None or opponents is None:
            missing = "own" if own is None else "opponents"
            raise self.problem(f"a team declaration needs `{missing} N`", t,
                               "help: for example `team { own 5; opponents 5 }`")
        return ir.TeamDecl(own, opponents, error, tuple(outside), span=self.span(t))

    def i_decision_decl(self, t: Tree) -> ir.Item:
        typ = self.type_(self.trees(t, "type")[0])
        if typ is None:
            raise self.problem("a decision function cannot return `symbol`", t)
        return ir.DecisionDecl(str(t.children[0]), self.opt_params(t), typ, span=self.span(t))

    def i_setting_decl(self, t: Tree) -> ir.Item:
        name, value = t.children
        return ir.SettingDecl(str(name), self.expr(value), span=self.span(t))

    def i_roletype_decl(self, t: Tree) -> ir.Item:
        tactics: tuple[ir.TacticCall, ...] = ()
        target: ir.Expr | None = None
        zone: ir.Expr | None = None
        seen: set[str] = set()
        for c in self.trees(t):
            kind = str(c.data)
            if kind == "sep":
                continue
            self.once(kind, seen, c)
            if kind == "tactics_clause":
                tactics = self.tactic_calls(c)
            elif kind == "target_clause":
                target = self.expr(c.children[0])
            elif kind == "zone_clause":
                zone = self.expr(c.children[0])
        return ir.RoleTypeDecl(str(t.children[0]), tactics, target, zone, span=self.span(t))

    def once(self, kind: str, seen: set[str], node: Tree) -> None:
        if kind in seen:
            word = kind.removesuffix("_clause")
            raise self.problem(f"`{word}` given twice", node)
        seen.add(kind)

    def params(self, t: Tree) -> tuple[ir.Param, ...]:
        out = []
        for p in self.trees(t, "param"):
            name = str(p.children[0])
            typ = self.type_(p.children[1])
            default = self.expr(p.children[2]) if len(p.children) > 2 else None
            out.append(ir.Param(name, typ, default, span=self.span(p)))
        return tuple(out)

    def type_(self, t: Tree) -> ir.Type | None:
        name = str(t.children[0])
        sp = self.span(t)
        bounds = self.trees(t, "bounds")
        lo: Fraction | None = None
        hi: Fraction | None = None
        if bounds:
            b = bounds[0]
            for part in self.trees(b):
                value = self.signed(part.children[0])
                if part.data == "lo":
                    lo = value
                else:
                    hi = value
            if name not in ("int", "real"):
                raise self.problem(f"only `int` and `real` take bounds, not `{name}`", b)
        if name == "bool":
            return ir.BoolType(span=sp)
        if name == "int":
            for v in (lo, hi):
                if v is not None and v.denominator != 1:
                    raise self.problem(f"an `int` bound must be a whole number, found `{v}`", t)
            return ir.IntType(None if lo is None else int(lo), None if hi is None else int(hi), span=sp)
        if name == "real":
            return ir.RealType(lo, hi, span=sp)
        if name == "point":
            return ir.PointType(span=sp)
        if name == "zone":
            return ir.ZoneType(span=sp)
        if name == "role":
            return ir.RoleRefType(span=sp)
        if name == "robot":
            return ir.RobotType(span=sp)
        if name == "symbol":
            return None
        return ir.EnumType(name, span=sp)

    # ---------------------------------------------------------------- tactics

    def i_tactic(self, t: Tree) -> ir.Item:
        name = str(t.children[0])
        params = self.opt_params(t)
        initial: str | None = None
        states: list[ir.TacticState] = []
        initial_span: Span | None = None
        for c in self.trees(t):
            if c.data == "initial_clause":
                if initial is not None:
                    raise self.problem("`initial` given twice", c)
                initial = str(c.children[0])
                initial_span = self.span(c)
            elif c.data == "tactic_state":
                states.append(self.tactic_state(c))
        if initial is None:
            if not states:
                raise self.problem(f"tactic `{name}` has no states", t)
            initial = states[0].name
        return ir.Tactic(name, params, initial, tuple(states), span=self.span(t),
                         initial_span=initial_span)

    def tactic_state(self, t: Tree) -> ir.TacticState:
        terminal: ir.TerminalKind | None = None
        name = ""
        bindings: list[ir.Binding] = []
        emits: list[ir.Emit] = []
        action: ir.SkillCall | None = None
        transitions: list[ir.Transition] = []
        for c in t.children:
            if isinstance(c, Token):
                name = str(c)
            elif c.data == "terminal":
                terminal = ir.TerminalKind(str(c.children[0]))
            elif c.data == "state_body":
                for clause in self.trees(c):
                    kind = clause.data
                    if kind == "let_clause":
                        bname, value = clause.children
                        bindings.append(ir.Binding(str(bname), self.expr(value), span=self.span(clause)))
                    elif kind == "emit_clause":
                        arg = self.expr(clause.children[1]) if len(clause.children) > 1 else None
                        emits.append(ir.Emit(str(clause.children[0]), arg, span=self.span(clause)))
                    elif kind == "do_clause":
                        if action is not None:
                            raise self.problem(
                                f"state `{name}` has two actions; a state runs one skill", clause)
                        lists = self.trees(clause, "arg_list")
                        args = self.args(lists[0]) if lists else ()
                        action = ir.SkillCall(str(clause.children[0]), args, span=self.span(clause))
                    elif kind == "transition":
                        trig, target = clause.children
                        transitions.append(ir.Transition(self.trigger(trig), str(target),
                                                         span=self.span(clause)))
        return ir.TacticState(name, tuple(bindings), tuple(emits), action, tuple(transitions),
                              terminal, span=self.span(t))

    def trigger(self, t: Tree) -> ir.Trigger:
        sp = self.span(t)
        kind = t.data
        if kind == "after_trigger":
            return ir.OnTimeout(self.signed(t.children[0]), span=sp)
        if kind == "when_trigger":
            return ir.WhenCond(self.expr(t.children[0]), span=sp)
        name = str(t.children[0])
        to_me = len(t.children) > 1
        if kind == "on_trigger" and name in ("succeeded", "failed"):
            if to_me:
                raise self.problem(f"`on {name}` is the skill's outcome and takes no `to me`", t,
                                   f"help: for an event named `{name}` write `on event {name} to me`")
            return ir.OnSkill(ir.SkillOutcome(name), span=sp)
        return ir.OnEvent(name, to_me, span=sp)

    def args(self, t: Tree) -> tuple[ir.Arg, ...]:
        out = []
        for a in self.trees(t):
            if a.data == "named_arg":
                out.append(ir.Arg(str(a.children[0]), self.expr(a.children[1]), span=self.span(a)))
            else:
                out.append(ir.Arg(None, self.expr(a.children[0]), span=self.span(a)))
        return tuple(out)

    def tactic_calls(self, t: Tree) -> tuple[ir.TacticCall, ...]:
        out = []
        for c in self.trees(t, "tactic_call"):
            lists = self.trees(c, "arg_list")
            args = self.args(lists[0]) if lists else ()
            out.append(ir.TacticCall(str(c.children[0]), args, span=self.span(c)))
        return tuple(out)

    # ---------------------------------------------------------------- plays

    def i_play(self, t: Tree) -> ir.Item:
        name = str(t.children[0])
        pre: ir.Expr = ir.BoolLit(True)
        inv: ir.Expr = ir.BoolLit(True)
        robots: tuple[int, int] | None = None
        timeout: Fraction | None = None
        weight = Fraction(1)
        done: list[ir.DoneCond] = []
        oroles: list[ir.OpponentRole] = []
        fixed: list[tuple[int, ...]] = []
        roles: list[ir.Role] = []
        seen: set[str] = set()
        clause_spans: dict[str, Span | None] = {}
        for c in self.trees(t):
            kind = str(c.data)
            if kind in ("pre_clause", "inv_clause", "robots_clause", "timeout_clause",
                        "weight_clause", "fixedroles_clause"):
                self.once(kind, seen, c)
                clause_spans[kind] = self.span(c)
            if kind == "pre_clause":
                pre = self.expr(c.children[0])
            elif kind == "inv_clause":
                inv = self.expr(c.children[0])
            elif kind == "robots_clause":
                nums = [self.integer(n, "a robot count") for n in self.trees(c)]
                robots = (nums[0], nums[-1])
            elif kind == "timeout_clause":
                timeout = self.signed(c.children[0])
            elif kind == "weight_clause":
                weight = self.signed(c.children[0])
            elif kind == "done_clause":
                word = str(c.children[0])
                try:
                    outcome = ir.Outcome(word)
                except ValueError:
                    raise self.problem(
                        f"unknown outcome `{word}`", c.children[0],
                        "help: an outcome is succeeded, failed, completed or aborted") from None
                done.append(ir.DoneCond(outcome, self.expr(c.children[1]), span=self.span(c)))
            elif kind == "orole_clause":
                index = self.integer(c.children[0], "an opponent role number")
                oroles.append(ir.OpponentRole(index, str(c.children[1]), span=self.span(c)))
            elif kind == "fixedroles_clause":
                for perm in self.trees(c, "permutation"):
                    fixed.append(tuple(self.integer(n, "a role index") for n in self.trees(perm)))
            elif kind == "role":
                roles.append(self.role(c))
        lo, hi = robots if robots is not None else (1, len(roles))
        defaulted = tuple(field for field, kind in (("precondition", "pre_clause"),
                                                   ("invariant", "inv_clause"),
                                                   ("robots", "robots_clause"))
                          if kind not in seen)
        return ir.Play(name, pre, inv, lo, hi, tuple(roles), timeout, weight, tuple(done),
                       tuple(oroles), tuple(fixed), span=self.span(t),
                       robots_span=clause_spans.get("robots_clause"),
                       timeout_span=clause_spans.get("timeout_clause"),
                       weight_span=clause_spans.get("weight_clause"), defaulted=defaulted)

    def role(self, t: Tree) -> ir.Role:
        toks = self.tokens(t)
        value = self.number(self.tokens(t, "NUMBER")[0])
        if toks[0].type == "MINUS":
            value = -value
        if value.denominator != 1:
            raise self.problem(f"a role index must be a whole number, found `{value}`", t)
        index = int(value)
        name_tokens = self.tokens(t, "NAME")
        name = str(name_tokens[0])
        role_type = str(name_tokens[1]) if len(name_tokens) > 1 else None
        tactics: tuple[ir.TacticCall, ...] = ()
        target: ir.Expr | None = None
        zone: ir.Expr | None = None
        pin: int | None = None
        seen: set[str] = set()
        for body in self.trees(t, "role_body"):
            for c in self.trees(body):
                kind = str(c.data)
                if kind == "sep":
                    continue
                self.once(kind, seen, c)
                if kind == "tactics_clause":
                    tactics = self.tactic_calls(c)
                elif kind == "target_clause":
                    target = self.expr(c.children[0])
                elif kind == "zone_clause":
                    zone = self.expr(c.children[0])
                elif kind == "pin_clause":
                    pin = self.integer(c.children[0], "a robot id")
        return ir.Role(index, name, role_type, tactics, target, zone, pin, span=self.span(t))

    def i_playbook(self, t: Tree) -> ir.Item:
        name = str(t.children[0])
        plays: list[ir.PlayRef] = []
        selection = ir.SelectionMode.PRIORITY
        default: str | None = None
        coverage: ir.Expr | None = None
        seen: set[str] = set()
        clause_spans: dict[str, Span | None] = {}
        for c in self.trees(t):
            kind = str(c.data)
            if kind in ("select_clause", "default_clause", "coverage_clause"):
                self.once(kind, seen, c)
                clause_spans[kind] = self.span(c)
            if kind == "select_clause":
                word = str(c.children[0])
                try:
                    selection = ir.SelectionMode(word)
                except ValueError:
                    raise self.problem(f"unknown selection mode `{word}`", c.children[0],
                                       "help: `select priority` or `select weights`") from None
            elif kind == "default_clause":
                default = str(c.children[0])
            elif kind == "coverage_clause":
                coverage = self.expr(c.children[0])
            elif kind == "playref_clause":
                w = self.signed(c.children[1]) if len(c.children) > 1 else None
                plays.append(ir.PlayRef(str(c.children[0]), w, span=self.span(c)))
        return ir.Playbook(name, tuple(plays), selection, default, coverage, span=self.span(t),
                           select_span=clause_spans.get("select_clause"),
                           default_span=clause_spans.get("default_clause"))

    # ---------------------------------------------------------------- expressions

    def expr(self, node: Any) -> ir.Expr:
        self.depth += 1
        try:
            if self.depth > MAX_EXPR_DEPTH:
                raise SyntaxProblem(f"expression nested more than {MAX_EXPR_DEPTH} levels deep",
                                    self.span(node), code=CODE_TOO_DEEP,
                                    notes=("help: split it into named predicates or constants",))
            return self._expr(node)
        finally:
            self.depth -= 1

    def _expr(self, node: Any) -> ir.Expr:
        if isinstance(node, Token):  # pragma: no cover - every expression token is wrapped
            raise self.problem("unexpected token in expression", node)
        sp = self.span(node)
        kind = node.data
        ch = node.children
        if kind == "number":
            return ir.NumLit(self.number(ch[0]), span=sp)
        if kind == "name":
            return ir.Name(str(ch[0]), span=sp)
        if kind == "paren":
            return self.expr(ch[0])
        if kind == "and_" or kind == "or_":
            op = ir.BoolOperator.AND if kind == "and_" else ir.BoolOperator.OR
            return ir.BoolOp(op, tuple(self.expr(c) for c in ch), span=sp)
        if kind == "not_":
            return ir.Not(self.expr(ch[0]), span=sp)
        if kind == "compare":
            return ir.Compare(ir.CmpOp(str(ch[1])), self.expr(ch[0]), self.expr(ch[2]), span=sp)
        if kind == "in_zone":
            return ir.InZone(self.expr(ch[0]), self.expr(ch[1]), span=sp)
        if kind == "arith":
            return ir.Arith(ir.ArithOp(str(ch[1])), self.expr(ch[0]), self.expr(ch[2]), span=sp)
        if kind == "neg":
            inner = ch[0]
            if isinstance(inner, Tree) and inner.data == "number":
                token = inner.children[0]
                assert isinstance(token, Token)
                return ir.NumLit(-self.number(token), span=sp)
            return ir.Neg(self.expr(inner), span=sp)
        if kind == "attr":
            return ir.Attr(self.expr(ch[0]), str(ch[1]), span=sp)
        if kind == "true":
            return ir.BoolLit(True, span=sp)
        if kind == "false":
            return ir.BoolLit(False, span=sp)
        if kind == "symbol":
            return ir.Symbol(unescape(str(ch[0])), span=sp)
        if kind == "call":
            args = tuple(self.expr(a) for a in ch[1].children) if len(ch) > 1 else ()
            return ir.Call(str(ch[0]), args, span=sp)
        if kind == "point":
            return ir.PointLit(self.expr(ch[0]), self.expr(ch[1]), span=sp)
        if kind == "count":
            var, coll, cond = ch
            try:
                collection = ir.Collection(str(coll))
            except ValueError:
                raise self.problem(f"cannot count over `{coll}`", coll,
                                   "help: count over `own` or `opponents`") from None
            return ir.Count(str(var), collection, self.expr(cond), span=sp)
        raise self.problem(f"unexpected `{kind}` in expression", node)  # pragma: no cover


def _comment_text(line: str) -> str | None:
    """The text of a comment-only line (without ``#`` and one following blank)."""
    stripped = line.strip()
    if not stripped.startswith("#"):
        return None
    return _clean_comment(stripped[1:])


def _clean_comment(text: str) -> str:
    # A lone carriage return does not end a line for the lexer: keep it as a blank.
    text = text.replace("\r", " ").rstrip()
    return text[1:] if text.startswith(" ") else text


_INLINE_COMMENT = re.compile(r"""("([^"\\\n]|\\.)*"|'([^'\\\n]|\\.)*'|[^"'#\n])*(#.*)$""")


def _inline_comment(line: str) -> str | None:
    m = _INLINE_COMMENT.match(line)
    if m is None or m.group(4) is None:
        return None
    return _clean_comment(m.group(4)[1:])


def leading_comments(text: str, spans: list[Span | None]
                     ) -> tuple[tuple[str, ...], list[tuple[str, ...]], tuple[str, ...]]:
    """Where the comments of a file belong, for items at ``spans`` (in order):

    - the file header: comment lines before the first item that a blank line
      separates from it;
    - for each item, the comment lines since the previous item (or the header),
      then comments inside the item (they move before it when printed);
    - the comments after the last item.

    Returns ``(header, per_item, trailing)``. Without items every comment is trailing."""
    lines = text.split("\n")
    per_item: list[tuple[str, ...]] = []
    prev_end = 0  # last line (1-based) of the previous item
    header: list[str] = []
    for k, sp in enumerate(spans):
        if sp is None:
            per_item.append(())
            continue
        found: list[str] = []
        before = [(n, _comment_text(lines[n - 1])) for n in range(prev_end + 1, sp.line)]
        comment_lines = [(n, c) for n, c in before if c is not None]
        if k == 0 and comment_lines:
            # The header ends at the last blank line between comments and the item.
            blank_after = [n for n, c in before if c is None and not lines[n - 1].strip()
                           and n > comment_lines[0][0]]
            cut = max(blank_after) if blank_after else 0
            header = [c for n, c in comment_lines if n < cut]
            comment_lines = [(n, c) for n, c in comment_lines if n > cut]
        found.extend(c for _, c in comment_lines)
        for n in range(max(sp.line, prev_end + 1), min(sp.end_line, len(lines)) + 1):
            line = lines[n - 1]
            if n == sp.line:
                line = line[sp.column - 1:]
            c = _comment_text(line)
            if c is None:
                c = _inline_comment(line)
            if c is not None:
                found.append(c)
        per_item.append(tuple(found))
        prev_end = sp.end_line
    trailing = [c for n in range(prev_end + 1, len(lines) + 1)
                if (c := _comment_text(lines[n - 1])) is not None]
    return tuple(header), per_item, tuple(trailing)


def file_comments(text: str, module: ir.Module) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The header and trailing comments of ``text``, parsed as ``module``: what
    ``stp fmt`` keeps around the items. (:func:`parse` puts the header at the
    front of the first item's comments.)"""
    header, _, trailing = leading_comments(text, [i.span for i in module.items])
    return header, trailing


def _reserved_name(tree: Tree, file: str) -> None:
    """Raise a syntax problem at the first reserved keyword used as a name (see
    :mod:`stp.lang.keywords`); type names (``receiver: role``) and state variable
    bindings are not names."""
    stack: list[Any] = [tree]
    while stack:
        node = stack.pop()
        if type(node) is Token:
            if node.type == "NAME" and node in RESERVED_WORDS:
                raise SyntaxProblem(f"`{node}` is a keyword and cannot be a name",
                                    span_of(node, file),
                                    notes=("help: choose another name; the keywords are listed "
                                           "in docs/language.md",))
        elif node.data == "attr":  # `.x`: a field, not a name
            stack.append(node.children[0])
        elif node.data not in ("type", "binding"):
            stack.extend(reversed(node.children))


def _build(text: str, file: str) -> Callable[[Tree], tuple[ir.Item, ...]]:
    def build(tree: Tree) -> tuple[ir.Item, ...]:
        _reserved_name(tree, file)
        items = _Builder(file).module(tree)
        header, comments, _ = leading_comments(text, [i.span for i in items])
        if comments:
            comments[0] = header + comments[0]
        return tuple(_with_comments(i, c) for i, c in zip(items, comments, strict=True))
    return build


def _with_comments(item: ir.Item, comments: tuple[str, ...]) -> ir.Item:
    if not comments:
        return item
    import dataclasses
    return dataclasses.replace(item, comments=comments)


def parse(text: str, path: str) -> tuple[ir.Module, list[Diagnostic]]:
    """Parse a native ``stp`` file. Never raises on bad input: on a syntax error
    the module is empty and the diagnostics say why."""
    items, diags = parse_text("stp", text, path, _build(text, path), words=WORDS, groups=GROUPS,
                              reserved=RESERVED_WORDS)
    return ir.Module(items or (), dialect="stp", path=path), diags


def parse_expr(text: str, path: str = "<expr>") -> tuple[ir.Expr | None, list[Diagnostic]]:
    """Parse one expression. It is parsed as ``const _ = <text>``, so columns in
    spans and diagnostics are shifted by 10 on the first line."""
    prefix = "const _ = "
    module, diags = parse(prefix + text, path)
    if diags or len(module.items) != 1:
        return None, diags
    item = module.items[0]
    assert isinstance(item, ir.ConstDecl)
    return item.value, []

