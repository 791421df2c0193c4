"""Test helpers shipped for users: Hypothesis strategies over the IR.

>>> from stp.testing import modules
>>> m = modules().example()  # doctest: +SKIP
"""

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

__all__ = [
    "names", "numbers", "exprs", "types", "shapes", "params", "items", "tactics", "plays",
    "playbooks", "modules", "comments",
    "network_faults", "partitions", "views", "FaultStep", "fault_schedules", "run_schedule",
    "agreement_machine", "SplitFound", "CONVERGENCE_CYCLES",
]
