"""The free plate's modes integrated on a table that can let the disk slip, lift off and land.

``model.basis = "free-plate"`` with ``contact.model = "coulomb"`` and the modes integrated (DOP853). The
floating frame (``core.modal``) in three contact states, as the rigid disk's (docs/contact.md):

- rolling: the reduced equations of ``core.modal`` (the deformed rim's lowest point does not move);
- sliding: the unreduced equations (``core.modal_contact.free_accelerations``), the gap's acceleration held at 0
  by the normal force ``N`` and Coulomb's friction ``-mu_k N s`` against the slip of the material point
  at the contact point;
- flight: the unreduced equations without contact force.

The transitions, each an event of the compiled loop (``core.modal_contact.integrate_chunk``), are those of the
rigid disk (``core.contact``), on the same functions of the deformed rim: the gap ``z1 - R sin(theta) +
W cos(theta)`` and the velocity ``v_P = r1' + omega x rho + W' a3`` of the material point at the lowest
point (docs/modes.md). Every transition's change of the total energy is kept, so that the energy balance
of the run accounts for it. The result is a :class:`~eulerdisk.Result` with the free-plate variables and
the contact's (``contact_state``, ``gap``, the slip velocity, ``friction_work``, ``impact_loss``, the
events).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from eulerdisk import modal as MD
from eulerdisk.basis import Basis, build_basis, kernel_parameters
from eulerdisk.config import BLEND_SPEED_REL, GAP_ARM_REL, STICK_SPEED_REL, Config, ConfigError
from eulerdisk.core import modal as KM
from eulerdisk.core import modal_contact as KC
from eulerdisk.core.contact import CHATTER_FLIGHT_S, ZENO_EVENTS, two_phase_impulse, zeno_message

__all__ = ["ContactRun", "ImpactOutcome", "contact_parameters", "impact", "integrate_contact", "settle",
           "simulate_contact", "to_free", "to_rolling", "total_energy"]


STATUS = {KM.COMPLETED: "completed", KM.THETA_MIN: "theta_min", KM.FAILED: "failed"}


def contact_parameters(cfg: Config) -> np.ndarray:
    """The contact parameters ``cp`` of ``core.modal`` from the config (the state and the slip direction
    are set per segment): mu, mu_kinetic, and the stick speed, blend speed and arming depth of the rigid
    disk's contact (``config.STICK_SPEED_REL``, ``BLEND_SPEED_REL``, ``GAP_ARM_REL``)."""
    ct = cfg.contact
    R = cfg.disk.radius
    mu = ct.mu if ct.mu is not None else math.inf
    cp = KC.rolling_contact()
    cp[KC.CP_MU_S] = mu
    cp[KC.CP_MU_K] = ct.mu_kinetic if ct.mu_kinetic is not None else mu
    speed = math.sqrt(cfg.gravity.g * R)
    cp[KC.CP_V_STICK] = STICK_SPEED_REL * speed
    cp[KC.CP_V_BLEND] = BLEND_SPEED_REL * speed
    cp[KC.CP_GAP_ARM] = GAP_ARM_REL * R
    return cp


def with_mode(cp: np.ndarray, mode: int, s0=(1.0, 0.0)) -> np.ndarray:
    """``cp`` in the contact state ``mode`` with the slip onset direction ``s0``."""
    c = cp.copy()
    c[KC.CP_MODE] = mode
    c[KC.CP_SX], c[KC.CP_SY] = float(s0[0]), float(s0[1])
    return c


def to_free(y: np.ndarray, pm: np.ndarray, shapes: np.ndarray) -> np.ndarray:
    """The unreduced state of the reduced rolling state ``y`` (``core.modal.rolling_to_free``)."""
    yf = np.empty(KC.n_free(shapes.shape[0]))
    KC.rolling_to_free(np.ascontiguousarray(y, dtype=float), pm, shapes, yf)
    return yf


def to_rolling(yf: np.ndarray, k: int, dissipated: float = 0.0) -> np.ndarray:
    """The reduced rolling state of ``yf``: the configuration and the rates ``u``; the centre's height and
    velocity follow from the constraints (so this is the projection on them)."""
    return np.concatenate([yf[0:2], yf[3:6 + k], yf[9 + k:12 + 2 * k], [dissipated]])


