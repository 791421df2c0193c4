"""The runtime's fast paths equal the references they replace: the
field-by-field beacon JSON equals ``json.dumps``, the keyed HMAC states equal
``hmac.new``."""

from __future__ import annotations

import hashlib
import hmac

import pytest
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


def _outcome(fn, data: bytes, key: bytes):  # type: ignore[no-untyped-def]
    from stp.runtime.messages import MessageError

    try:
        return fn(data, key)
    except MessageError as exc:
        return exc.kind


def _signed(body: bytes, key: bytes) -> bytes:
    return MAGIC + _tag(key, body) + body


@settings(max_examples=300, deadline=None)
@given(beacons, st.lists(st.tuples(st.integers(-2**54, 2**54), st.integers(-2**54, 2**54)),
                         min_size=1, max_size=4),
       st.lists(st.tuples(st.integers(0, 400), st.binary(min_size=1, max_size=3), st.booleans()),
                max_size=4))
def test_decoding_a_frame_like_one_seen_equals_decoding_it(
        b: Beacon, numbers: list[tuple[int, int]], edits: list[tuple[int, bytes, bool]]) -> None:
    """A frame whose body differs from an accepted one only in its sequence number and
    cycle skips parsing (``messages._decode_like``): whatever the numbers, and for
    bodies edited anywhere (signed again or not, so forged and malformed ones too),
    ``decode`` says what the uncached ``_decode`` says."""
    from stp.runtime import messages as m

    key = b"property key"
    m._cache.clear()
    m._shapes.clear()
    frames = [encode(b, key)]
    for seq, cycle in numbers:
        frames.append(_signed(_body_json(Beacon(
            b.team, b.sender, b.epoch, seq, cycle, b.playbook, b.vote, b.play, b.assignment,
            b.cost_robots, b.costs, b.events, b.consumed, b.progress)), key))
        frames.append(_signed(_body(b).replace(f'"q":{b.seq}', f'"q":0{seq}')
                              .replace(f'"c":{b.cycle}', f'"c":{cycle}.0').encode(), key))
    for at, text, resign in edits:
        body = frames[0][len(MAGIC) + 32:]
        at %= len(body) + 1
        body = body[:at] + text + body[at:]
        frames.append(_signed(body, key) if resign else frames[0][:len(MAGIC) + 32] + body)
    frames.append(_signed(_body(b).encode(), b"another key!"))
    for f in frames + frames:
        assert _outcome(m.decode, f, key) == _outcome(m._decode, f, key)


def test_a_like_frame_is_not_parsed_again() -> None:
    """The next beacon of a robot (a new sequence number and cycle) takes the fast path."""
    from stp.runtime import messages as m

    key = b"property key"
    b = Beacon(0, 2, 1, 10, 4, PB, "A", "A", (0, 1, 2), events=(LatchedEvent(1, "go", 1, 4),))
    m._cache.clear()
    m._shapes.clear()
    assert m.decode(encode(b, key), key) == b
    nxt = Beacon(0, 2, 1, 11, 5, PB, "A", "A", (0, 1, 2), events=(LatchedEvent(1, "go", 1, 4),))
    assert m._decode_like(encode(nxt, key), key) == nxt == m.decode(encode(nxt, key), key)
    forged = encode(nxt, b"another key!")
    assert m._decode_like(forged, key) is None


@settings(max_examples=300, deadline=None)
@given(beacons, st.lists(st.tuples(st.integers(-2**54, 2**54), st.integers(-2**54, 2**54)),
                         min_size=1, max_size=4), st.booleans())
def test_a_frame_encoded_like_one_seen_is_cached_as_decoding_it(
        b: Beacon, numbers: list[tuple[int, int]], other_play: bool) -> None:
    """``encode`` puts a frame whose body has the shape of one decoded before in the
    decode cache (``messages._seed``): what it puts there is what the uncached
    ``_decode`` says, whatever the numbers and fields (out-of-range numbers, and
    strings with escapes or white space, are left to ``decode``)."""
    from stp.runtime import messages as m

    key = b"property key"
    m._cache.clear()
    m._shapes.clear()
    _outcome(m.decode, encode(b, key), key)
    for seq, cycle in numbers:
        nxt = Beacon(b.team, b.sender, b.epoch, seq, cycle, b.playbook, b.vote,
                     "Other" if other_play else b.play, b.assignment, b.cost_robots, b.costs,
                     b.events, b.consumed, b.progress)
        m._cache.clear()
        f = encode(nxt, key)
        seeded = m._cache.get((f, key))
        if seeded is not None:
            ref = m._decode(f, key)
            assert type(seeded) is Beacon and seeded == ref and repr(seeded) == repr(ref)
        assert _outcome(m.decode, f, key) == _outcome(m._decode, f, key)


