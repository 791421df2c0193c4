"""Build hook: the wheel carries the shipped playbooks inside the package.

Everything else is declared in ``pyproject.toml``. The repository's ``playbooks/``
stays the source (a component of its own); building copies its playbook files
into ``stp/playbooks/`` of the build, where :mod:`stp.shipped` looks first, so a
non-editable install finds them from any folder. (A subpackage mapped with
``package-dir`` would need every other package listed by hand instead of found.)
"""

from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

_EXTENSIONS = (".stp", ".tu", ".cmd", ".ply", ".plb")


class BuildWithPlaybooks(build_py):
    """``build_py`` that also copies ``playbooks/**`` to ``stp/playbooks/``."""

    def run(self) -> None:
        super().run()
        src = Path(__file__).resolve().parent / "playbooks"
        dst = Path(self.build_lib) / "stp" / "playbooks"
        for path in sorted(src.rglob("*")):
            if path.is_file() and path.suffix in _EXTENSIONS:
                target = dst / path.relative_to(src)
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, target)


setup(cmdclass={"build_py": BuildWithPlaybooks})
