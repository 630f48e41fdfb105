"""Newton-Euler laws as an independent route to the Lagrangian equations.

At states sampled from a dissipative run, with the kernel's accelerations:
- Newton: the contact force equals ``m a_G - m g`` (G = r1 + w1/2 a3, the centre of mass
  of the deformed disk);
- Euler: ``dH_G/dt = (rP - rG) x F + M_diss``, with the angular momentum H_G of the
  *deformed* disk computed by quadrature over its midsurface (over the thickness too with
  model.rotary_inertia; exact for these polynomial fields) and M_diss the dissipative moment of
  eq. 11 (all three d_i, and the pluggable laws).
Time derivatives of G's velocity and of H_G are central differences along the rates
(``(F(y + h y') - F(y - h y')) / 2h``, the exact time derivative of F(y(t)) up to truncation),
step h = 1e-6 s: the fields are linear in the rates and in w1 and only the angles enter
nonlinearly, so the truncation is ~(h |omega|)^2 / 6 ~ 4e-11 relative, and round-off is
eps |H_G| / h ~ 5e-8 N m; the residuals measured are <= 7e-3 of the tolerances 1e-7 m g and
1e-7 m g R (at h = 1e-5 s they reached 0.7 of them, and fell as h^2: truncation).  A wrong
term is caught by orders of magnitude: each check has a must-fail twin built from a model mistake
(a dropped coupling, a mis-set rotary flag, d3 ignored).

These checks are of the regularised kernel (``rhs``, the moment with tanh(x / eps)), so their runs
set ``dissipation.sgn = "tanh"`` (the presets' default is the exact law); the exact law's moments
(sticking multipliers) go through the same Euler check in ``test_stick.py``
(``test_newton_euler_with_the_exact_moments``).
"""

import math

import numpy as np
import pytest
from conftest import rotation_matrix

import eulerdisk
from eulerdisk.core.integrate import force_of, rhs
from eulerdisk.simulation import parameter_vector

# quadrature over the unit disk: Gauss-Legendre in r (weight r) x uniform in angle
_NR, _NA = 8, 24
_gx, _gw = np.polynomial.legendre.leggauss(_NR)
_r = 0.5 * (_gx + 1.0)
_wr = 0.5 * _gw * _r
_a = 2 * np.pi * np.arange(_NA) / _NA
RR, AA = np.meshgrid(_r, _a, indexing="ij")
WW = np.outer(_wr, np.full(_NA, 2 * np.pi / _NA))


