"""The consensus checks of one program (``consensus-fragility``, ``chattering``),
sharing one :class:`~stp.checker.views.Views` and its solver."""

from __future__ import annotations

from stp.lang.ir import resolved as r
from stp.lang.ir.resolve import Resolved

from .chattering import chattering
from .consensus import consensus_fragility
from .encode import Encoding
from .findings import Finding, make
from .views import ConsensusSettings, Views

__all__ = ["check_disagreement"]


def check_disagreement(res: Resolved, plays: list[r.Play], playbooks: list[r.Playbook],
                       settings: ConsensusSettings, timeout_ms: int,
                       enc: Encoding | None = None) -> tuple[list[Finding], int]:
    """The findings of both checks (undecided queries as ``solver-unknown``) and the
    number of solver queries. ``enc``: an encoding of one world state to reuse as
    the first view (the play-logic checks')."""
    views = Views(res, settings, timeout_ms, enc)
    out: list[Finding] = []
    found, unknown = chattering(views, res, plays)
    out += found
    for what in unknown:
        out.append(make("solver-unknown", None, f"the solver could not decide {what} within "
                        f"{timeout_ms} ms", key=what))
    for pb in playbooks:
        found, unknown = consensus_fragility(views, res, pb)
        out += found
        for reason in unknown:
            out.append(make("solver-unknown", pb.span, f"the solver could not decide the "
                            f"consensus of `{pb.name}` within {timeout_ms} ms ({reason})",
                            plays=(), key=f"consensus:{pb.name}"))
    return out, views.queries
