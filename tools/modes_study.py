"""The paper's case A (pseudosteady, Sec. III.A) with the free plate's modes: the numbers of
docs/modes.md's "Case A with the rim free to bend" (convergence in the number of modes, the modes'
frequencies against the nutation and |psi'|, the normal force against the one-mode model, the
lift-off question, the softer disk's pitch).

    .venv/bin/python tools/modes_study.py            # prints the tables (markdown), ~1 min

Every run uses the regularised moment law (``dissipation.sgn = "tanh"``, width 1e-5 rad/s: the
free-plate run's; the paraboloid is run with it too, so that the rows differ by the basis alone)
and runs to ``theta = run.theta_min_deg = 0.5 deg`` (``run.t_end = 40 s``).
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from eulerdisk import simulate
from eulerdisk._presets import load_preset

BASE = {"dissipation.sgn": "tanh", "run.t_end": 40.0}
#: the bases compared: label -> changes (the paraboloid, the rigid disk, the free plate's lowest modes)
BASES = {
    "rigid": {"model.rigid": True},
    "paraboloid (1)": {},
    "free plate, 2 modes (3)": {"model.basis": "free-plate", "model.n_modes": 2},
    "free plate, 3 modes (5)": {"model.basis": "free-plate", "model.n_modes": 3},
    "free plate, 4 modes (7)": {"model.basis": "free-plate", "model.n_modes": 4},
    "free plate, 6 modes (11)": {"model.basis": "free-plate", "model.n_modes": 6},
}
#: the normal force's statistics skip the start (the modes released from rest under the load ring
#: down over ~1/(zeta omega) ~ 0.4 s)
T_SETTLED = 2.0
TIMES = (4.0, 8.0, 12.0, 15.0)


def _at(ds, name, t):
    return float(np.interp(t, ds["t"].values, ds[name].values))


def _peak(t, x, t0, t1):
    """The strongest spectral line of ``x`` over ``[t0, t1]`` (Hann window, parabolic interpolation
    of the log spectrum's peak) [Hz]."""
    m = (t >= t0) & (t <= t1)
    y = x[m] - x[m].mean()
    dt = t[1] - t[0]
    n = 1 << int(math.ceil(math.log2(y.size * 8)))
    spec = np.abs(np.fft.rfft(y * np.hanning(y.size), n))
    f = np.fft.rfftfreq(n, dt)
    i = int(np.argmax(spec[1:])) + 1
    a, b, c = np.log(spec[i - 1:i + 2] + 1e-300)
    shift = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    return float(f[i] + shift * (f[1] - f[0]))


def run(label: str, changes: dict, preset: str = "pseudosteady"):
    cfg = load_preset(preset).replace({**BASE, **changes})
    t0 = time.perf_counter()
    r = simulate(cfg)
    return r, time.perf_counter() - t0


def main() -> int:
    results = {}
    for label, ch in BASES.items():
        results[label] = run(label, ch)
        print(f"ran {label}: {results[label][1]:.1f} s", file=sys.stderr)
    print("### Convergence in the number of modes (case A to theta = 0.5 deg)\n")
    head = ["basis (coordinates)", "t at 0.5 deg [s]"] + [f"theta({t:g} s) [deg]" for t in TIMES] + [
        "N after 2 s: min / max [N]", "max |W_P| after 2 s [mm]", "rhs evals"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for label, (r, _) in results.items():
        ds = r.dataset
        t = ds["t"].values
        m = t >= T_SETTLED
        N = ds["normal_force"].values[m]
        W = ds["rim_deflection"].values[m] if "rim_deflection" in ds else np.zeros(1)
        row = [label, f"{r.summary['t_final_s']:.3f}"] + [f"{math.degrees(_at(ds, 'theta', tt)):.4f}" for tt in TIMES]
        row += [f"{N.min():.1f} / {N.max():.1f}", f"{1e3 * np.max(np.abs(W)):.3f}", f"{r.summary['rhs_evaluations']}"]
        print("| " + " | ".join(row) + " |")
    # frequencies
    r7 = results["free plate, 4 modes (7)"][0]
    r1 = results["paraboloid (1)"][0]
    ds = r7.dataset
    t = ds["t"].values
    print("\n### Which modes move, at what frequency (free plate, 7 coordinates; 2 s windows)\n")
    cols = ["window [s]", "theta [deg]", "|psi'|/2pi [Hz]", "phi'/2pi [Hz]", "q_2_0 [Hz]", "q_3_0 [Hz]",
            "q_1_1 [Hz]", "q_0_1 [Hz]", "N [Hz]", "N, paraboloid [Hz]"]
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for tc in (3.0, 7.0, 11.0, 14.5):
        a, b = tc - 1.0, tc + 1.0
        m = (t >= a) & (t <= b)
        psd = abs(ds["psi_dot"].values[m].mean()) / (2 * math.pi)
        phd = ds["phi_dot"].values[m].mean() / (2 * math.pi)
        th = math.degrees(ds["theta"].values[m].mean())
        fq = [_peak(t, ds[v].values, a, b) for v in ("q_2_0_cos", "q_3_0_cos", "q_1_1_cos", "q_0_1_cos",
                                                     "normal_force")]
        t1 = r1.dataset["t"].values
        fq.append(_peak(t1, r1.dataset["normal_force"].values, a, b))
        print("| " + " | ".join([f"{a:g}-{b:g}", f"{th:.2f}", f"{psd:.3f}", f"{phd:.3f}"] + [f"{f:.3f}" for f in fq])
              + " |")
    # amplitudes of the modal coordinates and of the normal force's oscillation
    print("\n### Amplitudes after 2 s (free plate, 7 coordinates)\n")
    print("| coordinate | max |q| [mm] | strain energy max [J] |")
    print("|---|---|---|")
    m = t >= T_SETTLED
    for v in r7.summary["basis_coordinates"]:
        q_max = 1e3 * np.max(np.abs(ds[v].values[m]))
        print(f"| {v} | {q_max:.4f} | {np.max(ds['strain_energy_' + v].values[m]):.3g} |")
    # the softer disk
    print("\n### The softer disk (E/2, the paper's Fig. 8): pitch\n")
    soft = run("soft", {"model.basis": "free-plate"}, preset="pseudosteady-soft")[0]
    soft1 = run("soft paraboloid", {}, preset="pseudosteady-soft")[0]
    print("| window [s] | theta E / E/2 [deg] | q_2_0 E [Hz] | 2 psi' E [Hz] | q_2_0 E/2 [Hz] | 2 psi' E/2 [Hz] | "
          "N E [Hz] | N E/2 [Hz] | max |W_P| E [mm] | max |W_P| E/2 [mm] | N paraboloid E/2 [Hz] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    ts = soft.dataset["t"].values
    for tc in (3.0, 7.0, 11.0, 14.5):
        a, b = tc - 1.0, tc + 1.0
        m1 = (t >= a) & (t <= b)
        m2 = (ts >= a) & (ts <= b)
        two_psi = [2 * abs(x["psi_dot"].values[mm].mean()) / (2 * math.pi) for x, mm in ((ds, m1), (soft.dataset, m2))]
        th_pair = [math.degrees(x["theta"].values[mm].mean()) for x, mm in ((ds, m1), (soft.dataset, m2))]
        vals = [_peak(t, ds["q_2_0_cos"].values, a, b), two_psi[0], _peak(ts, soft.dataset["q_2_0_cos"].values, a, b),
                two_psi[1],
                _peak(t, ds["normal_force"].values, a, b), _peak(ts, soft.dataset["normal_force"].values, a, b),
                1e3 * np.max(np.abs(ds["rim_deflection"].values[m1])),
                1e3 * np.max(np.abs(soft.dataset["rim_deflection"].values[m2])),
                _peak(soft1.dataset["t"].values, soft1.dataset["normal_force"].values, a, b)]
        print(f"| {a:g}-{b:g} | {th_pair[0]:.2f} / {th_pair[1]:.2f} | " + " | ".join(f"{v:.3f}" for v in vals) + " |")
    print(f"\nsoft: status {soft.summary['status']} at t = {soft.summary['t_final_s']:.3f} s, min N after 2 s "
          f"{soft.dataset['normal_force'].values[ts >= T_SETTLED].min():.1f} N")
    for label, (r, _) in results.items():
        s = r.summary
        print(f"{label}: status {s['status']}, t_final {s['t_final_s']:.4f} s, min N (all) "
              f"{s['min_normal_force_N']:.1f} N, warnings: {len(s['model_warnings'])}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
