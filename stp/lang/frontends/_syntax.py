"""Shared parsing machinery for every front end (the only module that imports lark).

A front end ships its grammar as ``stp/lang/frontends/grammars/<name>.lark`` and calls
:func:`parse_text` with a function that turns lark's tree into IR. This module

- parses with :class:`~stp.lang.frontends._fastlalr.FastLALR` (lark's tables, a faster loop;
  the same trees), and with lark itself when that gives up (lark words the errors).
  ``STP_NO_FAST_PARSE=1`` switches the fast path off (``make test`` runs the
  language tests once that way, so that a lark upgrade cannot silently change
  what parses);
- makes every keyword end at a word boundary (:func:`keyword_boundaries`): a
  keyword is a terminal that only matches whole words, so ``prewe_have_ball`` is
  one name (and an error where a clause is expected), never ``pre we_have_ball``;
- builds each LALR parser once per process (lazily), with source positions on
  every tree node (``meta``), and caches its tables on disk,
  keyed by the grammar's content, the lark version and the Python version
  (``$STP_CACHE_DIR``, else ``$XDG_CACHE_HOME/stp``, else ``~/.cache/stp``; an
  unwritable or corrupt cache is ignored);
- turns lark's ``UnexpectedToken`` / ``UnexpectedCharacters`` / ``UnexpectedEOF``
  into a :class:`~stp.diagnostics.Diagnostic` with a :class:`~stp.diagnostics.Span`
  and a message in words (``expected a number or a name, found `)```);
- unwraps lark's ``VisitError``: a tree-to-IR function reports a problem by raising
  :class:`SyntaxProblem`, which becomes a diagnostic;
- reports input nested too deeply for the tree walk (``RecursionError``) as a
  diagnostic instead of crashing.

Diagnostic codes made here (``check="syntax"``):

- ``E010`` unexpected token (``expected ..., found ...``)
- ``E011`` unexpected character
- ``E012`` unexpected end of input
- ``E013`` input nested too deeply
- ``E014`` a construct that parses but is malformed (raised by a front end via
  :class:`SyntaxProblem`, for example an integer bound written as ``1.5``)
"""

from __future__ import annotations

import gc
import hashlib
import logging
import os
import re
import sys
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar

import lark
from lark import Lark, Token, Tree
from lark.exceptions import (
    UnexpectedCharacters,
    UnexpectedEOF,
    UnexpectedInput,
    UnexpectedToken,
    VisitError,
)

from stp.diagnostics import Diagnostic, Severity, Span
from stp.lang.frontends._fastlalr import Bail, FastLALR

__all__ = [
    "SyntaxProblem",
    "get_parser",
    "grammar_text",
    "parse_text",
    "span_of",
    "span_between",
    "lark_error_to_diagnostic",
    "exception_to_diagnostic",
    "describe_terminal",
    "keyword_boundaries",
    "keyword_words",
    "Groups",
    "cache_dir",
    "fast_parse_disabled",
    "Token",
    "Tree",
    "CODE_UNEXPECTED_TOKEN",
    "CODE_UNEXPECTED_CHAR",
    "CODE_UNEXPECTED_EOF",
    "CODE_TOO_DEEP",
    "CODE_MALFORMED",
]

CODE_UNEXPECTED_TOKEN = "E010"
CODE_UNEXPECTED_CHAR = "E011"
CODE_UNEXPECTED_EOF = "E012"
CODE_TOO_DEEP = "E013"
CODE_MALFORMED = "E014"

_CHECK = "syntax"

T = TypeVar("T")