def test_a_teammates_next_frame_is_cached_when_encoded() -> None:
    """In one process the next beacon of a robot (a new sequence number and cycle) is
    in the decode cache as soon as it is encoded, equal to decoding it."""
    from stp.runtime import messages as m

    key = b"property key"
    b = Beacon(0, 2, 1, 10, 4, PB, "A", "A", (0, 1, 2), events=(LatchedEvent(1, "go", 1, 4),),
               progress=RoleProgress(1, 0, "go", 300))
    m._cache.clear()
    m._shapes.clear()
    assert m.decode(encode(b, key), key) == b
    nxt = Beacon(0, 2, 1, 11, 5, PB, "A", "A", (0, 1, 2), events=(LatchedEvent(1, "go", 1, 4),),
                 progress=RoleProgress(1, 0, "go", 300))
    f = encode(nxt, key)
    assert m._cache[(f, key)] == nxt == m._decode(f, key)
    assert (encode(nxt, b"another key!"), b"another key!") not in m._cache


@settings(max_examples=300, deadline=None)
@given(beacons, st.lists(st.tuples(ints, st.integers(-2**40, 2**40), st.integers(0, 3)),
                         min_size=1, max_size=5))
def test_a_senders_next_beacon_reusing_its_fields_encodes_as_json(
        b: Beacon, steps: list[tuple[int, int, int]]) -> None:
    """``encode`` reuses the text of a sender's last beacon when its fields are the
    same objects (``messages._parts``): the frames still equal ``json.dumps``'s body
    signed, whether the next beacon shares every field object, only equal values, or
    other values."""
    from stp.runtime import messages as m

    key = b"property key"
    m._parts_seen.clear()
    prev = b
    for seq, cycle, how in steps:
        if how == 0:  # the same field objects
            src = prev
        elif how == 1:  # equal values, other objects
            src = Beacon(prev.team, prev.sender, prev.epoch, 0, 0, str(prev.playbook), prev.vote,
                         prev.play, tuple(list(prev.assignment)), prev.cost_robots, prev.costs,
                         tuple(list(prev.events)), tuple(list(prev.consumed)), prev.progress)
        elif how == 2:  # another assignment and vote
            src = Beacon(prev.team, prev.sender, prev.epoch, 0, 0, prev.playbook, "Other",
                         prev.play, (*prev.assignment, 7), prev.cost_robots, prev.costs,
                         prev.events, prev.consumed, prev.progress)
        else:  # another sender, same fields
            src = Beacon(prev.team, (prev.sender + 1) % 256, prev.epoch, 0, 0, prev.playbook,
                         prev.vote, prev.play, prev.assignment, prev.cost_robots, prev.costs,
                         prev.events, prev.consumed, prev.progress)
        nxt = Beacon(src.team, src.sender, src.epoch, seq, cycle, src.playbook, src.vote, src.play,
                     src.assignment, src.cost_robots, src.costs, src.events, src.consumed,
                     src.progress)
        assert encode(nxt, key) == _signed(_body_json(nxt), key)
        prev = nxt


def test_a_beacon_with_mutable_fields_is_written_afresh() -> None:
    """Lists in a beacon (not the schema's tuples) can change under the same identity:
    their text is never reused."""
    from stp.runtime import messages as m

    key = b"property key"
    m._parts_seen.clear()
    consumed = [[1, 2, 3]]
    b = Beacon(0, 4, 1, 1, 1, PB, "A", consumed=consumed)  # type: ignore[arg-type]
    assert encode(b, key) == _signed(_body_json(b), key)
    consumed[0][2] = 9
    nxt = Beacon(0, 4, 1, 2, 1, PB, "A", consumed=consumed)  # type: ignore[arg-type]
    assert encode(nxt, key) == _signed(_body_json(nxt), key)
    assert b'"k":[[1,2,9]]' in encode(nxt, key)


