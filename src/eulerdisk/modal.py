"""The run with several bending modes, the rim free to bend (``model.basis = "free-plate"``).

The floating-frame kernel (``core.modal``) driven chunk by chunk, sampled on the output grid, and
its samples turned into a :class:`~eulerdisk.Result` (the variables of the paraboloid's run where
they mean the same, and one variable per modal coordinate, the rim deflection at the contact point,
its slope, the contact point's shift and the strain energy per mode). docs/modes.md.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from eulerdisk._version import __version__
from eulerdisk.assumptions import model_warnings
from eulerdisk.basis import Basis, build_basis, kernel_parameters
from eulerdisk.config import Config, ConfigError
from eulerdisk.core import modal as KM
from eulerdisk.core import modal_contact as KC
from eulerdisk.result import SUMMARY_KEYS, VARIABLES, Column, Columns, Result, dataset_attributes

__all__ = ["EXPLICIT_STEP_BUDGET", "FIRST_ORDER_LIMIT", "MODAL_VARIABLES", "ModalSteadyState", "assemble_result",
           "check_explicit_cost", "check_supported", "choose_method", "contact_frame_rates", "contact_point",
           "explicit_steps", "integrate_modal", "outputs", "quasi_static_result", "quasistatic_modal_warning",
           "result_from_samples", "simulate_free_plate", "steady_rolling"]

STATUS = {KM.COMPLETED: "completed", KM.THETA_MIN: "theta_min", KM.CONTACT_LOST: "contact_lost",
          KM.FAILED: "failed"}

#: the variables of a free-plate run beyond the paraboloid's (name pattern -> units, long name)
MODAL_VARIABLES: dict[str, tuple[str, str]] = {
    "rim_deflection": ("m", "deflection of the rim at the contact point P along the disk's normal, W = sum_k q_k "
                            "phi_k(R, alpha_P)"),
    "rim_slope": ("m/rad", "slope of the rim deflection along the rim at P, dW/dalpha"),
    "contact_shift": ("m", "shift of the deformed rim's lowest point from P along the rim tangent, R delta = "
                           "-W_a cot(theta) (first order)"),
    "neglected_gap_term": ("m", "the second-order gap term the first-order contact leaves out, W_a^2 cos^2(theta) "
                                "/ (2 R sin(theta)): small against |rim_deflection| where the model holds"),
}


def _initial_state(cfg: Config, basis: Basis, y0: np.ndarray) -> np.ndarray:
    """The kernel's state at t = 0 from the rigid disk's ``y0`` (``simulation.initial_state``): the
    modes at rest and undeformed, or (``initial.modal_start = "steady"``) on the travelling wave of steady
    rolling at theta0 (:func:`steady_rolling`, solved at ``psi = 0`` and turned to ``psi0``: each cos/sin
    pair rotated by ``n psi0``), with that motion's ``psi'``."""
    k = basis.k
    y = np.zeros(KM.n_state(k))
    y[:5] = y0[:5]
    y[5 + k:8 + k] = y0[6:9]
    if basis.kind == "paraboloid":
        y[5] = cfg.initial.w1
        y[8 + k] = cfg.initial.w1_dot
    if cfg.initial.modal_start == "steady":
        try:
            st = steady_rolling(cfg, y0)
        except RuntimeError as err:
            raise ConfigError("initial.modal_start", f"steady: {err}; allowed: rest") from None
        q = st.y[5:5 + k].copy()
        qd = st.y[8 + k:8 + 2 * k].copy()
        psi0 = y0[4]
        for jc, js, n in _pairs(basis):
            c, s_ = math.cos(n * psi0), math.sin(n * psi0)
            for v in (q, qd):
                a, b = v[jc], v[js]
                v[jc], v[js] = a * c + b * s_, b * c - a * s_
        y[5:5 + k] = q
        y[8 + k:8 + 2 * k] = qd
        y[7 + k] = st.psi_dot
        y[6 + k] = 0.0  # theta' of steady rolling
    return y


@dataclass(frozen=True)
class ModalSteadyState:
    """Steady rolling of the disk with the free plate's modes: the kernel's state ``y`` (``psi = 0``)
    and the contact-frame variables ``z`` (:func:`contact_frame_rates`), whose rates vanish there."""

    y: np.ndarray
    z: np.ndarray
    phi_dot: float
    psi_dot: float


def _pairs(basis) -> list[tuple[int, int, int]]:
    """``(j_cos, j_sin, n)`` of each cos/sin pair of the basis."""
    out = []
    for j, (mode, name) in enumerate(zip(basis.modes, basis.names)):
        if mode.n >= 1 and name.endswith("_cos"):
            out.append((j, j + 1, mode.n))
    return out


def _z_to_y(z: np.ndarray, k: int) -> np.ndarray:
    """The kernel's state at ``x1 = y1 = phi = psi = 0`` from ``z = (theta, q (k), phi', theta', psi',
    q' (k))`` (the contact frame and the body frame agree at ``psi = 0``)."""
    y = np.zeros(9 + 2 * k)
    y[3] = z[0]
    y[5:5 + k] = z[1:1 + k]
    y[5 + k:8 + 2 * k] = z[1 + k:4 + 2 * k]
    return y


