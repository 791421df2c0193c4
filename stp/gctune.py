"""Garbage-collector settings for long runs that make many short-lived objects.

``stp lint`` and the experiment's attacks build many objects that are freed by
reference counting and few reference cycles; with Python's defaults the cyclic
collector spent 4-6 % of their CPU finding little to free. :func:`lean_gc` moves
what the process already holds out of the collector's reach (``gc.freeze``) and
collects the youngest generation less often, and restores Python's settings when
the block ends, so a caller that runs these in-process (tests, notebooks) keeps
its own. Collection never changes a result: nothing depends on when objects are
freed.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

__all__ = ["lean_gc"]


@contextlib.contextmanager
def lean_gc(threshold: tuple[int, int, int]) -> Iterator[None]:
    """Freeze what is held now and use ``threshold`` (``gc.set_threshold``) inside
    the block; the old threshold is restored afterwards, and the objects frozen here
    are unfrozen unless someone had frozen objects before (theirs stay frozen)."""
    old, was_frozen = gc.get_threshold(), gc.get_freeze_count()
    gc.freeze()
    gc.set_threshold(*threshold)
    try:
        yield
    finally:
        gc.set_threshold(*old)
        if not was_frozen:
            gc.unfreeze()
