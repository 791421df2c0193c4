"""The checker: z3 verification of playbooks (``docs/checker.md``).

:func:`check_file` compiles a playbook file and runs every analysis on it;
:func:`check_resolved` runs them on a resolved program. Findings are values
(:class:`~stp.checker.findings.Finding`); :mod:`stp.checker.report` renders them.
"""

from __future__ import annotations

from stp.checker.findings import CHECKS, CheckInfo, Finding
from stp.checker.run import CheckResult, check_file, check_resolved

__all__ = ["CHECKS", "CheckInfo", "Finding", "CheckResult", "check_file", "check_resolved"]
