"""Small plays with their own tactics, as playbook text over the ``tu`` vocabulary:
for the brute-force tests of the tactic and cross-role checks (``tests/checker/
test_product_brute.py``) and the cross-role benchmark (``bench/bench_checker.py``).

Every generated program compiles. Its tactics use skills whose outcomes the ``msl``
vocabulary declares (``stop`` only succeeds, ``block`` never finishes, ``mark`` only
fails, ``receive_pass`` does both), the events ``e0``, ``e1``, ``e2`` (emitted to
every role, to a role passed as the tactic's ``mate`` argument, or to the role a
``choose_pass_receiver()`` decision returns), and three guards whose liveness is
known without a solver (:data:`GUARDS`).

>>> import random
>>> text = play_source(random.Random(1), roles=2, states=3, events=2)
>>> from stp.lang.loader import compile_text
>>> compile_text(text, "gen.stp").ok
True
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass

from hypothesis import strategies as st

__all__ = ["GUARDS", "SKILLS", "StateSpec", "TacticSpec", "PlaySpec", "render", "play_specs", "bench_spec",
           "play_source", "random_spec"]

SKILLS: dict[str, frozenset[str]] = {
    "stop()": frozenset({"succeeded"}),
    "block()": frozenset(),
    "mark(0)": frozenset({"failed"}),
    "receive_pass()": frozenset({"succeeded", "failed"}),
}
"""Skill calls and the outcomes ``msl`` declares for them (``docs/semantics.md``,
"Skill outcomes")."""

GUARDS: dict[str, tuple[bool, bool]] = {
    "ourBall": (True, True),
    "theirBall": (True, False),
    "ourBall && theirBall": (False, False),
}
"""Guards -> (satisfiable at all, satisfiable while the invariant ``ourBall`` holds)."""


@dataclass(frozen=True, slots=True)
class StateSpec:
    """One state: terminal kind (``None``, ``success``, ``failure``), skill, emits as
    (event, target) with target ``None`` (every role), ``"mate"`` or ``"decide"``,
    and transitions as (trigger text, target state)."""

    name: str
    terminal: str | None
    skill: str | None
    emits: tuple[tuple[str, str | None], ...]
    transitions: tuple[tuple[str, str], ...]


@dataclass(frozen=True, slots=True)
class TacticSpec:
    """A tactic ``name(mate: role)``; its first state is initial."""

    name: str
    states: tuple[StateSpec, ...]


@dataclass(frozen=True, slots=True)
class PlaySpec:
    """A play: per role, its tactic sequence as (tactic, mate role index)."""

    tactics: tuple[TacticSpec, ...]
    roles: tuple[tuple[tuple[str, int], ...], ...]
    robots: tuple[int, int]
    invariant: str
    timeout: int | None


def render(spec: PlaySpec) -> str:
    """The program's text."""
    out = ['import "tu"', ""]
    for t in spec.tactics:
        out.append(f"tactic {t.name}(mate: role) {{")
        out.append(f"  initial {t.states[0].name}")
        for s in t.states:
            head = f"{s.terminal} state {s.name}" if s.terminal else f"state {s.name}"
            body: list[str] = []
            if any(to == "decide" for _e, to in s.emits):
                body.append("    let who = choose_pass_receiver()")
            for e, to in s.emits:
                body.append(f"    emit {e}" if to is None else
                            f"    emit {e}({'mate' if to == 'mate' else 'who'})")
            if s.skill is not None:
                body.append(f"    do {s.skill}")
            body += [f"    {trig} -> {tgt}" for trig, tgt in s.transitions]
            if body:
                out += [f"  {head} {{", *body, "  }"]
            else:
                out.append(f"  {head}")
        out += ["}", ""]
    names = [f"r{i}" for i in range(len(spec.roles))]
    out.append("play Gen {")
    out.append("  pre ourBall")
    out.append(f"  inv {spec.invariant}")
    out.append(f"  robots {spec.robots[0]}..{spec.robots[1]}")
    if spec.timeout is not None:
        out.append(f"  timeout {spec.timeout}")
    for i, seq in enumerate(spec.roles):
        calls = ", ".join(f"{t}({names[m]})" for t, m in seq)
        out.append(f"  role {i} {names[i]} {{ tactics {calls} }}")
    out += ["}", ""]
    return "\n".join(out)


def random_spec(rng: random.Random, roles: int, states: int, events: int,
                tactics: int | None = None) -> PlaySpec:
    """A pseudo-random play (plain ``random``: for benchmarks)."""
    return _build(_RngPick(rng), roles, states, events, tactics)


def play_source(rng: random.Random, roles: int, states: int, events: int) -> str:
    """The text of :func:`random_spec`."""
    return render(random_spec(rng, roles, states, events))


