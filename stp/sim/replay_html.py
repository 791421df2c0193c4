"""A self-contained HTML replay of a recording.

:func:`write_replay_html` writes ONE file: the page template
(``stp/sim/replay.html``) with the player script (``stp/sim/replay.js``) and
the recording's data (JSON) inlined. The page loads nothing over the network:
its Content-Security-Policy forbids every fetch, and it has no external fonts,
images or scripts. It plays the run on a ``<canvas>`` with play/pause, a time
slider and a speed selector, and shows the annotations of the selected robot
(click a robot or pick it in the select box) and the referee's events.

Positions are rounded to millimetres and headings to milliradians in the page
(a replay needs no more), and annotations are stored only when they change.
URL hash options: ``#autoplay``, ``speed=N``, ``loop``, ``robot=o3``, ``t=SECONDS``,
``probe`` (show the line of counters a headless browser test reads; hidden otherwise).
"""

from __future__ import annotations

import html
import json
import os
import re
from importlib import resources
from pathlib import Path
from typing import Any

from stp.errors import RecordingError
from stp.geometry import Polygon, Zone
from stp.sim._outputs import write_error
from stp.sim.recording import Recording
from stp.world import GameState, Possession

__all__ = ["replay_data", "render_replay_html", "write_replay_html"]

_POSS = [p.value for p in Possession]
_GAME = [g.value for g in GameState]


def _package_text(name: str) -> str:
    return resources.files("stp.sim").joinpath(name).read_text(encoding="utf-8")


def _r(v: float, nd: int = 3) -> float | int:
    x = round(float(v), nd)
    return int(x) if x == int(x) else x


def _zone(z: Zone) -> dict[str, Any]:
    if isinstance(z, Polygon):
        return {"polygon": [[_r(x), _r(y)] for x, y in z.vertices]}
    return {"disc": {"center": [_r(z.center[0]), _r(z.center[1])], "radius": _r(z.radius)}}


def replay_data(recording: Recording) -> dict[str, Any]:
    """The JSON object the page embeds: header, compact frames
    (``[t, ball x, ball y, possession index, game index, then x, y, heading, flags
    per robot, ours first]``; flags bit 0 active, bit 1 holds the ball), the
    annotation changes ``[frame index, "o<id>"|"t<id>", {...}]`` and the events."""
    if not recording.frames:
        raise RecordingError(f"{recording.source}: the recording has no frames to replay")
    h = recording.header
    frames: list[list[float | int]] = []
    anns: list[list[Any]] = []
    last: dict[str, Any] = {}
    poss_idx = {p: i for i, p in enumerate(Possession)}
    game_idx = {g: i for i, g in enumerate(GameState)}
    for i, f in enumerate(recording.frames):
        s = f.state
        row: list[float | int] = [_r(s.t_s, 4), _r(s.ball.pos[0]), _r(s.ball.pos[1]),
                                  poss_idx[s.possession], game_idx[s.game]]
        for r in (*s.own, *s.opponents):
            row += [_r(r.pos[0]), _r(r.pos[1]), _r(r.heading), int(r.active) | (int(r.has_ball) << 1)]
        frames.append(row)
        for prefix, team_ann in (("o", f.annotations), ("t", f.opponent_annotations)):
            for rid, kv in team_ann.items():
                key = f"{prefix}{rid}"
                d = dict(kv)
                if last.get(key) != d:
                    anns.append([i, key, d])
                    last[key] = d
        # a robot whose annotations vanish gets an empty mapping
        for key in list(last):
            team_ann = f.annotations if key[0] == "o" else f.opponent_annotations
            if int(key[1:]) not in team_ann and last[key] != {}:
                anns.append([i, key, {}])
                last[key] = {}
    return {
        "header": {
            "scenario": h.scenario,
            "seed": h.seed,
            "dt_s": h.dt_s,
            "sample_every": h.sample_every,
            "field": dict(h.field),
            "zones": {name: _zone(z) for name, z in h.zones.items()},
            "own_ids": list(h.own_ids),
            "opponent_ids": list(h.opponent_ids),
            "meta": dict(h.meta),
        },
        "possession_names": _POSS,
        "game_names": _GAME,
        "frames": frames,
        "annotations": anns,
        "events": [
            {"t": _r(e.t_s, 4), "kind": e.kind, "team": e.team, "robots": list(e.robots),
             "data": dict(e.data)}
            for e in recording.events
        ],
        "complete": recording.complete,
        "outcome": (None if not recording.outcome_known or recording.outcome is None else
                    {"name": recording.outcome, "t": _r(recording.outcome_time_s or 0.0, 4)}),
        "outcome_known": recording.outcome_known,
    }


def render_replay_html(recording: Recording) -> str:
    """The replay page as a string."""
    template = _package_text("replay.html")
    script = _package_text("replay.js")
    if "</script" in script.lower():
        raise RecordingError("replay.js must not contain a closing script tag")
    data = json.dumps(replay_data(recording), separators=(",", ":"), allow_nan=False)
    # inside <script type="application/json"> only "</script" could end the block early;
    # escaping every "<" (and the JS line separators) keeps the JSON intact and inert
    data = data.replace("<", "\\u003c").replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")
    h = recording.header
    title = f"stp replay: {h.scenario}" + ("" if h.seed is None else f", seed {h.seed}")
    parts = {"TITLE": html.escape(title), "SCRIPT": script, "DATA": data}
    # one pass, so that nothing substituted is itself substituted again
    return re.sub(r"__STP_(TITLE|SCRIPT|DATA)__", lambda m: parts[m.group(1)], template)


def write_replay_html(recording: Recording, out_path: str | os.PathLike[str]) -> Path:
    """Write the self-contained replay page for ``recording`` to ``out_path``."""
    out = Path(out_path)
    text = render_replay_html(recording)
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise write_error(out, "replay page", exc) from None
    return out
