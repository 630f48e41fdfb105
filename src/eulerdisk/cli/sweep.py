"""``eulerdisk sweep`` and ``eulerdisk sweep-plot``.

::

    eulerdisk sweep SWEEP.toml [--out DIR] [--workers N | --scheduler ADDRESS] [--resume | --force]
    eulerdisk sweep-plot DIR --x FIELD --y FIELD --color METRIC [--where FIELD=VALUE] [--out PNG]

Exit status: 0 when every case has a result, 1 when some case's status is ``failed`` (the
others are still written), 2 for bad input (one line naming the field and the allowed
range, before anything runs), 130 / 143 / 129 when stopped by SIGINT / SIGTERM / SIGHUP (the
finished cases are kept: rerun with ``--resume``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from eulerdisk.cli.common import EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK
from eulerdisk.config import ConfigError


def register(subparsers) -> None:
    """Add the ``sweep`` and ``sweep-plot`` subcommands."""
    s = subparsers.add_parser(
        "sweep", help="run a parameter sweep (grid, explicit cases or Latin hypercube) locally or on a Dask cluster",
        description="Run every case of SWEEP.toml; write DIR/sweep.nc (dims case x t), DIR/summary.csv (and the same "
                    "table typed as DIR/summary.parquet) and one file per case as it finishes.  See "
                    "examples/sweep_*.toml.")
    s.add_argument("sweep_file", metavar="SWEEP.toml")
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<sweep file name>)")
    where = s.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="local worker processes (default: every core; 0: in this process)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on an existing dask.distributed cluster, e.g. tcp://127.0.0.1:8786")
    again = s.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="finish the sweep in DIR: run only the missing cases")
    again.add_argument("--force", action="store_true", help="start over: remove an earlier sweep's files from DIR")
    s.add_argument("--dry-run", action="store_true", help="validate every case, list them, run nothing")
    s.add_argument("--quiet", action="store_true", help="no progress bar or summary line")
    s.set_defaults(func=run_sweep_command)

    p = subparsers.add_parser("sweep-plot", help="map a summary metric over two swept fields (PNG)",
                              description="Draw METRIC (a summary field such as t_final_s, max_friction_ratio, "
                                          "contact_lost_at_s or status) over the swept fields --x and --y.")
    p.add_argument("dir", metavar="DIR", help="a sweep's output folder")
    p.add_argument("--x", required=True, metavar="FIELD")
    p.add_argument("--y", required=True, metavar="FIELD")
    p.add_argument("--color", required=True, metavar="METRIC")
    p.add_argument("--where", action="append", metavar="FIELD=VALUE",
                   help="keep the cases with this value of another swept field (repeatable)")
    p.add_argument("--out", metavar="PNG", help="the PNG to write (default DIR/map_<METRIC>.png)")
    p.add_argument("--logx", action="store_true", default=None, help="logarithmic x axis (default: as swept)")
    p.add_argument("--logy", action="store_true", default=None, help="logarithmic y axis (default: as swept)")
    p.add_argument("--logcolor", action="store_true", help="logarithmic colour scale")
    p.set_defaults(func=run_sweep_plot_command)


def _say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_sweep_command(args) -> int:
    """``eulerdisk sweep``."""
    import time

    from eulerdisk.sweeps import SweepError, run_sweep
    from eulerdisk.sweeps.spec import check_startable, describe, load_sweep

    if args.workers is not None and args.workers < 0:
        raise ConfigError("--workers", f"{args.workers} is out of range; allowed: an integer >= 0 "
                                       f"(0: run the cases in this process)")
    spec = load_sweep(args.sweep_file)
    for w in spec.warnings:
        _say(f"eulerdisk: warning: {w}")
    if args.dry_run:
        check_startable(spec)
        for c in spec.cases:
            print(f"case {c.index:6d} [{c.origin}] {describe(c.values, limit=400)}  sha256 {c.sha256[:12]}")
        print(f"{len(spec.cases)} cases valid; {spec.n_t} time points every {spec.dt:g} s, "
              f"{len(spec.variables)} variables")
        return EXIT_OK
    out = Path(args.out) if args.out else Path("out") / Path(args.sweep_file).stem
    t0 = time.perf_counter()
    try:
        outcome = run_sweep(spec, out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                            force=args.force, progress=not args.quiet, echo=_say)
    except SweepError as err:
        _say(f"eulerdisk: error: {err}; the finished cases are kept in {out} (--resume continues)")
        return EXIT_FAILED
    wall = time.perf_counter() - t0
    counts = ", ".join(f"{v} {k}" for k, v in sorted(outcome.statuses.items(), key=lambda kv: -kv[1]))
    if outcome.interrupted:
        _say(f"eulerdisk: interrupted: {outcome.n_finished} of {outcome.n_cases} cases done; partial results in "
             f"{out} (status pending for the others); rerun with --resume to finish")
        return EXIT_INTERRUPTED
    if not args.quiet:
        rate = outcome.n_run / outcome.wall_s * 60 if outcome.n_run and outcome.wall_s > 0 else 0.0
        skipped = f", {outcome.n_skipped} already done" if outcome.n_skipped else ""
        print(f"sweep: {outcome.n_cases} cases ({counts}){skipped}; ran {outcome.n_run} on {outcome.executor} "
              f"in {wall:.1f} s ({rate:.0f} cases/min)")
        print(f"wrote {outcome.paths['dataset']}, {outcome.paths['table']}, {outcome.paths['parquet']}")
    if outcome.n_failed:
        _say(f"eulerdisk: {outcome.n_failed} of {outcome.n_cases} cases failed (status failed; messages in "
             f"{outcome.paths['table']}); the other cases are complete")
        return EXIT_FAILED
    return EXIT_OK


def run_sweep_plot_command(args) -> int:
    """``eulerdisk sweep-plot``."""
    from eulerdisk.sweeps.plot import plot_map

    path = plot_map(args.dir, args.x, args.y, args.color, out=args.out, where=args.where, logx=args.logx,
                    logy=args.logy, logcolor=args.logcolor)
    print(f"wrote {path}")
    return EXIT_OK