@pytest.mark.parametrize("second", [b'"\\u0071":9', b'"q" :9', b'"q": 9', b'"\\u0063":9',
                                    b'"c"\n:9'])
def test_a_key_written_twice_in_another_spelling_is_parsed(second: bytes) -> None:
    """JSON keeps the last of two equal keys, and ``"\\u0071"`` and ``"q" :`` are the key
    ``q`` too: a body with such a second key never takes the fast path."""
    from stp.runtime import messages as m

    key = b"property key"
    m._cache.clear()
    m._shapes.clear()
    b = Beacon(0, 2, 1, 10, 4, PB, "A")
    for seq in (10, 11):
        body = _body(Beacon(0, 2, 1, seq, 4, PB, "A")).encode()[:-1] + b"," + second + b"}"
        f = _signed(body, key)
        assert _outcome(m.decode, f, key) == _outcome(m._decode, f, key)
    assert b.seq == 10


def _frozen(obj: object, field: str) -> bool:
    try:
        setattr(obj, field, None)
    except AttributeError:
        return True
    return False


@settings(max_examples=200, deadline=None)
@given(beacons)
def test_fast_built_beacons_are_the_real_beacons(b: Beacon) -> None:
    from stp.runtime.messages import make_beacon, make_event, make_progress

    fast = make_beacon(b.team, b.sender, b.epoch, b.seq, b.cycle, b.playbook, b.vote, b.play,
                       b.assignment, b.cost_robots, b.costs, b.events, b.consumed, b.progress)
    assert type(fast) is Beacon and fast == b and hash(fast) == hash(b) and repr(fast) == repr(b)
    assert _frozen(fast, "seq")
    for ev in b.events:
        e = make_event(ev.event_id, ev.name, ev.role, ev.cycle)
        assert type(e) is LatchedEvent and e == ev and repr(e) == repr(ev)
    if b.progress is not None:
        g = b.progress
        p = make_progress(g.role, g.tactic, g.state, g.entered_ms)
        assert type(p) is RoleProgress and p == g and repr(p) == repr(g)


def test_the_runtime_twins_are_in_use_and_build_the_real_classes() -> None:
    from stp.runtime import agent, agreement, messages, selection
    from stp.runtime.agent import Annotation
    from stp.runtime.agreement import Tally
    from stp.runtime.selection import View

    assert messages.make_beacon is messages._BeaconTwin  # CPython: the twins are used
    assert agreement._make_tally is agreement._TallyTwin
    assert selection.make_view is selection._ViewTwin
    assert agent._annotation is agent._AnnotationTwin
    t = agreement._make_tally(7, "B", (("B", 3), ("A", 1)), 4, 5, ((1, "A"), (2, None)))
    want = Tally(7, "B", (("B", 3), ("A", 1)), 4, 5, ((1, "A"), (2, None)))
    assert type(t) is Tally and t == want and hash(t) == hash(want) and t.needed == 3
    assert _frozen(t, "adopted")
    v = selection.make_view(frozenset({"A"}), frozenset(), frozenset({"B"}), True)
    assert type(v) is View and v == View(frozenset({"A"}), frozenset(), frozenset({"B"}), True)
    assert _frozen(v, "stale")
    fields = (1.25, 12, None, "stale", None, None, (), None, None, want,
              (("applicable:A", False), ("invariant", True)), True)
    a = agent._annotation(*fields)
    assert type(a) is Annotation and a == Annotation(*fields) and repr(a) == repr(Annotation(*fields))
    assert _frozen(a, "play")


def test_a_twin_that_does_not_fit_its_class_is_not_used() -> None:
    from stp.runtime._fast import checked
    from stp.runtime.selection import View

    class Short:
        __slots__ = ("applicable", "invariant", "ended")

        def __init__(self, a: frozenset[str], b: frozenset[str], c: frozenset[str]) -> None:
            self.applicable, self.invariant, self.ended = a, b, c
            self.__class__ = View  # type: ignore[assignment]

    class Wrong:  # the right slots, a field swapped
        __slots__ = ("applicable", "invariant", "ended", "stale")

        def __init__(self, a: frozenset[str], b: frozenset[str], c: frozenset[str],
                     d: bool) -> None:
            self.applicable, self.invariant, self.ended, self.stale = b, a, c, d
            self.__class__ = View  # type: ignore[assignment]

    sample = (frozenset({"A"}), frozenset({"B"}), frozenset(), False)
    assert checked(View, Short, sample) is View
    assert checked(View, Wrong, sample) is View


