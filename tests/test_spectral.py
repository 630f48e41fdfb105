"""eulerdisk.analysis.spectral: estimators checked on signals with known answers, then on runs."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

import eulerdisk
from eulerdisk.analysis import spectral as sp

FS = 2000.0


def _t(duration: float) -> np.ndarray:
    return np.arange(int(duration * FS)) / FS


def test_instantaneous_frequency_of_a_pure_tone_and_a_chirp():
    t = _t(10.0)
    tf, f = sp.instantaneous_frequency(t, np.sin(2 * np.pi * 3.7 * t + 0.3), band=(0.5, 40))
    assert f.size >= 35
    mid = (tf > 2) & (tf < 8)  # the 0.5 Hz edge of the filter blurs about one of its periods at each end
    assert np.allclose(f[mid], 3.7, rtol=1e-3)
    assert np.allclose(f, 3.7, rtol=1e-2)
    _, f0 = sp.instantaneous_frequency(t, np.sin(2 * np.pi * 3.7 * t + 0.3))  # no filter
    assert np.allclose(f0, 3.7, rtol=5e-4)  # only the fitted line removed
    # linear chirp 2 -> 12 Hz: f(t) = 2 + t
    x = np.sin(2 * np.pi * (2 * t + 0.5 * t**2))
    tf, f = sp.instantaneous_frequency(t, x, band=(0.5, 40))
    mid = (tf > 2) & (tf < 8)
    assert np.allclose(f[mid], 2 + tf[mid], rtol=2e-3)  # 1/period is exact at mid-period for a linear chirp
    th, fh = sp.instantaneous_frequency(t, x, band=(0.5, 40), method="hilbert", smooth_s=0.25)
    mid = (th > 2) & (th < 8)
    assert np.allclose(fh[mid], 2 + th[mid], rtol=2e-3)
    with pytest.raises(ValueError):
        sp.instantaneous_frequency(t, x, method="nope")


def test_hysteresis_ignores_a_weak_second_tone():
    t = _t(8.0)
    # a 2 Hz tone with a short 60 Hz burst near each trough: without hysteresis, extra crossings
    x = np.sin(2 * np.pi * 2 * t) + 0.15 * np.sin(2 * np.pi * 60 * t) * (np.abs(np.sin(2 * np.pi * 2 * t)) < 0.1)
    _, f0 = sp.instantaneous_frequency(t, x, band=None, hysteresis=0.0)
    _, f1 = sp.instantaneous_frequency(t, x, band=None, hysteresis=0.3)
    assert np.allclose(f1[1:-1], 2.0, rtol=2e-3)
    assert f0.max() > 3.5  # the naive estimator counts the burst too, so the test can tell


def test_envelope_dominant_frequency_and_band_pass():
    t = _t(8.0)
    amp = 1.0 + 0.5 * np.sin(2 * np.pi * 0.25 * t)
    x = amp * np.sin(2 * np.pi * 20 * t) + 3.0 * np.sin(2 * np.pi * 1.0 * t) + 0.2 * np.sin(2 * np.pi * 150 * t)
    te, env = sp.amplitude_envelope(t, x, band=(10, 40))
    mid = (te > 1) & (te < 7)
    assert np.allclose(env[mid], amp[mid], atol=0.02)
    f, p = sp.dominant_frequency(t, x, 100, 200)
    assert f == pytest.approx(150.0, rel=1e-4)
    assert p == pytest.approx(0.2**2 / 2, rel=0.05)  # "spectrum" scaling: A^2/2
    assert sp.dominant_frequency(t, x, 0.2, 5)[0] == pytest.approx(1.0, rel=1e-3)
    y = sp.bandpass(t, x, 100, 200)
    assert np.std(y[2000:-2000]) == pytest.approx(0.2 / math.sqrt(2), rel=0.02)
    with pytest.raises(ValueError):
        sp.bandpass(t, x, 5, 1)


def test_spectrogram_ridge_follows_a_chirp_with_a_guide():
    t = _t(12.0)
    ft = 5 + 2 * t  # 5 -> 29 Hz
    x = np.sin(2 * np.pi * (5 * t + t**2)) + 0.5 * np.sin(2 * np.pi * 80 * t)
    spec = sp.spectrogram(t, x, window_s=1.0, overlap=0.75)
    assert spec.power.shape == (spec.f.size, spec.t.size)
    guide = 5 + 2 * spec.t
    r = sp.track_ridge(spec, 1, 60, guide=guide, rel_width=0.3)
    inside = (spec.t > 0.6) & (spec.t < 11.4)
    assert np.allclose(r.f[inside], 5 + 2 * spec.t[inside], rtol=0.02)
    assert np.all(r.contrast[inside] > 3)  # a narrow guided band holds mostly the peak itself
    # unguided in a band holding only the 80 Hz tone
    r2 = sp.track_ridge(spec, 60, 100, max_jump=2.0)
    assert np.allclose(r2.f, 80.0, rtol=2e-3)
    assert np.all(r2.contrast > 100)
    # every frame, the edges included, against the chirp's frequency at the frame's centre: the
    # 1 s frame sees the chirp sweep +-1 Hz symmetrically about it, so the peak is unbiased at
    # first order; bound 1e-3 (measured 5.8e-5; one bin, 1 Hz, would be 3-20%)
    assert np.allclose(r.f, np.interp(spec.t, t, ft), rtol=1e-3)


def test_windowed_peak_to_peak_removes_a_curving_trend():
    t = _t(6.0)
    x = 0.01 * np.sin(2 * np.pi * 3 * t) + 5 - 0.4 * t**2
    tm, pp = sp.windowed_peak_to_peak(t, x, 1.0, detrend=2)
    assert np.allclose(pp, 0.02, rtol=0.2)  # a parabola also soaks up a little of 3 periods of a sine
    _, pp1 = sp.windowed_peak_to_peak(t, x, 1.0, detrend=1)
    assert pp1.max() > 0.04  # a line leaves the curvature in


def test_signal_of_accepts_result_dataset_and_dataarray():
    t = _t(1.0)
    da = xr.DataArray(np.sin(t), coords={"t": t}, dims="t")
    ds = xr.Dataset({"w1": da})
    for src, name in ((da, None), (ds, "w1")):
        tt, x = sp.signal_of(src, name)
        assert np.array_equal(tt, t) and np.allclose(x, np.sin(t))
    with pytest.raises(KeyError):
        sp.signal_of(ds, "nope")


@pytest.fixture(scope="module")
def short_run():
    cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 5.0})
    return eulerdisk.simulate(cfg)


def test_energy_budget_closes_and_splits(short_run):
    b = sp.energy_budget(short_run)
    assert b.balance_error_rel < 1e-9
    assert b.quadrature_error_rel < 1e-3  # the trapezoidal split adds up to the solver's total
    sh = b.final_shares()
    assert sum(sh.values()) == pytest.approx(1.0)
    assert sh["d3"] == 0.0  # d3 = 0 in the paper's case
    assert sh["d2"] > sh["d1"] > sh["beta"] > 0
    for p in sp.dissipation_powers(short_run).values():
        assert np.all(p >= 0)


def test_dissipated_power_of_the_exact_law_is_the_stored_moments(short_run):
    """Under the exact moment law (the preset's) ``P_i = d_i |omega . e_i|``: at every slipping
    sample the power the analysis computes from the state equals ``-m_i omega_i`` with the moment
    the solver stored (``moment_e1``, ``moment_e2``), to 1e-12 of it (round-off); at a sticking
    sample it is 0 to round-off of the stuck rate (d1 x 1e-13 rad/s).  A smoothed sign in the
    analysis (the algebraic law's x / sqrt(x^2 + eps^2), what it used for every law but tanh)
    misses the first by eps^2 / (2 theta'^2) relative, 1e-4 where theta' is 1e-3 rad/s."""
    assert short_run.config.dissipation.sgn == "exact"
    ds = short_run.dataset
    P = sp.dissipation_powers(short_run)
    om = {"d1": ds["theta_dot"].values, "d2": -ds["psi_dot"].values * np.sin(ds["theta"].values)}
    for k, i in (("d1", 1), ("d2", 2)):
        state = ds[f"moment_state_e{i}"].values
        slip = state == 1
        assert slip.sum() > 100
        stored = -ds[f"moment_e{i}"].values * om[k]
        assert np.allclose(P[k][slip], stored[slip], rtol=1e-12, atol=0)
        stuck = state == 2
        if stuck.any():
            assert np.max(P[k][stuck]) <= short_run.config.dissipation.d1 * 1e-13
    assert (ds["moment_state_e1"].values == 2).sum() > 10  # theta' sticks in this run


def test_quasi_static_w1_matches_the_steady_state(short_run):
    from eulerdisk.analysis.linear import steady_state

    st = steady_state(short_run.config)
    assert sp.quasi_static_w1(short_run)[0] == pytest.approx(st.w1, rel=2e-3)


def test_forced_frequency_of_a_run_is_the_nutation(short_run):
    """The run's forced frequency against the linearised nutation frequency of the steady motion at
    the same inclination (analysis.linear), scaled to the run's spin: within 5 %."""
    from eulerdisk.analysis.linear import linear_modes, steady_state

    tf, f = sp.forced_frequency(short_run, t_start=1.0)
    tf, f = tf[:-1], f[:-1]  # the last period touches the end of the run
    assert f.size >= 4
    ds = short_run.dataset
    th = np.degrees(np.interp(tf, ds["t"].values, ds["theta"].values))
    psi = np.abs(np.interp(tf, ds["t"].values, ds["psi_dot"].values))
    cfg = short_run.config
    pred = []
    for x, p in zip(th, psi):
        c = cfg.replace({"initial.theta0_deg": float(x), "run.theta_min_deg": 1e-6})
        pred.append(linear_modes(c).nutation / (2 * np.pi) * p / abs(steady_state(c).psi_dot))
    assert np.allclose(f, pred, rtol=0.05)
    assert np.all(f / (psi / (2 * np.pi)) < 0.9)  # and not |psi'|/2 pi (the report's claim 3)


def test_spectral_works_on_a_rigid_run():
    cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 4.0, "model.rigid": True})
    r = eulerdisk.simulate(cfg)
    tf, f = sp.instantaneous_frequency(*sp.signal_of(r, "theta"), band=(0.5, 40))
    assert f.size > 4 and np.all(np.isfinite(f))
    b = sp.energy_budget(r)
    assert b.by_mechanism["beta"][-1] == 0.0
    # the rigid run's "forced frequency" (of -w1_qs, which follows theta) is the nutation: the
    # closed form of the rigid rolling disk (tests/test_closed_forms.py),
    # nu = |phi'| sqrt((3 + sin^2 theta)/5), at the run's phi' and theta; the per-period
    # zero-crossing estimate on this decaying, d1-damped nutation scatters by +-10%, so the median
    # over the periods is required within 5% (as for the deformable run above; measured 0.8%)
    tf, f = sp.forced_frequency(r)
    tf, f = tf[:-1], f[:-1]  # the last period touches the end of the run
    assert f.size >= 4
    ds = r.dataset
    th = np.interp(tf, ds["t"].values, ds["theta"].values)
    phid = np.abs(np.interp(tf, ds["t"].values, ds["phi_dot"].values))
    nu = phid * np.sqrt((3 + np.sin(th) ** 2) / 5) / (2 * np.pi)
    assert np.median(f / nu) == pytest.approx(1.0, abs=0.05)
    psi = np.abs(np.interp(tf, ds["t"].values, ds["psi_dot"].values)) / (2 * np.pi)
    assert np.median(f / psi) < 0.9  # and not |psi'|/2 pi (measured 0.82)
