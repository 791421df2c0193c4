"""SimulatedNetwork: seeded faults, partitions, crashes, delivery order."""

from __future__ import annotations

import numpy as np
import pytest

from stp.errors import ConfigError
from stp.runtime.network import NetworkFaults, SimulatedNetwork, network_rng
from stp.runtime.transport import Transport


def _net(seed: int = 1, **faults: object) -> SimulatedNetwork:
    return SimulatedNetwork((0, 1, 2), np.random.default_rng(seed), NetworkFaults(**faults))  # type: ignore[arg-type]


def test_broadcast_reaches_every_teammate_once() -> None:
    net = _net()
    ep = net.endpoint(0)
    assert isinstance(ep, Transport)
    ep.send(b"x")
    assert net.endpoint(1).receive() == [b"x"] and net.take(2) == [b"x"] and net.take(0) == []
    assert net.take(1) == []


def test_loss_and_duplication_rates_are_seeded() -> None:
    runs = []
    for _ in range(2):
        net = _net(7, loss=0.3, duplicate=0.2)
        for i in range(2000):
            net.send(0, i.to_bytes(2, "big"))
        runs.append((net.take(1), dict(net.counts)))
    assert runs[0] == runs[1]  # same seed, same faults
    c = runs[0][1]
    assert 0.26 < c["lost"] / c["copies"] < 0.34
    assert 0.17 < c["duplicated"] / (c["copies"] - c["lost"]) < 0.23


def test_delay_reorders_and_time_gates_delivery() -> None:
    net = _net(3, delay_s=(0.0, 0.2))
    for i in range(50):
        net.send(0, bytes([i]))
    assert len(net.take(1)) < 50  # some still in flight at t = 0
    net.set_time(0.2)
    rest = net.take(1)
    got = [b[0] for b in rest]
    assert got != sorted(got)  # out of order


def test_reorder_holds_copies_back() -> None:
    net = _net(5, reorder=1.0, reorder_extra_s=0.1)
    net.send(0, b"a")
    assert net.take(1) == []
    net.set_time(0.1)
    assert net.take(1) == [b"a"] and net.counts["reordered"] == 2


def test_partition_block_crash_restart_heal() -> None:
    net = _net()
    net.partition([[0, 1], [2]])
    net.send(0, b"p")
    assert net.take(1) == [b"p"] and net.take(2) == []
    net.heal()
    net.block([(0, 2)])
    net.send(0, b"b")
    net.send(2, b"c")
    assert net.take(2) == [] and net.take(0) == [b"c"]
    net.heal()
    net.crash(1)
    net.send(0, b"d")
    net.send(1, b"e")
    assert net.take(1) == [] and net.take(2) == [b"d"]
    net.restart(1)
    assert net.is_up(1)
    net.send(0, b"f")
    assert net.take(1) == [b"f"]


def test_in_flight_to_a_crashed_robot_is_lost() -> None:
    net = _net(delay_s=(0.1, 0.1))
    net.send(0, b"x")
    net.crash(1)
    net.set_time(0.2)
    net.restart(1)
    assert net.take(1) == [] and net.counts["dropped_crashed"] >= 1


def test_network_stream_matches_the_simulators_spawn_order() -> None:
    # SimEnv.reset spawns placement, sensing, our policy, opponents, network
    seq = np.random.SeedSequence(42).spawn(5)[4]
    assert network_rng(42).random() == np.random.default_rng(seq).random()
    assert network_rng(42).random() != network_rng(43).random()


@pytest.mark.parametrize("kw,msg", [({"loss": 1.5}, "probability"), ({"delay_s": (0.2, 0.1)}, "delay"),
                                    ({"duplicate": -0.1}, "probability")])
def test_bad_fault_config(kw: dict[str, object], msg: str) -> None:
    with pytest.raises(ConfigError, match=msg):
        NetworkFaults(**kw)  # type: ignore[arg-type]


def test_unknown_robot() -> None:
    with pytest.raises(ConfigError, match="not on this network"):
        _net().crash(9)