def solve(yf: np.ndarray, pm, shapes, cp) -> tuple[np.ndarray, np.ndarray]:
    """``(v', info)`` of ``core.modal_contact.free_accelerations`` at ``yf`` in ``cp``'s state."""
    acc = np.empty(6 + shapes.shape[0])
    info = np.empty(KM.N_INFO)
    KC.free_accelerations(np.ascontiguousarray(yf[:KC.n_free(shapes.shape[0])]), pm, shapes, cp, acc, info)
    return acc, info


def total_energy(yf: np.ndarray, pm, shapes) -> float:
    """``T + V`` [J] at the unreduced state ``yf``."""
    T, V = KC.free_energy(np.ascontiguousarray(yf[:KC.n_free(shapes.shape[0])]), pm, shapes)
    return T + V


def project_rolling(yf: np.ndarray, pm, shapes) -> np.ndarray:
    """``yf`` on the rolling constraints (the rates ``u`` kept, the centre's from them, the gap 0)."""
    return to_free(to_rolling(yf, shapes.shape[0]), pm, shapes)


def settle(yf: np.ndarray, pm, shapes, cp) -> tuple[int, np.ndarray, tuple[float, float]]:
    """The contact state a disk touching the table (gap 0, ``v_Pn >= 0`` small) takes: ``(state, yf,
    s0)``, ``yf`` projected on that state's constraints (``core.contact.settle``'s rule): below the stick
    speed it rolls if rolling's force is inside the cone, else it slides against the friction rolling
    would need, or flies if the normal force would pull; above, it slides along its slip."""
    k = shapes.shape[0]
    _, info = solve(yf, pm, shapes, with_mode(cp, KC.FLIGHT))
    v = info[KC.I_VP:KC.I_VP + 3]
    speed = math.hypot(v[0], v[1])
    mu_s = cp[KC.CP_MU_S]
    if speed <= (1.0 + 1e-6) * cp[KC.CP_V_STICK]:
        yr = project_rolling(yf, pm, shapes)
        lam = solve(yr, pm, shapes, with_mode(cp, KC.ROLLING))[1][KM.I_FORCE:KM.I_FORCE + 3]
        ft = math.hypot(lam[0], lam[1])
        if lam[2] > 0 and ft <= mu_s * lam[2]:
            return KC.ROLLING, yr, (1.0, 0.0)
        if lam[2] <= 0:
            return KC.FLIGHT, yr, (1.0, 0.0)
        d = (-lam[0] / ft, -lam[1] / ft)
        if solve(yr, pm, shapes, with_mode(cp, KC.SLIDING, d))[1][KM.I_FORCE + 2] > 0:
            return KC.SLIDING, yr, d
        return KC.FLIGHT, yr, d
    d = (v[0] / speed, v[1] / speed)
    ys = yf.copy()
    ys[2] -= info[KC.I_GAP]  # on the table
    ys[8 + k] -= v[2]  # the normal velocity of P to 0
    if solve(ys, pm, shapes, with_mode(cp, KC.SLIDING, d))[1][KM.I_FORCE + 2] > 0:
        return KC.SLIDING, ys, d
    return KC.FLIGHT, ys, d


@dataclass
class ImpactOutcome:
    """The outcome of :func:`impact`: the post-impact state, the impulse on the disk [N s], whether the
    contact stuck, the normal velocities of P before and after [m/s], whether an admissible impulse
    existed, whether the chattering rule made the bounce plastic, whether the restitution was cut, and
    the downward acceleration [m/s^2] that sets the chattering rule's threshold."""

    yf: np.ndarray
    impulse: np.ndarray
    stuck: bool
    vn_before: float
    vn_after: float
    consistent: bool = True
    chatter_end: bool = False
    capped: bool = False
    a_down: float = 0.0