def test_the_fast_context_is_the_context() -> None:
    from stp.semantics.context import Context, HoldTimers, _make_context, make_context
    from stp.world import BallState, WorldState

    assert make_context is _make_context
    w = WorldState(1.0, BallState((1.0, 2.0)), (), ())
    h = HoldTimers()

    def decide(name: str, args: tuple[object, ...]) -> object:
        return None

    a = make_context(w, h, 3, {0: 3}, 1.5, decide)
    b = Context(w, holds=h, me=3, roles={0: 3}, now_s=1.5, decide=decide)
    assert a == b and a.now == 1.5
    c = make_context(w, None, None, {}, None, None)
    assert c == Context(w) and c.locals is not make_context(w, None, None, {}, None, None).locals


def _note_progress_reference(progress: dict, b: Beacon) -> None:  # type: ignore[type-arg]
    """``Agent._note_progress`` as it was before its fast path for a report noted
    already."""
    from stp.runtime.tactics import RoleState

    pr = b.progress
    if pr is None:
        return
    seen = progress.get(pr.role)
    if seen is None or b.cycle >= seen[0]:
        entered = pr.entered_ms / 1000
        st = seen[1] if seen is not None else None
        if (st is None or st.tactic != pr.tactic or st.state != pr.state
                or st.entered_s != entered):
            st = RoleState(pr.tactic, pr.state, entered)
        progress[pr.role] = (b.cycle, st)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2), st.integers(0, 6), st.integers(0, 3),
                          st.booleans(), st.booleans()), max_size=30))
def test_noting_a_teammates_progress_equals_the_reference(
        steps: list[tuple[int, int, int, bool, bool]]) -> None:
    """The agent's role progress after any run of teammates' reports (the same report
    objects again, equal copies, other states, older cycles, an outside write of a
    state) is the one the plain rule gives, state objects included."""
    from types import SimpleNamespace

    from stp.runtime.agent import Agent
    from stp.runtime.tactics import RoleState

    reports = [RoleProgress(r, 0, s, 100 * k) for r in range(3) for k, s in enumerate("ab")]
    fast = SimpleNamespace(_progress={}, _noted={})
    ref: dict = {}  # type: ignore[type-arg]
    for role, cycle, which, copy, overwrite in steps:
        pr = reports[2 * role + which % 2]
        if copy:
            pr = RoleProgress(pr.role, pr.tactic, pr.state, pr.entered_ms)
        if overwrite and which >= 2:  # a test or a takeover writing the state
            fast._progress[role] = ref[role] = (cycle, RoleState(0, "x", 0.0))
            continue
        b = Beacon(0, 1, 1, 1, cycle, PB, progress=pr)
        Agent._note_progress(fast, b)  # type: ignore[arg-type]
        _note_progress_reference(ref, b)
        assert fast._progress == ref


def test_a_context_with_locals_is_the_replaced_context() -> None:
    """The tactic interpreter's context copy (``tactics._with_locals``) is
    ``dataclasses.replace(ctx, locals=...)``, and the one-assignment-per-field copy is
    in use while :class:`Context` has the fields it copies."""
    import dataclasses

    from stp.runtime import tactics
    from stp.semantics.context import Context, HoldTimers
    from stp.world import BallState, WorldState

    assert tactics._with_locals is tactics._with_locals_fields
    w = WorldState(1.0, BallState((1.0, 2.0)), (), ())

    def decide(name: str, args: tuple[object, ...]) -> object:
        return None

    ctx = Context(w, holds=HoldTimers(), settled=True, locals={"a": 1}, facts={"f": True},
                  decide=decide, me=3, roles={0: 3}, now_s=1.5)
    local = {"b": 2}
    for fn in (tactics._with_locals_fields, tactics._with_locals_by_slot):
        c = fn(ctx, local)
        ref = dataclasses.replace(ctx, locals=local)
        assert type(c) is Context and c == ref and c.locals is local
        assert all(getattr(c, f.name) is getattr(ref, f.name)
                   for f in dataclasses.fields(Context))
