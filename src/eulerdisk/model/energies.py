"""Energies and generalised forces (docs/model.md secs. 3 and 5; paper eqs. 5-7, 11-19).

The kinetic energy is *integrated* over the reference disk from the placement of eq. 3,
not typed in: the velocity of a material point is a linear combination of the fields
``1, X, Y, Z, f(X, Y)`` and the integral of ``|v|^2`` reduces to the disk moments of
their products, which sympy integrates in polar coordinates.
"""

from __future__ import annotations

import sympy as sp

from eulerdisk.model.kinematics import Symbols, angular_velocity_components, rotation


def _disk_moment(expr: sp.Expr, X: sp.Symbol, Y: sp.Symbol, Z: sp.Symbol, R, c) -> sp.Expr:
    """Integral of ``expr(X, Y, Z)`` over the disk ``X^2 + Y^2 <= R^2``, ``|Z| <= c/2``."""
    r, a = sp.symbols("r alpha", nonnegative=True)
    e = expr.subs({X: r * sp.cos(a), Y: r * sp.sin(a)})
    e = sp.integrate(sp.expand(e), (Z, -c / 2, c / 2))
    e = sp.integrate(sp.expand(e * r), (a, 0, 2 * sp.pi))
    return sp.simplify(sp.integrate(sp.expand(e), (r, 0, R)))


def kinetic_energy(s: Symbols) -> sp.Expr:
    """``T = rho/2 * integral |dx/dt|^2 dV`` (paper eq. 5, docs/model.md sec. 3).

    The ``Z^2`` moment (rotary inertia of the thickness, order ``c^2``) is multiplied by
    the flag ``rotary``: 0 is the paper's thin-disk model, 1 keeps it.
    """
    x1, y1, z1, phi, theta, psi, w1 = s.q
    p = s.params
    R, c, rho, m = p["R"], p["c"], p["rho"], p["m"]
    X, Y, Z = sp.symbols("X Y Z", real=True)
    A = rotation(phi, theta, psi)
    Ad = A.diff(s.t)
    f = 1 - (X**2 + Y**2) / R**2
    a3 = A[:, 2]
    # v = r1' + X a1' + Y a2' + Z a3' + f (w1 a3)'
    fields = [sp.Integer(1), X, Y, Z, f]
    vecs = [
        sp.Matrix([x1, y1, z1]).diff(s.t),
        Ad[:, 0],
        Ad[:, 1],
        Ad[:, 2],
        (w1 * a3).diff(s.t),
    ]
    T = sp.Integer(0)
    for i, fi in enumerate(fields):
        for j, fj in enumerate(fields):
            if j < i:
                continue
            mom = _disk_moment(fi * fj, X, Y, Z, R, c)
            if mom == 0:
                continue
            if i == 3 and j == 3:
                mom = mom * p["rotary"]
            k = 1 if i == j else 2
            T += k * mom * sp.simplify(sp.expand(vecs[i].dot(vecs[j])))
    T = rho / 2 * T
    # express through the mass m = rho pi R^2 c
    T = sp.expand(T).subs(rho, m / (sp.pi * R**2 * c))
    return sp.expand(sp.simplify(T))


def kinetic_energy_closed_form(s: Symbols) -> sp.Expr:
    """docs/model.md sec. 3's closed form of T (thin disk), typed from docs/model.md for the test
    that checks the integration above against it."""
    x1, y1, z1, phi, theta, psi, w1 = s.q
    p = s.params
    m, R = p["m"], p["R"]
    d = lambda e: e.diff(s.t)  # noqa: E731
    A = rotation(phi, theta, psi)
    a3 = A[:, 2]
    r1d = sp.Matrix([d(x1), d(y1), d(z1)])
    return (
        m / 2 * r1d.dot(r1d)
        + m / 2 * ((R**2 / 4 + w1**2 / 3) * (d(theta) ** 2 + d(phi) ** 2 * sp.sin(theta) ** 2)
                   + R**2 / 2 * (d(psi) + d(phi) * sp.cos(theta)) ** 2)
        + m / 6 * d(w1) ** 2
        + m / 2 * r1d.dot((w1 * a3).diff(s.t))
    )