class _RngPick:
    def __init__(self, rng: random.Random) -> None:
        self.rng = rng

    def int(self, lo: int, hi: int) -> int:
        return self.rng.randint(lo, hi)

    def one(self, xs: Sequence[str]) -> str:
        return self.rng.choice(list(xs))


class _DrawPick:
    def __init__(self, draw: st.DrawFn) -> None:
        self.draw = draw

    def int(self, lo: int, hi: int) -> int:
        return self.draw(st.integers(lo, hi))

    def one(self, xs: Sequence[str]) -> str:
        return self.draw(st.sampled_from(list(xs)))


def _build(p: _RngPick | _DrawPick, roles: int, states: int, events: int,
           tactics: int | None) -> PlaySpec:
    evs = [f"e{k}" for k in range(events)]
    n_tac = tactics if tactics is not None else p.int(1, min(3, roles))
    tacs = []
    for ti in range(n_tac):
        names = [f"s{k}" for k in range(states)]
        sts = []
        for k, name in enumerate(names):
            term = None
            if k > 0 and p.int(0, 5) == 0:
                term = p.one(["success", "failure"])
            if term is not None:
                sts.append(StateSpec(name, term, None, (), ()))
                continue
            skill = p.one(list(SKILLS))
            emits: list[tuple[str, str | None]] = []
            if p.int(0, 1) == 0:
                emits.append((p.one(evs), {0: None, 1: "mate", 2: "decide"}[p.int(0, 2)]))
            trs = []
            for _ in range(p.int(0, 3)):
                kind = p.int(0, 7)
                if kind == 0:
                    trig = "on succeeded"
                elif kind == 1:
                    trig = "on failed"
                elif kind in (2, 6):
                    trig = f"on {p.one(evs)}"
                elif kind in (3, 7):
                    trig = f"on {p.one(evs)} to me"
                elif kind == 4:
                    trig = f"after {p.int(1, 3)}"
                else:
                    trig = f"when {p.one(list(GUARDS))}"
                trs.append((trig, p.one(names)))
            sts.append(StateSpec(name, None, skill, tuple(emits), tuple(trs)))
        tacs.append(TacticSpec(f"T{ti}", tuple(sts)))
    seqs = []
    for _ in range(roles):
        seq = tuple((f"T{p.int(0, n_tac - 1)}", p.int(0, roles - 1))
                    for _ in range(p.int(1, 2)))
        seqs.append(seq)
    lo = p.int(1, roles)
    hi = p.int(lo, roles)
    inv = p.one(["ourBall", "n_own_active >= 0"])
    timeout = 20 if p.int(0, 3) == 0 else None
    return PlaySpec(tuple(tacs), tuple(seqs), (lo, hi), inv, timeout)


@st.composite
def play_specs(draw: st.DrawFn, max_roles: int = 3, max_states: int = 4,
               max_events: int = 2) -> PlaySpec:
    """Small generated plays (Hypothesis)."""
    roles = draw(st.integers(1, max_roles))
    states = draw(st.integers(1, max_states))
    events = draw(st.integers(1, max_events))
    return _build(_DrawPick(draw), roles, states, events, None)


def bench_spec(rng: random.Random, roles: int = 5, states: int = 10, events: int = 3,
               density: float = 0.35) -> PlaySpec:
    """A play whose tactics look like the paper's and reach every state: one tactic
    per role, a forward chain ``s0 -> s1 -> ...`` on skill success with a way back on
    failure or timeout; a share ``density`` of the states emits an event (to every
    role, to the next role, or to a decision's role) and as many wait for one, some
    with a timeout as an escape. The last state is a success state. (The paper's
    tactics have about one emit or wait in ten states: ``density`` 0.1.)"""
    evs = [f"e{k}" for k in range(events)]
    tacs = []
    for ti in range(roles):
        sts = []
        for k in range(states - 1):
            nxt = f"s{k + 1}"
            back = f"s{rng.randint(0, k)}"
            emits: tuple[tuple[str, str | None], ...] = ()
            if rng.random() < density:
                emits = ((rng.choice(evs), rng.choice([None, "mate", "decide"])),)
            if k > 0 and rng.random() < density:
                trs = [(f"on {rng.choice(evs)}{rng.choice(['', ' to me'])}", nxt)]
                if rng.random() < 0.5:
                    trs.append((f"after {rng.randint(1, 5)}", back))
                sts.append(StateSpec(f"s{k}", None, "block()", emits, tuple(trs)))
            else:
                trs = [("on succeeded", nxt), ("on failed", back)]
                sts.append(StateSpec(f"s{k}", None, "receive_pass()", emits, tuple(trs)))
        sts.append(StateSpec(f"s{states - 1}", "success", None, (), ()))
        tacs.append(TacticSpec(f"T{ti}", tuple(sts)))
    seqs = tuple(((f"T{i}", (i + 1) % roles),) for i in range(roles))
    return PlaySpec(tuple(tacs), seqs, (1, roles), "ourBall", None)
