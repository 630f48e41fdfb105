"""Steady rolling of the rigid disk (docs/model.md sec. 8): the closed form is an exact solution."""

import math

import numpy as np
import pytest
from conftest import NO_DISSIPATION

import eulerdisk
from eulerdisk.core.integrate import rhs
from eulerdisk.simulation import initial_state, parameter_vector


def _fit_circle(x, y):
    """Least-squares circle (Kasa): centre and radius."""
    A = np.column_stack([x, y, np.ones_like(x)])
    b = x**2 + y**2
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    xc, yc = c[0] / 2, c[1] / 2
    return xc, yc, math.sqrt(c[2] + xc**2 + yc**2)


@pytest.mark.parametrize("b", [0.0, 0.3, -0.03])
@pytest.mark.parametrize("theta0_deg", [20.0, 60.0])
def test_rigid_steady_motion_is_steady(pseudosteady, b, theta0_deg):
    cfg = pseudosteady.replace(NO_DISSIPATION).replace(
        {"model.rigid": True, "initial.b": b, "initial.theta0_deg": theta0_deg, "run.t_end": 5.0})
    R, g = cfg.disk.radius, cfg.gravity.g
    th = math.radians(theta0_deg)
    phid = math.sqrt(g / math.tan(th) / (R * math.cos(th) / 4 + 1.5 * b))
    psid = -phid * (math.cos(th) + b / R)
    ds = eulerdisk.simulate(cfg).dataset
    # theta, phi', psi' stay at the closed form (rtol 1e-10 over 5 s: 1e-9 relative margin)
    assert np.max(np.abs(ds["theta"].values - th)) < 1e-9
    assert np.max(np.abs(ds["phi_dot"].values - phid)) < 1e-9 * phid
    assert np.max(np.abs(ds["psi_dot"].values - psid)) < 1e-9 * phid
    assert np.max(np.abs(ds["theta_dot"].values)) < 1e-9
    # the centre moves on a circle of radius |b|, P on a concentric circle of radius |R cos(theta) + b|
    xc, yc, rc = _fit_circle(ds["x1"].values, ds["y1"].values) if b else (ds["x1"][0], ds["y1"][0], 0.0)
    assert rc == pytest.approx(abs(b), abs=1e-9)
    xp, yp, rp = _fit_circle(ds["contact_x"].values, ds["contact_y"].values)
    assert rp == pytest.approx(abs(R * math.cos(th) + b), abs=1e-9)
    assert math.hypot(float(xp - xc), float(yp - yc)) < 1e-8
    # the normal force carries the weight, the friction the centripetal force m b phi'^2
    m = cfg.mass
    assert np.allclose(ds["normal_force"].values, m * g, rtol=1e-9)
    assert np.allclose(ds["friction_force"].values, m * abs(b) * phid**2, rtol=1e-8, atol=1e-9 * m * g)


def test_steady_condition_is_sharp(pseudosteady):
    """theta'' = 0 only at the closed-form phi': 1% off gives a clearly nonzero theta''."""
    cfg = pseudosteady.replace(NO_DISSIPATION).replace({"model.rigid": True})
    p = parameter_vector(cfg)
    y = initial_state(cfg)
    dy = np.empty_like(y)
    rhs(y, p, True, dy)
    assert abs(dy[7]) < 1e-12
    y2 = y.copy()
    y2[6] *= 1.01
    y2[8] *= 1.01
    rhs(y2, p, True, dy)
    assert abs(dy[7]) > 1e-2
