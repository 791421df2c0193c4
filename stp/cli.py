"""The ``stp`` command. Each subcommand lives in its own module and is imported only
when used, so that ``stp compile`` starts fast.

Exit codes: 0 success, 1 errors in the input, 2 usage errors (3 is reserved for
``stp lint``: the solver could not decide in time).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

__all__ = ["main", "SUBCOMMANDS"]

# name -> (module, help). Each module defines ``add_arguments(parser)`` and ``run(args) -> int``.
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "compile": ("stp.lang.cli_compile", "compile a playbook and print its IR"),
    "fmt": ("stp.lang.cli_fmt", "rewrite native playbooks in the canonical layout"),
    "lint": ("stp.checker.cli_lint", "check playbooks with z3 (overlaps, gaps, dead tactics...)"),
    "diff": ("stp.checker.cli_diff", "where the selected play changes between two playbook versions"),
    "sim": ("stp.sim.cli_sim", "run a simulated scenario headless"),
    "replay": ("stp.sim.cli_replay", "turn a recording into a self-contained HTML replay"),
    "agents": ("stp.runtime.cli_agents", "run a playbook with one process per agent over Zenoh"),
    "experiment": ("stp.experiments.cli", "the paper's attack experiment and other studies"),
    "demo": ("stp.demo", "the main demo (what `make run` shows)"),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = _Parser(prog="stp", description="Skills, Tactics and Plays toolkit")
    parser.add_argument("--version", action=_VersionAction, nargs=0,
                        help="show the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    # Only import the module of the chosen subcommand; the others get a stub parser.
    chosen = next((a for a in argv if not a.startswith("-")), None)
    modules = {}
    chosen_parser: argparse.ArgumentParser | None = None
    for name, (modname, help_text) in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        if name == chosen:
            mod = importlib.import_module(modname)
            _GLUE.get(name, _no_glue)(mod)
            mod.add_arguments(p)
            modules[name] = mod
            chosen_parser = p
    args, extra = parser.parse_known_args(argv)
    if extra:
        # a wrong argument of a subcommand: that subcommand's usage, not the top-level one
        (chosen_parser or parser).error(f"unrecognized arguments: {' '.join(extra)}")
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(modules[args.command].run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


def _no_glue(mod: object) -> None:
    """Most subcommands need nothing from above their package."""


def _glue_sim(mod: object) -> None:
    """``stp sim PLAYBOOK`` runs the playbook's agents, but the simulator never imports
    the runtime (DESIGN): the command glues them by handing the simulator's command
    the runtime's factory, imported only when a playbook is run."""

    def playbook_policy(path: str, playbook: str | None = None, **options: object) -> object:
        from stp.runtime.run import playbook_policy as factory

        return factory(path, playbook, **options)  # type: ignore[arg-type]

    mod.register_playbook_runner(playbook_policy)  # type: ignore[attr-defined]


_GLUE = {"sim": _glue_sim}
"""Subcommand -> what ``stp`` wires into its module before it runs."""


class _VersionAction(argparse.Action):
    """``--version``, looked up only when asked for (importlib.metadata costs ~40 ms
    at every start otherwise)."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        print(f"stp {_version()}")
        parser.exit()


def _version() -> str:
    """The installed distribution's version (the package's own when not installed)."""
    try:
        from importlib.metadata import PackageNotFoundError, version

        return version("stp-toolkit")
    except (ImportError, PackageNotFoundError):
        from stp import __version__

        return __version__


if __name__ == "__main__":
    raise SystemExit(main())
