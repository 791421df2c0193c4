"""The package's exception root. User errors (bad playbook, bad config, bad
message, bad recording) are subclasses of :class:`STPError`; the CLI turns them
into diagnostics and exit codes, never tracebacks."""

from __future__ import annotations

from typing import Any

__all__ = ["STPError", "CompileError", "ConfigError", "RecordingError", "RobotInterfaceError"]


class STPError(Exception):
    """Root of every error the toolkit raises on purpose."""


class CompileError(STPError):
    """A playbook did not compile; ``diagnostics`` says why."""

    def __init__(self, diagnostics: list[Any]) -> None:
        self.diagnostics = diagnostics
        first = diagnostics[0].message if diagnostics else "compilation failed"
        super().__init__(first)


class ConfigError(STPError):
    """A bad configuration, scenario or option value."""


class RecordingError(STPError):
    """A recording file is corrupt, truncated or not a recording."""


class RobotInterfaceError(STPError):
    """A skill or decision function was called with an unknown name or bad arguments."""
