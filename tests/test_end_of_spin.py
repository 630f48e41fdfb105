"""Real disks to the end of their spin; dissipation laws and their finite-time singularity
(docs/dissipation.md); the quasi-static reduction of the bending mode."""

import warnings

import numpy as np
import pytest
from preset_runs import preset_run
from reduction_helpers import assert_reduction_within_its_order
from scipy.optimize import curve_fit

import eulerdisk
from eulerdisk.config import ThinPlateWarning
from eulerdisk.simulation import choose_method


@pytest.fixture(autouse=True)
def _quiet_thin_plate():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ThinPlateWarning)
        yield


def _fit_exponents(ds, lo_deg, hi_deg):
    """Fit theta = A (t0 - t)^p (A, p, t0 free) and phi' = B (t0 - t)^q on lo < theta < hi."""
    t, th, ph = ds["t"].values, ds["theta"].values, np.abs(ds["phi_dot"].values)
    sel = (np.degrees(th) > lo_deg) & (np.degrees(th) < hi_deg)
    assert sel.sum() > 200
    tt = t[sel]

    def law(t, la, p, t0):
        return la + p * np.log(np.maximum(t0 - t, 1e-300))

    (la, p, t0), _ = curve_fit(law, tt, np.log(th[sel]), p0=[0.0, 1.0, t[-1]], maxfev=20000)
    (lb, q), _ = curve_fit(lambda t, lb, q: lb + q * np.log(np.maximum(t0 - t, 1e-300)), tt,
                           np.log(ph[sel]), p0=[0.0, -0.5])
    return p, q


def _assert_end_law(cfg, window, p_expected):
    """Run ``cfg`` to theta_min and check the fitted theta ~ (t0 - t)^p and phi' ~ (t0 - t)^(-p/2)
    on ``window`` (deg) against the derived ``p_expected``, within 5%."""
    r = eulerdisk.simulate(cfg)
    assert r.status == "theta_min"
    p, q = _fit_exponents(r.dataset, *window)
    assert p == pytest.approx(p_expected, rel=0.05)
    assert q == pytest.approx(-p_expected / 2, rel=0.05)


TOY_RIGID = {"model.rigid": True, "run.t_end": 1e5, "run.theta_min_deg": 0.01, "contact.model": "rolling"}
#: the paper's contact: these tests are about the rolling spin (the toy and quarter presets slide)
ROLLING = {"contact.model": "rolling"}
NO_ROLLING = {"dissipation.rolling_mu1": 0.0, "dissipation.rolling_mu2": 0.0}


@pytest.mark.parametrize("name, changes, window, p_expected", [
    # quarter, rolling resistance as in its preset
    ("rolling_resistance", {}, (0.01, 2.0), 2.0),
    # the same coin with the equivalent constant moments d_i = mu_i m g
    ("constant_moment", {"dissipation.model": "constant_moment", **NO_ROLLING,
                         "dissipation.d1": 2.5e-4 * 5.67e-3 * 9.81, "dissipation.d2": 2.5e-5 * 5.67e-3 * 9.81},
     (0.01, 2.0), 2.0),
])
def test_coulomb_like_laws_end_with_p_2(name, changes, window, p_expected):
    _assert_end_law(eulerdisk.load_preset("quarter").replace(changes).replace(TOY_RIGID), window, p_expected)


@pytest.mark.parametrize("bl, p_expected, window, changes", [
    # Moffatt: viscosity 1/100 of air's keeps the spin quasi-steady down to 0.5 deg (the law's
    # assumption); p does not depend on the viscosity
    (False, 1 / 3, (0.5, 3.0), {"dissipation.air_viscosity": 1.8e-7}),
    # Bildsten: a small kinematic viscosity puts the whole window in the h >> delta regime
    (True, 4 / 9, (1.0, 3.0), {"dissipation.air_viscosity": 1.8e-9, "dissipation.air_kinematic_viscosity": 1.5e-9}),
])
def test_air_laws(bl, p_expected, window, changes):
    cfg = eulerdisk.load_preset("toy").replace(
        {"dissipation.model": "air", **NO_ROLLING, "dissipation.air_boundary_layer": bl,
         "initial.theta0_deg": 5.0, **changes}).replace(TOY_RIGID)
    _assert_end_law(cfg, window, p_expected)


