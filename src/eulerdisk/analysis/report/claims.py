"""The paper's claims, one function each, named by what it claims.

Villanueva & Epstein, *Vibrations of Euler's disk*, Phys. Rev. E 71, 066609 (2005). The claims
are those of the model's summary (docs/model.md, "What the paper finds"), split into eight
measurable ones. Each function takes the runs (``{name: Result}``) and the shared
:class:`~eulerdisk.analysis.report.measure.Analysis`, and returns a filled
:class:`~eulerdisk.analysis.report.claim.Claim`: what the paper says, how it is measured, the
rule, the numbers, the conditions, the verdict and the finding. ``@register`` adds it to
:data:`~eulerdisk.analysis.report.claim.CLAIMS` in the order of this file: adding a claim is
adding one function here (and, if it lists figures, their drawer in ``figures``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from eulerdisk.analysis.report.claim import (
    NOT_REPRODUCED,
    PARTLY,
    REPRODUCED,
    Claim,
    Metric,
    fmt,
    register,
    verdict_from,
)
from eulerdisk.analysis.report.measure import (
    CANDIDATE_LABELS,
    EDGE_S,
    Analysis,
    after,
    band,
    candidates,
    fit_circle,
    forced_envelope,
    interp,
    median_in,
    nutation_amplitude,
    ratio_stats,
    threshold_times,
)


@register
def vibration_is_initiated(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 1 (docs/model.md sec. 10, 1): the vibration of w1 about its quasi-static sag."""
    from eulerdisk.analysis import spectral as sp

    r = runs["pseudosteady"]
    R = r.config.disk.radius
    c = Claim(1, "1", "Vibration is initiated",
              "Fig. 3 shows that in the deformable model vibrations of the disk are indeed initiated.",
              "w1 minus its quasi-static value w1_qs = -m g cos(theta)/(2K) (gravity against the bending stiffness "
              "K = 2 pi E c^3/(3(1-nu)R^2)); the sustained vibration is the Hilbert envelope of that difference, "
              f"band-passed to [0.5 Hz, f_nat/2], after the start-up (t >= {a.t_skip:g} s = 5 decay times of the "
              f"bending mode under beta alone; {EDGE_S:g} s trimmed at both ends of the envelope); the start-up "
              "ringing is the largest |w1 - w1_qs| before that.",
              "(a) the sustained vibration amplitude is >= 1 % of |w1_qs| (visible on a plot of w1/R, as in Fig. 3); "
              "(b) it does not die out: its median over the second half of the run is >= 0.5 x that over the first "
              "half (after the start-up).")
    ds = r.dataset
    t = ds["t"].values
    qs = sp.quasi_static_w1(r)
    te, env = forced_envelope(r, band(a, "pseudosteady"), a.t_skip)
    T = float(te[-1])
    A_f = median_in(te, env, a.t_skip, T)
    mid = 0.5 * (a.t_skip + T)
    A1, A2 = median_in(te, env, a.t_skip, mid), median_in(te, env, mid, T)
    start = float(np.max(np.abs(ds["w1"].values - qs)[t < a.t_skip])) if np.any(t < a.t_skip) else float("nan")
    qs_abs = float(np.median(np.abs(qs)))
    c.add("w1_qs_over_R", float(qs[0] / R), "1", "quasi-static w1/R at t = 0")
    c.add("w1_qs_over_R_end", float(qs[-1] / R), "1", "quasi-static w1/R at the end")
    c.add("startup_amplitude_over_R", start / R, "1", f"start-up ringing, max |w1 - w1_qs|/R for t < {a.t_skip:g} s")
    c.add("vibration_amplitude_over_R", A_f / R, "1", "sustained vibration amplitude / R (median envelope)")
    rel = c.add("vibration_relative", A_f / qs_abs, "1", "sustained vibration amplitude / |w1_qs|")
    sus = c.add("second_half_over_first_half", A2 / A1 if A1 > 0 else float("nan"), "1",
                "median amplitude, second half / first half")
    c.conditions = [("(a) amplitude >= 1 % of |w1_qs|", rel is not None and rel >= 0.01),
                    ("(b) second half >= 0.5 x first half", sus is not None and sus >= 0.5)]
    c.verdict = verdict_from(c.conditions)
    c.finding = (f"The disk vibrates: w1 oscillates about its quasi-static sag (w1_qs/R = {fmt(qs[0] / R)}) with a "
                 f"sustained amplitude of {fmt(A_f / R)} R, {fmt(100 * rel if rel else None)} % of the sag, after a "
                 f"start-up ringing of {fmt(start / R)} R caused by starting with w1 = 0 (out of equilibrium). "
                 f"Note the sign: here w1 < 0 (the centre sags towards the table along -a3).")
    c.figures = ["c1_vibration"]
    c.key_metrics = ("vibration_relative", "second_half_over_first_half")
    return c


