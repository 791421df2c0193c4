"""A lossless, tagged JSON codec of IR modules, used for the on-disk cache of
parsed shipped files (never pickle: the cache is data, and a corrupt or foreign
cache file can only fail to decode, which the loader then ignores).

This is an internal format; the documented output of ``stp compile`` is
:mod:`stp.lang.ir.jsonform`.
"""

from __future__ import annotations

import dataclasses
import enum
from fractions import Fraction
from typing import Any

from stp.diagnostics import Diagnostic, Related, Severity, Span
from stp.lang import ir

__all__ = ["CODEC_VERSION", "encode_module", "decode_module", "encode_diagnostics",
           "decode_diagnostics", "CodecError"]

CODEC_VERSION = 1

_CLASSES: dict[str, type] = {
    name: obj for name, obj in vars(ir).items()
    if isinstance(obj, type) and dataclasses.is_dataclass(obj)
}
_ENUMS: dict[str, type[enum.Enum]] = {
    name: obj for name, obj in vars(ir).items()
    if isinstance(obj, type) and issubclass(obj, enum.Enum)
}


class CodecError(ValueError):
    """The data is not an encoded IR module."""


def _enc(v: Any) -> Any:
    if v is None or isinstance(v, bool | int | str):
        return v
    if isinstance(v, Fraction):
        return {"$q": str(v)}
    if isinstance(v, enum.Enum):
        return {"$e": type(v).__name__, "v": v.value}
    if isinstance(v, tuple):
        return [_enc(x) for x in v]
    if isinstance(v, Span):
        return {"$s": [v.file, v.line, v.column, v.end_line, v.end_column]}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        out: dict[str, Any] = {"$": type(v).__name__}
        for f in dataclasses.fields(v):
            val = getattr(v, f.name)
            if val is None and f.name == "span":
                continue
            out[f.name] = _enc(val)
        return out
    raise CodecError(f"cannot encode {type(v).__name__}")


def _dec(v: Any) -> Any:
    if v is None or isinstance(v, bool | int | str):
        return v
    if isinstance(v, list):
        return tuple(_dec(x) for x in v)
    if not isinstance(v, dict):
        raise CodecError("unexpected value")
    if "$q" in v:
        return Fraction(v["$q"])
    if "$e" in v:
        return _ENUMS[v["$e"]](v["v"])
    if "$s" in v:
        return Span(*v["$s"])
    cls = _CLASSES.get(v.get("$", ""))
    if cls is None:
        raise CodecError(f"unknown node {v.get('$')!r}")
    return cls(**{k: _dec(x) for k, x in v.items() if k != "$"})


def encode_module(m: ir.Module) -> dict[str, Any]:
    """A JSON-ready dict holding ``m`` exactly (spans and comments included)."""
    return {"items": [_enc(i) for i in m.items], "dialect": m.dialect, "path": m.path}


def decode_module(data: Any) -> ir.Module:
    """The inverse of :func:`encode_module`; raises :class:`CodecError` on bad data."""
    try:
        items = tuple(_dec(i) for i in data["items"])
        return ir.Module(items, dialect=str(data["dialect"]), path=str(data["path"]))
    except CodecError:
        raise
    except (KeyError, TypeError, ValueError, ZeroDivisionError) as exc:
        raise CodecError(str(exc)) from exc


def encode_diagnostics(diags: list[Diagnostic]) -> list[Any]:
    """Diagnostics as JSON-ready data."""
    return [
        {"code": d.code, "severity": int(d.severity), "span": _enc(d.span), "message": d.message,
         "check": d.check, "notes": list(d.notes),
         "related": [{"span": _enc(r.span), "message": r.message} for r in d.related]}
        for d in diags
    ]


def decode_diagnostics(data: Any) -> list[Diagnostic]:
    """The inverse of :func:`encode_diagnostics`."""
    try:
        return [
            Diagnostic(str(d["code"]), Severity(d["severity"]), _dec(d["span"]), str(d["message"]),
                       check=str(d["check"]), notes=tuple(d["notes"]),
                       related=tuple(Related(_dec(r["span"]), str(r["message"])) for r in d["related"]))
            for d in data
        ]
    except (KeyError, TypeError, ValueError) as exc:
        raise CodecError(str(exc)) from exc
