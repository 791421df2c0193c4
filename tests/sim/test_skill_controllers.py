"""Skill controllers and decision functions on hand-made world states (no physics):
the geometry each one promises. The physics tests are in test_skills.py."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from stp.errors import RobotInterfaceError
from stp.geometry import Disc, rect
from stp.robot import Command, Robot, SkillStatus, Value
from stp.sim.opponents import ScriptedOpponents, mirror_command, mirror_world
from stp.sim.robot_impl import SimRobot
from stp.sim.skills import RobotMemory, SkillConfig, choose_pass_receiver, find_optimal_position
from stp.sim.skills._common import dist_point_segment, drive_velocity
from stp.sim.skills.defence import block_point, keeper_point, mark_point
from stp.sim.skills.kicking import kick_travel_time, lead_point, pass_speed
from stp.world import BallState, Possession, RobotState, WorldState

CFG = SkillConfig()
DOWN_ = -math.pi / 2
coord_x = st.floats(-7, 7, allow_nan=False)
coord_y = st.floats(-10.5, 11, allow_nan=False)


def world(own: list[RobotState], opp: list[RobotState] | None = None,
          ball: tuple[float, float] = (0.0, 0.0), vel: tuple[float, float] = (0.0, 0.0),
          t: float = 0.0, poss: Possession = Possession.NONE) -> WorldState:
    return WorldState(t_s=t, ball=BallState(ball, vel), own=tuple(own), opponents=tuple(opp or ()),
                      possession=poss)


def robot(i: int, x: float, y: float, heading: float = math.pi / 2, **kw: object) -> RobotState:
    return RobotState(id=i, pos=(x, y), heading=heading, **kw)  # type: ignore[arg-type]


def test_drive_velocity_goes_straight_when_clear_and_detours_round_a_robot() -> None:
    me = robot(0, 0.0, 0.0)
    clear = drive_velocity(world([me]), me, (0.0, 3.0), CFG.motion)
    assert abs(clear[0]) < 1e-9 and clear[1] > 0
    blocked = world([me], [robot(1, 0.05, 1.5)])
    v = drive_velocity(blocked, me, (0.0, 3.0), CFG.motion)
    assert v[1] > 0 and abs(v[0]) > 0.3 * abs(v[1])
    # The obstacle sits at +x (slightly): pass on the -x side.
    assert v[0] < 0


def test_drive_velocity_brakes_near_the_target() -> None:
    me = robot(0, 0.0, 0.0)
    far = drive_velocity(world([me]), me, (0.0, 5.0), CFG.motion)
    near = drive_velocity(world([me]), me, (0.0, 0.05), CFG.motion)
    assert math.hypot(*far) == pytest.approx(CFG.motion.max_speed_mps)
    assert math.hypot(*near) < 0.6


def test_go_to_target_reports_success_within_tolerance() -> None:
    w = world([robot(0, 1.0, 1.0)])
    r = SimRobot(0)
    r.observe(w)
    assert r.run_skill("go_to_target", {"target": (1.05, 1.0)}) is SkillStatus.SUCCEEDED
    assert r.run_skill("go_to_target", {"target": (3.0, 1.0)}) is SkillStatus.RUNNING
    assert r.command.vel[0] > 0


def test_pass_speed_grows_with_distance_and_is_clamped() -> None:
    from dataclasses import replace

    cfg = replace(CFG, kick=replace(CFG.kick, min_pass_speed_mps=4.0))
    speeds = [pass_speed(d, cfg) for d in (0.5, 3.0, 5.0, 8.0, 100.0)]
    assert speeds == sorted(speeds)
    assert speeds[0] == 4.0
    assert speeds[-1] == cfg.kick.max_pass_speed_mps
    # Still moving at the arrival speed at the receiver: slid to 3/5 of the kick
    # speed at mu g, then rolled (v^2 = (f v0)^2 - 2 a_r (d - d_slide)).
    v0 = pass_speed(5.0, CFG)
    b = CFG.ball
    d_slide = v0 ** 2 * (1 - b.rolling_fraction ** 2) / (2 * b.sliding_decel_mps2)
    assert d_slide < 5.0
    assert (b.rolling_fraction * v0) ** 2 - 2 * b.rolling_decel_mps2 * (5.0 - d_slide) == \
        pytest.approx(CFG.kick.pass_arrival_speed_mps ** 2)


def test_pass_leads_a_moving_receiver() -> None:
    me = robot(0, 0.0, 0.0)
    still = robot(1, 0.0, 5.0)
    moving = robot(1, 0.0, 5.0, vel=(1.0, 0.0))
    assert lead_point(me, still, CFG)[0] == (0.0, 5.0)
    aim, _ = lead_point(me, moving, CFG)
    t = kick_travel_time(5.0, pass_speed(5.0, CFG), CFG)
    assert aim[0] == pytest.approx(t, rel=0.2) and aim[1] == pytest.approx(5.0)


def test_pass_to_turns_then_kicks_once() -> None:
    me = robot(0, 0.0, 0.0, heading=0.0, has_ball=True)
    w = world([me, robot(1, 0.0, 5.0)], ball=(0.0, 0.37))
    r = SimRobot(0)
    r.observe(w)
    assert r.run_skill("pass_to", {"receiver": 1}) is SkillStatus.RUNNING
    assert r.command.omega > 0 and r.command.kick_speed_mps == 0
    facing = world([robot(0, 0.0, 0.0, heading=math.pi / 2, has_ball=True), robot(1, 0.0, 5.0)],
                   ball=(0.0, 0.37))
    r.observe(facing)
    assert r.run_skill("pass_to", {"receiver": 1}) is SkillStatus.SUCCEEDED
    assert r.command.kick_speed_mps == pytest.approx(pass_speed(5.0, CFG))
    assert r.run_skill("pass_to", {"receiver": 1}) is SkillStatus.SUCCEEDED
    assert r.command.kick_speed_mps == 0
    assert SimRobot(0).robot_id == 0 and isinstance(r, Robot)


def test_pass_to_fails_without_a_valid_receiver_or_ball() -> None:
    r = SimRobot(0)
    r.observe(world([robot(0, 0.0, 0.0, has_ball=True)], ball=(0.0, 0.37)))
    assert r.run_skill("pass_to", {"receiver": 0}) is SkillStatus.FAILED
    assert r.run_skill("pass_to", {"receiver": 7}) is SkillStatus.FAILED
    r2 = SimRobot(0)
    r2.observe(world([robot(0, 0.0, 0.0), robot(1, 0.0, 5.0)], ball=(5.0, 5.0)))
    assert r2.run_skill("pass_to", {"receiver": 1}) is SkillStatus.FAILED


@given(coord_x, coord_y)
def test_block_point_is_on_the_ball_goal_segment(x: float, y: float) -> None:
    p = block_point((x, y), CFG)
    assert dist_point_segment(p, (x, y), CFG.pitch.our_goal) < 1e-6
    assert math.dist(p, (x, y)) <= CFG.defence.block_distance_m + 1e-9


@given(coord_x, coord_y, st.floats(-10, 10), st.floats(-10, 10))
def test_keeper_point_stays_in_the_goal_area(x: float, y: float, vx: float, vy: float) -> None:
    p = keeper_point(world([], ball=(x, y), vel=(vx, vy)), CFG)
    pitch = CFG.pitch
    assert abs(p[0]) <= pitch.goal_half_width_m
    assert -pitch.half_length_m < p[1] <= -pitch.half_length_m + pitch.goal_area_depth_m


def test_keeper_moves_onto_the_shot_line() -> None:
    shot = world([], ball=(0.0, -5.0), vel=(-0.7 / 6 * 10, -10.0))
    p = keeper_point(shot, CFG)
    assert p[0] < -0.3


def test_mark_point_is_between_opponent_and_ball() -> None:
    p = mark_point((3.0, 3.0), (0.0, -1.0), CFG)
    assert math.dist(p, (3.0, 3.0)) == pytest.approx(CFG.defence.mark_distance_m)
    assert dist_point_segment(p, (3.0, 3.0), (0.0, -1.0)) < 1e-9


def test_mark_fails_for_a_missing_opponent() -> None:
    r = SimRobot(0)
    r.observe(world([robot(0, 0, 0)], [robot(0, 3, 3)]))
    assert r.run_skill("mark", {"opponent": 0}) is SkillStatus.RUNNING
    assert r.run_skill("mark", {"opponent": 3}) is SkillStatus.FAILED


def test_choose_pass_receiver_prefers_the_open_teammate() -> None:
    me = robot(0, 0.0, 0.0, has_ball=True)
    covered = robot(1, -3.0, 4.0)
    open_ = robot(2, 3.0, 4.0)
    w = world([me, covered, open_], [robot(0, -1.5, 2.0), robot(1, -3.0, 4.6)], ball=(0.0, 0.37))
    assert choose_pass_receiver(w, 0, CFG) == 2
    mirrored = world([me, robot(1, 3.0, 4.0), robot(2, -3.0, 4.0)],
                     [robot(0, -1.5, 2.0), robot(1, -3.0, 4.6)], ball=(0.0, 0.37))
    assert choose_pass_receiver(mirrored, 0, CFG) == 1
    assert choose_pass_receiver(world([me]), 0, CFG) == 0


def test_choose_pass_receiver_skips_the_goalkeeper() -> None:
    w = world([robot(0, 0.0, -5.0, has_ball=True), robot(1, 0.0, -10.5), robot(2, 5.0, 0.0)],
              [robot(0, 4.0, -2.0)], ball=(0.0, -4.63))
    assert choose_pass_receiver(w, 0, CFG) == 2


@given(st.floats(-6, 6), st.floats(-9, 9))
def test_find_optimal_position_is_in_the_zone(ox: float, oy: float) -> None:
    zone = rect(1.0, 2.0, 6.0, 8.0)
    w = world([robot(0, 0, 0)], [robot(0, ox, oy)], ball=(0.0, -3.0))
    assert zone.contains(find_optimal_position(w, 0, zone, CFG))
    disc = Disc((-3.0, 4.0), 1.5)
    assert disc.contains(find_optimal_position(w, 0, disc, CFG))


def test_find_optimal_position_keeps_away_from_an_opponent() -> None:
    zone = rect(-4.0, 2.0, 4.0, 6.0)
    w = world([robot(0, 0, 0)], [robot(0, 2.5, 4.0)], ball=(0.0, -3.0))
    p = find_optimal_position(w, 0, zone, CFG)
    assert math.dist(p, (2.5, 4.0)) > 2.5


def test_position_in_zone_keeps_its_spot_between_refreshes() -> None:
    zone = rect(-4.0, 2.0, 4.0, 6.0)
    args: dict[str, Value] = {"zone": zone, "target": (0.0, 4.0)}
    w0 = world([robot(0, 0, 0)], [robot(0, 1.0, 4.0)], ball=(0.0, -3.0), t=0.0)
    w1 = world([robot(0, 0, 0)], [robot(0, -1.0, 4.0)], ball=(0.0, -3.0), t=0.1)
    w2 = world([robot(0, 0, 0)], [robot(0, -1.0, 4.0)], ball=(0.0, -3.0), t=1.0)
    s0 = find_optimal_position(w0, 0, zone, CFG, (0.0, 4.0))
    s1 = find_optimal_position(w1, 0, zone, CFG, (0.0, 4.0))
    assert s0[0] < 0 < s1[0]
    r = SimRobot(0)
    r.observe(w0)
    assert r.run_skill("position_in_zone", args) is SkillStatus.RUNNING
    assert r.command.vel[0] < 0
    r.observe(w1)
    r.run_skill("position_in_zone", args)
    assert r.command.vel[0] < 0  # spot kept
    r.observe(w2)
    r.run_skill("position_in_zone", args)
    assert r.command.vel[0] > 0  # refreshed


def test_sim_robot_rejects_bad_calls_with_clear_messages() -> None:
    r = SimRobot(0)
    with pytest.raises(RobotInterfaceError, match="no world model"):
        r.run_skill("stop", {})
    r.observe(world([robot(0, 0, 0)]))
    with pytest.raises(RobotInterfaceError, match="did you mean `go_to_target`"):
        r.run_skill("goto_target", {"target": (0.0, 0.0)})
    with pytest.raises(RobotInterfaceError, match="missing `target`"):
        r.run_skill("go_to_target", {})
    with pytest.raises(RobotInterfaceError, match="unknown `speed`"):
        r.run_skill("stop", {"speed": 1.0})
    with pytest.raises(RobotInterfaceError, match="expects a point"):
        r.run_skill("go_to_target", {"target": "home"})
    with pytest.raises(RobotInterfaceError, match="expects a robot id"):
        r.run_skill("pass_to", {"receiver": 1.5})
    with pytest.raises(RobotInterfaceError, match="expects a zone"):
        r.decide("find_optimal_position", {"zone": (1.0, 2.0)})
    with pytest.raises(RobotInterfaceError, match="is a decision function"):
        r.run_skill("choose_pass_receiver", {})
    with pytest.raises(RobotInterfaceError, match="is a skill"):
        r.decide("block", {})
    with pytest.raises(RobotInterfaceError, match="unknown decision"):
        r.decide("nope", {})


def test_carry_start_is_remembered_from_the_moment_of_taking_the_ball() -> None:
    r = SimRobot(0)
    r.observe(world([robot(0, 0, 0)]))
    assert r.memory == RobotMemory()
    r.observe(world([robot(0, 1, 1, has_ball=True)]))
    r.observe(world([robot(0, 2, 2, has_ball=True)]))
    assert r.memory.carry_start == (1, 1)
    r.observe(world([robot(0, 4, 2, has_ball=True)]))
    assert r.run_skill("dribble_to", {"target": (8.0, 2.0)}) is SkillStatus.FAILED  # 3 m carried


@given(coord_x, coord_y, st.floats(-3, 3), st.floats(-3, 3))
def test_mirror_world_is_an_involution(x: float, y: float, vx: float, vy: float) -> None:
    w = world([robot(0, x, y, vel=(vx, vy), has_ball=True)], [robot(3, -x, y)], ball=(x, y),
              vel=(vx, vy), poss=Possession.OURS)
    m = mirror_world(w)
    assert m.own[0].id == 3 and m.opponents[0].has_ball and m.possession is Possession.THEIRS
    back = mirror_world(m)
    assert back.ball == w.ball and back.possession is w.possession
    assert back.own[0].pos == w.own[0].pos
    assert math.isclose(math.cos(back.own[0].heading), math.cos(w.own[0].heading), abs_tol=1e-9)
    c = Command(vel=(vx, vy), omega=1.0)
    assert mirror_command(mirror_command(c)) == c


def test_opponents_press_the_ball_and_block_the_lane() -> None:
    # In the defenders' own frame: their goal at -y. Attacker 0 holds the ball at
    # (0, -4); attacker 1 waits at (3, -7).
    attackers = [robot(0, 0.0, -3.63, heading=-math.pi / 2, has_ball=True), robot(1, 3.0, -7.0)]
    defenders = [robot(0, 0.5, -6.0), robot(1, -2.0, -8.0)]
    view = world(defenders, attackers, ball=(0.0, -4.0), poss=Possession.THEIRS)
    opp = ScriptedOpponents([0, 1])
    cmds = opp.commands(view)
    assert set(cmds) == {0, 1}
    # Defender 0 is nearest: it presses (moves towards the ball); defender 1 moves to
    # the lane ball -> attacker 1 (towards (1.5, -5.5)).
    assert cmds[0].vel[1] > 0
    assert cmds[1].vel[0] > 0 and cmds[1].vel[1] > 0


def test_opponents_intercept_a_pass_in_flight() -> None:
    attackers = [robot(0, 0.0, -2.0), robot(1, 0.0, -8.0)]
    defenders = [robot(0, 0.8, -5.0), robot(1, -5.0, -9.0)]
    view = world(defenders, attackers, ball=(0.0, -2.5), vel=(0.0, -4.0))
    cmds = ScriptedOpponents([0, 1]).commands(view)
    assert cmds[0].vel[0] < 0  # moves onto the ball's line


def test_opponents_clear_a_won_ball() -> None:
    defenders = [robot(0, 0.0, -6.0, heading=math.pi / 2, has_ball=True)]
    view = world(defenders, [robot(0, 0.0, -3.0)], ball=(0.0, -5.63))
    cmds = ScriptedOpponents([0]).commands(view)
    assert cmds[0].kick_speed_mps > 0


def test_sim_robot_accepts_exact_numbers_from_the_runtime() -> None:
    from fractions import Fraction

    r = SimRobot(0)
    r.observe(world([robot(0, 0, 0), robot(1, 0, 5)], [robot(0, 3, 3)]))
    assert r.run_skill("go_to_target", {"target": (Fraction(1, 2), 3)}) is SkillStatus.RUNNING
    assert r.run_skill("mark", {"opponent": Fraction(0)}) is SkillStatus.RUNNING
    with pytest.raises(RobotInterfaceError, match="expects a number"):
        r.run_skill("mark", {"opponent": True})
    with pytest.raises(RobotInterfaceError, match="expects a point"):
        r.run_skill("go_to_target", {"target": (math.inf, 0.0)})


def test_intercept_does_not_tackle_a_teammate() -> None:
    r = SimRobot(0)
    r.observe(world([robot(0, 0.0, 0.0), robot(1, 0.0, 2.0, heading=DOWN_, has_ball=True)],
                    ball=(0.0, 1.63)))
    assert r.run_skill("intercept_ball", {}) is SkillStatus.RUNNING
    assert r.command.vel == (0.0, 0.0)


def test_keeper_takes_a_slow_ball_in_the_goal_area() -> None:
    r = SimRobot(0)
    r.observe(world([robot(0, 0.0, -10.6)], ball=(1.0, -10.5)))
    r.run_skill("keep_goal", {})
    assert r.command.vel[0] > 0.1  # goes for the ball
    r.observe(world([robot(0, 0.0, -10.6)], ball=(1.0, -7.0)))
    r.run_skill("keep_goal", {})
    assert abs(r.command.vel[1]) < 0.2  # a ball outside the area: stays on its arc
