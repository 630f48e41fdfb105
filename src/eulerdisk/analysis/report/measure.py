"""Measurements the claims and their figures share: the linearised frequencies, the start-up
span to skip, the forced-frequency tracks, envelopes, ratio statistics, the circle fit."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass
class Analysis:
    """Derived quantities shared by several claims and figures."""

    f_nat_lin: dict[str, float]
    t_skip: float
    sigma_beta: float
    forced: dict[str, tuple[np.ndarray, np.ndarray]]
    nut_grid: tuple[np.ndarray, np.ndarray, np.ndarray]


def band(a: Analysis, name: str) -> tuple[float, float]:
    return (0.5, 0.5 * a.f_nat_lin[name])


def nutation_grid(cfg, theta_lo_deg: float, theta_hi_deg: float, n: int = 24):
    """Linearised nutation frequency [Hz] and steady ``|psi'|/2 pi`` [Hz] of the steady motion at
    inclinations between ``theta_lo_deg`` and ``theta_hi_deg`` (``analysis.linear``)."""
    from eulerdisk.analysis.linear import linear_modes, steady_state

    ths, nut, spin = [], [], []
    for th in np.geomspace(max(theta_lo_deg, 0.05), max(theta_hi_deg, theta_lo_deg * 1.01, 0.06), n):
        try:
            c = cfg.replace({"initial.theta0_deg": float(th), "run.theta_min_deg": 1e-6})
            st = steady_state(c)
            m = linear_modes(c)
        except Exception:  # a steady state may not exist at every inclination
            continue
        ths.append(th)
        nut.append(m.nutation / (2 * math.pi))
        spin.append(abs(st.psi_dot) / (2 * math.pi))
    return np.array(ths), np.array(nut), np.array(spin)


def analyse(runs: dict[str, Any]) -> Analysis:
    """Linearised natural frequencies of every run, the start-up span to skip (5 decay times of the
    bending mode under beta alone), the forced frequencies and the nutation-frequency grid."""
    from eulerdisk.analysis import spectral as sp
    from eulerdisk.analysis.linear import linear_modes
    from eulerdisk.simulation import bending_stiffness

    f_nat = {}
    for name, r in runs.items():
        if r.config.model.basis != "paraboloid":  # several modes (claims 11, 12): no one w1 frequency
            f_nat[name] = None
            continue
        m = linear_modes(r.config)  # no bending mode for a rigid or quasi-static disk (claim 10's)
        f_nat[name] = m.bending / (2 * math.pi) if m.bending is not None else None
    cfg = runs["pseudosteady"].config
    K = bending_stiffness(cfg)
    m_eff = K / (2 * math.pi * f_nat["pseudosteady"]) ** 2
    sigma_beta = cfg.dissipation.beta / (2 * m_eff)
    t_skip = math.ceil(10 * 5.0 / sigma_beta) / 10 if sigma_beta > 0 else 1.0
    a = Analysis(f_nat_lin=f_nat, t_skip=t_skip, sigma_beta=sigma_beta, forced={}, nut_grid=(None, None, None))
    for name in ("pseudosteady", "soft", "nonsteady"):
        a.forced[name] = sp.forced_frequency(runs[name], f_nat=f_nat[name], t_start=t_skip)
    th = np.degrees(runs["pseudosteady"].dataset["theta"].values)
    a.nut_grid = nutation_grid(cfg, float(np.min(th)), float(np.max(th)))
    return a


def after(tf: np.ndarray, f: np.ndarray, t0: float) -> tuple[np.ndarray, np.ndarray]:
    m = tf >= t0
    return tf[m], f[m]


def interp(r, name: str, tt: np.ndarray) -> np.ndarray:
    ds = r.dataset
    return np.interp(tt, ds["t"].values, ds[name].values)


EDGE_S = 0.5  # trimmed from both ends of a Hilbert envelope (its edge effects)


def forced_envelope(r, band, t0: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Hilbert envelope of ``w1 - w1_qs`` band-passed to ``band``, computed on ``t >= t0`` and
    trimmed by ``EDGE_S`` at both ends (where a Hilbert envelope is unreliable)."""
    from eulerdisk.analysis import spectral as sp

    t = r.dataset["t"].values
    x = r.dataset["w1"].values - sp.quasi_static_w1(r)
    m = t >= t0
    te, env = sp.amplitude_envelope(t[m], x[m], band=band)
    keep = (te >= te[0] + (EDGE_S if t0 > t[0] else 0.0)) & (te <= te[-1] - EDGE_S)
    return te[keep], env[keep]


