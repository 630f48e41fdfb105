"""Quadrature over the deformed disk, for the tests' independent routes (Newton-Euler, energies).

Written from docs/model.md secs. 1-3 alone, without ``eulerdisk.model``: the placement
``x = r1 + A (X, Y, Z + w1 f)``, ``f = 1 - (X^2 + Y^2)/R^2``, ``A = Rz(phi) Rx(theta) Rz(psi)``, and
its velocity ``v = r1' + A' (X, Y, Z + w1 f) + A (0, 0, w1' f)`` with ``A'`` by the product rule.
The rule is Gauss-Legendre in r (weight r dr), uniform in the angle and Gauss-Legendre in Z: exact
for the polynomial fields here (|v|^2 is of degree 4 in r, 2 in Z and has angular harmonics up to
2), so its error is round-off.
"""

from __future__ import annotations

import numpy as np

N_R, N_ANGLE, N_Z = 8, 24, 2
_gx, _gw = np.polynomial.legendre.leggauss(N_R)
_r = 0.5 * (_gx + 1.0)
_wr = 0.5 * _gw * _r
_a = 2 * np.pi * np.arange(N_ANGLE) / N_ANGLE
_RR, _AA = np.meshgrid(_r, _a, indexing="ij")
#: points (r/R, angle) of the unit disk and their area weights (sum pi)
UNIT_R = _RR.ravel()
UNIT_ANGLE = _AA.ravel()
UNIT_W = np.outer(_wr, np.full(N_ANGLE, 2 * np.pi / N_ANGLE)).ravel()
_zx, _zw = np.polynomial.legendre.leggauss(N_Z)


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _drz(a):
    c, s = np.cos(a), np.sin(a)
    z = np.zeros_like(a)
    return np.stack([np.stack([-s, -c, z], -1), np.stack([c, -s, z], -1), np.stack([z, z, z], -1)], -2)


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _drx(a):
    c, s = np.cos(a), np.sin(a)
    z = np.zeros_like(a)
    return np.stack([np.stack([z, z, z], -1), np.stack([z, -s, -c], -1), np.stack([z, c, -s], -1)], -2)


def rotation_and_rate(phi, theta, psi, phid, thd, psid):
    """``A`` and ``dA/dt`` (arrays ``(..., 3, 3)``) by the product rule on Rz(phi) Rx(theta) Rz(psi)."""
    Z1, X, Z2 = _rz(phi), _rx(theta), _rz(psi)
    A = Z1 @ X @ Z2
    dA = (phid[..., None, None] * _drz(phi) @ X @ Z2 + thd[..., None, None] * Z1 @ _drx(theta) @ Z2
          + psid[..., None, None] * Z1 @ X @ _drz(psi))
    return A, dA


def points(R, c, thickness=True):
    """Material points ``(X, Y, Z)`` (3, n) of the disk and their volume weights (sum pi R^2 c).

    ``thickness=False``: the midsurface (Z = 0) with the weights of the whole thickness, i.e. the
    thin-disk model of docs/model.md sec. 3 without the rotary inertia of the thickness."""
    X = R * UNIT_R * np.cos(UNIT_ANGLE)
    Y = R * UNIT_R * np.sin(UNIT_ANGLE)
    w = UNIT_W * R**2 * c
    if not thickness:
        return np.vstack([X, Y, 0 * X]), w
    Zs = 0.5 * c * _zx
    P = np.hstack([np.vstack([X, Y, np.full_like(X, z)]) for z in Zs])
    W = np.hstack([w * 0.5 * wz for wz in _zw])
    return P, W


def fields(state, R, c, thickness=True, shape=True):
    """Positions and velocities ``(..., 3, n)`` of the quadrature points, and their weights.

    ``state``: dict of arrays (any common shape) ``x1 y1 z1 phi theta psi w1`` and their rates
    ``x1_dot ... w1_dot``.  ``shape=False`` drops the bending shape from the placement (a mistake,
    for the must-fail twins)."""
    P, W = points(R, c, thickness)
    f = 1 - (P[0] ** 2 + P[1] ** 2) / R**2
    s = {k: np.asarray(v, dtype=float) for k, v in state.items()}
    A, dA = rotation_and_rate(s["phi"], s["theta"], s["psi"], s["phi_dot"], s["theta_dot"], s["psi_dot"])
    w1 = s["w1"][..., None] * (1.0 if shape else 0.0)
    w1d = s["w1_dot"][..., None] * (1.0 if shape else 0.0)
    loc = np.broadcast_to(P, w1.shape[:-1] + P.shape).copy()
    loc[..., 2, :] = P[2] + w1 * f
    r1 = np.stack([s["x1"], s["y1"], s["z1"]], -1)[..., :, None]
    r1d = np.stack([s["x1_dot"], s["y1_dot"], s["z1_dot"]], -1)[..., :, None]
    pos = r1 + A @ loc
    vel = r1d + dA @ loc + A[..., :, 2:3] * (w1d * f)[..., None, :]
    return pos, vel, W


def energies(state, cfg, thickness=True, shape=True):
    """``T = rho/2 sum w |v|^2``, ``Vg = rho g sum w z`` and the bending energy by quadrature.

    The bending energy is ``integral D/2 [(w_xx + w_yy)^2 - 2 (1 - nu)(w_xx w_yy - w_xy^2)] dA``
    with the second derivatives of the deflection ``w1 f`` taken by central differences at each
    point (exact for the quadratic f)."""
    d = cfg.disk
    R, c, rho = d.radius, d.thickness, d.density
    pos, vel, W = fields(state, R, c, thickness, shape)
    T = 0.5 * rho * np.einsum("...in,...in,n->...", vel, vel, W)
    Vg = rho * cfg.gravity.g * np.einsum("...n,n->...", pos[..., 2, :], W)
    # bending: second derivatives of w(X, Y) = w1 f(X, Y) by central differences (step h)
    X, Y, _ = points(R, c, thickness=False)[0]
    Wa = UNIT_W * R**2
    h = 0.5 * R  # any step is exact for a quadratic; a large one keeps round-off at 1e-16

    def w_of(x, y):
        return 1 - (x**2 + y**2) / R**2

    wxx = (w_of(X + h, Y) - 2 * w_of(X, Y) + w_of(X - h, Y)) / h**2
    wyy = (w_of(X, Y + h) - 2 * w_of(X, Y) + w_of(X, Y - h)) / h**2
    wxy = (w_of(X + h, Y + h) - w_of(X + h, Y - h) - w_of(X - h, Y + h) + w_of(X - h, Y - h)) / (4 * h**2)
    D = d.youngs_modulus * c**3 / (12 * (1 - d.poisson_ratio**2))
    density = D / 2 * ((wxx + wyy) ** 2 - 2 * (1 - d.poisson_ratio) * (wxx * wyy - wxy**2))
    w1 = np.asarray(state["w1"], dtype=float) * (1.0 if shape else 0.0)
    Ve = w1**2 * float(np.sum(density * Wa))
    return T, Vg, Ve


def dataset_state(ds, index=slice(None)):
    """The state arrays of a result Dataset (positions and rates), optionally at ``index``."""
    names = ("x1", "y1", "z1", "phi", "theta", "psi", "w1")
    return {k: ds[k].values[index] for k in (*names, *(n + "_dot" for n in names))}
