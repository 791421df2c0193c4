"""``ConsensusHarness``: a team of :class:`~stp.runtime.node.AgreementNode` s over
a :class:`~stp.runtime.network.SimulatedNetwork`, with the robots' views set from
outside. It is the agreement layer of the agents without the evaluator, used by
the property tests, the benchmarks and users' own tests (:mod:`stp.testing`).

Time advances in control ticks (``tick_s``). In each tick every live robot, in id
order, drains what has arrived, moves its clock (its own skew added) and, when a
cycle ended, tallies it, then broadcasts its beacon. A frame sent in one tick is
received at the earliest in the next tick. The harness keeps the ground truth
every check needs: the votes each robot really cast per cycle, and each robot's
decision (adopted play) per tallied cycle.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from stp.errors import ConfigError
from stp.runtime.agreement import QuorumMode, Tally
from stp.runtime.clock import DecisionClock
from stp.runtime.network import NetworkFaults, SimulatedNetwork
from stp.runtime.node import AgreementNode, NodeConfig
from stp.runtime.selection import SelectionSpec, View

__all__ = ["Decision", "ConsensusHarness"]


@dataclass(frozen=True, slots=True)
class Decision:
    """Robot ``robot`` tallied ``cycle`` and adopted ``tally.adopted``."""

    robot: int
    epoch: int
    tally: Tally

    @property
    def cycle(self) -> int:
        """The tallied cycle."""
        return self.tally.cycle

    @property
    def adopted(self) -> str | None:
        """The adopted play (``None``: default)."""
        return self.tally.adopted


@dataclass(slots=True)
class ConsensusHarness:
    """``n`` robots (ids ``0..n-1``) agreeing under ``mode``."""

    n: int
    mode: QuorumMode
    spec: SelectionSpec
    seed: int = 0
    key: bytes = b"team-key"
    ticks_per_cycle: int = 2
    tick_s: float = 0.05
    playbook: str = "0123456789abcdef"
    nodes: dict[int, AgreementNode | None] = field(default_factory=dict)
    views: dict[int, View] = field(default_factory=dict)
    skew_ticks: dict[int, int] = field(default_factory=dict)
    epochs: dict[int, int] = field(default_factory=dict)
    decisions: list[Decision] = field(default_factory=list)
    cast: dict[tuple[int, int], set[str | None]] = field(default_factory=dict)
    """(cycle, robot) -> the votes it really cast in that cycle, over all its epochs."""
    tick_no: int = 0
    net: SimulatedNetwork = field(init=False)
    config: NodeConfig = field(init=False)
    clock: DecisionClock = field(init=False)

    def __post_init__(self) -> None:
        if not 1 <= self.n <= 32:
            raise ConfigError(f"a team of 1 to 32 robots, got {self.n}")
        ids = tuple(range(self.n))
        self.net = SimulatedNetwork(ids, np.random.default_rng(self.seed))
        self.config = NodeConfig(ids, self.spec, self.key, self.playbook, mode=self.mode,
                                 team_seed=self.seed)
        self.clock = DecisionClock(rate_hz=1.0 / (self.ticks_per_cycle * self.tick_s))
        for i in ids:
            self.epochs[i] = 1
            self.nodes[i] = AgreementNode(self.config, i, 1)
            self.views[i] = View()
            self.skew_ticks[i] = 0

    # ------------------------------------------------------------------ faults
    def set_faults(self, faults: NetworkFaults) -> None:
        """Random link faults from now on."""
        self.net.set_faults(faults)

    def partition(self, groups: Iterable[Iterable[int]]) -> None:
        """Split the network."""
        self.net.partition(groups)

    def heal(self) -> None:
        """A perfect network again (crashed robots stay crashed)."""
        self.net.heal()

    def crash(self, robot: int) -> None:
        """The robot stops; its state is lost."""
        self.net.crash(robot)
        self.nodes[robot] = None

    def restart(self, robot: int) -> None:
        """A crashed robot comes back with a fresh node and a higher epoch."""
        if self.nodes[robot] is not None:
            return
        self.epochs[robot] += 1
        self.nodes[robot] = AgreementNode(self.config, robot, self.epochs[robot])
        self.net.restart(robot)

    def set_view(self, robot: int, view: View) -> None:
        """What the robot's world model makes of the playbook from now on."""
        self.views[robot] = view

    def set_skew(self, robot: int, ticks: int) -> None:
        """The robot's clock runs ``ticks`` control ticks ahead of the shared time."""
        self.skew_ticks[robot] = ticks

    def alive(self) -> list[int]:
        """Robots not crashed."""
        return [i for i, nd in self.nodes.items() if nd is not None]

    # ------------------------------------------------------------------ time
    def step(self, ticks: int = 1) -> None:
        """Advance ``ticks`` control ticks."""
        for _ in range(ticks):
            t = self.tick_no * self.tick_s
            self.net.set_time(t)
            for i in range(self.n):
                node = self.nodes[i]
                if node is None:
                    continue
                node.receive(self.net.take(i))
                cyc = self.clock.cycle(t + self.skew_ticks[i] * self.tick_s)
                ended = node.advance(cyc, self.views[i])
                if ended is not None:
                    self.decisions.append(Decision(i, node.epoch, ended))
                if node.cycle is not None:
                    self.cast.setdefault((node.cycle, i), set()).add(node.vote)
                self.net.send(i, node.frame())
            self.tick_no += 1

    def run_cycles(self, cycles: int) -> None:
        """Advance ``cycles`` decision cycles."""
        self.step(cycles * self.ticks_per_cycle)

    # ------------------------------------------------------------------ checks
    def by_cycle(self) -> dict[int, dict[int, str | None]]:
        """Tallied cycle -> robot -> adopted play."""
        out: dict[int, dict[int, str | None]] = {}
        for d in self.decisions:
            out.setdefault(d.cycle, {})[d.robot] = d.adopted
        return out

    def splits(self) -> list[tuple[int, dict[int, str | None]]]:
        """Cycles in which two robots adopted different non-default plays."""
        bad = []
        default = self.spec.default_play
        for cyc, adopted in sorted(self.by_cycle().items()):
            plays = {p for p in adopted.values() if p is not None and p != default}
            if len(plays) > 1:
                bad.append((cyc, adopted))
        return bad

    def unsupported(self) -> list[Decision]:
        """Adoptions not backed by votes really cast for the play by more than half
        of the quorum base (roster size under ``roster``)."""
        bad = []
        for d in self.decisions:
            t = d.tally
            if t.adopted is None:
                continue
            backers = [s for s, v in t.voters if v == t.adopted
                       and t.adopted in self.cast.get((t.cycle, s), set())]
            if 2 * len(backers) <= t.base or (self.mode is QuorumMode.ROSTER and t.base != self.n):
                bad.append(d)
        return bad

    def agreed_since(self, cycle: int) -> int | None:
        """The first cycle at or after ``cycle`` from which on every live robot
        adopted the same play in every cycle that all of them have tallied
        (``None``: not yet)."""
        first = None
        live = set(self.alive())
        for cyc, adopted in sorted(self.by_cycle().items()):
            if cyc < cycle:
                continue
            if not live <= set(adopted):
                continue  # not tallied by every live robot (yet)
            same = len({adopted[r] for r in live}) == 1
            if same and first is None:
                first = cyc
            elif not same:
                first = None
        return first
