"""A generated playbook of N Tech United-style plays for the checker benchmark
(``make bench``; documented in docs/checker.md, "Speed").

Each play has a possession term (``ourBall``, ``theirBall`` or ``looseBall``), a
zone term (the ball in a random rectangle of the 14 x 22 m MSL field, 2 to 7 m a
side, corners on a 0.5 m grid) and, in two plays of three, a robot count
(``n_own_active >= k``, k in 2..5). Plays are listed in a priority playbook with
MSLDefault as the default play. Seeded: the same N and seed give the same text.
"""

from __future__ import annotations

import random

__all__ = ["generate"]


def generate(n: int, seed: int = 1, variant: int = 0) -> str:
    """The native text of the generated playbook; ``variant`` > 0 changes every
    ``variant``-th play's zone (a second version, for ``stp diff``)."""
    rng = random.Random(seed)
    out = ['import "tu"', ""]
    names = []
    for i in range(n):
        poss = rng.choice(["ourBall", "theirBall", "looseBall"])
        w, h = rng.randint(4, 14) / 2, rng.randint(4, 14) / 2
        x0 = rng.randint(-14, int((7 - w) * 2)) / 2
        y0 = rng.randint(-22, int((11 - h) * 2)) / 2
        if variant and i % variant == 0:
            x0 = max(-7.0, x0 - 0.5)
        count = rng.random() < 2 / 3
        k = rng.randint(2, 5)
        name = f"Gen{i:04d}"
        names.append(name)
        out.append(f"zone Z{i:04d} = rect({{{x0}, {y0}}}, {{{x0 + w}, {y0 + h}}})")
        pre = f"{poss} && BALL_POS in Z{i:04d}" + (f" && n_own_active >= {k}" if count else "")
        out += [f"play {name} {{", f"  pre {pre}", f"  inv {poss}", "  robots 1..5",
                "  role 0 keeper: Goalkeeper", "  role 1 main: AttackerMain",
                "  role 2 left: AttackerAssist", "  role 3 right: AttackerAssist",
                "  role 4 back: Defender", "}", ""]
    out += ["playbook generated {", "  select priority", "  default MSLDefault"]
    out += [f"  play {nm}" for nm in names]
    out += ["}", ""]
    return "\n".join(out)