@pytest.mark.parametrize("model, changes", [
    ("rolling_resistance", {"dissipation.rolling_mu1": 30.0 / 605, "dissipation.rolling_mu2": 3.0 / 605,
                            "dissipation.d1": 0.0, "dissipation.d2": 0.0}),
    ("air", {"dissipation.air_viscosity": 1.8e-2}),
    ("air", {"dissipation.air_viscosity": 1.8e-2, "dissipation.air_boundary_layer": True}),
])
def test_energy_balance_of_the_models_in_the_full_model(model, changes):
    """The paper's disk, deformable, 16 s: energy + dissipated constant to 1e-9."""
    cfg = eulerdisk.load_preset("pseudosteady").replace({"dissipation.model": model, **changes})
    r = eulerdisk.simulate(cfg)
    assert r.summary["energy_balance_error_rel"] <= 1e-9
    assert r.dataset["dissipated"].values[-1] > 1.0


def test_rolling_resistance_equals_constant_moment_when_N_is_the_weight():
    """mu_i N with N ~ m g reproduces the constant moments d_i = mu_i m g to the extent that N
    stays at m g (rigid disk: N varies by < 0.5 % here)."""
    base = eulerdisk.load_preset("pseudosteady").replace({"model.rigid": True, "run.t_end": 8.0})
    mg = base.mass * 9.81
    a = eulerdisk.simulate(base).dataset
    b = eulerdisk.simulate(base.replace({"dissipation.model": "rolling_resistance", "dissipation.d1": 0.0,
                                         "dissipation.d2": 0.0, "dissipation.rolling_mu1": 30.0 / mg,
                                         "dissipation.rolling_mu2": 3.0 / mg})).dataset
    assert abs(float(a["theta"][-1] - b["theta"][-1])) < 1e-2 * abs(float(a["theta"][0] - a["theta"][-1]))


@pytest.mark.parametrize("preset, t_final_range", [("toy", (60.0, 150.0)), ("quarter", (5.0, 30.0))])
def test_real_disks_run_to_the_end(preset, t_final_range):
    cfg = eulerdisk.load_preset(preset)
    assert choose_method(cfg) == "quasistatic"
    r = preset_run(preset)  # eulerdisk.simulate(cfg), shared with test_faults' size estimate
    s = r.summary
    assert s["status"] == "theta_min"
    assert s["theta_final_deg"] == pytest.approx(0.01, abs=1e-9)
    assert t_final_range[0] < s["t_final_s"] < t_final_range[1]
    # the singularity is approached: the contact point whirls ever faster
    ph = np.abs(r.dataset["phi_dot"].values)
    assert ph[-1] > 10 * ph[0]
    assert s["max_contact_velocity_residual_m_s"] <= 1e-9
    # the rigid motion is integrated exactly: what the balance misses is the quasi-static
    # bending energy (order Ve/E)
    assert s["energy_balance_error_rel"] < 1e-6


def test_real_disks_end_by_slip_when_friction_is_limited():
    r = eulerdisk.simulate(eulerdisk.load_preset("quarter").replace({**ROLLING, "run.mu_max": 0.3}))
    assert r.status == "slip"
    assert r.dataset["friction_ratio"].values[-1] == pytest.approx(0.3, abs=1e-9)


