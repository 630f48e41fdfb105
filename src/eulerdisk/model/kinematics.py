"""Kinematics of the deformable disk (docs/model.md secs. 1, 2 and 4; paper eqs. 1-4, 8-10).

Symbolic (sympy) only: this module is used to *derive* the numeric kernels and is never
imported by a simulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


def rot_z(a: sp.Expr) -> sp.Matrix:
    """Rotation about z by ``a`` (docs/model.md sec. 1)."""
    return sp.Matrix([[sp.cos(a), -sp.sin(a), 0], [sp.sin(a), sp.cos(a), 0], [0, 0, 1]])


def rot_x(a: sp.Expr) -> sp.Matrix:
    """Rotation about x by ``a`` (docs/model.md sec. 1)."""
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), -sp.sin(a)], [0, sp.sin(a), sp.cos(a)]])


@dataclass(frozen=True)
class Symbols:
    """The symbols of the model: time, coordinates, their rates and the parameters."""

    t: sp.Symbol
    q: tuple  # x1, y1, z1, phi, theta, psi, w1 as functions of t
    params: dict


def make_symbols() -> Symbols:
    """Create the time symbol, the 7 generalised coordinates and the parameters."""
    t = sp.Symbol("t", real=True)
    names = ("x1", "y1", "z1", "phi", "theta", "psi", "w1")
    q = tuple(sp.Function(n, real=True)(t) for n in names)
    params = {
        n: sp.Symbol(n, positive=True)
        for n in ("m", "R", "c", "g", "E", "nu", "rho", "d1", "d2", "d3", "beta", "eps")
    }
    # 1 to keep the rotary-inertia terms of order c^2 (docs/model.md sec. 3), 0 to drop them.
    params["rotary"] = sp.Symbol("rotary", nonnegative=True)
    return Symbols(t=t, q=q, params=params)


def rotation(phi: sp.Expr, theta: sp.Expr, psi: sp.Expr) -> sp.Matrix:
    """3-1-3 rotation ``A = Rz(phi) Rx(theta) Rz(psi)`` (paper eq. 4)."""
    return rot_z(phi) * rot_x(theta) * rot_z(psi)


def placement(s: Symbols, X: sp.Symbol, Y: sp.Symbol, Z: sp.Symbol) -> sp.Matrix:
    """Spatial position of material point (X, Y, Z): ``x = x1 + A (X, Y, Z + w1 f)`` (eq. 3).

    ``f = 1 - (X^2 + Y^2)/R^2`` is the paraboloid shape function (eq. 1).
    """
    x1, y1, z1, phi, theta, psi, w1 = s.q
    R = s.params["R"]
    f = 1 - (X**2 + Y**2) / R**2
    A = rotation(phi, theta, psi)
    return sp.Matrix([x1, y1, z1]) + A * sp.Matrix([X, Y, Z + w1 * f])


def contact_point_offset(s: Symbols) -> sp.Matrix:
    """``rP - r1`` for the lowest rim point, rim parameter ``gamma_P = -psi`` (docs/model.md sec. 4)."""
    _, _, _, phi, theta, psi, _ = s.q
    R = s.params["R"]
    gamma = -psi
    A = rotation(phi, theta, psi)
    return sp.simplify(A * sp.Matrix([R * sp.sin(gamma), -R * sp.cos(gamma), 0]))


def contact_point_velocity(s: Symbols) -> sp.Matrix:
    """Velocity of the *material* point instantaneously at P (the no-slip residual, eqs. 9-10).

    Computed as ``r1' + A' A^T (rP - r1)``: the rim is undeformed (f = 0 there), so the
    rim moves rigidly with the frame ``A``.
    """
    x1, y1, z1, phi, theta, psi, _ = s.q
    A = rotation(phi, theta, psi)
    Ad = A.diff(s.t)
    omega_tilde = sp.simplify(Ad * A.T)
    r1d = sp.Matrix([x1, y1, z1]).diff(s.t)
    return sp.simplify(r1d + omega_tilde * contact_point_offset(s))


def lowest_rim_height(s: Symbols) -> sp.Expr:
    """Height above the table of the lowest point of the rim: the gap of the unilateral contact.

    Derived, not typed: the rim point of parameter ``gamma`` is ``X = R sin(gamma),
    Y = -R cos(gamma), Z = 0``, where ``f = 0`` (the paraboloid leaves the rim undeformed), so
    its height is that of the rigid rim, ``z(gamma) = z1 - R sin(theta) cos(gamma + psi)``; its
    minimum over ``gamma`` (for ``0 < theta < pi``) is at ``gamma_P = -psi``: checked here by
    ``dz/dgamma = 0`` and ``d^2z/dgamma^2 = R sin(theta) > 0`` there.
    """
    _, _, _, phi, theta, psi, _ = s.q
    R = s.params["R"]
    gamma = sp.Symbol("gamma", real=True)
    X, Y, Z = sp.symbols("X Y Z", real=True)
    rim = placement(s, X, Y, Z).subs({X: R * sp.sin(gamma), Y: -R * sp.cos(gamma), Z: 0})
    z = sp.simplify(rim[2])
    at_p = {gamma: -psi}
    assert sp.simplify(z.diff(gamma).subs(at_p)) == 0
    assert sp.simplify(z.diff(gamma, 2).subs(at_p) - R * sp.sin(theta)) == 0
    return sp.simplify(z.subs(at_p))


def holonomic_constraint(s: Symbols) -> sp.Expr:
    """Height of P above the table: ``z1 - R sin(theta)`` (paper eq. 8): the gap of
    :func:`lowest_rim_height`, which must vanish in contact."""
    return lowest_rim_height(s)


def angular_velocity_components(s: Symbols) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``omega . e_i`` in the frame after the first Euler rotation (docs/model.md sec. 5).

    Derived from ``omega_tilde = A' A^T`` rather than typed, and projected on
    ``e_1 = (cos phi, sin phi, 0)``, ``e_2 = (-sin phi, cos phi, 0)``, ``e_3 = (0, 0, 1)``.
    """
    _, _, _, phi, theta, psi, _ = s.q
    A = rotation(phi, theta, psi)
    W = sp.simplify(A.diff(s.t) * A.T)
    omega = sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])
    e1 = sp.Matrix([sp.cos(phi), sp.sin(phi), 0])
    e2 = sp.Matrix([-sp.sin(phi), sp.cos(phi), 0])
    e3 = sp.Matrix([0, 0, 1])
    return tuple(sp.simplify(omega.dot(e)) for e in (e1, e2, e3))
