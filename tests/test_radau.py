"""The compiled Radau IIA loop (``eulerdisk.core.radau``): it is scipy's method (same
coefficients, same accuracy and step count on the same equations), it conserves energy,
locates events like the explicit loop, and it runs the full model of the real disks to the
end of their spin, which measures the quasi-static reduction's error over the whole spin."""

import math
import warnings

import numpy as np
import pytest
from reduction_helpers import assert_reduction_within_its_order
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import radau as scipy_radau

import eulerdisk
from eulerdisk.config import ThinPlateWarning
from eulerdisk.core import integrate as I
from eulerdisk.core import radau as RD
from eulerdisk.core.integrate import lu_factor, lu_solve
from eulerdisk.simulation import initial_state, parameter_vector


def test_coefficients_are_scipys():
    for ours, theirs in [(RD.RADAU_C, scipy_radau.C), (RD.RADAU_E, scipy_radau.E), (RD.RADAU_T, scipy_radau.T),
                         (RD.RADAU_TI, scipy_radau.TI), (RD.RADAU_P, scipy_radau.P)]:
        np.testing.assert_array_equal(ours, theirs)
    assert RD.MU_REAL == scipy_radau.MU_REAL
    assert RD.MU_COMPLEX == scipy_radau.MU_COMPLEX
    assert RD.NEWTON_MAXITER == scipy_radau.NEWTON_MAXITER


@pytest.mark.parametrize("dtype", [np.float64, np.complex128])
def test_lu_solves_like_numpy(dtype):
    rng = np.random.default_rng(7)
    for _ in range(20):
        A = rng.normal(size=(11, 11))
        b = rng.normal(size=11)
        if dtype is np.complex128:
            A = A + 1j * rng.normal(size=(11, 11))
            b = b + 1j * rng.normal(size=11)
        LU = A.copy()
        piv = np.zeros(11, dtype=np.int64)
        assert lu_factor(LU, piv, 11)
        x = b.copy()
        lu_solve(LU, piv, x, 11)
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)
    singular = np.zeros((3, 3), dtype=dtype)
    assert not lu_factor(singular, np.zeros(3, dtype=np.int64), 3)


def test_jacobian_against_central_differences(pseudosteady):
    """Forward differences at sqrt(eps) against central differences at eps^(1/3) (a
    different truncation and round-off balance).  Bound per column: 1e-5 of its largest
    entry (truncation, O(sqrt(eps)) relative) plus 20 ulps of the rhs divided by the forward
    step (round-off); measured errors are 3-60x below it.  A wrong sign, a transposed
    index or a stale column would miss it by orders of magnitude."""
    p = parameter_vector(pseudosteady)
    y = initial_state(pseudosteady)
    y[5], y[9] = -1.2e-4, 3e-3  # a bent, vibrating disk
    y[7] = 0.1
    f = np.empty_like(y)
    I.rhs(y, p, False, f)
    J = np.empty((y.size, y.size))
    RD.jacobian(y, f, p, False, J, np.zeros(3, dtype=np.int64))
    for j in range(y.size):
        d = np.finfo(float).eps ** (1 / 3) * max(abs(y[j]), 1e-6)
        fp, fm = np.empty_like(y), np.empty_like(y)
        yp, ym = y.copy(), y.copy()
        yp[j] += d
        ym[j] -= d
        I.rhs(yp, p, False, fp)
        I.rhs(ym, p, False, fm)
        col = (fp - fm) / (yp[j] - ym[j])
        step = math.sqrt(np.finfo(float).eps) * max(abs(y[j]), 1e-6)
        bound = 1e-5 * np.max(np.abs(col)) + 20 * np.finfo(float).eps * np.max(np.abs(f)) / step
        assert np.max(np.abs(J[:, j] - col)) <= bound, j
    assert np.max(np.abs(J[9, 5])) > 1e5  # the bending stiffness, K / m_eff [1/s^2], is in it