def median_in(t: np.ndarray, x: np.ndarray, a: float, b: float) -> float:
    m = (t >= a) & (t <= b)
    return float(np.median(x[m])) if m.any() else float("nan")


def ratio_stats(q: np.ndarray) -> tuple[float, float, float, float, float]:
    if q.size == 0:
        return (float("nan"),) * 5
    p5, p95 = np.percentile(q, [5, 95])
    return float(np.median(q)), float(p5), float(p95), float(np.min(q)), float(np.max(q))


def fit_circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float, np.ndarray]:
    """Least-squares circle (Kasa's algebraic fit): centre, radius and the radial deviations."""
    A = np.column_stack([x, y, np.ones_like(x)])
    b = -(x**2 + y**2)
    (D, E, F), *_ = np.linalg.lstsq(A, b, rcond=None)
    xc, yc = -D / 2, -E / 2
    r = math.sqrt(max(xc**2 + yc**2 - F, 0.0))
    dev = np.hypot(x - xc, y - yc) - r
    return float(xc), float(yc), r, dev


def candidates(r: Any, a: Analysis, tf: np.ndarray) -> dict[str, np.ndarray]:
    """The rates the forced frequency might track, at the times ``tf`` [Hz]."""
    psi = np.abs(interp(r, "psi_dot", tf)) / (2 * math.pi)
    phi = np.abs(interp(r, "phi_dot", tf)) / (2 * math.pi)
    out = {"psi": psi, "phi": phi}
    ths, nut, spin = a.nut_grid
    if ths is not None and ths.size >= 2:
        th = np.degrees(interp(r, "theta", tf))
        lt = np.log(np.clip(th, ths[0], ths[-1]))
        f_nut = np.interp(lt, np.log(ths), nut)
        out["nutation"] = f_nut
        out["nutation_scaled"] = np.interp(lt, np.log(ths), nut / spin) * psi
    return out


CANDIDATE_LABELS = {
    "psi": "|psi'|/2 pi (the contact point's rate around the rim)",
    "phi": "|phi'|/2 pi (the precession of the line of nodes)",
    "nutation": "f_nut(theta): linearised nutation frequency of the steady motion at the current theta",
    "nutation_scaled": "f_nut(theta) x |psi'|/|psi'_steady(theta)|: the same, scaled to the current spin",
}


def threshold_times(t: np.ndarray, x: np.ndarray, level: float) -> tuple[float | None, float | None]:
    """First time ``x >= level``, and the time from which it stays above (None if never / not)."""
    above = x >= level
    if not above.any():
        return None, None
    first = float(t[np.argmax(above)])
    if not above[-1]:
        return first, None
    below = np.flatnonzero(~above)
    return first, float(t[below[-1] + 1]) if below.size else float(t[0])


NUTATION_WINDOW_S = 1.0


def nutation_amplitude(r) -> tuple[np.ndarray, np.ndarray]:
    """Nutation amplitude of theta [deg]: half the peak-to-peak in 1 s windows, a parabola removed
    from each (the falling trend of theta curves too fast for a band-pass near its end)."""
    from eulerdisk.analysis import spectral as sp

    t, th = sp.signal_of(r, "theta")
    tm, pp = sp.windowed_peak_to_peak(t, np.degrees(th), NUTATION_WINDOW_S, detrend=2)
    return tm, 0.5 * pp
