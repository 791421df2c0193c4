"""Scenarios: seeded placements (attack zones 1 and 2, 5 v 5, 11 v 11, file
set-ups), validation of set-up files, and every scenario runs with its policies."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from stp.errors import ConfigError
from stp.sim.env import SimEnv
from stp.sim.scenarios import ZONE_1, ZONE_2, Attack, Match, eleven_v_eleven, make_scenario
from stp.sim.setup_file import load_setup
from stp.sim.teams import Team

SETUP = {
    "name": "drill",
    "ball": {"pos": [1.0, -2.0], "holder": {"team": "ours", "id": 2}},
    "ours": [{"id": 1, "pos": [0, -10.5], "heading": 1.5708}, {"id": 2, "pos": [1.0, -2.37]}],
    "theirs": [{"id": 1, "pos": [0, 5]}],
    "time_limit_s": 20,
}


def test_zones_are_the_papers() -> None:
    assert ZONE_1.vertices == ((-7.0, -8.0), (7.0, -8.0), (7.0, -3.0), (-7.0, -3.0))
    assert ZONE_2.vertices == ((-7.0, -2.0), (7.0, -2.0), (7.0, 4.0), (-7.0, 4.0))


@pytest.mark.parametrize("zone", [1, 2])
def test_attack_placement(zone: int) -> None:
    sc = Attack(zone=zone)
    zpoly = ZONE_1 if zone == 1 else ZONE_2
    balls = []
    for seed in range(40):
        p = sc.place(np.random.default_rng(seed))
        balls.append(p.ball_pos)
        assert zpoly.contains(p.ball_pos)
        ours = [r for r in p.robots if r.team is Team.OURS]
        theirs = [r for r in p.robots if r.team is Team.THEIRS]
        assert [r.id for r in ours] == [1, 2, 3, 4] and len(theirs) == 2
        assert ours[0].pos == (0.0, -10.5), "robot 1 keeps goal"
        assert all(r.pos[1] >= p.ball_pos[1] + 3.0 for r in theirs), "defenders goal-side"
        assert 1.0 <= math.dist(ours[1].pos, p.ball_pos) <= 2.5 and ours[1].pos[1] <= p.ball_pos[1]
        pts = [r.pos for r in p.robots] + [p.ball_pos]
        assert min(math.dist(a, b) for k, a in enumerate(pts) for b in pts[:k]) >= 0.8
        assert all(sc.field.in_field(q) for q in pts)
    xs, ys = zip(*balls, strict=True)
    assert max(xs) - min(xs) > 6 and max(ys) - min(ys) > 2, "spread over the zone"
    assert sc.place(np.random.default_rng(3)) == sc.place(np.random.default_rng(3))


def test_attack_zone_must_be_1_or_2() -> None:
    with pytest.raises(ConfigError, match="zone"):
        Attack(zone=3)


def test_match_and_eleven_placements() -> None:
    p = Match().place(np.random.default_rng(0))
    assert len(p.robots) == 10 and math.dist(p.ball_pos, (0, 0)) < 0.2
    assert all((r.pos[1] < 0) == (r.team is Team.OURS) for r in p.robots)
    p11 = eleven_v_eleven().place(np.random.default_rng(0))
    assert len(p11.robots) == 22
    pts = [r.pos for r in p11.robots]
    assert min(math.dist(a, b) for k, a in enumerate(pts) for b in pts[:k]) > 0.55


def test_make_scenario_names() -> None:
    assert make_scenario("attack", zone=2).zone == 2  # type: ignore[attr-defined]
    assert make_scenario("5v5").name == "5v5"
    assert len(make_scenario("11v11").own_ids) == 11
    with pytest.raises(ConfigError, match="unknown scenario"):
        make_scenario("7v7")
    with pytest.raises(ConfigError, match="set-up file"):
        make_scenario("file")


def test_setup_file_round_trip(tmp_path: Path) -> None:
    f = tmp_path / "s.json"
    f.write_text(json.dumps(SETUP))
    sc = make_scenario("file", setup=str(f))
    assert sc.name == "drill" and sc.own_ids == (1, 2) and sc.opp_ids == (1,)
    env = SimEnv(sc)
    env.reset(seed=1)
    assert env.holder() == (Team.OURS, 2)
    assert env.true_state().robot(1).pos == (0.0, -10.5)  # type: ignore[union-attr]


@pytest.mark.parametrize("patch, message", [
    ({"ours": [{"id": 1, "pos": [0, "a"]}]}, "ours[0].pos[1]': expected a number"),
    ({"ours": [{"id": 1, "pos": [0, 0], "speed": 3}]}, "ours[0].speed': unknown key"),
    ({"ours": [{"id": 1}]}, "ours[0].pos': missing"),
    ({"ours": [{"id": 1, "pos": [0, 0]}, {"id": 1, "pos": [3, 0]}]}, "appears twice"),
    ({"ours": [{"id": 1, "pos": [0, 0]}, {"id": 2, "pos": [0.2, 0]}]}, "overlap"),
    ({"ours": [{"id": 1, "pos": [0, 30]}]}, "outside the walls"),
    ({"ours": []}, "at least one robot"),
    ({"field": "msl99"}, "unknown field"),
    ({"field": {"length_m": -3}}, "field.length_m': expected a positive number"),
    ({"ball": {"holder": {"team": "ours", "id": 9}}}, "ball.holder.id"),
    ({"ball": {"holder": {"team": "reds", "id": 1}}}, "ball.holder.team"),
    ({"own_policy": 3}, "own_policy"),
    ({"version": 2}, "version"),
    ({"bogus": 1}, "'bogus': unknown key"),
])
def test_setup_file_errors_name_the_file_and_key(tmp_path: Path, patch: dict, message: str) -> None:
    f = tmp_path / "bad.json"
    f.write_text(json.dumps({**SETUP, **patch}))
    with pytest.raises(ConfigError) as e:
        load_setup(f)
    assert str(f) in str(e.value)
    assert message in str(e.value)


@pytest.mark.parametrize("content, message", [
    ("{not json", "not valid JSON"), ("[1, 2]", "must be a JSON object"), ("[" * 100000, "JSON"),
])
def test_setup_file_that_is_not_a_setup(tmp_path: Path, content: str, message: str) -> None:
    f = tmp_path / "bad.json"
    f.write_text(content)
    with pytest.raises(ConfigError, match=message):
        load_setup(f)
    with pytest.raises(ConfigError, match="cannot read"):
        load_setup(tmp_path / "missing.json")
    b = tmp_path / "bin.json"
    b.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(ConfigError, match="UTF-8"):
        load_setup(b)


@pytest.mark.parametrize("name", ["attack1", "attack2", "5v5", "11v11", "file"])
def test_every_scenario_runs_with_its_policies(name: str, tmp_path: Path) -> None:
    if name.startswith("attack"):
        sc = make_scenario("attack", zone=int(name[-1]))
    elif name == "file":
        f = tmp_path / "s.json"
        f.write_text(json.dumps(SETUP))
        sc = make_scenario("file", setup=str(f))
    else:
        sc = make_scenario(name)
    env = SimEnv(sc)
    state0, info = env.reset(seed=11)
    assert info["seed"] == 11
    moved = 0.0
    for _ in range(300):
        r = env.step()
    s = env.true_state()
    for a, b in zip(state0.own + state0.opponents, s.own + s.opponents, strict=True):
        moved = max(moved, math.dist(a.pos, b.pos))
    assert moved > 0.5, "the policies drive the robots"
    assert r.t_s == pytest.approx(3.0)


def test_ball_zones_equal_the_tu_vocabulary() -> None:
    loader = pytest.importorskip("stp.lang.loader", reason="the language loader is not there yet")
    from stp.lang import ir
    path = loader.prelude_path("tu")
    if not path.exists():
        pytest.skip("tu.stp is not written yet")
    res = loader.compile_file(path, "stp")
    assert res.ok, res.render_diagnostics()

    def num(e: object) -> float:
        if isinstance(e, ir.NumLit):
            return float(e.value)
        if isinstance(e, ir.Neg):
            return -num(e.operand)
        raise AssertionError(f"not a literal number: {e}")

    for name, zone in (("BALL_ZONE_1", ZONE_1), ("BALL_ZONE_2", ZONE_2)):
        decl = res.vocabulary[name]
        assert isinstance(decl, ir.ZoneDecl) and isinstance(decl.shape, ir.RectShape)
        c1, c2 = decl.shape.corner1, decl.shape.corner2
        assert isinstance(c1, ir.PointLit) and isinstance(c2, ir.PointLit)
        xs = sorted([num(c1.x), num(c2.x)])
        ys = sorted([num(c1.y), num(c2.y)])
        assert zone.vertices == ((xs[0], ys[0]), (xs[1], ys[0]), (xs[1], ys[1]), (xs[0], ys[1]))


def test_attack_on_the_small_field_stays_on_it() -> None:
    from stp.sim.field import MSL_18x12
    sc = Attack(zone=1, field=MSL_18x12)
    for seed in range(20):
        p = sc.place(np.random.default_rng(seed))
        assert MSL_18x12.in_field(p.ball_pos) and ZONE_1.contains(p.ball_pos)
        assert all(MSL_18x12.in_field(r.pos) for r in p.robots)
    env = SimEnv(sc)
    env.reset(seed=2)
    for _ in range(100):
        env.step()


def test_attack_ball_keeps_the_touch_line_margin_and_placements_pair() -> None:
    for zone in (1, 2):
        sc = Attack(zone=zone)
        xs = [sc.place(np.random.default_rng(s)).ball_pos[0] for s in range(200)]
        assert max(abs(x) for x in xs) <= 7.0 - sc.touchline_margin_m
        assert max(abs(x) for x in xs) > 7.0 - sc.touchline_margin_m - 0.5, "the zone is used"
    a = SimEnv(Attack(zone=1))
    b = SimEnv(Attack(zone=1), own_policy="idle", opp_policy="idle")
    assert a.reset(seed=11)[1]["placement"] == b.reset(seed=11)[1]["placement"], "paired arms"
    with pytest.raises(ConfigError, match="touchline_margin_m"):
        Attack(touchline_margin_m=-1.0)