def test_same_method_as_scipy_radau(pseudosteady):
    """On the same compiled equations (0.5 s of the pseudosteady case, rtol 1e-8), the loop
    and scipy's Radau reach the same accuracy against an rtol 1e-13 DOP853 reference and take
    about the same number of steps.  (Measured: 3718 and 3554 steps, theta errors 4.4e-13 and
    3.8e-13 rad; the step counts differ by the Jacobian's finite differences and by the
    loop's 200 chunk boundaries.)  Both on the regularised moment law (``sgn = "tanh"``): scipy
    integrates a smooth right-hand side, not the exact law's set-valued one with its events."""
    cfg = pseudosteady.replace({"run.t_end": 0.5, "solver.rtol": 1e-8, "solver.atol": 1e-10, "run.output_dt": 0.5,
                                "solver.method": "radau", "dissipation.sgn": "tanh"})
    p = parameter_vector(cfg)
    y0 = initial_state(cfg)

    def fun(t, y):
        dy = np.empty_like(y)
        I.rhs(y, p, False, dy)
        return dy

    with warnings.catch_warnings():  # scipy's num_jac overflows harmlessly in its factor update
        warnings.simplefilter("ignore", RuntimeWarning)
        theirs = solve_ivp(fun, (0.0, 0.5), y0, method="Radau", rtol=1e-8, atol=1e-10)
    ref = solve_ivp(fun, (0.0, 0.5), y0, method="DOP853", rtol=1e-13, atol=1e-14)
    from eulerdisk.simulation import integrate

    ours = integrate(cfg)
    assert ours.method == "radau" and ours.status == "completed"
    assert ours.t[-1] == 0.5
    steps_theirs = theirs.t.size - 1
    assert abs(ours.steps - steps_theirs) < 0.15 * steps_theirs
    for k in (3, 5, 8):  # theta, w1, psi'
        e_ours = abs(ours.y[-1, k] - ref.y[k, -1])
        e_theirs = abs(theirs.y[k, -1] - ref.y[k, -1])
        scale = np.max(np.abs(ref.y[k]))
        assert e_ours < 1e-8 * scale  # the requested rtol
        assert e_ours < 3 * e_theirs + 1e-15 * scale


def test_energy_conserved_over_the_16_s_run(pseudosteady):
    """No dissipation: |H(t) - H(0)| / H(0) <= 1e-9 over the 16 s pseudosteady run, as for DOP853."""
    cfg = pseudosteady.replace({"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0,
                                "dissipation.beta": 0.0, "solver.method": "radau"})
    r = eulerdisk.simulate(cfg)
    assert r.status == "completed" and r.summary["method"] == "radau"
    H = r.dataset["energy"].values
    assert np.max(np.abs(H - H[0])) / H[0] < 1e-9


def test_events_are_located_like_the_explicit_loop(pseudosteady):
    """theta_min at exactly 5 deg, and the contact-lost time of the released bending mode
    equal to DOP853's within 1e-9 s."""
    r = eulerdisk.simulate(pseudosteady.replace({"run.theta_min_deg": 5.0, "solver.method": "radau"}))
    assert r.status == "theta_min"
    assert math.degrees(r.dataset["theta"].values[-1]) == pytest.approx(5.0, abs=1e-9)
    lost = pseudosteady.replace({"initial.w1": -6e-4, "run.t_end": 0.5})
    a = eulerdisk.simulate(lost)
    b = eulerdisk.simulate(lost.replace({"solver.method": "radau"}))
    assert a.status == b.status == "contact_lost"
    assert b.summary["contact_lost_at_s"] == pytest.approx(a.summary["contact_lost_at_s"], abs=1e-9)
    assert abs(b.dataset["normal_force"].values[-1]) < 1e-6 * pseudosteady.mass * 9.81


