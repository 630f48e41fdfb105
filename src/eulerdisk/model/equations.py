"""Equations of motion with the contact force as Lagrange multipliers (docs/model.md sec. 6).

Route: Lagrange's equations for the 7 coordinates with the three constraints
(paper eqs. 13-19), then elimination of the constrained rates (the Routh-Voss / Kane
reduction) onto the independent speeds ``u = (phi', theta', psi', w1')``:

    q' = B(q) u,     B^T M B u' = B^T (Q_diss - h - M B' u),

and the multipliers ``lambda = (M q'' + h - Q_diss)[x1, y1, z1]`` (the x1, y1, z1 rows,
whose constraint Jacobian is the identity).  ``B`` is obtained by *solving* the no-slip
and contact constraints for ``x1', y1', z1'``.

All symbols are plain (no functions of time) in what this module returns, so that the
code generator can print them.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from eulerdisk.model.energies import (
    dissipative_forces,
    elastic_potential,
    gravity_potential,
    kinetic_energy,
    unit_moment_forces,
)
from eulerdisk.model.kinematics import (
    Symbols,
    contact_point_offset,
    contact_point_velocity,
    holonomic_constraint,
    make_symbols,
)

#: the discontinuous sign of the dissipative moment; its numerical treatment lives in
#: the kernels (see ``eulerdisk.core``)
sgn = sp.Function("sgn")

COORDS = ("x1", "y1", "z1", "phi", "theta", "psi", "w1")
STATE = ("x1", "y1", "phi", "theta", "psi", "w1", "phi_dot", "theta_dot", "psi_dot", "w1_dot")
#: the unreduced state of the sliding and flight equations: all seven coordinates and rates
FREE_STATE = COORDS + tuple(n + "_dot" for n in COORDS)
PARAMS = ("m", "R", "c", "g", "E", "nu", "rho", "d1", "d2", "d3", "beta", "eps", "rotary")


@dataclass(frozen=True)
class Equations:
    """The derived model in plain symbols.

    Attributes
    ----------
    q, qd, u, ud : coordinate, rate, independent-speed and acceleration symbols
    B : 7x4 matrix, ``q' = B u``
    T, Vg, Ve : energies (functions of q, qd)
    Q : 7 dissipative generalised forces
    Mr, fr : reduced mass matrix (4x4) and forcing (4)
    G : 4x4 reduced generalised forces ``B^T Q`` of the unit moments of
        ``energies.unit_moment_forces`` (column j = moment j)
    lam : 3 multipliers (contact force on the disk), functions of q, u and ud
    constraint_velocity : 3 components of the velocity of the material point at P
    contact_offset : ``rP - r1``
    holonomic : the holonomic constraint residual
    params : parameter symbols in the order ``PARAMS``
    M, h : the *unreduced* system of all seven coordinates, ``M q'' + h = Q + C^T lambda``
        (mass matrix 7x7 and the velocity, gravity and elastic terms), in the coordinates
        and rates of ``q, qd`` with ``z1, z1'`` free: the sliding and flight states (docs/contact.md)
    Qm : 7 generalised forces of the dissipative moment alone (eq. 11, no structural damping)
    Qunit : 7x4 generalised forces of the unit moments, unreduced
    C : 3x7 contact Jacobian, ``vP = C q'`` (velocity of the material point at P)
    Cdot_qd : ``(d C / dt) q'``, so that the acceleration of the material point at P is
        ``C q'' + Cdot_qd``
    gap : height of the lowest rim point above the table (``z1 - R sin(theta)``: the rim is
        undeformed by the paraboloid mode, so its lowest point is the rigid rim's)
    """

    q: tuple
    qd: tuple
    u: tuple
    ud: tuple
    B: sp.Matrix
    T: sp.Expr
    Vg: sp.Expr
    Ve: sp.Expr
    Q: tuple
    Mr: sp.Matrix
    fr: sp.Matrix
    G: sp.Matrix
    lam: sp.Matrix
    constraint_velocity: sp.Matrix
    contact_offset: sp.Matrix
    holonomic: sp.Expr
    params: tuple
    M: sp.Matrix
    h: sp.Matrix
    Qm: tuple
    Qunit: sp.Matrix
    C: sp.Matrix
    Cdot_qd: sp.Matrix
    gap: sp.Expr


def _plain(s: Symbols):
    q = sp.symbols(" ".join(COORDS), real=True)
    qd = sp.symbols(" ".join(n + "_dot" for n in COORDS), real=True)
    qdd = sp.symbols(" ".join(n + "_ddot" for n in COORDS), real=True)
    sub = {}
    for f, b, cc in zip(s.q, qd, qdd):
        sub[f.diff(s.t, 2)] = cc
        sub[f.diff(s.t)] = b
    for f, a in zip(s.q, q):
        sub[f] = a
    return q, qd, qdd, sub


def _to_plain(expr, sub):
    # substitute highest derivatives first
    return sp.sympify(expr).subs(sub)


def derive() -> Equations:
    """Derive the equations of motion (docs/model.md sec. 6) from the energies and constraints."""
    s = make_symbols()
    q, qd, qdd, sub = _plain(s)
    P = s.params

    T = _to_plain(kinetic_energy(s), sub)
    Vg = _to_plain(gravity_potential(s), sub)
    Ve = _to_plain(elastic_potential(s), sub)
    Q = [_to_plain(e, sub) for e in dissipative_forces(s, sgn)]
    Qunit = sp.Matrix([[_to_plain(e, sub) for e in row] for row in unit_moment_forces(s, sgn)])
    vP = _to_plain(contact_point_velocity(s), sub)
    off = _to_plain(contact_point_offset(s), sub)
    hol = _to_plain(holonomic_constraint(s), sub)

    V = Vg + Ve
    n = 7
    # mass matrix and velocity/gravity terms: d/dt dT/dq' - dT/dq + dV/dq = M q'' + h
    dTdqd = [sp.diff(T, v) for v in qd]
    M = sp.Matrix(n, n, lambda i, j: sp.diff(dTdqd[i], qd[j]))
    h = sp.Matrix(
        [
            sum(sp.diff(dTdqd[i], q[j]) * qd[j] for j in range(n)) - sp.diff(T, q[i]) + sp.diff(V, q[i])
            for i in range(n)
        ]
    )

    # constraint Jacobian C (vP = C q'); the contact generalised forces are C^T lambda
    C = sp.Matrix(3, n, lambda i, j: sp.diff(vP[i], qd[j]))
    assert sp.simplify(C * sp.Matrix(qd) - vP) == sp.zeros(3, 1)
    assert C[:, :3] == sp.eye(3)

    # independent speeds and the elimination q' = B u, obtained by solving vP = 0
    u = (qd[3], qd[4], qd[5], qd[6])
    ud = (qdd[3], qdd[4], qdd[5], qdd[6])
    sol = sp.solve(list(vP), [qd[0], qd[1], qd[2]], dict=True)[0]
    qd_of_u = [sp.expand(sol[qd[k]]) if k < 3 else qd[k] for k in range(n)]
    B = sp.Matrix(n, 4, lambda i, j: sp.diff(qd_of_u[i], u[j]))
    assert sp.simplify(C * B) == sp.zeros(3, 4)
    # B' u  (time derivative of B along the motion)
    Bdot_u = sp.Matrix(
        [sum(sp.diff(qd_of_u[i], q[j]) * qd_of_u[j] for j in range(n)) for i in range(n)]
    )
    on_constraint = {qd[k]: qd_of_u[k] for k in range(3)}
    on_constraint_pos = {q[2]: P["R"] * sp.sin(q[4])}

    def reduce(e):
        return sp.sympify(e).subs(on_constraint).subs(on_constraint_pos)

    Mc = M.applyfunc(reduce)
    hc = h.applyfunc(reduce)
    Qc = sp.Matrix([reduce(e) for e in Q])
    Bc = B.applyfunc(reduce)
    Bdc = Bdot_u.applyfunc(reduce)

    Mr = (Bc.T * Mc * Bc).applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
    fr = (Bc.T * (Qc - hc - Mc * Bdc)).applyfunc(sp.expand)

    Gr = (Bc.T * Qunit.applyfunc(reduce)).applyfunc(sp.expand)

    qdd_of_ud = Bc * sp.Matrix(ud) + Bdc
    lam = (Mc * qdd_of_ud + hc - Qc)[:3, 0]

    params = tuple(P[k] for k in PARAMS)
    # the unreduced system (sliding, flight): all seven rates independent
    beta_term = [sp.Integer(0)] * 6 + [-P["beta"] * qd[6]]
    Qm = tuple(sp.expand(Q[k] - beta_term[k]) for k in range(n))
    Cdot_qd = sp.Matrix([
        sp.expand(sum(sp.diff(C[i, k], q[j]) * qd[j] * qd[k] for j in range(n) for k in range(n)))
        for i in range(3)
    ])
    return Equations(
        q=q,
        qd=qd,
        u=u,
        ud=ud,
        B=Bc,
        T=T,
        Vg=Vg,
        Ve=Ve,
        Q=tuple(Q),
        Mr=Mr,
        fr=fr,
        G=Gr,
        lam=lam,
        constraint_velocity=vP,
        contact_offset=off,
        holonomic=hol,
        params=params,
        M=M,
        h=h.applyfunc(sp.expand),
        Qm=Qm,
        Qunit=Qunit,
        C=C,
        Cdot_qd=Cdot_qd,
        gap=hol,
    )
