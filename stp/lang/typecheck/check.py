"""The type checker and resolver, and the lowering pass.

Passes are pure functions run in the order of :data:`PASSES`; each takes the
linked :class:`~stp.lang.ir.program.Program` and returns diagnostics. Every code is
documented in ``docs/diagnostics.md``. :func:`lower_module` is the one
``ir -> ir`` pass: it rewrites the bare integer conjunct of the paper's Table 2
(``ourBall && ballZone1 && 4``) into ``n >= 4`` when the vocabulary says
``setting bare_int_in_condition = n``.

>>> from stp.lang import ir
>>> from fractions import Fraction as F
>>> m = ir.Module((ir.StateVarDecl("n", ir.IntType(0, 5)),
...                ir.SettingDecl("bare_int_in_condition", ir.Name("n")),
...                ir.PredicateDecl("p", (), ir.BoolOp(ir.BoolOperator.AND,
...                                 (ir.BoolLit(True), ir.NumLit(F(4)))))))
>>> [d.code for d in check_modules([m])]
['W102']
>>> lower_module(m, "n").items[2].body.operands[1]
Compare(op=<CmpOp.GE: '>='>, left=Name(id='n'), right=NumLit(value=Fraction(4, 1)))
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

from stp.diagnostics import Diagnostic, Related, Span
from stp.lang import ir
from stp.lang.ir.program import Program, link
from stp.lang.typecheck._exprs import BARE_INT_SETTING, ExprChecker, Scope, non_negative
from stp.lang.typecheck._types import POINT, REAL, ROBOT, ROLE, ZONE, from_ir, suggest
from stp.lang.typecheck.arith import check_arithmetic
from stp.lang.typecheck.exact import check_exactness
from stp.lang.typecheck.geometry import check_geometry
from stp.lang.typecheck.names import check_enum_names
from stp.lang.typecheck.roles import check_roles
from stp.lang.typecheck.states import check_states

__all__ = ["PASSES", "check_program", "check_modules", "lower_module", "lower_expr",
           "KNOWN_SETTINGS", "MAX_NUMBER_BITS"]

DEFAULT_PLAY_SETTING = "default_play"
"""``setting default_play = P``: the vocabulary's default play (``docs/semantics.md``)."""

KNOWN_SETTINGS = (BARE_INT_SETTING, DEFAULT_PLAY_SETTING)
"""Vocabulary settings the compiler understands."""


# ---------------------------------------------------------------------------
# Vocabulary


def check_vocabulary(prog: Program) -> list[Diagnostic]:
    """Types, constants, points, zones, predicates, constraints, skills, decisions,
    role types and settings."""
    diags: list[Diagnostic] = []
    ec = ExprChecker(prog, diags)
    for decl in prog.vocabulary.values():
        if isinstance(decl, ir.ConstDecl):
            t = ec.const_type(decl, decl.span)
            if t.kind not in ("int", "real", "point", "bool", "any"):
                ec.mismatch("a number or a point", decl.value, t, decl.span)
        elif isinstance(decl, ir.StateVarDecl):
            _check_type(ec, decl.type, decl.span)
        elif isinstance(decl, ir.PointDecl):
            ec.expect(decl.value, POINT, {}, decl.span)
        elif isinstance(decl, ir.ZoneDecl):
            _check_shape(ec, decl.shape, decl.span)
        elif isinstance(decl, ir.PredicateDecl):
            scope = _params(ec, decl.params, decl.span)
            if decl.body is not None:
                ec.expect_bool(decl.body, scope, decl.span)
            if decl.hold_s is not None and decl.hold_s < 0:
                ec.error("E114", decl.span, f"hysteresis of `{decl.name}` must not be negative, "
                         f"got {decl.hold_s}")
        elif isinstance(decl, ir.SkillDecl):
            _params(ec, decl.params, decl.span)
        elif isinstance(decl, ir.DecisionDecl):
            _params(ec, decl.params, decl.span)
            _check_type(ec, decl.returns, decl.span)
        elif isinstance(decl, ir.EnumDecl):
            _dup_names(ec, [(m, decl.span) for m in decl.members], "member",
                       owner=f"of enum `{decl.name}`")
    if prog.team is not None:
        _check_team(ec, prog.team)
    for c in prog.constraints.values():
        ec.expect_bool(c.expr, {}, c.span)
    for rt in prog.role_types.values():
        for call in rt.tactics:
            _tactic_call(ec, call, {}, rt.span)
        if rt.default_target is not None:
            ec.expect(rt.default_target, POINT, {}, rt.span)
        if rt.default_zone is not None:
            ec.expect(rt.default_zone, ZONE, {}, rt.span)
    for s in prog.settings.values():
        if s.name not in KNOWN_SETTINGS:
            ec.warn("W103", s.span, f"unknown setting `{s.name}`; it has no effect",
                    *((f"help: did you mean `{n}`?",) if (n := suggest(s.name, KNOWN_SETTINGS)) else ()))
        elif s.name == DEFAULT_PLAY_SETTING:
            if not isinstance(s.value, ir.Name):
                ec.error("E119", s.span, f"setting `{s.name}` takes the name of a play")
            elif s.value.id not in prog.plays:
                _unknown_play(ec, f"default play `{s.value.id}` of the vocabulary", s.value.id,
                              s.value.span or s.span, list(prog.plays))
        elif s.name == BARE_INT_SETTING:
            if not isinstance(s.value, ir.Name):
                ec.error("E119", s.span, f"setting `{s.name}` takes the name of an int state "
                         "variable")
            else:
                t = ec.infer(s.value, {}, None, s.span)
                if t.kind not in ("int", "any"):
                    ec.error("E119", s.value.span or s.span, f"setting `{s.name}` needs an int, "
                             f"but `{s.value.id}` is not an int")
    return diags


