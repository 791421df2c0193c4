"""Set-up files beyond the placement: possession, game state, active flags, hold
timers, sensing, per-robot world models, expect, playbook; the writer."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from stp.errors import ConfigError
from stp.robot import Command
from stp.sim.env import SimEnv
from stp.sim.setup_file import load_setup
from stp.sim.setup_write import (
    BALL_GAP_M,
    ROBOT_GAP_M,
    place_validly,
    placement_bounds,
    write_setup,
)
from stp.world import GameState, Possession

BASE: dict[str, Any] = {"ours": [{"id": 1, "pos": [0, -5]}, {"id": 2, "pos": [2, -5]}],
                        "theirs": [{"id": 1, "pos": [0, 5]}], "ball": {"pos": [0, 0]},
                        "opp_policy": "idle", "own_policy": "idle"}


def _load(tmp_path: Path, extra: dict[str, Any]) -> Any:
    f = tmp_path / "s.json"
    f.write_text(json.dumps({**BASE, **extra}))
    return load_setup(f)


def _error(tmp_path: Path, extra: dict[str, Any]) -> str:
    with pytest.raises(ConfigError) as e:
        _load(tmp_path, extra)
    msg = str(e.value)
    assert str(tmp_path / "s.json") in msg
    return msg


@pytest.mark.parametrize("extra, key", [
    ({"possession": "mine"}, "'possession'"),
    ({"game": "halftime"}, "'game'"),
    ({"hold_timers": "later"}, "'hold_timers'"),
    ({"hold_timers": {"we_have_ball": "soon"}}, "'hold_timers.we_have_ball'"),
    ({"sensing": "perfect"}, "'sensing'"),
    ({"world_models": {"7": {}}}, "'world_models.7'"),
    ({"world_models": {"1": {"ball": {"pos": [0, "a"]}}}}, "'world_models.1.ball.pos[1]'"),
    ({"world_models": {"1": {"ball": {"age_s": -1}}}}, "'world_models.1.ball.age_s'"),
    ({"world_models": {"1": {"theirs": [{"id": 9, "pos": [0, 0]}]}}},
     "'world_models.1.theirs[0].id'"),
    ({"world_models": {"1": {"eyes": 2}}}, "'world_models.1.eyes'"),
    ({"expect": {"claims": []}}, "'expect.claims'"),
    ({"expect": {"claims": [{"at": "later", "play": None}]}}, "'expect.claims[0].at'"),
    ({"expect": {"claims": [{"robots": [5], "play": None}]}}, "'expect.claims[0].robots'"),
    ({"expect": {"claims": [{"robots": "all"}]}}, "'expect.claims[0]'"),
    ({"expect": {"claims": [{"applicable": {"A": "yes"}}]}}, "'expect.claims[0].applicable.A'"),
    ({"expect": {"settle_s": -1, "claims": [{"play": None}]}}, "'expect.settle_s'"),
    ({"playbook": {"file": 3}}, "'playbook.file'"),
    ({"finding": {"line": "x"}}, "'finding.line'"),
    ({"notes": "n"}, "'notes'"),
    ({"running": "Attack"}, "'running'"),
    ({"running": {}}, "'running.play'"),
    ({"running": {"play": 3}}, "'running.play'"),
    ({"running": {"play": "A", "roles": {}}}, "'running.roles'"),
    ({"expect": {"claims": [{"vote_among": []}]}}, "'expect.claims[0].vote_among'"),
    ({"expect": {"claims": [{"vote_among": ["A", 2]}]}}, "'expect.claims[0].vote_among[1]'"),
    ({"ours": [{"id": 1, "pos": [0, -5], "active": "no"}]}, "'ours[0].active'"),
])
def test_bad_new_keys_name_the_file_and_key(tmp_path: Path, extra: dict[str, Any], key: str) -> None:
    assert f"key {key}" in _error(tmp_path, extra)


def test_possession_must_agree_with_the_holder(tmp_path: Path) -> None:
    msg = _error(tmp_path, {"possession": "theirs", "ball": {"holder": {"team": "ours", "id": 1}}})
    assert "key 'possession'" in msg and "contradicts ball.holder" in msg


def test_a_ball_inside_a_robot_is_refused(tmp_path: Path) -> None:
    msg = _error(tmp_path, {"ball": {"pos": [0.1, -5.0]}})
    assert "key 'ball.pos'" in msg and "overlap robot ours 1" in msg


def test_the_start_state_reaches_the_world_models(tmp_path: Path) -> None:
    sc = _load(tmp_path, {
        "possession": "ours", "game": "freekick_ours", "sensing": "ideal",
        "ours": [{"id": 1, "pos": [0, -5]}, {"id": 2, "pos": [2, -5], "active": False}],
        "world_models": {"1": {"ball": {"pos": [0.3, 0.1]}, "theirs": [{"id": 1, "pos": [1, 5]}]},
                         "2": {"ball": {"age_s": 0.5}}},
        "hold_timers": "run_out"})
    assert sc.sensing_model == "ideal" and sc.start.hold_timers == "run_out"
    env = SimEnv(sc)
    env.reset(seed=0)
    for _ in range(12):
        env.step()
    w1, w2 = env.observe(1), env.observe(2)
    assert w1.possession is Possession.OURS and w1.game is GameState.FREEKICK_OURS
    assert [x.active for x in w1.own] == [True, False] and w1.n_own_active == 1
    assert w1.ball.pos == pytest.approx((0.3, 0.1)) and w1.opponents[0].pos == pytest.approx((1, 5))
    assert w2.ball.pos == pytest.approx((0.0, 0.0)) and w2.ball.age_s == pytest.approx(0.5 + w2.t_s)
    assert w2.opponents[0].pos == pytest.approx((0, 5))  # only robot 1 believes otherwise
    assert env.true_state().ball.pos == pytest.approx((0.0, 0.0))
    assert [x.active for x in env.true_state().own] == [True, False]  # recordings show it
    # the inactive robot ignores commands; the active one follows them
    for _ in range(50):
        env.step({1: Command(vel=(0.5, 0.0)), 2: Command(vel=(0.5, 0.0))})
    own = {x.id: x for x in env.true_state().own}
    assert own[2].pos == pytest.approx((2.0, -5.0), abs=1e-6) and own[1].pos[0] > 0.1


def test_a_set_piece_start_runs_once_the_ball_is_touched(tmp_path: Path) -> None:
    sc = _load(tmp_path, {"game": "kickoff_ours", "ours": [{"id": 1, "pos": [0, -0.5]}]})
    env = SimEnv(sc)
    env.reset(seed=0)
    assert env.true_state().game is GameState.KICKOFF_OURS
    for _ in range(200):
        env.step({1: Command(vel=(0.0, 1.0))})  # drive into the ball
    assert env.true_state().game is GameState.RUNNING


def test_a_start_possession_without_holder_is_kept_until_someone_takes_it(tmp_path: Path) -> None:
    env = SimEnv(_load(tmp_path, {"possession": "theirs"}))
    env.reset(seed=0)
    for _ in range(100):
        env.step()
    assert env.true_state().possession is Possession.THEIRS


def test_place_validly_moves_free_robots_and_reports_fixed_ones() -> None:
    data = {"ball": {"pos": [0.0, 0.0]},
            "ours": [{"id": 0, "pos": [0.2, 0.0], "heading": 0.0},
                     {"id": 1, "pos": [5.0, 5.0]}, {"id": 2, "pos": [5.1, 5.0]},
                     {"id": 3, "pos": [0.0, -5.0], "active": False}],
            "theirs": [{"id": 0, "pos": [0.0, 11.2], "heading": 0.0}]}
    out, problems = place_validly(data, {("ours", 2), ("ours", 3), ("theirs", 0)})
    assert [k for k, _ in problems] == [("ours", 0)] and "touch the ball" in problems[0][1]
    pos = {(t, r["id"]): tuple(r["pos"]) for t in ("ours", "theirs") for r in out[t]}
    assert math.dist(pos[("ours", 2)], pos[("ours", 1)]) >= ROBOT_GAP_M
    assert abs(pos[("ours", 3)][0]) > 7.0  # an inactive robot waits beside the field
    out2, problems2 = place_validly(data, {("ours", 0), ("ours", 2), ("ours", 3), ("theirs", 0)})
    assert not problems2
    pos = {(t, r["id"]): tuple(r["pos"]) for t in ("ours", "theirs") for r in out2[t]}
    assert math.dist(pos[("ours", 0)], (0.0, 0.0)) >= BALL_GAP_M


def test_place_validly_keeps_what_accept_asks_for() -> None:
    # an opponent on the ball at the halfway line: the nearest free spot without a
    # test may cross the line; with one that keeps it in our half (y < 0), it stays
    data = {"ball": {"pos": [0.0, 0.0]},
            "theirs": [{"id": 0, "pos": [0.0, -0.05], "heading": 0.0}]}

    def in_own_half(d: dict) -> bool:
        return all(r["pos"][1] < 0 for r in d["theirs"])

    out, problems = place_validly(data, {("theirs", 0)}, accept=in_own_half)
    assert not problems
    p = out["theirs"][0]["pos"]
    assert p[1] < 0 and math.dist(p, (0.0, 0.0)) >= BALL_GAP_M
    never, problems = place_validly(data, {("theirs", 0)}, accept=lambda d: False)
    assert [k for k, _ in problems] == [("theirs", 0)]


def test_place_validly_moves_a_ball_off_the_wall_only_when_allowed() -> None:
    # (the game stopped: a ball in the run-off is out of play, reported while it runs)
    data = {"ball": {"pos": [8.45, 12.45]}, "ours": [{"id": 0, "pos": [0, 0]}],
            "game": "stopped"}
    _, problems = place_validly(data, set())
    assert problems and problems[0][0] is None and "the wall" in problems[0][1]
    out, problems = place_validly(data, set(), ball_movable=True)
    assert not problems and math.dist(out["ball"]["pos"], (8.45, 12.45)) <= 0.5


def test_write_setup_validates_and_is_stable(tmp_path: Path) -> None:
    data = {**BASE, "possession": "none", "expect": {"claims": [{"play": None}]}}
    a = write_setup(tmp_path / "a.json", data).read_bytes()
    b = write_setup(tmp_path / "b.json", data).read_bytes()
    assert a == b and b'"pos": [0, -5]' in a
    with pytest.raises(ConfigError, match="key 'possession'"):
        write_setup(tmp_path / "c.json", {**BASE, "possession": 3})
    assert not (tmp_path / "c.json").exists()




def test_running_reaches_the_start_state(tmp_path: Path) -> None:
    setup = _load(tmp_path, {"running": {"play": "Attack"}})
    assert setup.start.running == "Attack"
    assert _load(tmp_path, {}).start.running is None


def test_placement_bounds_place_as_they_are_and_match_the_docs(tmp_path: Path) -> None:
    """A robot at the bounds' corners (any heading) and a ball at theirs are valid
    set-ups; the figures are the ones docs/simulator.md gives."""
    b = placement_bounds()
    assert (b.robot_x, b.robot_y, b.ball_x, b.ball_y) == (8.032, 10.52, 7.06, 10.84)
    assert (b.ball_y_line, b.goal_clear_x) == (11.06, 1.485)
    doc = (Path(__file__).resolve().parents[2] / "docs" / "simulator.md").read_text()
    for v in ("8.032", "10.52", "7.06", "10.84", "11.06", "1.485"):
        assert v in doc
    for x, y in ((b.ball_x, 0.0), (-b.ball_x, b.ball_y_line), (b.goal_clear_x, -b.ball_y_line)):
        data = {"ours": [{"id": 1, "pos": [0.0, 0.0]}], "ball": {"pos": [x, y]}}
        placed, problems = place_validly(data, ())
        assert problems == [], (x, y)
        write_setup(tmp_path / "line.json", data)  # on the line: valid, and in play
    for sx in (1, -1):
        for sy in (1, -1):
            for heading in (0.0, 0.7854):
                data = {"ours": [{"id": 1, "pos": [sx * b.robot_x, sy * b.robot_y],
                                  "heading": heading}],
                        "ball": {"pos": [sx * b.ball_x * 0.5, sy * b.ball_y]}}
                write_setup(tmp_path / "corner.json", data)  # raises when invalid


def test_stp_sim_reads_a_set_up_in_a_fresh_process(tmp_path: Path) -> None:
    # stp.sim imports its modules on first use: the set-up reader must still be
    # found when nothing imported it before (a fresh `stp sim --setup` process)
    import subprocess
    import sys

    f = tmp_path / "s.json"
    f.write_text(json.dumps({**BASE, "possession": "none"}))
    proc = subprocess.run([sys.executable, "-m", "stp.cli", "sim", "--setup", str(f),
                           "--duration", "0.1"], capture_output=True, text=True,
                          timeout=300, check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_a_ball_on_the_line_stays_in_play_and_one_over_it_is_reported(tmp_path: Path) -> None:
    """The placement bounds let the ball's centre lie just over a touch line (a ball
    is out only when wholly over it): the referee lets play go on. A ball wholly over
    the line is a problem ``place_validly`` reports, while the game runs."""
    b = placement_bounds()
    env = SimEnv(_load(tmp_path, {"ball": {"pos": [-b.ball_x, 3.0]}, "possession": "none"}))
    env.reset(seed=0)
    for _ in range(50):
        env.step()
    assert env.true_state().game is GameState.RUNNING
    over = {**BASE, "ball": {"pos": [-7.2, 3.0]}}
    _placed, problems = place_validly(over, ())
    assert [m for _k, m in problems] == [
        "the ball at (-7.2, 3) is wholly over the touch line: the referee stops the running "
        "game at once"]
    _placed, problems = place_validly({**over, "game": "stopped"}, ())
    assert problems == []
