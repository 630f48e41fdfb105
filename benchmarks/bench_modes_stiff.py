"""Benchmark: the stiff real disks (the toy, the quarter) to the end of their spin with the free
plate's modes reduced quasi-statically, against the paraboloid's reduced run, side by side in one run.

For each preset and basis (``model.basis = paraboloid`` or ``free-plate``, the preset otherwise as it
is: both runs take ``solver.method = "auto"``, which reduces the modes of these disks):

- the whole process the user waits for, ``eulerdisk run PRESET --set model.basis=B --quiet`` with its
  outputs and figures (``--pairs`` interleaved pairs, after one warm-up run of each that fills the
  compilation cache), and its ratio to the paraboloid's;
- in one process, ``eulerdisk.simulate`` (compilation excluded: a short run of each basis first), and the
  share of it spent on the reduction of the modes, ``eulerdisk.modal.quasi_static_result`` on the rigid
  run (the modes' loads and rates at every sample and the Result's variables), timed alone.

    .venv/bin/python benchmarks/bench_modes_stiff.py            # ~6 minutes; prints Markdown tables
    .venv/bin/python benchmarks/bench_modes_stiff.py --pairs 1  # ~3 minutes
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

from eulerdisk import simulate
from eulerdisk._presets import load_preset
from eulerdisk.config import parameter_vector

PRESETS = ("toy", "quarter")
BASES = ("paraboloid", "free-plate")
EULERDISK = Path(sys.executable).with_name("eulerdisk")


def _process_time(preset: str, basis: str, out: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(EULERDISK), "run", preset, "--set", f"model.basis={basis}", "--out", str(out), "--force",
                    "--quiet"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _modal_share(preset: str) -> tuple[float, float, float, int]:
    """``(simulate s of the paraboloid, of the free plate, of quasi_static_result alone, samples)``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cfgs = {b: load_preset(preset).replace({"model.basis": b}) for b in BASES}
        for cfg in cfgs.values():
            simulate(cfg.replace({"run.t_end": 0.05}))  # compiled and cached before timing
        walls = {}
        for b, cfg in cfgs.items():
            t0 = time.perf_counter()
            simulate(cfg)
            walls[b] = time.perf_counter() - t0
    # the reduction's share: eulerdisk.modal.quasi_static_result (the modes' loads and rates at the samples,
    # and the Result's variables) on a rigid run of the same disk, timed alone
    from eulerdisk.modal import quasi_static_result
    from eulerdisk.simulation import _run_compiled, initial_state

    cfg = cfgs["free-plate"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        y0 = initial_state(cfg.replace({"model.rigid": True}))
        raw = _run_compiled(cfg, y0, parameter_vector(cfg), False, rigid=True)
        n = raw.t.size
        t0 = time.perf_counter()
        quasi_static_result(cfg, raw)
        share = time.perf_counter() - t0
    return walls["paraboloid"], walls["free-plate"], share, n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=2, help="interleaved process pairs per preset (default 2)")
    args = ap.parse_args(argv)
    print("## The whole `eulerdisk run` process (outputs and figures included)\n")
    print("| preset | paraboloid [s] | free plate, 7 coordinates [s] | x paraboloid |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for preset in PRESETS:
            for b in BASES:  # warm-up: the compilation cache
                _process_time(preset, b, Path(tmp) / f"{preset}_{b}")
            times = {b: [] for b in BASES}
            for _ in range(args.pairs):
                for b in BASES:
                    times[b].append(_process_time(preset, b, Path(tmp) / f"{preset}_{b}"))
            a, f = times["paraboloid"], times["free-plate"]
            ratios = [fi / ai for ai, fi in zip(a, f)]
            print(f"| {preset} | {min(a):.2f}-{max(a):.2f} | {min(f):.2f}-{max(f):.2f} | "
                  f"{min(ratios):.2f}-{max(ratios):.2f} |")
    print("\n## `simulate` in one process (compilation excluded)\n")
    print("| preset | paraboloid [s] | free plate [s] | x paraboloid | quasi_static_result [s] | samples |")
    print("|---|---|---|---|---|---|")
    for preset in PRESETS:
        wp, wf, share, n = _modal_share(preset)
        print(f"| {preset} | {wp:.2f} | {wf:.2f} | {wf / wp:.2f} | {share:.2f} | {n} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
