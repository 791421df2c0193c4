"""``stp diff``'s painted cells (``stp.checker.diff._painted``): the selection at
every cell centre of a change's region, read off the box forms once per witness,
is the selection the fast evaluator gives cell by cell (with the box forms and the
ball filter, the way the regions were computed before) and, on a sample of cells,
the reference evaluator's; also on a grid whose cell centres lie on the plays'
zone edges (closed boxes)."""

from __future__ import annotations

import sys
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import pytest

from stp.checker import boxform
from stp.checker.boxes import BallFilter
from stp.checker.diff import _painted, _playbook, diff_resolved, selected
from stp.checker.regions import _cuts, _with_active, _with_ball
from stp.lang.ir.resolve import Resolved
from stp.lang.loader import compile_file
from stp.world import GameState, Possession

from .conftest import ROOT

sys.path.insert(0, str(ROOT / "bench"))
from gen_playbook import generate  # noqa: E402


def _versions(tmp: Path, n: int, seed: int, mode: str) -> tuple[Resolved, Resolved]:
    out = []
    for name, variant in (("old", 0), ("new", 3)):
        text = generate(n, seed=seed, variant=variant).replace("select priority",
                                                               f"select {mode}")
        p = tmp / f"{name}.stp"
        p.write_text(text)
        cr = compile_file(p)
        assert cr.ok, cr.render_diagnostics()
        assert cr.resolved is not None
        out.append(cr.resolved)
    return out[0], out[1]


def _grids(res: Resolved) -> list[tuple[list[Fraction], list[Fraction]]]:
    """The diff's cuts of the playbook's zones, and a grid of cuts 0.25 m off the
    0.5 m grid of the generated zones' corners: its cell centres lie on zone edges."""
    pb = _playbook(res)
    cut = _cuts([res.plays[n].precondition for n, _ in pb.plays],
                (Fraction(-7), Fraction(-11)), (Fraction(7), Fraction(11)))
    edges = [Fraction(2 * k + 1, 4) for k in range(-15, 15)]
    return [(cut[0], cut[1]), (edges[2:-2], edges)]


@pytest.mark.parametrize(("seed", "mode"), [(1, "priority"), (4, "priority"), (2, "weights")])
def test_painted_cells_are_the_evaluators_selection(tmp_path: Path, seed: int, mode: str) -> None:
    old, new = _versions(tmp_path, 16, seed, mode)
    changes, _more = diff_resolved(old, new)
    assert changes
    res = new
    pb = _playbook(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    forms = [boxform.play_form(dom, res.plays[n]) for n, _ in pb.plays]
    assert all(f is not None for f in forms)
    flt = BallFilter([res.plays[n].precondition for n, _ in pb.plays])
    checked = 0
    labels = set()
    for xs, ys in _grids(res):
        for c in changes[:1]:
            for poss in Possession:
                for game in (GameState.STOPPED, GameState.RUNNING):
                    for active in (2, 5):
                        w = replace(c.witness, world=_with_active(replace(
                            c.witness.world, possession=poss, game=game), active))
                        grid = _painted(res, pb, forms, w.context(), xs, ys)
                        assert grid is not None
                        for j in range(len(ys) - 1):
                            for i in range(len(xs) - 1):
                                wc = replace(w, world=_with_ball(
                                    w.world, (xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2))
                                ctx = wc.context()
                                want = selected(res, pb, ctx, flt, forms, exact=False)
                                assert grid[j][i] == want, (i, j, poss, game, active)
                                labels.add(want)
                                if (i * 7 + j * 3 + active) % 17 == 0:
                                    assert grid[j][i] == selected(res, pb, ctx)
                                    checked += 1
    assert checked > 50
    assert len(labels) > 10  # the grids see many selections, the default among them
    assert any(lab.startswith("default") for lab in labels)


def test_painting_needs_every_play_in_box_form(tmp_path: Path) -> None:
    old, new = _versions(tmp_path, 6, 1, "priority")
    pb = _playbook(old)
    dom = boxform.domain_form(old)
    assert dom is not None
    forms = [boxform.play_form(dom, old.plays[n]) for n, _ in pb.plays]
    changes, _more = diff_resolved(old, new)
    ctx = changes[0].witness.context()
    xs = ys = [Fraction(-1), Fraction(0), Fraction(1)]
    assert _painted(old, pb, forms, ctx, xs, ys) is not None
    assert _painted(old, pb, [None, *forms[1:]], ctx, xs, ys) is None
