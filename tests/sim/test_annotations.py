"""Annotations of the scripted own team and the scripted defenders: recorded with
every frame of a run, drawn as labels, target crosses and zones (Fig. 4 style)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from stp.sim.env import SimConfig, SimEnv
from stp.sim.opponents import DefendersPolicy
from stp.sim.recording import Frame, Recording, Scalar, load_recording
from stp.sim.render import render_frame_png
from stp.sim.runner import run_simulation
from stp.sim.scenarios import Attack, eleven_v_eleven
from stp.sim.scripted import DEFAULT_SUPPORT_ZONE_NAMES, ScriptedPolicy
from stp.sim.sensing import SensingConfig
from stp.sim.skills._common import dist_point_segment
from stp.sim.teams import Team

OWN_ROLES = {"Goalkeeper", "AttackerMain", "AttackerAssist", "DefenderMain"}
TASKS = {"press", "cover", "chase", "clear", "keep"}
MAIN_RED = (0xE4, 0x1A, 0x1C)
OTHER_BLUE = (0x1F, 0x5F, 0xD1)


@pytest.fixture(scope="module")
def attack(tmp_path_factory: pytest.TempPathFactory) -> Recording:
    """A recorded 8 s attack from zone 1 (the scripted team against two defenders),
    with ideal sensing: these tests compare the annotations, which come from each
    robot's belief, with the recorded true state."""
    path = tmp_path_factory.mktemp("ann") / "attack.rec"
    cfg = SimConfig(sensing=SensingConfig.ideal())
    run_simulation(SimEnv(Attack(zone=1), cfg), seed=1, duration_s=8.0, record_path=path)
    return load_recording(path)


def _target(ann: Mapping[str, Scalar]) -> tuple[float, float] | None:
    x, y = ann.get("target_x"), ann.get("target_y")
    if x is None and y is None:
        return None
    assert isinstance(x, float) and isinstance(y, float), ann
    return (x, y)


def test_every_frame_after_the_first_control_tick_is_annotated(attack: Recording) -> None:
    h = attack.header
    first, rest = attack.frames[0], attack.frames[1:]
    assert first.annotations == {} and first.opponent_annotations == {}  # nothing decided yet
    assert len(rest) > 300
    for f in rest:
        assert set(f.annotations) == set(h.own_ids), f.t_s
        assert set(f.opponent_annotations) == set(h.opponent_ids), f.t_s


def test_own_team_roles_labels_targets_and_zones(attack: Recording) -> None:
    h = attack.header
    keeper = h.own_ids[0]
    for name in DEFAULT_SUPPORT_ZONE_NAMES:  # the support zones are in the header
        assert name in h.zones
    roles_seen: set[str] = set()
    skills_seen: set[str] = set()
    one_main = 0
    for f in attack.frames[1:]:
        roles = {rid: a["role"] for rid, a in f.annotations.items()}
        assert roles[keeper] == "Goalkeeper"
        assert set(roles.values()) <= OWN_ROLES
        # at most one robot plays AttackerMain (goes for, holds or receives the ball;
        # none while a pass rolls to the keeper)
        n_main = list(roles.values()).count("AttackerMain")
        assert n_main <= 1, (f.t_s, roles)
        one_main += n_main
        for rid, a in f.annotations.items():
            roles_seen.add(str(a["role"]))
            skills_seen.add(str(a["skill"]))
            t = _target(a)
            assert t is not None and all(math.isfinite(v) for v in t), (f.t_s, rid, a)
            assert abs(t[0]) < 9.0 and abs(t[1]) < 12.0  # on the pitch (the field frame)
            if a["role"] in ("AttackerAssist", "DefenderMain"):
                # a supporter names its zone, and positions at an open spot inside it
                zone = a["zone"]
                assert isinstance(zone, str) and zone in h.zones
                assert h.zones[zone].contains(t), (f.t_s, rid, zone, t)
                assert (a["role"] == "AttackerAssist") == (zone != "supportBack")
            else:
                assert "zone" not in a
            if a["role"] == "Goalkeeper" and a["skill"] == "keep_goal":
                assert t[1] < -9.0  # in front of our goal (-y)
    assert one_main > 0.8 * (len(attack.frames) - 1)
    assert {"Goalkeeper", "AttackerMain", "AttackerAssist"} <= roles_seen
    assert {"keep_goal", "intercept_ball", "position_in_zone"} <= skills_seen


def test_attacker_main_target_is_the_ball_it_goes_for(attack: Recording) -> None:
    near = 0
    checked = 0
    for f in attack.frames[1:]:
        b, v = f.state.ball.pos, f.state.ball.vel
        ahead = (b[0] + 20.0 * v[0], b[1] + 20.0 * v[1])
        for a in f.annotations.values():
            if a["skill"] == "intercept_ball":
                t = _target(a)
                assert t is not None
                checked += 1
                near += math.dist(t, b) < 2.0 or dist_point_segment(t, b, ahead) < 0.3
    assert checked > 20
    assert near / checked > 0.9  # the interception point lies on the ball's path


def test_defender_labels_tasks_and_targets(attack: Recording) -> None:
    press = 0
    for f in attack.frames[1:]:
        anns = f.opponent_annotations
        assert {a["label"] for a in anns.values()} == {"D1", "D2"}
        assert anns[1]["label"] == "D1" and anns[2]["label"] == "D2"
        b = f.state.ball.pos
        for a in anns.values():
            assert a["role"] == "Defender" and a["task"] in TASKS
            t = _target(a)
            assert t is not None and all(math.isfinite(v) for v in t), a
            if a["task"] == "press":
                # goal side of the ball, in the field frame: the defenders' goal is at +y
                d = math.dist(t, b)
                if d < 2.5:
                    press += 1
                    # (the target was set at the last control tick, up to 50 ms before
                    # the frame: the ball has moved since)
                    assert t[1] > b[1] - 0.5, (f.t_s, t, b)
    assert press > 10


