"""Linearised natural frequencies against the frequencies of simulated runs.

The bending mode starts out of equilibrium (w1 = 0, docs/model.md sec. 8), so a conservative
run rings at its natural frequency about the quasi-static deflection.  The frequency is
measured from the spectrum of w1 (Hann window, 16x zero padding, parabolic peak
interpolation: resolution ~0.02 Hz at 84 Hz, far below the 1% tolerance the issue sets).
"""

import math

import numpy as np
import pytest
from conftest import NO_DISSIPATION

import eulerdisk
from eulerdisk.analysis.linear import linear_modes, steady_state
from eulerdisk.simulation import bending_frequency_estimate


def _peak_frequency(t, x, f_lo, f_hi):
    dt = t[1] - t[0]
    x = (x - x.mean()) * np.hanning(x.size)
    n = 16 * x.size
    spec = np.abs(np.fft.rfft(x, n))
    f = np.fft.rfftfreq(n, dt)
    band = (f > f_lo) & (f < f_hi)
    i = np.flatnonzero(band)[np.argmax(spec[band])]
    a, b, c = np.log(spec[i - 1 : i + 2])
    shift = 0.5 * (a - c) / (a - 2 * b + c)
    return (f[i] + shift * (f[1] - f[0])) * 2 * math.pi


@pytest.mark.parametrize("E_factor", [1.0, 0.5])
def test_bending_frequency_matches_linearisation(pseudosteady, E_factor):
    cfg = pseudosteady.replace(NO_DISSIPATION).replace(
        {"run.t_end": 4.0, "run.output_dt": 2.5e-4, "disk.youngs_modulus": 193e9 * E_factor})
    modes = linear_modes(cfg)
    ds = eulerdisk.simulate(cfg).dataset
    w_sim = _peak_frequency(ds["t"].values, ds["w1"].values, 20.0, 400.0)
    assert w_sim == pytest.approx(modes.bending, rel=0.01)
    # and the linearisation agrees with the inertia-coupled estimate sqrt(K / m_eff)
    assert bending_frequency_estimate(cfg) == pytest.approx(modes.bending, rel=0.01)


def test_nutation_frequency_matches_linearisation(pseudosteady):
    """A rigid disk nudged off steady rolling nutates at the linearised frequency."""
    cfg = pseudosteady.replace(NO_DISSIPATION).replace({"model.rigid": True, "run.t_end": 20.0,
                                                        "run.output_dt": 1e-3})
    modes = linear_modes(cfg)
    # perturb phi' by 0.1%: small nutation about the steady state
    from eulerdisk.simulation import _run_compiled, initial_state, parameter_vector

    y0 = initial_state(cfg)
    y0[6] *= 1.001
    raw = _run_compiled(cfg, y0, parameter_vector(cfg), False)
    w_sim = _peak_frequency(raw.t, raw.y[:, 3], 0.2, 20.0)
    assert w_sim == pytest.approx(modes.nutation, rel=0.01)


@pytest.mark.parametrize("theta0", [20.0, 5.0, 60.0])
def test_steady_state_of_the_deformable_disk(pseudosteady, theta0):
    """The steady sag balances gravity against the bending stiffness, softened by the
    centrifugal load, derived by hand: with b = 0 the centre is at rest and the disk turns
    about its in-plane axis e_b (G - P = R e_b) at omega_b = phi' sin(theta) (omega . a3 = 0).
    The mode's generalised forces per unit w1 (shape f = 1 - r^2/R^2, disk averages
    <f> = 1/2, <f^2> = 1/3): gravity's normal component -rho g cos(theta) gives
    -m g cos(theta) <f> = -m g cos(theta)/2; the centrifugal load rho omega_b^2 (w1 f) a3 (a3 is
    normal to the axis e_b) gives m omega_b^2 <f^2> w1 = m phi'^2 sin^2(theta) w1 / 3; nothing
    moves in the disk's frame, so there is no Coriolis load.  Hence
        K w1 = -m g cos(theta)/2 + m phi'^2 sin^2(theta) w1 / 3,
        w1 = -m g cos(theta) / (2 (K - m phi'^2 sin^2(theta) / 3)),
    K = 2 pi E c^3 / (3 (1 - nu) R^2).  Tolerance 1e-12 (the steady state is solved to
    round-off; measured 1e-15).  Must-fail twins: the same with the stiffness doubled (a
    factor-2 error, 50% off) or without the centrifugal term (2.4e-4 off at 20 deg)."""
    cfg = pseudosteady.replace({"initial.theta0_deg": theta0, "run.theta_min_deg": 1e-3})
    st = steady_state(cfg)
    m, g, th = cfg.mass, cfg.gravity.g, math.radians(theta0)
    d = cfg.disk
    K = 2 * math.pi * d.youngs_modulus * d.thickness**3 / (3 * (1 - d.poisson_ratio) * d.radius**2)

    def sag(K, centrifugal=True):
        soft = m * st.phi_dot**2 * math.sin(th) ** 2 / 3 if centrifugal else 0.0
        return -m * g * math.cos(th) / (2 * (K - soft))

    assert st.w1 == pytest.approx(sag(K), rel=1e-12)
    assert st.w1 != pytest.approx(sag(2 * K), rel=1e-12)
    assert st.w1 != pytest.approx(sag(K, centrifugal=False), rel=1e-12)
    # the deformable steady spin stays within 0.1% of the rigid one (w1/R ~ 2.5e-4)
    assert st.phi_dot == pytest.approx(math.sqrt(4 * g / (d.radius * math.sin(th))), rel=1e-3)
