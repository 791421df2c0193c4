"""Front end of the ``cmd`` dialect: the CMDragons play format of the paper's
Table 1.

Header lines ``PRECOND``, ``INVARIANT`` (or ``INVARIANTS``), ``NUMROBOTS min max``
and optionally ``TIMEOUT seconds`` and a name line (``PLAY name`` or a bare name;
without one the play takes its file's base name), then ``ROLE n`` blocks. A
role's first line is its role type with an optional zone parameter
(``AttackerAssist front_center``: the AttackerAssist searches its pass position
in the region ``front_center``); further lines are tactics with parameters (names,
numbers, ``{x, y}`` points) that replace the role type's own tactic sequence.
The grammar is ``stp/lang/frontends/grammars/cmd.lark``; the names get their meaning from
``stp/lang/prelude/cmd.stp``, which every produced module imports first.

>>> module, diags = parse("PRECOND offense\\nROLE 0\\n  Goalkeeper\\n", "plays/keep.cmd")
>>> [(p.name, len(p.roles)) for p in module.of_type(ir.Play)], diags
([('keep', 1)], [])
"""

from __future__ import annotations

import dataclasses
import re
from fractions import Fraction

from stp.diagnostics import Diagnostic, Span
from stp.lang import ir
from stp.lang.frontends._legacy import (
    ExprBuilder,
    base_name,
    comments_before,
    ensure_final_newline,
    error,
    fraction_of,
    identifier,
    integer_of,
)
from stp.lang.frontends._syntax import SyntaxProblem, Tree, parse_text, span_between

__all__ = ["parse", "looks_like", "DIALECT", "VOCABULARY"]

DIALECT = "cmd"
"""The dialect name (``--dialect cmd``, file extension ``.cmd``)."""

VOCABULARY = "cmd"
"""The prelude every ``cmd`` module imports."""

_WORDS = {
    "_NL": "end of line",
    "PLAY": "`PLAY`",
    "PRECOND": "`PRECOND`",
    "INVARIANT": "`INVARIANT`",
    "INVARIANTS": "`INVARIANTS`",
    "NUMROBOTS": "`NUMROBOTS`",
    "TIMEOUT": "`TIMEOUT`",
    "ROLE": "`ROLE`",
    "REST": "a play name",
    "NAME": "a name",
    "INT": "an integer",
    "CMPOP": "a comparison",
}


def parse(text: str, path: str) -> tuple[ir.Module, list[Diagnostic]]:
    """Parse a ``cmd`` file into a module ``(Import("cmd"), play)``; never raises on
    bad input (the diagnostics say what is wrong, with line:column)."""
    builder = _Builder(path)
    result, diags = parse_text("cmd", ensure_final_newline(text), path, builder.start,
                               words=_WORDS)
    items: list[ir.Item] = [ir.Import(VOCABULARY)]
    if result is not None:
        notes = comments_before(text, builder.first_line) if builder.first_line else ()
        if notes:
            result = dataclasses.replace(result, comments=notes + result.comments)
        items.append(result)
    return ir.Module(tuple(items), dialect=DIALECT, path=path), diags + builder.diagnostics


_ROLE_LINE = re.compile(r"^ROLE[ \t]+\d+[ \t]*$", re.M)


def looks_like(text: str) -> float:
    """How confident (0..1) that ``text`` is a ``cmd`` play file."""
    roles = bool(_ROLE_LINE.search(text))
    if re.search(r"^(APPLICABLE|DONE)\b", text, re.M) or re.search(r"^[ \t]*none[ \t]*$", text, re.M):
        return 0.1 if roles else 0.0  # the 2002 format
    header = re.search(r"^(PRECOND|INVARIANTS?|NUMROBOTS)\b", text, re.M)
    if roles and header:
        return 0.95
    if re.search(r"^NUMROBOTS[ \t]+\d+[ \t]+\d+", text, re.M):
        return 0.8
    if roles:
        return 0.5
    return 0.0


