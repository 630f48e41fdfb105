"""Transitions between the contact states: slip, stick, lift-off and impact (docs/contact.md).

Plain numpy on top of the compiled kernels; called once per event by the driver
(``eulerdisk.simulation``), never inside a step.

- rolling -> sliding (``|F_t|`` reached ``mu N``): the slip starts in the direction opposite
  to the friction force rolling needed, ``s = -F_t / |F_t|``, so that the friction force is
  continuous when ``mu_kinetic = mu`` (the sliding equations keep that direction until
  ``|v_P|`` exceeds ``v_stick``, then follow ``v_P / |v_P|``);
- sliding -> rolling (``|v_P|`` fell to ``v_stick``): the velocities are projected on the
  rolling constraints and rolling is kept if its normal force is positive and its friction
  inside the cone ``|F_t| <= mu N``; otherwise the disk slides on, in the direction of the
  friction rolling would need (reversed), or flies if ``N <= 0``;
- contact -> flight (``N`` reached 0);
- flight -> contact (the gap closed): an impact (:func:`impact`), then the state the
  post-impact velocities allow (:func:`settle`).

Every transition's change of the total energy is returned, so that the energy balance of a
run accounts for it (impact losses, and the O(v_stick) jumps of the projections).
"""

from __future__ import annotations

import math

import numpy as np

from eulerdisk.core import layout as L
from eulerdisk.core import stick as ST
from eulerdisk.core._generated import contact_jacobian, free_energies, free_system
from eulerdisk.core.free import (
    I_COMPLIANCE,
    I_MOMENT,
    I_NORMAL,
    N_INFO,
    free_accelerations,
    rim_velocity,
    sliding_info,
    sliding_to_free,
)
from eulerdisk.core.integrate import force_of, rhs

#: a bounce whose contact point would leave the table more slowly than ``g * CHATTER_FLIGHT_S / 2``
#: (a ballistic flight shorter than this) is made plastic: the end of a converging sequence of
#: impacts (chattering, ``e < 1``), whose accumulation point is then reached in one step
CHATTER_FLIGHT_S = 1e-6
#: a run whose contact changes this many times within ``ZENO_WINDOW_S`` of simulated time ends
#: (status ``zeno``): an accumulation of events the chattering rule did not resolve
ZENO_EVENTS = 200
ZENO_WINDOW_S = 1e-9


def zeno_message(times: list[float], t: float, what: str, doc: str) -> str | None:
    """The ``zeno`` status's message if the last :data:`ZENO_EVENTS` event times (``times``, in order)
    lie within :data:`ZENO_WINDOW_S` before ``t``, else ``None``; ``what`` names the events and ``doc``
    the page that explains them."""
    if len(times) >= ZENO_EVENTS and t - times[-ZENO_EVENTS] < ZENO_WINDOW_S:
        return (f"{ZENO_EVENTS} {what} within {ZENO_WINDOW_S:g} s before t = {t:.9g} s: an accumulation of events "
                f"({doc})")
    return None