def _fields(y, dy, R, c=None, shape=True):
    """Positions and velocities of the quadrature points and their area weights.

    Parameters
    ----------
    y, dy : numpy.ndarray
        Integrator state and its rates.
    R : float
        Disk radius.
    c : float, optional
        Thickness: integrate over it too (two Gauss points in Z, exact for the Z^2 of the rotary
        inertia); default the midsurface alone (the thin-disk model).
    shape : bool
        ``False`` drops the bending shape from the placement (a model mistake, for a twin).
    """
    x1, y1, phi, th, psi, w1 = y[:6]
    phid, thd, psid, w1d = y[6:10]
    A = rotation_matrix(phi, th, psi)
    # dA/dt by the product rule on A = Rz(phi) Rx(theta) Rz(psi)
    def rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1.0]])

    def drz(a):
        return np.array([[-math.sin(a), -math.cos(a), 0], [math.cos(a), -math.sin(a), 0], [0, 0, 0.0]])

    def rx(a):
        return np.array([[1.0, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])

    def drx(a):
        return np.array([[0.0, 0, 0], [0, -math.sin(a), -math.cos(a)], [0, math.cos(a), -math.sin(a)]])

    dA = (phid * drz(phi) @ rx(th) @ rz(psi) + thd * rz(phi) @ drx(th) @ rz(psi)
          + psid * rz(phi) @ rx(th) @ drz(psi))
    X = (R * RR * np.cos(AA)).ravel()
    Y = (R * RR * np.sin(AA)).ravel()
    w = (WW.ravel() * R**2)  # area weights
    if c is None:
        Z = 0 * X
    else:  # two layers at Z = +-c/(2 sqrt 3), half the weight each
        Z = np.concatenate([X * 0 - c / (2 * math.sqrt(3)), X * 0 + c / (2 * math.sqrt(3))])
        X, Y, w = np.tile(X, 2), np.tile(Y, 2), np.tile(w / 2, 2)
    f = (1 - (X**2 + Y**2) / R**2) * (1.0 if shape else 0.0)
    loc = np.vstack([X, Y, Z + w1 * f])
    r1 = np.array([x1, y1, R * math.sin(th)])
    r1d = np.array([dy[0], dy[1], R * math.cos(th) * thd])
    pos = r1[:, None] + A @ loc
    vel = r1d[:, None] + dA @ loc + A @ np.vstack([0 * X, 0 * Y, w1d * f])
    return pos, vel, w, A


def _momenta(y, p, c=None, shape=True):
    """Centre of mass, its velocity and the angular momentum about it, by quadrature at ``y`` with
    the kernel's rates (``c``, ``shape``: as :func:`_fields`)."""
    R = p[1]
    m = p[0]
    dy = np.empty_like(y)
    rhs(y, p, False, dy)
    pos, vel, w, A = _fields(y, dy, R, c, shape)
    area = math.pi * R**2
    G = (pos * w).sum(axis=1) / area
    vG = (vel * w).sum(axis=1) / area
    H = m / area * (np.cross((pos - G[:, None]).T, vel.T) * w[:, None]).sum(axis=0)
    return G, vG, H, dy, A


def _contact_point(y, R):
    """P = r1 + R (sin phi cos theta, -cos phi cos theta, -sin theta) (docs/model.md sec. 4)."""
    return np.array([y[0], y[1], R * math.sin(y[3])]) + R * np.array(
        [math.sin(y[2]) * math.cos(y[3]), -math.cos(y[2]) * math.cos(y[3]), -math.sin(y[3])])


def _tanh(cfg):
    """``cfg`` with the regularised moment law, the one the kernel ``rhs`` and these checks use."""
    return cfg.replace({"dissipation.sgn": "tanh"})


def _ddt(fun, y, dy, h=1e-6):
    return (fun(y + h * dy) - fun(y - h * dy)) / (2 * h)


@pytest.fixture(scope="module")
def states(pseudosteady, nonsteady):
    out = []
    for cfg in (_tanh(pseudosteady).replace({"run.t_end": 6.0}), _tanh(nonsteady).replace({"run.t_end": 6.0})):
        ds = eulerdisk.simulate(cfg).dataset
        names = ["x1", "y1", "phi", "theta", "psi", "w1", "phi_dot", "theta_dot", "psi_dot", "w1_dot",
                 "dissipated"]
        Y = np.column_stack([ds[n].values for n in names])
        for i in np.linspace(10, len(Y) - 1, 6).astype(int):
            out.append((cfg, Y[i].copy()))
    return out


def test_centre_of_mass_height_is_the_stored_gravity_energy(pseudosteady):
    """The quadrature's centre of mass (on which Newton's check below rests) against the package:
    m g z_G equals the gravity energy the run stores (its kernel's Vg), at 6 samples of a run;
    tolerance 1e-12 of m g R (round-off; measured 1e-16).  Must-fail twin: the centre without the
    bending shape (G = r1, the w1/2 a3 shift lost) is off by m g |w1| cos(theta)/2 ~ 0.04 J =
    1.1e-4 to 2e-4 of m g R."""
    cfg = _tanh(pseudosteady).replace({"run.t_end": 1.0})
    ds = eulerdisk.simulate(cfg).dataset
    p = parameter_vector(cfg)
    mg, R = cfg.mass * cfg.gravity.g, cfg.disk.radius
    names = ["x1", "y1", "phi", "theta", "psi", "w1", "phi_dot", "theta_dot", "psi_dot", "w1_dot", "dissipated"]
    Y = np.column_stack([ds[n].values for n in names])
    for i in np.linspace(10, len(Y) - 1, 6).astype(int):
        Vg = float(ds["gravity_energy"][i])
        assert mg * _momenta(Y[i], p)[0][2] == pytest.approx(Vg, abs=1e-12 * mg * R)
        assert abs(mg * _momenta(Y[i], p, shape=False)[0][2] - Vg) > 1e-5 * mg * R


def _force_and_newton(cfg, y, shape=True):
    """The package's contact force at ``y`` and ``m a_G - m g`` by quadrature, with the
    tolerance both tests use (1e-7 m g); ``shape=False``: the quadrature without the bending
    shape (a twin)."""
    p = parameter_vector(cfg)
    m, g = cfg.mass, cfg.gravity.g
    _, _, _, dy, _ = _momenta(y, p)
    aG = _ddt(lambda z: _momenta(z, p, shape=shape)[1], y, dy)
    F = np.empty(3)
    force_of(y, dy, p, F)
    return F, m * aG - m * np.array([0.0, 0.0, -g]), 1e-7 * m * g


def test_contact_force_is_newtons_law(states):
    for cfg, y in states:
        F, expected, tol = _force_and_newton(cfg, y)
        assert np.allclose(F, expected, rtol=0, atol=tol), (F, expected)


def _dissipative_moment(y, p):
    """M = -sum d_i sgn(omega . e_i) e_i with the package's sgn treatment (tanh, width eps)."""
    phi, th = y[2], y[3]
    phid, thd, psid = y[6], y[7], y[8]
    d1, d2, d3, eps = p[7], p[8], p[9], p[11]
    e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
    e2 = np.array([-math.sin(phi), math.cos(phi), 0.0])
    e3 = np.array([0.0, 0.0, 1.0])
    comps = (thd, -psid * math.sin(th), phid + psid * math.cos(th))
    return -sum(d * math.tanh(c / eps) * e for d, c, e in zip((d1, d2, d3), comps, (e1, e2, e3)))


def _euler_residual(cfg, y, p=None, c=None, moment=None):
    """``dH_G/dt - (rP - rG) x F - M`` at ``y`` by quadrature (``c``: over the thickness too;
    ``moment``: the dissipative moment, default eq. 11 with the config's d_i), and the tolerance
    (1e-7 m g R)."""
    p = parameter_vector(cfg) if p is None else p
    R = cfg.disk.radius
    G, _, _, dy, _ = _momenta(y, p, c)
    dH = _ddt(lambda z: _momenta(z, p, c)[2], y, dy)
    F = np.empty(3)
    force_of(y, dy, p, F)
    M = _dissipative_moment(y, p) if moment is None else moment(y, p)
    return dH - np.cross(_contact_point(y, R) - G, F) - M, 1e-7 * cfg.mass * cfg.gravity.g * R


def test_angular_momentum_balance(states):
    for cfg, y in states:
        res, tol = _euler_residual(cfg, y)
        assert np.max(np.abs(res)) <= tol, res


def test_newton_twin_coupling_term_dropped(states):
    """Must-fail twin of Newton's check: the quadrature without the bending shape, i.e. the
    coupling m r1' . (w1 a3)' of T and the w1/2 a3 shift of the centre of mass dropped, misses the
    package's force by m/2 |d^2 (w1 a3)/dt^2| (0.24 N to 800 N at the sampled states, 4e3 to 1e7
    times the 1e-7 m g = 6e-5 N tolerance): a model without that coupling would be caught."""
    for cfg, y in states:
        F, expected, tol = _force_and_newton(cfg, y, shape=False)
        assert np.max(np.abs(F - expected)) > 100 * tol


def _run_states(cfg, n=5, t_end=3.0):
    ds = eulerdisk.simulate(cfg.replace({"run.t_end": t_end})).dataset
    names = ["x1", "y1", "phi", "theta", "psi", "w1", "phi_dot", "theta_dot", "psi_dot", "w1_dot", "dissipated"]
    Y = np.column_stack([ds[n].values for n in names])
    return [Y[i].copy() for i in np.linspace(10, len(Y) - 1, n).astype(int)]


@pytest.fixture(scope="module")
def rotary_states(pseudosteady, nonsteady):
    """States of 3 s runs of both paper cases with model.rotary_inertia = true."""
    return [(cfg, y) for base in (pseudosteady, nonsteady)
            for cfg in [_tanh(base).replace({"model.rotary_inertia": True})] for y in _run_states(cfg)]


def test_newton_euler_with_rotary_inertia_over_the_thickness(rotary_states):
    """With model.rotary_inertia the package keeps the m c^2/24 |a3'|^2 term of T, the rotary
    inertia of the thickness: Newton's and Euler's laws hold with H_G integrated over the whole
    thickness (two Gauss points in Z, exact for the Z^2 moment), at the same tolerances."""
    for cfg, y in rotary_states:
        F, expected, tol = _force_and_newton(cfg, y)
        assert np.allclose(F, expected, rtol=0, atol=tol), (F, expected)
        res, tol = _euler_residual(cfg, y, c=cfg.disk.thickness)
        assert np.max(np.abs(res)) <= tol, res


def test_euler_twin_rotary_flag_mis_set(rotary_states, states):
    """Must-fail twins of the angular-momentum check (a mis-set rotary-inertia flag): the rotary
    run checked with the midsurface quadrature (the rotary term lost from H_G), and a thin-disk
    run checked over the thickness (a rotary term the model does not have), miss the balance by
    the rotary moment ~ (m c^2/12) |d/dt (omega - (omega . a3) a3)| ~ 1e-2 N m: measured 350 to
    1600 times the 1e-7 m g R = 3e-5 N m tolerance."""
    for cfg, y in rotary_states:
        res, tol = _euler_residual(cfg, y)
        assert np.max(np.abs(res)) > 100 * tol
    for cfg, y in states:
        res, tol = _euler_residual(cfg, y, c=cfg.disk.thickness)
        assert np.max(np.abs(res)) > 100 * tol


@pytest.fixture(scope="module")
def d3_states(pseudosteady, nonsteady):
    """States of 3 s runs of both paper cases with d3 = 3 N m (every preset has d3 = 0)."""
    return [(cfg, y) for base in (pseudosteady, nonsteady)
            for cfg in [_tanh(base).replace({"dissipation.d3": 3.0})] for y in _run_states(cfg)]


def test_newton_euler_with_d3(d3_states):
    """The moment about the vertical, -d3 sgn(omega . e3) e3, through Newton's and Euler's laws:
    the dissipative moment of eq. 11 with all three d_i balances dH_G/dt."""
    for cfg, y in d3_states:
        F, expected, tol = _force_and_newton(cfg, y)
        assert np.allclose(F, expected, rtol=0, atol=tol), (F, expected)
        res, tol = _euler_residual(cfg, y)
        assert np.max(np.abs(res)) <= tol, res


def test_euler_twin_d3_ignored(d3_states):
    """Must-fail twin ("d3 ignored"): the d3 runs checked with a moment that omits d3 miss the
    balance by d3 = 3 N m, 1e5 times the tolerance (the passing checks: <= 6e-3 of it)."""
    def without_d3(y, p):
        q = p.copy()
        q[9] = 0.0
        return _dissipative_moment(y, q)

    for cfg, y in d3_states:
        res, tol = _euler_residual(cfg, y, moment=without_d3)
        assert np.max(np.abs(res)) > 1e4 * tol


def _model_moment(y, p, cfg):
    """The extra moment of the run-time dissipation model, written from docs/dissipation.md."""
    phi, th = y[2], y[3]
    phid, thd, psid = y[6], y[7], y[8]
    eps = p[11]
    e = [np.array([math.cos(phi), math.sin(phi), 0.0]), np.array([-math.sin(phi), math.cos(phi), 0.0]),
         np.array([0.0, 0.0, 1.0])]
    comps = (thd, -psid * math.sin(th), phid + psid * math.cos(th))
    d = cfg.dissipation
    if d.model == "air":
        c = 2 * math.pi * d.air_viscosity * cfg.disk.radius**2 / math.sin(th) ** 3
        if d.air_boundary_layer:
            c *= math.sqrt(1 + (cfg.disk.radius * math.sin(th) / math.sqrt(d.air_kinematic_viscosity / abs(phid))) ** 2)
        return -c * comps[1] * e[1], None
    mus = (d.rolling_mu1, d.rolling_mu2, d.rolling_mu3)
    return None, -sum(mu * math.tanh(cm / eps) * ei for mu, cm, ei in zip(mus, comps, e))


@pytest.mark.parametrize("changes", [
    {"dissipation.model": "rolling_resistance", "dissipation.d1": 0.0, "dissipation.d2": 0.0,
     "dissipation.rolling_mu1": 0.05, "dissipation.rolling_mu2": 0.005, "dissipation.rolling_mu3": 0.002},
    {"dissipation.model": "air", "dissipation.air_viscosity": 1e-3},
    {"dissipation.model": "air", "dissipation.air_viscosity": 1e-4, "dissipation.air_boundary_layer": True},
])
def test_angular_momentum_balance_with_the_dissipation_models(pseudosteady, changes):
    """dH_G/dt = (rP - rG) x F + M for the pluggable laws: M = M_const + M_air, or
    M_const + N * (unit rolling moment) with N the normal force of the same state."""
    cfg = _tanh(pseudosteady).replace(changes).replace({"run.t_end": 3.0})
    ds = eulerdisk.simulate(cfg).dataset
    names = ["x1", "y1", "phi", "theta", "psi", "w1", "phi_dot", "theta_dot", "psi_dot", "w1_dot", "dissipated"]
    Y = np.column_stack([ds[n].values for n in names])
    p = parameter_vector(cfg)
    R = cfg.disk.radius
    for i in np.linspace(10, len(Y) - 1, 5).astype(int):
        y = Y[i].copy()
        G, _, _, dy, _ = _momenta(y, p)
        dH = _ddt(lambda z: _momenta(z, p)[2], y, dy)
        F = np.empty(3)
        force_of(y, dy, p, F)
        rP = _contact_point(y, R)
        m_air, m_unit_rolling = _model_moment(y, p, cfg)
        M = _dissipative_moment(y, p) + (m_air if m_air is not None else F[2] * m_unit_rolling)
        torque = np.cross(rP - G, F) + M
        scale = cfg.mass * cfg.gravity.g * R
        assert np.allclose(dH, torque, rtol=0, atol=1e-7 * scale), (dH, torque)
        # the model's moment is not negligible at this tolerance
        assert np.max(np.abs(M - _dissipative_moment(y, p))) > 1e-4 * scale
