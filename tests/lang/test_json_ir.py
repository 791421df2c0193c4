"""The JSON form of the IR: shape, exact numbers, determinism, and the schema."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from stp.lang import ir
from stp.lang.ir.jsonform import dumps, node_to_json, result_to_json
from stp.lang.loader import compile_file, compile_text
from tests.lang._schema import errors

ROOT = Path(__file__).parents[2]
SCHEMA = json.loads((ROOT / "docs" / "ir.schema.json").read_text(encoding="utf-8"))
FIXTURES = Path(__file__).parent / "fixtures" / "errors"

NATIVE = '''
import "_vocab.stp"
zone WEDGE = polygon({0, 0}, {2, 0}, {1, 2})
zone TILTED = rotrect({0, 0}, 4, 1, 0.5)
zone CIRCLE = disc({0, 0}, CIRCLERADIUS)
pred crowded = count(o in opponents: o.pos in ZONE_A) >= 2 hold 0.25
tactic Assist(z: zone) {
  initial wait
  state wait { do position_in_zone(z, GOAL); on event pass to me -> go; after 1.5 -> done }
  state go { do go_to_target(-{1, 2} + BALL_POS * 2); when !ourBall || crowded -> done }
  success state done
}
play Attack {
  pre ourBall && ball_x_gt(-1.25)
  inv ourBall
  robots 1..2
  timeout 30
  weight 1.5
  done succeeded when BALL_POS.y > 10
  orole 0 = choose_pass_receiver
  fixedroles (0 1) (1 0)
  role 0 main: Attacker { target BALL_POS; pin 1 }
  role 1 helper { tactics Assist(z: WEDGE), GoTo(GOAL); zone CIRCLE }
}
playbook main { select weights; default Attack; coverage ourBall; play Attack weight 2 }
'''


def _result() -> object:
    return compile_text(NATIVE, str(FIXTURES / "json_demo.stp"), use_cache=False)


def test_native_demo_compiles_and_validates() -> None:
    r = _result()
    assert r.ok, r.render_diagnostics()  # type: ignore[attr-defined]
    data = json.loads(dumps(r))  # type: ignore[arg-type]
    assert errors(data, SCHEMA, SCHEMA) == []
    play = data["plays"][0]
    assert play["name"] == "Attack"
    assert [x["name"] for x in play["roles"]] == ["main", "helper"]
    assert play["timeout"] == "30" and play["weight"] == "3/2"
    assert play["roles"][0]["pinned_robot"] == 1
    assert play["roles"][1]["tactics"][0]["args"][0]["name"] == "z"
    arg = play["precondition"]["operands"][1]["args"][0]
    # -1.25 stays exact: a negative literal, or the negation of 5/4.
    assert arg.get("value") == "-5/4" or arg["operand"]["value"] == "5/4"
    assert play["done"][0]["outcome"] == "succeeded"
    assert data["playbooks"][0]["selection"] == "weights"
    assert {t["name"] for t in data["tactics"]} >= {"Assist", "GoTo"}
    assert data["vocabulary"]["predicates"][0]["kind"] == "predicate_decl"
    for section in ("constants", "zones", "skills", "role_types"):
        assert data["vocabulary"][section], section
    assert (play["span"]["line"], play["span"]["column"]) == (13, 1)
    assert play["span"]["end_line"] > 13 and play["defaulted"] == []
    # clauses keep their own spans, with their ends
    assert {k: (v["line"], v["column"], v["end_line"], v["end_column"])
            for k, v in play.items() if k.endswith("_span")} == {
        "robots_span": (16, 3, 16, 14), "timeout_span": (17, 3, 17, 13),
        "weight_span": (18, 3, 18, 13)}
    tactic = next(t for t in data["tactics"] if "initial_span" in t)
    assert tactic["initial_span"]["line"] == tactic["span"]["line"] + 1
    book = data["playbooks"][0]
    assert book["select_span"]["column"] == 17 and book["default_span"]["column"] == 33


def test_defaulted_fields_are_marked() -> None:
    from stp.lang.loader import compile_text

    r = compile_text('import "msl"\nplay P { pre we_have_ball; role 0 g: Goalkeeper }\n', "d.stp")
    assert r.ok, r.render_diagnostics()
    play = next(p for p in result_to_json(r)["plays"] if p["name"] == "P")
    assert play["defaulted"] == ["invariant", "robots"] and "robots_span" not in play
    table2 = compile_text((ROOT / "playbooks/paper/table2.tu").read_text(), "table2.tu")
    (play,) = [p for p in result_to_json(table2)["plays"] if p["span"]["file"] == "table2.tu"]
    assert play["defaulted"] == ["robots"]
    prelude_files = {p["span"]["file"] for p in result_to_json(table2)["plays"]} | {
        d["span"]["file"] for d in result_to_json(table2)["vocabulary"]["predicates"]}
    assert "stp-prelude:msl_base.stp" in prelude_files


def test_output_is_deterministic() -> None:
    assert dumps(_result()) == dumps(_result())  # type: ignore[arg-type]


def test_validator_rejects_broken_documents() -> None:
    data = result_to_json(_result())  # type: ignore[arg-type]
    data["plays"][0]["roles"][0]["index"] = "zero"
    data["plays"][0]["weight"] = 1.5
    del data["plays"][0]["invariant"]
    found = errors(data, SCHEMA, SCHEMA)
    assert any("index" in e for e in found)
    assert any("weight" in e for e in found)
    assert any("invariant" in e for e in found)


def test_numbers_are_exact_strings() -> None:
    assert node_to_json(ir.NumLit(Fraction(1, 3))) == {"kind": "num_lit", "value": "1/3"}
    assert node_to_json(ir.NumLit(Fraction("0.1"))) == {"kind": "num_lit", "value": "1/10"}


@pytest.mark.parametrize("name", ["table1.cmd", "table2.tu"])
def test_paper_tables_validate(name: str) -> None:
    path = ROOT / "playbooks" / "paper" / name
    if not path.exists():
        pytest.skip("paper tables not shipped yet")
    r = compile_file(path)
    assert r.ok, r.render_diagnostics()
    assert errors(json.loads(dumps(r)), SCHEMA, SCHEMA) == []