def _check_team(ec: ExprChecker, team: ir.TeamDecl) -> None:
    if team.own < 1 or team.opponents < 0:
        ec.error("E132", team.span, f"a team needs at least one robot of its own, got own {team.own}"
                 if team.own < 1 else f"the number of opponents must not be negative, got "
                 f"{team.opponents}")
    seen: set[int] = set()
    for o in team.outside:
        span = o.span or team.span
        if not 0 <= o.robot < max(team.own, 1):
            ec.error("E132", span, f"robot {o.robot} kept outside plays is not one of the team's "
                     f"{team.own} robots (ids 0..{team.own - 1})")
        if o.robot in seen:
            ec.error("E132", span, f"robot {o.robot} is kept outside plays twice")
        seen.add(o.robot)
        tactic = ec.prog.tactics.get(o.tactic)
        if tactic is None:
            ec.unknown("tactic", o.tactic, span, list(ec.prog.tactics))
        elif any(p.default is None for p in tactic.params):
            ec.error("E103", span, f"tactic `{o.tactic}` of a robot kept outside plays must not "
                     "need arguments", "help: give its parameters defaults")


def _check_type(ec: ExprChecker, t: ir.Type, ctx: Span | None) -> None:
    span = t.span or ctx
    if isinstance(t, ir.EnumType) and ec.prog.enum(t.name) is None:
        enums = [n for n, d in ec.prog.vocabulary.items() if isinstance(d, ir.EnumDecl | ir.GameStatesDecl)]
        ec.unknown("enum", t.name, span, enums)
    elif isinstance(t, ir.IntType | ir.RealType) and t.lo is not None and t.hi is not None and t.lo > t.hi:
        ec.error("E123", span, f"empty range [{t.lo}..{t.hi}]: the lower bound exceeds the upper")


def _params(ec: ExprChecker, params: Sequence[ir.Param], ctx: Span | None) -> Scope:
    scope: Scope = {}
    _dup_names(ec, [(p.name, p.span or ctx) for p in params], "parameter")
    for p in params:
        if p.type is not None:
            _check_type(ec, p.type, p.span or ctx)
        if p.default is not None:
            ec.check_param_value("parameter", p.name, p, p.default, {}, p.span or ctx)
        scope[p.name] = from_ir(p.type)
    return scope


def _dup_names(ec: ExprChecker, names: Sequence[tuple[str, Span | None]], what: str,
               code: str = "E106", owner: str = "") -> None:
    seen: dict[str, Span | None] = {}
    for name, span in names:
        if name in seen:
            ec.error(code, span, f"{what} `{name}`{' ' + owner if owner else ''} is declared twice",
                     related=(Related(seen[name], "first declared here"),))
        else:
            seen[name] = span


