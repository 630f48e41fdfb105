"""What a user waits for beyond the integration: the whole ``eulerdisk run`` process, broken down.

For ``pseudosteady`` (16 s) and ``toy`` (to theta = 0.01 deg, its preset's end), in one run on
one machine:

1. **The whole process**, ``eulerdisk run <preset> --out <tmp> --quiet --force`` as a fresh
   subprocess with the kernels cached (a first run of each, not timed, compiles them; then best
   of ``--repeats``), against the run's own integration
   time (``wall_s`` of its summary), broken down by the command's ``--timings`` into: the
   interpreter and the CLI's imports (the process's wall time less the command's own), setup
   (config, the disk-space check), simulate less the integration (loading the cached kernels,
   the outputs evaluated from the samples, the Dataset), the summary files, NetCDF, figures.
   Targets (issue 10): ``toy`` at most 1.5 x its integration + 2 s; ``pseudosteady`` at most its
   integration + 1.5 s.
2. **result.nc** as written (compressed, lossless) against the same data uncompressed (what
   ``result.nc`` was before). Target: the toy's at most a third of 44 MB, lossless. Also
   ``run.output_precision = "float32"``, and the floor a lossless coder of these float64
   samples could reach (a second-difference predictor on the bit patterns, then byte-shuffled
   zlib 9: what the data's own noise leaves; not a format any NetCDF reader decodes).
3. **The same outputs written the naive way** (the baseline, side by side in this process):
   ``Dataset.to_netcdf`` uncompressed, and the same 8 figures drawn as before issue 10: every
   sample, pyplot, ``tight_layout`` (:func:`naive_figures`).
4. **The one-time compilation** after a fresh install: ``eulerdisk run pseudosteady`` with an
   empty ``NUMBA_CACHE_DIR`` (``--no-compile`` skips it: about a minute).

    PYTHONPATH=src .venv/bin/python benchmarks/bench_outputs.py [--repeats 3] [--no-compile]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import warnings
import zlib
from pathlib import Path

import numpy as np

PRESETS = ("pseudosteady", "toy")
TOY_MB_BEFORE = 44.0  # the toy's result.nc when issue 10 was filed (uncompressed, 196 000 samples)


def run_process(preset: str, out: Path, env: dict | None = None, extra=()) -> dict:
    """One fresh ``eulerdisk run`` process: its wall time, its stage timings and its summary."""
    tj = out.parent / f"{out.name}.timings.json"
    cmd = [sys.executable, "-m", "eulerdisk", "run", preset, "--out", str(out), "--quiet", "--force",
           "--timings-json", str(tj), *extra]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr}")
    stages = json.loads(tj.read_text())
    summary = json.loads((out / "summary.json").read_text())
    return {"wall": wall, "stages": stages, "summary": summary, "stderr": p.stderr,
            "nc_bytes": (out / "result.nc").stat().st_size}


def breakdown(r: dict) -> dict[str, float]:
    st = r["stages"]
    integ = st["integration"]
    return {
        "process": r["wall"],
        "interpreter + imports": r["wall"] - st["command"],
        "setup": st.get("setup", 0.0),
        "integration": integ,
        "simulate - integration": st.get("simulate", 0.0) - integ,
        "summary files": st.get("summary", 0.0),
        "netcdf": st.get("netcdf", 0.0),
        "figures": st.get("figures", 0.0),
    }


def lossless_floor(ds) -> float:
    """Bytes a lossless coder of the float64 time series could reach: a second-difference
    predictor on the 64-bit patterns (exact integer arithmetic, invertible), byte shuffle, zlib 9."""
    total = 0
    for v in ds.variables.values():
        a = np.ascontiguousarray(v.values)
        if a.dtype != np.float64 or a.ndim != 1 or a.size < 3:
            total += a.nbytes
            continue
        i = a.view(np.int64)
        d = np.diff(np.diff(i, prepend=np.int64(0)), prepend=np.int64(0))
        total += len(zlib.compress(d.view(np.uint8).reshape(-1, 8).T.copy().tobytes(), 9))
    return total


def naive_figures(result, folder: Path) -> float:
    """The same 8 figures drawn the way ``eulerdisk run`` drew them before issue 10: every sample
    (no min/max envelope), pyplot figures laid out by ``tight_layout`` at saving, PNG at zlib
    level 6. The package's own drawing functions, with those three things put back (patched for
    the call). Returns the wall time."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from eulerdisk.analysis import plots

    def every_sample(x, ys, n_bins=plots.ENVELOPE_BINS):
        return np.arange(np.asarray(x).size)

    def pyplot_figure(nrows=1, ncols=1, *, figsize=(7.0, 4.2), dpi=110, **kw):
        return plt.subplots(nrows, ncols, figsize=figsize, dpi=dpi, **kw)  # no layout engine: tight at save

    saved = plots.envelope_indices, plots.new_figure, plots.PNG_COMPRESS_LEVEL
    plots.envelope_indices, plots.new_figure, plots.PNG_COMPRESS_LEVEL = every_sample, pyplot_figure, 6
    try:
        t0 = time.perf_counter()
        plots.write_figures(result, folder)
        return time.perf_counter() - t0
    finally:
        plots.envelope_indices, plots.new_figure, plots.PNG_COMPRESS_LEVEL = saved


