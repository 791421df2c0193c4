"""ZenohTransport: two agent processes agree over Zenoh on loopback (peer mode,
explicit endpoints, no multicast); a forged frame sent over Zenoh is dropped."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time

import pytest

from stp.errors import ConfigError
from stp.runtime._zenoh_peer import agree_config
from stp.runtime.clock import DecisionClock
from stp.runtime.messages import Beacon, encode
from stp.runtime.node import AgreementNode
from stp.runtime.selection import View
from stp.runtime.zenoh_transport import ZenohTransport, check_endpoint, zenoh_available

pytestmark = pytest.mark.skipif(not zenoh_available(), reason="eclipse-zenoh not installed")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_two_processes_agree_over_zenoh() -> None:
    pa, pb = free_port(), free_port()
    ea, eb = f"tcp/127.0.0.1:{pa}", f"tcp/127.0.0.1:{pb}"
    child = subprocess.Popen([sys.executable, "-m", "stp.runtime._zenoh_peer", "agree", "1", eb, ea,
                              "4"], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None
        assert json.loads(child.stdout.readline()) == {"ready": 1}
        tr = ZenohTransport(0, listen=[ea], connect=[eb])
        node = AgreementNode(agree_config(), 0, epoch=1)
        clock = DecisionClock(10.0)
        view = View(frozenset({"A"}), frozenset({"A"}))
        adopted = []
        end = time.monotonic() + 3.0
        forged = encode(Beacon(0, 0, 1, 10**6, 0, agree_config().playbook, vote="B"), b"wrong key")
        while time.monotonic() < end:
            node.receive(tr.receive())
            t = node.advance(clock.cycle(time.time()), view)
            if t is not None:
                adopted.append(t.adopted)
            tr.send(node.frame())
            tr.send(forged)
            time.sleep(0.05)
        tr.close()
        out, _ = child.communicate(timeout=20)
    finally:
        if child.poll() is None:
            child.kill()
    lines = [json.loads(x) for x in out.splitlines()]
    theirs = [x["adopted"] for x in lines if "adopted" in x]
    drops = [x for x in lines if "drops" in x][0]
    # a roster of 2 needs both votes: adopting A proves the other process's votes arrived
    assert adopted.count("A") >= 10 and theirs.count("A") >= 10
    assert drops["drops"].get("forged", 0) >= 10 and drops["accepted"] >= 20
    assert node.inbox.accepted >= 20


def test_endpoint_validation() -> None:
    assert check_endpoint("tcp/127.0.0.1:7447") == "tcp/127.0.0.1:7447"
    for bad in ("127.0.0.1:7447", "tcp/127.0.0.1", "tcp/127.0.0.1:0", "ftp/x:1", 5):
        with pytest.raises(ConfigError, match="Zenoh endpoint"):
            check_endpoint(bad)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="prefix"):
        ZenohTransport(0, listen=["tcp/127.0.0.1:7447"], prefix="bad prefix")


def test_busy_port_is_a_clear_error() -> None:
    p = free_port()
    ep = f"tcp/127.0.0.1:{p}"
    a = ZenohTransport(0, listen=[ep])
    try:
        with pytest.raises(ConfigError, match="could not open a Zenoh session"):
            ZenohTransport(1, listen=[ep])
    finally:
        a.close()
