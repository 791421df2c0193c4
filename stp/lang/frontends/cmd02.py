"""Front end of the ``cmd02`` dialect: the CMDragons'02 release format (``.ply``
plays and ``.plb`` weighted playbooks).

A play file::

    PLAY Two Attackers, Corner Pass      # the name: the rest of the line
    APPLICABLE offense {ball_x_gt 500}   # terms ANDed on a line, lines ORed
    DONE aborted !offense                # first matching DONE sets the outcome
    TIMEOUT 15                           # default 25 s; 0 ends once the game runs
    FIXEDROLES 1 0 2 3                   # a permutation of the roles
    OROLE 0 closest_to_ball              # opponent roles, referred to as opp<n>
    ROLE 1                               # role blocks, in priority order
    <TAB>position_for_pass {R {B 1000 0} {B 700 0} 300}
    <TAB>none                            # ends the tactic sequence

``!pred`` and ``{!pred arg}`` negate a term. Lengths, coordinates and regions
are millimetres on the 2002 field and are converted to the IR's metres and MSL
axes (see :mod:`stp.lang.frontends._cmd02_params`). The grammar is
``stp/lang/frontends/grammars/cmd02.lark``; the names get their meaning from
``stp/lang/prelude/cmd02.stp``, which every produced module imports first.

A playbook file holds ``weight<TAB>name`` lines and ``#`` comments, where name
is the base name of a ``.ply`` file in the same folder
(:func:`parse_playbook`).
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import re
from collections.abc import Callable, Iterable
from fractions import Fraction

from stp.diagnostics import Diagnostic, Span, has_errors
from stp.lang import ir
from stp.lang.frontends._cmd02_params import LENGTH_PREDICATES, TACTICS, ParamReader, length
from stp.lang.frontends._legacy import (
    comments_before,
    ensure_final_newline,
    error,
    fraction_of,
    identifier,
    number,
    warning,
)
from stp.lang.frontends._syntax import SyntaxProblem, Token, Tree, parse_text, span_of

__all__ = ["parse", "parse_playbook", "looks_like", "looks_like_playbook", "DIALECT",
           "VOCABULARY", "DEFAULT_TIMEOUT_S"]

DIALECT = "cmd02"
"""The dialect name (``--dialect cmd02``, file extensions ``.ply`` and ``.plb``)."""

VOCABULARY = "cmd02"
"""The prelude every ``cmd02`` module imports."""

DEFAULT_TIMEOUT_S = Fraction(25)
"""A play without ``TIMEOUT`` times out after 25 s, as in the release."""

_OUTCOMES = {o.value: o for o in ir.Outcome}

_WORDS = {
    "_NL": "end of line",
    "PLAY": "`PLAY`",
    "APPLICABLE": "`APPLICABLE`",
    "DONE": "`DONE`",
    "TIMEOUT": "`TIMEOUT`",
    "FIXEDROLES": "`FIXEDROLES`",
    "OROLE": "`OROLE`",
    "ROLE": "`ROLE`",
    "REST": "a play name",
    "WORD": "a word",
    "NUMBER": "a number",
    "BANG": "`!`",
}


def parse(text: str, path: str) -> tuple[ir.Module, list[Diagnostic]]:
    """Parse one ``.ply`` file into a module ``(Import("cmd02"), play)``; never
    raises on bad input (the diagnostics say what is wrong, with line:column)."""
    play, diags = _parse_play(text, path)
    items: list[ir.Item] = [ir.Import(VOCABULARY)]
    if play is not None:
        items.append(play)
    return ir.Module(tuple(items), dialect=DIALECT, path=path), diags


def _parse_play(text: str, path: str) -> tuple[ir.Play | None, list[Diagnostic]]:
    builder = _PlayBuilder(path)
    play, diags = parse_text("cmd02", ensure_final_newline(text), path, builder.start,
                             words=_WORDS)
    if play is not None:
        notes = comments_before(text, builder.first_line) if builder.first_line else ()
        if notes:
            play = dataclasses.replace(play, comments=notes + play.comments)
    return play, diags + builder.diagnostics


_PLAY_LINE = re.compile(r"^PLAY[ \t]+\S", re.M)
_CMD02_KEYS = re.compile(r"^(APPLICABLE|DONE|OROLE|FIXEDROLES)\b", re.M)
_NONE_LINE = re.compile(r"^[ \t]+none[ \t]*$", re.M)
_PLB_LINE = re.compile(r"^[ \t]*[+-]?[0-9.]+[ \t]+\S+[ \t]*$")


def looks_like(text: str) -> float:
    """How confident (0..1) that ``text`` is a cmd02 ``.ply`` play."""
    score = 0.0
    if _PLAY_LINE.search(text):
        score += 0.4
    if _CMD02_KEYS.search(text):
        score += 0.4
    if _NONE_LINE.search(text):
        score += 0.15
    return min(score, 1.0)


def looks_like_playbook(text: str) -> float:
    """How confident (0..1) that ``text`` is a cmd02 ``.plb`` playbook."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        return 0.0
    good = sum(1 for ln in lines if _PLB_LINE.match(ln))
    return 0.9 * good / len(lines)


