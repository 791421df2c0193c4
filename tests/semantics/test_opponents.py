"""cmd02 opponent roles (docs/semantics.md, "Opponent roles"): binding in order, a
repeat or a missing opponent binds none, and `mark`'s argument becomes the bound
opponent's index in the world model."""

from __future__ import annotations

import doctest

import stp.semantics.opponents as opponents
from stp.lang.loader import compile_file
from stp.semantics.opponents import (
    NO_OPPONENT,
    bind_opponent_roles,
    opponent_argument,
    opponent_locals,
)
from stp.world import BallState, RobotState, WorldState

DTG = compile_file("playbooks/cmd02/defend_the_goal.ply").resolved.plays["Defend_The_Goal"]
WORLD = WorldState(0.0, BallState((0.0, 0.0), (0.0, 0.0)), (),
                   tuple(RobotState(i, (float(i), 1.0), 0.0) for i in (5, 7, 9)))


def test_module_examples() -> None:
    assert doctest.testmod(opponents).failed == 0


def test_binding_in_order_with_repeats_and_failures_refused() -> None:
    calls: list[str] = []

    def decide(f: str) -> object:
        calls.append(f)
        return {"closest_to_ball": 7, "closest_to_shot": 7, "best_pass": -1}[f]

    assert bind_opponent_roles(DTG, decide) == {"opp0": 7, "opp1": None, "opp2": None}
    assert calls == ["closest_to_ball", "closest_to_shot", "best_pass"]

    def broken(f: str) -> object:
        raise RuntimeError("no world model")

    assert bind_opponent_roles(DTG, broken) == {"opp0": None, "opp1": None, "opp2": None}
    robot = RobotState(9, (0.0, 0.0), 0.0)
    assert bind_opponent_roles(DTG, lambda f: robot if f == "best_pass" else True) == {
        "opp0": None, "opp1": None, "opp2": 9}


def test_mark_argument_is_the_index_in_the_world_model() -> None:
    bound = {"opp0": 9, "opp1": None, "opp2": 5}
    assert opponent_argument(DTG, "opponent", 0, bound, WORLD) == 2
    assert opponent_argument(DTG, "opponent", 2, bound, WORLD) == 0
    assert opponent_argument(DTG, "opponent", 1, bound, WORLD) == NO_OPPONENT
    assert opponent_argument(DTG, "opponent", 3, bound, WORLD) == NO_OPPONENT  # no OROLE 3
    gone = {"opp0": 11}
    assert opponent_argument(DTG, "opponent", 0, gone, WORLD) == NO_OPPONENT  # not seen
    assert opponent_argument(DTG, "mode", "from_ball", bound, WORLD) == "from_ball"


def test_without_opponent_roles_the_argument_is_as_written() -> None:
    play = compile_file("playbooks/cmd02/naive_offense.ply").resolved.plays["Naive_Offense"]
    assert not play.opponent_roles
    assert opponent_argument(play, "opponent", 1, {}, WORLD) == 1


def test_opponent_roles_in_conditions_read_the_current_pose() -> None:
    locs = opponent_locals({"opp0": 7, "opp1": None}, WORLD)
    assert locs["opp0"] is WORLD.opponents[1] and locs["opp1"] is None