@register
def two_frequencies_in_w1(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 2 (docs/model.md sec. 10, 1): the forced and the natural frequency in w1, and what damps the latter."""
    from eulerdisk.analysis import spectral as sp

    r = runs["pseudosteady"]
    c = Claim(2, "1", "Two frequencies in w1: a forced one and the (much higher, weak) natural one",
              "A plot of w1/R over a short time reveals two prevalent frequencies: the forced frequency and the "
              "natural frequency of the disk, much higher, much weaker, and further mitigated by the structural "
              "damping beta.",
              f"Power spectrum (Hann, zero padded) of w1 over t >= {a.t_skip:g} s: the highest peak in "
              "[0.5 Hz, f_nat/2] (forced) and in [f_nat/2, 2 f_nat] (natural), its contrast (peak over the median of "
              "that band), and the "
              "linearised bending frequency f_nat of analysis.linear; the amplitudes are the median Hilbert envelopes "
              "in [0.5, f_nat/2] and [0.7, 1.3] f_nat. Damping: the time for the start-up ringing's envelope "
              "(band [0.7, 1.3] f_nat) to fall to 1/e of its first maximum, in the paper's run and in a run with "
              "d1 = 0, against 1/sigma_beta, sigma_beta = beta/(2 m_eff), m_eff = K/(2 pi f_nat)^2.",
              "(a) a natural peak stands out (contrast >= 10) within 2 % of the linearised f_nat; (b) a forced peak "
              "stands out (contrast >= 10) below f_nat/2; (c) the natural component is the weaker one (amplitude "
              "ratio natural/forced < 1); (d) the start-up ringing decays (falls to 1/e within the run).")
    t, w = sp.signal_of(r, "w1")
    m = t >= a.t_skip
    fn = a.f_nat_lin["pseudosteady"]
    f, p = sp.spectrum(t[m], w[m])

    def peak(lo, hi):
        band = (f >= lo) & (f <= hi)
        i = int(np.flatnonzero(band)[np.argmax(p[band])])
        fp, pp = sp._parabolic_peak(f, p, i)
        return fp, pp / float(np.median(p[band]))

    f_forced, con_f = peak(0.5, fn / 2)
    f_nat, con_n = peak(fn / 2, 2 * fn)
    te, env_f = forced_envelope(r, band(a, "pseudosteady"), a.t_skip)
    _, env_n = sp.amplitude_envelope(t, w, band=(0.7 * fn, 1.3 * fn))
    A_f = median_in(te, env_f, te[0], te[-1])
    A_n = median_in(t, env_n, te[0], te[-1])

    def e_fold(rr):
        tt, ww = sp.signal_of(rr, "w1")
        _, e = sp.amplitude_envelope(tt, ww, band=(0.7 * fn, 1.3 * fn))
        first = tt < min(0.02, tt[-1])
        i0 = int(np.argmax(np.where(first, e, -np.inf)))
        below = np.flatnonzero(e[i0:] < e[i0] / math.e)
        return float(tt[i0 + below[0]] - tt[i0]) if below.size else float("nan")

    tau_paper = e_fold(r)
    tau_nod1 = e_fold(runs["no_d1"]) if "no_d1" in runs else float("nan")
    c.add("f_nat_spectrum_Hz", f_nat, "Hz", "natural frequency, spectral peak of w1")
    c.add("f_nat_linear_Hz", fn, "Hz", "natural frequency, linearised (analysis.linear)")
    dev = c.add("f_nat_rel_diff", f_nat / fn - 1, "1", "spectral / linearised - 1")
    c.add("f_nat_contrast", con_n, "1", "natural peak contrast")
    c.add("f_forced_spectrum_Hz", f_forced, "Hz", "forced frequency, spectral peak of w1 (a chirp: see claim 3)")
    c.add("f_forced_contrast", con_f, "1", "forced peak contrast")
    amp = c.add("natural_over_forced_amplitude", A_n / A_f if A_f > 0 else float("nan"), "1",
                "amplitude natural / forced (median envelopes)")
    c.add("startup_efold_s", tau_paper, "s", "start-up ringing: time to fall to 1/e (paper's parameters)")
    c.add("startup_efold_no_d1_s", tau_nod1, "s", "the same with d1 = 0")
    c.add("efold_beta_predicted_s", 1 / a.sigma_beta if a.sigma_beta > 0 else float("nan"), "s",
          "1/sigma_beta predicted from beta alone")
    # what keeps the natural component alive after the start-up: bursts of the natural-band envelope,
    # compared with the moments the moment about e1 changes quickly (the exact law's stick and slip
    # events; with a regularised law, where theta' comes closest to zero)
    from scipy.signal import find_peaks

    eps = r.config.dissipation.sgn_width
    exact = r.config.dissipation.sgn == "exact"
    ds = r.dataset
    td = ds["theta_dot"].values
    after = t >= a.t_skip
    spacing = max(1, int(0.05 * sp.sample_rate(t)))
    if exact:  # the moment about e1 changes at its stick and slip events
        ev_t = ds["moment_event_time"].values[ds["moment_event_component"].values == 1] \
            if "moment_event_time" in ds else np.empty(0)
        ev_t = ev_t[ev_t >= a.t_skip]
        i_stick = np.clip(np.searchsorted(t, ev_t), 0, t.size - 1)
    else:  # the regularised sgn turns where theta' comes closest to zero (its maxima; theta' < 0 as it falls)
        i_stick, _ = find_peaks(np.where(after, td, -np.inf), distance=spacing)
        i_stick = i_stick[td[i_stick] > -10 * eps]  # the maxima that come within 10 eps of zero
    i_burst, _ = find_peaks(np.where(after, env_n, 0.0), distance=spacing,
                            prominence=float(np.median(env_n[after])) if after.any() else None)
    lags = []
    for ib in i_burst:
        prev = i_stick[i_stick <= ib]
        if prev.size:
            lags.append(t[ib] - t[prev[-1]])
    c.add("n_natural_bursts", int(i_burst.size), "", f"bursts of the natural-band envelope after {a.t_skip:g} s")
    if exact:
        c.add("n_moment_events_e1", int(i_stick.size), "", "stick and slip events of the moment about e1, same span")
        stuck = ds["moment_state_e1"].values[after] == 2
        c.add("theta_dot_stuck_fraction", float(np.mean(stuck)) if stuck.size else None, "1",
              "fraction of the span's samples with theta' sticking")
    else:
        c.add("n_theta_dot_maxima", int(i_stick.size), "", "maxima of theta' within 10 eps of zero, same span")
    c.add("n_forced_periods", int(a.forced["pseudosteady"][0].size), "", "forced periods in the same span (claim 3)")
    c.add("burst_lag_median_s", float(np.median(lags)) if lags else None, "s",
          "median time from a theta' maximum to the next burst" if not exact
          else "median time from a stick or slip event of the moment about e1 to the next burst")
    if not exact:
        c.add("theta_dot_max_over_eps", float(np.median(td[i_stick]) / eps) if i_stick.size else None, "1",
              "median theta' at its maxima / sgn width eps")
    c.conditions = [
        ("(a) natural peak, contrast >= 10, within 2 % of linearised",
         dev is not None and con_n >= 10 and abs(dev) <= 0.02),
        ("(b) forced peak, contrast >= 10", con_f >= 10),
        ("(c) natural weaker than forced", amp is not None and amp < 1),
        ("(d) start-up ringing decays", math.isfinite(tau_paper)),
    ]
    c.verdict = verdict_from(c.conditions)
    ratio_tau = tau_nod1 / tau_paper if tau_paper > 0 else float("nan")
    if exact:
        kicks = (f"bursts against {fmt(c.metrics['n_moment_events_e1'].value)} stick and slip events of the "
                 f"moment about e1 (theta' sticks at {fmt(100 * c.metrics['theta_dot_stuck_fraction'].value)} % "
                 f"of the samples) and {fmt(c.metrics['n_forced_periods'].value)} forced periods, each "
                 f"{fmt(c.metrics['burst_lag_median_s'].value)} s (median) after such an event: there the "
                 f"moment about e1 jumps from +-d1 to its sticking multiplier (a stick) or starts to turn from "
                 f"the bound (a slip), kicking the bending mode (the exact dry-friction law, "
                 f"dissipation.sgn = exact).")
    else:
        kicks = (f"bursts against {fmt(c.metrics['n_theta_dot_maxima'].value)} maxima of theta' within 10 eps of "
                 f"zero and {fmt(c.metrics['n_forced_periods'].value)} forced periods, each "
                 f"{fmt(c.metrics['burst_lag_median_s'].value)} s (median) after theta' comes closest to zero, "
                 f"where it peaks at {fmt(c.metrics['theta_dot_max_over_eps'].value)} eps: there the "
                 f"regularised sgn of the d1 moment leaves +-1 and the moment changes quickly, kicking the "
                 f"bending mode. How much of this depends on the sgn width "
                 f"eps = {fmt(eps)} rad/s is not tested here.")
    c.finding = (f"Both frequencies are there: the natural one at {fmt(f_nat)} Hz ({fmt(100 * dev)} % from the "
                 f"linearised {fmt(fn)} Hz), {fmt(amp)} times the forced amplitude. The ringing started by w1(0) = 0 "
                 f"falls to 1/e in {fmt(tau_paper)} s; with d1 = 0 it takes {fmt(tau_nod1)} s, close to 1/sigma_beta = "
                 f"{fmt(1 / a.sigma_beta)} s from beta alone. So in this model the bending mode is damped mainly by "
                 f"the dissipative moment d1 sgn(theta') ({fmt(ratio_tau)} x faster), not by beta, which the paper "
                 f"names. A weak natural component persists all run, in {fmt(c.metrics['n_natural_bursts'].value)} "
                 + kicks)
    c.figures = ["c2_spectrum", "c2_zoom"]
    c.key_metrics = ("f_nat_spectrum_Hz", "f_nat_linear_Hz", "natural_over_forced_amplitude")
    return c


@register
def forced_frequency_tracks_contact_point(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 3 (docs/model.md sec. 10, 2): the forced frequency against ``|psi'|/2 pi`` and the other candidate
    rates."""
    from scipy.stats import spearmanr

    from eulerdisk.analysis import spectral as sp

    r = runs["pseudosteady"]
    c = Claim(3, "2", "The forced frequency rises as theta falls and tracks psi'",
              "The forced frequency increases as theta decreases; psi' (Fig. 4) correlates very well with the "
              "instantaneous frequencies inferred from Fig. 3 (the contact point moves round the rim at "
              "gamma_P = -psi).",
              "Instantaneous forced frequency f(t): one value per period between upward zero crossings of w1 "
              f"band-passed to [0.5 Hz, f_nat/2], for t >= {a.t_skip:g} s; divided by |psi'|/2 pi at the same time: "
              "median, 5-95 % range and extremes. The same ratio to the other candidate rates (|phi'|/2 pi and the "
              "linearised nutation frequency); Spearman's rank correlation of f with theta. Cross-check: the ridge "
              "of a 2 s-window spectrogram of w1.",
              "(a) f rises as theta falls: Spearman rho(f, theta) <= -0.9; (b) f tracks |psi'|/2 pi: median ratio in "
              "[0.95, 1.05]; (c) the ratio stays within [0.9, 1.1] (5-95 %).")
    tf, f = after(*a.forced["pseudosteady"], a.t_skip)
    th = interp(r, "theta", tf)
    rho = float(spearmanr(f, th).statistic) if f.size > 2 else float("nan")
    cand = candidates(r, a, tf)
    stats = {k: ratio_stats(f / v) for k, v in cand.items()}
    med, p5, p95, mn, mx = stats["psi"]
    c.add("n_periods", int(f.size), "", "periods measured")
    c.add("f_first_Hz", float(f[0]) if f.size else None, "Hz", "forced frequency, first period measured")
    c.add("f_last_Hz", float(f[-1]) if f.size else None, "Hz", "forced frequency, last period")
    c.add("spearman_f_theta", rho, "1", "Spearman rho(f, theta)")
    c.add("ratio_psi_median", med, "1", "f / (|psi'|/2 pi): median")
    c.add("ratio_psi_p5", p5, "1", "f / (|psi'|/2 pi): 5 %")
    c.add("ratio_psi_p95", p95, "1", "f / (|psi'|/2 pi): 95 %")
    c.add("ratio_psi_min", mn, "1", "f / (|psi'|/2 pi): min")
    c.add("ratio_psi_max", mx, "1", "f / (|psi'|/2 pi): max")
    for k in ("phi", "nutation", "nutation_scaled"):
        if k in stats:
            c.add(f"ratio_{k}_median", stats[k][0], "1", f"f / {CANDIDATE_LABELS[k].split(':')[0]}: median")
            c.add(f"ratio_{k}_p5", stats[k][1], "1", f"f / {CANDIDATE_LABELS[k].split(':')[0]}: 5 %")
            c.add(f"ratio_{k}_p95", stats[k][2], "1", f"f / {CANDIDATE_LABELS[k].split(':')[0]}: 95 %")
    # ridge cross-check
    t, w = sp.signal_of(r, "w1")
    win = min(2.0, 0.25 * float(t[-1]))
    spec = sp.spectrogram(t, w, window_s=win, overlap=0.75)
    guide = np.abs(np.interp(spec.t, t, r.dataset["psi_dot"].values)) / (2 * math.pi)
    ridge = sp.track_ridge(spec, 0.5, a.f_nat_lin["pseudosteady"] / 2, guide=guide, rel_width=0.5)
    ok = (spec.t >= a.t_skip + win / 2) & np.isfinite(ridge.f)
    rr = ridge.f[ok] / guide[ok]
    c.add("ridge_ratio_psi_median", float(np.median(rr)) if rr.size else None, "1",
          "cross-check: spectrogram ridge / (|psi'|/2 pi), median")
    best = min(stats, key=lambda k: abs(math.log(stats[k][0])) if stats[k][0] and stats[k][0] > 0 else np.inf)
    c.add("best_tracker", best, "", "the candidate whose median ratio is closest to 1")
    # why the unscaled nutation candidate misses: the run's spin is not the textbook steady one
    g, R = r.config.gravity.g, r.config.disk.radius
    textbook = np.sqrt(4 * g / (R * np.sin(th)))  # steady rolling about a still centre, no moment
    spin_ratio = c.add("phi_dot_over_textbook_steady_median",
                       float(np.median(np.abs(interp(r, "phi_dot", tf)) / textbook)) if tf.size else None, "1",
                       "|phi'| / sqrt(4 g/(R sin theta)) (the textbook steady spin), median")
    c.conditions = [("(a) rho(f, theta) <= -0.9", rho <= -0.9),
                    ("(b) median f/(|psi'|/2 pi) in [0.95, 1.05]", 0.95 <= med <= 1.05),
                    ("(c) 5-95 % of the ratio in [0.9, 1.1]", 0.9 <= p5 and p95 <= 1.1)]
    c.verdict = verdict_from(c.conditions)
    bm = stats[best][0]
    f0, f1 = (f[0], f[-1]) if f.size else (None, None)
    c.finding = (f"The forced frequency rises from {fmt(f0)} to {fmt(f1)} Hz as theta falls (rho = {fmt(rho)}), "
                 f"but it is not |psi'|/2 pi: the ratio is {fmt(med)} "
                 f"(5-95 %: {fmt(p5)}-{fmt(p95)}), steady, so the two are proportional and would look correlated by "
                 f"eye, yet the forced frequency is about {fmt(100 * (1 - med))} % lower. It is the nutation "
                 f"(wobble) of theta, which w1 follows: best tracker '{best}' ({CANDIDATE_LABELS[best]}), median "
                 f"ratio {fmt(bm)}. "
                 f"phi' is no better than psi' (ratio {fmt(stats['phi'][0])}). The unscaled f_nut(theta) is the "
                 f"nutation of the textbook steady motion (centre still, no moment), and the run is not in it: its "
                 f"|phi'| is {fmt(spin_ratio)} of that spin, because the dissipative moment d1 holds the disk in a "
                 f"steady motion of its own; Routh's nutation of that motion (its own b and moment) matches the "
                 f"forced frequency period by period (tests/test_report_findings.py). The model disagrees with the "
                 f"paper's identification of the forced frequency with psi'.")
    c.figures = ["c3_forced_frequency", "c3_spectrogram"]
    c.key_metrics = ("spearman_f_theta", "ratio_psi_median", "ratio_psi_p5", "ratio_psi_p95", "best_tracker")
    return c


@register
def contact_forces_oscillate_and_friction_grows(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 4 (docs/model.md sec. 10, 3): the contact forces' frequency, the friction's growth, the friction ratio."""
    from eulerdisk.analysis import spectral as sp

    r = runs["pseudosteady"]
    c = Claim(4, "3", "Friction and normal force oscillate at the forced frequency; friction grows (slipping?)",
              "Figs 5 and 6: both the friction and the normal force oscillate at the forced frequency, which rises "
              "as theta falls; the friction magnitude increases with time, suggesting that a threshold of the "
              "friction force is reached near the end, beyond which the disk slips.",
              "Instantaneous frequency (zero crossings, band [0.5 Hz, f_nat/2]) of N and of |F_t| divided by that of "
              f"w1 at the same time, t >= {a.t_skip:g} s: median and 5-95 %. Growth: mean |F_t| over the last "
              "10 % of the run over the first 10 % after the start-up. The friction ratio |F_t|/N (the friction "
              "coefficient rolling "
              "needs): the first time it reaches 0.1, 0.2, 0.5, 1 and the time from which it stays above, with theta "
              "then (the 16 s run), and the largest ratio in the continued run.",
              "(a) N oscillates at the forced frequency: median ratio in [0.95, 1.05]; (b) so does |F_t|; (c) the "
              "friction magnitude grows at least 2x; (d) |F_t|/N exceeds 0.5, a typical dry friction coefficient, "
              "before the end (a real disk would slip).")
    tw, fw = a.forced["pseudosteady"]
    ratios = {}
    for var in ("normal_force", "friction_force"):
        t, x = sp.signal_of(r, var)
        keep = t >= a.t_skip
        tf, f = sp.instantaneous_frequency(t[keep], x[keep], band=band(a, "pseudosteady"))
        ok = (tf >= tw[0]) & (tf <= tw[-1])
        ratios[var] = ratio_stats(f[ok] / np.interp(tf[ok], tw, fw))
    ds = r.dataset
    t = ds["t"].values
    F = ds["friction_force"].values
    T = float(t[-1])
    span = T - a.t_skip
    early = (t >= a.t_skip) & (t <= a.t_skip + 0.1 * span)
    late = t >= T - 0.1 * span
    growth = float(np.mean(F[late]) / np.mean(F[early])) if early.any() and late.any() else float("nan")
    rn = c.add("ratio_N_median", ratios["normal_force"][0], "1", "f(N) / f(w1): median")
    c.add("ratio_N_p5", ratios["normal_force"][1], "1", "f(N) / f(w1): 5 %")
    c.add("ratio_N_p95", ratios["normal_force"][2], "1", "f(N) / f(w1): 95 %")
    rf = c.add("ratio_Ft_median", ratios["friction_force"][0], "1", "f(|F_t|) / f(w1): median")
    c.add("ratio_Ft_p5", ratios["friction_force"][1], "1", "f(|F_t|) / f(w1): 5 %")
    c.add("ratio_Ft_p95", ratios["friction_force"][2], "1", "f(|F_t|) / f(w1): 95 %")
    c.add("friction_early_N", float(np.mean(F[early])) if early.any() else None, "N",
          "mean |F_t|, first 10 % after the start-up")
    c.add("friction_late_N", float(np.mean(F[late])), "N", "mean |F_t|, last 10 %")
    g = c.add("friction_growth", growth, "1", "growth late / early")
    mu = ds["friction_ratio"].values
    c.add("max_friction_ratio", float(np.max(mu[np.isfinite(mu)])), "1", "max |F_t|/N (16 s run)")
    tr, thr = t, np.degrees(ds["theta"].values)
    passed_half = False
    for lev in (0.1, 0.2, 0.5, 1.0):
        first, stays = threshold_times(tr, mu, lev)
        key = f"mu_{lev:g}".replace(".", "p")
        c.add(f"{key}_first_s", first, "s", f"|F_t|/N first reaches {lev:g} at t")
        c.add(f"{key}_stays_s", stays, "s", f"|F_t|/N stays above {lev:g} from t")
        c.add(f"{key}_stays_theta_deg", float(np.interp(stays, tr, thr)) if stays is not None else None, "deg",
              "theta then")
        if lev == 0.5 and first is not None:
            passed_half = True
    lr = runs.get("long")
    if lr is not None:
        mul = lr.dataset["friction_ratio"].values
        c.add("long_max_friction_ratio", float(np.max(mul[np.isfinite(mul)])), "1",
              f"continued run (to theta = {np.degrees(lr.dataset['theta'].values[-1]):.3g} deg): max |F_t|/N")
    c.conditions = [("(a) f(N)/f(w1) median in [0.95, 1.05]", rn is not None and 0.95 <= rn <= 1.05),
                    ("(b) f(|F_t|)/f(w1) median in [0.95, 1.05]", rf is not None and 0.95 <= rf <= 1.05),
                    ("(c) friction grows >= 2x", g is not None and g >= 2),
                    ("(d) |F_t|/N exceeds 0.5 before the end", passed_half)]
    c.verdict = verdict_from(c.conditions)
    st = c.metrics["mu_0p5_stays_s"].value
    st1 = c.metrics["mu_1_stays_s"].value
    mx = c.metrics["max_friction_ratio"].value
    if st1 is not None:
        slip = (f"and above 1 from t = {fmt(st1)} s (theta = {fmt(c.metrics['mu_1_stays_theta_deg'].value)} deg): "
                f"rolling without slip then needs a friction coefficient above 1, so a real disk slips, as the "
                f"paper suggests.")
    elif st is not None:
        slip = f"and reaches {fmt(mx)} at most: a real disk on a table with a lower friction coefficient slips."
    else:
        slip = f"but reaches only {fmt(mx)}: no sign of slipping in this run."
    c.finding = (f"Both forces oscillate at the forced frequency of w1 (ratios {fmt(rn)} for N, {fmt(rf)} for |F_t|) - "
                 f"which, by claim 3, is the nutation, not |psi'|/2 pi. The friction grows {fmt(g)}x; the friction "
                 f"ratio |F_t|/N stays above 0.5 from t = {fmt(st)} s "
                 f"(theta = {fmt(c.metrics['mu_0p5_stays_theta_deg'].value)} deg) {slip} In the continued run it "
                 f"reaches {fmt(c.metrics.get('long_max_friction_ratio', Metric(None, '', '')).value)}.")
    c.figures = ["c4_friction_ratio"]
    c.key_metrics = ("ratio_N_median", "ratio_Ft_median", "friction_growth", "mu_1_stays_s")
    return c


@register
def contact_point_path_is_circular(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 5 (docs/model.md sec. 10, 4): a circle fitted to the path of P."""
    r = runs["pseudosteady"]
    R = r.config.disk.radius
    c = Claim(5, "4", "P moves on a roughly circular path",
              "Fig. 7 shows that the movement of P over time is roughly circular, as expected with pseudosteady "
              "motion.",
              "A least-squares circle (Kasa fit) through the whole path of P: centre, radius, RMS and largest radial "
              "deviation; for comparison R cos(theta) at the start and end (the radius if the centre stood still).",
              "graded: RMS deviation <= 5 % of the fitted radius: reproduced; <= 20 %: partly; more: not reproduced.")
    ds = r.dataset
    x, y = ds["contact_x"].values, ds["contact_y"].values
    xc, yc, rad, dev = fit_circle(x, y)
    rms = float(np.sqrt(np.mean(dev**2)))
    th = ds["theta"].values
    c.add("centre_x_m", xc, "m", "fitted centre x")
    c.add("centre_y_m", yc, "m", "fitted centre y")
    c.add("radius_m", rad, "m", "fitted radius")
    rel = c.add("rms_dev_rel", rms / rad, "1", "RMS radial deviation / radius")
    c.add("rms_dev_m", rms, "m", "RMS radial deviation")
    c.add("max_dev_m", float(np.max(np.abs(dev))), "m", "largest radial deviation")
    c.add("Rcos_theta_start_m", R * math.cos(th[0]), "m", "R cos(theta) at the start")
    c.add("Rcos_theta_end_m", R * math.cos(th[-1]), "m", "R cos(theta) at the end")
    c.add("centre_drift_m", float(np.hypot(ds["x1"].values[-1] - ds["x1"].values[0],
                                           ds["y1"].values[-1] - ds["y1"].values[0])), "m",
          "displacement of the disk centre over the run")
    c.conditions = [("RMS deviation <= 5 % of the radius", rel <= 0.05),
                    ("RMS deviation <= 20 % of the radius", rel <= 0.20)]
    c.verdict = REPRODUCED if rel <= 0.05 else (PARTLY if rel <= 0.20 else NOT_REPRODUCED)
    c.finding = (f"P runs round a circle of radius {fmt(rad)} m centred at ({fmt(xc)}, {fmt(yc)}) m with an RMS "
                 f"deviation of {fmt(rms)} m ({fmt(100 * rel)} %): the radius grows from R cos(theta0) to about R as "
                 f"the disk declines, while the centre stays almost still.")
    c.figures = ["c5_path_fit"]
    c.key_metrics = ("radius_m", "rms_dev_rel")
    return c


@register
def softer_disk_changes_loudness_not_pitch(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 6 (docs/model.md sec. 10, 5): E halved, vibration amplitude and forced frequency compared."""
    stiff, soft = runs["pseudosteady"], runs["soft"]
    c = Claim(6, "5", "Halving E increases the vibration but leaves the forced frequency unchanged",
              "Fig. 8 (E halved, k = 27 141 1/s): the magnitude of the vibration increases, the forced frequency "
              "stays the same; the material affects the loudness and quality of the sound, not its pitch.",
              "Over the span both runs cover (after the start-up): the ratio soft/stiff of the sustained vibration "
              "amplitude (median envelope of w1 - w1_qs, band [0.5 Hz, f_nat/2]), of the mean sag |w1|, and of the "
              "instantaneous forced frequency at the same times (median); the linearised natural frequencies of both.",
              "(a) the vibration amplitude increases: ratio >= 1.2; (b) the forced frequency is unchanged: median "
              "ratio within 2 % of 1.")
    T = min(float(stiff.dataset["t"].values[-1]), float(soft.dataset["t"].values[-1]))
    amps, sags = {}, {}
    for name, rr in (("stiff", stiff), ("soft", soft)):
        te, env = forced_envelope(rr, band(a, "pseudosteady" if name == "stiff" else "soft"), a.t_skip)
        amps[name] = median_in(te, env, a.t_skip, T - EDGE_S)
        t = rr.dataset["t"].values
        m = (t >= a.t_skip) & (t <= T)
        sags[name] = float(np.mean(np.abs(rr.dataset["w1"].values[m])))
    t1, f1 = after(*a.forced["pseudosteady"], a.t_skip)
    t2, f2 = after(*a.forced["soft"], a.t_skip)
    ok = (t2 >= t1[0]) & (t2 <= min(t1[-1], T)) if t1.size else np.zeros(t2.size, bool)
    q = f2[ok] / np.interp(t2[ok], t1, f1)
    fr = c.add("forced_freq_ratio_median", float(np.median(q)) if q.size else None, "1",
               "forced frequency soft / stiff: median")
    c.add("forced_freq_ratio_p5", float(np.percentile(q, 5)) if q.size else None, "1", "forced frequency ratio: 5 %")
    c.add("forced_freq_ratio_p95", float(np.percentile(q, 95)) if q.size else None, "1",
          "forced frequency ratio: 95 %")
    ar = c.add("vibration_amplitude_ratio", amps["soft"] / amps["stiff"], "1", "vibration amplitude soft / stiff")
    c.add("vibration_amplitude_stiff_m", amps["stiff"], "m", "vibration amplitude, E = 193 GPa")
    c.add("vibration_amplitude_soft_m", amps["soft"], "m", "vibration amplitude, E = 96.5 GPa")
    c.add("sag_ratio", sags["soft"] / sags["stiff"], "1", "mean |w1| soft / stiff (the quasi-static sag, ~1/E)")
    c.add("f_nat_stiff_Hz", a.f_nat_lin["pseudosteady"], "Hz", "natural frequency, E = 193 GPa")
    c.add("f_nat_soft_Hz", a.f_nat_lin["soft"], "Hz", "natural frequency, E = 96.5 GPa")
    c.add("f_nat_ratio", a.f_nat_lin["soft"] / a.f_nat_lin["pseudosteady"], "1", "natural frequency soft / stiff")
    c.add("span_s", T - a.t_skip, "s", "compared span")
    c.conditions = [("(a) vibration amplitude ratio >= 1.2", ar is not None and ar >= 1.2),
                    ("(b) forced frequency ratio within 2 % of 1", fr is not None and abs(fr - 1) <= 0.02)]
    c.verdict = verdict_from(c.conditions)
    c.finding = (f"With E halved the vibration is {fmt(ar)}x larger (the sag {fmt(sags['soft'] / sags['stiff'])}x) "
                 f"and the forced frequency is the same (ratio {fmt(fr)}): pitch set by the rolling, loudness by the "
                 f"material. The natural frequency, which colours the sound, drops to {fmt(a.f_nat_lin['soft'])} Hz "
                 f"(x {fmt(a.f_nat_lin['soft'] / a.f_nat_lin['pseudosteady'])}, i.e. 1/sqrt(2)).")
    c.figures = ["c6_soft_vs_stiff"]
    c.key_metrics = ("vibration_amplitude_ratio", "forced_freq_ratio_median")
    return c


@register
def nonsteady_motion_becomes_pseudosteady(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 7 (docs/model.md sec. 10, 6): the nonsteady run's nutation dies down to the pseudosteady state."""
    ns, ps = runs["nonsteady"], runs["pseudosteady"]
    c = Claim(7, "6", "The nonsteady motion settles into pseudosteady motion",
              "Figs 9-11: the nonsteady motion degenerates into pseudosteady motion as theta decreases; the initial "
              "vibrations decrease and by the end the forced frequency tracks psi' as in the pseudosteady motion.",
              "Nutation amplitude of theta: half its peak-to-peak (deg) in consecutive 1 s windows, a parabola "
              "removed from each; its largest value in the first quarter of the run and its median over the last "
              "quarter, compared with the pseudosteady run's over its last quarter. The forced frequency over "
              "|psi'|/2 pi in the second half of the nonsteady run against the same ratio in the pseudosteady run "
              "(claim 3).",
              "(a) the nutation settles: last-quarter median <= 10 % of the first-quarter maximum; (b) the motion then "
              "has the pseudosteady run's forced-frequency ratio: within 5 %.")
    te, env = nutation_amplitude(ns)
    T = float(ns.dataset["t"].values[-1])
    early = float(np.max(env[te <= max(0.25 * T, te[0])]))
    late = median_in(te, env, min(0.75 * T, te[-1]), T)
    tp, envp = nutation_amplitude(ps)
    Tp = float(ps.dataset["t"].values[-1])
    late_ps = median_in(tp, envp, min(0.75 * Tp, tp[-1]), Tp)
    tf, f = a.forced["nonsteady"]
    m = tf >= 0.5 * T
    q_ns = f[m] / (np.abs(interp(ns, "psi_dot", tf[m])) / (2 * math.pi))
    tf2, f2 = after(*a.forced["pseudosteady"], a.t_skip)
    q_ps = f2 / (np.abs(interp(ps, "psi_dot", tf2)) / (2 * math.pi))
    c.add("nutation_early_max_deg", early, "deg", "nutation amplitude, max over the first quarter")
    c.add("nutation_late_median_deg", late, "deg", "nutation amplitude, median over the last quarter")
    rel = c.add("late_over_early", late / early if early > 0 else float("nan"), "1", "last quarter / first quarter")
    c.add("pseudosteady_late_median_deg", late_ps, "deg", "pseudosteady run: median over its last quarter")
    c.add("late_over_pseudosteady", late / late_ps if late_ps > 0 else float("nan"), "1",
          "nonsteady / pseudosteady, last quarters")
    rns = c.add("ratio_psi_median_second_half", float(np.median(q_ns)) if q_ns.size else None, "1",
                "nonsteady, second half: f / (|psi'|/2 pi), median")
    rps = c.add("ratio_psi_median_pseudosteady", float(np.median(q_ps)) if q_ps.size else None, "1",
                "pseudosteady: f / (|psi'|/2 pi), median")
    th = np.degrees(ns.dataset["theta"].values)
    c.add("theta_end_deg", float(th[-1]), "deg", "nonsteady run: theta at the end")
    same = rns is not None and rps is not None and abs(rns / rps - 1) <= 0.05
    c.conditions = [("(a) last quarter <= 10 % of the first", rel is not None and rel <= 0.1),
                    ("(b) forced-frequency ratio within 5 % of the pseudosteady run's", same)]
    c.verdict = verdict_from(c.conditions)
    c.finding = (f"The large initial nutation ({fmt(early)} deg) dies down to {fmt(late)} deg "
                 f"({fmt(rel)} of it; the pseudosteady run has {fmt(late_ps)} deg), and the forced frequency then "
                 f"relates to psi' as in the pseudosteady run ({fmt(rns)} vs {fmt(rps)}). As in claim 3 that ratio is "
                 f"not 1: 'tracks psi'' holds only as proportionality.")
    c.figures = ["c7_nutation"]
    c.key_metrics = ("late_over_early", "ratio_psi_median_second_half", "ratio_psi_median_pseudosteady")
    return c


@register
def contact_is_lost_at_small_angles(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 8 (docs/model.md sec. 10, 7): does the normal force of the continued run reach zero?"""
    r = runs["long"]
    c = Claim(8, "7", "Loss of contact at small inclination",
              "The vibrations support the conjecture of Kessler & O'Reilly that the disk loses contact with the "
              "surface at small angles of inclination, which contributes to the abrupt end of the motion.",
              "The pseudosteady run continued (run.t_end = 40 s, run.theta_min_deg = 0.01) until theta = 0.01 deg "
              "or the normal force reaches zero (the simulator stops with status contact_lost): does N reach zero, "
              "when, at what theta; the smallest N and its theta; the normal force's oscillation (peak-to-peak over "
              "the last 0.5 s) relative to the weight m g.",
              "graded: N reaches 0 before theta = 0.01 deg: reproduced; the smallest N is <= 10 % of m g: partly; "
              "otherwise: not reproduced.")
    ds = r.dataset
    t = ds["t"].values
    N = ds["normal_force"].values
    th = np.degrees(ds["theta"].values)
    mg = r.config.mass * r.config.gravity.g
    i = int(np.argmin(N))
    lost = r.summary.get("status") == "contact_lost" or bool(np.any(N <= 0))
    last = t >= t[-1] - 0.5
    c.add("status", str(r.summary.get("status")), "", "how the continued run ended")
    c.add("t_end_s", float(t[-1]), "s", "end of the continued run")
    c.add("theta_end_deg", float(th[-1]), "deg", "theta at the end")
    c.add("contact_lost_at_s", float(t[np.argmax(N <= 0)]) if lost else None, "s", "N reaches 0 at t")
    c.add("contact_lost_theta_deg", float(th[np.argmax(N <= 0)]) if lost else None, "deg", "theta then")
    c.add("min_N_N", float(N[i]), "N", "smallest normal force")
    rel = c.add("min_N_over_mg", float(N[i] / mg), "1", "smallest N / m g")
    c.add("min_N_t_s", float(t[i]), "s", "at t")
    c.add("min_N_theta_deg", float(th[i]), "deg", "at theta")
    c.add("weight_N", mg, "N", "m g")
    c.add("N_ptp_end_over_mg", float(np.ptp(N[last]) / mg), "1", "N peak-to-peak over the last 0.5 s / m g")
    late = t >= a.t_skip
    j = int(np.flatnonzero(late)[np.argmin(N[late])]) if late.any() else i
    c.add("min_N_after_startup_over_mg", float(N[j] / mg), "1",
          f"smallest N / m g after the start-up (t >= {a.t_skip:g} s)")
    c.add("min_N_after_startup_t_s", float(t[j]), "s", "at t")
    c.add("min_N_after_startup_theta_deg", float(th[j]), "deg", "at theta")
    small = th < 1.0
    c.add("min_N_below_1deg_over_mg", float(np.min(N[small]) / mg) if small.any() else None, "1",
          "smallest N / m g while theta < 1 deg")
    others = {k: float(np.min(v.dataset["normal_force"].values)) for k, v in runs.items() if k != "long"}
    c.add("min_N_all_other_runs_N", min(others.values()), "N", "smallest N in the other runs")
    c.conditions = [("N reaches 0 before theta = 0.01 deg", lost), ("smallest N <= 10 % of m g", rel <= 0.1)]
    c.verdict = REPRODUCED if lost else (PARTLY if rel <= 0.1 else NOT_REPRODUCED)
    if lost:
        c.finding = (f"The normal force reaches zero at t = {fmt(c.metrics['contact_lost_at_s'].value)} s, theta = "
                     f"{fmt(c.metrics['contact_lost_theta_deg'].value)} deg.")
    else:
        c.finding = (f"Not in this model: continued to theta = {fmt(th[-1])} deg (t = {fmt(t[-1])} s), the normal "
                     f"force never reaches zero; its smallest value is {fmt(N[i])} N = {fmt(rel)} m g (at t = "
                     f"{fmt(t[i])} s, theta = {fmt(th[i])} deg, the start-up transient; after it, "
                     f"{fmt(c.metrics['min_N_after_startup_over_mg'].value)} m g; below 1 deg, "
                     f"{fmt(c.metrics['min_N_below_1deg_over_mg'].value)} m g), and at the end it oscillates by "
                     f"only {fmt(100 * c.metrics['N_ptp_end_over_mg'].value)} % of m g peak-to-peak. In this model "
                     f"the vibration of its one axisymmetric bending mode is far too weak to lift the disk; the "
                     f"paper's support for the conjecture is not reproduced.")
    c.figures = ["c8_normal_force"]
    c.key_metrics = ("status", "theta_end_deg", "min_N_after_startup_over_mg", "min_N_below_1deg_over_mg")
    return c


@register
def friction_lets_it_slip_and_lift_off(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 9 (beyond the paper; docs/model.md sec. 10, 3 and 7 with a real contact): the paper's case
    with unilateral contact and Coulomb friction (docs/contact.md), mu = 0.2, 0.4, 0.8: when does it
    slip, how long does it slide, does it lose contact before theta = 0.5 deg?"""
    from eulerdisk.analysis.report.cases import FRICTION_MUS, FRICTION_THETA_MIN_DEG

    c = Claim(9, "7", "Slip and lift-off with Coulomb friction (beyond the paper)",
              "The paper's contact rolls without slipping and never leaves the table; it suggests that the disk "
              "slips near the end (the friction force grows) and that vibration lifts it off the table at small "
              "angles (the conjecture of Kessler & O'Reilly).",
              f"The pseudosteady case with contact.model = coulomb and mu = "
              f"{', '.join(f'{m:g}' for m in FRICTION_MUS)} (restitution 0), run until theta = "
              f"{FRICTION_THETA_MIN_DEG:g} deg: the slip onset (against the time the rolling run's |F_t|/N first "
              f"reaches mu), the time spent sliding, the first lift-off, the impacts and the smallest normal force "
              f"in contact.",
              "the conjecture is reproduced with friction for a mu when the disk loses contact (a lift-off) before "
              f"theta = {FRICTION_THETA_MIN_DEG:g} deg; one condition per mu, verdict by the general rule.")
    rolling = runs.get("long", runs.get("pseudosteady"))
    ratio = rolling.dataset["friction_ratio"].values
    t_roll = rolling.dataset["t"].values
    mg = rolling.config.mass * rolling.config.gravity.g
    conditions = []
    parts = []
    for mu in FRICTION_MUS:
        r = runs[f"friction_{mu:g}"]
        s = r.summary
        tag = f"{mu:g}"
        passes = np.flatnonzero(ratio >= mu)
        t_need = float(t_roll[passes[0]]) if passes.size else None
        c.add(f"rolling_needs_mu_at_s_{tag}", t_need, "s", f"mu = {tag}: the rolling run's |F_t|/N first >= mu at t")
        onset = c.add(f"slip_onset_s_{tag}", s.get("slip_onset_s"), "s", f"mu = {tag}: slip starts at t")
        t_final = c.add(f"t_final_s_{tag}", s.get("t_final_s"), "s", f"mu = {tag}: the run ends at t")
        sliding = c.add(f"time_sliding_s_{tag}", s.get("time_sliding_s"), "s", f"mu = {tag}: time sliding")
        c.add(f"sliding_fraction_{tag}", (sliding / t_final) if sliding is not None and t_final else None, "1",
              f"mu = {tag}: fraction of the run sliding")
        flight = c.add(f"first_flight_s_{tag}", s.get("first_flight_s"), "s", f"mu = {tag}: first lift-off at t")
        c.add(f"n_impacts_{tag}", s.get("n_impacts"), "", f"mu = {tag}: impacts")
        c.add(f"n_slip_onsets_{tag}", s.get("n_slip_onsets"), "", f"mu = {tag}: slip onsets")
        theta_end = c.add(f"theta_end_deg_{tag}", s.get("theta_final_deg"), "deg", f"mu = {tag}: theta at the end")
        n_min = s.get("min_normal_force_N")
        c.add(f"min_N_over_mg_{tag}", n_min / mg if n_min is not None else None, "1",
              f"mu = {tag}: smallest N / m g in contact")
        c.add(f"status_{tag}", str(s.get("status")), "", f"mu = {tag}: how the run ended")
        lifted = flight is not None
        conditions.append((f"mu = {tag}: loses contact before theta = {FRICTION_THETA_MIN_DEG:g} deg", lifted))
        parts.append(f"mu = {tag}: slips at {fmt(onset)} s (rolling needs mu at {fmt(t_need)} s), slides "
                     f"{fmt(sliding)} s of {fmt(t_final)} s, "
                     + (f"lifts off at {fmt(flight)} s" if lifted else f"never lifts off (theta = {fmt(theta_end)} "
                        f"deg at the end)"))
    c.conditions = conditions
    c.verdict = verdict_from(conditions)
    c.finding = "; ".join(parts) + "."
    c.key_metrics = tuple(f"{k}_{m:g}" for m in FRICTION_MUS for k in ("slip_onset_s", "first_flight_s"))
    return c


def end_of_spin_exponent(ds, lo_deg: float, hi_deg: float) -> tuple[float | None, float | None]:
    """``(p, t0)`` of ``theta = A (t0 - t)^p`` fitted (least squares on ``log theta``, ``A``,
    ``p``, ``t0`` free) to the samples with ``lo_deg < theta < hi_deg``; ``(None, None)`` if the
    run has fewer than 200 samples there or the fit fails."""
    from scipy.optimize import curve_fit

    t, th = ds["t"].values, ds["theta"].values
    sel = (np.degrees(th) > lo_deg) & (np.degrees(th) < hi_deg)
    if sel.sum() < 200:
        return None, None

    def law(tt, log_a, p, t0):
        return log_a + p * np.log(np.maximum(t0 - tt, 1e-300))

    try:
        (_, p, t0), _ = curve_fit(law, t[sel], np.log(th[sel]), p0=[0.0, 1.0, float(t[-1])], maxfev=20000)
    except RuntimeError:
        return None, None
    return float(p), float(t0)


@register
def real_disks_slip_but_end_as_they_roll(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 10 (beyond the paper): the toy and the quarter with Coulomb contact: slip onset, the
    fraction of the spin spent sliding, flight, and the end-of-spin law against the rolling run's."""
    from eulerdisk.analysis.report.cases import END_FIT_DEG, REAL_DISK_MU, REAL_DISKS

    lo, hi = END_FIT_DEG
    c = Claim(10, "7", "Real disks with friction: slip and the end of the spin (beyond the paper)",
              "The paper's contact rolls without slipping. Real disks slip, at least late in the spin (Caps et al., "
              "Phys. Rev. E 69, 056610 (2004)); the rolling toy needs |F_t|/N = 27 before its end, which no table "
              "provides.",
              f"The toy and the quarter presets (rolling resistance; the rigid disk integrated, the bending "
              f"quasi-static) to theta = 0.01 deg, as they are (contact.model = coulomb, mu = "
              f"{REAL_DISK_MU:g}, restitution 0) and with the paper's contact (contact.model = rolling). mu is an "
              f"ESTIMATE (dry metal on glass or a hard "
              f"table is usually quoted at 0.3-0.7; no measurement of the toy's or a coin's friction was found): the "
              f"numbers are those of this mu. Measured: the slip onset, the fraction of the spin spent sliding, "
              f"lift-offs and impacts, the end of the spin t_final, and the exponent p of theta = A (t0 - t)^p "
              f"fitted on {lo:g} < theta < {hi:g} deg, against the rolling run's.",
              "supported for a disk when it slips before its end, never leaves the table, and ends as it rolls: "
              "p within 5 % and t_final within 1 % of the rolling run's; one condition per disk, verdict by the "
              "general rule.")
    conditions = []
    parts = []
    for d in REAL_DISKS:
        roll, coul = runs[f"{d}_rolling"], runs[f"{d}_coulomb"]
        s, sr = coul.summary, roll.summary
        onset = c.add(f"slip_onset_s_{d}", s.get("slip_onset_s"), "s", f"{d}: slip starts at t")
        t_final = c.add(f"t_final_s_{d}", s.get("t_final_s"), "s", f"{d}: the spin ends at t (coulomb)")
        t_roll = c.add(f"t_final_rolling_s_{d}", sr.get("t_final_s"), "s", f"{d}: the spin ends at t (rolling)")
        sliding = s.get("time_sliding_s")
        frac = c.add(f"sliding_fraction_{d}", sliding / t_final if sliding is not None and t_final else None, "1",
                     f"{d}: fraction of the spin sliding")
        flight = c.add(f"first_flight_s_{d}", s.get("first_flight_s"), "s", f"{d}: first lift-off at t")
        c.add(f"n_impacts_{d}", s.get("n_impacts"), "", f"{d}: impacts")
        c.add(f"n_slip_onsets_{d}", s.get("n_slip_onsets"), "", f"{d}: slip onsets")
        c.add(f"max_friction_ratio_rolling_{d}", sr.get("max_friction_ratio"), "1",
              f"{d}: the largest |F_t|/N the rolling run needs")
        p_c, _ = end_of_spin_exponent(coul.dataset, lo, hi)
        p_r, _ = end_of_spin_exponent(roll.dataset, lo, hi)
        p_c = c.add(f"end_exponent_{d}", p_c, "1", f"{d}: p of theta ~ (t0 - t)^p (coulomb)")
        p_r = c.add(f"end_exponent_rolling_{d}", p_r, "1", f"{d}: p (rolling)")
        same_end = (p_c is not None and p_r is not None and abs(p_c / p_r - 1) <= 0.05
                    and t_final is not None and t_roll is not None and abs(t_final / t_roll - 1) <= 0.01)
        ok = onset is not None and flight is None and same_end
        conditions.append((f"{d}: slips, never flies, ends as it rolls (p within 5 %, t_final within 1 %)", ok))
        flies = "never leaves the table" if flight is None else f"lifts off at {fmt(flight)} s"
        parts.append(f"the {d} slips at {fmt(onset)} s, slides {fmt(100 * frac if frac is not None else None)} % "
                     f"of its spin, {flies}"
                     f", and ends at {fmt(t_final)} s (rolling: {fmt(t_roll)} s) with p = {fmt(p_c)} (rolling: "
                     f"{fmt(p_r)})")
    c.conditions = conditions
    c.verdict = verdict_from(conditions)
    c.finding = ("With mu = " + f"{REAL_DISK_MU:g}: " + "; ".join(parts) + ". The rolling resistance, not the "
                 "slip, sets the end of the spin here; the slip removes the impossible friction (the rolling runs "
                 "need |F_t|/N far above any material's mu).")
    c.key_metrics = tuple(f"{k}_{d}" for d in REAL_DISKS for k in ("slip_onset_s", "sliding_fraction", "end_exponent"))
    return c


def _spectral_peak(t: np.ndarray, x: np.ndarray, a: float, b: float) -> float | None:
    """The strongest line of ``x`` over ``[a, b]`` [Hz] (Hann window, zero padded x8, the log peak
    interpolated by a parabola); None for too short a span."""
    m = (t >= a) & (t <= b)
    if m.sum() < 16:
        return None
    y = x[m] - x[m].mean()
    dt = float(t[1] - t[0])
    n = 1 << int(math.ceil(math.log2(y.size * 8)))
    spec = np.abs(np.fft.rfft(y * np.hanning(y.size), n))
    f = np.fft.rfftfreq(n, dt)
    i = int(np.argmax(spec[1:-1])) + 1
    lo, mid, hi = np.log(spec[i - 1:i + 2] + 1e-300)
    den = lo - 2 * mid + hi
    return float(f[i] + (0.5 * (lo - hi) / den if den != 0 else 0.0) * (f[1] - f[0]))


def _windows(T: float) -> list[tuple[float, float]]:
    """2 s windows after the modes' start-up ring-down (from 2 s), or the run's last 2 s if shorter."""
    out = [(a, a + 2.0) for a in (2.0, 5.0) if a + 2.0 <= T]
    return out or [(max(0.5, T - 2.0), T)]


@register
def contact_is_kept_with_the_rim_free_to_bend(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 11 (beyond the paper; docs/model.md sec. 10, 7 asked of a richer model, docs/modes.md): the
    paper's case A with the free plate's modes up to (1,1), whose (2,0) pair moves the rim where the disk
    touches the table: does the normal force reach zero before theta = 0.5 deg?"""
    r, one = runs["free_plate"], runs["long"]
    c = Claim(11, "7", "Loss of contact with the rim free to bend (beyond the paper)",
              "The paper's support for the lift-off conjecture rests on a model whose one bending shape leaves the "
              "rim undeformed; the free plate's lowest mode (2,0) moves the rim at the contact point.",
              "The pseudosteady case with model.basis = free-plate (the modes up to (1,1): 7 coordinates, "
              "dissipation.sgn = tanh), run until theta = 0.5 deg or N = 0 (status contact_lost): does N reach 0; "
              "the smallest N after the modes' start-up (t >= 2 s: they start undeformed under the load and ring "
              "down), its oscillation against the one-mode model's (claim 8's run, over the same span and theta >= "
              "0.5 deg); each mode's frequency in the body frame against n |psi'| (2 s windows).",
              "graded, as claim 8: N reaches 0 before theta = 0.5 deg: reproduced; the smallest N after the "
              "start-up is <= 10 % of m g: partly; otherwise: not reproduced.")
    ds, d1 = r.dataset, one.dataset
    t, N, th = ds["t"].values, ds["normal_force"].values, np.degrees(ds["theta"].values)
    mg = r.config.mass * r.config.gravity.g
    lost = r.summary.get("status") == "contact_lost" or bool(np.any(N <= 0))
    late = t >= 2.0
    j = int(np.flatnonzero(late)[np.argmin(N[late])]) if late.any() else int(np.argmin(N))
    c.add("status", str(r.summary.get("status")), "", "how the run ended")
    c.add("t_end_s", float(t[-1]), "s", "end of the run")
    c.add("theta_end_deg", float(th[-1]), "deg", "theta at the end")
    c.add("contact_lost_at_s", float(t[np.argmax(N <= 0)]) if lost else None, "s", "N reaches 0 at t")
    rel = c.add("min_N_after_startup_over_mg", float(N[j] / mg), "1", "smallest N / m g after the start-up (t >= 2 s)")
    c.add("min_N_after_startup_theta_deg", float(th[j]), "deg", "at theta")
    c.add("min_N_startup_over_mg", float(np.min(N[~late]) / mg) if (~late).any() else None, "1",
          "smallest N / m g in the start-up (t < 2 s: the modes released undeformed)")
    c.add("N_ptp_after_startup_over_mg", float(np.ptp(N[late]) / mg) if late.any() else None, "1",
          "N peak-to-peak after the start-up / m g")
    t1 = d1["t"].values
    m1 = (t1 >= 2.0) & (t1 <= t[-1]) & (np.degrees(d1["theta"].values) >= 0.5)
    c.add("one_mode_N_ptp_over_mg", float(np.ptp(d1["normal_force"].values[m1]) / mg) if m1.any() else None, "1",
          "the paraboloid's N peak-to-peak over the same span / m g (claim 8's run)")
    c.add("max_rim_deflection_mm", 1e3 * float(np.max(np.abs(ds["rim_deflection"].values[late]))) if late.any()
          else None, "mm", "largest rim deflection at P after the start-up")
    psi = np.abs(ds["psi_dot"].values) / (2 * math.pi)
    ratios = []
    for lo, hi in _windows(float(t[-1])):
        w = (t >= lo) & (t <= hi)
        for n, name in ((2, "q_2_0_cos"), (3, "q_3_0_cos"), (1, "q_1_1_cos")):
            f = _spectral_peak(t, ds[name].values, lo, hi)
            if f is not None:
                ratios.append(f / (n * float(psi[w].mean())))
    c.add("mode_over_n_psi_min", min(ratios) if ratios else None, "1", "each mode's frequency / (n |psi'|): least")
    c.add("mode_over_n_psi_max", max(ratios) if ratios else None, "1", "each mode's frequency / (n |psi'|): most")
    c.add("first_order_warnings", sum("first-order" in w for w in r.summary.get("model_warnings") or []), "",
          "runs' warnings that the first-order contact left its range")
    c.conditions = [("N reaches 0 before theta = 0.5 deg", lost),
                    ("smallest N after the start-up <= 10 % of m g", rel <= 0.1)]
    c.verdict = REPRODUCED if lost else (PARTLY if rel <= 0.1 else NOT_REPRODUCED)
    if lost:
        c.finding = (f"With the rim free to bend the normal force reaches zero at t = "
                     f"{fmt(c.metrics['contact_lost_at_s'].value)} s.")
    else:
        c.finding = (f"Not with the rim free to bend either: to theta = {fmt(th[-1])} deg (t = {fmt(t[-1])} s) the "
                     f"normal force stays above {fmt(rel)} m g after the modes' start-up; it oscillates by "
                     f"{fmt(100 * c.metrics['N_ptp_after_startup_over_mg'].value)} % of m g peak-to-peak (the "
                     f"one-mode model: {fmt(100 * (c.metrics['one_mode_N_ptp_over_mg'].value or float('nan')))} %). "
                     f"The modes follow the load that travels round the rim (their frequencies are "
                     f"{fmt(c.metrics['mode_over_n_psi_min'].value)}-{fmt(c.metrics['mode_over_n_psi_max'].value)} "
                     f"x n |psi'|, far below their own), bending the rim at P by up to "
                     f"{fmt(c.metrics['max_rim_deflection_mm'].value)} mm, instead of ringing; only the start-up "
                     f"from the undeformed disk dips to {fmt(c.metrics['min_N_startup_over_mg'].value)} m g.")
    c.key_metrics = ("status", "theta_end_deg", "min_N_after_startup_over_mg", "N_ptp_after_startup_over_mg")
    return c


@register
def softer_disk_with_the_free_plate_keeps_its_pitch(runs: dict[str, Any], a: Analysis) -> Claim:
    """Claim 12 (beyond the paper; docs/model.md sec. 10, 5 asked of the free plate's modes): E halved."""
    stiff, soft = runs["free_plate"], runs["free_plate_soft"]
    c = Claim(12, "5", "Halving E with the rim free to bend: louder, same pitch (beyond the paper)",
              "Fig. 8 (E halved): the vibration grows, the forced frequency stays; asked again of the free plate's "
              "modes, whose forced frequencies are n |psi'|.",
              "Both runs with model.basis = free-plate (modes up to (1,1), sgn = tanh): the (2,0) mode's frequency "
              "(spectral peak of q_2_0_cos) in 2 s windows after the start-up, soft / stiff; the largest rim "
              "deflection at P after the start-up, soft / stiff.",
              "(a) the vibration grows: rim deflection ratio >= 1.2; (b) the pitch is unchanged: the (2,0) "
              "frequency ratio within 2 % of 1 in every window.")
    T = min(float(stiff.dataset["t"].values[-1]), float(soft.dataset["t"].values[-1]))
    freq_ratios = []
    for lo, hi in _windows(T):
        f1 = _spectral_peak(stiff.dataset["t"].values, stiff.dataset["q_2_0_cos"].values, lo, hi)
        f2 = _spectral_peak(soft.dataset["t"].values, soft.dataset["q_2_0_cos"].values, lo, hi)
        if f1 and f2:
            freq_ratios.append(f2 / f1)
            c.add(f"q20_stiff_Hz_{lo:g}", f1, "Hz", f"(2,0) frequency, E = 193 GPa, {lo:g}-{hi:g} s")
            c.add(f"q20_soft_Hz_{lo:g}", f2, "Hz", f"(2,0) frequency, E = 96.5 GPa, {lo:g}-{hi:g} s")
    amp = {}
    for name, rr in (("stiff", stiff), ("soft", soft)):
        t = rr.dataset["t"].values
        m = (t >= min(2.0, 0.5 * T)) & (t <= T)
        amp[name] = float(np.max(np.abs(rr.dataset["rim_deflection"].values[m])))
    ar = c.add("rim_deflection_ratio", amp["soft"] / amp["stiff"], "1", "largest rim deflection at P, soft / stiff")
    worst = c.add("pitch_ratio_worst", max(freq_ratios, key=lambda q: abs(q - 1)) if freq_ratios else None, "1",
                  "(2,0) frequency soft / stiff: the farthest from 1")
    c.add("soft_t_end_s", float(soft.dataset["t"].values[-1]), "s", "end of the softer disk's run")
    c.conditions = [("(a) rim deflection ratio >= 1.2", ar >= 1.2),
                    ("(b) (2,0) frequency ratio within 2 % of 1", worst is not None and abs(worst - 1) <= 0.02)]
    c.verdict = verdict_from(c.conditions)
    c.finding = (f"With E halved the rim at P bends {fmt(ar)}x as much and the (2,0) mode's frequency is the same "
                 f"(ratio {fmt(worst)} at the farthest): the modes' pitch is n |psi'|, set by the rolling, as the "
                 f"paper found for its one mode.")
    c.key_metrics = ("rim_deflection_ratio", "pitch_ratio_worst")
    return c