class _PlayBuilder:
    def __init__(self, path: str) -> None:
        self.path = path
        self.diagnostics: list[Diagnostic] = []
        self.first_line: int | None = None

    def span(self, node: Tree | Token | None) -> Span | None:
        return span_of(node, self.path) if node is not None else None

    def start(self, tree: Tree) -> ir.Play:
        name: str | None = None
        raw_name: str | None = None
        applicable: list[ir.Expr] = []
        done: list[ir.DoneCond] = []
        timeout: Fraction | None = None
        timeout_span: Span | None = None
        fixed: list[tuple[int, ...]] = []
        fixed_spans: list[Span | None] = []
        oroles: list[ir.OpponentRole] = []
        roles: list[ir.Role] = []
        first_line: Tree | None = None
        for node in tree.children:
            if not isinstance(node, Tree):
                continue
            if first_line is None:
                first_line = node
                self.first_line = node.meta.line if not node.meta.empty else None
            kind = node.data
            keyword = node.children[0]
            if kind == "play_line":
                if name is not None:
                    self.diagnostics.append(error("E032", self.span(keyword),
                                                  "a second `PLAY` line: one play per file"))
                    continue
                rest = node.children[1] if len(node.children) > 1 else None
                if not isinstance(rest, Token) or not str(rest).strip():
                    raise SyntaxProblem("`PLAY` needs a name on the same line",
                                        self.span(keyword), "E032")
                raw_name = str(rest).strip()
                name = identifier(raw_name, "play")
                if node is not first_line:
                    self.diagnostics.append(error(
                        "E032", self.span(keyword), "the `PLAY` line must come first"))
            elif kind == "applicable":
                applicable.append(self.conjunction(node.children[1:], node))
            elif kind == "done":
                word = node.children[1]
                outcome = _OUTCOMES.get(str(word))
                if outcome is None:
                    close = difflib.get_close_matches(str(word), list(_OUTCOMES), n=1)
                    raise SyntaxProblem(
                        f"unknown DONE outcome `{word}`: expected succeeded, failed, "
                        f"completed or aborted", self.span(word), "E032",
                        (f"help: did you mean `{close[0]}`?",) if close else ())
                cond = self.conjunction(node.children[2:], node)
                done.append(ir.DoneCond(outcome, cond, span=self.span(node)))
            elif kind == "timeout":
                if timeout is not None:
                    self.diagnostics.append(error("E032", self.span(keyword),
                                                  "`TIMEOUT` appears twice in this play"))
                tok = node.children[1]
                timeout_span = self.span(node)
                timeout = fraction_of(str(tok), self.span(tok))
                if timeout < 0:
                    raise SyntaxProblem("a play's TIMEOUT cannot be negative", self.span(tok),
                                        "E032")
            elif kind == "fixedroles":
                fixed.append(self.permutation(node))
                fixed_spans.append(self.span(node))
            elif kind == "orole":
                idx = self.integer(node.children[1], "an opponent role number")
                oroles.append(ir.OpponentRole(idx, str(node.children[2]), span=self.span(node)))
            elif kind == "role":
                roles.append(self.role(node, len(roles), roles[0] if roles else None))
        if name is None:
            self.diagnostics.append(error(
                "E032", self.span(first_line) or Span.point(self.path, 1, 1),
                "a cmd02 play starts with a `PLAY <name>` line",
                "help: the play is named after its file"))
            name = identifier(os.path.splitext(os.path.basename(self.path))[0], "play")
        if not roles:
            raise SyntaxProblem(f"play `{name}` has no roles: expected `ROLE 1` and tactic lines",
                                self.span(tree) or Span.point(self.path, 1, 1), "E032")
        if not applicable:
            self.diagnostics.append(warning(
                "W030", self.span(first_line),
                f"play `{name}` has no APPLICABLE line, so it is never selected"))
        for k, (perm, perm_span) in enumerate(zip(fixed, fixed_spans, strict=True)):
            # The release numbers FIXEDROLES like its ROLE lines, from 1 (its play-format
            # readme shows `FIXEDROLES 1 3 4 2`); counting from 0 is accepted too. A
            # permutation of 0..n-1 contains 0 and one of 1..n contains n, so the two
            # never clash. Stored counting from 0.
            n = len(perm)
            if sorted(perm) == list(range(1, n + 1)):
                fixed[k] = perm = tuple(i - 1 for i in perm)
            if sorted(perm) != list(range(n)) or n > len(roles):
                self.diagnostics.append(error(
                    "E032", perm_span,
                    f"FIXEDROLES {' '.join(map(str, perm))} is not a permutation of the role "
                    f"numbers 1..{len(roles)} (or 0..{len(roles) - 1})",
                    "help: FIXEDROLES numbers roles like the ROLE lines, from 1, as the release "
                    "does (counting from 0 is accepted too)"))
        precondition: ir.Expr
        if not applicable:
            precondition = ir.BoolLit(False)
        elif len(applicable) == 1:
            precondition = applicable[0]
        else:
            precondition = ir.BoolOp(ir.BoolOperator.OR, tuple(applicable))
        return ir.Play(
            name=name,
            precondition=precondition,
            invariant=ir.BoolLit(True),
            min_robots=1,
            max_robots=len(roles),
            roles=tuple(roles),
            timeout_s=DEFAULT_TIMEOUT_S if timeout is None else timeout,
            done=tuple(done),
            opponent_roles=tuple(oroles),
            fixed_roles=tuple(fixed),
            span=self.span(tree),
            timeout_span=timeout_span,
            defaulted=tuple(f for f, missing in (("precondition", not applicable),
                                                 ("invariant", True), ("robots", True),
                                                 ("timeout", timeout is None)) if missing),
            comments=(f"PLAY {raw_name}",) if raw_name is not None and raw_name != name else (),
        )

    def integer(self, tok: Tree | Token, what: str) -> int:
        value = fraction_of(str(tok), self.span(tok))
        if value.denominator != 1:
            raise SyntaxProblem(f"expected {what} (a whole number), found `{tok}`",
                                self.span(tok), "E032")
        return int(value)

    def permutation(self, node: Tree) -> tuple[int, ...]:
        return tuple(self.integer(t, "a role number") for t in node.children[1:])

    # -- conditions
    def conjunction(self, terms: Iterable[Tree | Token], line: Tree) -> ir.Expr:
        exprs = [self.term(t) for t in terms if isinstance(t, Tree)]
        if not exprs:  # an empty conjunction holds, as the release evaluates it
            return ir.BoolLit(True, span=self.span(line))
        if len(exprs) == 1:
            return exprs[0]
        return ir.BoolOp(ir.BoolOperator.AND, tuple(exprs), span=self.span(line))

    def term(self, node: Tree) -> ir.Expr:
        sp = self.span(node)
        bangs = [k for k in node.children if isinstance(k, Token) and k.type == "BANG"]
        kids = [k for k in node.children if not (isinstance(k, Token) and k.type == "BANG")]
        negate = len(bangs) % 2 == 1  # `!{!pred 1}` is `pred(1)`
        word = str(kids[0])
        expr: ir.Expr
        if len(kids) > 1:
            tok = kids[1]
            value = fraction_of(str(tok), self.span(tok))
            arg = length(value, self.span(tok)) if word in LENGTH_PREDICATES \
                else number(value, self.span(tok))
            expr = ir.Call(word, (arg,), span=sp)
        else:
            expr = ir.Name(word, span=sp)
        return ir.Not(expr, span=sp) if negate else expr

    # -- roles
    def role(self, node: Tree, position: int, first: ir.Role | None) -> ir.Role:
        number_tok = node.children[1]
        num = self.integer(number_tok, "a role number")
        if first is not None:
            base = int(first.name[len("role"):])
            if num != base + position:
                self.diagnostics.append(error(
                    "E032", self.span(number_tok),
                    f"role numbers must count up in order: expected ROLE {base + position}, "
                    f"found ROLE {num}"))
        elif num not in (0, 1):
            self.diagnostics.append(error("E032", self.span(number_tok),
                                          f"the first role is ROLE 1 (or ROLE 0), found ROLE {num}"))
        tactics: list[ir.TacticCall] = []
        ended = False
        for line in node.children[2:]:
            if not isinstance(line, Tree):
                continue
            head = line.children[0]
            if str(head) == "none" and len(line.children) == 1:
                if ended:
                    continue
                ended = True
                continue
            if ended:
                self.diagnostics.append(error(
                    "E032", self.span(head),
                    f"tactic `{head}` after `none`: `none` ends ROLE {num}'s tactics",
                    "help: move it before `none`, or start a new `ROLE` block"))
                continue
            tactics.append(self.tactic(line))
        if not ended:
            self.diagnostics.append(warning(
                "W031", self.span(node.children[0]),
                f"ROLE {num}'s tactics are not ended by `none`"))
        if not tactics:
            self.diagnostics.append(error("E032", self.span(node.children[0]),
                                          f"ROLE {num} has no tactics"))
        return ir.Role(index=position, name=f"role{num}", tactics=tuple(tactics),
                       span=self.span(node))

    def tactic(self, line: Tree) -> ir.TacticCall:
        head = line.children[0]
        name = str(head)
        reader = ParamReader(line.children[1:], self.path, self.span(line))
        args: list[ir.Arg] = []
        specs = TACTICS.get(name)
        try:
            if specs is None:  # unknown tactic: the type checker reports the name
                while not reader.done():
                    args.append(ir.Arg(None, reader.generic()))
            else:
                for spec in specs:
                    if reader.done():
                        if not spec.optional:
                            raise reader.fail(
                                f"`{name}` needs its `{spec.name}` parameter ({_KIND_WORDS[spec.kind]})",
                                None, f"help: {name} takes {_signature(name)}")
                        break
                    args.append(ir.Arg(None, reader.read(spec)))
                if not reader.done():
                    raise reader.fail(f"too many parameters for `{name}`", None,
                                      f"help: {name} takes {_signature(name)}")
        except SyntaxProblem as problem:
            self.diagnostics.append(error(problem.code, problem.span, problem.message,
                                          *problem.notes))
        return ir.TacticCall(name, tuple(args), span=self.span(line))


