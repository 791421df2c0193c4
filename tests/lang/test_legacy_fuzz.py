"""Mutated legacy playbooks never make a front end raise: each gives an IR module
and diagnostics with file:line:column."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stp.diagnostics import Severity
from stp.lang import ir
from stp.lang.frontends import cmd as front_cmd
from stp.lang.frontends import cmd02 as front_cmd02
from stp.lang.frontends import tu as front_tu

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = {
    front_tu: (ROOT / "playbooks" / "paper" / "table2.tu").read_text(encoding="utf-8"),
    front_cmd: (ROOT / "playbooks" / "paper" / "table1.cmd").read_text(encoding="utf-8"),
    front_cmd02: (ROOT / "playbooks" / "cmd02" / "two_attackers_corner_pass.ply").read_text(
        encoding="utf-8"),
}
ALPHABET = "{}[]()!&|,.-+#\t \n0123456789ABSOdRCxyz_PLAYROLEnone"


@st.composite
def mutated(draw: st.DrawFn) -> tuple[object, str]:
    front = draw(st.sampled_from(list(SAMPLES)))
    text = SAMPLES[front]
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        j = draw(st.integers(i, min(len(text), i + 8)))
        text = text[:i] + draw(st.text(ALPHABET, max_size=6)) + text[j:]
    return front, text


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutations_never_raise(case: tuple[object, str]) -> None:
    front, text = case
    module, diags = front.parse(text, "m.x")  # type: ignore[attr-defined]
    assert isinstance(module, ir.Module)
    for d in diags:
        assert d.span is not None and d.span.line >= 1 and d.span.column >= 1
        assert d.severity in (Severity.ERROR, Severity.WARNING)


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=200))
def test_any_text_never_raises(text: str) -> None:
    for front in SAMPLES:
        module, _ = front.parse(text, "t.x")
        assert isinstance(module, ir.Module)
    module, _ = front_cmd02.parse_playbook(text, "t.plb", lambda name: None, names=["a"])
    assert isinstance(module, ir.Module)
