"""Role assignment: structure, optimality against brute force, determinism,
pinned roles, hysteresis, greedy and FIXEDROLES modes, agreement modes."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stp.errors import ConfigError
from stp.robot import MotionLimits
from stp.runtime.assignment import (
    AgreementMode,
    Assignment,
    CostKind,
    Method,
    RoleSpec,
    agree,
    assign,
    brute_force,
    cost_matrix,
)

coords = st.floats(-11, 11, allow_nan=False)
points = st.tuples(coords, coords)


@st.composite
def problems(draw: st.DrawFn, max_n: int = 6) -> tuple[list[int], list[RoleSpec], dict[int, tuple[float, float]]]:
    n = draw(st.integers(1, max_n))
    ids = sorted(draw(st.sets(st.integers(0, 20), min_size=n, max_size=n)))
    n_roles = draw(st.integers(1, max_n + 1))
    pins = draw(st.lists(st.one_of(st.none(), st.sampled_from(ids + [99])), min_size=n_roles,
                         max_size=n_roles))
    roles = [RoleSpec(j, draw(st.one_of(st.none(), points)), pins[j]) for j in range(n_roles)]
    pos = {i: draw(points) for i in ids}
    return ids, roles, pos


def _structure(a: Assignment, robots: list[int], roles: list[RoleSpec]) -> None:
    n = min(len(robots), len(roles))
    filled = [r for r, _ in a.roles]
    holders = [rob for _, rob in a.roles]
    assert sorted(filled) == list(range(n)), "the first N roles by priority, each exactly once"
    assert len(set(holders)) == len(holders), "no robot holds two roles"
    assert set(holders) <= set(robots)


@settings(max_examples=300, deadline=None)
@given(problems(), st.sampled_from(list(CostKind)))
def test_hungarian_is_optimal_and_well_formed(p, kind) -> None:  # type: ignore[no-untyped-def]
    robots, roles, pos = p
    cost = cost_matrix(robots, pos, roles, kind)
    a = assign(robots, roles, cost)
    _structure(a, robots, roles)
    assert a.total_cost == brute_force(robots, roles, cost)
    for role in roles[:len(robots)]:  # pinned roles keep their robot when it plays
        if role.pinned_robot in robots and [r.pinned_robot for r in roles[:role.index]].count(
                role.pinned_robot) == 0:
            assert a.robot_of(role.index) == role.pinned_robot


@settings(max_examples=200, deadline=None)
@given(problems(), st.sampled_from(list(Method)), st.integers(0, 3000))
def test_every_method_well_formed_and_deterministic(p, method, switch) -> None:  # type: ignore[no-untyped-def]
    robots, roles, pos = p
    cost = cost_matrix(robots, pos, roles)
    perms = [list(range(len(roles)))[::-1], list(range(len(roles)))]
    prev = assign(robots, roles, cost)
    a = assign(robots, roles, cost, method=method, previous=prev, switch_cost=switch,
               fixed_roles=perms)
    _structure(a, robots, roles)
    # identical inputs (rebuilt, not shared) give identical outputs
    b = assign(list(robots), [RoleSpec(r.index, r.target, r.pinned_robot) for r in roles],
               [list(row) for row in cost], method=method,
               previous=Assignment(prev.roles, prev.total_cost), switch_cost=switch,
               fixed_roles=[list(x) for x in perms])
    assert a == b


def test_greedy_is_the_release_rule_not_the_optimum() -> None:
    # role 0 takes its cheapest robot (0, cost 1); the optimum gives it robot 1
    cost = [[1, 2], [2, 100]]
    roles = [RoleSpec(0, (0, 0)), RoleSpec(1, (0, 0))]
    g = assign([0, 1], roles, cost, method=Method.GREEDY)
    h = assign([0, 1], roles, cost)
    assert g.roles == ((0, 0), (1, 1)) and g.total_cost == 101
    assert h.roles == ((0, 1), (1, 0)) and h.total_cost == 4


def test_fixed_roles_take_the_cheapest_listed_permutation() -> None:
    # robots 3, 5, 8 take roles perm[0], perm[1], perm[2]
    cost = [[10, 0, 50], [0, 10, 50], [50, 50, 0]]
    roles = [RoleSpec(j, (0, 0)) for j in range(3)]
    a = assign([3, 5, 8], roles, cost, method=Method.FIXED, fixed_roles=[(0, 1, 2), (1, 0, 2)])
    assert a.roles == ((0, 5), (1, 3), (2, 8)) and a.total_cost == 0
    # only the identity listed: it is used even though swapping would be cheaper
    b = assign([3, 5, 8], roles, cost, method=Method.FIXED, fixed_roles=[(0, 1, 2)])
    assert b.roles == ((0, 3), (1, 5), (2, 8)) and b.total_cost == 20
    # with two robots, each permutation restricted to the first two roles
    c = assign([3, 5], roles, [[10, 0, 50], [0, 10, 50]], method=Method.FIXED,
               fixed_roles=[(2, 1, 0), (1, 0, 2)])
    assert c.roles == ((0, 5), (1, 3))


def test_pinned_role_keeps_its_robot_and_is_filled_without_it() -> None:
    roles = [RoleSpec(0, (0, -11), pinned_robot=1), RoleSpec(1, (0, 5))]
    pos = {1: (0, 5), 2: (0, -11)}
    a = assign([1, 2], roles, cost_matrix([1, 2], pos, roles))
    assert a.robot_of(0) == 1 and a.robot_of(1) == 2  # pinned beats the cheaper swap
    b = assign([2, 3], roles, cost_matrix([2, 3], {2: (0, 5), 3: (0, 0)}, roles))
    assert b.robot_of(0) is not None  # the keeper's role is still filled


def test_hysteresis_keeps_the_current_assignment_against_a_marginal_gain() -> None:
    roles = [RoleSpec(0, (0, 0)), RoleSpec(1, (0, 0))]
    prev = Assignment(((0, 0), (1, 1)), 0)
    cost = [[1000, 990], [990, 1000]]  # swapping saves 20 mm
    assert assign([0, 1], roles, cost, previous=prev).roles == ((0, 1), (1, 0))
    assert assign([0, 1], roles, cost, previous=prev, switch_cost=50).roles == ((0, 0), (1, 1))
    big = [[1000, 100], [100, 1000]]  # a real gain still switches
    assert assign([0, 1], roles, big, previous=prev, switch_cost=50).roles == ((0, 1), (1, 0))


def test_time_cost_uses_each_robots_limits() -> None:
    roles = [RoleSpec(0, (0, 10))]
    pos = {0: (0, 0), 1: (0, 1)}
    slow = {1: MotionLimits(max_speed_mps=0.5, max_accel_mps2=1.0)}
    assert assign([0, 1], roles, cost_matrix([0, 1], pos, roles)).robot_of(0) == 1
    t = cost_matrix([0, 1], pos, roles, CostKind.TIME, slow)
    assert assign([0, 1], roles, t).robot_of(0) == 0  # robot 0 is farther but faster
    assert t[0][0] == round(1000 * (10 / 2.0 + 2.0 / 3.0))  # trapezoid: d/v + v/a


@pytest.mark.parametrize("d,expected", [(0.0, 0.0), (1.0, 2 * (1 / 3) ** 0.5), (20.0, 10 + 2 / 3)])
def test_travel_time_profile(d: float, expected: float) -> None:
    assert MotionLimits().travel_time_s(d) == pytest.approx(expected)


def test_motion_limits_are_validated() -> None:
    with pytest.raises(ConfigError, match="max_speed_mps"):
        MotionLimits(max_speed_mps=0.0)


def test_agreement_modes() -> None:
    roles = [RoleSpec(0, (0, 0)), RoleSpec(1, (5, 0))]
    mine = Assignment(((0, 2), (1, 3)), 7)
    theirs = Assignment(((0, 3), (1, 2)), 9)
    assert agree(AgreementMode.LOWEST_ID, 2, mine, {3: theirs}) == mine
    assert agree(AgreementMode.LOWEST_ID, 3, theirs, {2: mine}) == mine
    # robot 2's matrix puts robot 2 on role 0, robot 3's puts robot 3 there; the mean decides
    m2 = [[100, 900], [500, 500]]
    m3 = [[500, 500], [120, 880]]
    assert assign([2, 3], roles, m3).robot_of(0) == 3
    a = agree(AgreementMode.AVERAGED_COST, 2, mine, matrices=[m2, m3], robots=[2, 3], roles=roles)
    b = agree(AgreementMode.AVERAGED_COST, 3, theirs, matrices=[m3, m2], robots=[2, 3], roles=roles)
    assert a == b  # identical on both robots, whatever order the matrices came in
    assert a.robot_of(0) == 2  # mean [[300, 700], [310, 690]]: 300 + 690 < 700 + 310


def test_bad_inputs_are_config_errors() -> None:
    roles = [RoleSpec(0, (0, 0))]
    with pytest.raises(ConfigError, match="sorted"):
        assign([2, 1], roles, [[0], [0]])
    with pytest.raises(ConfigError, match="cost matrix"):
        assign([1, 2], roles, [[0]])
    with pytest.raises(ConfigError, match="no position"):
        cost_matrix([1], {}, roles)


def test_brute_force_reference_is_exhaustive() -> None:
    cost = [[3, 1, 2], [1, 3, 3], [2, 2, 1]]
    roles = [RoleSpec(j) for j in range(3)]
    best = min(sum(cost[p[j]][j] for j in range(3)) for p in itertools.permutations(range(3)))
    assert brute_force([0, 1, 2], roles, cost) == best == 3
