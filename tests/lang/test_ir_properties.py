"""Properties over generated IR modules (stp.testing strategies): the checker and
the JSON writers accept any IR without crashing, the cache codec is lossless
(spans and comments included), lowering is idempotent."""

from __future__ import annotations

import json

from hypothesis import given, settings

from stp.diagnostics import Span
from stp.lang import ir
from stp.lang.ir._codec import decode_module, encode_module
from stp.lang.ir.jsonform import node_to_json
from stp.lang.typecheck.check import check_modules, lower_module
from stp.testing.ir_strategies import modules


def _with_spans(m: ir.Module) -> list[object]:
    """Every span of every item, in order (equality ignores spans, so compare them apart)."""
    out: list[object] = []

    def walk(node: object) -> None:
        if isinstance(node, tuple):
            for x in node:
                walk(x)
            return
        slots = getattr(type(node), "__slots__", ())
        if not slots or isinstance(node, Span):
            return
        out.append(getattr(node, "span", None))
        out.append(getattr(node, "comments", None))
        for name in slots:
            if name not in ("span", "comments"):
                walk(getattr(node, name))

    walk(m.items)
    return out


@settings(max_examples=150, deadline=None)
@given(m=modules())
def test_codec_round_trip_is_lossless(m: ir.Module) -> None:
    data = json.loads(json.dumps(encode_module(m)))
    back = decode_module(data)
    assert back == m
    assert _with_spans(back) == _with_spans(m)
    assert (back.dialect, back.path) == (m.dialect, m.path)


@settings(max_examples=150, deadline=None)
@given(m=modules())
def test_checker_and_json_accept_any_ir(m: ir.Module) -> None:
    diags = check_modules([m])
    assert all(d.code[0] in "EW" and d.message for d in diags)
    text = json.dumps([node_to_json(i) for i in m.items], sort_keys=True)
    assert json.loads(text) is not None
    lowered = lower_module(m, "n_own_active")
    assert lower_module(lowered, "n_own_active") == lowered
