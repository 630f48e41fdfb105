"""Benchmark: case A (the paper's pseudosteady spin, 16 s) with 1 (the paraboloid), 3, 5 and 7
free-plate coordinates, side by side in one process (issue 9's speed item).

For each basis: the wall time of ``eulerdisk.simulate`` (the integration and the result's variables,
compilation excluded: each basis is run once before it is timed), the rhs evaluations, the wall time
per evaluation, and the cost of one right-hand side alone (a compiled loop of ``core.modal.rhs``
over 20 000 calls, best of 5; the paraboloid both through its generated kernel ``core.integrate.rhs``
and as one shape of the floating-frame assembly). Every run uses ``dissipation.sgn = "tanh"`` (the
free-plate run's law). Targets (issue 9): 7 coordinates at most 8x the paraboloid's wall time, and the
cost per evaluation growing no faster than k^2.

    .venv/bin/python benchmarks/bench_modes.py        # ~1 minute; prints a Markdown table
"""

from __future__ import annotations

import math
import time

import numba
import numpy as np

from eulerdisk import simulate
from eulerdisk._presets import load_preset
from eulerdisk.basis import build_basis, kernel_parameters
from eulerdisk.config import parameter_vector
from eulerdisk.core import integrate as CI
from eulerdisk.core import modal as KM
from eulerdisk.simulation import initial_state

CASES = {
    "paraboloid (1)": {},
    "free plate (3)": {"model.basis": "free-plate", "model.n_modes": 2},
    "free plate (5)": {"model.basis": "free-plate", "model.n_modes": 3},
    "free plate (7)": {"model.basis": "free-plate", "model.n_modes": 4},
}
CALLS = 20_000


@numba.njit(cache=False)
def _loop_modal(y, pm, shapes, n):
    dy = np.empty_like(y)
    info = np.empty(KM.N_INFO)
    acc = 0.0
    for i in range(n):
        y[3] += 1e-12 * (i % 2)  # a different state each call: nothing hoisted
        KM.rhs(y, pm, shapes, dy, info)
        acc += dy[3]
    return acc


@numba.njit(cache=False)
def _loop_generated(y, p, n):
    dy = np.empty_like(y)
    acc = 0.0
    for i in range(n):
        y[3] += 1e-12 * (i % 2)
        CI.rhs(y, p, False, dy)
        acc += dy[3]
    return acc


def _best(fun, repeats=5):
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fun()
        best = min(best, time.perf_counter() - t0)
    return best


def _cost_modal(cfg) -> float:
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    y0 = initial_state(cfg.replace({"model.basis": "paraboloid", "model.n_modes": None, "model.rigid": True}))
    k = basis.k
    y = np.zeros(KM.n_state(k))
    y[:5] = y0[:5]
    y[5 + k:8 + k] = y0[6:9]
    _loop_modal(y.copy(), pm, basis.shapes, 10)
    return _best(lambda: _loop_modal(y.copy(), pm, basis.shapes, CALLS)) / CALLS


def main() -> int:
    base = load_preset("pseudosteady").replace({"dissipation.sgn": "tanh"})
    rows = []
    for label, ch in CASES.items():
        cfg = base.replace(ch)
        simulate(cfg.replace({"run.t_end": 0.01}))  # compiled and cached before timing
        t0 = time.perf_counter()
        r = simulate(cfg)
        wall = time.perf_counter() - t0
        k = 1 if not ch else build_basis(cfg).k
        rows.append((label, k, wall, r.summary["rhs_evaluations"], r.summary["theta_final_deg"], _cost_modal(cfg)))
    p = parameter_vector(base)
    y = initial_state(base)
    _loop_generated(y.copy(), p, 10)
    generated = _best(lambda: _loop_generated(y.copy(), p, CALLS)) / CALLS
    w1, c1 = rows[0][2], rows[0][5]
    print(f"case A (pseudosteady, 16 s, sgn = tanh); one rhs of the paraboloid's generated kernel: "
          f"{1e6 * generated:.2f} us\n")
    print("| basis (coordinates k) | wall [s] | x paraboloid | rhs evaluations | wall per evaluation [us] | "
          "one rhs (floating frame) [us] | x paraboloid's | k^2 | theta(16 s) [deg] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, k, wall, evals, theta, cost in rows:
        print(f"| {label} | {wall:.2f} | {wall / w1:.2f} | {evals} | {1e6 * wall / evals:.2f} | "
              f"{1e6 * cost:.2f} | {cost / c1:.2f} | {k * k} | {theta:.4f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