def _check_shape(ec: ExprChecker, s: ir.Shape, ctx: Span | None) -> None:
    span = s.span or ctx
    if isinstance(s, ir.RectShape):
        ec.expect(s.corner1, POINT, {}, span)
        ec.expect(s.corner2, POINT, {}, span)
    elif isinstance(s, ir.PolygonShape):
        if len(s.vertices) < 3:
            ec.error("E103", span, f"a polygon needs at least 3 vertices, got {len(s.vertices)}")
        for v in s.vertices:
            ec.expect(v, POINT, {}, span)
    elif isinstance(s, ir.RotatedRectShape):
        ec.expect(s.center, POINT, {}, span)
        for e in (s.length, s.width, s.angle):
            ec.expect(e, REAL, {}, span, "a number")
    else:
        ec.expect(s.center, POINT, {}, span)
        ec.expect(s.radius, REAL, {}, span, "a number")


def _tactic_call(ec: ExprChecker, call: ir.TacticCall, scope: Scope, ctx: Span | None) -> None:
    span = call.span or ctx
    tactic = ec.prog.tactics.get(call.tactic)
    if tactic is None:
        ec.unknown("tactic", call.tactic, span, list(ec.prog.tactics))
        return
    ec.check_args("tactic", call.tactic, tactic.params, call.args, scope, span)


# ---------------------------------------------------------------------------
# Tactics


def check_tactics(prog: Program) -> list[Diagnostic]:
    """States, initial state, transitions, skill actions, bindings, events."""
    diags: list[Diagnostic] = []
    ec = ExprChecker(prog, diags)
    emitted: set[str] = set()
    awaited: list[tuple[str, Span | None]] = []
    for t in prog.tactics.values():
        scope = _params(ec, t.params, t.span)
        names = [s.name for s in t.states]
        _dup_names(ec, [(s.name, s.span or t.span) for s in t.states], "state", code="E111",
                   owner=f"of tactic `{t.name}`")
        if t.initial not in names:
            near = suggest(t.initial, names)
            ec.error("E113", t.span, f"initial state `{t.initial}` of tactic `{t.name}` is not "
                     "one of its states", *((f"help: did you mean `{near}`?",) if near else ()))
        for st in t.states:
            local = dict(scope)
            for b in st.bindings:
                local[b.name] = ec.infer(b.value, local, None, b.span or st.span)
            for em in st.emits:
                emitted.add(em.event)
                if em.arg is not None:
                    ec.expect(em.arg, ROLE, local, em.span or st.span)
            if st.action is not None:
                _skill_call(ec, st.action, local, st.span or t.span)
            for tr in st.transitions:
                span = tr.span or st.span or t.span
                trig = tr.trigger
                if isinstance(trig, ir.WhenCond):
                    ec.expect_bool(trig.condition, local, trig.span or span)
                elif isinstance(trig, ir.OnTimeout):
                    non_negative(ec, trig.seconds, "the wait of `after` (in seconds)",
                                 trig.span or span)
                elif isinstance(trig, ir.OnEvent):
                    awaited.append((trig.event, trig.span or span))
                if tr.target not in names:
                    near = suggest(tr.target, names)
                    ec.error("E112", span, f"transition to unknown state `{tr.target}` in tactic "
                             f"`{t.name}`", *((f"help: did you mean `{near}`?",) if near else ()))
    for event, span in awaited:
        if event not in emitted:
            near = suggest(event, emitted)
            outcome = _misspelt_outcome(event) if near is None else None
            if outcome is not None:
                ec.error("E133", span, f"`on {event}` is neither a skill outcome nor an emitted "
                         "event", f"help: did you mean `{outcome}`? (a skill reports `succeeded` "
                         "or `failed`)")
                continue
            ec.warn("W101", span, f"event `{event}` is awaited but no tactic emits it",
                    *((f"help: did you mean `{near}`?",) if near else ()))
    return diags


_OUTCOME_SPELLINGS = {
    "succeeded": "succeeded", "succeed": "succeeded", "succeeds": "succeeded",
    "success": "succeeded", "successful": "succeeded",
    "failed": "failed", "fail": "failed", "fails": "failed", "failure": "failed",
}


