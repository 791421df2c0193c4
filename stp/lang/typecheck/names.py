"""Enum-member names: a member declared in two enums (``E129``), and a member
that is also the name of a constant, point, predicate or other declaration
(``E106``). Expressions use members bare (``possession == none``), so each must
mean one thing.

>>> from stp.lang import ir
>>> from stp.lang.ir.program import link
>>> prog, _ = link([ir.Module((ir.EnumDecl("A", ("x", "none")), ir.EnumDecl("B", ("none",))))])
>>> [d.message for d in check_enum_names(prog)]
['`none` is a member of both enum `A` and enum `B`: a bare `none` would be ambiguous']
"""

from __future__ import annotations

from stp.diagnostics import Diagnostic, Related, Severity, Span
from stp.lang import ir
from stp.lang.ir.program import GAME_STATE_ENUM, Program

__all__ = ["check_enum_names"]

_KINDS = {
    ir.ConstDecl: "constant", ir.StateVarDecl: "state variable", ir.PointDecl: "point",
    ir.ZoneDecl: "zone", ir.PredicateDecl: "predicate", ir.SkillDecl: "skill",
    ir.DecisionDecl: "decision function", ir.EnumDecl: "enum", ir.GameStatesDecl: "enum",
}


def check_enum_names(prog: Program) -> list[Diagnostic]:
    """Report member names that are not unique, at the later declaration."""
    diags: list[Diagnostic] = []
    members: dict[str, tuple[str, Span | None]] = {}
    names: dict[str, tuple[str, Span | None]] = {}
    for key, decl in prog.vocabulary.items():
        span = decl.span
        if isinstance(decl, ir.EnumDecl | ir.GameStatesDecl):
            enum_name = decl.name if isinstance(decl, ir.EnumDecl) else GAME_STATE_ENUM
            for m in decl.members:
                if m in members and members[m][0] != enum_name:
                    other, first = members[m]
                    diags.append(Diagnostic(
                        "E129", Severity.ERROR, span,
                        f"`{m}` is a member of both enum `{other}` and enum `{enum_name}`: "
                        f"a bare `{m}` would be ambiguous", check="types",
                        notes=("help: rename the member in one of the enums",),
                        related=(Related(first, f"enum `{other}` declared here"),)))
                elif m in names:
                    kind, first = names[m]
                    diags.append(_dup(m, f"a member of enum `{enum_name}`", kind, span, first))
                members.setdefault(m, (enum_name, span))
        if key in members and members[key][1] is not span:
            enum_name, first = members[key]
            diags.append(_dup(key, _KINDS.get(type(decl), "name"),
                              f"a member of enum `{enum_name}`", span, first))
        names.setdefault(key, (_KINDS.get(type(decl), "name"), span))
    return diags


def _dup(name: str, kind: str, first_kind: str, span: Span | None, first: Span | None) -> Diagnostic:
    return Diagnostic(
        "E106", Severity.ERROR, span,
        f"`{name}` is declared twice: as {_article(kind)} and as {_article(first_kind)}",
        check="types", notes=("help: rename one of them",),
        related=(Related(first, "first declared here"),))


def _article(kind: str) -> str:
    return kind if kind.startswith("a member") else f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"
