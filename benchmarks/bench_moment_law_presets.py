"""Benchmark: every preset with the exact moment law (its default) against the regularised tanh law.

For each preset, in one process and in the order exact, tanh, tanh, exact (``--repeats 2``, so
that a drift of the machine's load hits both laws alike), one ``eulerdisk.simulate()`` call per law
(kernels warm: a short run of each law first): the whole call's wall time, the integration's
(``summary['wall_s']``), the rhs evaluations and steps, the moment events, the end time and status.
Prints a Markdown table (best wall of the repeats) and the ratio tanh / exact of the walls.

    python benchmarks/bench_moment_law_presets.py | tee benchmarks/MOMENT_LAW_PRESETS_RESULTS.md
    python benchmarks/bench_moment_law_presets.py --presets pseudosteady nonsteady --repeats 1
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings

import eulerdisk
from eulerdisk.config import ThinPlateWarning

PRESETS = ("pseudosteady", "pseudosteady-soft", "nonsteady", "quarter", "toy")
LAWS = ("exact", "tanh")


def one_run(cfg) -> dict:
    """One ``simulate()`` call and what the table prints."""
    w0 = time.perf_counter()
    r = eulerdisk.simulate(cfg)
    wall = time.perf_counter() - w0
    s = r.summary
    return {"wall": wall, "integration": s["wall_s"], "rhs": s["rhs_evaluations"], "steps": s["steps"],
            "events": s.get("n_moment_events") or 0, "t_end": s["t_final_s"], "status": r.status,
            "method": s["method"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--presets", nargs="+", default=list(PRESETS), choices=PRESETS)
    ap.add_argument("--repeats", type=int, default=2, help="runs per law and preset (order exact, tanh, tanh, exact)")
    args = ap.parse_args()
    warnings.simplefilter("ignore", ThinPlateWarning)
    print("# Every preset: the exact moment law (the presets' default) against tanh (eps = 1e-5 rad/s)")
    print()
    print(f"- command: `python benchmarks/bench_moment_law_presets.py`; {time.strftime('%a %b %d %H:%M:%S %Z %Y')}; "
          f"eulerdisk {eulerdisk.__version__}, Python {sys.version.split()[0]}, {os.cpu_count()} cores; "
          f"load average before {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print()
    print("| preset | law | method | status | t_end [s] | rhs evaluations | steps | moment events | "
          "integration [s] | whole simulate() [s] |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|")
    ratios = []
    for name in args.presets:
        base = eulerdisk.load_preset(name)
        for law in LAWS:  # warm-up: the kernels of both laws loaded (compiled on a first run)
            eulerdisk.simulate(base.replace({"dissipation.sgn": law, "run.t_end": min(0.05, base.run.t_end)}))
        order = [law for k in range(args.repeats) for law in (LAWS if k % 2 == 0 else LAWS[::-1])]
        best: dict[str, dict] = {}
        for law in order:
            got = one_run(base.replace({"dissipation.sgn": law}))
            if law not in best or got["wall"] < best[law]["wall"]:
                best[law] = got
        for law in LAWS:
            b = best[law]
            print(f"| {name} | {law} | {b['method']} | {b['status']} | {b['t_end']:.6f} | {b['rhs']} | {b['steps']} | "
                  f"{b['events']} | {b['integration']:.3f} | {b['wall']:.3f} |")
        ratios.append((name, best["tanh"]["integration"] / best["exact"]["integration"],
                       best["tanh"]["wall"] / best["exact"]["wall"]))
    print()
    print("Walls: best of the repeats. Ratio tanh / exact (> 1: the exact law is faster):")
    print()
    for name, ri, rw in ratios:
        print(f"- {name}: integration {ri:.2f}x, whole simulate() {rw:.2f}x")
    print()
    print(f"Load average after: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