def contact_frame_rates(z: np.ndarray, pm: np.ndarray, shapes: np.ndarray, pairs) -> np.ndarray:
    """``dz/dt`` of the contact-frame variables: each cos/sin pair turned by ``n psi`` (the body frame
    turned back to ``psi = 0``, the symmetry of ``core.modal``), so that the load at the contact point
    stands still in them and steady rolling is an equilibrium. ``z = (theta, q (k), phi', theta', psi',
    q' (k))``; the pair's rotation adds ``-+ n psi' (q_sin, -q_cos)`` to its rates."""
    k = shapes.shape[0]
    y = _z_to_y(z, k)
    dy = np.empty_like(y)
    KM.rhs(y, pm, shapes, dy, np.empty(KM.N_INFO))
    dz = np.empty_like(z)
    dz[0] = dy[3]
    dz[1:1 + k] = dy[5:5 + k]
    dz[1 + k:4 + 2 * k] = dy[5 + k:8 + 2 * k]
    psid = z[3 + k]
    for jc, js, n in pairs:
        for off, src in ((1, z[1:1 + k]), (4 + k, z[4 + k:4 + 2 * k])):
            dz[off + jc] -= psid * n * src[js]
            dz[off + js] += psid * n * src[jc]
    return dz


def steady_rolling(cfg: Config, y0: np.ndarray) -> ModalSteadyState:
    """Steady rolling at ``initial.theta0_deg`` without dissipation, the modes bent by the travelling
    load: ``phi'`` that of the rigid disk's steady motion ``y0`` (``simulation.initial_state``:
    ``initial.b``), ``psi'`` and the contact-frame modal coordinates and rates solved for ``theta'' = 0``
    and ``dz/dt = 0`` of the modes."""
    from scipy.optimize import fsolve

    cfg = cfg.replace({"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0,
                       "dissipation.modal_damping": 0.0, "initial.mode": "pseudosteady"})
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    pairs = _pairs(basis)
    k = basis.k
    # y0: the rigid disk's initial state (simulation.initial_state), its theta0 and phi' the steady motion's
    theta, phid, psid0 = y0[3], y0[6], y0[8]
    R = cfg.disk.radius

    def z_of(x):
        z = np.zeros(4 + 2 * k)
        z[0] = theta
        z[1:1 + k] = x[1:1 + k] * R * 1e-3
        z[1 + k] = phid
        z[3 + k] = x[0]
        z[4 + k:] = x[1 + k:] * R * 1e-3 * abs(phid)
        return z

    def resid(x):
        dz = contact_frame_rates(z_of(x), pm, shapes, pairs)
        return np.concatenate([[dz[k + 2]], dz[1:1 + k] / (R * 1e-3 * abs(phid)), dz[4 + k:] / (R * 1e-3 * phid**2)])

    x, info, ier, msg = fsolve(resid, np.concatenate([[psid0], np.zeros(2 * k)]), full_output=True, xtol=1e-13)
    if ier != 1 and np.max(np.abs(resid(x))) > 1e-9:
        raise RuntimeError(f"steady state not found: {msg}")
    z = z_of(x)
    return ModalSteadyState(y=_z_to_y(z, k), z=z, phi_dot=float(phid), psi_dot=float(z[3 + k]))