def _misspelt_outcome(event: str) -> str | None:
    """``succeeded`` or ``failed`` when ``event`` is a small edit away from it or
    from a word for it (``sucess``, ``faild``, ``success``): an awaited name no
    tactic emits is then a typo of the skill outcome, not an event."""
    import difflib

    word = event.lower()
    close = difflib.get_close_matches(word, list(_OUTCOME_SPELLINGS), n=1, cutoff=0.75)
    return _OUTCOME_SPELLINGS[close[0]] if close else None


def _skill_call(ec: ExprChecker, call: ir.SkillCall, scope: Scope, ctx: Span | None) -> None:
    span = call.span or ctx
    decl = ec.prog.vocabulary.get(call.skill)
    if isinstance(decl, ir.SkillDecl):
        ec.check_args("skill", call.skill, decl.params, call.args, scope, span)
        return
    if decl is not None:
        ec.error("E117", span, f"`{call.skill}` is not a skill: `do` runs a skill")
        return
    skills = [n for n, d in ec.prog.vocabulary.items() if isinstance(d, ir.SkillDecl)]
    ec.unknown("skill", call.skill, span, skills)


# ---------------------------------------------------------------------------
# Plays and playbooks


def check_plays(prog: Program) -> list[Diagnostic]:
    """Conditions, roles, robot counts, timeouts, weights, DONE, oroles, fixed roles."""
    diags: list[Diagnostic] = []
    ec = ExprChecker(prog, diags)
    for play in prog.plays.values():
        span = play.span
        scope: Scope = {r.name: ROLE for r in play.roles}
        for orole in play.opponent_roles:
            scope[f"opp{orole.index}"] = ROBOT
            decl = prog.vocabulary.get(orole.function)
            if not isinstance(decl, ir.DecisionDecl):
                cands = [n for n, d in prog.vocabulary.items() if isinstance(d, ir.DecisionDecl)]
                ec.unknown("opponent-role function", orole.function, orole.span or span, cands)
            non_negative(ec, orole.index, "an opponent-role index", orole.span or span)
        ec.expect_bool(play.precondition, scope, span)
        ec.expect_bool(play.invariant, scope, span)
        for d in play.done:
            ec.expect_bool(d.condition, scope, d.span or span)
        non_negative(ec, play.timeout_s, f"the timeout of play `{play.name}`",
                     play.timeout_span or span)
        non_negative(ec, play.weight, f"the weight of play `{play.name}`", play.weight_span or span)
        _roles(ec, play, scope)
    return diags


def _roles(ec: ExprChecker, play: ir.Play, scope: Scope) -> None:
    span = play.span
    n = len(play.roles)
    for expected, role in enumerate(play.roles):
        if role.index != expected:
            ec.error("E108", role.span or span, f"role index {role.index} where {expected} was "
                     f"expected: the roles of play `{play.name}` must be numbered 0..{n - 1} in order")
            break
    _dup_names(ec, [(r.name, r.span or span) for r in play.roles], "role", code="E107",
               owner=f"of play `{play.name}`")
    if play.min_robots > play.max_robots or play.min_robots < 0:
        ec.error("E109", play.robots_span or span, f"empty robot-count range {play.min_robots}..{play.max_robots} "
                 f"in play `{play.name}`")
    elif play.max_robots > n:
        ec.error("E110", play.robots_span or span, f"play `{play.name}` allows up to {play.max_robots} robots but has "
                 f"only {n} role{'s' if n != 1 else ''}",
                 f"help: lower the maximum to {n}, or add roles")
    for role in play.roles:
        rspan = role.span or span
        rt = None
        if role.role_type is not None:
            rt = ec.prog.role_types.get(role.role_type)
            if rt is None:
                ec.unknown("role type", role.role_type, rspan, list(ec.prog.role_types))
        if not role.tactics and role.role_type is None:
            ec.error("E121", rspan, f"role `{role.name}` has neither a role type nor tactics")
        for call in role.tactics:
            _tactic_call(ec, call, scope, rspan)
        if role.target is not None:
            ec.expect(role.target, POINT, scope, rspan)
        if role.zone is not None:
            ec.expect(role.zone, ZONE, scope, rspan)
        non_negative(ec, role.pinned_robot, "a pinned robot id", rspan)
    for perm in play.fixed_roles:
        if len(set(perm)) != len(perm) or any(not 0 <= i < n for i in perm):
            ec.error("E118", span, f"fixed roles {' '.join(map(str, perm))} of play `{play.name}` "
                     f"are not distinct role indices in 0..{n - 1}")