class _Builder:
    def __init__(self, path: str) -> None:
        self.path = path
        self.x = ExprBuilder(path)
        self.diagnostics: list[Diagnostic] = []
        self.first_line: int | None = None

    def start(self, tree: Tree) -> ir.Play:
        name: str | None = None
        raw_name: str | None = None
        pre: ir.Expr | None = None
        inv: ir.Expr | None = None
        count: tuple[int, int] | None = None
        timeout: Fraction | None = None
        roles: list[ir.Role] = []
        seen: set[str] = set()
        robots_span: Span | None = None
        timeout_span: Span | None = None
        for node in tree.children:
            if not isinstance(node, Tree):
                continue
            if self.first_line is None and not node.meta.empty:
                self.first_line = node.meta.line
            kind = node.data
            if kind == "role":
                roles.append(self.role(node, len(roles)))
                continue
            keyword = node.children[0]
            if kind in seen or (kind in ("play_name", "bare_name") and
                                {"play_name", "bare_name"} & seen):
                self.diagnostics.append(error("E032", self.x.span(keyword),
                                              f"`{keyword}` appears twice in this play"))
            seen.add(kind)
            if kind == "play_name":
                raw_name = str(node.children[1]).strip()
                name = identifier(raw_name, "play")
            elif kind == "bare_name":
                name = str(keyword)
            elif kind == "precond":
                pre = self.x.expr(node.children[1])
            elif kind == "invariant":
                inv = self.x.expr(node.children[1])
            elif kind == "numrobots":
                robots_span = self.x.span(node)
                lo = integer_of(str(node.children[1]), self.x.span(node.children[1]))
                hi = integer_of(str(node.children[2]), self.x.span(node.children[2]))
                if lo > hi:
                    self.diagnostics.append(error(
                        "E032", self.x.span(node),
                        f"NUMROBOTS {lo} {hi}: the minimum is larger than the maximum"))
                count = (lo, hi)
            elif kind == "timeout":
                timeout_span = self.x.span(node)
                timeout = fraction_of(str(node.children[1]), self.x.span(node.children[1]))
        if not roles:
            raise SyntaxProblem("the play has no roles: expected `ROLE 0` and a role type",
                                self.x.span(tree), "E032")
        lo, hi = count if count is not None else (1, len(roles))
        defaulted = tuple(f for f, given in (("precondition", pre), ("invariant", inv),
                                             ("robots", count)) if given is None)
        return ir.Play(
            name=name if name is not None else base_name(self.path),
            precondition=pre if pre is not None else ir.BoolLit(True),
            invariant=inv if inv is not None else ir.BoolLit(True),
            min_robots=lo,
            max_robots=hi,
            roles=tuple(roles),
            timeout_s=timeout,
            span=self.x.span(tree),
            robots_span=robots_span,
            timeout_span=timeout_span,
            defaulted=defaulted,
            comments=(f"PLAY {raw_name}",) if raw_name is not None and raw_name != name else (),
        )

    def role(self, node: Tree, position: int) -> ir.Role:
        number_tok = node.children[1]
        index = integer_of(str(number_tok), self.x.span(number_tok), "a role number")
        if index != position:
            self.diagnostics.append(error(
                "E032", self.x.span(number_tok),
                f"role numbers must count up from 0 in order: expected ROLE {position}, "
                f"found ROLE {index}"))
        lines = [c for c in node.children[2:] if isinstance(c, Tree)]
        first = lines[0]
        role_type = str(first.children[0])
        params = [c for c in first.children[1:] if c is not None]
        zone: ir.Expr | None = None
        if len(params) > 1:
            raise SyntaxProblem(
                f"a role line takes a role type and at most one zone, found {len(params)} "
                f"parameters after `{role_type}`", self.x.span(first), "E032",
                ("help: put tactics with parameters on the lines after the role type",))
        if params:
            zone = self.x.expr(params[0])
        tactics = tuple(self.tactic(line) for line in lines[1:])
        # The span starts at the role type word (what the checker reports about a role).
        return ir.Role(index=index, name=f"role{index}", role_type=role_type, tactics=tactics,
                       zone=zone, span=span_between(self.x.span(first.children[0]),
                                                    self.x.span(lines[-1])))

    def tactic(self, line: Tree) -> ir.TacticCall:
        head = line.children[0]
        args = tuple(ir.Arg(None, self.x.expr(p), span=self.x.span(p))
                     for p in line.children[1:] if p is not None)
        return ir.TacticCall(str(head), args, span=self.x.span(line))
