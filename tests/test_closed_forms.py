"""Expected values derived by hand, independent of the package's symbolic derivation.

Each closed form is derived in its test's docstring from the physics alone (no use of
``eulerdisk.model``), then compared with the package (its linearisation, its compiled mass
matrix, or a simulated run).  Each check has a must-fail twin: the same comparison with one
physics mistake put in (a dropped coupling, a lost rotary term, a missing curvature term, a
wrong damping coefficient), which must fail at the tolerance used, so the tolerance is shown
to be tight enough to catch that mistake.

Notation: disk radius R, thickness c, density rho, mass m = rho pi R^2 c, Young's modulus E,
Poisson ratio nu, plate stiffness D = E c^3 / (12 (1 - nu^2)), inclination theta (angle
between the disk's plane and the table; the normal a3 makes the angle theta with the vertical).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import NO_DISSIPATION
from scipy.optimize import least_squares

import eulerdisk
from eulerdisk.analysis.linear import linear_modes, steady_state
from eulerdisk.simulation import _run_compiled, bending_frequency_estimate, bending_stiffness, parameter_vector

pytestmark = pytest.mark.filterwarnings("ignore::eulerdisk.config.ThinPlateWarning")

#: the rolling-resistance presets (toy, quarter) with every dissipation switched off
NO_ROLLING = {**NO_DISSIPATION, "dissipation.model": "constant_moment", "dissipation.rolling_mu1": 0.0,
              "dissipation.rolling_mu2": 0.0, "dissipation.rolling_mu3": 0.0}


def _preset(name):
    return eulerdisk.load_preset(name).replace({**NO_ROLLING, "contact.model": "rolling"})


# ------------------------------------------------------------------------------------------ k
def _k(nu, E, rho, c, R):
    """``k = sqrt(nu E / (rho c R))`` [1/s] (docs/model.md sec. 7)."""
    return math.sqrt(nu * E / (rho * c * R))


def test_k_from_its_definition():
    """The paper prints k = 38 383 1/s for its steel disk and 27 141 1/s with E halved.  From
    the definition with the paper's numbers (docs/model.md sec. 9: nu = 0.30, E = 193 GPa,
    rho = 7860 kg/m^3, c = 0.01 m, R = 0.5 m): sqrt(0.3 * 193e9 / (7860 * 0.01 * 0.5)) =
    sqrt(1.47328e9) = 38 383.4 1/s, and sqrt(0.3 * 96.5e9 / 39.3) = 27 141.3 1/s.  The presets
    hold these numbers, and a run stores that k in its summary and its Dataset's attributes.
    Tolerance: the printed values are integers (+-0.5 1/s); the stored k is the definition to
    round-off (1e-15)."""
    assert _k(0.30, 193e9, 7860.0, 0.01, 0.5) == pytest.approx(38383, abs=0.5)
    assert _k(0.30, 96.5e9, 7860.0, 0.01, 0.5) == pytest.approx(27141, abs=0.5)
    for name, printed in (("pseudosteady", 38383), ("nonsteady", 38383), ("pseudosteady-soft", 27141)):
        d = eulerdisk.load_preset(name).disk
        assert (d.poisson_ratio, d.density, d.thickness, d.radius) == (0.30, 7860.0, 0.01, 0.5)
        assert d.youngs_modulus == (193e9 if printed == 38383 else 96.5e9)
    r = eulerdisk.simulate(eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 0.01}))
    k = _k(0.30, 193e9, 7860.0, 0.01, 0.5)
    assert r.summary["k_per_s"] == pytest.approx(k, rel=1e-15)
    assert r.dataset.attrs["k_per_s"] == pytest.approx(k, rel=1e-15)


def test_k_twin_the_other_readings_of_the_garbled_formula_differ():
    """Must-fail twin: the readings of the paper's garbled formula that a mistake could take.
    Without nu, sqrt(E / (rho c R)) = 70 078 1/s, not the printed 38 383.  docs/model.md's second
    candidate sqrt(15 E / rho) / R gives the paper's value too but not the toy's: there the two
    differ by 7.7%, and the package takes the nu form."""
    assert abs(math.sqrt(193e9 / (7860 * 0.01 * 0.5)) - 38383) > 3e4
    toy = _preset("toy")
    d = toy.disk
    nu_form = _k(d.poisson_ratio, d.youngs_modulus, d.density, d.thickness, d.radius)
    other = math.sqrt(15 * d.youngs_modulus / d.density) / d.radius
    assert abs(other / nu_form - 1) > 0.05
    assert toy.k_per_s == pytest.approx(nu_form, rel=1e-15)


# ---------------------------------------------------------------------------- bending stiffness
def _stiffness_from_plate_energy(d, gaussian_term=True):
    """K = d^2 Ve / d w1^2 of w = w1 (1 - r^2/R^2), by the hand integral below."""
    D = d.youngs_modulus * d.thickness**3 / (12 * (1 - d.poisson_ratio**2))
    # density D/2 [(lap w)^2 - 2 (1 - nu)(w_xx w_yy - w_xy^2)] = D/2 [16 - 8 (1 - nu)] w1^2 / R^4
    per_w1_sq = D / 2 * (16 - (8 * (1 - d.poisson_ratio) if gaussian_term else 0)) / d.radius**4
    return 2 * per_w1_sq * math.pi * d.radius**2


def test_bending_stiffness_from_the_plate_energy():
    """Kirchhoff's bending energy of the midsurface deflection w(x, y) is
    Ve = integral D/2 [ (w_xx + w_yy)^2 - 2 (1 - nu) (w_xx w_yy - w_xy^2) ] dA.  For
    w = w1 (1 - (x^2 + y^2)/R^2): w_xx = w_yy = -2 w1/R^2, w_xy = 0, so (lap w)^2 = 16 w1^2/R^4
    and w_xx w_yy - w_xy^2 = 4 w1^2/R^4; the density is uniform, D/2 (16 - 8 (1 - nu)) w1^2/R^4 =
    4 D (1 + nu) w1^2/R^4, and over the area pi R^2:
        Ve = 4 pi D (1 + nu) w1^2 / R^2 = pi E c^3 w1^2 / (3 (1 - nu) R^2),
        K = d^2 Ve/d w1^2 = 2 pi E c^3 / (3 (1 - nu) R^2)
    (the package's ``bending_stiffness``; equal to docs/model.md's Ve = m E c^2 w1^2/(3 rho (1-nu) R^4)
    with m = rho pi R^2 c).  The Gaussian-curvature term does not integrate to zero here (it is a
    boundary term, and the rim is a free edge): D/2 integral (lap w)^2 alone gives
    16 pi D / R^2 = 2/(1 + nu) K, 54% more for nu = 0.3.
    Compared with the package's K (round-off: 1e-14) and with the elastic energy a run stores
    (Ve = K w1^2 / 2 at every sample; round-off of the kernel, 1e-12)."""
    for name in ("pseudosteady", "pseudosteady-soft", "toy", "quarter"):
        cfg = _preset(name)
        assert bending_stiffness(cfg) == pytest.approx(_stiffness_from_plate_energy(cfg.disk), rel=1e-14)
    cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 0.05, "run.output_dt": 1e-3})
    ds = eulerdisk.simulate(cfg).dataset
    K = _stiffness_from_plate_energy(cfg.disk)
    w1 = ds["w1"].values
    assert np.ptp(w1) > 1e-4  # the disk bends
    np.testing.assert_allclose(ds["elastic_energy"].values, K * w1**2 / 2, rtol=1e-12, atol=0)


def test_bending_stiffness_twin_without_the_gaussian_curvature_term():
    """Must-fail twin: the plate energy with only its (lap w)^2 term (a dropped term of Ve)
    gives K 1/0.65 = 1.54 times the package's; the comparison at 1e-14 fails."""
    d = eulerdisk.load_preset("pseudosteady").disk
    wrong = _stiffness_from_plate_energy(d, gaussian_term=False)
    assert wrong == pytest.approx(2 / (1 + d.poisson_ratio) * _stiffness_from_plate_energy(d), rel=1e-14)
    assert abs(wrong / bending_stiffness(eulerdisk.load_preset("pseudosteady")) - 1) > 1e-14


