"""Benchmark: sweep throughput with 1 and 2 local worker processes.

A sweep of 200 pseudosteady cases (16 s each, the paper's length) over Young's modulus
(20 values, geometric, 50-400 GPa) and the launch angle (10 values, 10-30 deg), every
variable kept on a 0.01 s grid.  Measured, in one run:

1. every case as a plain ``eulerdisk.simulate(cfg)`` call in this process (warm kernels):
   the baseline cost of the cases;
2. ``eulerdisk sweep``'s engine with 1 local worker process and with 2, in the order
   1, 2, 2, 1 (``--repeats 2``) so that a drift of the machine's load hits both alike: wall
   time from the call to the written ``sweep.nc`` and ``summary.csv`` (worker start-up,
   numba cache loading, every case written as it finishes, the final assembly all included).

Prints a Markdown report: every run, then cases per minute and parallel efficiency
``T1 / (2 T2)`` from the best run of each worker count, and the overhead per case of the
sweep over a plain ``simulate`` call.  Other jobs on the machine slow the runs down: the
CPU they used during each run (the machine's busy time from ``/proc/stat`` less this
process's and its workers') is printed with it, in cores.

    python benchmarks/bench_sweep.py | tee benchmarks/SWEEP_RESULTS.md
    python benchmarks/bench_sweep.py --quick      # 40 cases of 4 s
    python benchmarks/bench_sweep.py --sgn tanh   # the regularised moment law (the presets' before)
    python benchmarks/bench_sweep.py --rtol 1e-6 --atol 1e-8
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

import eulerdisk
from eulerdisk.sweeps import run_sweep
from eulerdisk.sweeps.spec import build_spec

TARGET_RATE = 150.0  # cases per minute with 2 workers
TARGET_EFFICIENCY = 0.90
TARGET_RATE_EXACT = 1500.0  # cases per minute with 2 workers, dissipation.sgn = exact (issue 12)


def make_spec(n_e: int, n_theta: int, t_end: float, extra: dict | None = None):
    """The benchmark's sweep; ``extra``: more ``section.field -> value`` overrides for every case."""
    grid = {"disk.youngs_modulus": {"geomspace": [50e9, 400e9, n_e]},
            "initial.theta0_deg": {"linspace": [10, 30, n_theta]}}
    return build_spec("pseudosteady", grid, overrides={"run.t_end": t_end, **(extra or {})}, dt=0.01)


