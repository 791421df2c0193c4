"""Hypothesis strategies for network fault schedules, and a ready-made
``RuleBasedStateMachine`` over :class:`~stp.runtime.harness.ConsensusHarness`.

A team checks its own playbook's agreement like this (the test suite runs this
example, ``tests/runtime/test_testing_example.py``)::

    from stp.runtime.agreement import QuorumMode
    from stp.runtime.selection import PlayOption, SelectionSpec
    from stp.testing import agreement_machine

    spec = SelectionSpec((PlayOption("AttackWithThree"), PlayOption("AttackZone2")))
    TestMyPlaybook = agreement_machine(spec, QuorumMode.ROSTER).TestCase

The machine generates world-model noise (each robot's view of which plays are
applicable and whose invariants hold, stale world models), message loss, delay,
duplication, reordering, partitions, crashes and restarts and clock skew, and
checks after every step that no two robots adopted different non-default plays in
one cycle and that every adoption was backed by a majority of real votes; its
``converge`` rule heals everything, gives all robots one view and checks that
they agree within :data:`CONVERGENCE_CYCLES` cycles.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from hypothesis import strategies as st
from hypothesis import target
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, rule

from stp.runtime.agreement import QuorumMode
from stp.runtime.harness import ConsensusHarness
from stp.runtime.network import NetworkFaults
from stp.runtime.selection import SelectionSpec, View

__all__ = [
    "CONVERGENCE_CYCLES", "network_faults", "partitions", "views", "FaultStep", "fault_schedules",
    "run_schedule", "agreement_machine", "SplitFound",
]

CONVERGENCE_CYCLES = 3
"""After the network heals, clocks are within one cycle and every robot has the
same view, all robots adopt the same play within this many decision cycles:
one cycle whose votes were all cast after the heal, one in which robots still
keeping an old play that lost its quorum reselect, and one of margin for a robot
whose skewed clock tallies a cycle after the others."""


def network_faults(max_delay_s: float = 0.3) -> st.SearchStrategy[NetworkFaults]:
    """Random link faults: loss, duplication, a delay range, reordering."""
    delay = st.tuples(st.floats(0, max_delay_s), st.floats(0, max_delay_s)).map(
        lambda t: (min(t), max(t)))
    return st.builds(NetworkFaults, loss=st.sampled_from([0.0, 0.1, 0.3, 0.6, 0.9, 1.0]),
                     duplicate=st.sampled_from([0.0, 0.2, 0.5]), delay_s=delay,
                     reorder=st.sampled_from([0.0, 0.3]),
                     reorder_extra_s=st.floats(0, max_delay_s))


def partitions(n: int) -> st.SearchStrategy[list[list[int]]]:
    """A split of robots ``0..n-1`` into up to three groups."""
    return st.lists(st.integers(0, 2), min_size=n, max_size=n).map(
        lambda g: [[r for r in range(n) if g[r] == k] for k in range(3)])


def views(plays: Sequence[str]) -> st.SearchStrategy[View]:
    """One robot's possibly wrong view: applicable plays, invariants, stale flag."""
    if plays:
        # non-empty sets most of the time: an empty view votes for nothing, the
        # simplest value, which Hypothesis would otherwise draw far too often
        one = st.frozensets(st.sampled_from(list(plays)), min_size=1)
        sub = st.one_of(one, one, one, st.just(frozenset[str]()))
    else:
        sub = st.just(frozenset[str]())
    return st.builds(View, applicable=sub, invariant=sub, ended=st.just(frozenset[str]()),
                     stale=st.sampled_from([False, False, False, True]))


@dataclass(frozen=True, slots=True)
class FaultStep:
    """One step of a schedule: ``kind`` is ``tick``, ``faults``, ``partition``,
    ``heal``, ``crash``, ``restart``, ``skew`` or ``view``."""

    kind: str
    robot: int = 0
    value: object = None


def fault_schedules(n: int, plays: Sequence[str], max_steps: int = 40,
                    ) -> st.SearchStrategy[tuple[FaultStep, ...]]:
    """Schedules of faults, clock skews and view changes for ``n`` robots."""
    robot = st.integers(0, n - 1)
    step = st.one_of(
        st.builds(FaultStep, st.just("tick"), st.just(0), st.integers(1, 4)),
        st.builds(FaultStep, st.just("faults"), st.just(0), network_faults()),
        st.builds(FaultStep, st.just("partition"), st.just(0), partitions(n)),
        st.just(FaultStep("heal")),
        st.builds(FaultStep, st.just("crash"), robot),
        st.builds(FaultStep, st.just("restart"), robot),
        st.builds(FaultStep, st.just("skew"), robot, st.integers(0, 3)),
        st.builds(FaultStep, st.just("view"), robot, views(plays)),
    )
    return st.lists(step, max_size=max_steps).map(tuple)


