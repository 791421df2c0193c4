"""STP toolkit: Skills, Tactics and Plays for robot soccer, declarative and verifiable.

Subpackages: :mod:`stp.lang` (playbook language), :mod:`stp.checker` (z3 checks),
:mod:`stp.runtime` (distributed agents), :mod:`stp.sim` (pymunk MSL simulator).
Importing :mod:`stp` itself is cheap; subpackages load on demand.
"""

__version__ = "0.1.0"
__all__ = ["__version__"]
