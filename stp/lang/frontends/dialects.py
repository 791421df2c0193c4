"""Dialect detection for ``--dialect auto``.

A known file extension decides (:data:`EXTENSIONS`); otherwise the text is
sniffed: every front end exposes ``looks_like(text) -> float`` (a confidence in
0..1), and the most confident one above :data:`SNIFF_THRESHOLD` wins. With no
confident front end the native dialect is used, so that its parser reports what
is wrong in words.

>>> detect("plays/attack.tu", "")
'tu'
>>> detect("notes.txt", "PRECOND their_side\\nNUMROBOTS 1 6\\nROLE 0\\n  Goalkeeper\\n")
'cmd'
"""

from __future__ import annotations

import importlib
import os
import re
from collections.abc import Callable

__all__ = ["DIALECTS", "EXTENSIONS", "FRONT_ENDS", "SNIFF_THRESHOLD", "detect", "is_playbook_file",
           "sniff"]

DIALECTS = ("stp", "cmd", "tu", "cmd02")
"""The dialect names ``--dialect`` accepts (besides ``auto``)."""

EXTENSIONS = {".stp": "stp", ".tu": "tu", ".cmd": "cmd", ".ply": "cmd02", ".plb": "cmd02"}
"""File extension -> dialect."""

FRONT_ENDS = {
    "stp": "stp.lang.frontends.native",
    "tu": "stp.lang.frontends.tu",
    "cmd": "stp.lang.frontends.cmd",
    "cmd02": "stp.lang.frontends.cmd02",
}
"""Dialect -> front-end module (each defines ``parse(text, path)``)."""

SNIFF_THRESHOLD = 0.3

_PLB_LINE = re.compile(r"^\s*(#.*)?$|^\s*[0-9]+(\.[0-9]+)?\s+\S+\s*$")


def _fallback_scores(text: str) -> dict[str, float]:
    """Keyword heuristics, used for front ends without ``looks_like``."""
    head = text[:20000]
    scores = {d: 0.0 for d in DIALECTS}
    if re.search(r"^\s*(play|tactic|playbook|import|zone|pred|skill)\b", head, re.M):
        scores["stp"] = 0.6
    if re.search(r"^\s*role\[\d+\]", head, re.M) or re.search(r"^\s*INVARIANTS\b", head, re.M):
        scores["tu"] = 0.8
    if re.search(r"^\s*NUMROBOTS\b", head, re.M) or re.search(r"^\s*ROLE \d+\s*$", head, re.M):
        scores["cmd"] = 0.7
    if re.search(r"^PLAY\b", head, re.M) or re.search(r"^\s*APPLICABLE\b", head, re.M):
        scores["cmd02"] = 0.8
    return scores


def _looks_like(dialect: str) -> Callable[[str], float] | None:
    try:
        mod = importlib.import_module(FRONT_ENDS[dialect])
    except ImportError:
        return None
    fn = getattr(mod, "looks_like", None)
    return fn if callable(fn) else None


def sniff(text: str) -> dict[str, float]:
    """Each dialect's confidence that ``text`` is written in it."""
    fallback = _fallback_scores(text)
    scores: dict[str, float] = {}
    for d in DIALECTS:
        fn = _looks_like(d)
        score = fallback[d]
        if fn is not None:
            try:
                score = float(fn(text))
            except Exception:  # noqa: BLE001 - a sniffer bug must not stop compilation
                score = fallback[d]
        scores[d] = max(0.0, min(1.0, score))
    return scores


def detect(path: str, text: str) -> str:
    """The dialect of ``path`` by extension, else by content, else ``stp``."""
    ext = os.path.splitext(path)[1].lower()
    if ext in EXTENSIONS:
        return EXTENSIONS[ext]
    scores = sniff(text)
    best = max(DIALECTS, key=lambda d: (scores[d], -DIALECTS.index(d)))
    return best if scores[best] >= SNIFF_THRESHOLD else "stp"


def is_playbook_file(path: str, text: str) -> bool:
    """Whether a cmd02 file is a ``.plb`` playbook (``weight<TAB>name`` lines) rather than a play."""
    if os.path.splitext(path)[1].lower() == ".plb":
        return True
    if os.path.splitext(path)[1].lower() == ".ply":
        return False
    try:
        from stp.lang.frontends.cmd02 import looks_like_playbook

        return float(looks_like_playbook(text)) >= 0.5
    except ImportError:
        pass
    lines = text.splitlines()
    return bool(lines) and any(ln.strip() and not ln.lstrip().startswith("#") for ln in lines) and all(
        _PLB_LINE.match(ln) for ln in lines[:200])
