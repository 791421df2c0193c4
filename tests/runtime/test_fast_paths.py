"""The runtime's fast paths equal the references they replace: the
field-by-field beacon JSON equals ``json.dumps``, the keyed HMAC states equal
``hmac.new``."""

from __future__ import annotations

import hashlib
import hmac

from hypothesis import given, settings
from hypothesis import strategies as st

from stp.runtime.messages import (
    MAGIC,
    Beacon,
    LatchedEvent,
    RoleProgress,
    _body,
    _body_json,
    _tag,
    encode,
)

PB = "0123456789abcdef"
names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,20}", fullmatch=True)
ints = st.integers(0, 2**53 - 1)
beacons = st.builds(
    Beacon, team=st.integers(0, 255), sender=st.integers(0, 255), epoch=ints, seq=ints,
    cycle=st.integers(-2**40, 2**40), playbook=st.just(PB) | st.text(max_size=20),
    vote=st.none() | names | st.text(max_size=8), play=st.none() | names,
    assignment=st.lists(st.integers(-1, 255), max_size=11).map(tuple),
    cost_robots=st.just(()),
    events=st.lists(st.builds(LatchedEvent, st.integers(0, 2**40), names | st.text(max_size=6),
                              st.none() | st.integers(0, 31), st.integers(-10**6, 10**6)),
                    max_size=4).map(tuple),
    consumed=st.lists(st.tuples(ints, ints, ints), max_size=4).map(tuple),
    progress=st.none() | st.builds(RoleProgress, st.integers(0, 31), st.integers(0, 255), names,
                                   st.integers(-2**53 + 1, 2**53 - 1)))


@settings(max_examples=400, deadline=None)
@given(beacons, st.integers(0, 4), st.integers(0, 6))
def test_beacon_json_equals_json_dumps(b: Beacon, rows: int, cols: int) -> None:
    if rows:
        costs = tuple(tuple(range(k, k + cols)) for k in range(rows))
        b = Beacon(b.team, b.sender, b.epoch, b.seq, b.cycle, b.playbook, b.vote, b.play,
                   b.assignment, tuple(range(rows)), costs, b.events, b.consumed, b.progress)
    assert _body(b).encode() == _body_json(b)


def test_a_field_of_the_wrong_type_goes_through_json() -> None:
    b = Beacon(0, 1, 1, 1, 1.5, PB)  # type: ignore[arg-type]
    assert encode(b, b"k" * 8).endswith(_body_json(b))


@settings(max_examples=200, deadline=None)
@given(st.binary(min_size=1, max_size=200), st.binary(max_size=300))
def test_keyed_hmac_equals_hmac_new(key: bytes, body: bytes) -> None:
    assert _tag(key, body) == hmac.new(key, MAGIC + body, hashlib.sha256).digest()


def test_decision_calls_are_found_in_targets_and_tactics() -> None:
    from stp.lang.loader import compile_file
    from stp.runtime.agent import _calls_decision, _pure_targets

    res = compile_file("playbooks/cmd02/main.plb").resolved
    assert any(_calls_decision(t) for t in res.tactics.values())
    assert not all(_calls_decision(t) for t in res.tactics.values())
    sec5 = compile_file("playbooks/paper/section5.stp").resolved
    assert all(_pure_targets(p) for p in sec5.plays.values())