def impact(yf: np.ndarray, pm, shapes, cp, restitution: float) -> ImpactOutcome:
    """The impact of the deformed rim on the table at ``yf`` (``v_Pn < 0``): the rigid disk's two-phase
    law (``core.contact.impact``: a Coulomb compression that stops P or slides on the cone, then Newton's
    restitution ``v_n+ = -e v_n-`` capped at the energy the compression took) with the inverse effective
    mass ``J M^-1 J^T`` of the floating frame, every mode taking its share of the impulse. A bounce whose
    contact point would leave the table more slowly than ``a CHATTER_FLIGHT_S / 2`` is made plastic, ``a``
    the larger of ``g`` and the downward acceleration the rim's own vibration gives P in flight (a bounce
    slower than that returns at once: the end of a chattering sequence)."""
    k = shapes.shape[0]
    nv = 6 + k
    M = np.empty((nv, nv))
    f = np.empty(nv)
    J = np.empty((3, nv))
    a10 = np.empty(3)
    info = np.empty(KM.N_INFO)
    yc = np.ascontiguousarray(yf[:KC.n_free(k)])
    KC.free_system(yc, pm, shapes, False, M, f, J, a10, info)  # f: flight's (for the rim's own acceleration)
    Mi_Jt = np.linalg.solve(M, J.T)
    W = J @ Mi_Jt
    qd = yc[6 + k:].copy()
    v = J @ qd
    vn = float(v[2])
    a_rim = J @ np.linalg.solve(M, f) - a10  # P's acceleration in flight
    a_down = max(pm[KM.PM_G], -float(a_rim[2]))
    energy_before = total_energy(yc, pm, shapes)

    def compression_loss(lam):
        mid = yc.copy()
        mid[6 + k:] = qd + Mi_Jt @ lam
        return energy_before - total_energy(mid, pm, shapes)

    lam, stuck, consistent, chatter_end, capped = two_phase_impulse(
        W, v, cp[KC.CP_MU_S], cp[KC.CP_MU_K], restitution, 0.5 * a_down * CHATTER_FLIGHT_S, compression_loss)
    out = yf.copy()
    out[6 + k:KC.n_free(k)] = qd + Mi_Jt @ lam
    vn_after = float((J @ out[6 + k:KC.n_free(k)])[2])
    return ImpactOutcome(out, lam, stuck, vn, vn_after, consistent, chatter_end, bool(capped), a_down)


@dataclass
class _Segment:
    k0: int
    state: int
    s0: tuple
    impact_loss: float
    friction_work: float  # at its start (a rolling segment keeps it)
    k1: int = -1


@dataclass
class ContactRun:
    """What :func:`integrate_contact` computed: the samples in the unreduced layout (``yf``, then the
    dissipated energy of the moments and the damping, then the friction's work), each sample's contact
    state and slip onset direction, the energy the transitions removed up to it, the events ``(t, kind,
    state before, state after, energy loss)``, the status and the counters."""

    t: np.ndarray
    YF: np.ndarray
    state: np.ndarray
    s0: np.ndarray
    impact_loss: np.ndarray
    events: list = field(default_factory=list)
    status: str = "failed"
    message: str = ""
    counters: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=np.int64))
    wall_s: float = 0.0


def _layout(state: int, yf: np.ndarray, k: int, dissipated: float, friction: float) -> np.ndarray:
    """The integrator state of ``state`` (rolling: the reduced state; else ``yf``, dissipated, friction)."""
    if state == KC.ROLLING:
        return to_rolling(yf, k, dissipated)
    return np.concatenate([yf[:KC.n_free(k)], [dissipated, friction]])


