"""Glue: agents as a team policy of the simulator.

:class:`AgentTeam` implements the simulator's ``TeamPolicy`` protocol
(:mod:`stp.sim.policy`): at reset it makes one :class:`~stp.sim.robot_impl.SimRobot`
and one :class:`~stp.runtime.agent.Agent` per robot of the team, all on one
:class:`~stp.runtime.network.SimulatedNetwork` seeded from the run's network
stream (:func:`~stp.runtime.network.network_rng` of the run's seed); at each
control tick every agent observes its own world model, ticks on simulation time
(the ``sim`` clock) and returns its robot's command. A scenario whose start state
says the hold timers have run out (``env.scenario.start.hold_timers``, set-up
files) primes the agents' timers at the first tick (:meth:`Agent.prime_holds`), and
one that says the team is running a play (``start.running``) starts every agent in
it (:meth:`Agent.prime_play`). The simulator imports none of
this: the runtime drives it through its public policy interface.
"""

from __future__ import annotations

from typing import Any

from stp.lang.ir import resolved as r
from stp.lang.ir.program import Program
from stp.lang.ir.resolve import Resolved
from stp.robot import Command
from stp.runtime.adaptation import PlayWeights
from stp.runtime.agent import Agent, AgentConfig, Annotation, decision_params
from stp.runtime.network import NetworkFaults, SimulatedNetwork, network_rng
from stp.sim.recording import Scalar

__all__ = ["AgentTeam", "annotation_fields"]


class AgentTeam:
    """A team policy running one agent per robot."""

    def __init__(self, res: Resolved, playbook: r.Playbook, config: AgentConfig, *,
                 program: Program | None = None, faults: NetworkFaults | None = None,
                 weights: PlayWeights | None = None) -> None:
        self.res = res
        self.playbook = playbook
        self.config = config
        self.program = program
        self.faults = faults or NetworkFaults()
        self.agents: dict[int, Agent] = {}
        self.robots: dict[int, Any] = {}
        self.network: SimulatedNetwork | None = None
        self.log: list[dict[int, Annotation]] = []
        """Per control tick, each robot's annotation."""
        self.initial_weights = weights
        """The play weights every agent starts from (``None``: the playbook's)."""
        self._holds: Any = None
        """A set-up's ``hold_timers`` (``env.scenario.start``), applied at the first tick."""
        self._running: str | None = None
        """A set-up's ``running`` play (``env.scenario.start``), primed at the first tick."""

    def reset(self, env: Any, team: Any, rng: Any) -> None:
        """Make the robots, the network and the agents for a new run."""
        from stp.sim.robot_impl import SimRobot, skill_config_for  # the runtime may use the sim

        ids = tuple(env.robot_ids(team))
        cfg = skill_config_for(env)
        self.robots = {i: SimRobot(i, cfg) for i in ids}
        seed = env.seed if env.seed is not None else 0
        self.network = SimulatedNetwork(ids, network_rng(seed), self.faults)
        dp = decision_params(self.program) if self.program is not None else None
        self.agents = {i: Agent(self.res, self.playbook, self.robots[i], self.network.endpoint(i),
                                self.config, roster=ids, decision_params=dp,
                                weights=self.initial_weights) for i in ids}
        self.log = []
        start = getattr(env.scenario, "start", None)
        self._holds = getattr(start, "hold_timers", None)
        self._running = getattr(start, "running", None)

    @property
    def weights(self) -> PlayWeights | None:
        """The team's play weights now: the agents' common weights, or ``None`` when
        they differ (robots that recorded different play outcomes) or before reset."""
        ws = {a.weights for a in self.agents.values()}
        return ws.pop() if len(ws) == 1 else None

    def act(self, env: Any, team: Any) -> dict[int, Command]:
        """One control tick of every agent."""
        assert self.network is not None, "reset() first"
        t = float(env.t_s)
        self.network.set_time(t)
        out: dict[int, Command] = {}
        anns: dict[int, Annotation] = {}
        prime, self._holds = self._holds, None
        running, self._running = self._running, None
        for i, agent in self.agents.items():
            robot = self.robots[i]
            robot.observe(env.observe(i, team))
            if prime is not None and prime != "start":
                agent.prime_holds(t, None if prime == "run_out" else _named(prime))
            if running is not None:
                agent.prime_play(running, t)
            anns[i] = agent.tick(t)
            out[i] = robot.command
        self.log.append(anns)
        return out

    def annotations(self, env: Any, team: Any) -> dict[int, dict[str, Scalar]]:
        """The last control tick's annotations for recordings (the runner's hook):
        ``play``, ``vote``, ``vote_reason``, ``role`` (the role type, or the role's
        name), ``role_index``, ``tactic``, ``state``, ``skill``, ``cycle``,
        ``stale``, and the play predicates' values as ``pred:<name>``."""
        if not self.log:
            return {}
        return {i: annotation_fields(self.res, a, self.robots[i].skill)
                for i, a in self.log[-1].items()}


def annotation_fields(res: Resolved, a: Annotation, skill: str | None) -> dict[str, Scalar]:
    """One robot's annotation as recording fields (see :meth:`AgentTeam.annotations`)."""
    ann: dict[str, Scalar] = {"play": a.play, "vote": a.vote, "vote_reason": a.reason,
                              "cycle": a.cycle, "stale": a.stale, "tactic": a.tactic,
                              "state": a.state, "skill": skill}
    if a.role is not None and a.play is not None and a.play in res.plays:
        role = res.plays[a.play].roles[a.role]
        ann["role"] = role.role_type or role.name
        ann["role_index"] = a.role
    for name, value in a.predicates:
        ann[f"pred:{name}"] = value
    return ann


def _named(timers: Any) -> Any:
    """The predicate names a set-up's per-name ``hold_timers`` says have run out."""
    chosen = frozenset(n for n, v in dict(timers).items() if v == "run_out")
    return chosen.__contains__
