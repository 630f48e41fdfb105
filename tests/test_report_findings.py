"""The report's headline findings, each checked by a route that shares nothing with the package's
derivation, with expected values that come neither from stored package output
(``tests/data/regression.json``) nor from the report's own thresholds.

The report (``eulerdisk reproduce``, ``analysis/report/claims.py``) finds: contact is never lost
(claim 8), the friction grows 29x (claim 4, ``friction_growth``), the forced frequency is
0.785 |psi'|/2 pi because it is the nutation of theta (claim 3), and E halved doubles the
vibration while keeping its pitch (claim 6).  Its verdicts use its own thresholds and its own
spectral module; here each finding is recomputed from the stored trajectory and a hand-derived
law:

1. **Newton's law on the centre of mass.**  The contact force is the only force on the disk
   besides gravity (the dissipative moments are couples), so ``F = m (r_G'' + g e_z)``.  The
   centroid ``r_G`` is computed from the stored positions (the bending shape moves it by w1/2
   along a3), ``r_G''`` by a finite difference of the samples; the result is compared with the
   stored ``normal_force``, ``Fx``, ``Fy`` sample by sample within a derived per-sample bound,
   and ``min N > 0`` is asserted with that margin.  The friction's growth factor follows.
2. **The forced frequency is Routh's nutation.**  Upward zero crossings of band-passed w1 (an
   estimator written here, not ``analysis.spectral``) against the closed-form nutation of the
   rigid rolling disk at the run's own steady state (theta, b, and the constant d1 moment).
3. **E halved, a stiffness-controlled forced oscillator.**  The band-limited RMS of w1 of both
   runs against ``K_stiff/K_soft |1 - (f/f_stiff)^2| / |1 - (f/f_soft)^2|`` times the measured
   ratio of the forcing (the nutation of theta); the pitch against 1.

Every check has a must-fail twin built from a model mistake (the bending mode's mass dropped
from Newton's law, the d1 moment dropped from the steady state, a wrong moment of inertia,
a stiffness that scales as sqrt(E), dissipative moments held fixed in the paper's k-scaled
units), shown to miss by far more than the tolerance.

Notation as in ``tests/test_closed_forms.py``: R, c, rho, E, nu, m = rho pi R^2 c; inclination
theta; a3 the disk's normal; ``A = m R^2/4`` and ``C = m R^2/2`` the thin disk's moments of
inertia about its centre.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from disk_quadrature import fields
from scipy.signal import butter, sosfiltfilt

import eulerdisk

#: the paper's runs integrated at rtol 1e-13 (they differ from the default rtol 1e-10 by ~2e-13
#: rad in theta(16 s), README "Speed"), so that the solver's per-step error, amplified by the
#: 1/h^2 of a second difference, stays near 1e-3 N
FINE = {"solver.rtol": 1e-13, "solver.atol": 1e-15}
#: the paper's pseudosteady run continued to theta = 0.01 deg (the report's run for claim 8)
CONTINUED = {"run.t_end": 40.0, "run.theta_min_deg": 0.01}
N_STATES = 11  # the integrator's state (integrate.py): x1 y1 phi theta psi w1, four rates, dissipated


# ----------------------------------------------------------------------------- closed forms
def _bending_stiffness(disk):
    """``K = 2 pi E c^3 / (3 (1 - nu) R^2)`` [N/m], derived in
    ``test_closed_forms.test_bending_stiffness_from_the_plate_energy``."""
    return 2 * math.pi * disk.youngs_modulus * disk.thickness**3 / (3 * (1 - disk.poisson_ratio) * disk.radius**2)


def _omega_bending(cfg):
    """``sqrt(K / m_eff)`` [rad/s] with the rolling disk's modal mass ``2 m / 15``
    (``test_closed_forms.test_modal_mass_of_the_paraboloid``)."""
    return math.sqrt(_bending_stiffness(cfg.disk) / (2 * cfg.mass / 15))


def _t_skip(cfg):
    """The report's start-up span: 5 decay times of the bending ring, ``sigma = beta / (2 m_eff)``,
    rounded up to 0.1 s (0.9 s for the paper's disk), here from the closed-form modal mass."""
    sigma = cfg.dissipation.beta / (2 * 2 * cfg.mass / 15)
    return math.ceil(10 * 5.0 / sigma) / 10


def nutation_with_moment(m, R, g, A, C, theta, b, M1):
    """Steady rolling of the rigid disk held by a constant moment ``M1`` about the line of nodes,
    and the frequency of its small nutation.

    Routh's problem as derived in ``test_closed_forms.test_nutation_closed_form_against_the_linearisation``
    (McDonald's vector route), with one addition: a constant couple ``M1 e1`` (the d1 moment,
    ``-d1 sgn(theta') e1``, is constant while theta' keeps its sign).  The first Euler equation,
    about the contact point, reads
    ``(A + m R^2) w1' + (C + m R^2) w2 w3 - A w2^2 cot(theta) = -m g R cos(theta) + M1``, so the
    steady motion (w1 = 0, psi' = -phi' (cos theta + b/R), w3 = -phi' b/R) has
    ``phi'^2 = (m g R cos theta - M1) / (A sin theta cos theta + (C + m R^2) sin theta b/R)``.
    The moment does not depend on theta, so it drops out of the perturbation: the stiffness is
    the same expression in (theta, w2, w3) as without it.

    Parameters
    ----------
    m, R, g, A, C : float
        Mass, radius, gravity, moments of inertia about a diameter and about the axis.
    theta, b : float or ndarray
        Inclination [rad] and the distance [m] from the centre to the centre of P's circle.
    M1 : float
        Constant moment about e1 [N m] (positive: it holds the disk up).

    Returns
    -------
    nu, phi_dot, psi_dot : float or ndarray
        Nutation frequency [rad/s] and the steady phi', psi' [rad/s].
    """
    ma2 = m * R**2
    st, ct = np.sin(theta), np.cos(theta)
    phid = np.sqrt((m * g * R * ct - M1) / (A * st * ct + (C + ma2) * st * b / R))
    psid = -phid * (ct + b / R)
    w2, w3 = phid * st, psid + phid * ct
    y = C / A * w3 - w2 * ct / st
    z = ma2 / (C + ma2) * w2
    stiffness = (C + ma2) * (w2 * z + w3 * y) - A * (2 * w2 * y * ct / st - w2**2 / st**2) - m * g * R * st
    return np.sqrt(stiffness / (A + ma2)), phid, psid


def test_nutation_with_moment_reduces_to_routh():
    """Without the moment the function is ``test_closed_forms.nutation_closed_form`` (checked
    there against the package's linearisation and simulated rigid disks) to round-off, and for
    b = 0 the thin disk's ``phi' sqrt((3 + sin^2 theta)/5)``.  Must-fail twin: the moment is not
    negligible: d1 = 30 N m (10% of m g R) moves the paper's disk's nutation by 4.5% at 10 deg."""
    from test_closed_forms import nutation_closed_form

    cfg = eulerdisk.load_preset("pseudosteady")
    m, R, g = cfg.mass, cfg.disk.radius, cfg.gravity.g
    A, C = m * R**2 / 4, m * R**2 / 2
    for th_deg, b in ((20.0, 0.0), (5.0, 0.0), (10.0, 0.01), (2.0, 0.05)):
        th = math.radians(th_deg)
        nu, phid, psid = nutation_with_moment(m, R, g, A, C, th, b, 0.0)
        nu_ref, phid_ref = nutation_closed_form(m, R, g, A, C, th, b)
        assert nu == pytest.approx(nu_ref, rel=1e-12) and phid == pytest.approx(phid_ref, rel=1e-12)
        assert psid == pytest.approx(-phid * (math.cos(th) + b / R), rel=1e-14)
        if b == 0.0:
            assert nu == pytest.approx(phid * math.sqrt((3 + math.sin(th) ** 2) / 5), rel=1e-12)
    th = math.radians(10.0)
    nu_held = nutation_with_moment(m, R, g, A, C, th, 0.0, cfg.dissipation.d1)[0]
    assert abs(nu_held / nutation_with_moment(m, R, g, A, C, th, 0.0, 0.0)[0] - 1) > 0.04


# ------------------------------------------------------------------- 1. Newton's law on G
def test_centroid_is_shifted_by_half_w1_along_a3():
    """The centroid of the deformed disk.  The midsurface point (X, Y) is displaced by
    ``w1 f a3``, ``f = 1 - r^2/R^2``; the thickness is symmetric about it.  The mean of f over the
    disk is ``integral_0^R (1 - r^2/R^2) 2 pi r dr / (pi R^2) = 1 - 1/2 = 1/2``, so
    ``r_G = r1 + (w1/2) a3`` with ``a3 = (sin phi sin theta, -cos phi sin theta, cos theta)`` (the
    third column of Rz(phi) Rx(theta) Rz(psi)).  Checked against the weighted mean of the
    quadrature points of ``disk_quadrature`` (exact for this quadratic field) at random states,
    with and without the thickness.  Tolerance: round-off of positions of a few metres,
    16 eps max|r1| ~ 1e-14 m (measured 1.1e-15 m).  Must-fail twins: the bending mode carrying no
    mass (the centroid at r1, the quadrature with the shape dropped), or the shape's mean taken
    as its mean over the radius, ``integral_0^R f dr / R = 2/3``: they miss by up to 1.5e-4 m and
    5e-5 m for |w1| <= 3e-4 m, more than 1e9 times the tolerance."""
    rng = np.random.default_rng(13)
    R, c = 0.5, 0.01
    n = 16
    state = {"x1": rng.normal(size=n), "y1": rng.normal(size=n), "z1": rng.uniform(0, R, n),
             "phi": rng.uniform(-7, 7, n), "theta": rng.uniform(0.01, 1.5, n), "psi": rng.uniform(-7, 7, n),
             "w1": rng.uniform(-3e-4, 3e-4, n)}
    state.update({k + "_dot": rng.normal(size=n) for k in list(state)})
    a3 = np.stack([np.sin(state["phi"]) * np.sin(state["theta"]), -np.cos(state["phi"]) * np.sin(state["theta"]),
                   np.cos(state["theta"])], -1)
    r1 = np.stack([state["x1"], state["y1"], state["z1"]], -1)
    tol = 16 * np.finfo(float).eps * np.max(np.abs(r1))
    for thickness in (False, True):
        pos, _, W = fields(state, R, c, thickness=thickness)
        centroid = np.einsum("...in,n->...i", pos, W) / W.sum()
        np.testing.assert_allclose(centroid, r1 + 0.5 * state["w1"][:, None] * a3, rtol=0, atol=tol)
        massless, _, _ = fields(state, R, c, thickness=thickness, shape=False)
        massless = np.einsum("...in,n->...i", massless, W) / W.sum()
        assert np.max(np.abs(massless - centroid)) > 1e9 * tol
        assert np.max(np.abs(r1 + 2 / 3 * state["w1"][:, None] * a3 - centroid)) > 1e9 * tol


#: 6th-order central second difference on 7 samples, ``z'' ~ sum w_j z(t + j h) / h^2``
STENCIL = np.array([2.0, -27.0, 270.0, -490.0, 270.0, -27.0, 2.0]) / 180
HALF = len(STENCIL) // 2


def _second_difference(x, h):
    return np.convolve(x, STENCIL[::-1], mode="valid") / h**2


def _peano_l1():
    """``integral |K(s)| ds`` of the stencil's Peano kernel ``K(s) = sum_j w_j (j - s)_+``
    (units of h): the stencil applied to z is ``integral K(s) z''(t + s h) ds`` exactly, for any
    z with a piecewise continuous z''; ``integral K = 1``.  K is piecewise linear, so a fine
    trapezoidal rule is exact to ~1e-9.  (1.2591 for this stencil.)"""
    s = np.linspace(-HALF, HALF, 60001)
    K = sum(w * np.clip(j - s, 0, None) for w, j in zip(STENCIL, range(-HALF, HALF + 1)))
    return float(np.trapezoid(np.abs(K), s))


def _sinusoid_error(x):
    """Relative error of the stencil on ``cos(Omega t)``, ``x = Omega h``: it returns
    ``-Omega^2 G(x)`` with ``G(x) = -sum_j w_j cos(j x) / x^2``, so the error is ``|1 - G(x)|``
    (``x^6 / 560`` to leading order, exact here at any x)."""
    x = np.maximum(np.asarray(x, dtype=float), 1e-3)
    G = -sum(w * np.cos(j * x) for w, j in zip(STENCIL, range(-HALF, HALF + 1))) / x**2
    return np.abs(1 - G)


def _uniform(ds):
    """The samples on the uniform output grid (a run ended by an event has one last sample off it)."""
    t = ds["t"].values
    dt = np.diff(t)
    bad = np.flatnonzero(np.abs(dt - dt[0]) > 1e-9 * dt[0])
    return ds.isel(t=slice(0, bad[0] + 1)) if bad.size else ds


def newton_forces(cfg, result):
    """The contact force by Newton's law on the centroid, from the stored positions, with a
    per-sample bound on its difference from the exact law.

    ``F = m (r_G'' + g e_z)`` with ``r_G = r1 + (w1/2) a3`` and ``r_G''`` by ``STENCIL`` at every
    sample with a full centred stencil (all but the first and last three, i.e. 1.5 ms at each
    end).  The bound is the sum of three derived terms:

    - **solver noise**: the finite difference amplifies what is not smooth in the samples, the
      per-step local errors (the step controller keeps each component within
      ``sqrt(11) (atol + rtol |y|)``) of the ``n_s`` steps inside the 3 ms window plus the dense
      output's: ``m sum|w_j| / h^2 (n_s + 1) delta``, delta that error carried into r_G
      (``R delta_theta + delta_w1 / 2`` vertically, ``delta_x1 + delta_w1 / 2 + |w1| (delta_phi +
      delta_theta) / 2`` horizontally; |x1| ~ 1.5 m sets it there);
    - **truncation** on the smooth motion: the exact error of the stencil on a sinusoid of the
      highest frequency present, times the largest force: z_G holds theta's nutation (below
      |phi'|) and the bending ring omega_b, so ``Omega = omega_b + |phi'|``; x_G, y_G turn with the
      heading at phi' as well: ``Omega = omega_b + 2 |phi'|``.  With the noise, 2e-3 to 5e-3 N
      (vertical) and 1e-2 to 1.6e-2 N (horizontal) in the 16 s runs; near theta = 0.01 deg the
      horizontal truncation grows to 8 N;
    - **the d1 switch**: the moment about e1 changes within microseconds (``-d1 tanh(theta'/eps)
      e1`` when theta' enters the layer |theta'| ~ eps) or at once (the exact law's stick and slip
      events), which no sampling resolves.  A step dM of a couple about e1
      moves only theta and w1 (about e1 the rolling disk's mass matrix couples nothing else:
      ``[[5 m R^2/4, m R/2], [m R/2, m/3]]`` in (theta', w1') from the integrals of
      ``test_modal_mass_of_the_paraboloid``), and G's acceleration, ``R theta'' + w1''/2`` along
      a3, responds by ``dM/(m R) (0.8 - 0.3 cos(omega_b t))``: at most 1.1 dM/(m R).  With the
      Peano kernel, a non-smooth part n(t) of z_G'' costs at most ``(integral|K| + 1) sup|n|``,
      so the term is ``(integral|K| + 1) 1.1 d1 TV / R`` times the a3 component (cos theta
      vertically, sin theta horizontally), TV the total variation of the stored moment about e1
      over d1 (``-moment_e1 / d1``) over the window's samples: tanh(theta'/eps) with the
      regularised law; with the exact law (the presets') the sticking multiplier while theta'
      sticks, with a jump from +-d1 at each stick (TV 54 over the 16 s run at rtol 1e-13;
      tanh(theta'/eps) of the same samples, 0 at a stuck sample whatever the moment, gives 192).
      It is zero where the moment is constant (90-93% of the samples) and up to 280 N at the
      launch, where theta' starts at 0.

    The moment about e2 acts on -psi' sin(theta) and is assumed not to switch (``psi'`` keeps its
    sign, asserted by the tests); d3 = 0 in the paper's cases.

    Parameters
    ----------
    cfg : Config
        The run's configuration.
    result : Result
        The run.

    Returns
    -------
    dict
        ``t``; ``N`` and ``Fh`` (2, n) by Newton's law; ``N_stored``, ``Fh_stored`` (2, n); the
        bounds ``tol_N``, ``tol_H``; the kink term ``kink_N``; and the twin's ``N_massless``,
        ``Fh_massless`` (the centroid at r1: the bending mode's mass dropped).
    """
    ds = _uniform(result.dataset)
    m, g, R = cfg.mass, cfg.gravity.g, cfg.disk.radius
    t = ds["t"].values
    h = float(t[1] - t[0])
    th, ph, w1 = ds["theta"].values, ds["phi"].values, ds["w1"].values
    x1, y1, z1 = ds["x1"].values, ds["y1"].values, ds["z1"].values
    a3 = (np.sin(ph) * np.sin(th), -np.cos(ph) * np.sin(th), np.cos(th))
    zG = z1 + 0.5 * w1 * a3[2]
    xG = x1 + 0.5 * w1 * a3[0]
    yG = y1 + 0.5 * w1 * a3[1]
    inner = slice(HALF, -HALF)
    N = m * (g + _second_difference(zG, h))
    Fh = m * np.stack([_second_difference(xG, h), _second_difference(yG, h)])

    # solver noise
    rtol, atol = cfg.solver.rtol, cfg.solver.atol
    n_s = 2 * HALF * h / (float(t[-1]) / result.summary["steps"])

    def local(ymax):
        return math.sqrt(N_STATES) * (atol + rtol * ymax)

    w1max = float(np.max(np.abs(w1)))
    d_theta, d_phi, d_w1 = local(np.max(np.abs(th))), local(np.max(np.abs(ph))), local(w1max)
    d_v = R * d_theta + 0.5 * d_w1 + 0.5 * w1max * d_theta
    d_h = local(max(np.max(np.abs(x1)), np.max(np.abs(y1)))) + 0.5 * d_w1 + 0.5 * w1max * (d_phi + d_theta)
    gain = m * np.sum(np.abs(STENCIL)) / h**2 * (n_s + 1)
    # truncation
    wb = _omega_bending(cfg)
    phd = np.abs(ds["phi_dot"].values[inner])
    trunc_N = _sinusoid_error((wb + phd) * h) * np.max(np.abs(N))
    trunc_H = _sinusoid_error((wb + 2 * phd) * h) * np.max(np.hypot(*Fh))
    # the d1 switch
    s = -ds["moment_e1"].values / cfg.dissipation.d1
    TV = np.convolve(np.abs(np.diff(s)), np.ones(2 * HALF), mode="valid")
    kink = (_peano_l1() + 1) * 1.1 * cfg.dissipation.d1 * TV / R
    kink_N = kink * np.abs(np.cos(th[inner]))
    kink_H = kink * np.abs(np.sin(th[inner]))
    return {
        "t": t[inner], "N": N, "Fh": Fh,
        "N_stored": ds["normal_force"].values[inner],
        "Fh_stored": np.stack([ds["Fx"].values[inner], ds["Fy"].values[inner]]),
        "tol_N": gain * d_v + trunc_N + kink_N, "tol_H": gain * d_h + trunc_H + kink_H, "kink_N": kink_N,
        "N_massless": m * (g + _second_difference(z1, h)),
        "Fh_massless": m * np.stack([_second_difference(x1, h), _second_difference(y1, h)]),
        "psi_dot": ds["psi_dot"].values,
    }


@pytest.fixture(scope="module")
def newton(pseudosteady, nonsteady):
    """Newton's law on the paper's pseudosteady (16 s) and nonsteady (16 s) runs and on the
    pseudosteady run continued to theta = 0.01 deg (19.0 s), at rtol 1e-13, sampled every
    0.5 ms as the presets are."""
    cases = {"pseudosteady": pseudosteady.replace(FINE), "nonsteady": nonsteady.replace(FINE),
             "continued": pseudosteady.replace({**FINE, **CONTINUED})}
    out = {}
    for name, cfg in cases.items():
        r = eulerdisk.simulate(cfg)
        out[name] = (cfg, r, newton_forces(cfg, r))
    return out


CASES = ["pseudosteady", "nonsteady", "continued"]


@pytest.mark.parametrize("case", CASES)
def test_normal_force_is_newtons_law_and_never_zero(newton, case):
    """The stored normal force against ``m (g + z_G'')`` from the stored positions, at every
    sample with a centred stencil, within the per-sample bound of ``newton_forces``: measured at
    most 0.2 of it (away from the d1 switches the two agree to 7.1e-5 N during the start-up
    ring and, after 0.5 s, to 1e-6 N (pseudosteady) and 1.6e-5 N (nonsteady), against a bound of
    2e-3 to 5e-3 N).  Contact is never lost: N by Newton's law minus its bound stays above 177 N
    = 0.29 m g (pseudosteady, also continued to 0.01 deg; at t = 12.5 ms) and 38 N = 0.063 m g
    (nonsteady, at 0.44 s), both at a d1 switch during the start-up; after 1 s, N by Newton's law
    stays above 0.96 m g (pseudosteady, continued) and 0.31 m g (nonsteady).  The first and last
    1.5 ms have no centred stencil and are not covered (the nonsteady run's
    smallest stored N, 160 N, is its launch value at t = 0)."""
    cfg, r, f = newton[case]
    assert np.all(np.diff(np.sign(f["psi_dot"])) == 0) and cfg.dissipation.d3 == 0.0  # only d1 switches
    err = np.abs(f["N"] - f["N_stored"])
    assert np.max(err / f["tol_N"]) <= 1.0
    smooth = f["kink_N"] == 0
    assert smooth.mean() > 0.8  # the kink term is zero at 4 samples in 5 or more: there the bound is 2e-3 to 5e-3 N
    assert np.min(f["N"] - f["tol_N"]) > 0


@pytest.mark.parametrize("case", CASES)
def test_friction_force_is_newtons_law(newton, case):
    """The stored tangential force (Fx, Fy) against ``m (x_G'', y_G'')`` within the per-sample
    bound: measured at most 0.18 of it (away from the d1 switches 2.8e-5 N and 1.4e-5 N in the
    16 s runs, 2.1e-2 N near theta = 0.01 deg in the continued one)."""
    _, _, f = newton[case]
    err = np.hypot(*(f["Fh"] - f["Fh_stored"]))
    assert np.max(err / f["tol_H"]) <= 1.0


@pytest.mark.parametrize("case", CASES)
def test_newton_twin_bending_mode_without_mass(newton, case):
    """Must-fail twin: Newton's law with the centroid at the disk centre r1, what a model that
    lost the bending mode's inertia in the translational equations (the r1' . (w1 f a3)' term of
    T) would print.  The normal force misses its bound at 92-95% of the samples, by a median of
    202-730 times it; the friction (16 s runs) at 94-98%, by a median of 40-41 times."""
    _, _, f = newton[case]
    ratio = np.abs(f["N_massless"] - f["N_stored"]) / f["tol_N"]
    assert np.mean(ratio > 1) > 0.9 and np.median(ratio) > 50
    if case != "continued":  # there the truncation near theta = 0.01 deg dominates the horizontal bound
        ratio = np.hypot(*(f["Fh_massless"] - f["Fh_stored"])) / f["tol_H"]
        assert np.mean(ratio > 1) > 0.9 and np.median(ratio) > 5


def _friction_growth(t, F, t_skip, T):
    """The report's ``friction_growth`` (claims.py, claim 4): mean |F_t| over the last 10% of the
    run over the mean over the first 10% after the start-up."""
    span = T - t_skip
    early = (t >= t_skip) & (t <= t_skip + 0.1 * span)
    late = t >= T - 0.1 * span
    return float(np.mean(F[late]) / np.mean(F[early])), early, late


def test_friction_growth_and_ratio_from_newton(newton):
    """The report's 'the friction grows 29x (|F_t|/N passes 1 at 13.8 s)' recomputed from
    Newton's law on the pseudosteady run (t_skip = 0.9 s from the closed-form modal mass,
    T = 16 s).  The growth of |m (x_G'', y_G'')| is 28.89104 against 28.89113 from the stored
    friction on the same samples (the 3 samples at the end without a centred stencil move the
    stored run's 28.898 by 2.3e-4); tolerance the bound's mean over each window over the mean
    force there, summed: 2.1e-3 (measured 2.9e-6).  Rounded, 29.  |F_t|/N by Newton's law
    reaches 1 at 13.7865 s and stays above to the end; its bound (tol_H/N + |F_t| tol_N/N^2,
    1.3e-5 there, against a slope of 0.85 1/s) moves the crossing by less than one sample.
    Must-fail twin: the bending mode without mass (centroid at r1) gives 28.647, 4.0 tolerances
    off."""
    cfg, _, f = newton["pseudosteady"]
    t_skip, T = _t_skip(cfg), cfg.run.t_end
    assert t_skip == 0.9
    Ft = np.hypot(*f["Fh"])
    g_newton, early, late = _friction_growth(f["t"], Ft, t_skip, T)
    g_stored, _, _ = _friction_growth(f["t"], np.hypot(*f["Fh_stored"]), t_skip, T)
    tol = np.mean(f["tol_H"][late]) / np.mean(Ft[late]) + np.mean(f["tol_H"][early]) / np.mean(Ft[early])
    assert tol < 5e-3
    assert abs(g_newton / g_stored - 1) <= tol
    assert round(g_newton) == 29
    mu = Ft / f["N"]
    mu_tol = f["tol_H"] / f["N"] + Ft * f["tol_N"] / f["N"] ** 2
    above = mu >= 1
    stays = f["t"][np.flatnonzero(~above)[-1] + 1]
    assert round(stays, 1) == 13.8 and above[-1]
    i = np.flatnonzero(f["t"] == stays)[0]
    slope = (mu[i + 1] - mu[i - 1]) / (f["t"][i + 1] - f["t"][i - 1])
    assert mu_tol[i - 1: i + 2].max() / slope < f["t"][1] - f["t"][0]
    g_twin, _, _ = _friction_growth(f["t"], np.hypot(*f["Fh_massless"]), t_skip, T)
    assert abs(g_twin / g_newton - 1) > 2 * tol


# --------------------------------------------------------------- 2. the forced frequency
#: the band of the zero-crossing estimator [Hz]: 1 Hz is below the slowest forced frequency
#: (the nutation at 20 deg, 1.8 Hz) and 20 Hz above the fastest in the 16 s run (9.6 Hz) and
#: far below the bending mode (84 Hz: its ring, kicked at every d1 switch, is attenuated by
#: (20/84)^4 = 3e-3 through the order-2 filter run forwards and backwards)
BAND_HZ = (1.0, 20.0)
EDGE_S = 1.0  # the 1 Hz high-pass settles in ~1 s: periods within 1 s of either end are left out


def _band_pass(t, x):
    """Zero-phase Butterworth band-pass (order 2, ``BAND_HZ``); odd padding of up to 2 s continues
    the slowly varying sag across the ends."""
    h = float(t[1] - t[0])
    sos = butter(2, BAND_HZ, btype="bandpass", fs=1 / h, output="sos")
    return sosfiltfilt(sos, x, padlen=min(int(2.0 / h), x.size - 1))


def forced_periods(ds, t0):
    """One forced period per pair of upward zero crossings of band-passed w1 (t >= t0), the
    crossings located by linear interpolation between samples.

    Returns
    -------
    dict
        ``f`` [Hz] (1 / period), ``t`` (mid-period) and the period means of ``theta``,
        ``phi_dot``, ``psi_dot`` and ``b = R (|psi'|/|phi'| - cos theta)`` (the steady relation
        psi' = -phi' (cos theta + b/R) solved for b), for the periods at least ``EDGE_S`` from
        either end.
    """
    t_all = ds["t"].values
    keep = t_all >= t0
    t = t_all[keep]
    x = _band_pass(t, ds["w1"].values[keep])
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    th, phd, psd = ds["theta"].values, ds["phi_dot"].values, ds["psi_dot"].values
    out = {"f": 1 / np.diff(tc), "t": 0.5 * (tc[1:] + tc[:-1])}
    for name, y in (("theta", th), ("phi_dot", np.abs(phd)), ("psi_dot", np.abs(psd)),
                    ("b_over_R", np.abs(psd) / np.abs(phd) - np.cos(th))):
        out[name] = np.array([np.mean(y[(t_all >= a) & (t_all < b)]) for a, b in zip(tc[:-1], tc[1:])])
    inside = (out["t"] >= t[0] + EDGE_S) & (out["t"] <= t[-1] - EDGE_S)
    return {k: v[inside] for k, v in out.items()}


def _closed_form_at(cfg, p, M1=None, A=None):
    """Routh's nutation [Hz] and steady phi', psi' at each period's (theta, b), held by the d1
    moment (``M1`` = d1: theta' < 0 in the decline, so -d1 sgn(theta') = +d1)."""
    m, R, g = cfg.mass, cfg.disk.radius, cfg.gravity.g
    A = m * R**2 / 4 if A is None else A
    M1 = cfg.dissipation.d1 if M1 is None else M1
    nu, phid, psid = nutation_with_moment(m, R, g, A, m * R**2 / 2, p["theta"], p["b_over_R"] * R, M1)
    return nu / (2 * math.pi), phid, np.abs(psid)


@pytest.fixture(scope="module")
def paper(pseudosteady):
    """The report's pseudosteady (16 s) and pseudosteady-soft (8 s) runs, at the presets'
    settings, and their forced periods (t >= t_skip = 0.9 s, then 1 s from either end)."""
    soft = eulerdisk.load_preset("pseudosteady-soft")
    out = {}
    for name, cfg in (("pseudosteady", pseudosteady), ("soft", soft)):
        ds = eulerdisk.simulate(cfg).dataset
        out[name] = (cfg, ds, forced_periods(ds, _t_skip(cfg)))
    return out


def _frequency_budget(cfg, p, nu_hz):
    """The closed form's neglected terms, per period: the bending mode's coupling,
    ``(nu / omega_b)^2`` (a second-order shift, as for the bending frequency in
    ``test_closed_forms``), and the dissipative moment that drives the decline and is not
    constant along the oscillation, ``d2 / (m g R cos theta)`` (1.0%: its size relative to the
    gravity moment that sets the nutation's stiffness).  The d1 moment is in the closed form."""
    wb = _omega_bending(cfg)
    return (2 * math.pi * nu_hz / wb) ** 2 + cfg.dissipation.d2 / (cfg.mass * cfg.gravity.g * cfg.disk.radius
                                                                   * np.cos(p["theta"]))


def test_pseudosteady_run_is_the_steady_motion_held_by_d1(paper):
    """Why the forced frequency is not the textbook nutation at the run's theta: the run is not
    at the textbook steady motion.  Its phi' is 7.0-9.1% below ``sqrt(4 g / (R sin theta))``
    (b = 0, no moment), but it is the steady motion at its own b (from psi'/phi', b/R = 0.006 to
    0.015) held by the d1 moment, which opposes the fall (theta' < 0) with +30 N m = 10% of
    m g R: measured 4.0e-4 to 5.5e-4 above it.  Tolerance ``d2 / (m g R cos theta)`` = 1.0% (the
    moment that makes the motion drift, as in ``_frequency_budget``).  Must-fail twin: the same
    steady relation without the d1 moment misses by 5.0-5.3%, more than 4 tolerances."""
    cfg, _, p = paper["pseudosteady"]
    _, phid, _ = _closed_form_at(cfg, p)
    tol = cfg.dissipation.d2 / (cfg.mass * cfg.gravity.g * cfg.disk.radius * np.cos(p["theta"]))
    assert np.all(np.abs(p["phi_dot"] / phid - 1) <= tol)
    assert np.all(p["b_over_R"] > 0) and np.all(p["b_over_R"] < 0.02)
    _, phid_free, _ = _closed_form_at(cfg, p, M1=0.0)
    assert np.all(np.abs(p["phi_dot"] / phid_free - 1) > 4 * tol)


def test_forced_frequency_is_the_closed_form_nutation(paper):
    """The forced frequency of w1 (45 periods, t = 2.2-15 s, theta = 16.6 to 1.1 deg, 1.9 to 7.4
    Hz) against Routh's nutation of the rigid disk at the run's state (theta, b, the d1 moment),
    period by period: measured -1.10% to +0.05% (median -0.35%), at most 0.70 of the per-period
    budget of ``_frequency_budget`` (1.08% at the start, 1.76% at 15 s).  Must-fail twins, each
    more than 3 budgets off at every period: the d1 moment dropped from the steady state (-5.0% to
    -6.1%), the textbook steady motion (b = 0, no moment: -6.1% to -7.3%), the moment of inertia
    about a diameter taken as the polar one (A = m R^2/2: +7.8% to +11.8%), and the paper's
    identification with |psi'|/2 pi (-18% to -23%)."""
    cfg, _, p = paper["pseudosteady"]
    nu, _, _ = _closed_form_at(cfg, p)
    tol = _frequency_budget(cfg, p, nu)
    assert p["f"].size >= 40
    assert np.all(np.abs(p["f"] / nu - 1) <= tol)
    m, R = cfg.mass, cfg.disk.radius
    for twin in (_closed_form_at(cfg, p, M1=0.0)[0], _closed_form_at(cfg, {**p, "b_over_R": 0 * p["b_over_R"]},
                                                                       M1=0.0)[0],
                 _closed_form_at(cfg, p, A=m * R**2 / 2)[0], p["psi_dot"] / (2 * math.pi)):
        assert np.all(np.abs(p["f"] / twin - 1) > 2 * tol)


def test_forced_frequency_is_0785_of_psi_dot(paper):
    """The report's 'the forced frequency is 0.785 of |psi'|/2 pi' from the closed form: Routh's
    nutation over the steady |psi'|, both at the run's (theta, b, d1), has median 0.7842 over the
    periods (0.1% from the README's 0.785), and the measured f / (|psi'|/2 pi) has 0.7806, within
    the frequency budget (1.08%) of it (0.46% apart).  The textbook form
    ``sqrt((3 + sin^2 theta)/5) / cos theta`` (b = 0) gives 0.7775 at the same inclinations, 0.84%
    off: the steady relation's b/R (up to 1.5%, the bound here) makes the difference, the d1
    moment hardly any (0.7775 with it, b = 0).  Must-fail twin: the paper's identification,
    ratio 1, is 27.5% off."""
    cfg, _, p = paper["pseudosteady"]
    nu, _, psid = _closed_form_at(cfg, p)
    ratio_cf = float(np.median(2 * math.pi * nu / psid))
    budget = float(np.min(_frequency_budget(cfg, p, nu)))
    assert abs(ratio_cf / 0.785 - 1) <= budget
    ratio_measured = float(np.median(p["f"] / (p["psi_dot"] / (2 * math.pi))))
    assert abs(ratio_measured / ratio_cf - 1) <= budget
    textbook = float(np.median(np.sqrt((3 + np.sin(p["theta"]) ** 2) / 5) / np.cos(p["theta"])))
    assert abs(textbook / ratio_cf - 1) <= float(np.max(p["b_over_R"]))
    assert abs(1 / ratio_cf - 1) > 10 * budget


# ------------------------------------------------------------------------- 3. E halved
def _band_rms(ds, var, t0, a, b):
    """RMS over [a, b] of ``var`` band-passed (``_band_pass`` on t >= t0)."""
    t = ds["t"].values
    keep = t >= t0
    x = _band_pass(t[keep], ds[var].values[keep])
    inside = (t[keep] >= a) & (t[keep] <= b)
    return float(np.sqrt(np.mean(x[inside] ** 2)))


@pytest.fixture(scope="module")
def soft_pair(paper):
    """The stiff run's first 8 s (the span both runs cover), the soft run, and two soft runs made
    as a mistaken model would make them: a bending stiffness that scales as sqrt(E) (as k does)
    halves E's effect, i.e. E / sqrt(2); and dissipative moments held fixed in the paper's k-scaled
    units (d_i / (m R^2 k^2), k^2 proportional to E) halve d1 and d2 with E."""
    cfg_st, ds_st, _ = paper["pseudosteady"]
    cfg_so, ds_so, _ = paper["soft"]
    T = min(cfg_st.run.t_end, cfg_so.run.t_end)
    ds_st = ds_st.sel(t=slice(0.0, T))
    twins = {"sqrt_E": cfg_so.replace({"disk.youngs_modulus": cfg_st.disk.youngs_modulus / math.sqrt(2)}),
             "k_scaled_moments": cfg_so.replace({"dissipation.d1": cfg_so.dissipation.d1 / 2,
                                                 "dissipation.d2": cfg_so.dissipation.d2 / 2})}
    runs = {"stiff": (cfg_st, ds_st), "soft": (cfg_so, ds_so)}
    runs.update({k: (c, eulerdisk.simulate(c).dataset) for k, c in twins.items()})
    t0 = _t_skip(cfg_st)
    return {k: (c, ds, forced_periods(ds, t0)) for k, (c, ds) in runs.items()}, t0, T


def _vibration_prediction(soft_pair, name):
    """The forced oscillator's amplitude ratio name/stiff and its tolerance.

    The bending mode forced by the rolling motion: ``m_eff w1'' + beta w1' + K w1 = F(t)``, F at
    the forced frequency f, far below the mode's own (2-2.6 Hz against 84 and 60 Hz), so
    ``|w1| = F / (K |1 - r^2 + 2 i zeta r|)``, r = 2 pi f / omega_b.  The ratio is
    ``(K_stiff / K) |1 - r_stiff^2| / |1 - r^2|`` (1.0007 beyond 2 at 2.2 Hz) times the ratio of
    the forcing.  F is not independent of E: it is the inertial and centrifugal loading of the
    mode by the nutation of theta, proportional to theta's nutation amplitude, and the softer
    disk's motion nutates 0.52% less; the forcing ratio is the band-limited RMS of theta.
    Neglected, giving the tolerance:

    - the rolling's shift of the mode's stiffness, c m_eff phi'^2 with |c| <= 1 (the bending
      frequency's shift is below (phi'/omega_b)^2, ``test_closed_forms``), the same for both
      disks: it moves the ratio by up to ``(phi'/omega_stiff)^2`` = 1.5e-3 (phi' <= 20.8 rad/s);
    - the forcing's coefficient, ~phi'^2, differs between the runs by ``2 |d phi'/phi'|`` <= 1.6e-3;
    - the dynamic factor over the span's range of f instead of at its median: 2e-4;
    - damping, ``(2 zeta r)^2`` = 2e-6 (zeta = 1.6%);
    - the sag's leak through the filter (its trend's curvature over (2 pi 1 Hz)^2, ~2% of the
      vibration) carries the quasi-static ratio 2.000 instead of 1.99: < 1e-4.
    """
    pair, t0, T = soft_pair
    cfg_st, ds_st, p_st = pair["stiff"]
    cfg, ds, _ = pair[name]
    a, b = t0 + EDGE_S, T - EDGE_S
    amp = _band_rms(ds, "w1", t0, a, b) / _band_rms(ds_st, "w1", t0, a, b)
    forcing = _band_rms(ds, "theta", t0, a, b) / _band_rms(ds_st, "theta", t0, a, b)
    wb_st, wb = _omega_bending(cfg_st), _omega_bending(cfg)

    def dyn(f_hz):
        return np.abs(1 - (2 * math.pi * f_hz / wb_st) ** 2) / np.abs(1 - (2 * math.pi * f_hz / wb) ** 2)

    f = p_st["f"]
    predicted = _bending_stiffness(cfg_st.disk) / _bending_stiffness(cfg.disk) * dyn(np.median(f)) * forcing
    span = (ds["t"].values >= a) & (ds["t"].values <= b)
    phd = np.abs(ds["phi_dot"].values[span])
    phd_st = np.abs(np.interp(ds["t"].values[span], ds_st["t"].values, ds_st["phi_dot"].values))
    zeta = cfg.dissipation.beta / (2 * math.sqrt(_bending_stiffness(cfg.disk) * 2 * cfg.mass / 15))
    tol = (float(np.max(phd_st)) / wb_st) ** 2 + 2 * float(np.max(np.abs(phd / phd_st - 1))) \
        + float(np.ptp(dyn(f))) + (2 * zeta * 2 * math.pi * float(np.max(f)) / wb) ** 2 + 1e-4
    return amp, predicted, forcing, tol


def test_softer_disk_vibration_is_the_stiffness_controlled_response(soft_pair):
    """E halved: the band-limited RMS of w1 over t = 1.9-7 s grows 1.99156x; the forced
    oscillator predicts 2 x 1.00068 x 0.99477 (forcing) = 1.99091: 3.3e-4 apart, within the
    tolerance of ``_vibration_prediction`` (3.6e-3).  Must-fail twins: a stiffness that scales as
    sqrt(E) (the run at E/sqrt(2)) gives 1.4135, 29% off (80 tolerances); and the closed form with
    the forcing's E-dependence dropped (2.0014) is 4.9e-3 off, caught, if narrowly (1.36
    tolerances)."""
    amp, predicted, forcing, tol = _vibration_prediction(soft_pair, "soft")
    assert tol < 6e-3
    assert abs(amp / predicted - 1) <= tol
    assert abs(forcing - 1) < 0.01
    amp_twin, _, _, _ = _vibration_prediction(soft_pair, "sqrt_E")
    assert abs(amp_twin / predicted - 1) > 20 * tol
    assert abs(amp / (predicted / forcing) - 1) > tol


def test_softer_disk_keeps_the_pitch(soft_pair):
    """E halved keeps the forced frequency: the soft run's periods (11, t = 2.2-6.8 s) over the stiff
    run's forced frequency interpolated to the same times, median 0.99987 (per period 0.99917 to
    1.00017).  Tolerance: the nutation depends on E only through the bending mode's coupling, a
    shift of at most (nu/omega_b)^2 in each run whose difference is at most (nu/omega_stiff)^2 =
    9e-4 (nu at 2.55 Hz), plus the two runs' different states through the closed form (Routh's
    nutation at each run's (theta, b, d1), whose ratio is within 1.2e-4 of 1): 1.0e-3.  Must-fail
    twin: dissipative moments held in the paper's k-scaled units (d1, d2 halved with E) lower
    the pitch by 8.2% (median), 79 tolerances."""
    pair, _, _ = soft_pair
    cfg_st, _, p_st = pair["stiff"]

    def pitch(name):
        cfg, _, p = pair[name]
        f_st = np.interp(p["t"], p_st["t"], p_st["f"])
        nu, nu_st = _closed_form_at(cfg, p)[0], np.interp(p["t"], p_st["t"], _closed_form_at(cfg_st, p_st)[0])
        return p["f"] / f_st, nu / nu_st, p["f"]

    q, q_cf, f = pitch("soft")
    assert q.size >= 10
    tol = (2 * math.pi * float(np.max(f)) / _omega_bending(cfg_st)) ** 2 + float(np.max(np.abs(q_cf - 1)))
    assert tol < 1.5e-3
    assert abs(float(np.median(q)) - 1) <= tol
    q_twin, _, _ = pitch("k_scaled_moments")
    assert abs(float(np.median(q_twin)) - 1) > 20 * tol
