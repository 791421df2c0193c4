"""A second agent process for the Zenoh tests and benchmark.

``python -m stp.runtime._zenoh_peer echo ID LISTEN CONNECT SECONDS``: send back
every frame received (round-trip measurement).
``python -m stp.runtime._zenoh_peer agree ID LISTEN CONNECT SECONDS``: run an
:class:`~stp.runtime.node.AgreementNode` of a two-robot roster voting for play
``A`` at 10 Hz, and print its decisions as JSON lines.
"""

from __future__ import annotations

import json
import sys
import time

from stp.runtime.agreement import QuorumMode
from stp.runtime.clock import DecisionClock
from stp.runtime.node import AgreementNode, NodeConfig
from stp.runtime.selection import PlayOption, SelectionSpec, View
from stp.runtime.zenoh_transport import ZenohTransport

__all__ = ["TEST_KEY", "TEST_PLAYBOOK", "main", "agree_config"]

TEST_KEY = b"zenoh test team key"
TEST_PLAYBOOK = "00000000000000aa"


def agree_config() -> NodeConfig:
    """The two-robot team both processes share."""
    return NodeConfig((0, 1), SelectionSpec((PlayOption("A"),)), TEST_KEY, TEST_PLAYBOOK,
                      mode=QuorumMode.ROSTER)


def main(argv: list[str]) -> int:
    """Run one peer; see the module docstring."""
    mode, rid, listen, connect, seconds = argv[0], int(argv[1]), argv[2], argv[3], float(argv[4])
    tr = ZenohTransport(rid, listen=[listen], connect=[connect] if connect != "-" else [])
    print(json.dumps({"ready": rid}), flush=True)
    end = time.monotonic() + seconds
    try:
        if mode == "echo":
            while time.monotonic() < end:
                for f in tr.receive_wait(0.05):
                    tr.send(f)
        else:
            node = AgreementNode(agree_config(), rid, epoch=int(time.time() * 1000))
            clock = DecisionClock(10.0)
            view = View(frozenset({"A"}), frozenset({"A"}))
            while time.monotonic() < end:
                node.receive(tr.receive())
                t = node.advance(clock.cycle(time.time()), view)
                if t is not None:
                    print(json.dumps({"cycle": t.cycle, "adopted": t.adopted, "heard": t.heard}),
                          flush=True)
                tr.send(node.frame())
                time.sleep(0.05)
            print(json.dumps({"drops": {k.value: v for k, v in node.inbox.drops.items()},
                              "accepted": node.inbox.accepted}), flush=True)
    finally:
        tr.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