def _both(name):
    """A preset's spin from launch to 0.01 deg, reduced (auto) and full (radau), with the paper's
    contact (the reduction's error bounds are those of the rolling spin; the presets slide)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ThinPlateWarning)
        cfg = eulerdisk.load_preset(name).replace({"contact.model": "rolling"})
        full = cfg.replace({"solver.method": "radau"})
    return eulerdisk.simulate(cfg), eulerdisk.simulate(full)


@pytest.fixture(scope="module")
def quarter_both():
    """The quarter's spin from launch to 0.01 deg, reduced (auto) and full (radau)."""
    return _both("quarter")


def test_full_model_of_the_quarter_runs_to_the_end(quarter_both):
    reduced, full = quarter_both
    assert reduced.summary["method"] == "quasistatic" and full.summary["method"] == "radau"
    assert full.status == "theta_min"
    assert full.summary["theta_final_deg"] == pytest.approx(0.01, abs=1e-9)
    assert full.summary["energy_balance_error_rel"] < 1e-9


def test_quasi_static_reduction_error_over_the_quarters_whole_spin(quarter_both):
    """The reduction drops the bending mode's free vibration, which the launch (w1 = 0, away
    from its equilibrium) excites and structural damping removes within ~10 ms, and keeps the
    mode's forced response at leading order only.  Compared after 20 ms; each error is stated
    against the full model's maximum |y| and its range over that window (N stays near m g, so
    its range is only 0.86% of its maximum, and w1's 7.5%).

    Bounds, from the reduction's order: the first neglected terms of the singular perturbation
    are of order eps = (Omega / omega_b)^2 relative, Omega the fastest forcing, |phi'| at the end
    of the spin (4250 rad/s against omega_b = 1.41e5 rad/s: eps = 9.1e-4); the coefficient is
    O(1), so |error| < 1.5 eps max|y| (measured 1.03 eps for w1 and N, 0.87 eps for psi' here,
    0.82 and 0.69 on the toy, 0.94, 0.85, 0.49 on the paper's disk).  Measured: w1 9.36e-4 of its
    maximum = 1.24e-2 of its late-time range; N 9.32e-4 of its maximum = 0.108 of its range; psi'
    7.9e-4 of its maximum; all largest in the last 0.1 s, where the forcing is fastest.  theta and
    the end time: the dropped feedback of the bending on the rigid motion is of order w1/R
    (1.9e-7 here), so |dtheta| < max|w1|/R (measured 7.1e-8 rad, 0.38 of it) and the end time
    moves by less than (max|w1|/R) / |theta'| at the end (1.6e-4 s; measured 3.4e-5 s)."""
    reduced, full = quarter_both
    err, eps = assert_reduction_within_its_order(reduced, full, 0.02)
    assert eps == pytest.approx(9.1e-4, rel=0.01)
    # the two normalisations differ by the signal's range/max: N's error is 10% of its range
    assert err["normal_force"][2] > 50 * err["normal_force"][1]


@pytest.mark.slow
def test_full_model_of_the_toy_over_its_whole_spin():
    """The toy's full model (Radau IIA, no reduction) from launch at 30 deg to 0.01 deg (98.1 s,
    4.5 s of wall time here): it ends at theta_min, conserves energy + dissipated to 1e-9, and the
    reduction agrees with it within the bounds derived for the quarter (eps = (2430 rad/s /
    1.21e5 rad/s)^2 = 4.0e-4; measured: w1 3.3e-4 of its maximum = 2.3e-3 of its late-time range,
    N 3.3e-4 of its maximum = 0.118 of its range, theta 3.0e-8 rad against max|w1|/R = 7.4e-8,
    end time 6.8e-5 s against 3.7e-4 s)."""
    reduced, full = _both("toy")
    assert full.summary["method"] == "radau" and reduced.summary["method"] == "quasistatic"
    assert full.status == "theta_min"
    assert full.summary["theta_final_deg"] == pytest.approx(0.01, abs=1e-9)
    assert full.summary["energy_balance_error_rel"] < 1e-9
    assert full.summary["t_final_s"] == pytest.approx(98.1, abs=0.5)
    err, eps = assert_reduction_within_its_order(reduced, full, 0.02)
    assert eps == pytest.approx(4.0e-4, rel=0.02)
