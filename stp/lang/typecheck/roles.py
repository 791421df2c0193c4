"""Role checks of plays: two roles pinned to one robot (``E128``) and plays for
zero robots (``W105``).

>>> from stp.lang import ir
>>> from stp.lang.ir.program import link
>>> roles = (ir.Role(0, "a", "T", pinned_robot=1), ir.Role(1, "b", "T", pinned_robot=1))
>>> play = ir.Play("P", ir.BoolLit(True), ir.BoolLit(True), 1, 2, roles)
>>> prog, _ = link([ir.Module((play,))])
>>> [d.code for d in check_roles(prog)]
['E128']
"""

from __future__ import annotations

from stp.diagnostics import Diagnostic, Related, Severity, Span
from stp.lang import ir
from stp.lang.ir.program import Program

__all__ = ["check_roles"]


def check_roles(prog: Program) -> list[Diagnostic]:
    """``E128`` for a robot pinned by two roles of one play; ``W105`` for ``robots 0..n``."""
    diags: list[Diagnostic] = []
    for play in prog.plays.values():
        pinned: dict[int, tuple[ir.Role, Span | None]] = {}
        for role in play.roles:
            if role.pinned_robot is None:
                continue
            span = role.span or play.span
            first = pinned.get(role.pinned_robot)
            if first is not None:
                diags.append(Diagnostic(
                    "E128", Severity.ERROR, span,
                    f"roles `{first[0].name}` and `{role.name}` of play `{play.name}` are both "
                    f"pinned to robot {role.pinned_robot}",
                    check="types", notes=("help: a robot holds one role at a time; pin only one of them",),
                    related=(Related(first[1], f"`{first[0].name}` is pinned here"),)))
            else:
                pinned[role.pinned_robot] = (role, span)
        if play.min_robots == 0 and play.max_robots >= 0:
            diags.append(Diagnostic(
                "W105", Severity.WARNING, play.span,
                f"play `{play.name}` may run with zero robots (`robots 0..{play.max_robots}`)",
                check="types",
                notes=("help: a play needs at least one robot to do anything; "
                       f"write `robots 1..{max(play.max_robots, 1)}`",)))
    return diags
