"""``stp.checker.digraph`` answers as networkx does (it replaced networkx in the
checker, whose import cost most of ``stp lint``'s start-up): the same reachable
sets, the same components and, of several shortest paths, the same one."""

from __future__ import annotations

import subprocess
import sys

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stp.checker.digraph import (
    DiGraph,
    NoPath,
    descendants,
    shortest_path,
    strongly_connected_components,
)

_EDGES = st.lists(st.tuples(st.integers(0, 9), st.integers(0, 9)), max_size=30)


def _both(n: int, edges: list[tuple[int, int]]) -> tuple[DiGraph[int], nx.DiGraph]:
    ours: DiGraph[int] = DiGraph()
    theirs = nx.DiGraph()
    ours.add_nodes_from(range(n))
    theirs.add_nodes_from(range(n))
    ours.add_edges_from(edges)
    theirs.add_edges_from(edges)
    return ours, theirs


def _path(g: DiGraph[int], a: int, b: int) -> list[int] | None:
    try:
        return shortest_path(g, a, b)
    except NoPath:
        return None


def _nx_path(g: nx.DiGraph, a: int, b: int) -> list[int] | None:
    try:
        out: list[int] = nx.shortest_path(g, a, b)
    except nx.NetworkXNoPath:
        return None
    return out


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 10), _EDGES)
def test_same_answers_as_networkx(n: int, edges: list[tuple[int, int]]) -> None:
    ours, theirs = _both(n, edges)
    for a in theirs.nodes:
        assert descendants(ours, a) == nx.descendants(theirs, a)
        for b in theirs.nodes:
            assert _path(ours, a, b) == _nx_path(theirs, a, b), (a, b)
    got = sorted(sorted(c) for c in strongly_connected_components(ours))
    assert got == sorted(sorted(c) for c in nx.strongly_connected_components(theirs))


def test_a_tie_is_broken_as_networkx_breaks_it() -> None:
    # two shortest paths 0 -> 3: a forward breadth-first search finds 0, 2, 3 first;
    # networkx's search from both ends meets at 1
    edges = [(0, 2), (0, 1), (1, 3), (2, 3), (3, 4), (4, 0)]
    ours, theirs = _both(5, edges)
    assert shortest_path(ours, 0, 3) == nx.shortest_path(theirs, 0, 3) == [0, 1, 3]
    assert shortest_path(ours, 4, 3) == nx.shortest_path(theirs, 4, 3)


def test_missing_nodes_have_no_path() -> None:
    g: DiGraph[str] = DiGraph()
    g.add_edge("a", "b")
    for a, b in (("a", "z"), ("b", "a")):
        with pytest.raises(NoPath):
            shortest_path(g, a, b)


def test_lint_does_not_import_networkx() -> None:
    code = ("import sys, io, contextlib\nfrom stp.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    main(['lint', 'playbooks/paper/table1.cmd'])\n"
            "print(sorted(m for m in ('networkx', 'numpy', 'scipy', 'matplotlib', 'pymunk')"
            " if m in sys.modules))\n")
    from .conftest import ROOT

    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert proc.stdout.strip() == "[]", proc.stdout + proc.stderr


def test_doctest() -> None:
    import doctest

    from stp.checker import digraph

    result = doctest.testmod(digraph)
    assert result.attempted > 0 and result.failed == 0
