"""Work-precision of this package against MuJoCo and Exudyn on the rigid toy-sized disk (issue 14).

    make bench-peers            # or: .venv/bin/python benchmarks/bench_peers.py [--quick]

Needs the optional extra (``pip install -e .[peers]``, pinned in ``requirements-peers.lock``); a peer that
is not installed is left out and the results say so. Writes ``benchmarks/PEERS_RESULTS.md`` and the
figures ``benchmarks/figures/peers_case{1,2,3}.png`` (max theta error against wall time, log-log, one line
per tool and setting); ``--quick`` runs a short subset and writes to ``out/bench_peers/`` instead.

The disk: the ``toy`` preset (R = 37.5 mm, c = 12.7 mm steel, m = 0.440 kg) with ``model.rigid = true``,
thin-disk inertia ``m R^2/4, m R^2/4, m R^2/2``, launched in steady rolling at theta0 = 30 deg. Cases:

1. steady rolling, no dissipation, 5 s. The start is a fixed point of the package's reduced equations
   (theta' = 0 and theta'' = 0 with phi', psi' constant), so the package's theta stays at theta0 to rounding
   and the case tests the others.
2. the steady state with theta'(0) raised by 1 rad/s (nutation), no dissipation, 5 s.
3. case 1's start with a dissipative moment ``-d2 tanh((omega . e2)/eps) e2``, d2 = 2e-3 N m (the package's
   ``constant_moment``; ``mu2 m g`` with mu2 = 4.6e-4 m, 18x the toy's rolling resistance, so the spin ends
   in ~4 s), to the end of the spin: theta = 1 deg (the package's ``run.theta_min_deg``; the peers stop
   there too, and may run up to 1.2 times the reference's end time to get there; errors are measured up
   to the reference's end).
4. sliding and lift-off (unilateral contact with friction): not run. This package has no such contact yet
   (its contact is bilateral and without slip; it only reports when ``N <= 0`` or ``|F_t|/N > mu_max``).

Reference: this package at rtol 1e-12, atol 1e-14 (DOP853), sampled every 1 ms as every run. Metrics per
run: wall time (best of 3 when a run takes under 1 s, else one run), max |theta - theta_ref| over the
samples the run produced, energy error max |E - E_ref| / E_ref(0) (E kinetic plus gravitational, from each
tool's own state; the reference conserves energy to ~1e-12 in cases 1-2), and what the motion did
(``peers.common.classify``). Timing boundary, the same for all: from the configuration (a Config, an
MJCF string, an Exudyn system being built) to the sampled theta and energy in numpy arrays; imports and
the package's first call (numba loading its cached kernels or compiling them) are excluded and reported.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

import eulerdisk
from eulerdisk.config import ThinPlateWarning

sys.path.insert(0, str(Path(__file__).resolve().parent))

from peers import convert as C  # noqa: E402
from peers import reference as REF  # noqa: E402
from peers.common import ConstantMoment, ToolRun, classify  # noqa: E402

HERE = Path(__file__).resolve().parent
SAMPLE_DT = 1e-3
THETA0_DEG = 30.0
D2 = 2e-3
THETAD_KICK = 1.0
THETA_MIN_DEG = 1.0


@dataclass(frozen=True)
class Case:
    """One motion: its number, title, the theta' kick, the dissipative moment, the end time."""

    number: int
    title: str
    thetad0: float
    d2: float
    t_end: float


CASES = (
    Case(1, "steady rolling (a fixed point of the package's equations), no dissipation", 0.0, 0.0, 5.0),
    Case(2, f"nutating start: theta'(0) = {THETAD_KICK:g} rad/s on the steady state, no dissipation",
         THETAD_KICK, 0.0, 5.0),
    Case(3, f"steady start, dissipative moment d2 = {D2:g} N m about e2, to theta = {THETA_MIN_DEG:g} deg",
         0.0, D2, 20.0),
)


