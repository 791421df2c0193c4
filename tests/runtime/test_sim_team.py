"""Agents drive the simulator: the paper's attack from zone 1 with the Section 5
playbook, four agents over a SimulatedNetwork against the scripted defenders."""

from __future__ import annotations

from stp.lang.loader import compile_file
from stp.runtime.agent import AgentConfig
from stp.runtime.sim_team import AgentTeam
from stp.sim.env import SimEnv
from stp.sim.scenarios import Attack

COMP = compile_file("playbooks/paper/section5.stp")


def _attack(seed: int) -> AgentTeam:
    res = COMP.resolved
    team = AgentTeam(res, res.playbook("section5"), AgentConfig(key=b"attack team key"),
                     program=COMP.program)
    env = SimEnv(Attack(zone=1), own_policy=team)
    env.reset(seed=seed)
    for _ in range(int(12.0 / env.dt_s)):
        if env.step().terminated:
            break
    return team


def test_attacks_from_zone_1_agree_and_pass() -> None:
    passed = 0
    for seed in (1, 2, 3, 4):
        team = _attack(seed)
        plays = [{a.play for a in tick.values()} for tick in team.log]
        assert any(p == {"AttackWithThree"} for p in plays), f"seed {seed}: play 1 adopted"
        # no tick in which two robots run different non-default plays
        assert all(len(p - {None, "MSLDefault"}) <= 1 for p in plays)
        for tick in team.log:  # everyone running the play runs the same assignment
            runs = [a for a in tick.values() if a.play == "AttackWithThree" and a.assignment]
            assert len({a.assignment for a in runs}) <= 1
            roles = [a.role for a in runs]
            assert len(roles) == len(set(roles))
        states = {(a.tactic, a.state) for tick in team.log for a in tick.values()
                  if a.play == "AttackWithThree"}
        passed += ("AttackerMain", "give_pass") in states and ("AttackerAssist", "receive") in states
    # observed in 3 of these 4 seeds (seed 3: the play starts mid-pass of the default
    # play and the ball is lost); a broken pass path would give 0
    assert passed >= 1


def test_recording_holds_each_robots_play_vote_role_and_state(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from stp.sim.recording import load_recording
    from stp.sim.runner import run_simulation

    res = COMP.resolved
    team = AgentTeam(res, res.playbook("section5"), AgentConfig(key=b"attack team key"),
                     program=COMP.program)
    path = tmp_path / "attack.rec"
    run_simulation(SimEnv(Attack(zone=1), own_policy=team), seed=1, duration_s=3.0,
                   record_path=path)
    rec = load_recording(path)
    anns = [f.annotations for f in rec.frames if f.annotations]
    assert anns
    seen = {(a.get("play"), a.get("role"), a.get("state")) for frame in anns for a in frame.values()}
    assert any(p == "AttackWithThree" and r == "AttackerMain" and s for p, r, s in seen)
    last = anns[-1]
    assert set(last) == {1, 2, 3, 4}
    assert {"play", "vote", "role", "tactic", "state", "pred:applicable:AttackWithThree"} <= set(
        last[1])