def run_schedule(h: ConsensusHarness, schedule: Sequence[FaultStep]) -> None:
    """Apply ``schedule`` to the harness ``h``."""
    for s in schedule:
        if s.kind == "tick":
            h.step(int(s.value))  # type: ignore[call-overload]
        elif s.kind == "faults":
            h.set_faults(s.value)  # type: ignore[arg-type]
        elif s.kind == "partition":
            h.partition(s.value)  # type: ignore[arg-type]
        elif s.kind == "heal":
            h.heal()
        elif s.kind == "crash":
            h.crash(s.robot)
        elif s.kind == "restart":
            h.restart(s.robot)
        elif s.kind == "skew":
            h.set_skew(s.robot, int(s.value))  # type: ignore[call-overload]
        elif s.kind == "view":
            h.set_view(s.robot, s.value)  # type: ignore[arg-type]
        else:
            raise ValueError(f"unknown schedule step {s.kind!r}")


class SplitFound(AssertionError):
    """Two robots adopted different non-default plays in one cycle."""


def agreement_machine(spec: SelectionSpec, mode: QuorumMode, sizes: tuple[int, int] = (3, 5),
                      ) -> type[RuleBasedStateMachine]:
    """A state machine class checking agreement for ``spec`` under ``mode`` with
    teams of ``sizes[0]`` to ``sizes[1]`` robots."""
    plays = [p.name for p in spec.plays]

    class AgreementMachine(RuleBasedStateMachine):
        """Generated faults against the runtime's agreement."""

        h: ConsensusHarness

        @initialize(n=st.integers(*sizes), seed=st.integers(0, 2**32 - 1),
                    first=st.lists(views(plays), min_size=sizes[1], max_size=sizes[1]))
        def start(self, n: int, seed: int, first: list[View]) -> None:
            self.h = ConsensusHarness(n, mode, spec, seed=seed)
            for r in range(n):  # every robot starts with its own (noisy) view
                self.h.set_view(r, first[r])

        @rule(ticks=st.integers(1, 4))
        def tick(self, ticks: int) -> None:
            self.h.step(ticks)

        @rule(faults=network_faults())
        def set_faults(self, faults: NetworkFaults) -> None:
            self.h.set_faults(faults)

        @rule(data=st.data())
        def partition(self, data: st.DataObject) -> None:
            self.h.partition(data.draw(partitions(self.h.n)))

        @rule()
        def heal(self) -> None:
            self.h.heal()

        @rule(data=st.data())
        def crash(self, data: st.DataObject) -> None:
            self.h.crash(data.draw(st.integers(0, self.h.n - 1)))

        @rule(data=st.data())
        def restart(self, data: st.DataObject) -> None:
            self.h.restart(data.draw(st.integers(0, self.h.n - 1)))

        @rule(data=st.data(), ticks=st.integers(0, 3))
        def skew(self, data: st.DataObject, ticks: int) -> None:
            self.h.set_skew(data.draw(st.integers(0, self.h.n - 1)), ticks)

        @rule(data=st.data(), view=views(plays))
        def noise(self, data: st.DataObject, view: View) -> None:
            self.h.set_view(data.draw(st.integers(0, self.h.n - 1)), view)

        @rule(data=st.data(), view=views(plays))
        def shared_noise(self, data: st.DataObject, view: View) -> None:
            # correlated error: robots that see the field from the same side share it
            group = data.draw(st.sets(st.integers(0, self.h.n - 1), min_size=1))
            for r in group:
                self.h.set_view(r, view)

        @rule(view=views(plays).filter(lambda v: not v.stale))
        def converge(self, view: View) -> None:
            h = self.h
            h.heal()
            for r in range(h.n):
                h.restart(r)
                h.set_skew(r, min(h.skew_ticks[r], h.ticks_per_cycle - 1))
                h.set_view(r, view)
            now = h.clock.cycle(h.tick_no * h.tick_s)
            start = max([now] + [nd.cycle for nd in h.nodes.values()
                                 if nd is not None and nd.cycle is not None]) + 1
            h.run_cycles(CONVERGENCE_CYCLES + 2)
            since = h.agreed_since(start)
            assert since is not None and since <= start + CONVERGENCE_CYCLES, (
                f"no agreement within {CONVERGENCE_CYCLES} cycles after healing at cycle "
                f"{start}: {dict(sorted(h.by_cycle().items())[-CONVERGENCE_CYCLES - 2:])}")

        def teardown(self) -> None:
            # guide the search towards disagreement: how many different plays (and
            # how many adopters) one cycle saw
            if hasattr(self, "h"):
                spread = max((len({p for p in a.values() if p is not None}) + 0.1 * sum(
                    p is not None for p in a.values()) for a in self.h.by_cycle().values()),
                    default=0.0)
                target(float(spread), label="plays adopted in one cycle")

        @invariant()
        def no_split(self) -> None:
            if not hasattr(self, "h"):
                return
            s = self.h.splits()
            if s:
                cyc, adopted = s[0]
                raise SplitFound(f"cycle {cyc}: robots adopted {adopted}")

        @invariant()
        def adopters_saw_a_majority(self) -> None:
            if hasattr(self, "h"):
                bad = self.h.unsupported()
                assert not bad, f"adopted without a majority of real votes: {bad[0]}"

    AgreementMachine.__name__ = f"AgreementMachine_{mode.value}"
    return AgreementMachine