def check_playbooks(prog: Program) -> list[Diagnostic]:
    """Play references, default play, coverage condition, weights."""
    diags: list[Diagnostic] = []
    ec = ExprChecker(prog, diags)
    plays = list(prog.plays)
    for pb in prog.playbooks.values():
        seen: dict[str, Span | None] = {}
        for ref in pb.plays:
            rspan = ref.span or pb.span
            if ref.play not in prog.plays:
                _unknown_play(ec, f"play `{ref.play}` in playbook `{pb.name}`", ref.play, rspan, plays)
            if ref.play in seen:
                ec.warn("W104", rspan, f"play `{ref.play}` is listed twice in playbook `{pb.name}`")
            seen[ref.play] = rspan
            non_negative(ec, ref.weight, f"the weight of `{ref.play}`", rspan)
        if pb.default_play is not None and pb.default_play not in prog.plays:
            _unknown_play(ec, f"default play `{pb.default_play}` of playbook `{pb.name}`",
                          pb.default_play, pb.default_span or pb.span, plays)
        if pb.coverage is not None:
            ec.expect_bool(pb.coverage, {}, pb.span)
    return diags


def _unknown_play(ec: ExprChecker, what: str, name: str, span: Span | None,
                  plays: Sequence[str]) -> None:
    near = suggest(name, plays)
    ec.error("E101", span, f"unknown {what}",
             f"help: did you mean `{near}`?" if near else
             f"help: the plays in scope are {', '.join(f'`{p}`' for p in plays[:8])}"
             f"{' ...' if len(plays) > 8 else ''}" if plays else "help: no play is declared")


MAX_NUMBER_BITS = 256
"""Numbers whose numerator or denominator needs more bits (about 77 decimal digits) are
refused (``E124``): nothing on a field needs them, and printing them is slow."""


def _too_big(v: object) -> bool:
    if isinstance(v, bool):
        return False
    if isinstance(v, int):
        return v.bit_length() > MAX_NUMBER_BITS
    if isinstance(v, Fraction):
        return max(v.numerator.bit_length(), v.denominator.bit_length()) > MAX_NUMBER_BITS
    return False


def _too_big_why(v: object) -> str:
    f = Fraction(v) if isinstance(v, int | Fraction) else Fraction(0)
    if abs(f) >= 2 ** MAX_NUMBER_BITS:
        return "is too large to keep exactly"
    if f != 0 and abs(f) * 2 ** MAX_NUMBER_BITS <= 1:
        return "is too small to keep exactly"
    return "has too many digits to keep exactly"


def check_numbers(prog: Program) -> list[Diagnostic]:
    """``E124`` for every number too large to handle exactly (run first: the other
    passes and the JSON output may print numbers)."""
    diags: list[Diagnostic] = []
    ec = ExprChecker(prog, diags)
    seen: set[int] = set()

    def walk(node: Any, span: Span | None) -> None:
        cls = type(node)
        if cls is tuple:
            for x in node:
                walk(x, span)
            return
        if _too_big(node):
            ec.error("E124", span, f"this number {_too_big_why(node)}: at most "
                     f"{MAX_NUMBER_BITS} bits (about 77 digits) in its numerator and denominator",
                     "help: round it; nothing on a field needs more than a dozen digits")
            return
        if cls in _LEAF_TYPES and cls not in _NUMERIC_LEAVES:
            return
        if not dataclasses.is_dataclass(node) or isinstance(node, enum.Enum):
            return
        if id(node) in seen:
            return
        seen.add(id(node))
        here = getattr(node, "span", None) or span
        for name in _fields_of(cls):
            walk(getattr(node, name), here)

    items: list[Any] = [*prog.vocabulary.values(), *prog.role_types.values(), *prog.tactics.values(),
                        *prog.plays.values(), *prog.playbooks.values(), *prog.constraints.values(),
                        *prog.settings.values()]
    for item in items:
        walk(item, getattr(item, "span", None))
    return diags


