"""Benchmark: case A (the paper's pseudosteady spin, 16 s) on a table that lets the disk slip, lift off
and land (``contact.model = "coulomb"``, ``mu = 0.3``) against the same disk rolling, for the paraboloid
(the symbolic route's generated kernels, ``core.contact``) and the free plate's 7 coordinates (the
floating frame, ``core.modal_contact``), side by side in one process.

For each case: the wall time of ``eulerdisk.simulate`` (the integration through every transition and
the result's variables; compilation excluded: each route is first run for 0.2 s with ``mu = 0.05``,
which slides, sticks and slips again, so that every kernel it calls is compiled), the rhs evaluations,
the wall time per evaluation, and what the run found: the first slip, the time spent sliding, the
least normal force after the start, flights. Every run uses ``dissipation.sgn = "tanh"`` (the
free-plate run's moment law) and the free plate starts on its steady travelling wave
(``initial.modal_start = "steady"``).

    .venv/bin/python benchmarks/bench_modes_contact.py        # ~5 minutes; prints a Markdown table
"""

from __future__ import annotations

import time

import numpy as np

from eulerdisk import simulate
from eulerdisk._presets import load_preset

BASE = {"dissipation.sgn": "tanh"}
FREE = {"model.basis": "free-plate", "initial.modal_start": "steady"}
COULOMB = {"contact.model": "coulomb", "contact.mu": 0.3}
CASES = {
    "paraboloid, rolling": {},
    "paraboloid, coulomb mu 0.3": COULOMB,
    "free plate (7), rolling": FREE,
    "free plate (7), coulomb mu 0.3": {**FREE, **COULOMB},
}


def _cfg(changes: dict):
    return load_preset("pseudosteady").replace({**BASE, **changes})


def main() -> None:
    for changes in ({**COULOMB, "contact.mu": 0.05, "run.t_end": 0.2},
                    {**FREE, **COULOMB, "contact.mu": 0.05, "run.t_end": 0.2}, FREE | {"run.t_end": 0.2},
                    {"run.t_end": 0.2}):
        simulate(_cfg(changes))  # compile what each route calls
    rows = []
    for name, changes in CASES.items():
        cfg = _cfg(changes)
        t0 = time.perf_counter()
        res = simulate(cfg)
        wall = time.perf_counter() - t0
        s = res.summary
        ds = res.dataset
        t = ds["t"].values
        N = ds["normal_force"].values[t > 2.0]
        n_rhs = int(s["rhs_evaluations"])
        rows.append((name, wall, n_rhs, 1e6 * wall / n_rhs, s.get("slip_onset_s"), s.get("time_sliding_s") or 0.0,
                     float(np.min(N)), s.get("time_in_flight_s") or 0.0, s["theta_final_deg"], s["status"]))
    base = {r[0].split(",")[0]: r[1] for r in rows if r[0].endswith("rolling")}
    print("| case | wall [s] | x its rolling run | rhs evaluations | wall per evaluation [us] | first slip [s] | "
          "sliding [s] | least N after 2 s [N] | flight [s] | theta(16 s) [deg] | status |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, wall, n_rhs, per, slip, sliding, nmin, flight, theta, status in rows:
        ratio = wall / base[name.split(",")[0]]
        slip_s = f"{slip:.3f}" if slip is not None else "-"
        print(f"| {name} | {wall:.2f} | {ratio:.2f} | {n_rhs} | {per:.2f} | {slip_s} | {sliding:.2f} | {nmin:.1f} | "
              f"{flight:.3g} | {theta:.4f} | {status} |")


if __name__ == "__main__":
    main()
