"""Keywords of the native language: which words are reserved, and the words people
write instead of a keyword (``invariant`` for ``inv``).

Every keyword of every dialect ends at a word boundary (see
:func:`stp.lang.frontends._syntax.keyword_boundaries`): ``prewe_have_ball`` is one name.
In the native language the words of :data:`RESERVED_WORDS` cannot be names
anywhere (declarations, references, parameters, arguments), so that a keyword
always starts its clause: ``inv x > 1 &&`` followed by ``role 0 ...`` is a
dangling ``&&``, not a condition on a name ``role``. A few keywords stay usable
as names, because the vocabularies name things with them (:data:`SOFT_KEYWORDS`:
``skill go_to(target: point)``, ``position_in_zone(zone: zone)``, ``done``
states); ``role`` is reserved but remains a type name (``receiver: role``).

>>> "inv" in RESERVED_WORDS, "zone" in RESERVED_WORDS
(True, False)
>>> suggest_keyword("invariant", ["pre", "inv", "robots"])
'inv'
>>> suggest_keyword("timeout30", ["timeout", "weight"])
'timeout 30'
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["RESERVED_WORDS", "SOFT_KEYWORDS", "LONG_FORMS", "suggest_keyword"]

SOFT_KEYWORDS = frozenset({"done", "hold", "point", "zone", "target", "to", "success", "failure",
                           "team", "own", "opponents", "outside", "robot", "outcomes", "sensed"})
"""Native keywords that remain usable as names (the shipped vocabularies use them)."""

RESERVED_WORDS = frozenset({
    "import", "const", "enum", "gamestates", "state", "pred", "constraint", "skill", "decision",
    "setting", "roletype", "tactic", "tactics", "initial", "let", "emit", "do", "on", "event",
    "after", "when", "me", "play", "pre", "inv", "robots", "timeout", "weight", "orole",
    "fixedroles", "role", "pin", "playbook", "select", "default", "coverage", "in", "true", "false",
    "count",
})
"""Native keywords that cannot be names (``role`` is still a type name)."""

LONG_FORMS = {
    "invariant": "inv", "invariants": "inv", "precondition": "pre", "preconditions": "pre",
    "precond": "pre", "predicate": "pred", "predicates": "pred", "constraints": "constraint",
    "states": "state", "initially": "initial", "constant": "const",
    "roles": "role", "robot": "robots", "numrobots": "robots", "weights": "weight",
    "selection": "select", "emits": "emit", "PRECONDITION": "PRECOND", "PRECONDITIONS": "PRECOND",
}
"""Words written for a keyword (long forms, other dialects' spellings) -> the keyword."""


def suggest_keyword(word: str, expected: Iterable[str]) -> str | None:
    """The keyword (or keyword and the rest of the word, ``timeout 30``) that
    ``word`` was probably meant to be, among the keywords ``expected`` where it
    stands; ``None`` when none is close."""
    kws = sorted(set(expected))
    if not kws or word in kws:
        return None
    long = LONG_FORMS.get(word) or LONG_FORMS.get(word.lower())
    if long is not None and long in kws:
        return long
    upper = {k.lower(): k for k in kws}
    if word.lower() in upper:
        return upper[word.lower()]
    # a keyword run into what follows it: `timeout30`, `prewe_have_ball`
    glued = [k for k in kws if len(word) > len(k) and word.startswith(k)]
    if glued:
        k = max(glued, key=len)
        rest = word[len(k):].lstrip("_")
        if rest:
            return f"{k} {rest}"
    close = difflib.get_close_matches(word.lower(), list(upper), n=1, cutoff=0.7)
    return upper[close[0]] if close else None
