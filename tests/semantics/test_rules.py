"""One test (at least) per rule of docs/semantics.md that its examples do not
already show in full."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from stp.lang import ir
from stp.lang.ir import resolved as r
from stp.lang.loader import compile_file, compile_text, prelude_path
from stp.semantics import (
    Context,
    HoldTimers,
    applicable,
    applicable_plays,
    effective_pin,
    evaluate,
    filled_roles,
    fixed_orders,
    held_predicates,
    play_robots,
    tick_outcome,
    timed_out,
)
from stp.semantics.events import EventLatch, role_decision
from stp.semantics.selection import choose, weighted_choice
from stp.world import BallState, Possession, RobotState, WorldState

ROOT = Path(__file__).resolve().parents[2]


def _world(n: int = 5, ball: tuple[float, float] = (0.0, -5.0), t: float = 5.0,
           possession: Possession = Possession.OURS, inactive: tuple[int, ...] = ()) -> WorldState:
    own = tuple(RobotState(i, (0.0, -9.0 + i), 0.0, active=i not in inactive) for i in range(n))
    return WorldState(t, BallState(ball), own, (), possession)


# -- play robots and applicability ---------------------------------------------------------

def test_play_robots_leave_out_the_cmd02_goalie_even_when_it_is_inactive() -> None:
    res = compile_file(ROOT / "playbooks/cmd02/naive_offense.ply").resolved
    assert play_robots(res, _world(5)) == (1, 2, 3, 4)
    assert play_robots(res, _world(5, inactive=(0,))) == (1, 2, 3, 4)
    assert play_robots(res, _world(5, inactive=(3,))) == (1, 2, 4)
    # n_own_active still counts everyone
    n = res.state["n_own_active"]
    assert evaluate(n, Context(_world(5))) == 5


def test_cmd02_release_plays_apply_with_five_robots() -> None:
    res = compile_file(ROOT / "playbooks/cmd02/main.plb").resolved
    for play in res.plays.values():
        if play.name != "MSLDefault":
            assert play.max_robots == len(play.roles) == 4 or len(play.roles) < 4
            assert play.min_robots <= 4 <= play.max_robots or len(play.roles) < 4


def test_applicability_needs_the_robot_range() -> None:
    res = compile_file(ROOT / "playbooks/paper/table1.cmd").resolved
    play = next(p for p in res.plays.values() if p.name != "MSLDefault")
    ctx = Context(_world(6, ball=(0.0, 3.0), possession=Possession.OURS), settled=True)
    assert (play.min_robots, play.max_robots) == (1, 6)
    assert applicable(play, 6, ctx) == applicable(play, 6, ctx, exact=True)
    assert not applicable(play, 7, ctx) and not applicable(play, 0, ctx)


def test_default_robot_range_is_one_to_the_number_of_roles() -> None:
    res = compile_text('import "msl"\nplay P {\n  role 0 a: Goalkeeper\n  role 1 b: Defender\n}',
                       "<t>").resolved
    assert (res.plays["P"].min_robots, res.plays["P"].max_robots) == (1, 2)


def test_with_n_play_robots_the_first_n_roles_are_filled() -> None:
    play = compile_file(ROOT / "playbooks/paper/section5.stp").resolved.plays["MSLDefault"]
    assert [x.name for x in filled_roles(play, 3)] == ["keeper", "main", "assist"]
    assert len(filled_roles(play, 9)) == 5  # robots beyond the last role hold none


# -- implied playbooks and default plays ---------------------------------------------------

def test_implied_playbook_only_for_the_file_on_the_command_line() -> None:
    res = compile_file(ROOT / "playbooks/paper/section5.stp").resolved
    assert set(res.playbooks) == {"msl_default", "section5"}  # no implied table2/zone2
    native = compile_text('import "msl"\nplay A {\n  pre we_have_ball\n  role 0 a: Goalkeeper\n}\n'
                          'play B {\n  role 0 a: Goalkeeper\n}\n', "mine.stp").resolved
    book = native.playbook()
    assert book.implied and book.name == "mine" and [n for n, _ in book.plays] == ["A", "B"]
    assert book.selection == ir.SelectionMode.PRIORITY and book.default_play is None


def test_default_plays_of_the_vocabularies() -> None:
    for path, default in (("playbooks/paper/table2.tu", "MSLDefault"),
                          ("playbooks/paper/table1.cmd", "MSLDefault"),
                          ("playbooks/cmd02/naive_offense.ply", None)):
        assert compile_file(ROOT / path).resolved.playbook().default_play == default
    assert compile_file(prelude_path("msl")).resolved.default_play is None


def test_a_plb_is_weighted() -> None:
    book = compile_file(ROOT / "playbooks/cmd02/main.plb").resolved.playbook()
    assert book.selection == ir.SelectionMode.WEIGHTS
    assert dict(book.plays)["Two_Attackers_Corner_Pass"] == Fraction(2)


# -- selection --------------------------------------------------------------------------------

def test_weighted_choice_is_deterministic_and_follows_the_weights() -> None:
    cands = [("A", Fraction(1)), ("B", Fraction(3)), ("Z", Fraction(0))]
    picks = [weighted_choice(cands, seed=3, cycle=c) for c in range(4000)]
    assert picks == [weighted_choice(list(reversed(cands)), seed=3, cycle=c) for c in range(4000)]
    assert "Z" not in picks
    share_b = picks.count("B") / len(picks)
    assert 0.72 < share_b < 0.78  # 3/4, within sampling error
    assert picks != [weighted_choice(cands, seed=4, cycle=c) for c in range(4000)]


def test_priority_skips_zero_weights_and_keeping_votes_again() -> None:
    pb = r.Playbook("b", (("A", Fraction(0)), ("B", Fraction(1))), ir.SelectionMode.PRIORITY,
                    None, None)
    assert choose(pb, ["A", "B"], current=None, keep=False, seed=0, cycle=0) == "B"
    assert choose(pb, ["A"], current=None, keep=False, seed=0, cycle=0) is None
    assert choose(pb, [], current="A", keep=True, seed=0, cycle=0) == "A"


def test_a_role_pinned_to_a_robot_that_is_not_a_play_robot_is_unpinned() -> None:
    play = compile_file(ROOT / "playbooks/paper/section5.stp").resolved.plays["MSLDefault"]
    keeper = play.roles[0]
    assert keeper.pinned_robot == 1
    assert effective_pin(keeper, (0, 1, 2)) == 1
    assert effective_pin(keeper, (0, 2, 3)) is None


def test_fixed_roles_give_the_listed_orders() -> None:
    play = compile_file(ROOT / "playbooks/cmd02/two_attackers_corner_pass.ply").resolved.plays[
        "Two_Attackers_Corner_Pass"]
    assert play.fixed_roles == ((1, 0, 2, 3),)
    assert fixed_orders(play, (4, 2, 1, 3)) == [{1: 1, 0: 2, 2: 3, 3: 4}]
    assert fixed_orders(play, (2, 1)) == [{1: 1, 0: 2}]


# -- the order within a tick --------------------------------------------------------------------

def test_timeouts() -> None:
    play = compile_file(ROOT / "playbooks/cmd02/two_attackers_corner_pass.ply").resolved.plays[
        "Two_Attackers_Corner_Pass"]
    assert play.timeout_s == 15
    assert not timed_out(play, 14.9, True) and timed_out(play, 15.0, True)
    kick = compile_file(ROOT / "playbooks/cmd02/our_kickoff.ply").resolved
    k = next(p for p in kick.plays.values() if p.timeout_s == 0)
    assert not timed_out(k, 100.0, False) and timed_out(k, 0.0, True)


def test_the_earliest_step_of_the_tick_decides_the_outcome() -> None:
    assert tick_outcome(False, None, False, True) == ir.Outcome.ABORTED
    assert tick_outcome(True, ir.Outcome.FAILED, True, True) == ir.Outcome.FAILED
    assert tick_outcome(True, None, False, True) == ir.Outcome.COMPLETED


# -- arguments ----------------------------------------------------------------------------------

def test_cmd02_dynamic_coordinates_are_evaluated_every_tick() -> None:
    play = compile_file(ROOT / "playbooks/cmd02/two_attackers_corner_pass.ply").resolved.plays[
        "Two_Attackers_Corner_Pass"]
    whens = {(a.param, a.when) for role in play.roles for call in role.tactics for a in call.args}
    assert any(w == r.EvalTime.TICK for _, w in whens)
    assert any(w == r.EvalTime.TACTIC_START for _, w in whens)


def test_state_entry_runs_lets_then_emits_then_the_skill() -> None:
    res = compile_file(prelude_path("msl")).resolved
    give = res.tactics["AttackerMain"].state("give_pass")
    assert [b.name for b in give.bindings] == ["receiver"]
    assert [e.event for e in give.emits] == ["pass"]
    assert isinstance(give.emits[0].to, r.Local) and give.emits[0].to.name == "receiver"
    assert give.action is not None and give.action.skill == "pass_to"
    assert give.action.args[0].when == r.EvalTime.TICK


def test_role_zone_and_target_reach_the_tactic() -> None:
    play = compile_file(ROOT / "playbooks/paper/table2.tu").resolved.plays["AttackWithThree"]
    right = play.roles[3].tactics[0]
    args = {a.param: a.value for a in right.args}
    assert isinstance(args["zone"], r.ZoneValue) and args["zone"].zone.name == "ZONE_B"
    # an explicit argument wins over the role's zone
    res = compile_text('import "msl"\nplay P {\n  role 0 a: AttackerAssist { zone OWN_HALF; '
                       'tactics AttackerAssist(zone: LEFT_WING) }\n}', "<t>").resolved
    a0 = res.plays["P"].roles[0].tactics[0].args[0]
    assert isinstance(a0.value, r.ZoneValue) and a0.value.zone.name == "LEFT_WING"


# -- hysteresis ---------------------------------------------------------------------------------

def test_held_predicates_are_false_at_start_up_and_after_a_gap() -> None:
    res = compile_file(prelude_path("msl")).resolved
    ours = res.predicates["we_have_ball"]
    h = HoldTimers()
    assert evaluate(ours, Context(_world(t=0.0), holds=h)) is False  # start-up: no timer
    for k in range(5):
        h.update(k * 0.05, {ours: True})
    assert evaluate(ours, Context(_world(t=0.25), holds=h)) is True
    h.reset()  # a sensing gap
    assert evaluate(ours, Context(_world(t=0.3), holds=h)) is False
    h.update(0.3, {ours: False})
    assert h.since(ours) is None


def test_transient_states_after_possession_changes() -> None:
    res = compile_file(prelude_path("msl")).resolved
    names = ("we_have_ball", "they_have_ball", "nobody_has_ball")
    preds = [res.predicates[n] for n in names]
    assert set(held_predicates(preds)) == set(preds)
    h = HoldTimers()
    h.update(9.0, {preds[0]: True, preds[1]: False, preds[2]: False})
    # possession changes to theirs at t = 10: for 0.2 s none of the three holds
    bodies = {p: evaluate(p.body, Context(_world(t=10.0, possession=Possession.THEIRS)))
              for p in preds if p.body is not None}
    h.update(10.0, bodies)
    during = Context(_world(t=10.1, possession=Possession.THEIRS), holds=h)
    assert [evaluate(p, during) for p in preds] == [False, False, False]
    after = Context(_world(t=10.25, possession=Possession.THEIRS), holds=h)
    assert [evaluate(p, after) for p in preds] == [False, True, False]
    settled = Context(_world(t=10.1, possession=Possession.THEIRS), settled=True)
    assert [evaluate(p, settled) for p in preds] == [False, True, False]


# -- events -------------------------------------------------------------------------------------

def test_events_are_latched_until_consumed_or_the_play_ends() -> None:
    latch = EventLatch()
    assert latch.emit("pass", 3, filled=(0, 1, 2, 3))
    assert latch.emit("pass", 3, filled=(0, 1, 2, 3))  # a duplicate is harmless
    assert latch.flags == {("pass", 3)}
    assert not latch.emit("pass", 4, filled=(0, 1, 2, 3))  # unfilled role: dropped
    other = EventLatch()
    other.merge(latch.flags)  # re-sent to a teammate (a robot taking over role 3)
    assert other.pending(3) == ("pass",)
    assert other.consume("pass", 3) and not other.consume("pass", 3)
    latch.clear()
    assert latch.flags == set()


def test_a_role_valued_decision_never_names_the_caller() -> None:
    holders = {0: 10, 1: 11, 2: 12}
    assert role_decision(11, holders, caller_role=0) == 1
    assert role_decision(10, holders, caller_role=0) is None  # its own role: none
    assert role_decision(99, holders, caller_role=0) is None  # a robot without a role


def test_applicable_plays_in_playbook_order() -> None:
    res = compile_file(ROOT / "playbooks/paper/section5.stp").resolved
    pb = res.playbook("section5")
    ctx = Context(_world(4, ball=(0.0, -5.0)), settled=True)
    assert applicable_plays(res, pb, ctx) == ["AttackWithThree"]
    ctx2 = Context(_world(4, ball=(0.0, 1.0)), settled=True)
    assert applicable_plays(res, pb, ctx2) == ["AttackFromZone2"]
    assert applicable_plays(res, pb, Context(_world(3, ball=(0.0, -5.0)), settled=True)) == []