def integrate_contact(cfg: Config, basis: Basis, y0: np.ndarray, progress_bar=None) -> ContactRun:
    """Integrate from the rigid disk's initial state ``y0`` (``simulation.initial_state``) through the
    contact's transitions; what was computed is kept on Ctrl-C (status ``interrupted``) or a failure.
    ``progress_bar``: an object with ``update(t)`` and ``close()``."""
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    k = basis.k
    nf = KC.n_free(k)
    cp0 = contact_parameters(cfg)
    y = MD._initial_state(cfg, basis, y0)
    yf = to_free(y, pm, shapes)
    s0 = (1.0, 0.0)
    if cfg.initial.gap > 0 or cfg.initial.gap_rate > 0:  # launched above the table
        yf[2] += cfg.initial.gap
        yf[8 + k] += cfg.initial.gap_rate
        state = KC.FLIGHT
    else:
        lam = solve(yf, pm, shapes, with_mode(cp0, KC.ROLLING))[1][KM.I_FORCE:KM.I_FORCE + 3]
        if not lam[2] > 0:
            raise ConfigError("initial", f"the normal force at t = 0 is {lam[2]:.6g} N; allowed: > 0 (or a launch "
                                         f"above the table: initial.gap > 0)")
        state, yf, s0 = settle(yf, pm, shapes, cp0)
    t_end = cfg.run.t_end
    dt = cfg.run.output_dt
    n_total = int(math.floor(t_end / dt + 1e-9)) + 2
    width = KC.n_contact(k)
    out_t = np.empty(n_total)
    out_y = np.zeros((n_total, width))
    counters = np.zeros(3, dtype=np.int64)
    theta_min = math.radians(cfg.run.theta_min_deg)
    h_max = cfg.solver.max_step or np.inf
    rtol, atol = cfg.solver.rtol, cfg.solver.atol
    bar = progress_bar if progress_bar is not None else MD._NoProgress()
    cp = with_mode(cp0, state, s0)
    y = _layout(state, yf, k, 0.0, 0.0)
    f = np.empty_like(y)
    KC.rhs_contact(y, pm, shapes, cp, f, np.empty(KM.N_INFO))
    counters[0] += 1
    segments = [_Segment(0, state, s0, 0.0, 0.0)]
    events: list[tuple] = []
    t, h, n_out = 0.0, 1e-5, 0
    status, message = "failed", ""
    n_chunks = 200
    chunk = 0
    wall0 = time.perf_counter()
    code = KM.RUNNING
    try:
        if state == KC.SLIDING and solve(yf, pm, shapes, cp)[1][KC.I_COMPLIANCE] <= 0:
            status, message = "inconsistent", ("Painleve-like inconsistency at launch (t = 0): sliding would start "
                                               "with a normal compliance <= 0 (docs/contact.md)")
            code = None
        while code is not None:
            chunk += 1
            t_stop = min(t_end, t_end * chunk / n_chunks)
            code, t, h, n_out = KC.integrate_chunk(t, y, f, h, t_end, t_stop, 10**9, pm, shapes, cp, rtol, atol, h_max,
                                                   theta_min, dt, out_t, out_y, n_out, counters, *KC.TABLES)
            bar.update(t)
            if code == KM.RUNNING:
                continue
            if code in (KM.COMPLETED, KM.THETA_MIN, KM.FAILED):
                status = STATUS[code]
                break
            # a transition: the event state written as the last sample is dropped (the grid stays regular)
            n_out -= 1
            seg = segments[-1]
            seg.k1 = n_out
            if state == KC.ROLLING:
                yf, dissipated, friction = to_free(y, pm, shapes), float(y[-1]), seg.friction_work
            else:
                yf, dissipated, friction = y[:nf].copy(), float(y[nf]), float(y[nf + 1])
            energy_before = total_energy(yf, pm, shapes)
            new_dir = (1.0, 0.0)
            if code == KC.SLIP:  # rolling's force left the cone
                kind = "slip"
                lam = solve(yf, pm, shapes, with_mode(cp0, KC.ROLLING))[1][KM.I_FORCE:KM.I_FORCE + 3]
                ft = math.hypot(lam[0], lam[1])
                new_state, new_dir = KC.SLIDING, (-lam[0] / ft, -lam[1] / ft)
            elif code == KC.STICK:
                kind = "stick"
                new_state, yf, new_dir = settle(yf, pm, shapes, cp0)
            elif code == KM.CONTACT_LOST:
                kind = "lift_off"
                new_state = KC.FLIGHT
            else:
                kind = "impact"
                imp = impact(yf, pm, shapes, cp0, cfg.contact.restitution)
                if not imp.consistent:
                    status, message = "inconsistent", (
                        f"Painleve-like impact at t = {t:.9g} s: no Coulomb impulse gives the rim a normal velocity "
                        f">= 0 (docs/contact.md)")
                    break
                yf = imp.yf
                if imp.vn_after > 0.5 * imp.a_down * CHATTER_FLIGHT_S:
                    # the bounce starts from the table (the event fired gap_arm below it)
                    yf[2] -= solve(yf, pm, shapes, with_mode(cp0, KC.FLIGHT))[1][KC.I_GAP]
                    new_state = KC.FLIGHT
                else:
                    new_state, yf, new_dir = settle(yf, pm, shapes, cp0)
                    if imp.chatter_end:
                        kind = "chatter_end"
            loss = energy_before - total_energy(yf, pm, shapes)
            events.append((t, kind, state, new_state, loss))
            cp = with_mode(cp0, new_state, new_dir)
            if new_state == KC.SLIDING and solve(yf, pm, shapes, cp)[1][KC.I_COMPLIANCE] <= 0:
                status, message = "inconsistent", (
                    f"Painleve-like inconsistency at t = {t:.9g} s: sliding would start with a normal compliance "
                    f"<= 0 (docs/contact.md)")
                break
            zeno = zeno_message([e[0] for e in events[-ZENO_EVENTS:]], t, "contact events", "docs/contact.md")
            if zeno:
                status, message = "zeno", zeno
                break
            state = new_state
            y = _layout(state, yf, k, dissipated, friction)
            f = np.empty_like(y)
            KC.rhs_contact(y, pm, shapes, cp, f, np.empty(KM.N_INFO))
            counters[0] += 1
            segments.append(_Segment(n_out, state, new_dir, seg.impact_loss + loss, friction))
            if t >= t_end:
                status = "completed"
                break
    except KeyboardInterrupt:
        status, message = "interrupted", f"interrupted by the user at t = {t:.9g} s"
    finally:
        bar.close()
    if status == "theta_min":
        message = f"theta fell to run.theta_min_deg = {cfg.run.theta_min_deg:g} deg at t = {t:.6g} s"
    elif status == "failed" and not message:
        message = f"the step size underflowed at t = {t:.6g} s"
    last = n_out == 0 or out_t[n_out - 1] < t
    if status in ("completed", "failed", "interrupted", "inconsistent", "zeno") and last:
        if n_out < n_total:  # the state reached as the last sample
            out_t[n_out] = t
            out_y[n_out, :y.size] = y
            n_out += 1
    segments[-1].k1 = n_out
    return _canonical(out_t[:n_out], out_y[:n_out], segments, events, pm, shapes, status, message, counters,
                      time.perf_counter() - wall0)


