"""Deterministic JSON of a compilation (``stp compile --format json``).

The schema is documented in ``docs/ir-schema.md`` and ``docs/ir.schema.json``.
In short:

- the top level is ``{"ir_version": 3, "source": {...}, "plays": [...],
  "tactics": [...], "playbooks": [...], "vocabulary": {...}}``; ``plays`` are the
  plays of the compiled files, and the shipped vocabularies' own plays (``MSLDefault``)
  are in ``vocabulary.plays``;
- every IR node is an object whose ``"kind"`` is the node's class in snake case
  (``bool_op``, ``in_zone``, ``tactic_call``) and whose other keys are the IR's
  field names (plays say ``timeout`` for the IR's ``timeout_s``);
- numbers are exact strings in Python's ``Fraction`` form: ``"4"``, ``"-3/2"``,
  ``"1/10"`` (never floats);
- enumerations are their text (``"&&"``, ``"<="``, ``"succeeded"``);
- spans are objects ``{"file", "line", "column", "end_line", "end_column"}``
  (a shipped vocabulary's file is ``stp-prelude:<name>.stp``); clauses with a span
  of their own (``robots_span``, ``timeout_span``, ``initial_span``...) have it, and
  a play lists the fields its front end filled in by default (``defaulted``);
  comments are left out.

Keys are sorted and the output ends with a newline, so equal IRs give equal bytes.

>>> from stp.lang import ir
>>> from fractions import Fraction as F
>>> node_to_json(ir.Compare(ir.CmpOp.GE, ir.Name("n"), ir.NumLit(F(3, 2))))
{'kind': 'compare', 'op': '>=', 'left': {'kind': 'name', 'id': 'n'}, 'right': {'kind': 'num_lit', 'value': '3/2'}}
"""

from __future__ import annotations

import dataclasses
import enum
import json
import re
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from stp.diagnostics import Span
from stp.lang import ir

if TYPE_CHECKING:
    from stp.lang.loader import CompileResult


__all__ = ["node_to_json", "result_to_json", "dumps", "number", "span_to_json",
           "VOCABULARY_SECTIONS"]

VOCABULARY_SECTIONS: dict[type, str] = {
    ir.ConstDecl: "constants",
    ir.EnumDecl: "enums",
    ir.GameStatesDecl: "game_states",
    ir.StateVarDecl: "state",
    ir.PointDecl: "points",
    ir.ZoneDecl: "zones",
    ir.PredicateDecl: "predicates",
    ir.SkillDecl: "skills",
    ir.DecisionDecl: "decisions",
}
"""Which vocabulary section each declaration goes to (plus ``constraints``,
``role_types`` and ``settings``)."""

_RENAME = {("Play", "timeout_s"): "timeout"}
_SNAKE = re.compile(r"(?<!^)(?=[A-Z])")
_KIND_CACHE: dict[type, str] = {}


def span_to_json(span: Span) -> dict[str, Any]:
    """A span as JSON: ``{"file", "line", "column", "end_line", "end_column"}``."""
    return {"file": span.file, "line": span.line, "column": span.column,
            "end_line": span.end_line, "end_column": span.end_column}


def number(v: Fraction) -> str:
    """The exact string form of a number: ``str(Fraction)``."""
    return str(v)


def _kind(cls: type) -> str:
    k = _KIND_CACHE.get(cls)
    if k is None:
        k = _SNAKE.sub("_", cls.__name__).lower()
        _KIND_CACHE[cls] = k
    return k


def node_to_json(v: Any) -> Any:
    """Any IR value as JSON-ready data (see the module docstring)."""
    if v is None or isinstance(v, bool | int | str):
        return v
    if isinstance(v, Fraction):
        return str(v)
    if isinstance(v, enum.Enum):
        return v.value
    if isinstance(v, tuple):
        return [node_to_json(x) for x in v]
    if isinstance(v, Span):
        return span_to_json(v)
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        cls = type(v)
        out: dict[str, Any] = {"kind": _kind(cls)}
        for f in dataclasses.fields(v):
            if f.name == "comments":
                continue
            val = getattr(v, f.name)
            if val is None and f.name.endswith("span"):
                continue
            out[_RENAME.get((cls.__name__, f.name), f.name)] = node_to_json(val)
        return out
    raise TypeError(f"not an IR value: {type(v).__name__}")


def result_to_json(result: CompileResult, own: bool = False) -> dict[str, Any]:
    """The whole compilation as JSON-ready data. With ``own``, only the items the
    compiled file itself declares (``stp compile --own``): imported files and the
    shipped vocabularies are left out, the document's shape is the same."""
    prog = result.program
    mine: set[str] | None = None
    if own:
        last = result.modules[-1].items if result.modules else ()
        mine = {n for i in last if isinstance(n := getattr(i, "name", None), str)}

    def keep(name: str) -> bool:
        return mine is None or name in mine

    vocab: dict[str, Any] = {s: [] for s in sorted(set(VOCABULARY_SECTIONS.values()))}
    for name, decl in prog.vocabulary.items():
        if keep(name):
            vocab[VOCABULARY_SECTIONS[type(decl)]].append(node_to_json(decl))
    vocab["constraints"] = [node_to_json(c) for n, c in prog.constraints.items() if keep(n)]
    vocab["role_types"] = [node_to_json(r) for n, r in prog.role_types.items() if keep(n)]
    vocab["settings"] = [node_to_json(s) for n, s in prog.settings.items() if keep(n)]
    vocab["team"] = node_to_json(prog.team) if prog.team is not None and not own else None
    compiled = {p.name for p in result.plays}
    vocab["plays"] = [node_to_json(p) for p in prog.plays.values()
                      if p.name not in compiled and keep(p.name)]
    return {
        "ir_version": ir.IR_VERSION,
        "source": {
            "path": result.path,
            "dialect": result.dialect,
            "modules": [{"path": m.path, "dialect": m.dialect} for m in result.modules],
        },
        "plays": [node_to_json(p) for p in result.plays if keep(p.name)],
        "tactics": [node_to_json(t) for n, t in prog.tactics.items() if keep(n)],
        "playbooks": [node_to_json(p) for n, p in prog.playbooks.items() if keep(n)],
        "vocabulary": vocab,
    }


def dumps(result: CompileResult, indent: int | None = 2, own: bool = False) -> str:
    """The JSON text of a compilation: sorted keys, ASCII only, trailing newline
    (``own``: see :func:`result_to_json`)."""
    return json.dumps(result_to_json(result, own), indent=indent, sort_keys=True, ensure_ascii=True) + "\n"