# ------------------------------------------------------------------------------- modal mass
def _modal_mass(m, R, c, rotary=False):
    """m_eff = m (1/3 - 1/(5 + s)), s = c^2/(3 R^2) with rotary inertia, 0 without (derivation
    in ``test_modal_mass_of_the_paraboloid``)."""
    s = c**2 / (3 * R**2) if rotary else 0.0
    return m * (1 / 3 - 1 / (5 + s))


MODAL_CASES = [("pseudosteady", False), ("pseudosteady", True), ("toy", False), ("toy", True),
               ("quarter", False), ("quarter", True)]


@pytest.mark.parametrize("name, rotary", MODAL_CASES)
def test_modal_mass_of_the_paraboloid(name, rotary):
    """Effective mass of the bending mode of the rolling disk.

    The rim does not move in the mode (f = 1 - r^2/R^2 = 0 there), but the disk is free to
    rotate about its contact point P as the mode moves; the effective mass is the kinetic
    energy's minimum over the rigid motions compatible with rolling, for unit w1'.  With no slip
    the rigid velocity is omega x (x - rP).  Only its component normal to the disk,
    omega_x (y - yP) - omega_y (x - xP) in the disk's frame, couples with the mode's normal
    velocity w1' f; the in-plane components (from omega_z) only add energy, so omega_z = 0.
    Take P = (0, -R): the mode's normal velocity field is b (y + R) + a x + f (per unit w1').
    By symmetry a = 0 (integral of x f = 0).  Per unit rho c, with the disk integrals
    integral (y + R)^2 dA = pi R^4/4 + pi R^4 = 5 pi R^4/4, integral (y + R) f dA = R pi R^2/2,
    integral f^2 dA = pi R^2/3, and the rotary inertia of the thickness (the fibres turn with
    omega_x: integral Z^2 dZ / c = c^2/12, so + b^2 pi R^2 c^2/12 when model.rotary_inertia):
        min_b [ pi R^2/3 + b pi R^3 + b^2 pi R^4 (5/4 + c^2/(12 R^2)) ]
          = pi R^2 [ 1/3 - 1/(5 + c^2/(3 R^2)) ],
    so m_eff = 2 m/15 for the thin disk (the presets' comment) and m (1/3 - 1/(5 + c^2/(3 R^2)))
    with rotary inertia.  (Without the rigid motion's freedom it would be m/3.)  The package's
    value is the Schur complement of its compiled reduced mass matrix,
    m_eff = K / omega^2 from ``bending_frequency_estimate``.  Tolerance 1e-12: the Schur
    complement is round-off exact, and the state's own w1 (zero at launch) adds nothing."""
    cfg = _preset(name).replace({"model.rotary_inertia": rotary})
    d = cfg.disk
    m_pkg = bending_stiffness(cfg) / bending_frequency_estimate(cfg) ** 2
    assert m_pkg == pytest.approx(_modal_mass(cfg.mass, d.radius, d.thickness, rotary), rel=1e-12)
    if not rotary:
        assert m_pkg == pytest.approx(2 * cfg.mass / 15, rel=1e-12)


