"""One test per rule of docs/semantics.md, "Attack outcomes"."""

from __future__ import annotations

import math

from stp.sim.attack_outcome import judge_attack, verdict_at_limit
from stp.sim.env import SimEnv
from stp.sim.field import MSL_22x14
from stp.sim.referee import Event, EventKind, Referee
from stp.sim.scenarios import Attack
from stp.sim.teams import Team

K = EventKind


def _log(*items: tuple[EventKind, str | None]) -> list[Event]:
    return [Event(float(i), k, t) for i, (k, t) in enumerate(items)]


def _o(*items: tuple[EventKind, str | None]) -> str | None:
    return judge_attack(_log(*items)).outcome


def test_four_completed_passes_are_possession_announced_or_not() -> None:
    done = [(K.PASS_COMPLETED, "ours")] * 4
    assert _o(*done) == "possession"
    assert _o(*done[:3]) is None
    ev = [Event(float(i), K.PASS_COMPLETED, "ours", (1, 2), {"announced": i % 2 == 0})
          for i in range(4)]
    assert judge_attack(ev).outcome == "possession"


def test_time_limit_is_possession_and_a_shot_in_flight_an_attempt() -> None:
    assert verdict_at_limit(_log((K.CAPTURE, "ours")), 60.0).outcome == "possession"
    assert verdict_at_limit(_log((K.CAPTURE, "ours")), 60.0).reason == "time limit"
    assert verdict_at_limit(_log((K.SHOT, "ours")), 60.0).outcome == "attempt"
    # a decided log keeps its outcome
    assert verdict_at_limit(_log((K.TACKLE, "theirs")), 60.0).outcome == "lost"


def test_goal_whoever_touched_last_and_own_goal_is_lost() -> None:
    assert _o((K.GOAL, "ours")) == "goal"
    assert _o((K.SHOT, "ours"), (K.GOAL, "ours")) == "goal"
    assert _o((K.GOAL, "theirs")) == "lost"


def test_shot_flight_end_gives_attempt() -> None:
    assert _o((K.SHOT, "ours"), (K.OUT, "ours")) == "attempt"
    assert _o((K.SHOT, "ours"), (K.OUT, "theirs")) == "attempt"
    assert _o((K.SHOT, "ours"), (K.CAPTURE, "theirs")) == "attempt"
    assert _o((K.SHOT, "ours"), (K.CAPTURE, "ours")) == "attempt"
    assert _o((K.SHOT, "ours"), (K.POSSESSION, None)) == "attempt"
    assert _o((K.SHOT, "ours"), (K.INTERCEPTION, "theirs")) == "attempt"


def test_lost_interception_tackle_their_ball_out_off_us() -> None:
    assert _o((K.INTERCEPTION, "theirs")) == "lost"
    assert _o((K.TACKLE, "theirs")) == "lost"
    assert _o((K.POSSESSION, "theirs")) == "lost"
    assert _o((K.OUT, "ours")) == "lost"
    assert _o((K.OUT, None)) == "lost"


def test_out_off_a_defender_is_possession() -> None:
    assert _o((K.CAPTURE, "ours"), (K.OUT, "theirs")) == "possession"


def test_failed_pass_that_stops_loose_is_lost_but_an_unannounced_kick_is_not() -> None:
    assert _o((K.KICK, "ours"), (K.PASS, "ours"), (K.POSSESSION, None)) == "lost"
    assert judge_attack(_log((K.KICK, "ours"), (K.PASS, "ours"),
                             (K.POSSESSION, None))).reason == "failed pass"
    assert _o((K.KICK, "ours"), (K.POSSESSION, None)) is None
    # a completed pass clears it
    assert _o((K.KICK, "ours"), (K.PASS, "ours"), (K.PASS_COMPLETED, "ours"),
              (K.POSSESSION, None)) is None


def test_first_capture_is_reported() -> None:
    v = judge_attack(_log((K.CAPTURE, "theirs"), (K.POSSESSION, "theirs")))
    assert v.first_capture == "theirs" and v.outcome == "lost"


def test_a_kick_wide_of_the_post_within_the_window_is_a_shot() -> None:
    r = Referee(MSL_22x14, [(Team.OURS, 1), (Team.THEIRS, 1)], 0.11, 0.4)
    r.reset()
    hw = MSL_22x14.goal_width_m / 2
    for x_at, shot, on in ((0.0, True, True), (hw + 0.3, True, False), (hw + 0.8, False, False)):
        r.log.clear()
        y0 = MSL_22x14.half_length_m - 4.0
        vy = 8.0
        vx = x_at / (4.0 / vy)
        r._classify_kick(0.0, 0, (0.0, y0, vx, vy), [(0.0, y0, math.pi / 2, 0, 0, 0),
                                                      (5.0, 0.0, 0.0, 0, 0, 0)])
        shots = [e for e in r.log if e.kind is K.SHOT]
        assert bool(shots) == shot, x_at
        if shots:
            assert shots[0].data["on_target"] == on


def test_env_ends_an_attack_at_the_time_limit_with_possession() -> None:
    env = SimEnv(Attack(zone=1, time_limit_s=1.0), own_policy=None, opp_policy=None)
    env.reset(seed=3)
    while True:
        r = env.step()
        if r.terminated or r.truncated:
            break
    assert r.outcome == "possession" and r.terminated
    assert abs(r.t_s - 1.0) < 1e-9
