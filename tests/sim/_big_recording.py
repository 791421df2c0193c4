"""Write a long, valid recording quickly (for the bounded-memory tests of the
streaming loader): a real header from :func:`header_to_json`, then ``n`` frames
of 4 of ours and 2 opponents with positions that change every frame (so the gzip
stream does not shrink to nothing), a few events, and the end line.

Run as a script to make a file of a given size for a manual check:
``python -m tests.sim._big_recording big.rec 1000`` (about 1000 MB).
"""

from __future__ import annotations

import gzip
import json
import math
import sys
from pathlib import Path

from stp.sim.recording import header_to_json
from tests.sim._recording_fixtures import make_header

__all__ = ["write_big_recording"]


def _robot(rid: int, i: int, k: float) -> str:
    x = 5 * math.sin(i * 0.0013 * k + rid)
    y = 8 * math.cos(i * 0.0007 * k + rid)
    return (f"[{rid},{x:.6f},{y:.6f},{(i * 0.01 * k) % 6.283:.6f},{x * 0.1:.6f},{y * 0.1:.6f},"
            f"{0.3 * k:.4f},true,false]")


def write_big_recording(path: Path, n_frames: int | None = None, *,
                        target_bytes: int | None = None) -> int:
    """Write ``n_frames`` frames (or as many as make the file about ``target_bytes``
    long) at 0.02 s apart; returns the number of frames written."""
    header = make_header(sample_every=2)
    own, theirs = header.own_ids, header.opponent_ids
    n = 0
    events = 0
    with gzip.GzipFile(filename="", mode="wb", fileobj=open(path, "wb"),  # noqa: SIM115
                       compresslevel=1, mtime=0) as gz:
        gz.write((json.dumps(header_to_json(header), separators=(",", ":")) + "\n").encode())
        chunk: list[str] = []
        while True:
            if n_frames is not None and n >= n_frames:
                break
            if target_bytes is not None and n % 20_000 == 0 and gz.fileobj is not None \
                    and gz.fileobj.tell() >= target_bytes:  # type: ignore[attr-defined]
                break
            t = n * 0.02
            bx, by = 6 * math.sin(n * 0.001), 9 * math.cos(n * 0.0011)
            robots_o = ",".join(_robot(r, n, 1.0 + r * 0.1) for r in own)
            robots_t = ",".join(_robot(r, n, 0.7 + r * 0.05) for r in theirs)
            chunk.append(f'{{"type":"frame","t":{t:.2f},"ball":[{bx:.6f},{by:.6f},0.5,-0.25],'
                         f'"ours":[{robots_o}],"theirs":[{robots_t}],"possession":"ours",'
                         f'"game":"running"}}')
            n += 1
            if n % 1000 == 0:
                chunk.append(f'{{"type":"event","t":{t:.2f},"kind":"pass","team":"ours",'
                             f'"robots":[2,3],"data":{{}}}}')
                events += 1
            if len(chunk) >= 2000:
                gz.write(("\n".join(chunk) + "\n").encode())
                chunk.clear()
        chunk.append(json.dumps({"type": "end", "frames": n, "events": events,
                                 "outcome": "possession", "outcome_t": 12.5}))
        gz.write(("\n".join(chunk) + "\n").encode())
    return n


if __name__ == "__main__":  # pragma: no cover - a manual tool
    out, megabytes = Path(sys.argv[1]), float(sys.argv[2])
    frames = write_big_recording(out, target_bytes=int(megabytes * 1e6))
    print(f"{out}: {frames} frames, {out.stat().st_size / 1e6:.0f} MB")