def test_quasistatic_reduction_error_on_the_paper_disk(pseudosteady):
    """The reduction against the full model where both run (docs/dissipation.md reports these
    numbers); after 4 s the free vibration (damped by beta) has died out.  Errors over
    4 s < t < 16 s, stated against the full model's maximum |y| and its range over that window:
    w1 2.7e-6 m = 2.1% of its maximum = 23% of its range; N 11.5 N = 1.9% of its maximum = 42% of
    its range (N stays near m g); psi' 0.85 rad/s = 1.1% of its maximum = 1.4% of its range;
    theta 6.8e-5 rad.  Bounds from the reduction's order, as for the quarter
    (tests/test_radau.py): 1.5 eps of the maximum, eps = (max|phi'| / omega_b)^2 = 2.2e-2 here
    (84 Hz against up to 12 Hz: a poor separation), measured 0.94, 0.85 and 0.49 eps; theta within
    max|w1|/R = 2.6e-4 rad (measured 0.26 of it); the end time is t_end for both."""
    full = eulerdisk.simulate(pseudosteady)
    qs = eulerdisk.simulate(pseudosteady.replace({"solver.method": "quasistatic"}))
    err, eps = assert_reduction_within_its_order(qs, full, 4.0)
    assert eps == pytest.approx(2.2e-2, rel=0.02)
    # the normalisations differ by the late-time range/max (N: 4.4%)
    assert err["normal_force"][2] > 10 * err["normal_force"][1]
    # and the reduction is not trivially w1 = 0: it carries the quasi-static deflection
    late = full.dataset["t"].values > 4.0
    assert np.max(np.abs(qs.dataset["w1"].values)) > 0.5 * np.max(np.abs(full.dataset["w1"].values[late]))


def test_quasistatic_reduction_error_on_the_toy():
    """On the toy's first 0.5 s (explicit full model; tests/test_radau.py runs the full model
    over the quarter's whole spin), the reduction is far better than on the paper's disk: the
    separation is 19 kHz against 7 Hz."""
    cfg = eulerdisk.load_preset("toy").replace({**ROLLING, "run.t_end": 0.5})
    full = eulerdisk.simulate(cfg.replace({"solver.method": "dop853"})).dataset
    qs = eulerdisk.simulate(cfg.replace({"solver.method": "quasistatic"})).dataset
    late = full["t"].values > 0.05
    for v, tol in [("theta", 1e-7), ("psi_dot", 1e-5), ("normal_force", 1e-4), ("w1", 1e-12)]:
        assert np.max(np.abs(full[v].values - qs[v].values)[late]) < tol, v


def test_quasistatic_w1_rate_is_the_derivative_along_the_motion(pseudosteady):
    """The reduction's w1' is d w1_qs / dt along the rigid motion, whatever the sampling: on a
    nutating disk without the sgn terms (d_i = 0: a smooth w1_qs), sampled every 10 ms, it
    equals the central differences of w1 sampled every 0.1 ms (error (omega dt)^2 / 6 ~ 1e-7
    of the range) to 1e-5 of the range (measured 1.6e-6, the fine differences' own error).
    Differences on the 10 ms samples themselves, the former way, are 1.5e-2 off."""
    base = pseudosteady.replace({"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0,
                                 "initial.theta0_deg": 20.0, "initial.mode": "axis", "initial.omega_axis": 12.0,
                                 "solver.method": "quasistatic", "run.t_end": 2.0})
    coarse = eulerdisk.simulate(base.replace({"run.output_dt": 1e-2})).dataset
    fine = eulerdisk.simulate(base.replace({"run.output_dt": 1e-4})).dataset
    w1_dot_fine = np.gradient(fine["w1"].values, fine["t"].values)
    t = coarse["t"].values[1:-1]
    reference = np.interp(t, fine["t"].values, w1_dot_fine)
    scale = np.ptp(reference)
    assert scale > 0
    assert np.max(np.abs(coarse["w1_dot"].values[1:-1] - reference)) < 1e-5 * scale
    coarse_differences = np.gradient(coarse["w1"].values, coarse["t"].values)[1:-1]
    assert np.max(np.abs(coarse_differences - reference)) > 1e-3 * scale  # what the old way gave