def test_modal_mass_twin_coupling_dropped_or_rotary_term_lost():
    """Must-fail twins: the modal mass without the rigid motion's coupling (m/3, as if the
    r1' . (w1 a3)' term of T were dropped) is 2.5 times the package's; and the toy with rotary
    inertia is 1.1% off the thin disk's 2 m/15 (a rotary term lost).  Both fail at 1e-12."""
    cfg = _preset("pseudosteady")
    m_pkg = bending_stiffness(cfg) / bending_frequency_estimate(cfg) ** 2
    assert abs(cfg.mass / 3 / m_pkg - 1) > 1.0
    toy = _preset("toy").replace({"model.rotary_inertia": True})
    m_pkg = bending_stiffness(toy) / bending_frequency_estimate(toy) ** 2
    assert abs(2 * toy.mass / 15 / m_pkg - 1) > 1e-2


# --------------------------------------------------------------------------- bending frequency
def _bending_closed_form(cfg):
    d = cfg.disk
    return math.sqrt(_stiffness_from_plate_energy(d) / _modal_mass(cfg.mass, d.radius, d.thickness,
                                                                   cfg.model.rotary_inertia))


@pytest.mark.parametrize("name, theta0", [("pseudosteady", 20.0), ("pseudosteady", 5.0), ("pseudosteady", 60.0),
                                          ("pseudosteady-soft", 20.0), ("toy", 30.0), ("quarter", 20.0)])