def gravity_potential(s: Symbols) -> sp.Expr:
    """``Vg = integral rho g z dV`` (paper eq. 6)."""
    x1, y1, z1, phi, theta, psi, w1 = s.q
    p = s.params
    R, c, m = p["R"], p["c"], p["m"]
    X, Y, Z = sp.symbols("X Y Z", real=True)
    A = rotation(phi, theta, psi)
    f = 1 - (X**2 + Y**2) / R**2
    z = z1 + (A * sp.Matrix([X, Y, Z + w1 * f]))[2]
    integral = _disk_moment(sp.expand(z), X, Y, Z, R, c)
    return sp.simplify(m * p["g"] * integral / (sp.pi * R**2 * c))


def elastic_potential(s: Symbols) -> sp.Expr:
    """Kirchhoff bending energy ``Ve`` of ``w = w1 f`` (paper eq. 7)."""
    w1 = s.q[6]
    p = s.params
    R, c, E, nu, m = p["R"], p["c"], p["E"], p["nu"], p["m"]
    X, Y, Z = sp.symbols("X Y Z", real=True)
    w = w1 * (1 - (X**2 + Y**2) / R**2)
    D = E * c**3 / (12 * (1 - nu**2))
    wxx, wyy, wxy = w.diff(X, 2), w.diff(Y, 2), w.diff(X, Y)
    dens = D / 2 * ((wxx + wyy) ** 2 - 2 * (1 - nu) * (wxx * wyy - wxy**2))
    # integrate over the midsurface: divide the volume moment by c
    area_integral = _disk_moment(sp.expand(dens), X, Y, Z, R, c) / c
    return sp.simplify(area_integral.subs(p["rho"], m / (sp.pi * R**2 * c)))


def elastic_potential_closed_form(s: Symbols) -> sp.Expr:
    """docs/model.md's ``Ve = m E c^2 w1^2 / (3 rho (1 - nu) R^4)``."""
    p = s.params
    return p["m"] * p["E"] * p["c"] ** 2 * s.q[6] ** 2 / (3 * p["rho"] * (1 - p["nu"]) * p["R"] ** 4)


def dissipative_forces(s: Symbols, sgn) -> list[sp.Expr]:
    """Generalised forces of the dissipative moment and structural damping (eq. 11, sec. 5).

    ``M = -sum_i d_i sgn(omega . e_i) e_i`` and ``Q_k = M . d omega / d q_k'``; ``sgn`` is a
    sympy function supplied by the caller (the kernels implement its treatment).
    ``Q_w1 = -beta w1'``.
    """
    p = s.params
    qd = [qi.diff(s.t) for qi in s.q]
    om = angular_velocity_components(s)
    d = (p["d1"], p["d2"], p["d3"])
    Q = []
    for k in range(7):
        Qk = sp.Integer(0)
        for i in range(3):
            Qk += -d[i] * sgn(om[i]) * sp.diff(om[i], qd[k])
        Q.append(sp.simplify(Qk))
    Q[6] += -p["beta"] * qd[6]
    return Q


def unit_moment_forces(s: Symbols, sgn) -> list[list[sp.Expr]]:
    """Generalised forces ``Q_k = M . d omega / d q_k'`` of four unit dissipative moments,
    the building blocks of the pluggable dissipation models (docs: dissipation models):

    0-2. ``M = -sgn(omega . e_i) e_i`` (i = 1, 2, 3): a Coulomb-like moment of unit size,
         scaled at run time by a constant (``constant_moment``, eq. 11) or by ``mu_i N``
         (``rolling_resistance``);
    3.   ``M = -(omega . e_2) e_2``: a viscous moment about ``e_2`` (the horizontal axis
         normal to the line of nodes, about which the disk rolls), scaled at run time by the
         air-layer coefficient (``air``).

    Returns ``Q[k][j]`` for coordinate k and moment j.
    """
    qd = [qi.diff(s.t) for qi in s.q]
    om = angular_velocity_components(s)
    out = []
    for k in range(7):
        row = [sp.simplify(-sgn(om[i]) * sp.diff(om[i], qd[k])) for i in range(3)]
        row.append(sp.simplify(-om[1] * sp.diff(om[1], qd[k])))
        out.append(row)
    return out
