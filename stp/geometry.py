"""Concrete field geometry: convex polygons and discs in metres.

The runtime turns IR zones into these once their expressions are evaluated; the
simulator's skills (position within a zone) and the renderer use them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from stp.world import Vec

__all__ = ["Polygon", "Disc", "Zone", "rect"]


@dataclass(frozen=True, slots=True)
class Polygon:
    """A convex polygon; vertices in counter-clockwise order."""

    vertices: tuple[Vec, ...]

    def __post_init__(self) -> None:
        if len(self.vertices) < 3:
            raise ValueError("a polygon needs at least 3 vertices")
        if _signed_area(self.vertices) < 0:
            object.__setattr__(self, "vertices", tuple(reversed(self.vertices)))

    def contains(self, p: Vec) -> bool:
        """True if ``p`` is inside or on the boundary."""
        vs = self.vertices
        for i in range(len(vs)):
            (x1, y1), (x2, y2) = vs[i], vs[(i + 1) % len(vs)]
            if (x2 - x1) * (p[1] - y1) - (y2 - y1) * (p[0] - x1) < -1e-12:
                return False
        return True

    def centroid(self) -> Vec:
        """The vertex average (inside, as the polygon is convex)."""
        n = len(self.vertices)
        return (sum(v[0] for v in self.vertices) / n, sum(v[1] for v in self.vertices) / n)

    def closest_point(self, p: Vec) -> Vec:
        """The point of the polygon nearest to ``p`` (``p`` itself if inside)."""
        if self.contains(p):
            return p
        best, best_d = p, math.inf
        vs = self.vertices
        for i in range(len(vs)):
            q = _closest_on_segment(p, vs[i], vs[(i + 1) % len(vs)])
            d = math.dist(p, q)
            if d < best_d:
                best, best_d = q, d
        return best


@dataclass(frozen=True, slots=True)
class Disc:
    """A disc."""

    center: Vec
    radius: float

    def contains(self, p: Vec) -> bool:
        """True if ``p`` is inside or on the boundary."""
        return math.dist(p, self.center) <= self.radius + 1e-12

    def centroid(self) -> Vec:
        """The centre."""
        return self.center

    def closest_point(self, p: Vec) -> Vec:
        """The point of the disc nearest to ``p``."""
        d = math.dist(p, self.center)
        if d <= self.radius:
            return p
        k = self.radius / d
        return (self.center[0] + (p[0] - self.center[0]) * k,
                self.center[1] + (p[1] - self.center[1]) * k)


Zone = Polygon | Disc


def rect(x1: float, y1: float, x2: float, y2: float) -> Polygon:
    """The axis-aligned rectangle with corners ``(x1, y1)`` and ``(x2, y2)``."""
    lo_x, hi_x = min(x1, x2), max(x1, x2)
    lo_y, hi_y = min(y1, y2), max(y1, y2)
    return Polygon(((lo_x, lo_y), (hi_x, lo_y), (hi_x, hi_y), (lo_x, hi_y)))


def _signed_area(vs: tuple[Vec, ...]) -> float:
    return 0.5 * sum(vs[i][0] * vs[(i + 1) % len(vs)][1] - vs[(i + 1) % len(vs)][0] * vs[i][1]
                     for i in range(len(vs)))


def _closest_on_segment(p: Vec, a: Vec, b: Vec) -> Vec:
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    n = dx * dx + dy * dy
    t = 0.0 if n == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / n))
    return (ax + t * dx, ay + t * dy)
