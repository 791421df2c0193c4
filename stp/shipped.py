"""Where the shipped playbooks are, from any folder and in any kind of install.

The source of the shipped playbooks is the repository's ``playbooks/`` folder (a
component of its own). A built wheel carries a copy inside the package, as
``stp/playbooks/`` (``setup.py`` copies it at build time), so that an installed
``stp`` finds them without the repository. In a source checkout or an editable
install the package has no such copy and the repository's folder is used.

A path given on a command line is always the user's file: only commands that
want *the shipped* playbooks (``stp demo`` without ``--playbooks``) come here.
"""

from __future__ import annotations

from pathlib import Path

from stp.errors import ConfigError

__all__ = ["PLAYBOOK_EXTENSIONS", "shipped_playbooks_dir", "shipped_playbook_files"]

PLAYBOOK_EXTENSIONS = (".stp", ".tu", ".cmd", ".ply", ".plb")
"""The file extensions of the dialects (native, Tech United, CMDragons, CMDragons 2002)."""

_PACKAGE = Path(__file__).resolve().parent


def shipped_playbooks_dir() -> Path:
    """The folder of the shipped playbooks: the package's copy in an installed
    wheel, else the source checkout's ``playbooks/``. Raises :class:`ConfigError`
    when neither exists (a broken install)."""
    for candidate in (_PACKAGE / "playbooks", _PACKAGE.parent / "playbooks"):
        if candidate.is_dir() and any(p.suffix in PLAYBOOK_EXTENSIONS for p in candidate.rglob("*")):
            return candidate
    raise ConfigError(
        f"the shipped playbooks are missing: neither {_PACKAGE / 'playbooks'} (an installed "
        f"package) nor {_PACKAGE.parent / 'playbooks'} (a source checkout) holds any; "
        f"reinstall stp"
    )


def shipped_playbook_files(folder: Path | None = None) -> list[Path]:
    """Every playbook file under ``folder`` (default: the shipped playbooks), sorted."""
    root = shipped_playbooks_dir() if folder is None else folder
    return sorted(p for p in root.rglob("*") if p.suffix in PLAYBOOK_EXTENSIONS and p.is_file())