_KIND_WORDS = {"coord": "a coordinate", "region": "a region", "length": "a length in mm",
               "int": "a whole number", "number": "a number", "word": "a word",
               "dir": "a direction"}


def _signature(name: str) -> str:
    specs = TACTICS[name]
    if not specs:
        return "no parameters"
    parts = [f"[{s.name}]" if s.optional else s.name for s in specs]
    return " ".join(parts)


# ---------------------------------------------------------------------------
# Playbooks


def parse_playbook(text: str, path: str, read: Callable[[str], str | None],
                   names: Iterable[str] | None = None) -> tuple[ir.Module, list[Diagnostic]]:
    """Parse a ``.plb`` playbook: ``weight<TAB>name`` lines and ``#`` comments.

    ``read(name)`` returns the text of ``<name>.ply`` in the playbook's folder, or
    ``None`` when there is no such file. ``names`` lists the folder's play names
    for "did you mean" suggestions (default: the ``.ply`` files next to ``path``).
    The module holds ``Import("cmd02")``, the plays, and an :class:`ir.Playbook`
    with weighted selection. Never raises on bad input."""
    diags: list[Diagnostic] = []
    plays: list[ir.Play] = []
    refs: list[ir.PlayRef] = []
    seen: set[str] = set()
    known = sorted(set(names)) if names is not None else _folder_plays(path)
    folder = os.path.dirname(path)
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        parts = line.strip().split(None, 1)
        col = indent + 1
        if len(parts) < 2:
            diags.append(error("E031", Span(path, lineno, col, lineno, len(line) + 1),
                               "a playbook line is `weight<TAB>play name`",
                               f"found `{line.strip()}`"))
            continue
        weight_text, name = parts[0], parts[1].strip()
        wspan = Span(path, lineno, col, lineno, col + len(weight_text))
        try:
            weight = fraction_of(weight_text, wspan)
        except SyntaxProblem:
            diags.append(error("E031", wspan, f"the weight `{weight_text[:20]}` is not a number"))
            continue
        if weight < 0:
            diags.append(error("E031", wspan, f"the weight {weight_text} is negative"))
            continue
        name_col = line.index(name, col - 1 + len(weight_text)) + 1
        nspan = Span(path, lineno, name_col, lineno, name_col + len(name))
        if name in seen:
            diags.append(error("E031", nspan, f"play `{name}` is listed twice"))
            continue
        seen.add(name)
        try:
            play_text = read(name)
        except (OSError, UnicodeError) as exc:
            diags.append(error("E030", nspan, f"cannot read play `{name}`: {exc}"))
            continue
        if play_text is None:
            others = [k for k in known if k != name]
            # a name that differs only in case first (`k_position` for `K_position.ply`)
            close = [k for k in others if k.lower() == name.lower()] or \
                difflib.get_close_matches(name, others, n=1)
            diags.append(error(
                "E030", nspan, f"no play `{name}`: there is no `{name}.ply` next to the playbook",
                *((f"help: did you mean `{close[0]}`?",) if close else ())))
            continue
        play, play_diags = _parse_play(play_text, os.path.join(folder, name + ".ply"))
        diags.extend(play_diags)
        if play is None or has_errors(play_diags):
            continue
        plays.append(play)
        refs.append(ir.PlayRef(play.name, weight, span=nspan))
    book = ir.Playbook(identifier(os.path.splitext(os.path.basename(path))[0]), tuple(refs),
                       selection=ir.SelectionMode.WEIGHTS, span=Span.point(path, 1, 1))
    items: list[ir.Item] = [ir.Import(VOCABULARY), *plays, book]
    return ir.Module(tuple(items), dialect=DIALECT, path=path), diags


def _folder_plays(path: str) -> list[str]:
    try:
        entries = os.listdir(os.path.dirname(path) or ".")
    except OSError:
        return []
    return sorted(os.path.splitext(e)[0] for e in entries if e.endswith(".ply"))
