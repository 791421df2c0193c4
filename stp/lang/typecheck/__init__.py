"""The type checker: passes over the linked program that find what is wrong with a
file's *form* (names, types, arities, exact numbers and shapes). What is wrong with its
*meaning* (overlaps, dead transitions) is the checker's (``stp.checker``).

:mod:`stp.lang.typecheck.check` runs the passes in order.
"""
