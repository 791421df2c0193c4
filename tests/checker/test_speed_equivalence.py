"""The checker's speed work (issue 8, "Speed") changed no finding.

``baseline/*.json`` are the ``stp lint --format json`` reports of the checker before
that work (commit c0df35d), stripped by :func:`baseline_strip.strip` to what does not
depend on which witness z3 chose: every finding's code, check, severity, location,
plays, related locations, data and fingerprint, and every message except those
built from a witness. Those must be identical now.

What may differ, and why: a witness is *some* state z3 finds. Before, the model came
from the one solver that had also answered every yes/no query before it, so it
depended on how many queries came first; now decisions go to their own solver (with
assumption literals, remembered answers, exact certificates and box-form plays
answered without a search) and witnesses come from a solver that sees only witness
queries. So witnesses changed once, and with them what is grown from a witness: a
coverage-gap region's boxes and widened atoms, and the held predicates a transient
witness waits on. Each such witness is checked here the way every witness is: by
the reference evaluator and the fast evaluator (``stp.checker.confirm``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import pytest
import z3

from stp.checker import boxform, check_resolved
from stp.checker.confirm import claims, confirm
from stp.checker.context import Analysis
from stp.checker.play_logic import _overlap
from stp.checker.regions import MAX_REGIONS
from stp.lang.loader import compile_file, compile_text

from .baseline_strip import strip
from .conftest import ROOT

sys.path.insert(0, str(ROOT / "bench"))
from gen_playbook import generate  # noqa: E402

BASE = Path(__file__).resolve().parent / "baseline"


def _order(d: dict[str, Any]) -> tuple[Any, ...]:
    return (d.get("file") or "", d["code"], d["fingerprint"], d.get("message", ""),
            repr(sorted(d.items())))


LOCATION_KEYS = ("line", "column", "end_line", "end_column", "related")
"""Left out of the comparison: the locations work that followed the speed work
(``docs/checker.md``, "Locations") moved findings inside shipped vocabularies to the
user's line and conjuncts to their use sites, on purpose; fingerprints do not
depend on them and are still compared."""


def _lint_json(path: Path, out: Path) -> dict[str, Any]:
    # in a process of its own, as `stp lint` runs: within one process z3's models
    # depend on the queries asked before, so which of a playbook's many gap regions
    # are listed depended on the tests that ran first
    import subprocess

    subprocess.run([sys.executable, "-m", "stp.cli", "lint", str(path), "--format", "json",
                    "-o", str(out)], check=False, cwd=ROOT, timeout=900)
    doc: dict[str, Any] = json.loads(out.read_text(encoding="utf-8"))
    return doc


def _is_gap(d: dict[str, Any]) -> bool:
    return "message" not in d and d["check"] in ("coverage-gap", "boundary-only")


OLD_CHECKS = frozenset({
    "unsat-precondition", "unsat-invariant", "precondition-overlap", "shadowed-play",
    "coverage-gap", "invariant-not-implied", "unreachable-done", "role-count", "rare-play",
    "transient-gap", "boundary-only", "dead-transition", "stuck-state", "unreachable-state",
    "no-exit", "solver-unknown", "unused-suppression"})
"""The checks the baseline's checker had; checks added since (the consensus checks,
the cross-role product's play-deadlock and waits-for-end) are left out of the
comparison, and so is the severity tally their findings join. ``starved-role`` is
left out too: it is now found on the product of the filled roles' machines
(``docs/checker.md``, "Across the roles of a play"), with its own messages."""


def _same_as_baseline(doc: dict[str, Any], name: str) -> None:
    now = strip(doc)
    now["diagnostics"] = [d for d in now["diagnostics"]
                          if d["check"] in OLD_CHECKS or d["code"][0] != "C"]
    was = json.loads((BASE / f"{name}.json").read_text(encoding="utf-8"))
    # fixture files added since (for the consensus checks) are not in the baseline
    files = {d.get("file") for d in was["diagnostics"]}
    now["diagnostics"] = [d for d in now["diagnostics"] if d.get("file") in files]
    was["diagnostics"] = [d for d in was["diagnostics"] if d["check"] in OLD_CHECKS
                          or d["code"][0] != "C"]
    for d in now["diagnostics"] + was["diagnostics"]:
        for k in LOCATION_KEYS:
            d.pop(k, None)
    for d in (now, was):
        d["summary"].pop("severities", None)
        d["summary"].pop("counts", None)  # the diagnostics are compared one by one
        d["summary"]["files"] = [f for f in d["summary"].get("files", []) if f in files]
    assert set(was["summary"]["shares"]) <= set(now["summary"]["shares"])
    now["summary"]["shares"] = {k: now["summary"]["shares"][k] for k in was["summary"]["shares"]}
    for d in (now, was):
        d["diagnostics"].sort(key=_order)
    rest_now = [d for d in now["diagnostics"] if not _is_gap(d)]
    rest_was = [d for d in was["diagnostics"] if not _is_gap(d)]
    assert len(rest_now) == len(rest_was)
    for a, b in zip(rest_was, rest_now, strict=True):
        assert a == b
    # gap regions: every region the old checker listed is listed now. The old one
    # sometimes listed fewer than MAX_REGIONS although it said more exist: a later
    # witness landed in gap boxes beyond the eight a region names, the search grew
    # the same region again, and the repeat was dropped as a duplicate. The search
    # now blocks those boxes too (``regions.gap_regions``), so it can list more.
    gaps_now = [d for d in now["diagnostics"] if _is_gap(d)]
    gaps_was = [d for d in was["diagnostics"] if _is_gap(d)]
    for d in gaps_was:
        assert d in gaps_now
    if len(gaps_now) > len(gaps_was):
        by_pb: dict[str, list[dict[str, Any]]] = {}
        for d in gaps_was:
            by_pb.setdefault(d["data"]["playbook"], []).append(d)
        for d in gaps_now:
            if d not in gaps_was:
                old = by_pb[d["data"]["playbook"]]
                assert old[0]["data"]["more"] and len(old) < MAX_REGIONS, d
    assert now["summary"] == was["summary"]


@pytest.mark.parametrize(("path", "name"), [("playbooks", "playbooks"),
                                            ("tests/checker/fixtures", "fixtures")])
def test_findings_unchanged(path: str, name: str, tmp_path: Path) -> None:
    _same_as_baseline(_lint_json(ROOT / path, tmp_path / "out.json"), name)


@pytest.fixture(scope="module")
def generated(tmp_path_factory: pytest.TempPathFactory) -> dict[int, Path]:
    d = tmp_path_factory.mktemp("gen")
    out = {}
    for n in (20, 60):
        p = d / f"gen{n}.stp"
        p.write_text(generate(n), encoding="utf-8")
        out[n] = p
    return out


@pytest.mark.parametrize("n", [20, 60])
def test_generated_findings_unchanged_and_witnesses_confirmed(
        n: int, generated: dict[int, Path], tmp_path: Path) -> None:
    _same_as_baseline(_lint_json(generated[n], tmp_path / "out.json"), f"gen{n}")
    cr = compile_file(generated[n])
    res = check_resolved(cr.resolved)
    for f in res.findings:
        if f.witness is None or f.check not in OLD_CHECKS:
            continue
        assert claims(cr.resolved, f), f.check
        assert confirm(cr.resolved, f) == [], f.diagnostic.message


def test_generated_lint_is_byte_identical_across_runs(generated: dict[int, Path],
                                                      tmp_path: Path) -> None:
    # separate processes (within one, z3's term ids and so its models depend on
    # what the process built before; see test_lint_cli.test_two_runs_byte_identical)
    import subprocess

    outs = []
    for k in range(2):
        out = tmp_path / f"{k}.json"
        subprocess.run([sys.executable, "-m", "stp.cli", "lint", str(generated[20]),
                        "--format", "json", "-o", str(out)], check=False, cwd=ROOT)
        outs.append(out.read_bytes())
    assert outs[0] == outs[1] and outs[0]


def _z3_overlap(an: Analysis, a: Any, b: Any) -> tuple[bool, bool]:
    ex, kind = _overlap(an, a, b, False, None)  # no certificate: z3 decides
    return ex, ex and kind == "real"


def test_box_form_overlaps_agree_with_z3_on_every_pair(generated: dict[int, Path]) -> None:
    cr = compile_file(generated[60])
    res = cr.resolved
    an = Analysis(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    plays = [p for p in res.plays.values() if p.name.startswith("Gen")]
    forms = {p.name: boxform.play_form(dom, p) for p in plays}
    assert all(f is not None for f in forms.values())
    seen = set()
    for j, b in enumerate(plays):
        for a in plays[:j]:
            fa, fb = forms[a.name], forms[b.name]
            assert fa is not None and fb is not None
            ex, rb = boxform.overlap(dom, fa, fb)
            got = (ex, ex and rb)
            assert got == _z3_overlap(an, a, b), (a.name, b.name)
            seen.add(got)
    assert seen == {(False, False), (True, False), (True, True)}  # all three verdicts


_ROLES = ("role 0 keeper: Goalkeeper\n  role 1 main: AttackerMain\n  role 2 left: AttackerAssist\n"
          "  role 3 right: AttackerAssist\n  role 4 back: Defender")
_EDGE_PLAYS = (
    ("Touch1", "ourBall && BALL_POS in A", "1..5"),
    ("Touch2", "ourBall && BALL_POS in B", "1..5"),
    ("Thin", "ourBall && BALL_POS in D", "1..5"),
    ("Wide", "!theirBall && BALL_POS in C && n_own_active >= 3", "1..5"),
    ("Few", "possession != theirs && n_own_active <= 2", "1..5"),
    ("Range", "looseBall && BALL_POS in A", "4..5"),
    ("Never", "ourBall && false", "1..5"),
    ("Out", "ourBall && BALL_POS in E", "1..5"),
)
EDGE_CASES = "\n".join([
    'import "tu"',
    "zone A = rect({0, 0}, {2, 2})",
    "zone B = rect({2, 0}, {4, 2})",
    "zone C = rect({1.9, 0}, {4, 2})",
    "zone D = rect({1.95, 0}, {4, 2})",
    "zone E = rect({20, 20}, {21, 21})",
    *(f"play {n} {{\n  pre {pre}\n  robots {rng}\n  {_ROLES}\n}}" for n, pre, rng in _EDGE_PLAYS),
    "",
])


def test_box_form_edge_cases_agree_with_z3() -> None:
    cr = compile_text(EDGE_CASES, "<edge>")
    assert cr.ok, cr.render_diagnostics()
    res = cr.resolved
    an = Analysis(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    names = ["Touch1", "Touch2", "Thin", "Wide", "Few", "Range", "Never", "Out"]
    plays = [res.plays[n] for n in names]
    forms = {p.name: boxform.play_form(dom, p) for p in plays}
    # `!theirBall` is a negation: not a box-form conjunct (z3 decides that play)
    assert forms["Wide"] is None
    assert all(forms[n] is not None for n in names if n != "Wide")
    for j, b in enumerate(plays):
        for a in plays[:j]:
            fa, fb = forms[a.name], forms[b.name]
            if fa is None or fb is None:
                continue
            ex, rb = boxform.overlap(dom, fa, fb)
            assert (ex, ex and rb) == _z3_overlap(an, a, b), (a.name, b.name)
    touch1, touch2 = forms["Touch1"], forms["Touch2"]
    thin = forms["Thin"]
    assert touch1 is not None and touch2 is not None and thin is not None
    assert boxform.overlap(dom, touch1, touch2) == (True, False)  # an edge: boundary only
    assert boxform.overlap(dom, touch1, thin) == (True, False)  # 5 cm wide: under 2 margins


def test_certificates_are_exact() -> None:
    """A certificate is z3's own evaluation of the conditions and the domain at a
    full assignment: true there means satisfiable; it never claims what is not."""
    cr = compile_text(EDGE_CASES, "<edge>")
    res = cr.resolved
    an = Analysis(res)
    s = an.solver
    m = s.model(an.applies(res.plays["Touch1"]))
    assert m is not None
    ball = next(sv for sv in res.state.values() if getattr(sv, "binding", "") == "ball.pos")
    bx, by = an.enc.state_var(ball)
    inside = s.moved(m, {bx: z3.RealVal(1), by: z3.RealVal(1)})
    assert s.holds_at(inside, an.applies(res.plays["Touch1"]))
    outside = s.moved(m, {bx: z3.RealVal(30), by: z3.RealVal(1)})  # off the field
    assert not s.holds_at(outside, an.applies(res.plays["Touch1"]))
    assert s.sat(an.applies(res.plays["Touch1"]))
    assert not s.sat(an.applies(res.plays["Out"]))
    assert s.model(an.applies(res.plays["Never"])) is None


def test_box_form_applicability_agrees_with_the_reference_evaluator(
        generated: dict[int, Path]) -> None:
    """``stp diff`` reads box-form plays off their factors: the same answer as the
    reference evaluator, on sampled states and on states exactly on zone edges."""
    from dataclasses import replace
    from fractions import Fraction

    from stp.checker.rare import samples
    from stp.semantics.plays import applicable, play_robots

    cr = compile_file(generated[20])
    res = cr.resolved
    dom = boxform.domain_form(res)
    assert dom is not None
    plays = [p for p in res.plays.values() if p.name.startswith("Gen")]
    ctxs = samples(res, plays, 300)
    edge = []
    for c, p in zip(ctxs, plays * 15, strict=False):
        f = boxform.play_form(dom, p)
        assert f is not None and f.box is not None
        x0, x1, y0, y1 = f.box
        for pt in ((x0, y0), (x1, (y0 + y1) / 2), ((x0 + x1) / 2, y1), (x1 + Fraction(1, 100), y0)):
            edge.append(replace(c, world=replace(c.world, ball=replace(
                c.world.ball, pos=(float(pt[0]), float(pt[1]))))))
    hits = 0
    for c in [*ctxs, *edge]:
        n = len(play_robots(res, c.world))
        for p in plays:
            f = boxform.play_form(dom, p)
            assert f is not None
            want = applicable(p, n, c, exact=True)
            assert boxform.applies_at(f, c.world, n) == want, (p.name, c.world.ball.pos)
            hits += want
    assert hits > 50


def _z3_free(an: Analysis, b: Any, higher: list[Any]) -> bool:
    return an.solver.sat(z3.And(an.applies(b), *[z3.Not(an.applies(a)) for a in higher]))


def test_box_form_shadowing_agrees_with_z3(generated: dict[int, Path]) -> None:
    """``boxform.covered`` (shadowed plays decided off the box forms) gives z3's answer,
    for every play of a generated playbook against every earlier play, and against
    the earlier plays it overlaps."""
    cr = compile_file(generated[60])
    res = cr.resolved
    an = Analysis(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    plays = [p for p in res.plays.values() if p.name.startswith("Gen")]
    forms = [boxform.play_form(dom, p) for p in plays]
    seen = set()
    for j in range(1, len(plays)):
        near = [i for i in range(j) if boxform.overlap(dom, forms[i], forms[j])[0]]  # type: ignore[arg-type]
        for idx in (list(range(j)), near):
            got = boxform.covered(dom, forms[j], [forms[i] for i in idx])  # type: ignore[arg-type,misc]
            assert got is not None
            assert (not got) == _z3_free(an, plays[j], [plays[i] for i in idx]), (j, idx)
            seen.add(got)
    assert seen == {True, False}


def test_box_form_shadowing_edge_cases_agree_with_z3() -> None:
    """Closed boxes that meet on an edge cover what they span together; a gap of any
    width, one robot count or one possession left out is not covered."""
    cases = {
        "Left": "ourBall && BALL_POS in L", "Right": "ourBall && BALL_POS in R",
        "Lower": "ourBall && BALL_POS in D", "Far": "ourBall && BALL_POS in F",
        "Many": "ourBall && BALL_POS in W && n_own_active >= 2",
        "Theirs": "theirBall && BALL_POS in W", "Target": "ourBall && BALL_POS in T",
        "Loose": "looseBall && BALL_POS in T",
    }
    text = "\n".join([
        'import "tu"',
        "zone T = rect({0, 0}, {4, 2})", "zone L = rect({-1, -1}, {2, 3})",
        "zone R = rect({2, -1}, {5, 3})", "zone F = rect({2.01, -1}, {5, 3})",
        "zone D = rect({-1, -1}, {5, 1})", "zone W = rect({-7, -11}, {7, 11})",
        *(f"play {n} {{\n  pre {pre}\n  robots 1..5\n  {_ROLES}\n}}" for n, pre in cases.items()),
        "",
    ])
    cr = compile_text(text, "<shadow>")
    assert cr.ok, cr.render_diagnostics()
    res = cr.resolved
    an = Analysis(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    p = res.plays
    f = {n: boxform.play_form(dom, p[n]) for n in cases}
    for higher, want in ((["Left", "Right"], True), (["Left", "Far"], False),
                         (["Lower", "Left", "Far"], False), (["Many"], False),
                         (["Many", "Left", "Right"], True), (["Theirs"], False),
                         (["Left", "Right", "Theirs"], True)):
        got = boxform.covered(dom, f["Target"], [f[n] for n in higher])  # type: ignore[arg-type,misc]
        assert got is want, higher
        assert (not got) == _z3_free(an, p["Target"], [p[n] for n in higher]), higher
    assert boxform.covered(dom, f["Loose"], [f["Left"], f["Right"]]) is False  # type: ignore[arg-type]


def test_box_form_team_size_answers_agree_with_z3(generated: dict[int, Path]) -> None:
    """``boxform.applies_with`` (the team-size witnesses' question) gives z3's answer."""
    cr = compile_file(generated[20])
    res = cr.resolved
    an = Analysis(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    seen = set()
    for p in [p for p in res.plays.values() if p.name.startswith("Gen")]:
        form = boxform.play_form(dom, p)
        assert form is not None
        for n in range(0, res.team.own + 2):
            got = boxform.applies_with(dom, form, frozenset({n}))
            assert got == an.solver.sat(an.applies(p), an.enc.n_play_robots() == n), (p.name, n)
            seen.add(got)
    assert seen == {True, False}


def test_box_form_containment_agrees_with_z3(generated: dict[int, Path]) -> None:
    """``boxform.within`` (the per-play questions, invariant-not-implied among them,
    answered off the box forms) gives z3's answer: for every play against its
    invariant, and for every pair of plays."""
    cr = compile_file(generated[20])
    res = cr.resolved
    an = Analysis(res)
    dom = boxform.domain_form(res)
    assert dom is not None
    plays = [p for p in res.plays.values() if p.name.startswith("Gen")]
    forms = [boxform.play_form(dom, p) for p in plays]
    seen = set()
    for p, f in zip(plays, forms, strict=True):
        inv = boxform.expr_form(dom, p.invariant)
        assert f is not None and inv is not None
        assert boxform.within(dom, f, inv) == (not an.solver.sat(
            an.applies(p), z3.Not(an.enc.expr(p.invariant))))
        for q, g in zip(plays, forms, strict=True):
            assert g is not None
            got = boxform.within(dom, f, g)
            assert got == (not an.solver.sat(an.applies(p), z3.Not(an.applies(q)))), (p.name, q.name)
            seen.add(got)
    assert seen == {True, False}
