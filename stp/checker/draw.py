"""Pictures of findings: ``stp lint --png DIR`` (``docs/checker.md``, "Pictures").

Each finding with a witness or a region becomes one PNG, drawn by the simulator's
snapshot renderer (:func:`stp.sim.render.render_frame_png`): the witness's ball,
robots (inactive ones grey), possession and game state, and the finding's region
highlighted:

- ``coverage-gap``: the gap's boxes over the ball position, as the finding reports
  them (``exact`` or ``approx.``);
- ``precondition-overlap``, ``shadowed-play``, ``invariant-not-implied``: the ball
  positions at which the finding's claims about its witness still hold, the
  witness's other values kept (the field cut at every coordinate the conditions
  mention, each cell tested at its centre by the fast evaluator, cells merged into
  boxes, as for gap regions).

The file name is ``<check>-<plays>-<fingerprint[:10]>.png`` (plays joined by ``+``,
at most three, characters outside ``[A-Za-z0-9_.-]`` replaced), so it does not
depend on line numbers. The pictures are byte-identical from run to run (fixed hash
salt, no date or software metadata).

The field is the vocabulary's (its ``FIELD_LENGTH``, ``FIELD_WIDTH``... constants),
the one the conditions speak about.
"""

from __future__ import annotations

import re
import textwrap
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from stp.geometry import Polygon
from stp.lang.ir.resolve import Resolved

from .findings import Finding
from .witness import Witness, describe_world

__all__ = ["png_name", "field_of", "finding_boxes", "draw_finding", "draw_findings",
           "draw_boxes", "draw_diff", "diff_png_path", "REGION_CHECKS", "Box4"]

REGION_CHECKS = frozenset({"precondition-overlap", "shadowed-play", "invariant-not-implied"})
"""The checks whose region is computed from the witness's claims (gaps carry theirs)."""

Box4 = tuple[Fraction, Fraction, Fraction, Fraction]
"""A box of ball positions ``(x0, x1, y0, y1)`` in metres (MSL axes)."""

_MAX_BOXES = 8

# the vocabulary's field constants (stp/lang/prelude/msl_field.stp) -> the renderer's keys
_FIELD_CONSTS = {"FIELD_LENGTH": "length_m", "FIELD_WIDTH": "width_m", "RUNOFF": "runoff_m",
                 "CIRCLERADIUS": "centre_circle_radius_m",
                 "PENALTY_AREA_WIDTH": "penalty_area_width_m",
                 "PENALTY_AREA_DEPTH": "penalty_area_depth_m",
                 "GOAL_AREA_WIDTH": "goal_area_width_m", "GOAL_AREA_DEPTH": "goal_area_depth_m",
                 "GOAL_WIDTH": "goal_width_m", "GOAL_DEPTH": "goal_depth_m",
                 "PENALTY_MARK_DISTANCE": "penalty_mark_distance_m"}


def png_name(f: Finding) -> str:
    """The finding's file name: check, plays and fingerprint (no line numbers)."""
    plays = "+".join(f.plays[:3]) + ("+more" if len(f.plays) > 3 else "")
    stem = f"{f.check}-{plays}" if plays else f.check
    stem = re.sub(r"[^A-Za-z0-9_.+-]", "_", stem)[:80]
    return f"{stem}-{f.fingerprint[:10]}.png"


def field_of(vocabulary: Mapping[str, Any]) -> dict[str, float]:
    """The field the vocabulary declares, as :func:`~stp.sim.render.render_frame_png`
    takes it (the default MSL field for what it leaves out)."""
    from stp.lang import ir
    from stp.sim.recording import DEFAULT_FIELD

    out = dict(DEFAULT_FIELD)
    for name, key in _FIELD_CONSTS.items():
        decl = vocabulary.get(name)
        v = getattr(decl, "value", None)
        if isinstance(decl, ir.ConstDecl) and isinstance(v, ir.NumLit):
            out[key] = float(v.value)
    return out


def _cells_boxes(res: Resolved, w: Witness, exprs: list[Any],
                 holds: Callable[[Witness], bool], bounds: Box4) -> list[Box4]:
    from .regions import _cuts, _merge, _with_ball

    lo, hi = (bounds[0], bounds[2]), (bounds[1], bounds[3])
    xs, ys, _curved = _cuts(exprs, lo, hi)
    cells = set()
    for j in range(len(ys) - 1):
        for i in range(len(xs) - 1):
            wc = replace(w, world=_with_ball(w.world, (xs[i] + xs[i + 1]) / 2,
                                             (ys[j] + ys[j + 1]) / 2))
            if holds(wc):
                cells.add((i, j))
    return [(xs[i0], xs[i1 + 1], ys[j0], ys[j1 + 1])
            for i0, i1, j0, j1 in _merge(frozenset(cells), xs, ys)[:_MAX_BOXES]]


def _bounds(fld: Mapping[str, float]) -> Box4:
    hx = Fraction(fld["width_m"] / 2 + fld["runoff_m"]).limit_denominator(1000)
    hy = Fraction(fld["length_m"] / 2 + fld["runoff_m"]).limit_denominator(1000)
    return (-hx, hx, -hy, hy)