def _busy_s() -> float:
    """CPU seconds the whole machine has been busy (Linux; 0 elsewhere)."""
    try:
        with open("/proc/stat") as fh:
            v = [int(x) for x in fh.readline().split()[1:]]
    except OSError:
        return 0.0
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def _own_s() -> float:
    r = [resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    return sum(x.ru_utime + x.ru_stime for x in r)


class OtherLoad:
    """Cores used by other processes while the ``with`` block runs."""

    def __enter__(self):
        self.t, self.busy, self.own = time.perf_counter(), _busy_s(), _own_s()
        return self

    def __exit__(self, *exc):
        wall = time.perf_counter() - self.t
        self.cores = max(0.0, (_busy_s() - self.busy) - (_own_s() - self.own)) / wall if wall > 0 else 0.0


def plain_simulate(spec) -> tuple[float, list[float], list[float]]:
    """Total wall of ``simulate`` over every case; per-case call walls and integrator walls."""
    eulerdisk.simulate(spec.cases[0].config.replace({"run.t_end": 0.01}))  # kernels loaded
    calls, integ = [], []
    for c in spec.cases:
        t0 = time.perf_counter()
        r = eulerdisk.simulate(c.config)
        calls.append(time.perf_counter() - t0)
        integ.append(r.summary["wall_s"])
    return sum(calls), calls, integ


def sweep_run(spec, workers: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as tmp:
        t0 = time.perf_counter()
        outcome = run_sweep(spec, Path(tmp) / "s", workers=workers, progress=False, echo=lambda m: None)
        total = time.perf_counter() - t0
        journal = [json.loads(x) for x in (Path(tmp) / "s" / "journal.jsonl").read_text().splitlines()]
        size = (Path(tmp) / "s" / "sweep.nc").stat().st_size
    done = [e for e in journal if e["event"] == "done"]
    start = next(e["time"] for e in journal if e["event"] == "run")
    first = min(e["time"] - e["elapsed_s"] for e in done)  # when the first case started on a worker
    assert outcome.n_run == len(spec.cases) and not outcome.interrupted
    return {
        "total": total,
        "exec": outcome.wall_s,
        "startup": first - start,
        "assembly": total - outcome.wall_s,
        "worker_case": statistics.fmean(e["elapsed_s"] for e in done),
        "statuses": dict(outcome.statuses),
        "nc_mb": size / 1e6,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="40 cases of 4 s")
    ap.add_argument("--repeats", type=int, default=2, help="runs per worker count (order 1, 2, 2, 1, ...)")
    ap.add_argument("--sgn", choices=("tanh", "exact"), default="exact",
                    help="dissipation.sgn of every case (default exact, the preset's)")
    ap.add_argument("--rtol", type=float, default=None, help="solver.rtol of every case (default: the preset's)")
    ap.add_argument("--atol", type=float, default=None, help="solver.atol of every case (default: the preset's)")
    args = ap.parse_args()
    n_e, n_theta, t_end = (8, 5, 4.0) if args.quick else (20, 10, 16.0)
    extra = {"dissipation.sgn": args.sgn}
    if args.rtol is not None:
        extra["solver.rtol"] = args.rtol
    if args.atol is not None:
        extra["solver.atol"] = args.atol
    spec = make_spec(n_e, n_theta, t_end, extra)
    n = len(spec.cases)
    c0 = spec.cases[0].config
    law = (f"`dissipation.sgn = {c0.dissipation.sgn}`"
           + (f" (width {c0.dissipation.sgn_width:g} rad/s)" if c0.dissipation.sgn != "exact" else "")
           + f", `solver.rtol = {c0.solver.rtol:g}`, `solver.atol = {c0.solver.atol:g}`"
           + (" (overridden)" if args.rtol is not None or args.atol is not None else " (the preset's)"))
    load_before = os.getloadavg()
    with OtherLoad() as base_load:
        base_total, calls, integ = plain_simulate(spec)
    order = [w for i in range(args.repeats) for w in ((1, 2) if i % 2 == 0 else (2, 1))]
    runs = []
    for w in order:
        with OtherLoad() as load:
            r = sweep_run(spec, w)
        runs.append((w, load.cores, r))
    one = min((r for w, _, r in runs if w == 1), key=lambda r: r["total"])
    two = min((r for w, _, r in runs if w == 2), key=lambda r: r["total"])

    mean_call = base_total / n
    rate1 = n / one["total"] * 60
    rate2 = n / two["total"] * 60
    eff = one["total"] / (2 * two["total"])
    eff_exec = one["exec"] / (2 * two["exec"])
    over1 = one["total"] / n - mean_call
    over1_exec = (one["exec"] - one["startup"]) / n - mean_call

    print("# Sweep benchmark (`benchmarks/bench_sweep.py`)")
    print()
    print(f"Law and tolerances (every case): {law}.")
    print()
    print(f"{n} pseudosteady cases of {t_end:g} s: `disk.youngs_modulus` geomspace 50-400 GPa ({n_e}) x "
          f"`initial.theta0_deg` linspace 10-30 deg ({n_theta}); every variable kept on a 0.01 s grid "
          f"({spec.n_t} points; `sweep.nc` {two['nc_mb']:.0f} MB). Statuses: "
          + ", ".join(f"{v} {k}" for k, v in sorted(two["statuses"].items())) + ".")
    print()
    print(f"Machine: {os.cpu_count()} cores, {platform.processor() or platform.machine()}, Python "
          f"{platform.python_version()}, eulerdisk {eulerdisk.__version__}. \"other jobs\": cores used by other "
          f"processes during the run (they compete with the workers).")
    print()
    print("| run | other jobs [cores] | wall [s] | cases / min | start-up [s] | final assembly [s] | "
          "worker time / case [s] |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| plain `simulate` loop, this process | {base_load.cores:.2f} | {base_total:.1f} | "
          f"{n / base_total * 60:.0f} | - | - | {mean_call:.3f} |")
    for w, load, r in runs:
        print(f"| sweep, {w} local worker{'s' if w > 1 else ''} | {load:.2f} | {r['total']:.1f} | "
              f"{n / r['total'] * 60:.0f} | {r['startup']:.1f} | {r['assembly']:.1f} | {r['worker_case']:.3f} |")
    print()
    print("From the best run of each worker count:")
    print()
    print("| measure | value | target |")
    print("|---|---:|---:|")
    print(f"| cases per minute, 2 workers | {rate2:.0f} | >= {TARGET_RATE:.0f} |")
    if args.sgn == "exact":
        print(f"| cases per minute, 2 workers, exact law (issue 12) | {rate2:.0f} | >= {TARGET_RATE_EXACT:.0f} |")
    print(f"| cases per minute, 1 worker | {rate1:.0f} | |")
    print(f"| parallel efficiency 1 -> 2 workers, T1 / (2 T2), whole sweep | {eff:.1%} | >= {TARGET_EFFICIENCY:.0%} |")
    print(f"| parallel efficiency, execution phase only (no final assembly) | {eff_exec:.1%} | |")
    print(f"| overhead per case, 1-worker sweep vs plain `simulate` (everything) | {over1 * 1e3:+.1f} ms "
          f"({over1 / mean_call:+.1%}) | |")
    print(f"| overhead per case, 1-worker sweep vs plain `simulate` (steady state: no start-up, no assembly) | "
          f"{over1_exec * 1e3:+.1f} ms ({over1_exec / mean_call:+.1%}) | |")
    print(f"| mean `simulate` call / integrator time per case | {mean_call:.3f} s / {statistics.fmean(integ):.3f} s "
          f"| |")
    print()
    ok = rate2 >= TARGET_RATE and eff >= TARGET_EFFICIENCY
    print(f"Targets {'met' if ok else 'NOT met'}: {rate2:.0f} cases/min (>= {TARGET_RATE:.0f}), efficiency "
          f"{eff:.1%} (>= {TARGET_EFFICIENCY:.0%}).")
    if args.sgn == "exact":
        print()
        print(f"Issue 12 target (exact law, {c0.solver.rtol:g} / {c0.solver.atol:g}) "
              f"{'met' if rate2 >= TARGET_RATE_EXACT else 'NOT met'}: {rate2:.0f} cases/min with 2 workers "
              f"(>= {TARGET_RATE_EXACT:.0f}; {rate2 / TARGET_RATE_EXACT:.2f} of it).")
    load_after = os.getloadavg()
    print()
    print("Load average (1, 5, 15 min), `os.getloadavg()`: before "
          + ", ".join(f"{x:.2f}" for x in load_before) + "; after " + ", ".join(f"{x:.2f}" for x in load_after)
          + ".")
    return 0


if __name__ == "__main__":
    sys.exit(main())
