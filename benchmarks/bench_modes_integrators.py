"""Benchmark: the free plate's modes integrated by DOP853 and by Radau, against their quasi-static
reduction, side by side in one process.

Two disks, each for ``--t-end`` seconds (default 2 s) of rolling (``contact.model = "rolling"``, the
smooth moment law ``tanh``: what the integrated modes take):

- the paper's steel disk (case A, 7 coordinates: modes up to 1.3 kHz, 15x its rolling at t = 0), where
  DOP853 is `auto`'s choice;
- the toy (7 coordinates, modes at 11.8-44.8 kHz, 1620x its rolling), where `auto` reduces the modes:
  DOP853's step is held at ``h omega < 3.3`` by the fastest mode (~12 us), Radau's follows the motion
  once the start's free vibration has decayed.

For each method: ``eulerdisk.simulate``'s wall time (compilation excluded: a short run of each first;
the best of ``--repeats``), its accepted steps and rhs evaluations, and the ratio to the quasi-static
reduction's wall time (the naive baseline here is the other integrator: the same equations stepped
explicitly). The largest difference of the modal coordinates from DOP853's, over the run's second half,
says what each route gives for its cost.

    .venv/bin/python benchmarks/bench_modes_integrators.py               # ~1-2 minutes
    .venv/bin/python benchmarks/bench_modes_integrators.py --t-end 0.5   # quicker
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from eulerdisk import simulate
from eulerdisk._presets import load_preset

ROLLING = {"model.basis": "free-plate", "contact.model": "rolling", "dissipation.sgn": "tanh"}
#: the paper's case A and the toy (with its rolling resistance: the integrated modes take it)
DISKS = ("pseudosteady", "toy")
METHODS = ("dop853", "radau", "quasistatic")


def _config(preset: str, t_end: float):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the toy's ThinPlateWarning
        return load_preset(preset).replace({**ROLLING, "run.t_end": t_end,
                                            "run.output_dt": min(1e-3, t_end / 200)})


def _run(cfg):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        res = simulate(cfg)
        return res, time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    warnings.simplefilter("ignore")  # the toy's ThinPlateWarning on every replace
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=2.0, help="seconds of rolling per run (default 2)")
    ap.add_argument("--repeats", type=int, default=2, help="timed runs of each method; the best is shown")
    a = ap.parse_args(argv)
    print("| disk | method | simulate [s] | x quasistatic | steps | rhs evaluations | max dq / max q vs dop853 |")
    print("|---|---|---|---|---|---|---|")
    for preset in DISKS:
        cfg = _config(preset, a.t_end)
        for m in METHODS:  # compiled and cached before timing
            _run(_config(preset, 0.01).replace({"solver.method": m}))
        results, walls = {}, {}
        for _ in range(a.repeats):
            for m in METHODS:  # interleaved, so that the machine's drift touches each alike
                res, wall = _run(cfg.replace({"solver.method": m}))
                results[m] = res
                walls[m] = min(walls.get(m, np.inf), wall)
        ref = results["dop853"].dataset
        names = ref.attrs["basis_coordinates"].split()
        late = ref["t"].values > 0.5 * a.t_end
        scale = max(np.max(np.abs(ref[n].values[late])) for n in names)
        for m in METHODS:
            ds = results[m].dataset
            dq = max(np.max(np.abs(ds[n].values[late] - ref[n].values[late])) for n in names) / scale
            s = results[m].summary
            print(f"| {preset} | {m} | {walls[m]:.3f} | {walls[m] / walls['quasistatic']:.1f} | {s['steps']} | "
                  f"{s['rhs_evaluations']} | {dq:.2g} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