def check_supported(cfg: Config, method: str | None = None) -> None:
    """The free-plate run's scope: ConfigError naming the first field outside it. ``method``: the
    method that will run (:func:`choose_method`); not given, only the fields every method needs. The
    quasi-static reduction integrates the rigid disk, so it takes every contact model, moment law and
    dissipation model the rigid disk takes (the dissipative moments act on the floating frame and load
    no mode, as in the integrated route); the modes integrated (``dop853`` or ``radau``) take the rolling
    contact, the smooth moment laws and every dissipation model (constant moment, rolling resistance,
    air), and with ``dop853`` the unilateral contact (``contact.model = "coulomb"``, Coulomb's exact
    law; ``eulerdisk.modal_contact``) with the constant moment or the air's."""
    if cfg.model.basis != "free-plate":
        return
    if cfg.solver.method not in ("auto", "dop853", "radau", "quasistatic"):
        raise ConfigError("solver.method", f"{cfg.solver.method!r} is not built for model.basis = free-plate; "
                                           f"allowed: auto, dop853, radau, quasistatic")
    if cfg.model.rigid:
        raise ConfigError("model.rigid", "true contradicts model.basis = free-plate; allowed: false "
                                         "(the rigid disk is model.basis = paraboloid with model.rigid = true)")
    if not 0.0 <= cfg.disk.poisson_ratio < 0.5:
        raise ConfigError("disk.poisson_ratio", f"{cfg.disk.poisson_ratio!r} with model.basis = free-plate; "
                                                f"allowed: in [0, 0.5)")
    if cfg.initial.w1 != 0 or cfg.initial.w1_dot != 0:
        raise ConfigError("initial.w1", "the paraboloid's initial bending is not a free-plate coordinate; "
                                        "allowed: 0 with model.basis = free-plate (the modes start at rest)")
    if method is None or method == "quasistatic":
        return
    if cfg.contact.model == "coulomb":  # the unilateral contact (eulerdisk.modal_contact)
        if method != "dop853":
            raise ConfigError("solver.method", f"{method!r} with contact.model = coulomb and model.basis = free-plate "
                                               f"is not built; allowed: dop853 (the modes integrated through the "
                                               f"contact's transitions), quasistatic (the rigid disk's contact)")
        if cfg.contact.friction != "exact":
            raise ConfigError("contact.friction", f"{cfg.contact.friction!r} with model.basis = free-plate and the "
                                                  f"modes integrated is not built; allowed: exact (Coulomb's law), "
                                                  f"or solver.method = quasistatic")
        if cfg.dissipation.model == "rolling_resistance":
            raise ConfigError("dissipation.model", "rolling_resistance with contact.model = coulomb and the free "
                                                   "plate's modes integrated is not built (its moment would need the "
                                                   "sliding normal force inside the solve); allowed: constant_moment, "
                                                   "air, or solver.method = quasistatic")
    if cfg.dissipation.sgn not in ("tanh", "algebraic"):
        raise ConfigError("dissipation.sgn", f"{cfg.dissipation.sgn!r} (the set-valued law) is not built for "
                                             f"model.basis = free-plate with the modes integrated; allowed: tanh, "
                                             f"algebraic (or solver.method = quasistatic)")


#: the most explicit steps a free-plate run may need (``simulation.EXPLICIT_STEP_BUDGET``'s value): DOP853
#: is stable for ``h omega < ~3.3``, so the fastest mode sets a floor on the steps
EXPLICIT_STEP_BUDGET = 2.0e6


def explicit_steps(cfg: Config, basis: Basis) -> float:
    """The explicit steps the basis's fastest mode needs over ``run.t_end`` (DOP853: ``h omega < ~3.3``)."""
    return cfg.run.t_end * 2.0 * math.pi * max(basis.frequencies_hz) / 3.3


#: the lowest mode's angular frequency over the rolling rate above which ``auto`` reduces the modes
#: (``simulation.STIFF_RATIO``'s value): the paper's disks are at 15-73, the toy and the quarter at 850-1600
STIFF_RATIO = 1.0e2


def choose_method(cfg: Config, basis: Basis, y0: np.ndarray) -> str:
    """``solver.method = "auto"``: DOP853 with every mode integrated, unless the disk is stiff (the
    lowest mode more than ``STIFF_RATIO`` times faster than the rolling of the rigid start ``y0``,
    ``max(|phi'|, |psi'|)``, whatever the run's length) or the integration would need more than
    ``EXPLICIT_STEP_BUDGET`` steps: then the quasi-static reduction of the modes."""
    if cfg.solver.method != "auto":
        return cfg.solver.method
    roll = max(abs(y0[6]), abs(y0[8]), 1e-9)
    stiff = 2.0 * math.pi * min(basis.frequencies_hz) / roll > STIFF_RATIO
    return "quasistatic" if stiff or explicit_steps(cfg, basis) > EXPLICIT_STEP_BUDGET else "dop853"


