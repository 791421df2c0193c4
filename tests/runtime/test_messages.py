"""The message schema and the inbox: round trip, and every kind of bad message
(malformed, forged, replayed, wrong playbook, wrong team, unknown sender) is
dropped and counted, never raised."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stp.runtime.inbox import REPLAY_WINDOW, Inbox
from stp.runtime.messages import (
    MAGIC,
    MAX_MESSAGE_BYTES,
    TAG_BYTES,
    Beacon,
    DropKind,
    LatchedEvent,
    MessageError,
    RoleProgress,
    _tag,
    decode,
    encode,
    playbook_hash,
)

KEY = b"team secret"
PB = playbook_hash("playbook text")


def _beacon(**kw: object) -> Beacon:
    base = dict(team=1, sender=2, epoch=5, seq=7, cycle=42, playbook=PB)
    base.update(kw)
    return Beacon(**base)  # type: ignore[arg-type]


def _inbox() -> Inbox:
    return Inbox(KEY, 1, PB, frozenset({0, 1, 2, 3}), self_id=0)


def test_round_trip_of_every_field() -> None:
    b = _beacon(vote="AttackWithThree", play="Default", assignment=(3, -1, 2),
                cost_robots=(2, 3), costs=((1, 2, 3), (4, 5, 6)),
                events=(LatchedEvent(9, "pass", 2, 41), LatchedEvent(10, "go", None, 42)),
                consumed=((3, 1, 4),), progress=RoleProgress(1, 0, "give_pass", 12_350))
    data = encode(b, KEY)
    assert data.startswith(MAGIC)
    assert decode(data, KEY) == b
    assert len(data) < 400  # compact


names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,20}", fullmatch=True)


@settings(max_examples=200, deadline=None)
@given(st.builds(Beacon, team=st.integers(0, 255), sender=st.integers(0, 255),
                 epoch=st.integers(0, 2**53 - 1), seq=st.integers(0, 2**53 - 1),
                 cycle=st.integers(-2**40, 2**40), playbook=st.just(PB),
                 vote=st.none() | names, play=st.none() | names,
                 assignment=st.lists(st.integers(-1, 255), max_size=11).map(tuple),
                 events=st.lists(st.builds(LatchedEvent, st.integers(0, 2**40), names,
                                           st.none() | st.integers(0, 31), st.integers(0, 10**6)),
                                 max_size=5).map(tuple)))
def test_round_trip_property(b: Beacon) -> None:
    assert decode(encode(b, KEY), KEY) == b


def _frame(body: bytes) -> bytes:
    return MAGIC + _tag(KEY, body) + body


@pytest.mark.parametrize("data", [
    b"", b"hello", b"STP0" + b"\0" * 40, MAGIC + b"\0" * 10,
    _frame(b"not json"), _frame(b"[1,2]"), _frame(b'{"t":1}'),
    _frame(b'{"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'","zz":1}'),
    _frame(b'{"t":1.5,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'"}'),
    _frame(b'{"t":1,"s":true,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'"}'),
    _frame(b'{"t":1,"s":2,"e":5,"q":7,"c":42,"h":"XYZ"}'),
    _frame(b'{"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'","v":"no spaces"}'),
    _frame(b'{"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'","c":NaN}'),
    _frame(b'{"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'","r":[1]}'),
    _frame(b'{"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'","x":[[1,"p",99,0]]}'),
    _frame(b'{"g":[1,0,"give_pass"],"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode() + b'"}'),
    _frame(b'{"g":[1,0,"give_pass",1.5],"t":1,"s":2,"e":5,"q":7,"c":42,"h":"' + PB.encode()
           + b'"}'),
    _frame(b"[" * 100000),
    b"\xff" * (MAX_MESSAGE_BYTES + 1),
])
def test_malformed_frames_are_dropped_and_counted(data: bytes) -> None:
    with pytest.raises(MessageError) as info:
        decode(data, KEY)
    assert info.value.kind is DropKind.MALFORMED
    inbox = _inbox()
    assert inbox.accept(data) is None
    assert inbox.drops[DropKind.MALFORMED] == 1 and inbox.accepted == 0


def test_forged_and_tampered_messages_are_dropped() -> None:
    inbox = _inbox()
    good = encode(_beacon(vote="A"), KEY)
    forged = encode(_beacon(vote="A"), b"not the team key")
    body = good[len(MAGIC) + TAG_BYTES:].replace(b'"v":"A"', b'"v":"B"')
    tampered = good[:len(MAGIC) + TAG_BYTES] + body
    flipped = bytearray(good)
    flipped[len(MAGIC)] ^= 1
    for bad in (forged, tampered, bytes(flipped)):
        assert inbox.accept(bad) is None
    assert inbox.drops[DropKind.FORGED] == 3
    assert inbox.accept(good) is not None


def test_replays_are_dropped_and_a_restart_is_not_a_replay() -> None:
    inbox = _inbox()
    m7 = encode(_beacon(seq=7), KEY)
    assert inbox.accept(m7) is not None
    assert inbox.accept(m7) is None  # the same frame again
    assert inbox.accept(encode(_beacon(seq=5), KEY)) is not None  # reordered, not seen: ok
    assert inbox.accept(encode(_beacon(seq=5), KEY)) is None
    assert inbox.accept(encode(_beacon(seq=7 + REPLAY_WINDOW), KEY)) is not None
    assert inbox.accept(encode(_beacon(seq=6), KEY)) is None  # fell out of the window
    # the robot restarts: epoch 6 starts again at seq 1 and is accepted
    assert inbox.accept(encode(_beacon(epoch=6, seq=1), KEY)) is not None
    # anything from the old epoch is now a replay, even an unseen seq
    assert inbox.accept(encode(_beacon(epoch=5, seq=1000), KEY)) is None
    assert inbox.drops[DropKind.REPLAYED] == 4


def test_wrong_playbook_team_and_sender_are_dropped_and_counted() -> None:
    inbox = _inbox()
    assert inbox.accept(encode(_beacon(playbook=playbook_hash("v2")), KEY)) is None
    assert inbox.accept(encode(_beacon(team=2), KEY)) is None
    assert inbox.accept(encode(_beacon(sender=9), KEY)) is None
    assert inbox.accept(encode(_beacon(sender=0), KEY)) is None  # own echo: ignored, not counted
    assert dict(inbox.drops) == {DropKind.WRONG_PLAYBOOK: 1, DropKind.WRONG_TEAM: 1,
                                 DropKind.UNKNOWN_SENDER: 1}
    assert "not in the roster" in inbox.last_error


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=300) | st.builds(lambda b: _frame(b), st.binary(max_size=200))
       | st.builds(lambda d: _frame(json.dumps(d).encode()),
                   st.dictionaries(st.sampled_from(list("tseqchvparmxkgz")),
                                   st.none() | st.integers() | st.text(max_size=5)
                                   | st.lists(st.integers(), max_size=3), max_size=8)))
def test_no_frame_raises_out_of_the_inbox(data: bytes) -> None:
    inbox = _inbox()
    inbox.accept(data)  # must not raise
    assert inbox.accepted + sum(inbox.drops.values()) <= 1
