"""Set-up files: duplicate keys, positions clear of posts, nets and walls, the
ball holder's precedence over ball.pos, unknown policies, non-JSON numbers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from stp.errors import ConfigError
from stp.sim.field import MSL_22x14
from stp.sim.policy import known_policies
from stp.sim.setup_file import load_setup

BASE: dict[str, Any] = {"ours": [{"id": 1, "pos": [0, -5]}], "theirs": [{"id": 1, "pos": [0, 5]}]}
PX, PY = MSL_22x14.post_centres(1)[1]  # the right post of the goal we attack
WX, WY = MSL_22x14.wall_half_extents


def _load(tmp_path: Path, data: dict[str, Any] | str) -> Any:
    f = tmp_path / "s.json"
    f.write_text(data if isinstance(data, str) else json.dumps(data))
    return load_setup(f)


def _error(tmp_path: Path, data: dict[str, Any] | str) -> str:
    with pytest.raises(ConfigError) as e:
        _load(tmp_path, data)
    msg = str(e.value)
    assert str(tmp_path / "s.json") in msg
    return msg


@pytest.mark.parametrize("text, key", [
    ('{"ours": [{"id": 1, "pos": [0, 0]}], "name": "a", "name": "b"}', "'name'"),
    ('{"ours": [{"id": 1, "pos": [0, 0], "pos": [1, 1]}]}', "'pos'"),
    ('{"ours": [{"id": 1, "pos": [0, 0]}], "ball": {"pos": [1, 1], "pos": [2, 2]}}', "'pos'"),
])
def test_duplicate_keys_are_errors_naming_the_key(tmp_path: Path, text: str, key: str) -> None:
    msg = _error(tmp_path, text)
    assert key in msg and "twice" in msg


def test_non_json_numbers_are_refused(tmp_path: Path) -> None:
    assert "NaN" in _error(tmp_path, '{"ours": [{"id": 1, "pos": [0, NaN]}]}')
    assert "Infinity" in _error(tmp_path, '{"ours": [{"id": 1, "pos": [Infinity, 0]}]}')


@pytest.mark.parametrize("robot, key, what", [
    ({"id": 1, "pos": [PX, PY - 0.2]}, "ours[0].pos", "a post of the goal we attack"),
    ({"id": 1, "pos": [-PX, -PY]}, "ours[0].pos", "a post of our goal"),
    ({"id": 1, "pos": [0, MSL_22x14.half_length_m + MSL_22x14.goal_depth_m]}, "ours[0].pos",
     "the net of the goal we attack"),
    ({"id": 1, "pos": [WX - 0.2, 0], "heading": 0.0}, "ours[0].pos", "the wall"),
    ({"id": 1, "pos": [WX - 0.3, 0], "heading": 0.785}, "ours[0].pos", "the wall"),  # a corner
    ({"id": 1, "pos": [0, -WY - 1]}, "ours[0].pos", "outside the walls"),
    ({"id": 1, "pos": [WX + 0.01, 0]}, "ours[0].pos", "outside the walls"),
])
def test_robot_inside_a_post_net_or_wall_is_an_error(tmp_path: Path, robot: dict[str, Any],
                                                     key: str, what: str) -> None:
    msg = _error(tmp_path, {"ours": [robot]})
    assert f"key '{key}'" in msg and what in msg


def test_robot_near_but_clear_of_the_wall_and_posts_is_fine(tmp_path: Path) -> None:
    _load(tmp_path, {"ours": [{"id": 1, "pos": [WX - 0.35, 0], "heading": 0.0},
                              {"id": 2, "pos": [PX + 0.45, PY], "heading": 0.0},
                              {"id": 3, "pos": [0, MSL_22x14.half_length_m + 0.3], "heading": 0.0}]})


@pytest.mark.parametrize("pos, what", [
    ([PX, PY - 0.1], "a post"), ([0.0, WY - 0.1], "the wall"), ([WX + 1, 0], "outside the walls"),
])
def test_ball_inside_a_post_or_wall_is_an_error(tmp_path: Path, pos: list[float], what: str) -> None:
    msg = _error(tmp_path, {**BASE, "ball": {"pos": pos}})
    assert "key 'ball.pos'" in msg and what in msg


def test_ball_holder_takes_precedence_and_must_agree_with_pos(tmp_path: Path) -> None:
    ours = [{"id": 2, "pos": [1.0, -2.37], "heading": 1.5708}]
    holder = {"team": "ours", "id": 2}
    sc = _load(tmp_path, {"ours": ours, "ball": {"holder": holder}})
    assert sc.placement.holder is not None
    sc = _load(tmp_path, {"ours": ours, "ball": {"holder": holder, "pos": [1.0, -2.0]}})
    assert sc.placement.holder is not None
    msg = _error(tmp_path, {"ours": ours, "ball": {"holder": holder, "pos": [4.0, 3.0]}})
    assert "key 'ball.pos'" in msg and "mouth" in msg
    msg = _error(tmp_path, {"ours": ours, "ball": {"holder": holder, "vel": [1.0, 0.0]}})
    assert "key 'ball.vel'" in msg and "holder" in msg


@pytest.mark.parametrize("key", ["own_policy", "opp_policy"])
def test_unknown_policy_lists_the_known_ones(tmp_path: Path, key: str) -> None:
    msg = _error(tmp_path, {**BASE, key: "nope"})
    assert f"key '{key}'" in msg and "nope" in msg
    assert all(name in msg for name in known_policies())
    assert {"scripted", "defenders", "idle"} <= set(known_policies())


def test_known_policies_and_null_are_accepted(tmp_path: Path) -> None:
    sc = _load(tmp_path, {**BASE, "own_policy": "idle", "opp_policy": None})
    assert sc.own_policy == "idle" and sc.opp_policy is None


def test_deeply_nested_setup_is_an_error(tmp_path: Path) -> None:
    assert "nested too deeply" in _error(tmp_path, '{"ours": ' + "[" * 100_000 + "]" * 100_000 + "}")


def test_field_dimensions_are_bounded(tmp_path: Path) -> None:
    msg = _error(tmp_path, {**BASE, "field": {"length_m": 1e300}})
    assert "key 'field.length_m'" in msg and "at most 1000 m" in msg
