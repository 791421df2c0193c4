"""Re-running single attacks: HTML replays and PNGs (``stp experiment replay``), and
the Fig. 4 picture (the same start with and without STP).

A re-run uses the attack's own seed and the stored configuration, so it is the
stored run (the simulation is deterministic for a seed).
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from stp.errors import ConfigError
from stp.experiments.config import AttackConfig, attack_seed
from stp.experiments.runner import AttackResult, build_env

__all__ = ["record_attack", "write_replay", "write_fig4", "write_sample_replays",
           "FIG4_TIME_S"]

FIG4_TIME_S = 2.5
"""The moment Fig. 4 shows: the AttackerMain going for the ball while the others
position (the paper's Fig. 4b is "before the attackers are in ball possession")."""


def record_attack(cfg: AttackConfig, zone: int, attack: int, arm: str, *,
                  record_path: Path | None = None, snapshot_time_s: float | None = None
                  ) -> Any:
    """Re-run one attack with frames kept; returns the simulator's ``RunResult``."""
    from stp.sim.runner import run_simulation

    env, _team = build_env(cfg, zone, arm)  # the team's annotations hook labels frames
    return run_simulation(env, seed=attack_seed(cfg.seed, zone, attack),
                          record_path=record_path, keep_frames=True, sample_every=4,
                          snapshot_time_s=snapshot_time_s,
                          meta={"arm": arm, "zone": zone, "attack": attack})


def write_replay(cfg: AttackConfig, out_dir: Path, zone: int, attack: int, arm: str) -> list[Path]:
    """``replay-z{zone}-a{attack}-{arm}.html`` and ``.png`` in ``out_dir``."""
    from stp.sim.recording import load_recording
    from stp.sim.render import render_recording_png
    from stp.sim.replay_html import write_replay_html

    if zone not in cfg.zones:
        raise ConfigError(f"zone {zone} is not in this experiment (zones {list(cfg.zones)})")
    if not 0 <= attack < 10_000_000:
        raise ConfigError(f"no attack number {attack}")
    stem = f"replay-z{zone}-a{attack}-{arm}"
    out_dir.mkdir(parents=True, exist_ok=True)
    rec_path = out_dir / f"{stem}.jsonl"
    record_attack(cfg, zone, attack, arm, record_path=rec_path)
    rec = load_recording(rec_path)
    html = write_replay_html(rec, out_dir / f"{stem}.html")
    png = render_recording_png(rec, out_dir / f"{stem}.png")
    rec_path.unlink()
    return [html, png]


def write_fig4(cfg: AttackConfig, out_dir: Path, attack: int = 0) -> Path:
    """``fig4.png``: attack ``attack`` of the first zone at :data:`FIG4_TIME_S`, with
    STP (left) and without (right), drawn with the simulator's renderer."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.image import imread

    from stp.experiments.outputs import figure_context, save_figure
    from stp.sim.field import MSL_22x14
    from stp.sim.render import render_frame_png
    from stp.sim.scenarios import attack_zone

    zone = cfg.zones[0]
    with tempfile.TemporaryDirectory() as tmp:
        pngs = []
        for arm, name in (("stp", "with STP"), ("default", "without STP")):
            res = record_attack(cfg, zone, attack, arm, snapshot_time_s=FIG4_TIME_S)
            frame = res.snapshot
            p = Path(tmp) / f"{arm}.png"
            render_frame_png(frame, p, field=MSL_22x14.to_dict(),
                             zones={f"ball zone {zone}": attack_zone(zone)},
                             title=f"zone {zone}, attack {attack}, {name}, "
                                   f"t = {frame.t_s:.1f} s", size_px=(900, 600))
            pngs.append(p)
        with figure_context():
            fig = Figure(figsize=(18, 6), dpi=100)
            FigureCanvasAgg(fig)
            for i, p in enumerate(pngs):
                ax = fig.add_axes((i * 0.5, 0.0, 0.5, 1.0))
                ax.imshow(imread(str(p)))
                ax.set_axis_off()
            return save_figure(fig, out_dir / "fig4.png")


def write_sample_replays(cfg: AttackConfig, out_dir: Path, results: Sequence[AttackResult],
                         per_arm: int = 2) -> list[Path]:
    """HTML replays (and PNGs) of the first ``per_arm`` attacks of the first zone,
    both arms, in ``out_dir/replays``."""
    zone = cfg.zones[0]
    out = []
    for n in range(min(per_arm, cfg.attacks)):
        for arm in ("stp", "default"):
            out += write_replay(cfg, out_dir / "replays", zone, n, arm)
    return out
