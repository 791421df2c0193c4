"""The meaning of a playbook on a world state, shared by the checker and the runtime.

``docs/semantics.md`` states the rules; this package implements them:

- :mod:`stp.semantics.context`: the evaluation context (world state, hold timers,
  play context);
- :mod:`stp.semantics.reference`: the exact reference evaluator (the oracle);
- :mod:`stp.semantics.fast`: the fast evaluator (closures over floats);
- :mod:`stp.semantics.plays`: play robots, applicability, filled roles, tick order.

Both evaluators take the resolved IR (:mod:`stp.lang.ir.resolved`), never text.
"""

from __future__ import annotations

from stp.semantics.context import (
    STALE_AFTER_S,
    Context,
    EvalError,
    HoldTimers,
    held_predicates,
    make_context,
)
from stp.semantics.fast import BOUNDARY_TOLERANCE, compile_expr, compile_zone
from stp.semantics.plays import (
    TICK_ORDER,
    TickStep,
    applicable,
    applicable_plays,
    effective_pin,
    filled_roles,
    fixed_orders,
    outside_robots,
    play_robots,
    tick_outcome,
    timed_out,
)
from stp.semantics.reference import evaluate, evaluate_with_margin, zone_shape

__all__ = [
    "Context", "EvalError", "HoldTimers", "held_predicates", "STALE_AFTER_S", "make_context",
    "evaluate", "evaluate_with_margin", "zone_shape",
    "compile_expr", "compile_zone", "BOUNDARY_TOLERANCE",
    "play_robots", "outside_robots", "applicable", "applicable_plays", "filled_roles",
    "effective_pin", "fixed_orders", "timed_out", "tick_outcome",
    "TickStep", "TICK_ORDER",
]