@pytest.mark.parametrize("rotary", [False, True])
def test_bending_frequency_closed_form_against_the_linearisation(name, theta0, rotary):
    """omega_b = sqrt(K / m_eff) (the two tests above) against the frequency of the package's
    equations linearised about steady rolling (``linear_modes``).  The closed form is the mode
    of a disk at rest on its contact point; the rolling couples the mode to the rigid motion by
    gyroscopic and centrifugal terms, which shift the frequency at second order in
    phi'/omega_b.  Tolerance: (phi'/omega_b)^2 (8e-4 for the paper's disk at 20 deg, 3e-3 at
    5 deg, 2e-7 for the toy); measured 0.09 (60 deg) to 0.45 (5 deg) of it, for every disk."""
    cfg = _preset(name).replace({"initial.theta0_deg": theta0, "model.rotary_inertia": rotary,
                                   "run.theta_min_deg": 1e-3})
    w = _bending_closed_form(cfg)
    st = steady_state(cfg)
    tol = (st.phi_dot / w) ** 2
    assert abs(linear_modes(cfg).bending / w - 1) <= tol


def test_bending_frequency_twin_rotary_term_lost():
    """Must-fail twin: the toy's linearised frequency with rotary inertia against the thin
    disk's closed form (the rotary term lost) is 0.56% off, 2.7e4 times the tolerance."""
    toy = _preset("toy").replace({"model.rotary_inertia": True})
    thin = toy.replace({"model.rotary_inertia": False})
    w_thin = _bending_closed_form(thin)
    tol = (steady_state(toy).phi_dot / w_thin) ** 2
    assert abs(linear_modes(toy).bending / w_thin - 1) > 1e3 * tol