def rolling_to_free(y: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The unreduced state (14) of the rolling state ``y`` (11): the centre's rates from the
    no-slip constraints (eqs. 9-10), ``z1 = R sin(theta)``, ``z1' = R cos(theta) theta'``."""
    R = p[1]
    x1, y1, ph, th, ps, w1, phd, thd, psd, w1d = (float(v) for v in y[:10])
    ux, uy = rim_velocity(R, ph, th, phd, thd, psd)
    return np.array([x1, y1, R * math.sin(th), ph, th, ps, w1, -ux, -uy, R * math.cos(th) * thd, phd, thd, psd, w1d])


def to_free(y: np.ndarray, state: int, p: np.ndarray) -> tuple[np.ndarray, float, float]:
    """``(yf, dissipated, friction_work)`` of the integrator state ``y`` of ``state``."""
    if state == L.ROLLING:
        return rolling_to_free(y, p), float(y[10]), 0.0
    if state == L.SLIDING:
        yf = np.empty(14)
        sliding_to_free(np.ascontiguousarray(y, dtype=float), p, yf)
        return yf, float(y[12]), float(y[13])
    return np.array(y[:14], dtype=float), float(y[14]), float(y[15])


def from_free(yf: np.ndarray, state: int, dissipated: float, friction_work: float,
              p: np.ndarray | None = None) -> np.ndarray:
    """The integrator state of ``state`` at the unreduced state ``yf`` (the rates the state
    eliminates are dropped: call it on a state that satisfies that state's constraints;
    sliding needs ``p`` for the slip velocity, in the layout ``p[P_SLIP_POLAR]`` says:
    :func:`polar_layout`)."""
    if state == L.ROLLING:
        return np.array([yf[0], yf[1], yf[3], yf[4], yf[5], yf[6], yf[10], yf[11], yf[12], yf[13], dissipated])
    if state == L.SLIDING:
        v = contact_velocity(yf, p)
        if p[L.P_SLIP_POLAR] > 0.5:
            v = np.array([math.hypot(v[0], v[1]), math.atan2(v[1], v[0])])
        return np.array([yf[0], yf[1], yf[3], yf[4], yf[5], yf[6], v[0], v[1], yf[10], yf[11], yf[12], yf[13],
                         dissipated, friction_work])
    return np.concatenate([yf, [dissipated, friction_work]])


def polar_layout(yf: np.ndarray, p: np.ndarray) -> bool:
    """Whether a sliding segment starting at ``yf`` carries its slip velocity in polar form:
    with the Coulomb law, once ``|v_P| >= v_polar`` (``core.layout``)."""
    v = contact_velocity(yf, p)
    return int(p[L.P_FRICTION_LAW]) == L.FRICTION_COULOMB and math.hypot(v[0], v[1]) >= p[L.P_V_POLAR]


def total_energy(yf: np.ndarray, p: np.ndarray) -> float:
    """``T + Vg + Ve`` [J] at the unreduced state."""
    out = np.empty(4)
    free_energies(yf, p, out)
    return float(out[0] + out[1] + out[2])


def contact_velocity(yf: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Velocity of the material point at P (3) [m/s]."""
    C = np.empty((3, 7))
    cdq = np.empty(3)
    contact_jacobian(yf, p, C, cdq)
    return C @ yf[7:]


def with_state(p: np.ndarray, state: int, slip_dir=(1.0, 0.0)) -> np.ndarray:
    """A copy of the parameter array set for ``state`` (and the onset slip direction), the
    sliding state in Cartesian form."""
    q = p.copy()
    q[L.P_CONTACT_STATE] = state
    q[L.P_SLIP_DIR] = slip_dir[0]
    q[L.P_SLIP_DIR + 1] = slip_dir[1]
    q[L.P_SLIP_POLAR] = 0.0
    return q


def rolling_force(yf: np.ndarray, p: np.ndarray, rigid: bool) -> np.ndarray:
    """The contact force rolling would need at ``yf`` (its velocities on the rolling constraints)."""
    y = from_free(yf, L.ROLLING, 0.0, 0.0)
    q = with_state(p, L.ROLLING)
    dy = np.empty_like(y)
    rhs(y, q, rigid, dy)
    lam = np.empty(3)
    force_of(y, dy, q, lam)
    return lam


def sliding_normal_force(yf: np.ndarray, p: np.ndarray, rigid: bool, slip_dir) -> float:
    """The normal force of the sliding equations at ``yf``."""
    return sliding_contact(yf, p, rigid, slip_dir)[0]


def sliding_contact(yf: np.ndarray, p: np.ndarray, rigid: bool, slip_dir) -> tuple[float, float]:
    """``(normal force, normal compliance)`` of the sliding equations at ``yf`` (a compliance
    <= 0 is a Painleve-like inconsistency: ``core.free``)."""
    qdd = np.empty(7)
    info = np.empty(N_INFO)
    free_accelerations(yf, with_state(p, L.SLIDING), L.SLIDING, rigid, float(slip_dir[0]), float(slip_dir[1]), qdd,
                       info)
    return float(info[I_NORMAL]), float(info[I_COMPLIANCE])


def project_rolling(yf: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``yf`` with the centre's rates set by the rolling constraints (``v_P = 0``)."""
    return rolling_to_free(from_free(yf, L.ROLLING, 0.0, 0.0), p)


def settle(yf: np.ndarray, p: np.ndarray, rigid: bool) -> tuple[int, np.ndarray, tuple[float, float]]:
    """The contact state a disk touching the table (gap 0, normal velocity of P >= 0, small)
    takes: ``(state, yf, slip_dir)`` (``yf`` projected on that state's constraints)."""
    mu_s = p[L.P_MU_STATIC]
    v = contact_velocity(yf, p)
    speed = math.hypot(v[0], v[1])
    # (1 + 1e-6): at a stick event |v_P| = v_stick to the bisection's precision, either side
    if speed <= (1.0 + 1e-6) * p[L.P_V_STICK] and int(p[L.P_FRICTION_LAW]) == L.FRICTION_COULOMB:
        yr = project_rolling(yf, p)
        lam = rolling_force(yr, p, rigid)
        ft = math.hypot(lam[0], lam[1])
        if lam[2] > 0 and ft <= mu_s * lam[2]:
            return L.ROLLING, yr, (1.0, 0.0)
        if lam[2] <= 0:
            return L.FLIGHT, yr, (1.0, 0.0)
        d = (-lam[0] / ft, -lam[1] / ft)
        if sliding_normal_force(yr, p, rigid, d) > 0:
            return L.SLIDING, yr, d
        return L.FLIGHT, yr, d
    d = (v[0] / speed, v[1] / speed) if speed > 0 else (1.0, 0.0)
    ys = yf.copy()
    R, th = p[1], yf[4]
    ys[2] = R * math.sin(th)
    ys[9] = R * math.cos(th) * yf[11]
    if sliding_normal_force(ys, p, rigid, d) > 0:
        return L.SLIDING, ys, d
    return L.FLIGHT, ys, d


def mass_and_contact(yf: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(M, C)`` at the unreduced state ``yf``: the full symmetric 7 x 7 mass matrix and the 3 x 7
    contact Jacobian (rows x, y, n) of the generated kernels."""
    M = np.empty((7, 7))
    h = np.empty(7)
    free_system(yf, p, M, h)
    C = np.empty((3, 7))
    cdq = np.empty(3)
    contact_jacobian(yf, p, C, cdq)
    return np.triu(M) + np.triu(M, 1).T, C


class ImpactResult:
    """The outcome of :func:`impact`: post-impact state, impulse on the disk [N s], whether
    the contact stuck, the kinetic energy lost [J], the normal velocities of P before and after
    [m/s], whether an admissible impulse existed (``consistent``), whether the bounce was made
    plastic by the chattering rule (``chatter_end``) and whether the restitution was cut
    (``capped``)."""

    def __init__(self, yf, impulse, stuck, loss, vn_before, vn_after, consistent=True, chatter_end=False,
                 capped=False):
        self.chatter_end = chatter_end  # a bounce made plastic by the chattering rule
        self.capped = capped  # the restitution impulse cut to conserve the energy (Kane's paradox)
        self.yf = yf
        self.impulse = impulse
        self.stuck = stuck
        self.loss = loss
        self.vn_before = vn_before
        self.vn_after = vn_after
        self.consistent = consistent


def impact(yf: np.ndarray, p: np.ndarray, restitution: float, rigid: bool) -> ImpactResult:
    """The impact of the rim on the table at ``yf`` (gap closing, ``v_n < 0``).

    Two phases. Compression, with Coulomb's law for the tangential impulse: the impulse
    ``Lambda_c`` that stops P altogether (``W Lambda_c = -v_P-``, ``W = C M^-1 C^T`` the inverse
    effective mass at P) if it lies inside the cone ``|Lambda_t| <= mu Lambda_n`` (stick);
    otherwise the impulse on the cone opposite to the pre-impact slip, ``Lambda_c = Lambda_n
    (-mu_kinetic s, 1)``, with ``Lambda_n`` bringing the normal velocity to 0 (slip; the slip
    direction is held during the impact). Restitution, with Newton's law: a normal impulse
    ``-e v_n- / W_nn`` so that ``v_n+ = -e v_n-``. The total impulse is inside the cone, and the
    energy lost is at least ``(1 - e^2) v_n-^2 / (2 W_nn)`` for a sticking impact (Cauchy-Schwarz
    in the metric ``W``): applying Newton's law to the sticking impulse itself could *gain*
    energy (Kane's paradox), this split cannot. A bounce slower than ``g CHATTER_FLIGHT_S / 2``
    is made plastic (``e = 0``). After a slipping compression Newton's law may ask for more
    energy than the compression took (with ``e`` near 1): the restitution impulse is then cut to
    the one that conserves the energy (``ImpactResult.capped``).
    """
    M, C = mass_and_contact(yf, p)
    n = 6 if rigid else 7
    Mi_Ct = np.zeros((7, 3))
    Mi_Ct[:n] = np.linalg.solve(M[:n, :n], C[:, :n].T)
    W = C @ Mi_Ct
    qd = yf[7:].copy()
    v = C @ qd
    energy_before = total_energy(yf, p)

    def compression_loss(lam):
        mid = yf.copy()
        mid[7:] = qd + Mi_Ct @ lam
        return energy_before - total_energy(mid, p)

    lam, stuck, consistent, chatter_end, capped = two_phase_impulse(
        W, v, p[L.P_MU_STATIC], p[L.P_MU_KINETIC], restitution, 0.5 * p[3] * CHATTER_FLIGHT_S, compression_loss)
    qd_new = qd + Mi_Ct @ lam
    out = yf.copy()
    out[7:] = qd_new
    if rigid:
        out[13] = 0.0
    loss = total_energy(yf, p) - total_energy(out, p)
    vn_after = float((C @ qd_new)[2])
    return ImpactResult(out, lam, bool(stuck), loss, float(v[2]), vn_after, consistent, chatter_end, bool(capped))


def two_phase_impulse(W: np.ndarray, v: np.ndarray, mu_s: float, mu_k: float, restitution: float,
                      chatter_speed: float, compression_loss) -> tuple[np.ndarray, bool, bool, bool, bool]:
    """The impulse law of :func:`impact` at a contact point of inverse effective mass ``W`` (3 x 3) and
    velocity ``v`` (``v[2] < 0``): ``(Lambda, stuck, consistent, chatter_end, capped)``. A bounce slower
    than ``chatter_speed`` (``e |v_n| <``, the chattering rule's threshold) is made plastic;
    ``compression_loss(Lambda_c)`` is the energy the compression impulse ``Lambda_c`` takes, which caps
    the restitution. Shared by the rigid disk's impact and the modes' (``eulerdisk.modal_contact.impact``,
    whose ``W`` gives every mode its share)."""
    vn = float(v[2])
    e = restitution
    chatter_end = False
    if 0 < e and e * abs(vn) < chatter_speed:
        e = 0.0
        chatter_end = True
    # compression: the Coulomb impulse that brings the normal velocity of P to 0
    lam = np.linalg.solve(W, np.array([-v[0], -v[1], -vn]))
    stuck = bool(lam[2] > 0 and math.hypot(lam[0], lam[1]) <= mu_s * lam[2])
    consistent = True
    if not stuck:
        speed = math.hypot(v[0], v[1])
        if speed > 0:
            s = v[:2] / speed
        else:
            s = -lam[:2] / max(math.hypot(lam[0], lam[1]), 1e-300)
        d = np.array([-mu_k * s[0], -mu_k * s[1], 1.0])
        denom = float((W @ d)[2])
        if denom <= 0:
            consistent = False
            lam = np.zeros(3)
        else:
            lam = d * (-vn / denom)
    # restitution: a normal impulse that gives v_n+ = -e v_n- (Newton), returning at most the
    # energy the compression took (after a slipping compression Newton's law can ask for more:
    # Kane's paradox; the impulse is then cut to what conserves the energy, ``capped``)
    loss_c = max(compression_loss(lam), 0.0)
    r = -e * vn / W[2, 2]
    capped = bool(0.5 * W[2, 2] * r * r > loss_c)
    if capped:
        r = math.sqrt(2.0 * loss_c / W[2, 2])
    return lam + np.array([0.0, 0.0, r]), stuck, consistent, chatter_end, capped


def project_moment_free(yf: np.ndarray, p: np.ndarray, rigid: bool, i: int) -> None:
    """Set ``omega_i = 0`` at the sliding unreduced state ``yf`` by an impulsive moment about
    ``e_i`` together with the normal impulse that keeps the gap's rate at 0 (the sliding state's
    constraint), in place: the velocities change by ``M^-1 (B_i a + C_n^T b)`` with ``(a, b)``
    making ``omega_i`` and ``C_n q'`` zero (the sliding counterpart of ``core.stick._project``: the
    kinetic energy changes at second order in ``omega_i``)."""
    n = 6 if rigid else 7
    M, C = mass_and_contact(yf, p)
    B = np.empty((7, 3))
    r = np.empty(3)
    ST.free_moment_axes(yf, B, r)
    J = np.column_stack([B[:n, i], C[2, :n]])
    X = np.linalg.solve(M[:n, :n], J)
    v = yf[7:7 + n]
    yf[7:7 + n] = v + X @ np.linalg.solve(J.T @ X, -(J.T @ v))


def _sliding_solve(ys, p, rigid):
    info = np.empty(N_INFO)
    sliding_info(np.ascontiguousarray(ys, dtype=float), p, rigid, info)
    return info[I_COMPLIANCE] > 0.0, info[I_MOMENT:I_MOMENT + 3].copy(), float(info[I_NORMAL])


def _sliding_project(ys, p, rigid, i):
    yf = np.empty(14)
    sliding_to_free(ys, p, yf)
    project_moment_free(yf, p, rigid, i)
    ys[:] = from_free(yf, L.SLIDING, float(ys[12]), float(ys[13]), p)


def _sliding_energy(ys, p):
    yf = np.empty(14)
    sliding_to_free(np.ascontiguousarray(ys, dtype=float), p, yf)
    return total_energy(yf, p)


def _sliding_omega(ys):
    om = np.empty(3)
    ST.sliding_omega_components(np.ascontiguousarray(ys, dtype=float), om)
    return om


#: :class:`~eulerdisk.core.stick.MomentOps` of the sliding state (its integrator layout)
SLIDING_OPS = ST.MomentOps(_sliding_solve, _sliding_project, _sliding_energy, _sliding_omega)


def moment_ops(state: int):
    """The :class:`~eulerdisk.core.stick.MomentOps` of a contact state (rolling or sliding)."""
    return SLIDING_OPS if state == L.SLIDING else ST.ROLLING_OPS
