"""``stp experiment attacks|merge|replay|robustness|adapt``.

- ``attacks [--attacks 60] [--zones 1 2] [--seed S] [--jobs J] [--out DIR]
  [--backend local|ray] [--shard K/N] [--config FILE] [--set KEY=VALUE]...
  [--allow-unverified]``: the paper's Section 5 experiment (resumable).
- ``merge DIR... --out OUT``: join shard folders.
- ``replay DIR --attack N [--zone Z] [--arm stp|default]``: an HTML replay and PNG
  of one stored attack.
- ``robustness`` and ``adapt``: the studies beyond the paper
  (:mod:`stp.experiments.robustness`, :mod:`stp.experiments.adapt`).

Exit codes: 0 done, 1 lint errors or bad input, 2 usage, 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from stp.errors import ConfigError

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the subcommands."""
    sub = parser.add_subparsers(dest="experiment", metavar="STUDY", required=True,
                                parser_class=type(parser))
    a = sub.add_parser("attacks", help="the paper's Section 5 experiment")
    _common(a)
    a.add_argument("--out", default="experiment-out", help="results folder (default: %(default)s)")
    a.add_argument("--shard", default=None, metavar="K/N", help="run share K of N of the attacks")
    m = sub.add_parser("merge", help="join shard folders into one result")
    m.add_argument("dirs", nargs="+", metavar="DIR")
    m.add_argument("--out", required=True)
    r = sub.add_parser("replay", help="re-run one stored attack as an HTML replay and PNG")
    r.add_argument("dir", metavar="DIR")
    r.add_argument("--attack", type=int, required=True)
    r.add_argument("--zone", type=int, default=None, help="default: the first zone")
    r.add_argument("--arm", choices=("stp", "default"), default=None,
                   help="default: both arms")
    r.add_argument("--out", default=None, help="default: DIR/replays")
    rb = sub.add_parser("robustness", help="sensing noise, latency and packet loss sweeps")
    _common(rb, attacks=20)
    rb.add_argument("--out", default="robustness-out")
    rb.add_argument("--loss", type=float, nargs="+", default=[0.0, 0.2, 0.4])
    rb.add_argument("--noise", type=float, nargs="+", default=[1.0, 3.0])
    rb.add_argument("--latency", type=float, nargs="+", default=[0.05])
    ad = sub.add_parser("adapt", help="play-weight adaptation against a fixed opponent")
    _common(ad, attacks=200)
    ad.add_argument("--out", default="adapt-out")


def _common(p: argparse.ArgumentParser, attacks: int = 60) -> None:
    from stp.experiments.executor import BACKENDS, default_jobs

    p.add_argument("--attacks", type=int, default=None,
                   help=f"attacks per zone and arm (default {attacks})")
    p.set_defaults(default_attacks=attacks)
    p.add_argument("--zones", type=int, nargs="+", default=None, help="default: 1 2")
    p.add_argument("--seed", type=int, default=None, help="default: 0")
    p.add_argument("--jobs", type=int, default=default_jobs(),
                   help="worker processes (default: the CPUs this process may use)")
    p.add_argument("--backend", choices=BACKENDS, default="local")
    p.add_argument("--config", default=None, help="a JSON file of settings")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="a setting (repeatable), e.g. --set packet_loss=0.2")
    p.add_argument("--allow-unverified", action="store_true",
                   help="run even if the playbooks have lint errors")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _config(args: argparse.Namespace) -> Any:
    from stp.experiments.config import AttackConfig, apply_sets

    base: dict[str, Any] = AttackConfig().to_json()
    base["attacks"] = args.default_attacks
    if args.config:
        try:
            loaded = json.loads(Path(args.config).read_text(encoding="utf-8"))
        except OSError as exc:
            raise ConfigError(f"{args.config}: cannot read ({exc.strerror})") from None
        except json.JSONDecodeError as exc:
            raise ConfigError(f"{args.config}:{exc.lineno}:{exc.colno}: not JSON ({exc.msg})"
                              ) from None
        if not isinstance(loaded, dict):
            raise ConfigError(f"{args.config}: expected a JSON object of settings")
        base.update(loaded)
    base = apply_sets(base, args.sets)
    for key in ("attacks", "zones", "seed"):
        v = getattr(args, key)
        if v is not None:
            base[key] = v
    return AttackConfig.from_json(base)


def run(args: argparse.Namespace) -> int:
    """Run the chosen study."""
    try:
        return _run(args)
    except ConfigError as exc:
        print(f"stp experiment: {exc}", file=sys.stderr)
        return 1


def _run(args: argparse.Namespace) -> int:
    from stp.experiments import driver

    if args.experiment == "merge":
        s = driver.merge([Path(d) for d in args.dirs], Path(args.out))
        _print_done(s)
        return 0
    if args.experiment == "replay":
        return _replay(args)
    if args.jobs < 1:
        raise ConfigError(f"--jobs must be at least 1, got {args.jobs}")
    cfg = _config(args)
    if args.experiment == "attacks":
        shard = driver.parse_shard(args.shard) if args.shard else driver.Shard()
        s = driver.run_attacks(cfg, Path(args.out), jobs=args.jobs, backend=args.backend,
                               shard=shard, allow_unverified=args.allow_unverified,
                               progress=not args.quiet)
        _print_done(s)
        return 0
    if args.experiment == "robustness":
        from stp.experiments.robustness import run_robustness

        out = run_robustness(cfg, Path(args.out), jobs=args.jobs, backend=args.backend,
                             losses=args.loss, noises=args.noise, latencies=args.latency,
                             progress=not args.quiet)
        print(f"robustness report: {out}")
        return 0
    from stp.experiments.adapt import run_adapt

    out = run_adapt(cfg, Path(args.out), jobs=args.jobs, progress=not args.quiet)
    print(f"adaptation report: {out}")
    return 0


def _print_done(s: Any) -> None:
    from stp.experiments.report import headline

    rate = s.sim_s / s.wall_s if s.wall_s > 0 else 0.0
    print(f"{s.ran} attacks run, {s.already} already stored, in {s.wall_s:.1f} s "
          f"({s.ran / s.wall_s if s.wall_s else 0:.1f} attacks/s, {rate:.0f} simulated s per s)")
    if s.doc is None:
        print(f"shard stored in {s.out}; join the shards with `stp experiment merge`")
        return
    for line in headline(s.doc):
        print("  " + line)
    print(f"report: {s.out / 'report.md'} (and report.html, results.json, attacks.csv, "
          "fig5.png, fig4.png)")


def _replay(args: argparse.Namespace) -> int:
    from stp.experiments.config import AttackConfig
    from stp.experiments.replays import write_replay
    from stp.experiments.store import STORE_NAME, Store

    d = Path(args.dir)
    with Store.open_existing(d / STORE_NAME) as store:
        cfg = AttackConfig.from_json(store.config_json)
        rows = {(r.zone, r.attack, r.arm): r for r in store.results()}
    zone = args.zone if args.zone is not None else cfg.zones[0]
    arms = [args.arm] if args.arm else ["stp", "default"]
    out = Path(args.out) if args.out else d / "replays"
    for arm in arms:
        if (zone, args.attack, arm) not in rows:
            raise ConfigError(f"{d}: no stored attack {args.attack} of zone {zone} ({arm})")
        for p in write_replay(cfg, out, zone, args.attack, arm):
            print(p)
    return 0