def _fit_ring(t, x, guesses, decay=False):
    """Least-squares fit of ``x = c0 + c1 t + sum_k exp(-s_k t) (a_k cos nu_k t + b_k sin nu_k t)``
    (the amplitudes linear, solved inside; ``nu_k`` and, with ``decay``, ``s_k`` nonlinear).
    Returns ``(nu, s, relative rms residual)``."""
    n = len(guesses)

    def basis(par):
        cols = [np.ones_like(t), t]
        for k in range(n):
            env = np.exp(-par[n + k] * t) if decay else 1.0
            cols += [env * np.cos(par[k] * t), env * np.sin(par[k] * t)]
        return np.column_stack(cols)

    def resid(par):
        B = basis(par)
        coef = np.linalg.lstsq(B, x, rcond=None)[0]
        return B @ coef - x

    r = least_squares(resid, list(guesses) + ([0.0] * n if decay else []), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    nu = r.x[:n]
    s = r.x[n:] if decay else np.zeros(n)
    return nu, s, float(np.sqrt(np.mean(r.fun**2)) / np.std(x))


@pytest.fixture(scope="module")
def ring():
    """The paper's disk launched with w1 = 0 (away from its sag), without dissipation: it rings
    at the bending frequency on top of a faint nutation; 2 s sampled at 0.25 ms (8 samples per
    period of the ring)."""
    cfg = eulerdisk.load_preset("pseudosteady").replace(NO_DISSIPATION).replace(
        {"run.t_end": 2.0, "run.output_dt": 2.5e-4})
    ds = eulerdisk.simulate(cfg).dataset
    return cfg, ds


def test_bending_frequency_of_a_simulated_ring(ring):
    """The simulated ring's frequency (fitted together with the faint nutation; the fit's
    residual is 1e-5 of the signal, so the frequency is resolved far below 1e-6) against the
    closed form sqrt(K / m_eff) = 529.74 rad/s (84.31 Hz).  Tolerance (phi'/omega_b)^2 = 8.2e-4,
    as for the linearisation; measured 3.0e-4 (the rolling's shift: the simulated 529.899 rad/s
    equals the linearised 529.899 to 1e-7)."""
    cfg, ds = ring
    w = _bending_closed_form(cfg)
    nu, _, res = _fit_ring(ds["t"].values, ds["w1"].values, [w, 12.0])
    assert res < 1e-4
    tol = (steady_state(cfg).phi_dot / w) ** 2
    assert abs(nu[0] / w - 1) <= tol
    assert nu[0] == pytest.approx(linear_modes(cfg).bending, rel=1e-6)


def test_bending_frequency_twin_wrong_stiffness_or_modal_mass(ring):
    """Must-fail twins on the same measured frequency: the stiffness without the
    Gaussian-curvature term (x 1.54) or the modal mass without the coupling (m/3) put the closed
    form 24% above or 37% below the ring, far outside (phi'/omega_b)^2."""
    cfg, ds = ring
    nu, _, _ = _fit_ring(ds["t"].values, ds["w1"].values, [_bending_closed_form(cfg), 12.0])
    tol = (steady_state(cfg).phi_dot / nu[0]) ** 2
    K_wrong = _stiffness_from_plate_energy(cfg.disk, gaussian_term=False)
    assert abs(math.sqrt(K_wrong / (2 * cfg.mass / 15)) / nu[0] - 1) > 100 * tol
    assert abs(math.sqrt(bending_stiffness(cfg) / (cfg.mass / 3)) / nu[0] - 1) > 100 * tol


# ------------------------------------------------------------------------------- decay rate
def _decay_rate(cfg, beta):
    cfg = cfg.replace(NO_DISSIPATION).replace({"dissipation.beta": beta, "run.t_end": 1.0, "run.output_dt": 2.5e-4})
    ds = eulerdisk.simulate(cfg).dataset
    nu, s, res = _fit_ring(ds["t"].values, ds["w1"].values, [_bending_closed_form(cfg), 12.0], decay=True)
    assert res < 1e-4
    return s[0], cfg


def test_decay_rate_of_the_ring(pseudosteady):
    """With structural damping only (d1 = d2 = d3 = 0), the mode's equation is
    m_eff w1'' + beta w1' + K w1 = forcing, so the free ring decays as exp(-sigma t) with
    sigma = beta / (2 m_eff) = 100 / (2 * 8.2310 kg) = 6.0746 1/s for the paper's disk (beta
    acts on w1' alone, and the mode's w1 component is 1 by the definition of m_eff).  Measured
    from the envelope exp(-sigma t) of the ring fitted over 1 s (six e-foldings; residual
    5e-6 of the signal): 6.074614 1/s, 3e-7 below.  Tolerance (phi'/omega_b)^2 = 8.2e-4, the
    order of the rolling's coupling neglected by the closed form."""
    sigma, cfg = _decay_rate(pseudosteady, 100.0)
    m_eff = _modal_mass(cfg.mass, cfg.disk.radius, cfg.disk.thickness)
    tol = (steady_state(cfg).phi_dot / _bending_closed_form(cfg)) ** 2
    assert abs(sigma / (100.0 / (2 * m_eff)) - 1) <= tol


def test_decay_rate_twin_wrong_damping_or_modal_mass(pseudosteady):
    """Must-fail twins: a run whose damping is 2% off (beta = 102 kg/s in the run, 100 in the
    closed form: a wrong damping term) decays 2% faster, 24 times the tolerance; the closed
    form with the uncoupled modal mass m/3 is 60% slow."""
    sigma, cfg = _decay_rate(pseudosteady, 102.0)
    m_eff = _modal_mass(cfg.mass, cfg.disk.radius, cfg.disk.thickness)
    tol = (steady_state(cfg).phi_dot / _bending_closed_form(cfg)) ** 2
    assert abs(sigma / (100.0 / (2 * m_eff)) - 1) > 10 * tol
    assert abs(sigma / (102.0 / (2 * cfg.mass / 3)) - 1) > 100 * tol


@pytest.mark.parametrize("name, digits", [("toy", 0.5), ("quarter", 0.05)])
def test_presets_damping_is_one_percent_of_critical(name, digits):
    """The toy's and the quarter's files say beta is 1% of the critical damping of the bending
    mode, 2 sqrt(K m_eff)/100 with K = 2 pi E c^3/(3 (1-nu) R^2), m_eff = 2 m/15: from the hand
    K and m_eff, 142.1 and 2.13 kg/s; the files give 142 and 2.1 (tolerance: half their last
    digit).  Must-fail twin: with the uncoupled modal mass m/3 it would be 225 and 3.4 kg/s."""
    cfg = eulerdisk.load_preset(name)
    d = cfg.disk
    K = _stiffness_from_plate_energy(d)
    assert cfg.dissipation.beta == pytest.approx(2 * math.sqrt(K * _modal_mass(cfg.mass, d.radius, d.thickness)) / 100,
                                                 abs=digits)
    assert abs(cfg.dissipation.beta - 2 * math.sqrt(K * cfg.mass / 3) / 100) > 10 * digits


# ---------------------------------------------------------------------------- nutation frequency
def nutation_closed_form(m, R, g, A, C, theta0, b):
    """Nutation frequency [rad/s] of the rigid rolling disk about its steady motion, and the
    steady phi' (derivation in ``test_nutation_closed_form_against_the_linearisation``)."""
    ma2 = m * R**2
    st, ct = math.sin(theta0), math.cos(theta0)
    phid = math.sqrt(m * g * R * ct / (A * st * ct + (C + ma2) * st * b / R))
    w2, w3 = phid * st, -phid * b / R
    y = C / A * w3 - w2 * ct / st  # d(omega_2)/d(theta) along the perturbation
    z = ma2 / (C + ma2) * w2  # d(omega_3)/d(theta)
    stiffness = (C + ma2) * (w2 * z + w3 * y) - A * (2 * w2 * y * ct / st - w2**2 / st**2) - m * g * R * st
    return math.sqrt(stiffness / (A + ma2)), phid


def _nutation_of(cfg, rotary_in_closed_form=None):
    rot = cfg.model.rotary_inertia if rotary_in_closed_form is None else rotary_in_closed_form
    R, c, m = cfg.disk.radius, cfg.disk.thickness, cfg.mass
    A = m * R**2 / 4 + (m * c**2 / 12 if rot else 0.0)
    return nutation_closed_form(m, R, cfg.gravity.g, A, m * R**2 / 2, math.radians(cfg.initial.theta0_deg),
                                cfg.initial.b)


NUTATION_CASES = [(n, th, b) for n in ("pseudosteady", "toy", "quarter")
                  for th, b in ((20.0, 0.0), (5.0, 0.0), (60.0, 0.0), (20.0, 0.1), (20.0, -0.05))]


@pytest.mark.parametrize("name, theta0, b_over_R", NUTATION_CASES)
@pytest.mark.parametrize("rotary", [False, True])
def test_nutation_closed_form_against_the_linearisation(name, theta0, b_over_R, rotary):
    """The classical small oscillation of a rigid disk about steady rolling (Routh, *Advanced
    Rigid Dynamics*, art. 244; here by the vector route of K. T. McDonald, *The rolling motion of
    a disk on a horizontal plane*, arXiv:physics/0008227 (2000), secs. 2.1-2.5).

    Frame: e1 the horizontal line of nodes, a3 the disk's normal, e_b = a3 x e1 in the disk's
    plane, pointing from the contact point P to the centre G: G - P = R e_b.  Angular velocity
    omega = w1 e1 + w2 e_b + w3 a3 with w1 = theta', w2 = phi' sin theta,
    w3 = psi' + phi' cos theta; the frame turns with Omega = (w1, w2, w2 cot theta).  Inertia
    about G: A (about e1, e_b), C (about a3); thin disk A = m R^2/4, C = m R^2/2, and the rotary
    inertia of the thickness (model.rotary_inertia) adds m c^2/12 to A.  Rolling:
    v_G = omega x R e_b = R (-w3 e1 + w1 a3).  The moment about P of the forces (the contact
    force passes through P, gravity acts at G) is dH_G/dt + (G - P) x m a_G =
    (G - P) x (-m g e_z), which gives, with d/dt = (d/dt)_frame + Omega x:
        (A + m R^2) w1' + (C + m R^2) w2 w3 - A w2^2 cot theta = -m g R cos theta
        A w2' + A w1 w2 cot theta - C w1 w3 = 0
        (C + m R^2) w3' - m R^2 w1 w2 = 0.
    Steady motion (w1 = 0) with psi' = -phi' (cos theta + b/R), i.e. w3 = -phi' b / R:
        phi'^2 = m g R cos theta / (A sin theta cos theta + (C + m R^2) sin theta b / R)
    (for the thin disk, g cot theta / (R cos theta/4 + 3 b/2), docs/model.md sec. 8).  Perturb
    theta = theta0 + x: the second and third equations integrate to w2 = w20 + y x and
    w3 = w30 + z x with y = (C/A) w30 - w20 cot theta0, z = m R^2 w20 / (C + m R^2); the first
    then reads (A + m R^2) x'' + k x = 0 with
        k = (C + m R^2)(w20 z + w30 y) - A (2 w20 y cot theta0 - w20^2 / sin^2 theta0)
            - m g R sin theta0,
    nu = sqrt(k / (A + m R^2)).  For the thin disk with b = 0 this is
    nu = phi' sqrt((3 + sin^2 theta0) / 5) (11.960 rad/s for the paper's disk at 20 deg).

    Compared with the package's linearised equations (``linear_modes``, rigid disk) for three
    disks, five steady motions and rotary inertia on and off.  Tolerance 1e-6: the
    linearisation's central-difference Jacobian (step 1e-6 in rates of 10-100 rad/s) and its
    steady state (solved to 1e-9 rad/s^2) are good to ~1e-8 (measured <= 5e-8); the smallest
    physics tested, the paper's disk's rotary inertia, moves nu by 1.3e-5 to 6.7e-5."""
    cfg = _preset(name).replace({"initial.theta0_deg": theta0, "initial.b": b_over_R * _preset(name).disk.radius,
                                   "model.rigid": True, "model.rotary_inertia": rotary, "run.theta_min_deg": 1e-3})
    nu, phid = _nutation_of(cfg)
    assert steady_state(cfg).phi_dot == pytest.approx(phid, rel=1e-12)
    assert linear_modes(cfg).nutation == pytest.approx(nu, rel=1e-6)


@pytest.mark.parametrize("name", ["pseudosteady", "toy"])
def test_nutation_twin_rotary_term_lost(name):
    """Must-fail twin: with rotary inertia the package's nutation is the thick-inertia closed
    form; the thin disk's formula (the rotary term lost from A) misses it by 2.3e-5 on the
    paper's disk (23x the tolerance) and by 0.95% on the toy (c/R = 0.34)."""
    cfg = _preset(name).replace({"model.rigid": True, "model.rotary_inertia": True, "run.theta_min_deg": 1e-3})
    nu_thin, _ = _nutation_of(cfg, rotary_in_closed_form=False)
    assert abs(linear_modes(cfg).nutation / nu_thin - 1) > 1e-5


def _simulated_nutation(cfg, t_end, dt):
    """A rigid disk in steady rolling (``steady_state``) nudged by theta' = 1e-4 nu (a nutation of amplitude
    1e-4 rad about the same steady motion: the integrals of the motion change only at second
    order), integrated at rtol 1e-12; the frequency of theta(t) by a least-squares fit."""
    cfg = cfg.replace({"model.rigid": True, "run.t_end": t_end, "run.output_dt": dt, "solver.rtol": 1e-12,
                         "solver.atol": 1e-14, "run.theta_min_deg": 1e-3})
    nu0, _ = _nutation_of(cfg)
    # the steady motion of the model integrated (with rotary inertia the pseudosteady launch,
    # docs/model.md's thin-disk phi', is not steady: the toy would nutate by 5e-3 rad)
    y0 = steady_state(cfg).y.copy()
    y0[7] = 1e-4 * nu0
    raw = _run_compiled(cfg, y0, parameter_vector(cfg), False)
    assert raw.status == "completed"
    nu, _, res = _fit_ring(raw.t, raw.y[:, 3], [nu0])
    assert res < 1e-3
    return nu[0], cfg


def test_nutation_of_a_simulated_rigid_disk(pseudosteady):
    """The simulated nutation of the paper's rigid disk (20 s, 38 periods) against the closed
    form: measured 3.4e-8 apart.  Tolerance 1e-6: the amplitude a = 1e-4 rad shifts the
    frequency at second order (~a^2 = 1e-8 times an O(1-10) coefficient) and the fit resolves
    the frequency to ~1e-8."""
    nu, cfg = _simulated_nutation(pseudosteady.replace(NO_DISSIPATION), 20.0, 1e-3)
    assert nu == pytest.approx(_nutation_of(cfg)[0], rel=1e-6)


def test_nutation_of_a_simulated_thick_disk_and_its_twin():
    """The toy with rotary inertia (c/R = 0.34), simulated over 2 s (about 12 periods): its
    nutation is the thick-inertia closed form within 1e-6 (same budget as above; measured
    9e-8); must-fail twin: the thin disk's formula (the rotary term lost) is 0.95% off."""
    nu, cfg = _simulated_nutation(_preset("toy").replace({"model.rotary_inertia": True}), 2.0, 1e-4)
    assert nu == pytest.approx(_nutation_of(cfg)[0], rel=1e-6)
    assert abs(nu / _nutation_of(cfg, rotary_in_closed_form=False)[0] - 1) > 1e-3