def finding_boxes(res: Resolved, f: Finding, fld: Mapping[str, float]) -> list[tuple[Box4, str]]:
    """The finding's region as labelled boxes (empty: no region to draw)."""
    if f.check == "coverage-gap":
        region = f.data.get("region") or {}
        return [((Fraction(b["x"][0]).limit_denominator(10**6),
                  Fraction(b["x"][1]).limit_denominator(10**6),
                  Fraction(b["y"][0]).limit_denominator(10**6),
                  Fraction(b["y"][1]).limit_denominator(10**6)),
                 "gap" if b.get("exact") else "gap (approx.)")
                for b in region.get("boxes", [])]
    if f.check not in REGION_CHECKS or f.witness is None or f.witness.boundary_only:
        return []
    from .confirm import _holds, claims

    stmts = claims(res, f)
    if not stmts or any(s.split(" ", 1)[1] not in res.plays for s, _ in stmts):
        return []
    plays = {s.split(" ", 1)[1] for s, _ in stmts}
    exprs = [e for p in sorted(plays) for e in (res.plays[p].precondition,
                                                 res.plays[p].invariant)]

    def holds(w: Witness) -> bool:
        return all(_holds(res, f, w, s, False) == want for s, want in stmts)

    label = {"precondition-overlap": "both apply", "shadowed-play": "both apply",
             "invariant-not-implied": "applies, invariant fails"}[f.check]
    return [(b, label) for b in _cells_boxes(res, f.witness, exprs, holds, _bounds(fld))]


def _polygon(b: Box4) -> Polygon:
    x0, x1, y0, y1 = (float(v) for v in b)
    return Polygon(((x0, y0), (x1, y0), (x1, y1), (x0, y1)))


def _frame(w: Witness | None) -> Any:
    from stp.sim.recording import Frame
    from stp.world import BallState, WorldState

    if w is None:
        return Frame(WorldState(0.0, BallState((0.0, 0.0), (0.0, 0.0)), (), ()))
    ann = {x.id: {"label": "has ball"} for x in w.world.own if x.has_ball and x.active}
    return Frame(w.world, ann)


def draw_boxes(path: Path, fld: Mapping[str, float], witness: Witness | None,
               boxes: Sequence[tuple[Box4, str]], title: str, caption: Sequence[str]) -> Path:
    """One picture: the witness (if any) and the labelled boxes."""
    from stp.sim.render import render_frame_png

    regions = [(label, _polygon(b)) for b, label in boxes]
    return render_frame_png(_frame(witness), path, field=fld, title=title, regions=regions,
                            caption=caption, show_inactive=True)


def draw_finding(res: Resolved, f: Finding, fld: Mapping[str, float], out_dir: Path) -> Path | None:
    """Draw one finding into ``out_dir`` (``None``: it has no witness and no region)."""
    boxes = finding_boxes(res, f, fld)
    if f.witness is None and not boxes:
        return None
    d = f.diagnostic
    caption = textwrap.wrap(d.message, 150)[:3]
    if f.witness is not None:
        caption += textwrap.wrap("witness: " + describe_world(f.witness), 150)[:2]
    return draw_boxes(out_dir / png_name(f), fld, f.witness, boxes,
                      f"{d.severity}[{d.code}] {d.check}", caption)


def draw_findings(findings: Iterable[Finding], programs: Sequence[tuple[Resolved, Mapping[str, Any]]],
                  out_dir: Path) -> tuple[list[Path], int]:
    """Draw every finding that has a witness or a region; ``programs`` are the checked
    programs with their vocabularies. Returns the pictures written and the number of
    findings with nothing to draw."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    skipped = 0
    for f in findings:
        prog = _program_of(f, programs)
        if prog is None:
            skipped += 1
            continue
        res, vocab = prog
        p = draw_finding(res, f, field_of(vocab), out_dir)
        if p is None:
            skipped += 1
        else:
            written.append(p)
    return written, skipped


def _program_of(f: Finding, programs: Sequence[tuple[Resolved, Mapping[str, Any]]]
                ) -> tuple[Resolved, Mapping[str, Any]] | None:
    pb = f.data.get("playbook") if isinstance(f.data, Mapping) else None
    for res, vocab in programs:
        if f.plays and all(p in res.plays for p in f.plays[:1]) and (
                pb is None or pb in res.playbooks):
            return res, vocab
        if not f.plays and pb is not None and pb in res.playbooks:
            return res, vocab
    return None



def diff_png_path(target: str) -> Path:
    """``stp diff --png``'s file: ``target`` itself when it ends in ``.png``, else
    ``diff.png`` in the folder ``target`` (created)."""
    p = Path(target)
    if p.suffix.lower() == ".png":
        return p
    p.mkdir(parents=True, exist_ok=True)
    return p / "diff.png"


def draw_diff(changes: Sequence[Any], fld: Mapping[str, float], path: Path,
              title: str = "stp diff") -> Path:
    """The field map of ``stp diff``: each change's boxes labelled "was X, now Y", the
    ball at the first change's witness, each change's witness in the caption."""
    boxes: list[tuple[Box4, str]] = []
    caption: list[str] = []
    for k, c in enumerate(changes, 1):
        label = f"{k}: was {c.was}, now {c.now}"
        boxes += [(b, label) for b in c.boxes]
        caption.append(textwrap.shorten(f"{label}; witness: {describe_world(c.witness)}", 160))
    if not changes:
        caption = ["no change: the same play is selected in every settled state"]
    witness = changes[0].witness if changes else None
    if witness is not None:  # a map of regions: the witness's robots would only clutter it
        witness = replace(witness, world=replace(witness.world, own=(), opponents=()))
    return draw_boxes(path, fld, witness, boxes, title, caption[:8])
