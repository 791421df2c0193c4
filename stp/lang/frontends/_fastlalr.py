"""A faster driver for lark's LALR tables, for input that parses.

Lark's own LALR loop and contextual lexer pay a lot per token and per reduction
(a Token built through keyword-argument shims, a chain of wrapper callbacks per
rule, a ``Meta`` per tree). :class:`FastLALR` reuses the tables and the
per-state lexers that lark built (so tokens are the ones lark's contextual lexer
makes) but runs one tight loop that

- lexes with the state's compiled regular expression (keywords resolved the way
  lark's lexer does it, by the state's own keyword table);
- passes single-child ``?rule`` reductions through without a call;
- builds the same :class:`lark.Tree` / :class:`lark.Token` values lark builds,
  with the spans :mod:`stp.lang.frontends._syntax` gives them (first to last token of the
  rule, filtered keywords and brackets included).

It never reports errors: on anything it does not expect (a character no
terminal matches, a token the state does not accept, a grammar feature it does
not handle) it raises :class:`Bail`, and the caller parses again with lark,
which gives the exact diagnostic. Input that parses yields the tree lark would
give (``tests/lang/test_fastlalr.py`` compares them).
"""

from __future__ import annotations

from typing import Any

from lark import Lark, Token, Tree
from lark.lexer import PatternStr, UnlessCallback
from lark.parsers.lalr_analysis import Shift
from lark.tree import Meta

__all__ = ["Bail", "FastLALR"]


class Bail(Exception):
    """The fast path gives up; parse with lark instead."""


_PASS1, _INLINE, _TREE, _EXPAND1 = range(4)


