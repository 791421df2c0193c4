"""The simulator's out-of-process interface (stp/sim/remote.py): the codec round-trips
world models exactly, every kind of bad frame is dropped and counted (never raised
out of the team policy), and the clock: a tick waits for the live robots' commands
or a deadline, a dead robot stops being waited for and is stopped by its watchdog."""

from __future__ import annotations

import contextlib
import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stp.robot import Command
from stp.sim.env import SimEnv
from stp.sim.remote import (
    LINK_MAGIC,
    CommandMsg,
    EndOfRun,
    LinkDrop,
    LinkError,
    Observation,
    RemoteTeam,
    decode_link,
    encode_command,
    encode_end,
    encode_observation,
    robot_key,
)
from stp.sim.scenarios import Attack
from stp.sim.teams import Team

MASTER = b"link master key for tests"
KEYS = {i: robot_key(MASTER, i) for i in (1, 2, 3, 4)}


def _env() -> SimEnv:
    env = SimEnv(Attack(zone=1), own_policy=None)
    env.reset(seed=3)
    for _ in range(20):
        env.step()
    return env


def test_observation_round_trips_the_world_model_exactly() -> None:
    env = _env()
    for rid in (1, 2, 3, 4):
        w = env.observe(rid, Team.OURS)
        obs = Observation(7, rid, 4, env.t_s, w)
        back = decode_link(encode_observation(obs, KEYS[rid]), KEYS)
        assert back == obs  # floats travel as their repr: bit-identical


def test_command_and_end_round_trip() -> None:
    msg = CommandMsg(2, 1234, 5, 9, Command((0.5, -1.25), 0.3, 4.0, True))
    assert decode_link(encode_command(msg, KEYS[2]), KEYS) == msg
    ann = (("cycle", 4), ("play", "AttackWithThree"), ("pred:invariant", True), ("role", None),
           ("x", 0.25))
    with_ann = CommandMsg(2, 1234, 6, 9, Command(), ann)
    assert decode_link(encode_command(with_ann, KEYS[2]), KEYS) == with_ann
    end = EndOfRun(7, 3, 100)
    assert decode_link(encode_end(end, KEYS[3]), KEYS) == end


def _reframe(rid: int, body: dict[str, object], key: bytes | None = None) -> bytes:
    raw = json.dumps(body, separators=(",", ":")).encode()
    import hashlib
    import hmac

    head = LINK_MAGIC + bytes((rid,))
    return head + hmac.new(key or KEYS[rid], head + raw, hashlib.sha256).digest() + raw


def _kind(data: bytes) -> LinkDrop:
    with pytest.raises(LinkError) as exc:
        decode_link(data, KEYS)
    return exc.value.kind


def test_each_bad_frame_has_its_kind() -> None:
    good = encode_command(CommandMsg(2, 1, 1, 0, Command((1.0, 0.0))), KEYS[2])
    assert _kind(b"junk") is LinkDrop.MALFORMED
    assert _kind(b"STP1" + good[4:]) is LinkDrop.MALFORMED
    assert _kind(good + b" " * 20000) is LinkDrop.MALFORMED  # oversized
    assert _kind(encode_command(CommandMsg(2, 1, 1, 0, Command()), b"another key!")) is LinkDrop.FORGED
    # robot 3's key cannot speak for robot 2
    assert _kind(encode_command(CommandMsg(2, 1, 1, 0, Command()), KEYS[3])) is LinkDrop.FORGED
    tampered = bytearray(good)
    tampered[-3] ^= 1
    assert _kind(bytes(tampered)) is LinkDrop.FORGED
    assert _kind(encode_command(CommandMsg(9, 1, 1, 0, Command()), robot_key(MASTER, 9))) \
        is LinkDrop.WRONG_ROBOT
    base = {"y": "c", "s": 2, "e": 1, "q": 1, "n": 0, "v": [0.0, 0.0], "o": 0.0, "f": 0.0, "d": False}
    for change in ({"v": [1e9, 0.0]}, {"o": "fast"}, {"f": -1.0}, {"d": 1}, {"n": -1},
                   {"s": 3}, {"z": 1}, {"y": "?"}, {"v": [0.0]}, {"a": []}, {"a": {"bad key": 1}},
                   {"a": {"k": [1]}}, {"a": {"k": "x" * 81}}, {"a": {f"k{i}": 1 for i in range(65)}}):
        assert _kind(_reframe(2, {**base, **change})) is LinkDrop.MALFORMED, change
    raw = b'{"y":"c","s":2,"e":1,"q":1,"n":0,"v":[NaN,0.0],"o":0.0,"f":0.0,"d":false}'
    import hashlib
    import hmac

    head = LINK_MAGIC + bytes((2,))
    nan_frame = head + hmac.new(KEYS[2], head + raw, hashlib.sha256).digest() + raw
    assert _kind(nan_frame) is LinkDrop.MALFORMED


def test_bad_world_models_are_malformed() -> None:
    env = _env()
    good = json.loads(encode_observation(Observation(1, 1, 0, 1.0, env.observe(1)), KEYS[1])[37:])
    for path, value in ((("w", "z"), "mine"), (("w", "g"), "halftime"), (("w", "t"), math.inf),
                        (("w", "b"), [0, 0, 0, 0, -1]), (("w", "o"), [[1, 0, 0, 0, 0, 0, 0, 9]]),
                        (("w", "o"), [[2, 0, 0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 0, 0, 1]])):
        d = json.loads(json.dumps(good))
        d[path[0]][path[1]] = value
        try:
            frame = _reframe(1, d)
        except ValueError:
            continue  # inf cannot even be written as JSON
        assert _kind(frame) is LinkDrop.MALFORMED, (path, value)


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=300))
def test_random_bytes_never_raise_anything_else(data: bytes) -> None:
    with contextlib.suppress(LinkError):
        decode_link(LINK_MAGIC + data, KEYS)


