"""Every example in README.md and docs/*.md compiles (issue 11, point 4).

Every fenced block names its language. Playbook blocks (`stp`, `tu`, `cmd`,
`cmd02`) are compiled as a file of their own in that dialect and must give no
error; a block marked `fragment` (` ```stp fragment `: an excerpt that needs the
names of a vocabulary around it) need not compile, but a native one must parse. JSON blocks must parse unless marked
as fragments, Python blocks must be valid Python (a ``>>>`` session: each
example); `sh` and `text` blocks are
shown as they are.
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

from stp.lang.loader import compile_text

ROOT = Path(__file__).parents[2]
DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])
PLAYBOOK_LANGUAGES = ("stp", "tu", "cmd", "cmd02")
KNOWN = (*PLAYBOOK_LANGUAGES, "json", "python", "sh", "text")
_FENCE = re.compile(r"^```([^\n]*)\n(.*?)^```", re.M | re.S)


def _blocks() -> list[tuple[str, int, list[str], str]]:
    out = []
    for doc in DOCS:
        text = doc.read_text(encoding="utf-8")
        for m in _FENCE.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            out.append((str(doc.relative_to(ROOT)), line, m.group(1).split(), m.group(2)))
    return out


BLOCKS = _blocks()


def test_the_docs_have_examples() -> None:
    compiled = [b for b in BLOCKS if b[2] and b[2][0] in PLAYBOOK_LANGUAGES
                and "fragment" not in b[2]]
    assert len(compiled) >= 10
    assert {b[0] for b in compiled} >= {"README.md", "docs/language.md"}


@pytest.mark.parametrize("doc, line, info, body", BLOCKS,
                         ids=[f"{b[0]}:{b[1]}" for b in BLOCKS])
def test_example(doc: str, line: int, info: list[str], body: str) -> None:
    assert info and info[0] in KNOWN, (
        f"{doc}:{line}: a fenced block must name its language ({', '.join(KNOWN)})")
    lang = info[0]
    if "fragment" in info:
        if lang == "stp":  # an excerpt still parses
            from stp.lang.frontends.native import parse

            assert parse(body, f"{doc}:{line}")[1] == [], f"{doc}:{line}"
        return
    if lang in PLAYBOOK_LANGUAGES:
        # named after the document, so that a relative import would resolve from docs/
        path = str(ROOT / doc) + f"-{line}.{lang}"
        result = compile_text(body, path, lang, use_cache=False)
        assert result.ok, f"{doc}:{line}\n{result.render_diagnostics()}"
    elif lang == "json":
        json.loads(body)
    elif lang == "python":
        if body.lstrip().startswith(">>>"):  # a doctest session (run by its page's own test)
            import doctest

            for example in doctest.DocTestParser().get_examples(body):
                ast.parse(example.source)
        else:
            ast.parse(body)