class FastLALR:
    """A fast parse of ``text`` into lark's tree, for the LALR parser ``parser``
    (contextual lexer, no post-lexer, no placeholders). Raises :class:`Bail`
    when it cannot."""

    def __init__(self, parser: Lark) -> None:
        frontend = parser.parser
        opts = parser.options
        if opts.postlex is not None or opts.maybe_placeholders or opts.lexer != "contextual" \
                or opts.lexer_callbacks or opts.keep_all_tokens or opts.tree_class not in (None, Tree):
            raise Bail("unsupported lark options")
        self._lexer = frontend.lexer
        inner = frontend.parser.parser
        table = inner.parse_table
        self._states: dict[int, dict[str, tuple[Any, Any]]] = table.states
        if len(table.start_states) != 1:
            raise Bail("one start symbol expected")
        (start,) = table.start_states
        self._start = table.start_states[start]
        self._end = table.end_states[start]
        if any(isinstance(k, str) for k in inner.callbacks):
            raise Bail("terminal callbacks")
        self._conv: dict[int, dict[str, tuple[bool, Any]]] = {}
        self._plans: dict[int, tuple[Any, ...]] = {}
        self._chains: dict[tuple[int, int, str], int] = {}
        self._lex: dict[int, tuple[Any, dict[str, dict[str, str]], frozenset[str], frozenset[str]]] = {}

    # ------------------------------------------------------------------ tables

    def _plan(self, rule: Any) -> tuple[Any, ...]:
        plan = self._plans.get(id(rule))
        if plan is not None:
            return plan
        exp = rule.expansion
        keep: list[tuple[int, bool]] = []
        for i, sym in enumerate(exp):
            if sym.is_term:
                if not sym.filter_out:
                    keep.append((i, False))
            else:
                keep.append((i, sym.name.startswith("_")))
        origin = rule.origin.name
        data = rule.alias or origin
        expand1 = bool(rule.options.expand1) and not rule.alias
        if origin.startswith("_"):
            kind = _INLINE
        elif expand1 and len(exp) == 1 and keep == [(0, False)]:
            kind = _PASS1
        elif expand1:
            kind = _EXPAND1
        else:
            kind = _TREE
        simple = all(not e for _, e in keep)
        plan = (kind, len(exp), origin, str(data), tuple(i for i, _ in keep), simple, tuple(keep))
        self._plans[id(rule)] = plan
        return plan

    def _actions(self, state: int) -> dict[str, tuple[bool, Any]]:
        conv: dict[str, tuple[bool, Any]] = {}
        for sym, (action, arg) in self._states[state].items():
            conv[sym] = (True, arg) if action is Shift else (False, self._plan(arg))
        self._conv[state] = conv
        return conv

    def _lexer_of(self, state: int) -> tuple[Any, dict[str, dict[str, str]], frozenset[str], frozenset[str]]:
        basic = self._lexer.lexers[state]
        scanner = basic.scanner
        if len(scanner._mres) != 1:
            raise Bail("too many terminals for one expression")
        unless: dict[str, dict[str, str]] = {}
        for name, cb in basic.callback.items():
            if not isinstance(cb, UnlessCallback):
                raise Bail("lexer callback")
            words: dict[str, str] = {}
            for term in cb.scanner.terminals:
                if not isinstance(term.pattern, PatternStr) or term.pattern.flags:
                    raise Bail("keyword with flags")
                words.setdefault(term.pattern.value, term.name)
            unless[name] = words
        entry = (scanner._mres[0].match, unless, frozenset(basic.ignore_types),
                 frozenset(basic.newline_types))
        self._lex[state] = entry
        return entry

    # ------------------------------------------------------------------ parse

    def parse(self, text: str) -> Any:
        """The tree of ``text`` (raises :class:`Bail` if it does not parse)."""
        conv = self._conv
        lexers = self._lex
        chains = self._chains
        end_state = self._end
        states = [self._start]
        vals: list[Any] = []  # tokens and trees; a token or a tree's meta gives positions
        pos = 0
        n = len(text)
        line = 1
        line_start = 0
        str_new = str.__new__
        meta_new = Meta.__new__
        tree_new = Tree.__new__
        token_type = Token
        while True:
            st = states[-1]
            lx = lexers.get(st)
            if lx is None:
                lx = self._lexer_of(st)
            match, unless, ignore, newline_types = lx
            # -- one token (or the end)
            while True:
                if pos >= n:
                    typ = "$END"
                    break
                m = match(text, pos)
                if m is None:
                    raise Bail("no terminal matches")
                end = m.end()
                if end == pos:
                    raise Bail("empty token")
                typ = m.lastgroup
                if typ in ignore:
                    if typ in newline_types:
                        nl = text.count("\n", pos, end)
                        if nl:
                            line += nl
                            line_start = text.rindex("\n", pos, end) + 1
                    pos = end
                    continue
                value = m.group()
                if typ in unless:
                    typ = unless[typ].get(value, typ)
                break
            acts = conv.get(st)
            if acts is None:
                acts = self._actions(st)
            # -- reduce as long as the token says so, then shift it
            while True:
                act = acts.get(typ)
                if act is None:
                    raise Bail("unexpected token")
                if act[0]:
                    break
                plan = act[1]
                kind = plan[0]
                if kind == _PASS1:
                    # a chain of single-child `?rule` reductions only changes the top state
                    key = (states[-2], states[-1], typ)
                    top = chains.get(key)
                    if top is None:
                        top = self._chain(states[-2], states[-1], typ)
                        chains[key] = top
                    states[-1] = top
                else:
                    _, size, origin, data, keep, simple, keep_exp = plan
                    if size:
                        ch = vals[-size:]
                        del vals[-size:]
                        del states[-size:]
                    else:
                        ch = []
                    if simple:
                        children = [ch[i] for i in keep]
                    else:
                        # An expanded child is an inlined helper rule (`_items` of a
                        # `*`/`+` repetition) that is dropped here, so its list can be
                        # reused when it comes first: a long repetition then grows one
                        # list in place instead of being copied at every item
                        # (quadratic in the number of items).
                        children = []
                        for j, (i, expand) in enumerate(keep_exp):
                            if expand:
                                sub = ch[i].children
                                if j == 0 and type(sub) is list:
                                    children = sub
                                else:
                                    children.extend(sub)
                            else:
                                children.append(ch[i])
                    if kind == _EXPAND1 and len(children) == 1:
                        vals.append(children[0])
                    else:
                        first: Any = None
                        last: Any = None
                        for c in ch:
                            first = c if type(c) is token_type else c._meta
                            if first is not None:
                                break
                        node = tree_new(Tree)
                        node.data = data
                        node.children = children
                        if first is not None:
                            for c in reversed(ch):
                                last = c if type(c) is token_type else c._meta
                                if last is not None:
                                    break
                            meta = meta_new(Meta)
                            meta.empty = False
                            meta.line = first.line
                            meta.column = first.column
                            meta.start_pos = first.start_pos
                            meta.end_line = last.end_line
                            meta.end_column = last.end_column
                            meta.end_pos = last.end_pos
                            node._meta = meta
                        else:
                            node._meta = None
                        vals.append(node)
                    below = conv.get(states[-1])
                    if below is None:
                        below = self._actions(states[-1])
                    states.append(below[origin][1])
                if typ == "$END" and states[-1] == end_state:
                    return vals[-1]
                acts = conv.get(states[-1])
                if acts is None:
                    acts = self._actions(states[-1])
            # -- shift
            if typ == "$END":
                raise Bail("end shifted")
            col = pos - line_start + 1
            tok = str_new(token_type, value)
            tok.type = typ
            tok.value = value
            tok.start_pos = pos
            tok.line = line
            tok.column = col
            tok.end_pos = end
            if typ in newline_types and "\n" in value:
                nl = value.count("\n")
                line += nl
                line_start = pos + value.rindex("\n") + 1
                tok.end_line = line
                tok.end_column = end - line_start + 1
            else:
                tok.end_line = line
                tok.end_column = col + end - pos
            vals.append(tok)
            states.append(act[1])
            pos = end

    def _chain(self, below: int, top: int, typ: str) -> int:
        """The top state after the single-child reductions that ``typ`` causes on
        ``top`` (with ``below`` under it)."""
        gotos = self._conv.get(below) or self._actions(below)
        while True:
            acts = self._conv.get(top) or self._actions(top)
            act = acts.get(typ)
            if act is None or act[0] or act[1][0] != _PASS1:
                return top
            top = gotos[act[1][2]][1]