PASSES: tuple[Callable[[Program], list[Diagnostic]], ...] = (
    check_numbers,
    check_vocabulary,
    check_tactics,
    check_plays,
    check_playbooks,
    check_enum_names,
    check_arithmetic,
    check_exactness,
    check_geometry,
    check_roles,
    check_states,
)
"""The checker passes, in order."""


def check_program(prog: Program) -> list[Diagnostic]:
    """Run every pass of :data:`PASSES` on a linked program."""
    out: list[Diagnostic] = []
    for p in PASSES:
        out.extend(p(prog))
        if p is check_numbers and out:
            break
    return in_source_order(out)


def in_source_order(diags: Sequence[Diagnostic]) -> list[Diagnostic]:
    """``diags`` sorted by place within each file (files keep the order in which
    they first appear; diagnostics without a span stay last). The passes run one
    after another over the whole program, so without this two findings on one
    line could come out right to left."""
    rank: dict[str, int] = {}
    for d in diags:
        if d.span is not None:
            rank.setdefault(d.span.file, len(rank))

    def key(d: Diagnostic) -> tuple[int, int, int]:
        if d.span is None:
            return (len(rank), 0, 0)
        return (rank[d.span.file], d.span.line, d.span.column)

    return sorted(diags, key=key)


def check_modules(modules: Sequence[ir.Module]) -> list[Diagnostic]:
    """Link ``modules`` (dependency order) and type-check them."""
    prog, diags = link(modules)
    return diags + check_program(prog)


# ---------------------------------------------------------------------------
# Lowering


def lower_expr(e: ir.Expr, bare_int_target: str) -> ir.Expr:
    """Rewrite bare integer conjuncts/disjuncts ``k`` into ``bare_int_target >= k``."""
    result: ir.Expr = _rewrite(e, bare_int_target)
    return result


_LEAVES = (str, int, bool, Fraction, ir.Name, ir.NumLit, ir.BoolLit, ir.Symbol, ir.OnTimeout,
           ir.OnSkill, ir.OnEvent, ir.Import, ir.EnumDecl, ir.GameStatesDecl, ir.BoolType,
           ir.IntType, ir.RealType, ir.EnumType, ir.PointType, ir.ZoneType, ir.RoleRefType,
           ir.RobotType, ir.OpponentRole)
_LEAF_TYPES = frozenset(_LEAVES) | {type(None)}
_NUMERIC_LEAVES = frozenset({ir.NumLit, ir.OnTimeout, ir.IntType, ir.RealType, ir.OpponentRole})
_FIELDS: dict[type, tuple[str, ...]] = {}


def _fields_of(cls: type) -> tuple[str, ...]:
    names = _FIELDS.get(cls)
    if names is None:
        names = tuple(f.name for f in dataclasses.fields(cls) if f.name not in ("span", "comments"))
        _FIELDS[cls] = names
    return names


def _rewrite(node: Any, target: str) -> Any:
    cls = type(node)
    if cls in _LEAF_TYPES:
        return node
    if cls is tuple:
        new = tuple([_rewrite(x, target) for x in node])
        return node if all(a is b for a, b in zip(new, node, strict=True)) else new
    if isinstance(node, enum.Enum):
        return node
    if isinstance(node, ir.BoolOp):
        ops = []
        for o in node.operands:
            if isinstance(o, ir.NumLit) and o.value.denominator == 1:
                ops.append(ir.Compare(ir.CmpOp.GE, ir.Name(target, span=o.span), o, span=o.span))
            else:
                ops.append(_rewrite(o, target))
        if all(a is b for a, b in zip(ops, node.operands, strict=True)):
            return node
        return dataclasses.replace(node, operands=tuple(ops))
    changes = {}
    for name in _fields_of(cls):
        old = getattr(node, name)
        new = _rewrite(old, target)
        if new is not old:
            changes[name] = new
    return dataclasses.replace(node, **changes) if changes else node


def lower_module(module: ir.Module, bare_int_target: str | None) -> ir.Module:
    """The module with bare integer conditions made explicit (no-op without a target)."""
    if bare_int_target is None:
        return module
    items = tuple(_rewrite(i, bare_int_target) for i in module.items)
    return dataclasses.replace(module, items=items)

