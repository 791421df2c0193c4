"""Hypothesis strategies that generate valid IR modules.

They drive the round-trip property (``native.parse(print_module(m)) == m``) and
are shipped so that users can fuzz their own passes over the IR::

    from hypothesis import given
    from stp.testing import modules

    @given(modules())
    def test_my_pass_never_crashes(m):
        my_pass(m)

"Valid" here is syntactic validity: names are identifiers, boolean operations
have at least two operands, polygons at least three vertices, comments are single
lines. The modules are not type-correct (names are random), which is what a
front-end or printer test wants; a type checker rejects most of them.
"""

from __future__ import annotations

from fractions import Fraction

from hypothesis import strategies as st

from stp.lang import ir
from stp.lang.keywords import RESERVED_WORDS

__all__ = [
    "names", "numbers", "exprs", "types", "shapes", "params", "items", "tactics", "plays",
    "playbooks", "modules", "comments",
]

_RESERVED = RESERVED_WORDS
_TYPE_WORDS = frozenset({"bool", "int", "real", "point", "zone", "role", "robot", "symbol"})

_FIRST = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_"
_REST = _FIRST + "0123456789"


def names() -> st.SearchStrategy[str]:
    """Identifiers, including the keywords that remain names (``zone``, ``done``,
    ``target``...), but not the reserved ones (:data:`stp.lang.keywords.RESERVED_WORDS`)."""
    plain = st.builds(lambda a, b: a + b, st.sampled_from(_FIRST), st.text(_REST, max_size=6))
    keywords = st.sampled_from(["zone", "point", "state", "target", "done", "pre", "play", "role",
                                "in", "to", "me", "on", "event", "hold", "pin", "weight", "own",
                                "opponents", "initial", "success", "failure"])
    return st.one_of(plain, keywords).filter(lambda s: s not in _RESERVED)


def _enum_names() -> st.SearchStrategy[str]:
    return names().filter(lambda s: s not in _TYPE_WORDS)


def numbers(nonneg: bool = False) -> st.SearchStrategy[Fraction]:
    """Exact numbers: integers, decimals, and a few rationals without a finite
    decimal form (1/3, 2/7...)."""
    ints = st.integers(-10_000, 10_000).map(Fraction)
    decimals = st.builds(lambda n, k: Fraction(n, 10 ** k), st.integers(-10**7, 10**7),
                         st.integers(0, 6))
    rationals = st.builds(Fraction, st.integers(-200, 200), st.sampled_from([3, 6, 7, 9, 11, 12, 13]))
    out = st.one_of(ints, decimals, rationals)
    return out.map(abs) if nonneg else out


def comments() -> st.SearchStrategy[tuple[str, ...]]:
    """Leading comments: single lines without trailing blanks."""
    line = st.text(st.characters(codec="utf-8", exclude_categories=("Cc", "Cs", "Zl", "Zp")),
                   max_size=20).map(str.rstrip)
    return st.lists(line, max_size=2).map(tuple)


def _leaves() -> st.SearchStrategy[ir.Expr]:
    return st.one_of(
        numbers().map(ir.NumLit),
        st.booleans().map(ir.BoolLit),
        st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), max_size=6).map(ir.Symbol),
        names().map(ir.Name),
    )


def _extend(children: st.SearchStrategy[ir.Expr]) -> st.SearchStrategy[ir.Expr]:
    two = st.lists(children, min_size=2, max_size=4).map(tuple)
    return st.one_of(
        st.builds(ir.Attr, children, names()),
        st.builds(ir.Call, names(), st.lists(children, max_size=3).map(tuple)),
        st.builds(ir.Not, children),
        st.builds(ir.BoolOp, st.sampled_from(ir.BoolOperator), two),
        st.builds(ir.Compare, st.sampled_from(ir.CmpOp), children, children),
        st.builds(ir.Arith, st.sampled_from(ir.ArithOp), children, children),
        st.builds(ir.Neg, children),
        st.builds(ir.PointLit, children, children),
        st.builds(ir.InZone, children, children),
        st.builds(ir.Count, names(), st.sampled_from(ir.Collection), children),
    )


