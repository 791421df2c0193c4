"""The run loop behind `stp sim`: durations, outcomes, sampling, annotations."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest

from stp.errors import ConfigError
from stp.robot import Command
from stp.sim.env import SimEnv
from stp.sim.recording import Annotations, Scalar, load_recording
from stp.sim.runner import recorded_event, run_simulation
from stp.sim.scenarios import Attack


class _Annotated:
    """Stands still and annotates every robot (like the runtime will)."""

    def reset(self, env: Any, team: Any, rng: Any) -> None:
        self.ticks = 0

    def act(self, env: Any, team: Any) -> Mapping[int, Command]:
        self.ticks += 1
        return {rid: Command() for rid in env.robot_ids(team)}

    def annotations(self, env: Any, team: Any) -> Mapping[int, Mapping[str, Scalar]]:
        return {rid: {"role": "AttackerMain" if rid == 2 else "Defender", "tick": self.ticks}
                for rid in env.robot_ids(team)}


def test_duration_sampling_and_policy_annotations(tmp_path: Path) -> None:
    env = SimEnv(Attack(zone=2), own_policy=_Annotated())
    res = run_simulation(env, seed=3, duration_s=1.0, record_path=tmp_path / "a.rec",
                         sample_every=10, keep_frames=True)
    assert res.steps == 100 and res.sim_time_s == pytest.approx(1.0)
    assert res.frames_recorded == 11 and len(res.frames) == 11
    rec = load_recording(tmp_path / "a.rec")
    assert rec.frames == tuple(res.frames)
    assert [round(f.t_s, 6) for f in rec.frames] == [round(0.1 * i, 6) for i in range(11)]
    assert rec.frames[5].annotations[2]["role"] == "AttackerMain"
    ticks = [int(f.annotations[1]["tick"] or 0) for f in rec.frames]
    assert ticks == sorted(ticks) and ticks[-1] > ticks[0]
    assert rec.frames[0].opponent_annotations == {}  # the defenders do not annotate
    assert rec.header.scenario == "attack-zone2" and rec.header.sample_every == 10
    assert res.snapshot is rec.frames[-1] or res.snapshot == rec.frames[-1]


def test_explicit_annotate_and_snapshot_time() -> None:
    def annotate(env: SimEnv) -> tuple[Annotations, Annotations]:
        return {1: {"t": env.t_s}}, {}

    res = run_simulation(SimEnv(Attack()), seed=1, duration_s=0.5, sample_every=7,
                         keep_frames=True, snapshot_time_s=0.33, annotate=annotate)
    assert res.snapshot is not None and res.snapshot.t_s == pytest.approx(0.33)
    assert res.snapshot.annotations[1]["t"] == pytest.approx(0.33)
    assert res.frames[-1].t_s == pytest.approx(0.5)  # the last step is always kept


def test_without_duration_stops_at_outcome_or_cap() -> None:
    res = run_simulation(SimEnv(Attack()), seed=1, cap_s=30.0)
    if res.outcome is not None:
        assert res.stop_reason == "outcome"
        assert res.sim_time_s == pytest.approx(res.outcome_time_s)
        assert res.snapshot is not None and res.snapshot.t_s == pytest.approx(res.outcome_time_s)
    else:
        assert res.stop_reason in ("cap", "time limit") and res.sim_time_s == pytest.approx(30.0)


def test_with_duration_runs_past_the_outcome() -> None:
    short = run_simulation(SimEnv(Attack()), seed=1, cap_s=30.0)
    if short.outcome is None:
        pytest.skip("seed 1 reached no outcome within 30 s")
    long = run_simulation(SimEnv(Attack()), seed=1, duration_s=short.sim_time_s + 2.0)
    assert long.outcome == short.outcome and long.outcome_time_s == short.outcome_time_s
    assert long.sim_time_s == pytest.approx(short.sim_time_s + 2.0)
    assert long.snapshot is not None and long.snapshot.t_s == pytest.approx(short.sim_time_s)


def test_bad_arguments() -> None:
    with pytest.raises(ConfigError):
        run_simulation(SimEnv(Attack()), seed=1, duration_s=0.0)
    with pytest.raises(ConfigError):
        run_simulation(SimEnv(Attack()), seed=1, duration_s=1.0, sample_every=0)


def test_recorded_event_from_referee_event() -> None:
    from stp.sim.referee import Event, EventKind

    ev = recorded_event(Event(1.5, EventKind.PASS, "ours", (2, 3), {"speed_mps": 4.0}))
    assert (ev.t_s, ev.kind, ev.team, ev.robots, dict(ev.data)) == (
        1.5, "pass", "ours", (2, 3), {"speed_mps": 4.0})