def test_defenders_label_a_keeper_k() -> None:
    env = SimEnv(Attack(zone=2), opp_policy=DefendersPolicy(keeper=True))
    result = run_simulation(env, seed=4, duration_s=1.0, keep_frames=True)
    last = result.frames[-1].opponent_annotations
    assert last[1]["label"] == "K" and last[1]["role"] == "Goalkeeper"
    assert last[1]["task"] in ("keep", "clear")
    assert last[2]["label"] == "D1"
    t = _target(last[1])
    assert t is not None and t[1] > 9.0  # their goal is at +y in the field frame


def test_a_scripted_opponent_team_is_annotated_in_the_field_frame() -> None:
    env = SimEnv(eleven_v_eleven())
    result = run_simulation(env, seed=2, duration_s=1.0, keep_frames=True)
    frame = result.frames[-1]
    ours, theirs = frame.annotations, frame.opponent_annotations
    assert ours[1]["role"] == "Goalkeeper" and theirs[1]["role"] == "Goalkeeper"
    t_ours, t_theirs = _target(ours[1]), _target(theirs[1])
    assert t_ours is not None and t_ours[1] < -9.0
    assert t_theirs is not None and t_theirs[1] > 9.0
    zones = {a["zone"] for a in theirs.values() if "zone" in a}
    assert zones and all(isinstance(z, str) and z.startswith("their") for z in zones)
    pol = env._policies[Team.THEIRS]  # the header's zones are those of both policies
    assert isinstance(pol, ScriptedPolicy)
    their_zones = pol.zones(env, Team.THEIRS)
    mine = ScriptedPolicy()
    mine.reset(env, Team.OURS, None)
    for name, z in mine.zones(env, Team.OURS).items():
        mirrored = their_zones["their" + name[0].upper() + name[1:]]
        cx, cy = z.centroid()
        assert mirrored.contains((-cx, -cy)) and not mirrored.contains((cx, cy))


def test_annotations_are_computed_once_per_control_tick() -> None:
    env = SimEnv(Attack(zone=1))
    env.reset(seed=3)
    for _ in range(12):
        env.step()
    own, opp = env._policies[Team.OURS], env._policies[Team.THEIRS]
    assert isinstance(own, ScriptedPolicy) and isinstance(opp, DefendersPolicy)
    a1, d1 = own.annotations(env, Team.OURS), opp.annotations(env, Team.THEIRS)
    a2, d2 = own.annotations(env, Team.OURS), opp.annotations(env, Team.THEIRS)
    assert all(a1[k] is a2[k] for k in a1) and all(d1[k] is d2[k] for k in d1)  # cached
    for _ in range(env.config.control_every):
        env.step()
    a3 = own.annotations(env, Team.OURS)
    assert any(a3[k] is not a1[k] for k in a1)  # a new control tick: recomputed


# ------------------------------------------------------------------ pictures


def _pixels(p: Path) -> np.ndarray:
    import matplotlib.image

    img = matplotlib.image.imread(str(p))
    return (img[..., :3] * 255).round().astype(int)


def _exact(img: np.ndarray, rgb: tuple[int, int, int], tol: int = 3) -> np.ndarray:
    return np.all(np.abs(img - np.array(rgb)) <= tol, axis=-1)


def _strip(f: Frame) -> Frame:
    return replace(f, annotations={}, opponent_annotations={})


def test_the_snapshot_draws_crosses_at_the_targets(tmp_path: Path, attack: Recording) -> None:
    h = attack.header
    frame = attack.frame_at(2.0)
    assert {a["role"] for a in frame.annotations.values()} >= {"AttackerMain", "AttackerAssist"}
    with_ann = _pixels(render_frame_png(frame, tmp_path / "a.png", field=h.field, zones=h.zones))
    bare = _pixels(render_frame_png(_strip(frame), tmp_path / "b.png", field=h.field,
                                    zones=h.zones))
    # the AttackerMain's cross is red, the others' blue; neither colour is drawn otherwise
    # (the red robots are a darker red)
    for rgb in (MAIN_RED, OTHER_BLUE):
        assert _exact(with_ann, rgb).sum() > 40, rgb
        assert _exact(bare, rgb).sum() == 0, rgb
    # labels differ too (GK, AM, AA, D1, D2 boxes)
    assert (with_ann != bare).any(axis=-1).sum() > 500


@pytest.mark.parametrize("y", [-8.0, 8.0])
def test_a_cross_is_drawn_where_its_target_is(tmp_path: Path, attack: Recording, y: float) -> None:
    frame = attack.frame_at(2.0)
    am = next(rid for rid, a in frame.annotations.items() if a["role"] == "AttackerMain")
    anns: dict[int, dict[str, Scalar]] = {
        am: {"role": "AttackerMain", "target_x": 0.0, "target_y": y}}
    img = _pixels(render_frame_png(replace(frame, annotations=anns, opponent_annotations={}),
                                   tmp_path / "c.png", field=attack.header.field))
    rows, cols = np.nonzero(_exact(img, MAIN_RED))
    assert len(cols) > 20
    # landscape: +y to the right, x = 0 on the middle row. The dotted line to the robot
    # is red too, so use the median (the cross has most pixels).
    w, hgt = img.shape[1], img.shape[0]
    assert (np.median(cols) > 0.8 * w) if y > 0 else (np.median(cols) < 0.2 * w)
    assert abs(np.median(rows) - hgt / 2) < 0.15 * hgt
