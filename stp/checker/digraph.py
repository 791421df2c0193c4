"""The little graph search the checker needs: reachability, a shortest path and
strongly connected components of a directed graph.

networkx did this before; importing it took about 0.3 s of the 1 s start-up budget
of ``stp lint`` (issue 8, "Speed"), for three functions. Successors and
predecessors keep their insertion order, as networkx's ``DiGraph`` does, and
:func:`shortest_path` is networkx's bidirectional breadth-first search
(``bidirectional_shortest_path``, networkx 3.x) step for step, so that of several
shortest paths it returns the same one (findings quote the path).
``tests/checker/test_digraph.py`` compares all three with networkx.

>>> g = DiGraph()
>>> g.add_edge("a", "b"); g.add_edge("b", "c"); g.add_edge("c", "b")
>>> sorted(descendants(g, "a")), shortest_path(g, "a", "c")
(['b', 'c'], ['a', 'b', 'c'])
>>> sorted(sorted(c) for c in strongly_connected_components(g))
[['a'], ['b', 'c']]
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Iterator
from typing import Generic, TypeVar

__all__ = ["DiGraph", "NoPath", "descendants", "shortest_path", "strongly_connected_components"]

N = TypeVar("N", bound=Hashable)


class NoPath(ValueError):
    """No path joins the two nodes."""


class DiGraph(Generic[N]):
    """Nodes and directed edges (no attributes, no parallel edges)."""

    __slots__ = ("succ", "pred")

    def __init__(self) -> None:
        self.succ: dict[N, dict[N, None]] = {}
        """Node -> its successors, in the order their edges were added."""
        self.pred: dict[N, dict[N, None]] = {}
        """Node -> its predecessors, in the order their edges were added."""

    def add_node(self, n: N) -> None:
        """Add ``n`` (no effect if present)."""
        if n not in self.succ:
            self.succ[n] = {}
            self.pred[n] = {}

    def add_nodes_from(self, ns: Iterable[N]) -> None:
        """Add every node of ``ns``."""
        for n in ns:
            self.add_node(n)

    def add_edge(self, u: N, v: N) -> None:
        """Add the edge ``u -> v`` (and its ends); no effect if present."""
        self.add_node(u)
        self.add_node(v)
        self.succ[u][v] = None
        self.pred[v][u] = None

    def add_edges_from(self, es: Iterable[tuple[N, N]]) -> None:
        """Add every edge of ``es``."""
        for u, v in es:
            self.add_edge(u, v)

    def has_edge(self, u: N, v: N) -> bool:
        """Whether ``u -> v`` is an edge."""
        return v in self.succ.get(u, ())

    def __contains__(self, n: object) -> bool:
        return n in self.succ

    def __len__(self) -> int:
        return len(self.succ)


def descendants(g: DiGraph[N], source: N) -> set[N]:
    """The nodes reachable from ``source``, never ``source`` itself (as networkx's
    ``descendants``, even when a cycle leads back)."""
    seen = {source}
    todo = [source]
    while todo:
        n = todo.pop()
        for m in g.succ[n]:
            if m not in seen:
                seen.add(m)
                todo.append(m)
    seen.discard(source)
    return seen


def shortest_path(g: DiGraph[N], source: N, target: N) -> list[N]:
    """A shortest path from ``source`` to ``target`` (:class:`NoPath` if none):
    breadth-first from both ends, meeting in the middle, the way networkx's
    ``bidirectional_shortest_path`` does."""
    if source not in g or target not in g:
        raise NoPath(f"{source!r} or {target!r} is not a node")
    if source == target:
        return [source]
    pred, succ, meet = _meet(g, source, target)
    path: list[N] = []
    at: N | None = meet
    while at is not None:
        path.append(at)
        at = pred[at]
    path.reverse()
    at = succ[path[-1]]
    while at is not None:
        path.append(at)
        at = succ[at]
    return path


def _meet(g: DiGraph[N], source: N, target: N) -> tuple[dict[N, N | None], dict[N, N | None], N]:
    """The two searches' parents and the node where they meet."""
    pred: dict[N, N | None] = {source: None}
    succ: dict[N, N | None] = {target: None}
    forward, reverse = [source], [target]
    while forward and reverse:
        if len(forward) <= len(reverse):
            level, forward = forward, []
            for v in level:
                for w in g.succ[v]:
                    if w not in pred:
                        forward.append(w)
                        pred[w] = v
                    if w in succ:
                        return pred, succ, w
        else:
            level, reverse = reverse, []
            for v in level:
                for w in g.pred[v]:
                    if w not in succ:
                        succ[w] = v
                        reverse.append(w)
                    if w in pred:
                        return pred, succ, w
    raise NoPath(f"no path from {source!r} to {target!r}")


def strongly_connected_components(g: DiGraph[N]) -> Iterator[set[N]]:
    """The strongly connected components (Tarjan's algorithm, without recursion);
    their order is unspecified."""
    index: dict[N, int] = {}
    low: dict[N, int] = {}
    on_stack: set[N] = set()
    stack: list[N] = []
    counter = 0
    for root in g.succ:
        if root in index:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        work: list[tuple[N, Iterator[N]]] = [(root, iter(g.succ[root]))]
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(g.succ[w])))
                    advanced = True
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                comp: set[N] = set()
                while True:
                    x = stack.pop()
                    on_stack.discard(x)
                    comp.add(x)
                    if x == v:
                        break
                yield comp
