"""Run the replay page in real headless Chromium (Debian's ``chromium`` package)."""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from pathlib import Path

__all__ = ["chromium_path", "CHROMIUM_FLAGS", "dump_dom", "probe_values"]

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--disable-extensions",
    "--disable-default-apps",
    "--disable-dev-shm-usage",  # containers often have a tiny /dev/shm
)


def chromium_path() -> str | None:
    """The chromium binary, if installed."""
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return "/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None


def dump_dom(page: Path, fragment: str = "", *, budget_ms: int = 3000, timeout_s: float = 90) -> str:
    """Load ``page`` (a file:// URL with ``#fragment``) for ``budget_ms`` of virtual time
    and return the serialised DOM."""
    exe = chromium_path()
    assert exe is not None
    url = page.resolve().as_uri() + (f"#{fragment}" if fragment else "")
    with tempfile.TemporaryDirectory(prefix="stp-chromium-") as profile:
        proc = subprocess.run(
            [exe, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
             f"--virtual-time-budget={budget_ms}", "--dump-dom", url],
            capture_output=True, text=True, timeout=timeout_s, check=False,
        )
    if proc.returncode != 0 or "<html" not in proc.stdout:
        raise AssertionError(f"chromium failed (exit {proc.returncode}): {proc.stderr[-2000:]}")
    return proc.stdout


def probe_values(dom: str) -> dict[str, str]:
    """The page's probe counters (#status, #frame, #draws, ...) from a dumped DOM."""
    ids = ("status", "frame", "frames", "draws", "distinct", "checksum", "ballpx", "colours", "time")
    out = {}
    for i in ids:
        m = re.search(rf'id="{i}"[^>]*>([^<]*)<', dom)
        if m:
            out[i] = m.group(1)
    return out