def base_config(case: Case):
    """The package's configuration of a case (the toy preset, rigid)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ThinPlateWarning)
        cfg = eulerdisk.load_preset("toy").replace({
            "model.rigid": True, "solver.method": "dop853", "contact.model": "rolling",
            "dissipation.model": "constant_moment", "dissipation.rolling_mu1": 0.0,
            "dissipation.rolling_mu2": 0.0, "dissipation.rolling_mu3": 0.0,
            "dissipation.d1": 0.0, "dissipation.d2": case.d2, "dissipation.d3": 0.0,
            "dissipation.sgn": "tanh",  # the peers' moment is the regularised one (peers/common.py)
            "initial.theta0_deg": THETA0_DEG, "run.t_end": case.t_end, "run.output_dt": SAMPLE_DT,
            "run.theta_min_deg": THETA_MIN_DEG,
        })
    return cfg


def timed(fn, *args, **kw) -> ToolRun:
    """Run ``fn`` (returning a :class:`ToolRun`); twice more when it took under 1 s, keeping the fastest."""
    r = fn(*args, **kw)
    if r.wall_s < 1.0:
        for _ in range(2):
            r2 = fn(*args, **kw)
            if r2.wall_s < r.wall_s:
                r = r2
    return r


def run_eulerdisk(cfg, case: Case, rtol: float) -> ToolRun:
    """The package at ``rtol`` (atol = rtol / 100), DOP853."""
    c = cfg.replace({"solver.rtol": rtol, "solver.atol": rtol * 1e-2})
    return timed(lambda: REF.run(c, case.thetad0, "")[0])


def sweeps(quick: bool, have: dict) -> list[tuple[str, str, list]]:
    """The settings of every tool: ``(tool family label, kind, [(setting label, kwargs), ...])``."""
    hs = [1e-3, 5e-4, 2e-4, 1e-4, 5e-5] if not quick else [1e-3, 2e-4]
    out = [("eulerdisk DOP853", "eulerdisk",
            [(f"rtol {r:.0e}", {"rtol": r}) for r in ([1e-4, 1e-6, 1e-8, 1e-10] if not quick else [1e-6, 1e-10])])]
    if have.get("mujoco"):
        out += [
            ("MuJoCo Euler, default solref", "mujoco",
             [(f"h {h:.0e}", {"h": h, "integrator": "Euler", "solref": None}) for h in hs]),
            ("MuJoCo Euler, solref (2h, 1)", "mujoco",
             [(f"h {h:.0e}", {"h": h, "integrator": "Euler", "solref": "2h"}) for h in hs]),
            ("MuJoCo RK4, solref (2h, 1)", "mujoco",
             [(f"h {h:.0e}", {"h": h, "integrator": "RK4", "solref": "2h"}) for h in hs[::2]]),
        ]
    if have.get("exudyn"):
        out += [
            ("Exudyn ideal rolling disc, gen-alpha 0.9", "exudyn",
             [(f"h {h:.0e}", {"h": h, "joint": "ideal"}) for h in hs]),
            ("Exudyn penalty rolling disc, gen-alpha 0.9", "exudyn",
             [(f"h {h:.0e}", {"h": h, "joint": "penalty"}) for h in hs]),
        ]
    return out


def run_setting(kind: str, kw: dict, cfg, case: Case, disk, state, t_end: float, label: str) -> ToolRun:
    """One run of one tool at one setting."""
    moment = ConstantMoment(case.d2, cfg.dissipation.sgn_width) if case.d2 else None
    stop = math.radians(THETA_MIN_DEG) if case.d2 else 0.0
    if kind == "eulerdisk":
        r = run_eulerdisk(cfg, case, kw["rtol"])
    elif kind == "mujoco":
        from peers import mujoco_disk as M

        r = timed(M.run, disk, state, t_end, kw["h"], integrator=kw["integrator"], solref=kw["solref"],
                  moment=moment, sample_dt=SAMPLE_DT, theta_stop=stop)
    else:
        from peers import exudyn_disk as X

        r = timed(X.run, disk, state, t_end, kw["h"], joint=kw["joint"], moment=moment, sample_dt=SAMPLE_DT,
                  theta_stop=stop)
    r.setting = label
    return r


@dataclass
class Row:
    """A measured run against the reference."""

    family: str
    run: ToolRun
    err_theta: float
    err_energy: float
    motion: str
    t_final: float


def evaluate(family: str, r: ToolRun, ref: ToolRun, t_end: float) -> Row:
    """Compare a run with the reference on the run's own samples (the reference by a cubic spline through
    its 1 ms samples: its interpolation error, ~(omega dt)^4/384 of the amplitude, is below 1e-9 rad)."""
    keep = (r.t <= ref.t[-1] + 1e-12) & np.isfinite(r.theta) & np.isfinite(r.energy)
    t, th, en = r.t[keep], r.theta[keep], r.energy[keep]
    if t.size == 0:
        return Row(family, r, math.nan, math.nan, f"fails ({r.status})", float(r.t[-1]) if r.t.size else 0.0)
    th_ref = CubicSpline(ref.t, ref.theta)(t)
    en_ref = CubicSpline(ref.t, ref.energy)(t)
    err = float(np.max(np.abs(th - th_ref)))
    eerr = float(np.max(np.abs(en - en_ref)) / ref.energy[0])
    motion = classify(t, th, t, th_ref, r.status, min(t_end, ref.t[-1]))
    return Row(family, r, err, eerr, motion, float(r.t[-1]))


def fmt(x: float, spec: str = ".1e") -> str:
    return "nan" if not np.isfinite(x) else format(x, spec)


def table(rows: list[Row], case: Case, ref: ToolRun) -> list[str]:
    """The case's Markdown table."""
    end_col = case.d2 != 0.0
    head = "| tool | setting | wall [s] | max theta error [rad] | energy error | motion | status |"
    sep = "|---|---|---:|---:|---:|---|---|"
    if end_col:
        head += " spin ends at [s] | end-time error [s] |"
        sep += "---:|---:|"
    lines = [head, sep]
    for w in rows:
        r = w.run
        line = (f"| {w.family} | {r.setting} | {r.wall_s:.3g} | {fmt(w.err_theta)} | {fmt(w.err_energy)} | "
                f"{w.motion} | {r.status} |")
        if end_col:
            ended = r.status == "theta_min"
            line += (f" {w.t_final:.4f} | {fmt(abs(w.t_final - ref.t[-1])) if ended else 'not reached'} |")
        lines.append(line)
    return lines


