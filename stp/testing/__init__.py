"""Test helpers shipped for users: Hypothesis strategies over the IR (syntactic,
:mod:`stp.testing.ir_strategies`) and over a vocabulary's meaning (type-correct
world states and conditions, :mod:`stp.testing.world_strategies`; small playbooks
over finite vocabularies for brute-force tests, :mod:`stp.testing.finite_strategies`).

>>> from stp.testing import modules
>>> m = modules().example()  # doctest: +SKIP
"""

from stp.testing.finite_strategies import FinitePlaybook, finite_conditions, finite_playbooks
from stp.testing.ir_strategies import (
    comments,
    exprs,
    items,
    modules,
    names,
    numbers,
    params,
    playbooks,
    plays,
    shapes,
    tactics,
    types,
)
from stp.testing.network_strategies import (
    CONVERGENCE_CYCLES,
    FaultStep,
    SplitFound,
    agreement_machine,
    fault_schedules,
    network_faults,
    partitions,
    run_schedule,
    views,
)
from stp.testing.world_strategies import condition_irs, conditions, field_box, world_states

__all__ = [
    "world_states", "conditions", "condition_irs", "field_box",
    "names", "numbers", "exprs", "types", "shapes", "params", "items", "tactics", "plays",
    "playbooks", "modules", "comments",
    "network_faults", "partitions", "views", "FaultStep", "fault_schedules", "run_schedule",
    "agreement_machine", "SplitFound", "CONVERGENCE_CYCLES",
    "finite_playbooks", "finite_conditions", "FinitePlaybook",
]
