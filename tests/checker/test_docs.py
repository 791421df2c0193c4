"""Every example of docs/checker.md compiles and produces the codes its
`# expect:` line names; every check is documented."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from stp.checker import CHECKS, check_resolved
from stp.lang.loader import compile_file

from .conftest import ROOT

DOC = (ROOT / "docs" / "checker.md").read_text()
BLOCKS = re.findall(r"```stp\n# expect: ([^\n]*)\n(.*?)```", DOC, re.S)


def test_doc_has_examples() -> None:
    assert len(BLOCKS) >= 10


@pytest.mark.parametrize("i", range(len(BLOCKS)))
def test_doc_example(i: int, tmp_path: Path) -> None:
    expect, text = BLOCKS[i]
    f = tmp_path / "example.stp"
    f.write_text(text)
    cr = compile_file(f)
    assert cr.ok, cr.render_diagnostics()
    codes = {x.diagnostic.code for x in check_resolved(cr.resolved).findings}
    assert set(expect.split()) <= codes


def test_every_check_documented() -> None:
    for info in CHECKS.values():
        assert f"### {info.code} `{info.name}`" in DOC, info.name