def check_explicit_cost(cfg: Config, basis: Basis) -> None:
    """ConfigError (``run.t_end``) when ``solver.method = "dop853"`` and the basis's fastest mode would
    need more than ``EXPLICIT_STEP_BUDGET`` explicit steps (the toy's modes ring at 12-45 kHz): such disks
    take the quasi-static reduction of the modes (``solver.method = "quasistatic"``, or ``auto``)."""
    steps = explicit_steps(cfg, basis)
    if steps > EXPLICIT_STEP_BUDGET:
        f_max = max(basis.frequencies_hz)
        t_max = EXPLICIT_STEP_BUDGET * 3.3 / (2.0 * math.pi * f_max)
        raise ConfigError("run.t_end", f"{cfg.run.t_end:g} s with the free-plate modes up to {f_max:.4g} Hz needs "
                                       f"~{steps:.2g} explicit steps; allowed: <= {t_max:.3g} s with solver.method = "
                                       f"dop853 (or fewer modes: model.n_modes; or solver.method = quasistatic, "
                                       f"the modes' quasi-static reduction, auto's choice for such a disk; or "
                                       f"solver.method = radau, implicit, to integrate them)")


def integrate_modal(cfg: Config, basis: Basis, y0: np.ndarray, progress_bar=None, method: str = "dop853"):
    """Integrate from the rigid disk's initial state ``y0`` (``simulation.initial_state``; the modes
    start at rest) with ``method`` (``dop853``: ``core.modal_contact.integrate_chunk``; ``radau``:
    ``core.radau.radau_loop`` on the same kernel); returns ``(t, Y, status, message, counters, wall_s)``: what was
    computed, also on Ctrl-C (status ``interrupted``). ``progress_bar``: an object with ``update(t)``
    and ``close()``."""
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    y = _initial_state(cfg, basis, y0)
    f = np.empty_like(y)
    info = np.empty(KM.N_INFO)
    KM.rhs(y, pm, shapes, f, info)
    if not info[KM.I_FORCE + 2] > 0:
        raise ConfigError("initial", f"the normal force at t = 0 is {info[KM.I_FORCE + 2]:.6g} N; allowed: > 0 "
                                     f"(the rolling contact cannot start)")
    t_end = cfg.run.t_end
    dt = cfg.run.output_dt
    n_total = int(math.floor(t_end / dt + 1e-9)) + 2
    out_t = np.empty(n_total)
    out_y = np.empty((n_total, y.size))
    counters = np.zeros(3, dtype=np.int64)
    counters[0] = 1
    h = 1e-5
    t = 0.0
    n_out = 0
    theta_min = math.radians(cfg.run.theta_min_deg)
    h_max = cfg.solver.max_step or np.inf
    bar = progress_bar if progress_bar is not None else _NoProgress()
    cp = KC.rolling_contact()
    wall0 = time.perf_counter()
    status, message = "failed", ""
    n_chunks = 200
    if method == "radau":
        from eulerdisk.core import radau as RD

        def chunk(t, y, f, h, t_end, t_stop, max_steps, pm, shapes, cp, rtol, atol, h_max, theta_min, dt, out_t,
                  out_y, n_out, counters, *extra):
            # core.radau's loop on the floating-frame kernel (the rigid kernel's parameters unused; its
            # contact is the bilateral rolling one)
            return RD.radau_loop(RD.MODEL_MODAL, np.zeros(1), False, pm, shapes, 0, 0, t, y, f, h, t_end, t_stop,
                                 max_steps, rtol, atol, h_max, theta_min, 0.0, dt, out_t, out_y, n_out, counters,
                                 *extra)

        extra = (*RD.new_work(y.size), RD.RADAU_C, RD.RADAU_E, RD.RADAU_T, RD.RADAU_TI, RD.RADAU_P, RD.MU_REAL,
                 RD.MU_COMPLEX)  # its memory between chunks, then its coefficients
    else:
        chunk = KC.integrate_chunk
        extra = KC.TABLES
    try:
        for i in range(1, n_chunks + 1):
            t_stop = t_end * i / n_chunks if i < n_chunks else t_end
            code, t, h, n_out = chunk(t, y, f, h, t_end, t_stop, 10**9, pm, shapes, cp, cfg.solver.rtol,
                                      cfg.solver.atol, h_max, theta_min, dt, out_t, out_y, n_out, counters, *extra)
            bar.update(t)
            if code != KM.RUNNING and code != KM.COMPLETED:
                status = STATUS[code]
                break
            if code == KM.COMPLETED:
                status = "completed"
                break
        else:
            status = "completed"
    except KeyboardInterrupt:
        status = "interrupted"
        message = f"interrupted at t = {t:.6g} s"
    finally:
        bar.close()
    wall = time.perf_counter() - wall0
    if status == "theta_min":
        message = f"theta fell to run.theta_min_deg = {cfg.run.theta_min_deg:g} deg at t = {t:.6g} s"
    elif status == "contact_lost":
        message = f"the normal force reached 0 at t = {t:.6g} s: the disk lifts off (the run ends there)"
    elif status == "failed":
        message = f"the step size underflowed at t = {t:.6g} s"
    return out_t[:n_out].copy(), out_y[:n_out].copy(), status, message, counters, wall


