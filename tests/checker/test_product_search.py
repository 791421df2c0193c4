"""The cross-role product search (``stp.checker.product._search``, integer-coded
states, tabled moves) against the plain search it replaced (``_search_plain``): the
same states in the same order, the same parents, edges, sends and initial states, on
every model of the shipped playbooks and of generated plays, full and reduced, and
the same ``None`` when a limit is passed (``docs/checker.md``, "Speed")."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from stp.checker.context import Analysis
from stp.checker.fsm import team_sizes
from stp.checker.product import (
    FULL_LIMIT,
    Model,
    Product,
    _search,
    _search_plain,
    build_model,
    faults,
    quotient,
)
from stp.lang.loader import compile_file, compile_text
from stp.testing.tactic_strategies import bench_spec, render

from .conftest import ROOT


def _same(a: Product | None, b: Product | None) -> None:
    if a is None or b is None:
        assert a is None and b is None
        return
    assert a.states == b.states
    assert a.parent == b.parent
    assert a.succ == b.succ
    assert a.sent == b.sent
    assert a.sent_pairs == b.sent_pairs
    assert a.reduced == b.reduced
    assert a.starts == b.starts
    assert faults(a) == faults(b)


def _models(res: object, names: list[str] | None = None, limit: int = 12) -> list[Model]:
    an = Analysis(res)  # type: ignore[arg-type]
    out = []
    for name, play in an.res.plays.items():
        if names is not None and name not in names:
            continue
        for n in team_sizes(an.res, play)[:limit]:
            out.append(build_model(an, play, n))
    return out


def _compare(model: Model, budget: int | None) -> None:
    _same(_search(model, False, FULL_LIMIT), _search_plain(model, False, FULL_LIMIT))
    q = quotient(model)
    _same(_search(q, True, budget), _search_plain(q, True, budget))
    _same(_search(q, False, budget), _search_plain(q, False, budget))


@pytest.mark.parametrize("path", ["playbooks/paper/table1.cmd", "playbooks/paper/table2.tu",
                                  "playbooks/msl11_match.stp"])
def test_shipped_playbooks(path: str) -> None:
    p = ROOT / path
    cr = compile_file(Path(p))
    assert cr.ok
    models = _models(cr.resolved)
    assert models
    for m in models:
        _compare(m, 20_000)


@pytest.mark.parametrize("density,seed", [(0.1, 0), (0.1, 1), (0.35, 0), (0.35, 1)])
def test_generated_plays(density: float, seed: int) -> None:
    text = render(bench_spec(random.Random(seed), density=density))
    cr = compile_text(text, "gen.stp")
    assert cr.ok, cr.render_diagnostics()
    for m in _models(cr.resolved, ["Gen"]):
        # a budget the dense plays pass: both searches give up at the same point
        _compare(m, 3_000)


def test_limit_gives_up_alike() -> None:
    text = render(bench_spec(random.Random(0), density=0.35))
    cr = compile_text(text, "gen.stp")
    assert cr.ok
    m = _models(cr.resolved, ["Gen"])[-1]
    for limit in (0, 1, 5, 50, 500):
        _same(_search(m, False, limit), _search_plain(m, False, limit))
        _same(_search(quotient(m), True, limit), _search_plain(quotient(m), True, limit))