# --------------------------------------------------------------------- the clock


class FakeLink:
    """An in-process link whose robots answer (or not) when asked, on a fake clock."""

    def __init__(self, answer: dict[int, bool]) -> None:
        self.answer = answer
        self.now = 0.0
        self.sent: list[tuple[int, bytes]] = []
        self.queue: list[bytes] = []
        self.seq = 0
        self.extra: list[bytes] = []

    def clock(self) -> float:
        return self.now

    def send_to(self, robot_id: int, data: bytes) -> None:
        self.sent.append((robot_id, data))
        m = decode_link(data, KEYS)
        if isinstance(m, Observation) and self.answer.get(robot_id, False):
            self.seq += 1
            self.queue.append(encode_command(
                CommandMsg(robot_id, 1, self.seq, m.tick, Command((0.5, 0.0))), KEYS[robot_id]))

    def receive_wait(self, timeout_s: float) -> list[bytes]:
        if not self.queue and not self.extra:
            self.now += max(timeout_s, 0.0)  # nothing arrives: the wait times out
        out, self.queue = self.queue + self.extra, []
        self.extra = []
        return out


def _team(link: FakeLink) -> tuple[RemoteTeam, SimEnv]:
    team = RemoteTeam(link, MASTER, run_id=5, deadline_s=0.5, dead_after=3, watchdog_ticks=2,
                      start_timeout_s=2.0, resend_s=0.1, clock=link.clock)
    env = SimEnv(Attack(zone=1), own_policy=team)
    env.reset(seed=1)
    return team, env


def test_all_answer_no_waiting_beyond_the_round_trip() -> None:
    link = FakeLink({1: True, 2: True, 3: True, 4: True})
    team, env = _team(link)
    for _ in range(50):
        env.step()
    assert team.stats.ticks == 10
    assert all(team.stats.answered[i] == 10 for i in (1, 2, 3, 4))
    assert team.stats.wait_s == 0.0 and not team.stats.missed


def test_a_dead_robot_costs_dead_after_deadlines_once_and_is_stopped() -> None:
    link = FakeLink({1: True, 2: True, 3: True, 4: True})
    team, env = _team(link)
    for _ in range(10):
        env.step()  # two ticks with everyone
    link.answer[3] = False
    t0 = link.now
    cmds = []
    for _ in range(10):
        cmds.append(team.act(env, Team.OURS))
    waited = link.now - t0
    assert waited == pytest.approx(3 * 0.5)  # dead after 3 deadlines, then never waited for
    assert team.dead == {3} and team.stats.deaths[3] == 1 and team.stats.missed[3] == 10
    assert cmds[0][3] == Command((0.5, 0.0))  # the watchdog keeps the last command one tick
    assert all(c[3] == Command() for c in cmds[1:])  # then stops the robot
    assert all(c[1] == Command((0.5, 0.0)) for c in cmds)
    # it comes back: answering the current tick makes it live again
    link.answer[3] = True
    team.act(env, Team.OURS)
    assert team.dead == frozenset()


def test_annotations_of_the_robots_that_answered_reach_the_recording_hook() -> None:
    link = FakeLink({1: True, 2: True, 3: True, 4: True})
    team, env = _team(link)
    env.step()
    assert set(team.annotations(env, Team.OURS)) == {1, 2, 3, 4}
    link.answer[2] = False
    link.queue.append(encode_command(CommandMsg(1, 1, 10**5, 1, Command(), (("play", "P"),)),
                                     KEYS[1]))
    team.act(env, Team.OURS)
    ann = team.annotations(env, Team.OURS)
    assert ann[1] == {"play": "P"} and 2 not in ann


def test_first_tick_waits_for_everyone_up_to_the_start_timeout() -> None:
    link = FakeLink({1: True, 2: True, 3: True, 4: False})
    team, env = _team(link)
    env.step()
    assert link.now == pytest.approx(2.0)  # the start timeout
    assert team.stats.resends >= 10  # observations re-sent to the silent robot
    assert all(rid == 4 for rid, _ in link.sent[4:])


def test_bad_and_late_frames_are_counted_not_raised() -> None:
    link = FakeLink({1: True, 2: True, 3: True, 4: True})
    team, env = _team(link)
    env.step()
    stale = encode_command(CommandMsg(2, 1, 10**6, 0, Command()), KEYS[2])
    replay = link.queue[0] if link.queue else encode_command(CommandMsg(1, 1, 1, 0, Command()),
                                                             KEYS[1])
    link.extra = [b"garbage", encode_command(CommandMsg(1, 1, 99, 0, Command()), b"forged key!!"),
                  replay, stale,
                  encode_command(CommandMsg(3, 1, 10**6, 10**6, Command()), KEYS[3]),
                  encode_end(EndOfRun(5, 1, 0), KEYS[1])]
    team.act(env, Team.OURS)
    d = team.stats.drops
    assert d[LinkDrop.FORGED] == 1 and d[LinkDrop.MALFORMED] >= 3  # garbage, future tick, an end
    assert d[LinkDrop.REPLAYED] + d[LinkDrop.LATE] + team.stats.duplicates >= 2
    assert all(team.stats.answered[i] == 2 for i in (1, 2, 3, 4))


def test_bad_options_are_config_errors() -> None:
    from stp.errors import ConfigError

    for kw in ({"deadline_s": 0}, {"dead_after": 0}, {"resend_s": math.nan}):
        with pytest.raises(ConfigError):
            RemoteTeam(FakeLink({}), MASTER, run_id=1, **kw)  # type: ignore[arg-type]
    with pytest.raises(ConfigError):
        robot_key(b"short", 1)