def in_process(preset: str, tmp: Path) -> dict:
    """Sizes and the naive writers, on the preset's result computed in this process."""
    import eulerdisk
    from eulerdisk.analysis.plots import write_figures

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = eulerdisk.simulate(eulerdisk.load_preset(preset))
    out: dict = {"samples": r.dataset.sizes["t"]}
    plain = tmp / f"{preset}.plain.nc"
    t0 = time.perf_counter()
    r.dataset.to_netcdf(plain, engine="netcdf4")
    out["naive_netcdf_s"] = time.perf_counter() - t0
    out["plain_bytes"] = plain.stat().st_size
    t0 = time.perf_counter()
    r.to_netcdf(tmp / f"{preset}.nc")
    out["netcdf_s"] = time.perf_counter() - t0
    out["compressed_bytes"] = (tmp / f"{preset}.nc").stat().st_size
    r.to_netcdf(tmp / f"{preset}.f32.nc", precision="float32")
    out["float32_bytes"] = (tmp / f"{preset}.f32.nc").stat().st_size
    out["floor_bytes"] = lossless_floor(r.dataset)
    back = eulerdisk.Result.from_netcdf(tmp / f"{preset}.nc").dataset
    out["lossless"] = all(np.array_equal(back[v].values, r.dataset[v].values, equal_nan=True)
                          for v in r.dataset.variables)
    write_figures(r, tmp / "warm")  # matplotlib imported and warm for both writers
    naive_figures(r, tmp / "warm_naive")
    t0 = time.perf_counter()
    write_figures(r, tmp / f"{preset}_figs")
    out["figures_s"] = time.perf_counter() - t0
    out["naive_figures_s"] = naive_figures(r, tmp / f"{preset}_naive_figs")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-compile", action="store_true", help="skip the fresh-cache compilation run")
    args = ap.parse_args(argv)
    print(f"# bench_outputs: {platform.node()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"load average {os.getloadavg()[0]:.2f} at start, {time.strftime('%Y-%m-%d %H:%M')}\n")
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for preset in PRESETS:  # every kernel each run calls compiled and cached (the toy's sliding on Radau too)
            run_process(preset, tmp / f"warmup_{preset}", extra=["--no-figures"])
        rows = {}
        for preset in PRESETS:
            best = None
            for i in range(args.repeats):
                r = run_process(preset, tmp / f"{preset}_{i}")
                if best is None or r["wall"] < best["wall"]:
                    best = r
                if preset == "toy" and r["wall"] > 60:
                    break  # one toy run is a minute: not repeated further
            rows[preset] = best
        print("## The whole `eulerdisk run` process (kernels cached; best of "
              f"{args.repeats}; seconds)\n")
        names = list(breakdown(rows[PRESETS[0]]))
        print("| stage | " + " | ".join(PRESETS) + " |")
        print("|---|" + "---:|" * len(PRESETS))
        for n in names:
            print(f"| {n} | " + " | ".join(f"{breakdown(rows[p])[n]:.3f}" for p in PRESETS) + " |")
        print()
        for p in PRESETS:
            b = breakdown(rows[p])
            integ, proc = b["integration"], b["process"]
            target = integ + 1.5 if p == "pseudosteady" else 1.5 * integ + 2.0
            rule = "integration + 1.5 s" if p == "pseudosteady" else "1.5 x integration + 2 s"
            verdict = "met" if proc <= target else "NOT met"
            print(f"- {p}: process {proc:.2f} s against integration {integ:.2f} s: overhead {proc - integ:.2f} s, "
                  f"ratio {proc / integ:.2f}; target {rule} = {target:.2f} s: {verdict}")
        print("\n## result.nc and figures, in this process (the same result written both ways)\n")
        print("| preset | samples | uncompressed (naive) MB | compressed MB | ratio | lossless | float32 MB | "
              "lossless floor MB | naive NetCDF s | NetCDF s | naive figures s | figures s | figures ratio |")
        print("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|")
        sizes = {}
        for p in PRESETS:
            o = in_process(p, tmp)
            sizes[p] = o
            print(f"| {p} | {o['samples']} | {o['plain_bytes'] / 1e6:.2f} | {o['compressed_bytes'] / 1e6:.2f} | "
                  f"{o['compressed_bytes'] / o['plain_bytes']:.3f} | {o['lossless']} | "
                  f"{o['float32_bytes'] / 1e6:.2f} | "
                  f"{o['floor_bytes'] / 1e6:.2f} | {o['naive_netcdf_s']:.3f} | {o['netcdf_s']:.3f} | "
                  f"{o['naive_figures_s']:.3f} | {o['figures_s']:.3f} | "
                  f"{o['naive_figures_s'] / o['figures_s']:.2f}x |")
        toy = sizes["toy"]
        met = "met" if toy["compressed_bytes"] <= TOY_MB_BEFORE / 3 * 1e6 else "NOT met"
        print(f"\n- toy result.nc: {toy['compressed_bytes'] / 1e6:.2f} MB lossless, target {TOY_MB_BEFORE / 3:.2f} MB "
              f"(a third of {TOY_MB_BEFORE:g} MB): {met}; "
              f"the lossless floor of its float64 samples is {toy['floor_bytes'] / 1e6:.2f} MB; float32 "
              f"{toy['float32_bytes'] / 1e6:.2f} MB")
        if not args.no_compile:
            env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp / "fresh_cache"))
            r = run_process("pseudosteady", tmp / "fresh", env=env)
            warm = rows["pseudosteady"]["wall"]
            print("\n## After a fresh install (empty numba cache)\n")
            print(f"- `eulerdisk run pseudosteady`: {r['wall']:.1f} s "
                  f"with the one-time compilation, {warm:.2f} s with the kernels cached: compilation "
                  f"{r['wall'] - warm:.1f} s")
    print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
