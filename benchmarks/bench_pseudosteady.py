"""Benchmark: the package's compiled DOP853 against a naive sympy-lambdify + solve_ivp version.

Runs the ``pseudosteady`` preset (16 s; with ``dissipation.sgn = "tanh"``, the regularised law the
naive implementation has, where the preset has the exact law) with both implementations in one process and prints
a Markdown table of wall time, right-hand-side evaluations, cost per evaluation and the
error of theta(t_end) and w1(t_end) against a tight-tolerance reference run of the package
(rtol = 1e-13, atol = 1e-15).  Then the speed-up at matched accuracy, the exact moment law
(``dissipation.sgn = "exact"``) against the regularised ``tanh`` law (issue 12) and the wall
time of a fresh ``eulerdisk run pseudosteady`` process.

    python benchmarks/bench_pseudosteady.py                  # full: ~6 minutes
    python benchmarks/bench_pseudosteady.py --quick          # t_end = 2 s, naive at rtol 1e-8 only
    python benchmarks/bench_pseudosteady.py --moments-only   # only the exact-vs-tanh section (~1 minute)
    python benchmarks/bench_pseudosteady.py --moments-only --sliding   # the same in the sliding state

The exact-vs-tanh section: a reference exact run (rtol 1e-13, atol 1e-15); tanh at
eps = 1e-4, 1e-5, 1e-6 rad/s (rtol 1e-10, atol 1e-12) and the eps -> 0 limit extrapolated
from them with ``theta(eps) = L + eps (a ln(1/eps) + b)`` (docs/dissipation.md, "The exact
moment law": three points, three unknowns); exact runs at four tolerances.  Target (issue 12):
at least 5x fewer rhs evaluations than tanh at eps = 1e-5 at the same or better error.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import eulerdisk

sys.path.insert(0, str(Path(__file__).resolve().parent))
import naive  # noqa: E402

ATOL = 1e-12  # the package's default
REF_RTOL, REF_ATOL = 1e-13, 1e-15
PACKAGE_RTOLS = (1e-8, 1e-9, 1e-10, 1e-12)
TARGET_THETA_ERR, TARGET_WALL = 1e-6, 0.5  # rad, s

# exact moment law against tanh (issue 12)
TANH_EPS = (1e-4, 1e-5, 1e-6)  # rad/s; the presets' width is 1e-5
TANH_RTOL, TANH_ATOL = 1e-10, 1e-12  # the package's defaults
EXACT_TOLS = ((1e-10, 1e-12), (1e-8, 1e-10), (1e-7, 1e-9), (1e-6, 1e-8))
TARGET_RHS_RATIO = 5.0


def package_run(cfg, rtol, atol, repeats=1):
    """Best-of-``repeats`` integrator wall time; returns (theta_end, w1_end, nfev, wall_s, total_s)."""
    c = cfg.replace({"solver.rtol": rtol, "solver.atol": atol})
    best, best_total, r = math.inf, math.inf, None
    for _ in range(repeats):
        w0 = time.perf_counter()
        r = eulerdisk.simulate(c)
        total = time.perf_counter() - w0
        if r.summary["status"] != "completed":
            raise RuntimeError(f"package run at rtol {rtol:g} ended with {r.summary['status']}")
        best = min(best, r.summary["wall_s"])
        best_total = min(best_total, total)
    t_last = float(r.dataset["t"].values[-1])
    assert abs(t_last - cfg.run.t_end) < 1e-9, t_last
    return (
        float(r.dataset["theta"].values[-1]),
        float(r.dataset["w1"].values[-1]),
        int(r.summary["rhs_evaluations"]),
        best,
        best_total,
    )


def fmt_e(x):
    return f"{x:.2e}"


def law_run(cfg, law, eps, rtol, atol, repeats=3):
    """One ``simulate`` setting, best of ``repeats``: a dict of theta(t_end), rhs evaluations,
    integration wall (``summary['wall_s']``), whole ``simulate()`` wall, moment events."""
    over = {"dissipation.sgn": law, "solver.rtol": rtol, "solver.atol": atol}
    if eps is not None:
        over["dissipation.sgn_width"] = eps
    c = cfg.replace(over)
    wall, total, r = math.inf, math.inf, None
    nfev = set()
    for _ in range(repeats):
        w0 = time.perf_counter()
        r = eulerdisk.simulate(c)
        total = min(total, time.perf_counter() - w0)
        if r.summary["status"] != "completed":
            raise RuntimeError(f"{law} run (eps {eps}, rtol {rtol:g}) ended with {r.summary['status']}")
        wall = min(wall, r.summary["wall_s"])
        nfev.add(int(r.summary["rhs_evaluations"]))
    assert len(nfev) == 1, nfev  # deterministic
    t = r.columns["t"].values
    assert abs(float(t[-1]) - cfg.run.t_end) < 1e-9, t[-1]
    return {
        "law": law,
        "eps": eps,
        "rtol": rtol,
        "atol": atol,
        "theta": float(r.columns["theta"].values[-1]),
        "nfev": nfev.pop(),
        "wall": wall,
        "total": total,
        "events": int(r.summary.get("n_moment_events", 0)),
    }


def extrapolate_eps0(eps, theta):
    """``L`` of ``theta(eps) = L + eps (a ln(1/eps) + b)`` through three points; returns (L, a, b)."""
    m = np.array([[1.0, e * math.log(1.0 / e), e] for e in eps])
    L, a, b = np.linalg.solve(m, np.asarray(theta, dtype=float))
    return float(L), float(a), float(b)


#: ``--sliding``: case A's disk on a slippery table (it slides for 1.7 of its first 2 s, theta' sticking
#: and slipping meanwhile; tests/test_stick.py uses the same case)
SLIDING_CASE = {"contact.model": "coulomb", "contact.mu": 0.005, "run.t_end": 2.0}


def moments_section(cfg, repeats=3, label="DOP853, rolling contact"):
    """Exact moment law against tanh on ``cfg`` (issue 12): table and computed verdicts."""
    t_end = cfg.run.t_end
    tt = f"{t_end:g} s"
    print("## Exact moment law against tanh")
    print()
    load0 = os.getloadavg()
    # warm-up: both laws' kernels loaded (cached on disk, nothing new compiled)
    for law in ("tanh", "exact"):
        eulerdisk.simulate(cfg.replace({"run.t_end": 0.05, "dissipation.sgn": law}))

    ref = law_run(cfg, "exact", None, REF_RTOL, REF_ATOL, repeats=repeats)
    tanh = [law_run(cfg, "tanh", eps, TANH_RTOL, TANH_ATOL, repeats=repeats) for eps in TANH_EPS]
    exact = [law_run(cfg, "exact", None, rt, at, repeats=repeats) for rt, at in EXACT_TOLS]
    lim, a, b = extrapolate_eps0([r["eps"] for r in tanh], [r["theta"] for r in tanh])
    for r in [ref, *tanh, *exact]:
        r["err_ref"] = abs(r["theta"] - ref["theta"])
        r["err_lim"] = abs(r["theta"] - lim)

    print(
        f"pseudosteady preset, t_end = {tt}, {label}. Reference: exact law at rtol = "
        f"{REF_RTOL:g}, atol = {REF_ATOL:g}: theta({tt}) = {ref['theta']:.15g} rad. Extrapolated eps -> 0 "
        f"limit of tanh (eps = {', '.join(f'{e:g}' for e in TANH_EPS)} rad/s, rtol {TANH_RTOL:g}, atol "
        f"{TANH_ATOL:g}) with theta(eps) = L + eps (a ln(1/eps) + b): L = {lim:.15g} rad "
        f"(a = {a:.4g}, b = {b:.4g}); abs(L - exact reference) = {fmt_e(abs(lim - ref['theta']))} rad."
    )
    print()
    print(
        f"| law | eps [rad/s] | rtol | atol | rhs evaluations | integration wall [s] | whole simulate() [s] "
        f"| moment events | abs(theta({tt}) - exact ref) [rad] | abs(theta({tt}) - extrapolated limit) [rad] |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in [ref, *tanh, *exact]:
        name = r["law"] + (" (reference)" if r is ref else "")
        eps = f"{r['eps']:g}" if r["eps"] is not None else "-"
        err_ref = "0 (itself)" if r is ref else fmt_e(r["err_ref"])
        print(
            f"| {name} | {eps} | {r['rtol']:g} | {r['atol']:g} | {r['nfev']} | {r['wall']:.3f} | "
            f"{r['total']:.3f} | {r['events']} | {err_ref} | {fmt_e(r['err_lim'])} |"
        )
    print()
    print(
        f"Walls: best of {repeats} (after a warm-up of both laws' kernels); integration = `summary['wall_s']`, "
        "whole = the `eulerdisk.simulate()` call (outputs, result dataset included). Moment events: "
        "`summary['n_moment_events']` (0 for tanh: it has none)."
    )
    print()

    base = next(r for r in tanh if r["eps"] == 1e-5)
    print(f"### Ratios: tanh eps = 1e-5 (rtol {TANH_RTOL:g}) / exact row")
    print()
    print(
        "| exact rtol | atol | rhs ratio | integration wall ratio | whole simulate() ratio "
        "| error vs limit: exact / tanh 1e-5 | error <= tanh 1e-5's |"
    )
    print("|---:|---:|---:|---:|---:|---:|---|")
    for r in exact:
        print(
            f"| {r['rtol']:g} | {r['atol']:g} | {base['nfev'] / r['nfev']:.2f}x | {base['wall'] / r['wall']:.2f}x | "
            f"{base['total'] / r['total']:.2f}x | {fmt_e(r['err_lim'])} / {fmt_e(base['err_lim'])} | "
            f"{'yes' if r['err_lim'] <= base['err_lim'] else 'no'} |"
        )
    print()

    ok_rows = [r for r in exact if r["err_lim"] <= base["err_lim"]]
    print(
        f"### Target: >= {TARGET_RHS_RATIO:g}x fewer rhs evaluations than tanh at eps = 1e-5 at the same or better "
        f"error (against the extrapolated limit)"
    )
    print()
    if ok_rows:
        best = max(ok_rows, key=lambda r: base["nfev"] / r["nfev"])
        ratio = base["nfev"] / best["nfev"]
        print(
            f"- best exact row with error <= {fmt_e(base['err_lim'])} rad: rtol {best['rtol']:g}, atol "
            f"{best['atol']:g} (error {fmt_e(best['err_lim'])} rad): {base['nfev']} / {best['nfev']} = "
            f"**{ratio:.2f}x**: {'met' if ratio >= TARGET_RHS_RATIO else 'NOT met'}; wall ratios "
            f"{base['wall'] / best['wall']:.2f}x (integration), {base['total'] / best['total']:.2f}x "
            f"(whole simulate())"
        )
    else:
        print(f"- no exact row reaches the tanh eps = 1e-5 error {fmt_e(base['err_lim'])} rad: NOT met")
    dflt = next(r for r in exact if (r["rtol"], r["atol"]) == (TANH_RTOL, TANH_ATOL))
    rd = base["nfev"] / dflt["nfev"]
    print(
        f"- at the default tolerances (rtol {TANH_RTOL:g}, atol {TANH_ATOL:g}, both laws; exact error "
        f"{fmt_e(dflt['err_lim'])} rad): {base['nfev']} / {dflt['nfev']} = **{rd:.2f}x**: "
        f"{'met' if rd >= TARGET_RHS_RATIO else 'NOT met'} at that tolerance; wall ratios "
        f"{base['wall'] / dflt['wall']:.2f}x (integration), {base['total'] / dflt['total']:.2f}x (whole simulate())"
    )
    load1 = os.getloadavg()
    print()
    print(
        "Load average (1, 5, 15 min), `os.getloadavg()`: before this section "
        + ", ".join(f"{x:.2f}" for x in load0)
        + "; after "
        + ", ".join(f"{x:.2f}" for x in load1)
        + f"; {os.cpu_count()} cores."
    )
    print()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="t_end = 2 s, naive only at rtol 1e-8 (smoke check)")
    ap.add_argument(
        "--moments-only",
        action="store_true",
        help="only the exact moment law against tanh (skip the naive/package-rtol and fresh-process parts)",
    )
    ap.add_argument(
        "--sliding",
        action="store_true",
        help="with --moments-only: the Coulomb contact, mu = 0.005, 2 s (the disk slides 1.7 s, the exact law "
        "in the sliding state)",
    )
    ap.add_argument(
        "--naive-limit",
        type=float,
        default=600.0,
        help="skip a naive run whose estimated wall time exceeds this [s] (default 600)",
    )
    args = ap.parse_args(argv)

    cfg = eulerdisk.load_preset("pseudosteady")
    if args.quick:
        cfg = cfg.replace({"run.t_end": 2.0})
    t_end = cfg.run.t_end
    naive_rtols = (1e-8,) if args.quick else (1e-8, 1e-10)

    if args.moments_only:
        label = "DOP853, rolling contact"
        if args.sliding:
            cfg = cfg.replace(SLIDING_CASE)
            t_end = cfg.run.t_end
            label = (f"Coulomb contact, mu = {cfg.contact.mu:g} (sliding 1.7 s of the 2 s; solver.method = "
                     f"{cfg.solver.method}: the preset's, Radau for the sliding segments)")
        print(f"# pseudosteady preset, t_end = {t_end:g} s: exact moment law against tanh")
        print()
        flags = (" --quick" if args.quick else "") + (" --sliding" if args.sliding else "")
        print(
            f"- command: `python benchmarks/bench_pseudosteady.py --moments-only{flags}`; "
            f"{time.strftime('%a %b %d %H:%M:%S %Z %Y')}; eulerdisk {eulerdisk.__version__}, Python "
            f"{sys.version.split()[0]}, {os.cpu_count()} cores"
        )
        print()
        moments_section(cfg, label=label)
        return

    moments_cfg = cfg
    cfg = cfg.replace({"dissipation.sgn": "tanh"})  # the naive implementation has the regularised law only
    print(
        f"# pseudosteady preset, t_end = {t_end:g} s, output_dt = {cfg.run.output_dt:g} s, "
        f"DOP853, atol = {ATOL:g} (both implementations), dissipation.sgn = tanh (width "
        f"{cfg.dissipation.sgn_width:g} rad/s: the naive implementation has the regularised law only; the "
        f"preset's exact law is the last section's)"
    )
    print()
    worst = naive.check_same_equations(cfg)
    setup_s = naive.build()[-1]
    print(f"- same equations: naive rhs vs package rhs at a random state, max relative difference {worst:.1e}")
    print(f"- naive setup (sympy derive + lambdify, cse=False, not included below): {setup_s:.1f} s")

    # JIT warm-up (kernels are cached on disk; this loads them and compiles nothing new)
    eulerdisk.simulate(cfg.replace({"run.t_end": 0.05}))

    th_ref, w1_ref, nfev_ref, wall_ref, _ = package_run(cfg, REF_RTOL, REF_ATOL)
    print(
        f"- reference: package at rtol = {REF_RTOL:g}, atol = {REF_ATOL:g}: theta({t_end:g} s) = "
        f"{th_ref:.15g} rad, w1({t_end:g} s) = {w1_ref:.15g} m ({nfev_ref} rhs evaluations, {wall_ref:.2f} s)"
    )
    print()

    rows = []  # (impl, rtol, wall, nfev, err_theta, err_w1)
    totals = {}
    for rtol in PACKAGE_RTOLS:
        th, w1, nfev, wall, total = package_run(cfg, rtol, ATOL, repeats=3)
        rows.append(("package (numba DOP853)", rtol, wall, nfev, abs(th - th_ref), abs(w1 - w1_ref)))
        totals[rtol] = total
    pkg_nfev = {r[1]: r[3] for r in rows}

    notes = []
    # cost of one naive evaluation, for the feasibility estimate (+25 % for solve_ivp itself)
    fun = naive.make_rhs(naive.parameter_vector(cfg))
    y0 = naive.initial_state(cfg)
    w0 = time.perf_counter()
    for _ in range(500):
        fun(0.0, y0)
    cost_naive = 1.25 * (time.perf_counter() - w0) / 500
    for rtol in naive_rtols:
        # same method and error control as the package: about the same number of evaluations
        est = pkg_nfev.get(rtol, max(pkg_nfev.values())) * cost_naive
        if est > args.naive_limit:
            notes.append(f"naive at rtol {rtol:g} not run: estimated {est:.0f} s > limit {args.naive_limit:g} s")
            continue
        t, Y, nfev, wall = naive.naive_simulate(cfg, rtol, ATOL)
        assert abs(t[-1] - t_end) < 1e-12, t[-1]
        cost_naive = wall / nfev
        rows.append(("naive (lambdify + solve_ivp)", rtol, wall, nfev, abs(Y[-1, 3] - th_ref), abs(Y[-1, 5] - w1_ref)))

    tt = f"{t_end:g} s"
    print(
        f"| implementation | rtol | wall time [s] | rhs evaluations | cost per evaluation [µs] "
        f"| abs(theta({tt}) - ref) [rad] | abs(w1({tt}) - ref) [m] |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|")
    for impl, rtol, wall, nfev, eth, ew in rows:
        print(f"| {impl} | {rtol:g} | {wall:.3f} | {nfev} | {wall / nfev * 1e6:.2f} | {fmt_e(eth)} | {fmt_e(ew)} |")
    print()
    print(
        "Wall time: package = best of 3 of the compiled integration loop (`summary['wall_s']`, after "
        "JIT warm-up); naive = one `solve_ivp` call. The naive run locates no events (none occur here)."
    )
    for n in notes:
        print(f"- {n}")
    print()

    # speed-up at matched accuracy
    pk = [r for r in rows if r[0].startswith("package")]
    nv = [r for r in rows if r[0].startswith("naive")]
    print("## Speed-up at matched accuracy")
    print()

    def logerr(x):
        return math.log10(max(x, 1e-300))

    for n_row in nv:
        same = next(r for r in pk if r[1] == n_row[1])
        close = min(pk, key=lambda r: abs(logerr(r[4]) - logerr(n_row[4])))
        print(
            f"- naive rtol {n_row[1]:g} (theta err {fmt_e(n_row[4])}) vs package rtol {same[1]:g} "
            f"(same rtol, theta err {fmt_e(same[4])}): naive_wall / package_wall = "
            f"{n_row[2]:.2f} / {same[2]:.3f} = **{n_row[2] / same[2]:.0f}x**"
        )
        if close is not same:
            print(
                f"  - package row with the closest theta error: rtol {close[1]:g} (theta err {fmt_e(close[4])}): "
                f"{n_row[2]:.2f} / {close[2]:.3f} = **{n_row[2] / close[2]:.0f}x**"
            )
        print(
            f"  - per rhs evaluation: {n_row[2] / n_row[3] * 1e6:.1f} µs / {same[2] / same[3] * 1e6:.2f} µs = "
            f"{(n_row[2] / n_row[3]) / (same[2] / same[3]):.0f}x"
        )
    print()

    # accuracy target
    print(f"## Target: abs(theta({tt}) - ref) <= {TARGET_THETA_ERR:g} rad at <= {TARGET_WALL:g} s wall")
    print()
    for _impl, rtol, wall, _nfev, eth, _ew in pk:
        ok = eth <= TARGET_THETA_ERR and wall <= TARGET_WALL
        print(
            f"- package rtol {rtol:g}: error {fmt_e(eth)} rad, integrator {wall:.3f} s, "
            f"whole simulate() {totals[rtol]:.3f} s: {'met' if ok else 'NOT met'}"
        )
    print()

    moments_section(moments_cfg)

    # fresh process, CLI (the preset as it is: the exact moment law)
    exe = Path(sys.executable).parent / "eulerdisk"
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [str(exe), "run", "pseudosteady", "--out", str(Path(tmp) / "out"), "--force", "--quiet"]
        if args.quick:
            cmd[3:3] = ["--set", f"run.t_end={t_end:g}"]
        subprocess.run(cmd, check=True, capture_output=True)  # warm the numba cache
        times = []
        for _ in range(3):
            w0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            times.append(time.perf_counter() - w0)
    shown = " ".join(Path(c).name if i == 0 else c for i, c in enumerate(cmd)).replace(tmp, "<tmpdir>")
    print("## Fresh process")
    print()
    print(
        f"`{shown}` (numba cache warm, figures included): min of 3 = {min(times):.2f} s "
        f"(all: {', '.join(f'{x:.2f}' for x in times)} s)"
    )


if __name__ == "__main__":
    main()
