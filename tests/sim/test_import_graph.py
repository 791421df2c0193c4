"""No import circle among the simulator's modules, counting every import: at module
level, under ``TYPE_CHECKING`` and inside functions (issue 7, point 6)."""

from __future__ import annotations

import ast
from pathlib import Path

import stp.sim

_ROOT = Path(stp.sim.__file__).parent
_PKG = "stp.sim"


def _modules() -> dict[str, Path]:
    out = {}
    for p in _ROOT.rglob("*.py"):
        rel = p.relative_to(_ROOT).with_suffix("")
        parts = [_PKG, *rel.parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _resolve(name: str, mods: dict[str, Path]) -> str | None:
    while name and name not in mods:
        name = name.rpartition(".")[0]
    return name if name.startswith(_PKG) else None


def import_graph() -> dict[str, set[str]]:
    """Module -> the stp.sim modules it imports anywhere in its text."""
    mods = _modules()
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        is_pkg = path.name == "__init__.py"
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    pkg = mod if is_pkg else mod.rpartition(".")[0]
                    for _ in range(node.level - 1):
                        pkg = pkg.rpartition(".")[0]
                    base = f"{pkg}.{base}" if base else pkg
                targets = [f"{base}.{a.name}" for a in node.names] or [base]
            for t in targets:
                r = _resolve(t, mods)
                if r is not None and r != mod:
                    graph[mod].add(r)
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_finder_finds_a_circle() -> None:
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_circle_in_stp_sim() -> None:
    graph = import_graph()
    assert "stp.sim.env" in graph and graph["stp.sim.env"], "the graph was read"
    # the package's __init__ re-exports the modules; no module may import it back
    assert _cycles(graph) == []


def test_the_simulator_never_imports_the_runtime_or_the_checker() -> None:
    """DESIGN: the simulator knows skills, not playbooks; `stp sim PLAYBOOK` gets the
    runtime's factory from `stp.cli` (glue above both), never by importing it."""
    bad = []
    for path in _ROOT.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            bad += [f"{path.name}: {n}" for n in names
                    if n.startswith(("stp.runtime", "stp.checker", "stp.experiments"))]
    assert bad == []
