"""Glue for commands: a playbook file to a team of agents in the simulator.

:func:`team_for_file` compiles a playbook file, picks its playbook and returns an
:class:`~stp.runtime.sim_team.AgentTeam`; a command such as ``stp sim PLAYBOOK``
passes it to :class:`stp.sim.env.SimEnv` as our team's policy. Which playbook runs
when the file defines several (``section5.stp`` defines ``msl_default`` through
its import and ``section5``): the one named with ``playbook``; else the only
playbook defined in the file itself (not in an import); else the implied one;
otherwise a :class:`~stp.errors.ConfigError` lists them.
"""

from __future__ import annotations

import os

from stp.errors import CompileError, ConfigError
from stp.lang import ir
from stp.lang.ir.resolve import Resolved
from stp.lang.loader import compile_file
from stp.runtime.agent import AgentConfig
from stp.runtime.network import NetworkFaults
from stp.runtime.sim_team import AgentTeam

__all__ = ["choose_playbook", "team_for_file"]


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

