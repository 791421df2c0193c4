"""Agreement statistics and reassignment measurement on hand-made records, and peer
liveness (a silent teammate becomes inactive; forged frames are no sign of life)."""

from __future__ import annotations

from typing import Any

from stp.runtime.agents_stats import agreement_stats, reassignment, reassignment_bound_cycles
from stp.runtime.inbox import Inbox
from stp.runtime.liveness import PeerLiveness
from stp.runtime.messages import Beacon, encode
from stp.world import BallState, RobotState, WorldState


def rec(n: int, tally: list[Any] | None = None, play: str | None = "P",
        assignment: tuple[int, ...] = (1, 2, 3)) -> dict[str, Any]:
    return {"n": n, "t": n * 0.05, "c": n // 2, "p": play, "v": None, "r": None,
            "a": list(assignment), "T": tally}


def test_agreement_counts_each_kind_of_cycle() -> None:
    records = {
        1: [rec(0, [0, "A", 3, 3]), rec(2, [1, "A", 3, 3]), rec(4, [2, None, 0, 3]),
            rec(6, [3, None, 2, 3]), rec(8, [4, "A", 2, 3])],
        2: [rec(0, [0, "A", 3, 3]), rec(2, [1, "B", 3, 3]), rec(4, [2, None, 0, 3]),
            rec(6, [3, None, 2, 3]), rec(8, [4, None, 1, 2])],
    }
    st = agreement_stats(records)
    assert (st.cycles, st.agreed, st.split, st.mixed) == (5, 3, 1, 1)
    assert st.fallback == 2  # cycle 3 (both) and cycle 4 (robot 2: votes but no majority)
    assert st.no_play == 1  # cycle 2
    assert st.adopted == (("A", 1),)


def test_reassignment_finds_the_first_agreed_tick_without_the_dead_robot() -> None:
    old, new = (1, 2, 3), (1, 2, -1)
    records = {1: [rec(n, assignment=old if n < 14 else new) for n in range(30)],
               2: [rec(n, assignment=old if n < 16 else new) for n in range(30)],
               3: [rec(n, assignment=old) for n in range(11)]}
    ra = reassignment(records, 3, 10, [1, 2])
    assert ra.tick == 16 and ra.cycles == 3 and ra.relapses == 0
    records[1][20] = rec(20, assignment=old)
    assert reassignment(records, 3, 10, [1, 2]).relapses == 1
    never = {1: [rec(n, assignment=old) for n in range(30)], 2: [rec(n) for n in range(30)]}
    assert reassignment(never, 3, 10, [1, 2]).tick is None


def test_the_bound_with_the_defaults() -> None:
    assert reassignment_bound_cycles(0.5, 10.0) == 9


KEY = b"liveness test key"


def _world(t: float) -> WorldState:
    return WorldState(t, BallState((0.0, 0.0)),
                      tuple(RobotState(i, (float(i), 0.0), 0.0) for i in (1, 2, 3)), ())


class Pipe:
    def __init__(self) -> None:
        self.frames: list[bytes] = []

    def send(self, data: bytes) -> None:
        pass

    def receive(self) -> list[bytes]:
        out, self.frames = self.frames, []
        return out

    def close(self) -> None:
        pass


def test_a_silent_teammate_becomes_inactive_and_forgeries_do_not_keep_it_alive() -> None:
    pipe = Pipe()
    pb = "00000000000000aa"
    live = PeerLiveness(pipe, Inbox(KEY, 0, pb, frozenset({1, 2, 3}), 1), 0.5)
    replay = encode(Beacon(0, 3, 1, 1, 0, pb), KEY)
    for n in range(40):
        t = n * 0.05
        live.now_s = t
        w = live.world(_world(t), t)
        if n < 20:
            assert all(r.active for r in w.own), n
        pipe.frames.append(encode(Beacon(0, 2, 1, n + 1, n // 2, pb), KEY))
        if n < 10:  # robot 3 speaks for half a second, then only forgeries and replays
            pipe.frames.append(replay if n == 0 else encode(Beacon(0, 3, 1, n + 1, n // 2, pb), KEY))
        else:
            pipe.frames.append(encode(Beacon(0, 3, 1, 10**6 + n, n // 2, pb), b"not the key"))
            pipe.frames.append(replay)
        live.receive()
    w = live.world(_world(2.0), 2.0)
    assert [r.active for r in w.own] == [True, True, False]
    assert live.silent(2.0) == {3}
