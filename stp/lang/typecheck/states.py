"""Tactic-state checks: events awaited ``to me`` that are never addressed to a
role (``W106``) and terminal states with outgoing transitions (``W107``).

>>> from stp.lang import ir
>>> from stp.lang.ir.program import link
>>> s = ir.TacticState("s", emits=(ir.Emit("go"),), transitions=(
...     ir.Transition(ir.OnEvent("go", to_me=True), "done"),))
>>> t = ir.Tactic("T", (), "s", (s, ir.TacticState("done", terminal=ir.TerminalKind.SUCCESS)))
>>> prog, _ = link([ir.Module((t,))])
>>> [d.code for d in check_states(prog)]
['W106']
"""

from __future__ import annotations

from stp.diagnostics import Diagnostic, Severity, Span
from stp.lang import ir
from stp.lang.ir.program import Program

__all__ = ["check_states"]


def check_states(prog: Program) -> list[Diagnostic]:
    """``W106`` and ``W107`` over every tactic of the program."""
    diags: list[Diagnostic] = []
    with_arg: dict[str, bool] = {}
    to_me: list[tuple[str, Span | None]] = []
    for t in prog.tactics.values():
        for st in t.states:
            for em in st.emits:
                with_arg[em.event] = with_arg.get(em.event, False) or em.arg is not None
            for tr in st.transitions:
                trig = tr.trigger
                if isinstance(trig, ir.OnEvent) and trig.to_me:
                    to_me.append((trig.event, trig.span or tr.span or st.span or t.span))
            if st.terminal is not None and st.transitions:
                tr = st.transitions[0]
                diags.append(Diagnostic(
                    "W107", Severity.WARNING, tr.span or st.span or t.span,
                    f"{st.terminal.value} state `{st.name}` of tactic `{t.name}` has outgoing "
                    "transitions; they never fire, because the tactic ends on entering it",
                    check="types",
                    notes=(f"help: remove the transitions, or drop `{st.terminal.value}` to make "
                           "it an ordinary state",)))
    for event, span in to_me:
        if with_arg.get(event) is False:
            diags.append(Diagnostic(
                "W106", Severity.WARNING, span,
                f"event `{event}` is awaited `to me`, but every `emit {event}` is without a role, "
                "so it is never addressed to this robot",
                check="types",
                notes=(f"help: emit it with the receiving role, `emit {event}(r)`, or wait for "
                       f"`on {event}` from any sender",)))
    return diags