def exprs(max_leaves: int = 12) -> st.SearchStrategy[ir.Expr]:
    """Any expression tree (up to ``max_leaves`` leaves)."""
    return st.recursive(_leaves(), _extend, max_leaves=max_leaves)


def types(allow_symbol: bool = False) -> st.SearchStrategy[ir.Type | None]:
    """Types; ``None`` (the ``symbol`` kind) only if ``allow_symbol``."""
    opt_int = st.none() | st.integers(-100, 100)
    opt_num = st.none() | numbers()
    base: st.SearchStrategy[ir.Type | None] = st.one_of(
        st.just(ir.BoolType()),
        st.builds(ir.IntType, opt_int, opt_int),
        st.builds(ir.RealType, opt_num, opt_num),
        st.builds(ir.EnumType, _enum_names()),
        st.just(ir.PointType()), st.just(ir.ZoneType()), st.just(ir.RoleRefType()),
        st.just(ir.RobotType()),
    )
    return base | st.none() if allow_symbol else base


def shapes() -> st.SearchStrategy[ir.Shape]:
    """Zone shapes."""
    e = exprs(4)
    return st.one_of(
        st.builds(ir.RectShape, e, e),
        st.builds(ir.PolygonShape, st.lists(e, min_size=3, max_size=5).map(tuple)),
        st.builds(ir.RotatedRectShape, e, e, e, e),
        st.builds(ir.DiscShape, e, e),
    )


def params(allow_symbol: bool = True) -> st.SearchStrategy[tuple[ir.Param, ...]]:
    """Parameter lists."""
    p = st.builds(ir.Param, names(), types(allow_symbol), st.none() | exprs(3))
    return st.lists(p, max_size=3).map(tuple)


def _args() -> st.SearchStrategy[tuple[ir.Arg, ...]]:
    return st.lists(st.builds(ir.Arg, st.none() | names(), exprs(4)), max_size=3).map(tuple)


def _tactic_calls() -> st.SearchStrategy[tuple[ir.TacticCall, ...]]:
    return st.lists(st.builds(ir.TacticCall, names(), _args()), max_size=3).map(tuple)


def _trigger() -> st.SearchStrategy[ir.Trigger]:
    return st.one_of(
        st.builds(ir.WhenCond, exprs(4)),
        st.builds(ir.OnEvent, names() | st.sampled_from(["succeeded", "failed"]),
                  st.booleans()),
        st.builds(ir.OnTimeout, numbers(nonneg=True)),
        st.builds(ir.OnSkill, st.sampled_from(ir.SkillOutcome)),
    )


def _tactic_state() -> st.SearchStrategy[ir.TacticState]:
    return st.builds(
        ir.TacticState,
        names(),
        st.lists(st.builds(ir.Binding, names(), exprs(4)), max_size=2).map(tuple),
        st.lists(st.builds(ir.Emit, names(), st.none() | exprs(2)), max_size=2).map(tuple),
        st.none() | st.builds(ir.SkillCall, names(), _args()),
        st.lists(st.builds(ir.Transition, _trigger(), names()), max_size=3).map(tuple),
        st.none() | st.sampled_from(ir.TerminalKind),
    )


def tactics() -> st.SearchStrategy[ir.Tactic]:
    """Tactic state machines (at least one state)."""
    return st.builds(ir.Tactic, names(), params(), names(),
                     st.lists(_tactic_state(), min_size=1, max_size=4).map(tuple),
                     comments=comments())


def _role(index: int) -> st.SearchStrategy[ir.Role]:
    return st.builds(ir.Role, st.just(index), names(), st.none() | names(), _tactic_calls(),
                     st.none() | exprs(4), st.none() | exprs(3), st.none() | st.integers(0, 12))


