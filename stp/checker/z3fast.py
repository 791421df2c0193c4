"""``And`` and ``Or`` of z3 Boolean terms, without z3's Python-side argument coercion
(``docs/checker.md``, "Speed").

``z3.And(args)`` first finds a common sort for its arguments, asking z3 for each
argument's sort two or three times (a Python wrapper and a C call each), then makes
the term. When every argument is already a z3 Boolean term of one context, that
coercion returns the arguments unchanged, so the term can be made at once: the same
C call (``Z3_mk_and``) with the same arguments, hence the same z3 term. z3's state
is the same too: the calls skipped only read sorts (``Z3_get_sort`` saves no term
and frees none). Anything else (Python booleans, probes, a context argument, no
argument at all) goes to z3's own function. ``tests/checker/test_z3fast.py`` checks
the terms are the same z3 terms.
"""

from __future__ import annotations

from typing import Any

import z3
from z3 import z3core

__all__ = ["And", "Or"]

_BoolRef = z3.BoolRef
_Ast = z3core.Ast
_mk_and = z3core.Z3_mk_and
_mk_or = z3core.Z3_mk_or
_z3_and = z3.And
_z3_or = z3.Or


def _make(mk: Any, args: tuple[Any, ...]) -> z3.BoolRef | None:
    a = args[0] if len(args) == 1 and isinstance(args[0], list | tuple) else args
    if not a:
        return None
    ctx = a[0].ctx if isinstance(a[0], _BoolRef) else None
    if ctx is None:
        return None
    for x in a:
        if not isinstance(x, _BoolRef) or x.ctx is not ctx:
            return None
    n = len(a)
    arr = (_Ast * n)()
    for i in range(n):
        arr[i] = a[i].ast
    return _BoolRef(mk(ctx.ref(), n, arr), ctx)


def And(*args: Any) -> z3.BoolRef:  # noqa: N802 - z3's name
    """``z3.And(*args)``."""
    out = _make(_mk_and, args)
    return out if out is not None else _z3_and(*args)


def Or(*args: Any) -> z3.BoolRef:  # noqa: N802 - z3's name
    """``z3.Or(*args)``."""
    out = _make(_mk_or, args)
    return out if out is not None else _z3_or(*args)
