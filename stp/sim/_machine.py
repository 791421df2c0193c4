"""A one-line description of the machine a speed figure was measured on: the
host name, the CPU model, the number of cores, the load average and the versions
that change the figures (Python, pymunk). ``stp sim`` prints it under its speed
line and ``make bench`` at its top, so that a figure is never read without it."""

from __future__ import annotations

import os
import platform

__all__ = ["machine_description"]


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return " ".join(line.split(":", 1)[1].split())
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def machine_description() -> str:
    """``host NAME, CPU, N cores, load 1.2 (1 min), Python 3.11.2, pymunk 7.1.0``."""
    try:
        load = f"load {os.getloadavg()[0]:.1f} (1 min)"
    except OSError:  # pragma: no cover - not on every platform
        load = "load unknown"
    try:
        from importlib.metadata import version

        pymunk = f", pymunk {version('pymunk')}"
    except Exception:  # pragma: no cover - pymunk is a dependency
        pymunk = ""
    return (f"host {platform.node() or 'unknown'}, {_cpu_model()}, {os.cpu_count()} cores, "
            f"{load}, Python {platform.python_version()}{pymunk}")