def _canonical(t, Y, segments, events, pm, shapes, status, message, counters, wall) -> ContactRun:
    """The samples of every segment in the unreduced layout (:class:`ContactRun`)."""
    k = shapes.shape[0]
    nf = KC.n_free(k)
    n = t.size
    YF = np.empty((n, nf + 2))
    state = np.zeros(n, dtype=np.int8)
    s0 = np.zeros((n, 2))
    loss = np.zeros(n)
    yf = np.empty(nf)
    for sg in segments:
        a, b = sg.k0, min(sg.k1, n)
        state[a:b] = sg.state
        s0[a:b] = sg.s0
        loss[a:b] = sg.impact_loss
        for i in range(a, b):
            if sg.state == KC.ROLLING:
                row = np.ascontiguousarray(Y[i, :KM.n_state(k)])
                KC.rolling_to_free(row, pm, shapes, yf)
                YF[i, :nf] = yf
                YF[i, nf] = row[-1]
                YF[i, nf + 1] = sg.friction_work
            else:
                YF[i] = Y[i, :nf + 2]
    return ContactRun(t.copy(), YF, state, s0, loss, events, status, message, counters, wall)


def contact_result(cfg: Config, basis: Basis, run: ContactRun):
    """The :class:`~eulerdisk.Result` of :func:`integrate_contact`'s run."""
    from eulerdisk.result import FLAG_VARIABLES, Column, event_columns, event_summary

    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    k = basis.k
    nf = KC.n_free(k)
    n = run.t.size
    out = np.empty((n, KC.N_CO))
    if n:
        KC.contact_outputs(np.ascontiguousarray(run.YF), run.state.astype(np.int64), np.ascontiguousarray(run.s0),
                           pm, shapes, contact_parameters(cfg), out)
    YF = run.YF
    coords = {"x1": YF[:, 0], "y1": YF[:, 1], "z1": YF[:, 2], "phi": YF[:, 3], "theta": YF[:, 4], "psi": YF[:, 5],
              "x1_dot": YF[:, 6 + k], "y1_dot": YF[:, 7 + k], "z1_dot": YF[:, 8 + k], "phi_dot": YF[:, 9 + k],
              "theta_dot": YF[:, 10 + k], "psi_dot": YF[:, 11 + k]}
    Q = YF[:, 6:6 + k]
    QD = YF[:, 12 + k:12 + 2 * k]
    friction = YF[:, nf + 1]
    # the dissipated energy counts all of it, as the rigid disk's (moments, damping, friction, transitions)
    dissipated = YF[:, nf] + friction + run.impact_loss
    res = MD.assemble_result(cfg, basis, run.t, coords, Q, QD, out[:, KC.CO_FORCE:KC.CO_FORCE + 3],
                             out[:, [KC.CO_W, KC.CO_WA, KC.CO_SHIFT, KC.CO_SECOND]], out[:, KC.CO_T], out[:, KC.CO_V],
                             dissipated, run.status, run.message, run.counters, run.wall_s, "dop853", run.state)
    ds = res.columns
    in_contact = run.state != KC.FLIGHT

    def put(name, values, units, long_name):
        ds[name] = Column(("t",), np.asarray(values, dtype=float), {"units": units, "long_name": long_name})

    put("gap", out[:, KC.CO_GAP], "m", "gap of the deformed rim's lowest point above the table, z1 - R sin(theta) + "
                                       "W cos(theta) (0 in contact)")
    put("slip_velocity_x", np.where(in_contact, out[:, KC.CO_VP], 0.0), "m/s",
        "velocity of the material point at the contact point, x (0 rolling)")
    put("slip_velocity_y", np.where(in_contact, out[:, KC.CO_VP + 1], 0.0), "m/s",
        "velocity of the material point at the contact point, y (0 rolling)")
    put("friction_work", friction, "J", "energy dissipated by sliding friction since t = 0")
    put("impact_loss", run.impact_loss, "J", "energy removed by impacts and the contact's other transitions since "
                                             "t = 0")
    units, long_name, values, meanings = FLAG_VARIABLES["contact_state"]
    ds["contact_state"] = Column(("t",), run.state.astype(np.int8),
                                 {"units": units, "long_name": long_name,
                                  "flag_values": np.array(values, dtype=np.int8), "flag_meanings": meanings})
    ev = run.events
    for name, col in event_columns(ev).items():
        ds[name] = col
    s = res.summary
    if n:
        N = ds["normal_force"].values
        ratio = ds["friction_ratio"].values
        events = event_summary(ds)
        s.update(contact_model="coulomb", **events,
                 sliding_method="dop853" if events["time_sliding_s"] > 0 else None,
                 min_normal_force_N=float(np.min(N[in_contact])) if np.any(in_contact) else None,
                 max_friction_ratio=float(np.max(ratio[in_contact])) if np.any(in_contact) else None,
                 contact_lost_at_s=events["first_flight_s"],
                 max_contact_height_residual_m=float(np.max(np.abs(out[in_contact, KC.CO_GAP])))
                 if np.any(in_contact) else 0.0,
                 max_contact_velocity_residual_m_s=float(np.max(np.abs(out[run.state == KC.ROLLING, KC.CO_VP:KC.CO_VP
                                                                          + 3]))) if np.any(run.state == 0) else 0.0)
    ds.attrs.update({"contact_model": "coulomb"})
    return res


def simulate_contact(cfg: Config, y0: np.ndarray, progress_bar=None, basis: Basis | None = None):
    """The free-plate run with the unilateral contact and every mode integrated (DOP853): a
    :class:`~eulerdisk.Result` (see the module)."""
    basis = build_basis(cfg) if basis is None else basis
    MD.check_supported(cfg, "dop853")
    MD.check_explicit_cost(cfg, basis)
    run = integrate_contact(cfg, basis, y0, progress_bar)
    return contact_result(cfg, basis, run)
