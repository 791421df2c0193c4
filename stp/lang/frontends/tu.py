"""Front end of the ``tu`` dialect: the Tech United play format of the paper's
Table 2.

A play is a name line, ``PRECOND``, ``INVARIANTS`` (or ``INVARIANT``), then
``role[i]`` blocks of indented lines: the role type, the target position used
for role assignment, and an optional zone that bounds the role's positioning.
Several plays may follow each other in one file. The grammar is
``stp/lang/frontends/grammars/tu.lark``; the names get their meaning from the vocabulary
``stp/lang/prelude/tu.stp``, which every produced module imports first.

The bare integer conjunct of Table 2 (``&& 4``) is kept as an
:class:`~stp.lang.ir.NumLit` operand; the vocabulary's setting
``bare_int_in_condition`` tells the type checker how to read it.

>>> module, diags = parse("P\\nPRECOND ourBall\\nrole[0]\\n  Goalkeeper\\n  GOAL\\n", "p.tu")
>>> [p.name for p in module.of_type(ir.Play)], diags
(['P'], [])
"""

from __future__ import annotations

import dataclasses
import re

from stp.diagnostics import Diagnostic
from stp.lang import ir
from stp.lang.frontends._legacy import (
    ExprBuilder,
    base_name,
    comments_before,
    ensure_final_newline,
    error,
    integer_of,
)
from stp.lang.frontends._syntax import SyntaxProblem, Token, Tree, parse_text, span_between

__all__ = ["parse", "looks_like", "DIALECT", "VOCABULARY"]

DIALECT = "tu"
"""The dialect name (``--dialect tu``, file extension ``.tu``)."""

VOCABULARY = "tu"
"""The prelude every ``tu`` module imports."""

_WORDS = {
    "_NL": "end of line",
    "_NL_IND": "an indented line",
    "PRECOND": "`PRECOND`",
    "INVARIANTS": "`INVARIANTS`",
    "INVARIANT": "`INVARIANT`",
    "ROLE": "`role[i]`",
    "NAME": "a name",
    "INT": "a role number",
    "CMPOP": "a comparison",
}


def parse(text: str, path: str) -> tuple[ir.Module, list[Diagnostic]]:
    """Parse a ``tu`` file into a module ``(Import("tu"), plays...)``; never raises
    on bad input (the diagnostics say what is wrong, with line:column)."""
    builder = _Builder(path)
    result, diags = parse_text("tu", ensure_final_newline(text), path, builder.start,
                               words=_WORDS)
    items: list[ir.Item] = [ir.Import(VOCABULARY)]
    if result is not None:
        for play in result:
            notes = comments_before(text, play.span.line) if play.span is not None else ()
            items.append(dataclasses.replace(play, comments=notes) if notes else play)
    diags = diags + builder.diagnostics
    return ir.Module(tuple(items), dialect=DIALECT, path=path), diags


_ROLE_LINE = re.compile(r"^role\[\d+\][ \t]*$", re.M)
_HEADER = re.compile(r"^(PRECOND|INVARIANTS?)\b", re.M)


def looks_like(text: str) -> float:
    """How confident (0..1) that ``text`` is a ``tu`` play file."""
    roles = len(_ROLE_LINE.findall(text))
    headers = len(_HEADER.findall(text))
    if roles and headers:
        return 0.95
    if roles:
        return 0.7
    if re.search(r"^INVARIANTS\b", text, re.M):
        return 0.5
    return 0.0


class _Builder:
    def __init__(self, path: str) -> None:
        self.path = path
        self.x = ExprBuilder(path)
        self.diagnostics: list[Diagnostic] = []

    def start(self, tree: Tree) -> list[ir.Play]:
        plays = []
        names: set[str] = set()
        for node in tree.children:
            if isinstance(node, Tree):
                play = self.play(node)
                if play.name in names:
                    self.diagnostics.append(error(
                        "E032", play.span, f"a second play named `{play.name}` in this file"))
                names.add(play.name)
                plays.append(play)
        if not plays:
            raise SyntaxProblem("no play found: expected a name line, `PRECOND` or `role[0]`",
                                None, "E032")
        return plays

    def play(self, node: Tree) -> ir.Play:
        name: str | None = None
        pre: ir.Expr | None = None
        inv: ir.Expr | None = None
        roles: list[ir.Role] = []
        for child in node.children:
            if not isinstance(child, Tree):
                continue
            if child.data == "name_line":
                name = str(child.children[0])
            elif child.data in ("precond", "invariant"):
                keyword = child.children[0]
                expr = self.x.expr(child.children[1])
                if child.data == "precond":
                    if pre is not None:
                        self._duplicate(keyword)
                    pre = expr
                else:
                    if inv is not None:
                        self._duplicate(keyword)
                    inv = expr
            elif child.data == "role":
                roles.append(self.role(child, len(roles)))
        if name is None:
            name = base_name(self.path)
        span = self.x.span(node)
        return ir.Play(
            name=name,
            precondition=pre if pre is not None else ir.BoolLit(True),
            invariant=inv if inv is not None else ir.BoolLit(True),
            min_robots=1,
            max_robots=len(roles),
            roles=tuple(roles),
            span=span,
            defaulted=tuple(f for f, given in (("precondition", pre), ("invariant", inv),
                                               ("robots", None)) if given is None),
        )

    def _duplicate(self, keyword: Tree | Token) -> None:
        self.diagnostics.append(error("E032", self.x.span(keyword),
                                      f"`{keyword}` appears twice in this play",
                                      "help: combine the conditions with `&&`"))

    def role(self, node: Tree, position: int) -> ir.Role:
        kids = [c for c in node.children if c is not None]
        # ROLE "[" INT "]" NAME expr expr?
        number_tok = kids[1]
        index = integer_of(str(number_tok), self.x.span(number_tok), "a role number")
        if index != position:
            self.diagnostics.append(error(
                "E032", self.x.span(number_tok),
                f"role numbers must count up from 0 in order: expected role[{position}], "
                f"found role[{index}]"))
        role_type = str(kids[2])
        target = self.x.expr(kids[3])
        zone = self.x.expr(kids[4]) if len(kids) > 4 else None
        # The role's span starts at its type word: what the checker reports about a
        # role (an unknown role type above all) is about that word, not `role[i]`.
        span = span_between(self.x.span(kids[2]), self.x.span(kids[-1]))
        return ir.Role(index=index, name=f"role{index}", role_type=role_type, target=target,
                       zone=zone, span=span)
