"""The symbolic model against docs/model.md's closed forms (sections 3-5)."""

import pytest

sp = pytest.importorskip("sympy")

from eulerdisk.model import energies as en  # noqa: E402
from eulerdisk.model import kinematics as kin  # noqa: E402


@pytest.fixture(scope="module")
def s():
    return kin.make_symbols()


def _d(s, e):
    return e.diff(s.t)


def test_kinetic_energy_integrated_equals_closed_form(s):
    """T integrated over the disk (eq. 5) equals docs/model.md's closed form; the Z^2 moment is
    exactly m c^2/24 |a3'|^2."""
    T = en.kinetic_energy(s)
    closed = en.kinetic_energy_closed_form(s)
    rot = s.params["rotary"]
    assert sp.simplify(T.subs(rot, 0) - closed) == 0
    a3 = kin.rotation(*s.q[3:6])[:, 2]
    a3d = a3.diff(s.t)
    extra = s.params["m"] * s.params["c"] ** 2 / 24 * a3d.dot(a3d)
    assert sp.simplify(T.subs(rot, 1) - closed - extra) == 0


def test_potentials(s):
    x1, y1, z1, phi, theta, psi, w1 = s.q
    p = s.params
    assert sp.simplify(en.gravity_potential(s) - p["m"] * p["g"] / 2 * (w1 * sp.cos(theta) + 2 * z1)) == 0
    Ve = en.elastic_potential(s).subs(p["m"], p["rho"] * sp.pi * p["R"] ** 2 * p["c"])
    closed = en.elastic_potential_closed_form(s).subs(p["m"], p["rho"] * sp.pi * p["R"] ** 2 * p["c"])
    assert sp.simplify(Ve - closed) == 0


def test_constraints_match_model_md(s):
    x1, y1, z1, phi, theta, psi, w1 = s.q
    R = s.params["R"]
    d = lambda e: _d(s, e)  # noqa: E731
    vP = kin.contact_point_velocity(s)
    expected = [
        d(x1) + R * (d(phi) * sp.cos(phi) * sp.cos(theta) + d(psi) * sp.cos(phi)
                     - d(theta) * sp.sin(phi) * sp.sin(theta)),
        d(y1) + R * (d(phi) * sp.sin(phi) * sp.cos(theta) + d(psi) * sp.sin(phi)
                     + d(theta) * sp.cos(phi) * sp.sin(theta)),
        d(z1) - R * d(theta) * sp.cos(theta),
    ]
    for a, b in zip(vP, expected):
        assert sp.simplify(a - b) == 0
    off = kin.contact_point_offset(s)
    for a, b in zip(off, [R * sp.sin(phi) * sp.cos(theta), -R * sp.cos(phi) * sp.cos(theta), -R * sp.sin(theta)]):
        assert sp.simplify(a - b) == 0


def test_lowest_rim_point_is_at_minus_psi(s):
    """dz/dgamma = 0 at gamma = -psi and d2z/dgamma2 > 0 (a minimum) for 0 < theta < 90 deg."""
    x1, y1, z1, phi, theta, psi, w1 = s.q
    R = s.params["R"]
    g = sp.Symbol("gamma")
    A = kin.rotation(phi, theta, psi)
    z = z1 + (A * sp.Matrix([R * sp.sin(g), -R * sp.cos(g), 0]))[2]
    assert sp.simplify(z.diff(g).subs(g, -psi)) == 0
    assert sp.simplify(z.diff(g, 2).subs(g, -psi) - R * sp.sin(theta)) == 0


def test_angular_velocity_and_dissipative_forces(s):
    x1, y1, z1, phi, theta, psi, w1 = s.q
    d = lambda e: _d(s, e)  # noqa: E731
    om = kin.angular_velocity_components(s)
    assert sp.simplify(om[0] - d(theta)) == 0
    assert sp.simplify(om[1] + d(psi) * sp.sin(theta)) == 0
    assert sp.simplify(om[2] - d(phi) - d(psi) * sp.cos(theta)) == 0
    # an odd sign function stands in for sgn: docs/model.md's forms use sgn(psi' sin theta)
    sgn = sp.sign
    Q = en.dissipative_forces(s, sgn)
    p = s.params
    s3 = sgn(d(phi) + d(psi) * sp.cos(theta))
    assert Q[:3] == [0, 0, 0]
    assert sp.simplify(Q[3] + p["d3"] * s3) == 0
    assert sp.simplify(Q[4] + p["d1"] * sgn(d(theta))) == 0
    expected = -p["d2"] * sp.sin(theta) * sgn(d(psi) * sp.sin(theta)) - p["d3"] * sp.cos(theta) * s3
    # sympy does not always pull the sign out of sign(-x): compare at random points
    import random

    rng = random.Random(1)
    for _ in range(20):
        rates = {d(qi): rng.uniform(-3, 3) for qi in s.q}
        coords = {qi: rng.uniform(0.1, 1.4) for qi in s.q}
        consts = {p["d2"]: 1.7, p["d3"]: 0.6}
        a = float(Q[5].subs(rates).subs(coords).subs(consts))
        b = float(expected.subs(rates).subs(coords).subs(consts))
        assert abs(a - b) < 1e-12
    assert sp.simplify(Q[6] + p["beta"] * d(w1)) == 0