@st.composite
def _roles(draw: st.DrawFn) -> tuple[ir.Role, ...]:
    n = draw(st.integers(0, 5))
    # Indices are usually 0..n-1 (the checker insists), sometimes arbitrary.
    if draw(st.booleans()):
        indices = list(range(n))
    else:
        indices = draw(st.lists(st.integers(-3, 20), min_size=n, max_size=n))
    return tuple(draw(_role(i)) for i in indices)


def plays() -> st.SearchStrategy[ir.Play]:
    """Plays with every optional part sometimes present."""
    return st.builds(
        ir.Play, names(), exprs(), exprs(6), st.integers(0, 6), st.integers(0, 6), _roles(),
        st.none() | numbers(nonneg=True), numbers(nonneg=True),
        st.lists(st.builds(ir.DoneCond, st.sampled_from(ir.Outcome), exprs(4)), max_size=2).map(tuple),
        st.lists(st.builds(ir.OpponentRole, st.integers(0, 4), names()), max_size=2).map(tuple),
        st.lists(st.lists(st.integers(0, 5), max_size=4).map(tuple), max_size=2).map(tuple),
        comments=comments(),
    )


def playbooks() -> st.SearchStrategy[ir.Playbook]:
    """Playbooks."""
    refs = st.lists(st.builds(ir.PlayRef, names(), st.none() | numbers(nonneg=True)), max_size=4)
    return st.builds(ir.Playbook, names(), refs.map(tuple), st.sampled_from(ir.SelectionMode),
                     st.none() | names(), st.none() | exprs(4), comments=comments())


_PATH_CHARS = st.characters(codec="utf-8", exclude_categories=["Cs"])


_OUTCOME_SETS = (None, (), (ir.SkillOutcome.SUCCEEDED,), (ir.SkillOutcome.FAILED,),
                 (ir.SkillOutcome.SUCCEEDED, ir.SkillOutcome.FAILED))


def items() -> st.SearchStrategy[ir.Item]:
    """Any top-level item."""
    c = comments()
    member_lists = st.lists(names(), max_size=4).map(tuple)
    binding = st.none() | st.text(_PATH_CHARS, max_size=8) | st.sampled_from(["ball.pos", "a.b.c"])
    return st.one_of(
        st.builds(ir.Import, st.text(_PATH_CHARS, max_size=12), comments=c),
        st.builds(ir.ConstDecl, names(), exprs(6), comments=c),
        st.builds(ir.EnumDecl, _enum_names(), member_lists, comments=c),
        st.builds(ir.StateVarDecl, names(), types(), binding, st.none() | numbers(True),
                  comments=c),
        st.builds(ir.PointDecl, names(), exprs(4), comments=c),
        st.builds(ir.ZoneDecl, names(), shapes(), comments=c),
        st.builds(ir.PredicateDecl, names(), params(), st.none() | exprs(), st.none() | numbers(True),
                  comments=c),
        st.builds(ir.ConstraintDecl, names(), exprs(6), comments=c),
        st.builds(ir.SkillDecl, names(), params(), st.sampled_from(_OUTCOME_SETS), comments=c),
        st.builds(ir.TeamDecl, st.integers(0, 12), st.integers(0, 12), st.none() | numbers(True),
                  st.lists(st.builds(ir.OutsideRobot, st.integers(0, 11), names()),
                           max_size=2).map(tuple), comments=c),
        st.builds(ir.DecisionDecl, names(), params(), types(), comments=c),
        st.builds(ir.RoleTypeDecl, names(), _tactic_calls(), st.none() | exprs(3),
                  st.none() | exprs(3), comments=c),
        st.builds(ir.SettingDecl, names(), exprs(3), comments=c),
        st.builds(ir.GameStatesDecl, member_lists, comments=c),
        tactics(),
        plays(),
        playbooks(),
    )


def modules(max_items: int = 8) -> st.SearchStrategy[ir.Module]:
    """Modules of up to ``max_items`` items."""
    return st.lists(items(), max_size=max_items).map(lambda xs: ir.Module(tuple(xs)))