class SyntaxProblem(Exception):
    """Raised by a tree-to-IR function for input that parses but is malformed.
    :func:`parse_text` turns it into an ``E014`` diagnostic (or ``code``)."""

    def __init__(self, message: str, span: Span | None, code: str = CODE_MALFORMED,
                 notes: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.code = code
        self.notes = notes


# ---------------------------------------------------------------------------
# Parser construction and caching


def cache_dir() -> Path:
    """Where derived data of shipped files (parser tables) is cached."""
    env = os.environ.get("STP_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg else Path.home() / ".cache"
    return base / "stp"


def grammar_text(name: str) -> str:
    """The text of the packaged grammar ``stp/lang/frontends/grammars/<name>.lark``."""
    return (resources.files("stp.lang.frontends") / "grammars" / f"{name}.lark").read_text(encoding="utf-8")


_PARSERS: dict[tuple[str, str], Lark] = {}


_WORD_END = r"(?![A-Za-z0-9_])"
_KEYWORD_PRIORITY = 1  # above lark's default 0: a whole keyword wins over a name
_LEXER_EDITION = "keywords-at-word-boundaries-2"  # part of the table cache's key
_WORD_TERMINALS = ("NAME", "WORD")  # the grammars' name terminal (cmd02 says WORD)


def keyword_boundaries(term: Any) -> None:
    """Make a choice of keywords (``"success" | "failure"``, a regular expression
    to lark) match only a whole word, tried before the name terminal. Used as
    lark's ``edit_terminals``; single keywords are handled by :func:`_word_lexer`."""
    from lark.lexer import PatternRE

    pattern = term.pattern
    if type(pattern).__name__ != "PatternRE" or pattern.flags:
        return
    m = _WORD_CHOICE.fullmatch(pattern.value)
    if m is None:
        return
    term.pattern = PatternRE(f"(?:{m.group(1)}){_WORD_END}", ())
    term.priority = _KEYWORD_PRIORITY


_WORD_CHOICE = re.compile(r"\(\?:([A-Za-z_][A-Za-z_0-9]*(?:\|[A-Za-z_][A-Za-z_0-9]*)*)\)")
_KEYWORD_RE = re.compile(r"\(\?:([A-Za-z_0-9|]+)\)" + re.escape(_WORD_END))


def _keyword_of(term: Any) -> tuple[str, ...]:
    pattern = term.pattern
    if type(pattern).__name__ == "PatternStr":
        value = pattern.value
        return (value,) if value.isidentifier() and value.isascii() and not pattern.flags else ()
    m = _KEYWORD_RE.fullmatch(pattern.value)
    return tuple(m.group(1).split("|")) if m else ()


def keyword_words(parser: Lark, name: str) -> tuple[str, ...]:
    """The words of keyword terminal ``name`` (``("pre",)``), or ``()`` when it is
    not a keyword."""
    try:
        term = parser.get_terminal(name)
    except (KeyError, AttributeError):
        return ()
    return _keyword_of(term)


def _word_lexer(parser: Lark) -> None:
    """Replace ``parser``'s contextual lexer by one in which every parser state that
    accepts a keyword also lexes names. Lark's lexer folds a keyword into the name
    terminal where both are expected (a whole word is a name unless it is the
    keyword), but where only keywords are expected it matches a keyword as a
    prefix: ``prewe_have_ball`` was ``pre we_have_ball``. With the name terminal
    there too, the whole word is read, and a word that is no keyword is an error
    at the word (with a suggestion, see :func:`_keyword_diagnostic`). Tokens are
    otherwise the same, so is the cost."""
    from lark.lexer import ContextualLexer

    frontend = parser.parser
    conf = frontend.lexer_conf
    names = {t.name for t in conf.terminals}
    word = next((w for w in _WORD_TERMINALS if w in names), None)
    if word is None:
        return
    keywords = {t.name for t in conf.terminals if _keyword_of(t)}
    table = frontend.parser.parser.parse_table
    states: dict[int, Collection[str]] = {}
    for idx, actions in table.states.items():
        accepts = list(actions)
        if word not in actions and not keywords.isdisjoint(actions):
            accepts.append(word)
        states[idx] = accepts
    frontend.lexer = ContextualLexer(conf, states)


def _cache_file(name: str, text: str, start: str) -> str | None:
    key = "\0".join((text, start, lark.__version__, str(sys.version_info[:2]), _LEXER_EDITION))
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:20]
    directory = cache_dir()
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    if not os.access(directory, os.W_OK | os.X_OK):
        return None
    return str(directory / f"{name}-{start}-{digest}.lark-cache")


def get_parser(name: str, start: str = "start") -> Lark:
    """The LALR parser of grammar ``name`` (built once per process, tables cached
    on disk when possible). Parsers keep positions (``propagate_positions``)."""
    key = (name, start)
    parser = _PARSERS.get(key)
    if parser is not None:
        return parser
    text = grammar_text(name)
    # Positions are propagated by _install_positions (the same spans as lark's
    # propagate_positions=True for these grammars, at a third of the cost).
    options: dict[str, Any] = dict(
        parser="lalr", start=start, propagate_positions=False, maybe_placeholders=False,
        edit_terminals=keyword_boundaries,
    )
    lark_logger = logging.getLogger("lark")
    old_level = lark_logger.level
    lark_logger.setLevel(logging.CRITICAL + 1)  # a broken cache is not the user's problem
    try:
        cache = _cache_file(name, text, start)
        try:
            parser = Lark(text, cache=cache if cache else False, **options)
        except Exception:  # a corrupt or unreadable cache file: build from scratch
            parser = Lark(text, **options)
    finally:
        lark_logger.setLevel(old_level)
    _word_lexer(parser)
    _install_positions(parser)
    _PARSERS[key] = parser
    return parser


_FAST: dict[tuple[str, str], FastLALR | None] = {}


def _fast_parser(name: str, start: str, parser: Lark) -> FastLALR | None:
    """The fast driver of ``parser`` (None if it does not support the grammar)."""
    key = (name, start)
    if fast_parse_disabled():
        return None
    if key not in _FAST:
        try:
            _FAST[key] = FastLALR(parser)
        except Bail:
            _FAST[key] = None
    return _FAST[key]


def fast_parse_disabled() -> bool:
    """Whether ``$STP_NO_FAST_PARSE`` switches the fast LALR driver off (any value
    but empty or ``0``): every file is then parsed by lark's own loop."""
    return os.environ.get("STP_NO_FAST_PARSE", "") not in ("", "0")


def _install_positions(parser: Lark) -> None:
    """Give every tree node built by ``parser`` a ``meta`` spanning from its first to
    its last token (filtered keywords and brackets included). Lark's own
    ``propagate_positions`` does this on every reduction, inlined ones too; here only
    new nodes pay, which matters for large files."""
    callbacks: dict[Any, Callable[[list[Any]], Any]] = parser.parser.parser.parser.callbacks
    for rule, callback in list(callbacks.items()):
        callbacks[rule] = _positioned(callback)


def _first_meta(children: Iterable[Any]) -> Any:
    for c in children:
        if type(c) is Token:
            return c
        if isinstance(c, Tree):
            m = c._meta
            if m is not None and not m.empty:
                return m
    return None


def _positioned(callback: Callable[[list[Any]], Any]) -> Callable[[list[Any]], Any]:
    def build(children: list[Any]) -> Any:
        res = callback(children)
        if type(res) is Tree and res._meta is None:
            first = _first_meta(children)
            if first is not None:
                last = _first_meta(reversed(children))
                meta = res.meta
                meta.line, meta.column, meta.start_pos = first.line, first.column, first.start_pos
                meta.end_line, meta.end_column = last.end_line, last.end_column
                meta.end_pos = last.end_pos
                meta.empty = False
        return res
    return build


# ---------------------------------------------------------------------------
# Spans


def span_of(node: Tree | Token | Any, file: str) -> Span | None:
    """The span of a lark tree (from its ``meta``) or token; ``None`` when the tree
    covers no tokens."""
    if isinstance(node, Token):
        if node.line is None or node.column is None:
            return None
        end_line = node.end_line if node.end_line is not None else node.line
        end_col = node.end_column if node.end_column is not None else node.column + len(node)
        return Span(file, node.line, node.column, end_line, end_col)
    if isinstance(node, Tree):
        meta = node.meta
        if getattr(meta, "empty", True):
            return None
        return Span(file, meta.line, meta.column, meta.end_line, meta.end_column)
    return None


def span_between(first: Span | None, last: Span | None) -> Span | None:
    """The span from the start of ``first`` to the end of ``last``."""
    if first is None:
        return last
    if last is None:
        return first
    return Span(first.file, first.line, first.column, last.end_line, last.end_column)


# ---------------------------------------------------------------------------
# Error messages in words

_WORDS: dict[str, str] = {
    "NAME": "a name",
    "CNAME": "a name",
    "IDENT": "a name",
    "WORD": "a word",
    "NUMBER": "a number",
    "SIGNED_NUMBER": "a number",
    "INT": "an integer",
    "DECIMAL": "a number",
    "FLOAT": "a number",
    "STRING": "a string",
    "ESCAPED_STRING": "a string",
    "SYMBOL": "a symbol",
    "NEWLINE": "end of line",
    "_NEWLINE": "end of line",
    "_NL": "end of line",
    "NL": "end of line",
    "COMMENT": "a comment",
    "$END": "end of file",
    "_INDENT": "an indented line",
    "_DEDENT": "the end of an indented block",
}


def describe_terminal(parser: Lark, name: str, words: Mapping[str, str] | None = None) -> str:
    """A terminal in words: `` `(` `` for fixed strings, ``a number`` for patterns."""
    if words and name in words:
        return words[name]
    if name in _WORDS:
        return _WORDS[name]
    try:
        term = parser.get_terminal(name)
    except (KeyError, AttributeError):
        term = None
    if term is not None and type(term.pattern).__name__ == "PatternStr":
        return f"`{term.pattern.value}`"
    kws = keyword_words(parser, name)
    if kws:
        return " or ".join(f"`{w}`" for w in kws)
    return "a " + name.strip("_").lower().replace("_", " ")


def _describe_found(token: Token, words: Mapping[str, str] | None) -> str:
    if token.type == "$END" or token.type == "<EOF>":
        return "end of file"
    if words and token.type in words and not str(token).strip():
        return words[token.type]
    text = str(token)
    if not text.strip():
        return "end of line" if "\n" in text else "whitespace"
    if len(text) > 30:
        text = text[:27] + "..."
    return f"`{text}`"


def _join_alternatives(items: list[str]) -> str:
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " or " + items[-1]


Groups = Sequence[tuple[str, frozenset[str], frozenset[str]]]
"""``(word, required, members)``: when every terminal of ``required`` is expected,
the expected ``members`` are described together as ``word`` (``an expression``)."""


def _expected_words(parser: Lark, expected: Iterable[str], words: Mapping[str, str] | None,
                    groups: Groups = ()) -> list[str]:
    names = set(expected)
    described: set[str] = set()
    for word, required, members in groups:
        if required <= names:
            names -= members
            described.add(word)
    described |= {describe_terminal(parser, n, words) for n in names}
    # Classes of tokens ("a name") first, then fixed strings, alphabetically.
    return sorted(described, key=lambda s: (s.startswith("`"), s))


_MAX_LISTED = 6


def _expected_clause(alternatives: list[str]) -> tuple[str, tuple[str, ...]]:
    if not alternatives:
        return "", ()
    if len(alternatives) <= _MAX_LISTED + 1:
        return "expected " + _join_alternatives(alternatives), ()
    shown = alternatives[:_MAX_LISTED]
    return (
        "expected " + ", ".join(shown) + f" or one of {len(alternatives) - len(shown)} more",
        ("expected one of: " + ", ".join(alternatives),),
    )


def _line_col_after(text: str) -> tuple[int, int]:
    line = text.count("\n") + 1
    col = len(text) - (text.rfind("\n") + 1) + 1
    return line, col


_IDENT_RE = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")
_OPERATORS = frozenset({"&&", "||", "!", "<", "<=", ">", ">=", "==", "!=", "+", "-", "*", "/",
                        "in"})
_EXPECTS_EXPR = frozenset({"(", ",", "=", "{", ":"})


def _all_keywords(parser: Lark) -> frozenset[str]:
    return frozenset(w for t in parser.terminals for w in keyword_words(parser, t.name))


def _keyword_diagnostic(exc: UnexpectedToken, file: str, text: str, parser: Lark,
                        expected: Iterable[str], clause: str,
                        reserved: frozenset[str]) -> Diagnostic | None:
    """A better message for an error that involves a keyword: a keyword used as a
    name after a dangling operator (``inv a && role 0 ...``), a misspelt or long
    form of a keyword (``invariant``, ``timeout30``) where one is expected, or a
    keyword run into the next word at the start of a line (``PRECONDx``)."""
    from stp.lang.keywords import suggest_keyword

    token = exc.token
    stack = getattr(getattr(exc, "state", None), "value_stack", None) or []
    prev = stack[-1] if stack and type(stack[-1]) is Token else None
    if prev is not None and prev.type in ("NAME", "WORD") and str(prev) in reserved:
        before = stack[-2] if len(stack) > 1 and type(stack[-2]) is Token else None
        word = str(prev)
        help_ = (f"help: `{word}` is a keyword; it cannot be a name",)
        if before is not None and str(before) in _OPERATORS:
            return Diagnostic(
                CODE_UNEXPECTED_TOKEN, Severity.ERROR, span_of(before, file) or Span.point(file, 1, 1),
                f"`{before}` has no right operand: `{word}` is a keyword and starts the next clause",
                check=_CHECK, notes=help_)
        if before is not None and (str(before) in _EXPECTS_EXPR or str(before) in reserved):
            return Diagnostic(
                CODE_UNEXPECTED_TOKEN, Severity.ERROR, span_of(prev, file) or Span.point(file, 1, 1),
                f"expected an expression after `{before}`, found the keyword `{word}`",
                check=_CHECK, notes=help_)
        return Diagnostic(CODE_UNEXPECTED_TOKEN, Severity.ERROR,
                          span_of(prev, file) or Span.point(file, 1, 1),
                          f"`{word}` is a keyword and cannot be a name", check=_CHECK)
    kws = {w for n in expected for w in keyword_words(parser, n)}
    word = str(token)
    if _IDENT_RE.fullmatch(word):
        guess = suggest_keyword(word, kws)
        if guess is not None:
            span = span_of(token, file) or Span.point(file, 1, 1)
            return Diagnostic(CODE_UNEXPECTED_TOKEN, Severity.ERROR, span,
                              f"{clause}, found `{word}`" if clause else f"unexpected `{word}`",
                              check=_CHECK, notes=(f"help: did you mean `{guess}`? "
                                                   "(a keyword ends at a word boundary)",))
    if prev is not None and prev.type in ("NAME", "WORD") and isinstance(prev.start_pos, int) \
            and not text[text.rfind("\n", 0, prev.start_pos) + 1:prev.start_pos].strip():
        guess = suggest_keyword(str(prev), _all_keywords(parser))
        if guess is not None and " " in guess:
            return Diagnostic(CODE_UNEXPECTED_TOKEN, Severity.ERROR,
                              span_of(prev, file) or Span.point(file, 1, 1),
                              f"unexpected `{word}` after `{prev}`", check=_CHECK,
                              notes=(f"help: did you mean `{guess}`? "
                                     "(a keyword ends at a word boundary)",))
    return None


def lark_error_to_diagnostic(exc: UnexpectedInput, file: str, text: str, parser: Lark,
                             words: Mapping[str, str] | None = None,
                             groups: Groups = (),
                             reserved: frozenset[str] = frozenset()) -> Diagnostic:
    """A lark parse error as a diagnostic in words, with its span. ``words`` maps
    terminal names to words (``NUMBER`` -> ``a number``); ``groups`` describes sets
    of terminals with one word; ``reserved`` are the keywords that cannot be names
    (a dangling operator before one of them is reported at the operator)."""
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        alternatives = _expected_words(parser, exc.accepts or exc.expected, words, groups)
        clause, notes = _expected_clause(alternatives)
        found = _describe_found(token, words)
        if token.type != "$END":
            better = _keyword_diagnostic(exc, file, text, parser, exc.accepts or exc.expected,
                                         clause, reserved)
            if better is not None:
                return better
        if token.type == "$END":
            line, col = _line_col_after(text.rstrip())
            span = Span.point(file, line, col)
            code = CODE_UNEXPECTED_EOF
            message = f"unexpected end of file, {clause}" if clause else "unexpected end of file"
        else:
            span = span_of(token, file) or Span.point(file, exc.line, exc.column)
            code = CODE_UNEXPECTED_TOKEN
            message = f"{clause}, found {found}" if clause else f"unexpected {found}"
        return Diagnostic(code, Severity.ERROR, span, message, check=_CHECK, notes=notes)
    if isinstance(exc, UnexpectedCharacters):
        char = exc.char
        shown = "end of line" if char == "\n" else f"`{char}`"
        if char in ("\n", "\r"):
            message = "unexpected end of line"
        elif char == "\x00":
            # a binary file, or a text file with a stray NUL: the list of expected
            # tokens would not help
            span = Span.point(file, exc.line, exc.column)
            return Diagnostic(CODE_UNEXPECTED_CHAR, Severity.ERROR, span,
                              f"a NUL byte at {exc.line}:{exc.column}: playbooks are text files",
                              check=_CHECK)
        elif not char.isprintable():
            shown = f"U+{ord(char):04X}"
            message = f"unexpected character {shown}"
        else:
            message = f"unexpected character {shown}"
        alternatives = _expected_words(parser, exc.allowed or (), words, groups)
        clause, notes = _expected_clause(alternatives)
        if clause:
            message += f"; {clause}"
        span = Span.point(file, exc.line, exc.column)
        return Diagnostic(CODE_UNEXPECTED_CHAR, Severity.ERROR, span, message, check=_CHECK, notes=notes)
    if isinstance(exc, UnexpectedEOF):
        alternatives = _expected_words(parser, exc.expected, words, groups)
        clause, notes = _expected_clause(alternatives)
        line, col = _line_col_after(text.rstrip())
        message = f"unexpected end of file, {clause}" if clause else "unexpected end of file"
        return Diagnostic(CODE_UNEXPECTED_EOF, Severity.ERROR, Span.point(file, line, col), message,
                          check=_CHECK, notes=notes)
    line = getattr(exc, "line", 1)
    column = getattr(exc, "column", 1)
    if not isinstance(line, int) or line < 1:
        line, column = 1, 1
    return Diagnostic(CODE_UNEXPECTED_TOKEN, Severity.ERROR, Span.point(file, line, column),
                      "syntax error", check=_CHECK)


def _too_deep(file: str) -> Diagnostic:
    return Diagnostic(CODE_TOO_DEEP, Severity.ERROR, Span.point(file, 1, 1),
                      "input is nested too deeply to process", check=_CHECK,
                      notes=("help: split deeply nested expressions into named predicates",))


def exception_to_diagnostic(exc: BaseException, file: str) -> Diagnostic | None:
    """A :class:`SyntaxProblem`, a ``VisitError`` wrapping one, or a
    ``RecursionError`` as a diagnostic; ``None`` for anything else."""
    if isinstance(exc, VisitError):
        exc = exc.orig_exc
    if isinstance(exc, SyntaxProblem):
        return Diagnostic(exc.code, Severity.ERROR, exc.span or Span.point(file, 1, 1), exc.message,
                          check=_CHECK, notes=exc.notes)
    if isinstance(exc, RecursionError):
        return _too_deep(file)
    return None


def parse_text(grammar: str, text: str, file: str, build: Callable[[Tree], T], *,
               start: str = "start", words: Mapping[str, str] | None = None,
               groups: Groups = (),
               reserved: frozenset[str] = frozenset()) -> tuple[T | None, list[Diagnostic]]:
    """Parse ``text`` with grammar ``grammar`` and turn the tree into a value with
    ``build``. Never raises on bad input: returns ``(None, [diagnostic])`` instead.
    ``build`` may raise :class:`SyntaxProblem` (directly or inside a lark
    ``Transformer``, which wraps it in ``VisitError``)."""
    enabled = gc.isenabled()
    gc.disable()  # many objects, no cycles: the collector's passes cost more than parsing
    try:
        return _parse_text(grammar, text, file, build, start, words, groups, reserved)
    finally:
        if enabled:
            gc.enable()


def _parse_text(grammar: str, text: str, file: str, build: Callable[[Tree], T], start: str,
                words: Mapping[str, str] | None, groups: Groups,
                reserved: frozenset[str]) -> tuple[T | None, list[Diagnostic]]:
    parser = get_parser(grammar, start)
    fast = _fast_parser(grammar, start, parser)
    tree = None
    try:
        if fast is not None:
            tree = fast.parse(text)
    except Bail:  # not parsed by the fast path: lark parses it (and words its errors)
        tree = None
    except RecursionError:
        return None, [_too_deep(file)]
    try:
        if tree is None:
            tree = parser.parse(text)
    except UnexpectedInput as exc:
        return None, [lark_error_to_diagnostic(exc, file, text, parser, words, groups, reserved)]
    except RecursionError:
        return None, [_too_deep(file)]
    try:
        return build(tree), []
    except (SyntaxProblem, VisitError, RecursionError) as exc:
        diag = exception_to_diagnostic(exc, file)
        if diag is None:
            raise
        return None, [diag]
