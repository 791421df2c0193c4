"""The legacy vocabularies (stp/lang/prelude/tu.stp, cmd.stp, cmd02.stp): they
declare every name of their dialect, and the shipped legacy playbooks compile
against them."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from stp.lang import ir
from stp.lang.frontends import native
from stp.lang.frontends._cmd02_params import TACTICS

ROOT = Path(__file__).resolve().parents[2]
PRELUDE = ROOT / "stp" / "lang" / "prelude"


def declared(name: str) -> dict[str, ir.Item]:
    module, diags = native.parse((PRELUDE / f"{name}.stp").read_text(encoding="utf-8"),
                                 f"{name}.stp")
    assert diags == [], diags
    names: dict[str, ir.Item] = {}
    for item in module.items:
        if isinstance(item, ir.Tactic):  # tactics have their own namespace
            continue
        key = getattr(item, "name", None)
        if isinstance(key, str):
            names[key] = item
    return names


def test_tu_vocabulary() -> None:
    names = declared("tu")
    for n in ("ourBall", "theirBall", "looseBall", "ballZone1", "ballZone2", "ZONE_A", "ZONE_B",
              "PENALTYAREA_CORNER_LEFT", "PENALTYAREA_CORNER_RIGHT", "bare_int_in_condition"):
        assert n in names, n
    setting = names["bare_int_in_condition"]
    assert isinstance(setting, ir.SettingDecl) and setting.value == ir.Name("n_own_active")
    zone1, zone2 = names["BALL_ZONE_1"], names["BALL_ZONE_2"]
    assert isinstance(zone1, ir.ZoneDecl) and isinstance(zone2, ir.ZoneDecl)
    # exactly the numbers the simulator's attack scenario uses
    assert zone1.shape == ir.RectShape(ir.PointLit(ir.NumLit(Fraction(-7)), ir.NumLit(Fraction(-8))),
                                       ir.PointLit(ir.NumLit(Fraction(7)), ir.NumLit(Fraction(-3))))
    assert zone2.shape == ir.RectShape(ir.PointLit(ir.NumLit(Fraction(-7)), ir.NumLit(Fraction(-2))),
                                       ir.PointLit(ir.NumLit(Fraction(7)), ir.NumLit(Fraction(4))))


def test_cmd_vocabulary() -> None:
    names = declared("cmd")
    for n in ("their_side", "our_side", "opp_our_side", "offense", "defense",
              "front_center", "front_left", "front_right"):
        assert n in names, n


def test_cmd02_vocabulary_declares_every_name_of_the_format() -> None:
    names = declared("cmd02")
    preds = ["offense", "defense", "their_ball", "our_ball", "loose_ball", "their_side",
             "our_side", "midfield", "our_kickoff", "their_kickoff", "our_freekick",
             "their_freekick", "our_penalty", "their_penalty", "ball_x_gt", "ball_x_lt",
             "ball_absy_gt", "ball_absy_lt", "in_our_corner", "in_their_corner",
             "n_opponents_our_side"]
    for n in preds:
        assert isinstance(names.get(n), ir.PredicateDecl), n
    for n in ("best_shot", "most_downfield", "most_upfield", "closest_to_ball",
              "closest_to_shot", "best_pass", "goalie"):
        assert isinstance(names.get(n), ir.DecisionDecl), n
    for n in ("side_ball", "side_strong", "side_ball_or_strong", "side_gui", "dynamic",
              "dynamic_angle", "seg_region", "circle_region", "side_ball_angle"):
        assert isinstance(names.get(n), ir.DecisionDecl), n
    assert isinstance(names.get("MM"), ir.ConstDecl)
    # every tactic the front end knows is declared with the same parameter count
    module, _ = native.parse((PRELUDE / "cmd02.stp").read_text(), "cmd02.stp")
    tactics = {t.name: t for t in module.of_type(ir.Tactic)}
    assert set(tactics) == set(TACTICS)
    for name, specs in TACTICS.items():
        params = tactics[name].params
        assert [p.name for p in params] == [s.name for s in specs], name
        assert [p.default is not None for p in params] == [s.optional for s in specs], name


LEGACY = sorted(p for p in (ROOT / "playbooks").rglob("*")
                if p.suffix in (".tu", ".cmd", ".ply", ".plb"))


@pytest.mark.skipif(not (PRELUDE / "msl.stp").exists(), reason="the msl prelude is not there yet")
@pytest.mark.parametrize("path", LEGACY, ids=lambda p: p.name)
def test_shipped_legacy_playbooks_compile(path: Path) -> None:
    from stp.lang.loader import compile_file

    result = compile_file(str(path))
    assert result.ok, result.render_diagnostics()


def test_game_state_names_agree_everywhere() -> None:
    """``stp.world.GameState`` values are the msl vocabulary's game states, and the
    docs and the prelude call them by those names (`kickoff_ours`, not `our_kickoff`)."""
    from stp.lang.loader import compile_text
    from stp.world import GameState

    prog = compile_text('import "msl"\n', "g.stp").program
    assert prog.game_states is not None
    assert set(prog.game_states.members) == {g.value for g in GameState}
    root = Path(__file__).parents[2]
    for rel in ("docs/recording-format.md", "docs/language.md", "stp/lang/prelude/msl_base.stp"):
        text = (root / rel).read_text(encoding="utf-8")
        assert "OUR_KICKOFF" not in text and "`our_kickoff`, ..." not in text, rel