def fastest(rows: list[Row], levels=(1e-2, 1e-4, 1e-6)) -> list[str]:
    """For each accuracy level, each tool family's fastest run that reached it."""
    fams = list(dict.fromkeys(w.family for w in rows))
    lines = ["| tool | " + " | ".join(f"theta error <= {lv:.0e}" for lv in levels) + " |",
             "|---|" + "---:|" * len(levels)]
    for f in fams:
        cells = []
        for lv in levels:
            ok = [w for w in rows if w.family == f and np.isfinite(w.err_theta) and w.err_theta <= lv
                  and not w.motion.startswith("fails") and "stopped" not in w.motion]
            cells.append(f"{min(ok, key=lambda w: w.run.wall_s).run.wall_s:.3g} s"
                         f" ({min(ok, key=lambda w: w.run.wall_s).run.setting})" if ok else "not reached")
        lines.append(f"| {f} | " + " | ".join(cells) + " |")
    return lines


def figure(rows: list[Row], case: Case, path: Path) -> None:
    """Max theta error against wall time, log-log, one line per tool and setting family."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.6), dpi=110)
    markers = "osD^vPX"
    for i, f in enumerate(dict.fromkeys(w.family for w in rows)):
        ws = [w for w in rows if w.family == f and np.isfinite(w.err_theta)]  # coarse to fine, as run
        if not ws:
            continue
        x = [w.run.wall_s for w in ws]
        y = [max(w.err_theta, 1e-16) for w in ws]
        line, = ax.loglog(x, y, marker=markers[i % len(markers)], label=f)
        for j in (0, len(ws) - 1):
            ax.annotate(ws[j].run.setting, (x[j], y[j]), fontsize=5, xytext=(3, 3), textcoords="offset points",
                        color=line.get_color())
        for w, xx, yy in zip(ws, x, y):
            if w.motion.startswith("fails") or "stopped" in w.motion:
                ax.plot(xx, yy, "x", color="k", ms=9)
    ax.set_xlabel("wall time [s] (model built, run, samples read back)")
    ax.set_ylabel("max |theta - theta_ref| [rad]")
    ax.set_title(f"case {case.number}: {case.title}", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    if case.number == 1:
        ax.text(0.02, 0.02, "errors below 1e-16 drawn at 1e-16", transform=ax.transAxes, fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def versions(have: dict) -> str:
    import numba

    v = [f"Python {platform.python_version()}", f"numpy {np.__version__}", f"numba {numba.__version__}",
         f"eulerdisk {eulerdisk.__version__}"]
    for name in ("mujoco", "exudyn"):
        if have.get(name):
            v.append(f"{name} {have[name].__version__}")
        else:
            v.append(f"{name} not installed (left out)")
    return ", ".join(v)


def import_time(module: str) -> float:
    """Wall time of ``import module`` in a fresh interpreter, less the bare interpreter's start [s]."""
    import subprocess

    def once(code):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
        return time.perf_counter() - t0

    bare = min(once("pass") for _ in range(3))
    return min(once(f"import {module}") for _ in range(3)) - bare


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a short subset, written to out/bench_peers/")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore", ThinPlateWarning)  # the toy is thick for a plate; the rigid disk is not one
    out_md = HERE / "PEERS_RESULTS.md"
    fig_dir = HERE / "figures"
    if args.quick:
        out_md = HERE.parent / "out" / "bench_peers" / "PEERS_RESULTS.md"
        fig_dir = out_md.parent
        out_md.parent.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    have = {}
    for name in ("mujoco", "exudyn"):
        try:
            have[name] = __import__(name)
        except ImportError:
            have[name] = None
    load0 = os.getloadavg()
    imports = {m: import_time(m) for m in ["eulerdisk"] + [n for n in ("mujoco", "exudyn") if have.get(n)]}
    t0 = time.perf_counter()
    REF.run(base_config(CASES[1]).replace({"run.t_end": 0.01}), THETAD_KICK, "warm-up")
    first_call = time.perf_counter() - t0
    lines = ["# Work-precision against MuJoCo and Exudyn (rigid toy disk)", "",
             f"Written by `benchmarks/bench_peers.py`{' --quick' if args.quick else ''} "
             f"(`make bench-peers`). Machine: {platform.machine()}, {platform.system()}, "
             f"2 cores shared; {versions(have)}.", "",
             __doc__[__doc__.index("The disk:"):].strip(), "",
             "Start-up costs, excluded from every table below: `import` in a fresh interpreter "
             "(less the interpreter's own start): " + ", ".join(f"{m} {v:.2f} s" for m, v in imports.items())
             + f"; the package's first call in the process (numba loading its cached kernels, or compiling them "
             f"on a first run): {first_call:.2f} s. The peers have no such step (MuJoCo compiles an MJCF in "
             f"milliseconds, inside the timed region).", "",
             f"Load average at the start (1, 5, 15 min): {load0[0]:.2f}, {load0[1]:.2f}, {load0[2]:.2f} "
             "(the machine is shared).", ""]
    for c in CASES:
        cfg = base_config(c)
        disk = C.RigidDisk.from_config(cfg)
        state = C.state_from_vector(REF.initial_vector(cfg, c.thetad0), disk.radius)
        ref_cfg = cfg.replace({"solver.rtol": 1e-12, "solver.atol": 1e-14})
        ref, ref_result = REF.run(ref_cfg, c.thetad0, "reference")
        t_end = float(ref.t[-1])
        # case 3: the peers may run up to 20% longer than the reference to reach the end of the spin
        t_peer = 1.2 * t_end if c.d2 else t_end
        print(f"case {c.number}: reference {ref.status} at t = {t_end:.6f} s, wall {ref.wall_s:.3f} s",
              flush=True)
        rows = []
        for family, kind, settings in sweeps(args.quick, have):
            for label, kw in settings:
                r = run_setting(kind, kw, cfg, c, disk, state, t_peer, label)
                w = evaluate(family, r, ref, t_end)
                rows.append(w)
                print(f"  {family:45s} {label:12s} wall {r.wall_s:8.3f} s  theta err {fmt(w.err_theta)}  "
                      f"E err {fmt(w.err_energy)}  {w.motion}  [{r.status}]", flush=True)
        fig_path = fig_dir / f"peers_case{c.number}.png"
        figure(rows, c, fig_path)
        fr = ref_result.summary
        lines += [f"## Case {c.number}: {c.title}", "",
                  f"Reference: {ref.status} at t = {t_end:.6f} s; theta from {math.degrees(ref.theta[0]):.4f} deg, "
                  f"range [{math.degrees(ref.theta.min()):.4f}, {math.degrees(ref.theta.max()):.4f}] deg; "
                  f"max |theta - theta0| = {np.max(np.abs(ref.theta - ref.theta[0])):.1e} rad; energy balance "
                  f"error {fr['energy_balance_error_rel']:.1e}; the friction it needs, max |F_t|/N = "
                  f"{fr['max_friction_ratio']:.3g}; wall {ref.wall_s:.3f} s.", "",
                  f"![case {c.number}]({fig_path.relative_to(out_md.parent).as_posix()})", ""]
        lines += table(rows, c, ref) + ["", "Fastest run of each tool that reached an accuracy:", ""]
        lines += fastest(rows) + [""]
        if c.d2 and have.get("exudyn"):
            from peers import exudyn_disk as X

            bare = timed(X.run, disk, state, t_end, 2e-4, joint="ideal", sample_dt=SAMPLE_DT)
            with_moment = timed(X.run, disk, state, t_end, 2e-4, joint="ideal", sample_dt=SAMPLE_DT,
                                moment=ConstantMoment(c.d2, cfg.dissipation.sgn_width))
            lines += [f"Exudyn's cost of the moment's Python user function (the documented way to apply a "
                      f"state-dependent load; Exudyn's compiled symbolic user functions were not tried): the ideal "
                      f"disc at h 2e-04 to t = {t_end:.3f} s takes {bare.wall_s:.3g} s without the moment against "
                      f"{with_moment.wall_s:.3g} s with it.", ""]
    lines += ["## Case 4: sliding and lift-off", "",
              "Not run. It needs unilateral contact with friction (the disk may slide, and leave the table), which "
              "this package does not have: its contact is bilateral and rolls without slip, and a run only stops "
              "with status `contact_lost` (N <= 0) or `slip` (|F_t|/N > `run.mu_max`). MuJoCo's soft contacts and "
              "Exudyn's `ObjectConnectorRollingDiscPenalty` do model both; a comparison waits for the package's "
              "own model of them.", "",
              f"Total wall time of this benchmark: {time.perf_counter() - wall0:.0f} s; load average at the end: "
              + ", ".join(f"{v:.2f}" for v in os.getloadavg()) + ".", ""]
    out_md.write_text("\n".join(lines))
    print(f"wrote {out_md} and {fig_dir}/peers_case*.png in {time.perf_counter() - wall0:.0f} s")


if __name__ == "__main__":
    main()
