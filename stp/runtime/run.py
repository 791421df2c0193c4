"""Glue for commands: a playbook file to a team of agents in the simulator.

:func:`team_for_file` compiles a playbook file, picks its playbook and returns an
:class:`~stp.runtime.sim_team.AgentTeam`; a command such as ``stp sim PLAYBOOK``
passes it to :class:`stp.sim.env.SimEnv` as our team's policy. Which playbook runs
when the file defines several (``section5.stp`` defines ``msl_default`` through
its import and ``section5``): the one named with ``playbook``; else the only
playbook defined in the file itself (not in an import); else the implied one;
otherwise a :class:`~stp.errors.ConfigError` lists them.

:func:`playbook_policy` is what ``stp sim PLAYBOOK`` runs (``stp.cli`` registers it
with :mod:`stp.sim.cli_sim`, which imports nothing of the runtime): it lints the
file as ``stp lint FILE`` would (:mod:`stp.checker`, the configuration found from
the working folder), refuses a file with findings at the error level unless told
to run it unverified, and returns the team with what a summary says about it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

from stp.errors import CompileError, ConfigError
from stp.lang import ir
from stp.lang.ir.resolve import Resolved
from stp.lang.loader import compile_file
from stp.runtime.agent import AgentConfig
from stp.runtime.network import NetworkFaults
from stp.runtime.sim_team import AgentTeam

__all__ = ["choose_playbook", "team_for_file", "PlaybookPolicy", "playbook_policy",
           "lint_errors"]


def choose_playbook(res: Resolved, root_names: set[str], name: str | None) -> str:
    """The name of the playbook to run (see the module docstring)."""
    if name is not None:
        if name not in res.playbooks:
            raise ConfigError(f"no playbook `{name}`; the playbooks are {', '.join(res.playbooks)}")
        return name
    own = [n for n in res.playbooks if n in root_names]
    if len(own) == 1:
        return own[0]
    implied = [n for n, pb in res.playbooks.items() if pb.implied]
    if len(implied) == 1 and not own:
        return implied[0]
    raise ConfigError("name a playbook with --playbook: the file defines "
                      f"{', '.join(res.playbooks) or 'none'}")


def team_for_file(path: str | os.PathLike[str], playbook: str | None = None, *,
                  config: AgentConfig | None = None,
                  faults: NetworkFaults | None = None) -> tuple[AgentTeam, str]:
    """An agent team for the playbook file at ``path`` and the playbook's name.
    A file with errors raises :class:`~stp.errors.CompileError` (its diagnostics)."""
    comp = compile_file(path)
    if not comp.ok:
        raise CompileError(comp.diagnostics)
    res = comp.resolved
    root = {pb.name for pb in comp.root.of_type(ir.Playbook)} if comp.root is not None else set()
    name = choose_playbook(res, root, playbook)
    cfg = config if config is not None else AgentConfig(key=b"stp simulated team key")
    return AgentTeam(res, res.playbook(name), cfg, program=comp.program, faults=faults), name



@dataclass(frozen=True, slots=True)
class PlaybookPolicy:
    """A playbook's team, ready for :class:`stp.sim.env.SimEnv` (``own_policy``)."""

    policy: AgentTeam
    playbook: str
    """The playbook that runs (:func:`choose_playbook`)."""
    plays: tuple[str, ...]
    """Its plays in order, and its default play last when it has one."""
    team_size: int
    """The vocabulary's team size (``team { own N }``)."""
    errors: str
    """The lint findings at the error level, rendered as ``stp lint`` prints them
    (empty: none); only non-empty when the caller allowed an unverified run."""
    has_default: bool = False
    """Whether the last of :attr:`plays` is the playbook's default play."""


def lint_errors(path: str | os.PathLike[str]) -> str:
    """The findings at the error level that ``stp lint PATH`` reports (its
    configuration, suppressions included), rendered as text; empty when there are none."""
    from stp.checker.cli_lint import lint_paths
    from stp.checker.config import apply_config, load_config, suppress
    from stp.checker.report import render_text
    from stp.diagnostics import Severity

    findings, sources, _summary, spans = lint_paths([os.fspath(path)])
    findings = apply_config(suppress(findings, spans, sources), load_config(None))
    errors = [f for f in findings if f.severity >= Severity.ERROR]
    return render_text(errors, sources) if errors else ""


def playbook_policy(path: str | os.PathLike[str], playbook: str | None = None, *,
                    allow_unverified: bool = False, lint: bool = True,
                    **options: Any) -> PlaybookPolicy:
    """The agent team for ``stp sim PATH [--playbook NAME]``. A file with compile
    errors raises :class:`~stp.errors.CompileError`; one with lint errors raises
    :class:`~stp.errors.ConfigError` (saying so, with the findings) unless
    ``allow_unverified``; ``lint=False`` skips the check (``stp sim --confirm``, which
    runs a set-up made from one of the checker's findings). ``options`` go to
    :func:`team_for_file`."""
    team, name = team_for_file(path, playbook, **options)
    errors = lint_errors(path) if lint else ""
    if errors and not allow_unverified:
        raise ConfigError(f"`{os.fspath(path)}` has lint errors (`stp lint` finds them; "
                          f"give --allow-unverified to run it anyway):\n{errors.rstrip()}")
    pb = team.playbook
    plays = tuple(n for n, _ in pb.plays) + ((pb.default_play,) if pb.default_play else ())
    return PlaybookPolicy(team, name, plays, team.res.team.own, errors,
                          has_default=bool(pb.default_play))
