"""The main demo (``make run`` / ``stp demo``).

1. Compile every shipped playbook (every dialect; found by :mod:`stp.shipped`, so
   from any folder and after a non-editable install) and print a short summary of
   each file (its own plays and tactics, not those of the vocabularies it imports)
   and of each play: its precondition, robot range and roles.
2. Run the paper's attack scenario from zone 1 in the simulator and write a
   recording, a Fig. 4 style snapshot and a self-contained HTML replay to ``out/``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_arguments", "run", "summarise_play", "shipped_playbooks"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``stp demo``."""
    parser.add_argument("--playbooks", default=None, metavar="FOLDER",
                        help="compile the playbooks in FOLDER instead of the shipped ones")
    parser.add_argument("--out", default="out", help="folder for the simulation's files")
    parser.add_argument("--no-sim", action="store_true", help="only compile, do not simulate")
    parser.add_argument("--seed", type=int, default=1, help="seed of the simulated attack")


def shipped_playbooks(folder: Path | None = None) -> list[Path]:
    """Every playbook file under ``folder`` (default: the shipped playbooks), sorted;
    a ``.ply`` that a ``.plb`` in the same folder lists is still compiled on its own."""
    from stp.shipped import shipped_playbook_files

    return shipped_playbook_files(folder)


def _own(items: tuple[object, ...], path: Path) -> list[object]:
    """The items (plays, tactics) written in ``path`` itself, not in its imports."""
    return [x for x in items if getattr(x, "span", None) is not None
            and Path(x.span.file) == path]  # type: ignore[attr-defined]


def summarise_play(play: object) -> str:
    """One play in a few lines: name, precondition, robots, roles in priority order."""
    from stp.lang import ir
    from stp.lang.ir.printer import print_expr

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


def _compile_all(folder: Path | None) -> int:
    from stp.errors import ConfigError
    from stp.lang.loader import compile_file
    from stp.shipped import shipped_playbooks_dir

    try:
        root = shipped_playbooks_dir() if folder is None else folder
    except ConfigError as exc:
        print(f"stp demo: error: {exc}", file=sys.stderr)
        return 1
    if not root.is_dir():
        print(f"stp demo: error: {root}: no such folder", file=sys.stderr)
        return 1
    files = shipped_playbooks(root)
    if not files:
        print(f"stp demo: error: no playbooks found under {root}/", file=sys.stderr)
        return 1
    failures = 0
    n_plays = 0
    for path in files:
        result = compile_file(path)
        # a .plb lists plays of other files: then its plays are those it lists
        own = _own(result.plays, path) or list(result.plays)
        own_tactics = _own(result.tactics, path)
        status = "ok" if result.ok else "FAILED"
        shown = path.relative_to(root.parent) if folder is None else path
        print(f"{shown} [{result.dialect}] {status}: {len(own)} play(s), "
              f"{len(own_tactics)} tactic(s) of its own")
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
    rc = _compile_all(None if args.playbooks is None else Path(args.playbooks))
    if rc and args.playbooks is None:  # the shipped playbooks must compile; say so, run on
        print("stp demo: error: a shipped playbook failed to compile", file=sys.stderr)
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
