"""The main demo (``make run`` / ``stp demo``).

1. Compile every shipped playbook under ``playbooks/`` (every dialect) and print a
   short summary of each play: its precondition, robot range and roles.
2. Run the paper's attack scenario from zone 1 in the simulator and write a
   recording, a Fig. 4 style snapshot and a self-contained HTML replay to ``out/``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_arguments", "run", "summarise_play", "shipped_playbooks"]

_EXTENSIONS = (".stp", ".tu", ".cmd", ".ply", ".plb")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``stp demo``."""
    parser.add_argument("--playbooks", default="playbooks", help="folder of shipped playbooks")
    parser.add_argument("--out", default="out", help="folder for the simulation's files")
    parser.add_argument("--no-sim", action="store_true", help="only compile, do not simulate")
    parser.add_argument("--seed", type=int, default=1, help="seed of the simulated attack")


def shipped_playbooks(folder: Path) -> list[Path]:
    """Every playbook file under ``folder``, sorted; a ``.ply`` that a ``.plb`` in the
    same folder lists is still compiled on its own."""
    return sorted(p for p in folder.rglob("*") if p.suffix in _EXTENSIONS and p.is_file())


def summarise_play(play: object) -> str:
    """One play in a few lines: name, precondition, robots, roles in priority order."""
    from stp.lang import ir
    from stp.lang.printer import print_expr

    assert isinstance(play, ir.Play)
    roles = ", ".join(
        f"{r.index}:{r.role_type or (r.tactics[0].tactic if r.tactics else r.name)}"
        + (f"@{r.pinned_robot}" if r.pinned_robot is not None else "")
        for r in play.roles
    )
    timeout = "none" if play.timeout_s is None else f"{float(play.timeout_s):g} s"
    return (
        f"  play {play.name}: robots {play.min_robots}..{play.max_robots}, timeout {timeout}, "
        f"weight {float(play.weight):g}\n"
        f"    pre  {print_expr(play.precondition)}\n"
        f"    inv  {print_expr(play.invariant)}\n"
        f"    roles {roles}"
    )


def _compile_all(folder: Path) -> int:
    from stp.lang.loader import compile_file

    files = shipped_playbooks(folder)
    if not files:
        print(f"no playbooks found under {folder}/", file=sys.stderr)
        return 1
    failures = 0
    n_plays = 0
    for path in files:
        result = compile_file(path)
        own = [p for p in result.plays if p.span is None or p.span.file == str(path)] or list(
            result.plays
        )
        status = "ok" if result.ok else "FAILED"
        print(f"{path} [{result.dialect}] {status}: {len(own)} play(s), "
              f"{len(result.tactics)} tactic(s)")
        if not result.ok:
            failures += 1
            print(result.render_diagnostics(), file=sys.stderr)
            continue
        for play in own:
            n_plays += 1
            print(summarise_play(play))
    print(f"\ncompiled {len(files) - failures}/{len(files)} files, {n_plays} plays")
    return 1 if failures else 0


def run(args: argparse.Namespace) -> int:
    """Run the demo; exit code 0 when everything compiled and simulated."""
    print("== 1. Compiling the shipped playbooks ==\n")
    rc = _compile_all(Path(args.playbooks))
    if args.no_sim:
        return rc
    print("\n== 2. Simulating the paper's attack from zone 1 ==\n")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from stp.cli import main as stp_main

    sim_rc = stp_main([
        "sim", "--scenario", "attack", "--zone", "1", "--seed", str(args.seed),
        "--duration", "30", "--record", str(out / "attack.rec"),
        "--png", str(out / "attack.png"), "--html", str(out / "attack.html"),
    ])
    if sim_rc == 0:
        print(f"\nwrote {out}/attack.rec, {out}/attack.png and {out}/attack.html "
              "(open the HTML file in a browser to watch the run)")
    return rc or sim_rc
