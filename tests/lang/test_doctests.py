"""The examples in the docstrings of the driver, checker and writers hold."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["stp.lang.loader", "stp.lang.typecheck.check", "stp.lang.ir.jsonform", "stp.lang.frontends.dialects",
           "stp.lang.source", "stp.lang.keywords"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name: str) -> None:
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0
