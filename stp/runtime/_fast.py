"""Fast constructors for the runtime's value objects built at every control tick.

The beacons, tallies, views, assignments and annotations an agent builds each tick
are frozen slotted dataclasses; their generated ``__init__`` sets each field
through ``object.__setattr__``, several times slower than a plain assignment (a
14-field :class:`~stp.runtime.messages.Beacon` costs about 6 µs on the benchmark
machine). As in :mod:`stp.sim._fast`, a private "twin" class with the same slots
assigns the fields directly, then the instance's class is switched to the real one
(CPython allows this between classes with the same slot layout): the result is an
ordinary instance of the real class (equal, same hash, same repr, still frozen).

Each module defines the twins of its own classes next to them and chooses between
twin and class with :func:`checked` once, at import: a twin is used only if the
class's fields are exactly the twin's slots (no ``__post_init__``) and a
twin-built sample equals a normally built one, so a change to a class can never
make its twin build something different (it falls back to the class).
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

__all__ = ["checked"]

T = TypeVar("T")


def checked(real: type[T], twin: type, sample: tuple[Any, ...]) -> Any:
    """``twin`` if it builds exactly what ``real`` does from positional fields
    (checked on ``sample``), else ``real`` itself."""
    try:
        names = tuple(f.name for f in dataclasses.fields(real))  # type: ignore[arg-type]
        if (names != getattr(twin, "__slots__", None)
                or tuple(getattr(real, "__slots__", ())) != names
                or hasattr(real, "__post_init__")):
            return real
        a, b = twin(*sample), real(*sample)
        ok = type(a) is real and a == b and hash(a) == hash(b) and repr(a) == repr(b)
    except Exception:  # pragma: no cover - any surprise: use the real constructor
        return real
    return twin if ok else real