def contact_point(R: float, x1, y1, phi, theta, rim) -> np.ndarray:
    """``(n, 2)``: the table coordinates of the deformed rim's lowest point, ``r1 + rho`` (``core.modal``),
    ``rim`` the columns (W, W_a, R delta, ...)."""
    e1 = np.column_stack([np.cos(phi), np.sin(phi)])
    eP = np.column_stack([np.sin(phi) * np.cos(theta), -np.cos(phi) * np.cos(theta)])
    a3 = np.column_stack([np.sin(phi) * np.sin(theta), -np.cos(phi) * np.sin(theta)])
    return np.column_stack([x1, y1]) + R * eP + rim[:, 0:1] * a3 + rim[:, 2:3] * e1


def outputs(cfg: Config, basis: Basis, Y: np.ndarray) -> dict[str, np.ndarray]:
    """The derived variables at each sample (forces, energies, rim quantities)."""
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    k = basis.k
    n = Y.shape[0]
    out = np.empty((n, 12))
    if n:
        KM.sample_outputs(np.ascontiguousarray(Y), pm, shapes, out)
    F = out[:, 0:3]
    rim = out[:, 3:7]
    V1 = out[:, 7:10]
    TV = out[:, 10:12]
    R = cfg.disk.radius
    phi, theta = Y[:, 2], Y[:, 3]
    q = Y[:, 5:5 + k]
    strain = 0.5 * shapes[:, KM.SHAPE_STIFFNESS] * q**2
    elastic = strain.sum(axis=1)
    z1 = R * np.sin(theta) - rim[:, 0] * np.cos(theta)
    contact = contact_point(R, Y[:, 0], Y[:, 1], phi, theta, rim)
    Ft = np.hypot(F[:, 0], F[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(F[:, 2] > 0, Ft / F[:, 2], np.inf)
    return {"F": F, "rim": rim, "v1": V1, "kinetic": TV[:, 0], "potential": TV[:, 1], "elastic": elastic,
            "strain": strain, "z1": z1, "contact": contact, "friction": Ft, "ratio": ratio}


class _NoProgress:
    def update(self, t: float) -> None:
        pass

    def close(self) -> None:
        pass


def simulate_free_plate(cfg: Config, y0: np.ndarray, progress_bar=None, method: str = "dop853",
                        basis: Basis | None = None) -> Result:
    """The run of ``model.basis = "free-plate"`` with every mode integrated (``method``: ``dop853``, or
    ``radau``, implicit, for a stiff disk) from the rigid disk's initial state ``y0``: a
    :class:`~eulerdisk.Result` (see the module). ``eulerdisk.simulate`` calls it, or
    :func:`quasi_static_result` when :func:`choose_method` says ``quasistatic``. ``basis``: the config's
    (:func:`build_basis`), if the caller has it already."""
    basis = build_basis(cfg) if basis is None else basis
    check_supported(cfg, method)
    if method == "dop853":
        check_explicit_cost(cfg, basis)
    t, Y, status, message, counters, wall = integrate_modal(cfg, basis, y0, progress_bar, method)
    return result_from_samples(cfg, basis, t, Y, status, message, counters, wall, method)


def quasi_static_result(cfg: Config, raw, basis: Basis | None = None) -> Result:
    """The free-plate Result of the quasi-static reduction of every mode: ``raw`` is the rigid disk's
    run (``simulation.RawRun``, rigid); each coordinate takes the value that balances its load at each
    sample (``core.outputs.quasi_static_modal``: the contact force at the rim point P), its rate the
    derivative of that along the rigid motion. The rigid run's variables are kept (their residuals are
    the rigid kernel's, measured); the modes' feedback on the motion (order ``W / R``) and their own
    vibration are dropped (docs/modes.md). ``basis``: the config's (:func:`build_basis`), if the caller
    has it already."""
    from eulerdisk.config import parameter_vector
    from eulerdisk.core.outputs import quasi_static_free_modal, quasi_static_modal

    basis = build_basis(cfg) if basis is None else basis
    k = basis.k
    shapes = np.ascontiguousarray(basis.shapes)
    t0 = time.perf_counter()
    n = raw.t.size
    Q = np.zeros((n, k))
    QD = np.zeros((n, k))
    if n:
        p = parameter_vector(cfg)
        states = np.ascontiguousarray(raw.y)
        # the exact law's moment modes of each sample (simulation.moment_modes), zeros otherwise
        modes = np.zeros((n, 3)) if raw.moment_modes is None else np.ascontiguousarray(raw.moment_modes, dtype=float)
        quasi_static_modal(states, p, modes, shapes, Q, QD)
        c = raw.contact
        if c is not None and np.any(c["state"] != 0):
            YF = np.column_stack([states[:, 0], states[:, 1], c["free"][:, 0], states[:, 2:6], c["free"][:, 1:4],
                                  states[:, 6:10]])
            quasi_static_free_modal(np.ascontiguousarray(YF), c["state"], np.ascontiguousarray(c["slip_dir"]), p,
                                    modes, shapes, Q, QD)
    raw.rigid = True
    raw.method = "quasistatic"
    raw.wall_s += time.perf_counter() - t0
    res = Result.from_raw(cfg, raw)
    ds = res.columns
    for name in ("w1", "w1_dot"):
        ds.data_vars.pop(name, None)
    R = cfg.disk.radius
    theta = ds["theta"].values
    alpha = -0.5 * math.pi - ds["psi"].values
    rim = np.zeros((n, 2))  # W, W_a
    for j in range(k):
        nn, r = shapes[j, KM.SHAPE_N], shapes[j, KM.SHAPE_RIM]
        c, c1 = ((np.cos(nn * alpha), -nn * np.sin(nn * alpha)) if shapes[j, KM.SHAPE_MEMBER] < 0.5
                 else (np.sin(nn * alpha), nn * np.cos(nn * alpha)))
        rim[:, 0] += r * c * Q[:, j]
        rim[:, 1] += r * c1 * Q[:, j]
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = -rim[:, 1] * np.cos(theta) / np.sin(theta)
        second = rim[:, 1] ** 2 * np.cos(theta) ** 2 / (2.0 * R * np.sin(theta))
    strain = 0.5 * shapes[:, KM.SHAPE_STIFFNESS] * Q**2
    modal_kinetic = 0.5 * (shapes[:, KM.SHAPE_MASS] * QD**2).sum(axis=1)

    def put(name, values, units=None, long_name=None):
        u, ln = VARIABLES.get(name, MODAL_VARIABLES.get(name, (units, long_name)))
        ds[name] = Column(("t",), np.asarray(values, dtype=float), {"units": units or u, "long_name": long_name or ln})

    for j, name in enumerate(basis.names):
        mode = basis.modes[j]
        put(name, Q[:, j], "m", f"modal coordinate of the free-plate mode ({mode.n},{mode.s}), "
                                f"{name.rsplit('_', 1)[1]} member (shape normalised to 1 at the rim), "
                                f"{mode.frequency_hz:.6g} Hz as a free plate; quasi-static (balances its load)")
        put(name + "_dot", QD[:, j], "m/s", f"rate of {name} along the rigid motion (quasi-static)")
        put("strain_energy_" + name, strain[:, j], "J", f"strain energy of {name}, K q^2 / 2")
    for name, values in zip(("rim_deflection", "rim_slope", "contact_shift", "neglected_gap_term"),
                            (rim[:, 0], rim[:, 1], shift, second)):
        put(name, values)
    elastic = strain.sum(axis=1)
    kinetic = ds["kinetic_energy"].values + modal_kinetic
    put("elastic_energy", elastic)
    put("kinetic_energy", kinetic)
    energy = kinetic + ds["gravity_energy"].values + elastic
    put("energy", energy)
    s = res.summary
    s.update(basis=basis.kind, basis_coordinates=list(basis.names),
             basis_frequencies_hz=[float(f) for f in basis.frequencies_hz],
             modal_damping_ratio=float(basis.damping_ratio), method="quasistatic")
    if n:
        d = ds["dissipated"].values
        s["energy_balance_error_rel"] = float(np.max(np.abs(energy + d - energy[0])) / abs(energy[0]))
        s["max_rim_deflection_m"] = float(np.max(np.abs(rim[:, 0])))
        s["max_neglected_gap_term_m"] = float(np.max(second))
        eps, line = quasistatic_modal_warning(ds, basis)
        s["quasistatic_eps_max"] = eps
        s["model_warnings"] = list(s.get("model_warnings") or []) + ([line] if line else []) + \
            _first_order_warning(ds)
    ds.attrs.update(dataset_attributes(cfg, s, "quasistatic"))
    ds.attrs.update({"basis": basis.kind, "basis_coordinates": " ".join(basis.names)})
    return Result._from_columns(ds, s, cfg)


def quasistatic_modal_warning(ds, basis: Basis) -> tuple[float, str]:
    """``(eps, line)``: the quasi-static reduction's order ``eps = max_j ((n_j |psi'| + |phi'|) /
    omega_j)^2`` over the run (the load travels round the body frame at ``-psi'``, so mode ``j`` is
    forced at ``n_j |psi'|``, the contact force's own variation adding rates up to ``~|phi'|``), and a
    model-warning line past ``assumptions.QUASISTATIC_EPS_MAX`` (else '')."""
    from eulerdisk.assumptions import QUASISTATIC_EPS_MAX

    t = ds["t"].values
    psid = np.abs(ds["psi_dot"].values)
    phid = np.abs(ds["phi_dot"].values)
    eps_t = np.zeros(t.size)
    for j in range(basis.k):
        omega = 2.0 * math.pi * basis.frequencies_hz[j]
        eps_t = np.maximum(eps_t, ((basis.shapes[j, KM.SHAPE_N] * psid + phid) / omega) ** 2)
    if t.size == 0 or not np.any(np.isfinite(eps_t)):
        return 0.0, ""
    i = int(np.nanargmax(eps_t))
    eps = float(eps_t[i])
    if not eps > QUASISTATIC_EPS_MAX:
        return eps, ""
    first = int(np.flatnonzero(eps_t > QUASISTATIC_EPS_MAX)[0])
    return eps, (f"quasi-static reduction of the plate's modes out of its range: eps = ((n |psi'| + |phi'|) / "
                 f"omega_mode)^2 reaches {eps:.3g} at t = {t[i]:.6g} s (above {QUASISTATIC_EPS_MAX:g} from t = "
                 f"{t[first]:.6g} s), and the modal coordinates err by order eps (and 2 zeta sqrt(eps) from the "
                 f"dropped damping); solver.method = \"radau\" (or \"dop853\" where affordable) integrates the modes")


def result_from_samples(cfg: Config, basis: Basis, t, Y, status, message, counters, wall,
                        method: str = "dop853") -> Result:
    """The Result of the samples ``(t, Y)`` of :func:`integrate_modal` (integrated with ``method``)."""
    k = basis.k
    out = outputs(cfg, basis, Y)
    coords = {"x1": Y[:, 0], "y1": Y[:, 1], "z1": out["z1"]}
    for j, name in enumerate(("phi", "theta", "psi")):
        coords[name] = Y[:, 2 + j]
    for c, name in enumerate(("x1_dot", "y1_dot", "z1_dot")):
        coords[name] = out["v1"][:, c]
    for j, name in enumerate(("phi", "theta", "psi")):
        coords[name + "_dot"] = Y[:, 5 + k + j]
    return assemble_result(cfg, basis, t, coords, Y[:, 5:5 + k], Y[:, 8 + k:8 + 2 * k], out["F"], out["rim"],
                           out["kinetic"], out["potential"], Y[:, 8 + 2 * k], status, message, counters, wall, method)


def assemble_result(cfg: Config, basis: Basis, t, coords: dict, Q, QD, F, rim, kinetic, potential, dissipated,
                    status, message, counters, wall, method: str, state=None) -> Result:
    """The free-plate Result from the samples' variables: ``coords`` the centre's position and velocity and
    the angles and their rates by name, ``Q, QD`` the modal coordinates and rates, ``F`` the contact force,
    ``rim`` = (W, W_a, R delta, the neglected term), the kinetic and potential energies, the dissipated
    energy; ``state``: the contact state of each sample (the friction ratio is infinite in flight)."""
    shapes = basis.shapes
    cols: dict[str, Column] = {}

    def put(name, values, units=None, long_name=None):
        u, ln = VARIABLES.get(name, MODAL_VARIABLES.get(name, (units, long_name)))
        attrs = {"units": units or u, "long_name": long_name or ln}
        cols[name] = Column(("t",), np.asarray(values, dtype=float), attrs)

    for name in ("x1", "y1", "z1", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot", "x1_dot", "y1_dot",
                 "z1_dot"):
        put(name, coords[name])
    strain = 0.5 * shapes[:, KM.SHAPE_STIFFNESS] * Q**2
    for j, name in enumerate(basis.names):
        mode = basis.modes[j] if basis.modes else None
        what = (f"modal coordinate of the free-plate mode ({mode.n},{mode.s}), {name.rsplit('_', 1)[1]} member "
                f"(shape normalised to 1 at the rim), {mode.frequency_hz:.6g} Hz as a free plate") if mode else None
        put(name, Q[:, j], "m", what)
        put(name + "_dot", QD[:, j], "m/s", f"rate of {name}")
        put("strain_energy_" + name, strain[:, j], "J", f"strain energy of {name}, K q^2 / 2")
    put("Fx", F[:, 0])
    put("Fy", F[:, 1])
    put("Fz", F[:, 2])
    put("normal_force", F[:, 2])
    Ft = np.hypot(F[:, 0], F[:, 1])
    put("friction_force", Ft)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(F[:, 2] > 0, Ft / F[:, 2], np.inf)
    if state is not None:
        ratio = np.where(state == KC.FLIGHT, np.inf, ratio)
    put("friction_ratio", ratio)
    contact = contact_point(cfg.disk.radius, coords["x1"], coords["y1"], coords["phi"], coords["theta"], rim)
    put("contact_x", contact[:, 0])
    put("contact_y", contact[:, 1])
    elastic = strain.sum(axis=1)
    put("kinetic_energy", kinetic)
    put("elastic_energy", elastic)
    put("gravity_energy", potential - elastic)
    put("energy", kinetic + potential)
    put("dissipated", dissipated)
    for c, name in enumerate(("rim_deflection", "rim_slope", "contact_shift", "neglected_gap_term")):
        put(name, rim[:, c])
    tc = {"t": Column(("t",), np.asarray(t, dtype=float), {"units": "s", "long_name": "time"})}
    ds = Columns(cols, tc)
    summary = _summary(cfg, basis, ds, status, message, counters, wall, method)
    ds.attrs.update(dataset_attributes(cfg, summary, method))
    ds.attrs.update({"basis": basis.kind, "basis_coordinates": " ".join(basis.names)})
    return Result._from_columns(ds, summary, cfg)


def _summary(cfg: Config, basis: Basis, ds: Columns, status, message, counters, wall, method: str) -> dict:
    n = ds.sizes["t"]
    s = {key: None for key in SUMMARY_KEYS}
    s.update(status=status, message=message, contact_model="rolling", moment_law=cfg.dissipation.sgn,
             method=method, eulerdisk_version=__version__, k_per_s=float(cfg.k_per_s),
             rhs_evaluations=int(counters[0]), steps=int(counters[1]), wall_s=float(wall), model_warnings=[],
             n_impacts=0, n_slip_onsets=0, time_sliding_s=0.0, time_in_flight_s=0.0, n_moment_events=0)
    s["basis"] = basis.kind
    s["basis_coordinates"] = list(basis.names)
    s["basis_frequencies_hz"] = [float(f) for f in basis.frequencies_hz]
    s["modal_damping_ratio"] = float(basis.damping_ratio)
    if n == 0:
        return s
    e = ds["energy"].values
    d = ds["dissipated"].values
    N = ds["normal_force"].values
    W = ds["rim_deflection"].values
    s.update(
        t_final_s=float(ds["t"].values[-1]),
        theta_final_deg=math.degrees(float(ds["theta"].values[-1])),
        contact_lost_at_s=float(ds["t"].values[-1]) if status == "contact_lost" else None,
        min_normal_force_N=float(np.min(N)),
        max_friction_ratio=float(np.max(ds["friction_ratio"].values)),
        energy_balance_error_rel=float(np.max(np.abs(e + d - e[0])) / abs(e[0])),
        # z1 and the centre's rates are built from the constraints: their residuals are 0 by construction
        max_contact_height_residual_m=0.0,
        max_contact_velocity_residual_m_s=0.0,
    )
    s["max_rim_deflection_m"] = float(np.max(np.abs(W)))
    s["max_neglected_gap_term_m"] = float(np.max(ds["neglected_gap_term"].values))
    s["model_warnings"] = model_warnings(cfg, ds, method) + _first_order_warning(ds)
    return s


#: the first-order contact holds while the neglected gap term is this small against the rim deflection
FIRST_ORDER_LIMIT = 0.1


def _first_order_warning(ds) -> list[str]:
    """The run leaves the first-order contact's range where the neglected second-order gap term
    exceeds FIRST_ORDER_LIMIT of the largest rim deflection so far (docs/modes.md)."""
    W = np.abs(ds["rim_deflection"].values)
    second = ds["neglected_gap_term"].values
    scale = np.maximum.accumulate(W)
    bad = np.nonzero(second > FIRST_ORDER_LIMIT * np.maximum(scale, 1e-300))[0]
    if bad.size == 0:
        return []
    i = int(bad[0])
    t = ds["t"].values
    return [f"first-order contact of the deformed rim left its range at t = {t[i]:.6g} s (theta = "
            f"{math.degrees(float(ds['theta'].values[i])):.3g} deg): the neglected gap term "
            f"W_a^2 cos^2/(2 R sin theta) = {second[i]:.3g} m exceeds {FIRST_ORDER_LIMIT:g} of the rim deflection "
            f"({scale[i]:.3g} m); from there the contact point of a wavy rim may jump"]
