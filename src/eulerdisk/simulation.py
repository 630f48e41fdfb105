"""``simulate(config)``: Config -> plain arrays -> compiled core -> :class:`Result`.

Also the initial states of docs/model.md sec. 8 (pseudosteady, axis spin).
"""

from __future__ import annotations

import math
import signal
import sys
import time
import warnings
from dataclasses import dataclass

import numpy as np

from eulerdisk.config import (  # noqa: F401 (parameter_vector and the codes re-exported)
    DISSIPATION_MODELS,
    SGN_MODE,
    Config,
    ConfigError,
    ThinPlateWarning,
    parameter_vector,
)

STATUS_NAMES = {1: "completed", 2: "theta_min", 3: "contact_lost", 4: "slip", 5: "failed", 6: "inconsistent"}
#: ``method = "auto"`` switches from the full model (explicit DOP853) to the quasi-static
#: reduction of the bending mode when the mode is more than ``STIFF_RATIO`` times faster
#: than the rolling at launch *and* the explicit method's stability limit
#: (``h < ~3.3 / omega_bending``) would cost more than ``EXPLICIT_STEP_BUDGET`` steps
#: (~10 s of wall time here).  ``solver.method = "radau"`` (implicit Radau IIA, compiled, full
#: model) is available for stiff cases where the mode's own dynamics matter.
STIFF_RATIO = 1.0e2
EXPLICIT_STEP_BUDGET = 2.0e6


def rotation_matrix(phi: float, theta: float, psi: float) -> np.ndarray:
    """``A = Rz(phi) Rx(theta) Rz(psi)`` (paper eq. 4), numerically."""
    def rz(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    c, s = math.cos(theta), math.sin(theta)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return rz(phi) @ rx @ rz(psi)


def initial_rates(cfg: Config) -> tuple[float, float, float]:
    """``(phi', theta', psi')`` at t = 0 (docs/model.md sec. 8).

    pseudosteady: ``phi'^2 = g cot(theta0) / (R cos(theta0)/4 + 3 b/2)``, ``phi' > 0``,
    ``psi' = -phi' (cos theta0 + b/R)``, ``theta' = 0``.
    axis: ``omega = omega_axis e_PO`` decomposed as ``phi' e_z + theta' e_1 + psi' a_3``.
    """
    R = cfg.disk.radius
    th = math.radians(cfg.initial.theta0_deg)
    ph = math.radians(cfg.initial.phi0_deg)
    g = cfg.gravity.g
    if cfg.initial.mode == "pseudosteady":
        b = cfg.initial.b
        den = R * math.cos(th) / 4 + 1.5 * b
        if den <= 0:
            raise ConfigError("initial.b", f"{b!r} gives no steady motion; allowed: > -disk.radius*cos(theta0)/6")
        phid = math.sqrt(g / math.tan(th) / den)
        return phid, 0.0, -phid * (math.cos(th) + b / R)
    # axis: e_PO = (r1 - rP)/R
    e_po = np.array([-math.sin(ph) * math.cos(th), math.cos(ph) * math.cos(th), math.sin(th)])
    omega = cfg.initial.omega_axis * e_po
    a3 = np.array([math.sin(ph) * math.sin(th), -math.cos(ph) * math.sin(th), math.cos(th)])
    e1 = np.array([math.cos(ph), math.sin(ph), 0.0])
    basis = np.column_stack([np.array([0.0, 0.0, 1.0]), e1, a3])
    phid, thd, psid = np.linalg.solve(basis, omega)
    return float(phid), float(thd), float(psid)


def initial_state(cfg: Config) -> np.ndarray:
    """Integrator state at t = 0: ``[x1, y1, phi, theta, psi, w1, rates..., dissipated]``.

    The paper gives the contact point P at t = 0; the centre is ``r1 = rP - (rP - r1)``
    with ``rP - r1 = R (sin phi cos theta, -cos phi cos theta, -sin theta)``.
    """
    R = cfg.disk.radius
    ph = math.radians(cfg.initial.phi0_deg)
    th = math.radians(cfg.initial.theta0_deg)
    ps = math.radians(cfg.initial.psi0_deg)
    phid, thd, psid = initial_rates(cfg)
    x1 = cfg.initial.contact_x - R * math.sin(ph) * math.cos(th)
    y1 = cfg.initial.contact_y + R * math.cos(ph) * math.cos(th)
    w1 = 0.0 if cfg.model.rigid else cfg.initial.w1
    w1d = 0.0 if cfg.model.rigid else cfg.initial.w1_dot
    return np.array([x1, y1, ph, th, ps, w1, phid, thd, psid, w1d, 0.0])


def bending_stiffness(cfg: Config) -> float:
    """``d^2 Ve / d w1^2 = 2 pi E c^3 / (3 (1 - nu) R^2)`` [N/m] (paper eq. 7)."""
    d = cfg.disk
    return 2 * math.pi * d.youngs_modulus * d.thickness**3 / (3 * (1 - d.poisson_ratio) * d.radius**2)


def bending_frequency_estimate(cfg: Config, y: np.ndarray | None = None) -> float:
    """Angular frequency [rad/s] of the bending mode with the rigid motion's inertia coupling:
    ``sqrt(K / m_eff)``, ``m_eff`` the Schur complement of the reduced mass matrix at ``y``."""
    from eulerdisk.core._generated import reduced_system

    y = initial_state(cfg) if y is None else y
    Mr = np.zeros((4, 4))
    fr = np.zeros(4)
    reduced_system(y, parameter_vector(cfg), Mr, fr)
    Mr = np.triu(Mr) + np.triu(Mr, 1).T
    m_eff = Mr[3, 3] - Mr[3, :3] @ np.linalg.solve(Mr[:3, :3], Mr[:3, 3])
    return math.sqrt(bending_stiffness(cfg) / m_eff)


def choose_method(cfg: Config) -> str:
    """``solver.method = "auto"``: DOP853 unless the bending mode is stiff and the explicit
    stability limit would be expensive (then ``quasistatic``; see ``STIFF_RATIO``)."""
    if cfg.solver.method != "auto":
        return cfg.solver.method
    if cfg.model.rigid:
        return "dop853"
    y = initial_state(cfg)
    roll = max(abs(y[6]), abs(y[8]), 1e-9)
    omega = bending_frequency_estimate(cfg, y)
    explicit_steps = cfg.run.t_end * omega / 3.3
    stiff = omega / roll > STIFF_RATIO and explicit_steps > EXPLICIT_STEP_BUDGET
    return "quasistatic" if stiff else "dop853"


@dataclass
class RawRun:
    """What the integrator produced, before the Result layer."""

    t: np.ndarray
    y: np.ndarray
    status: str
    message: str
    rhs_evaluations: int
    steps: int
    rejected: int
    wall_s: float
    method: str
    rigid: bool = False  # the equations integrated were the rigid disk's
    contact: dict | None = None  # contact.model = coulomb: the states and events (_canonical)
    sliding_method: str | None = None  # the integrator of the sliding segments (Radau unless dop853 asked)
    #: dissipation.sgn = "exact": the moments' modes per sample (n, 3; core.stick.MODE_*), their
    #: events (t, component 0-2, mode before, mode after, energy the projection removed [J]: every
    #: component whose mode an event changed) and every change of the modes, at the moments' events
    #: and at the contact's transitions ((t, modes (3)), from the launch on: the sticking times)
    moment_modes: np.ndarray | None = None
    moment_events: list | None = None
    moment_timeline: list | None = None


class _Progress:
    """A progress bar in simulated seconds, shown once a run has taken 2 s (short runs stay
    quiet); its elapsed time counts from the first update (after any JIT compilation), not from
    the moment the bar appears, so that the rate and the time remaining are the run's."""

    DELAY_S = 2.0

    def __init__(self, t_end: float, enabled: bool, clock=time.time):
        self.bar = None
        self.t_end = t_end
        self.enabled = enabled
        self.clock = clock  # tqdm's own clock (time.time), so that its elapsed time and ours agree
        self.t0 = None  # set at the first update, after any JIT compilation
        self.last = 0.0

    def update(self, t: float):
        if not self.enabled:
            return
        now = self.clock()
        if self.t0 is None:
            self.t0 = now
            return
        if self.bar is None:
            if now - self.t0 < self.DELAY_S or t >= self.t_end:
                return
            from tqdm import tqdm

            self.bar = tqdm(total=self.t_end, unit="s(sim)", file=sys.stderr, leave=False, delay=0,
                            bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s simulated [{elapsed}<{remaining}]")
            self.bar._time = self.clock
            self.bar.start_t = self.bar.last_print_t = self.t0  # the run started at the first update
        self.bar.update(t - self.last)
        self.last = t

    def elapsed(self) -> float:
        """The elapsed time the bar shows [s] (0 before it appears)."""
        return self.bar.format_dict["elapsed"] if self.bar is not None else 0.0

    def close(self):
        if self.bar is not None:
            self.bar.close()


class compile_notice:
    """Say on stderr why the first run after an install (or an upgrade) waits: numba compiles the
    kernels the run calls, once, and caches them on disk. A context manager; nested uses are one.

    Listens to numba's ``numba:compile`` events, which fire only when a kernel is really compiled
    (never for one loaded from the cache), so that a run with every kernel cached prints nothing.
    At the first compilation it prints one line (what, why, where it is cached), then a bar of the
    kernels compiled out of the compiled core's (only those the run calls are compiled, in the
    order it calls them), and at the end how many it compiled and how long the compilations took (their
    own time: a run that compiles a kernel only when it first calls it, after an integration, does not
    count the integration). ``enabled=False`` says nothing (``eulerdisk run --quiet``, and
    :func:`simulate` without ``progress``).
    """

    _active = 0

    def __init__(self, enabled: bool = True, stream=None):
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.count = 0
        self.t0: float | None = None
        self.compile_s = 0.0  # the time inside compilations (the outermost ones: they nest)
        self._depth = 0
        self._since = 0.0
        self.bar = None
        self._listener = None

    def __enter__(self):
        if not self.enabled:
            return self
        if compile_notice._active:
            compile_notice._active += 1
            return self
        compile_notice._active = 1
        from numba.core import event

        notice = self

        class _Listener(event.Listener):
            def on_start(self, ev):
                notice._start(ev.data)

            def on_end(self, ev):
                notice._end(ev.data)

        self._listener = _Listener()
        event.register("numba:compile", self._listener)
        return self

    def __exit__(self, *exc):
        if not self.enabled:
            return False
        compile_notice._active -= 1
        if self._listener is None:
            return False
        from numba.core import event

        event.unregister("numba:compile", self._listener)
        if self.bar is not None:
            self.bar.close()
        if self.t0 is not None:
            print(f"eulerdisk: compiled {self.count} kernels in {self.compile_s:.1f} s (the run's wall_s includes "
                  f"it); later runs load them from the cache", file=self.stream, flush=True)
        return False

    @staticmethod
    def core_kernels() -> int:
        """The number of compiled functions of the package's core (``eulerdisk.core.*``)."""
        from numba.core.registry import CPUDispatcher

        return sum(isinstance(v, CPUDispatcher) and getattr(v.py_func, "__module__", "") == name
                   for name, mod in list(sys.modules.items()) if name.startswith("eulerdisk.core") and mod
                   for v in vars(mod).values())

    def _start(self, data) -> None:
        self._depth += 1
        if self._depth == 1:
            self._since = time.perf_counter()
        if self.t0 is not None:
            return
        self.t0 = self._since
        disp = data.get("dispatcher")
        where = ""
        cache = getattr(disp, "_cache", None)
        path = getattr(cache, "_cache_path", None)
        if path:
            where = f" (cached in {path})"
        print(f"eulerdisk: compiling the numerical kernels with numba, once after an install or an upgrade"
              f"{where}; this takes a minute or two", file=self.stream, flush=True)
        from tqdm import tqdm

        self.bar = tqdm(total=self.core_kernels(), unit="kernel", file=self.stream, leave=False,
                        bar_format="{desc}{n}/{total} kernels [{elapsed}] {postfix}", desc="compiling: ")

    def _end(self, data) -> None:
        self._depth -= 1
        if self._depth == 0:
            self.compile_s += time.perf_counter() - self._since
        disp = data.get("dispatcher")
        if not getattr(getattr(disp, "py_func", None), "__module__", "").startswith("eulerdisk."):
            return  # numba's own overloads (np.empty, ...), compiled along with the kernels
        self.count += 1
        if self.bar is not None:
            self.bar.set_postfix_str(disp.__name__, refresh=False)
            self.bar.update(1)


def _append_sample(out_t: np.ndarray, out_y: np.ndarray, k: int, t: float, y: np.ndarray):
    """Write ``(t, y)`` as sample ``k`` (the state where a run stopped), growing the buffers if
    they are full; returns ``(out_t, out_y, k + 1)``."""
    if k >= out_t.shape[0]:
        out_t = np.resize(out_t, k + 1)
        out_y = np.resize(out_y, (k + 1, out_y.shape[1]))
    out_t[k] = t
    out_y[k] = y
    return out_t, out_y, k + 1


class _Segment:
    """One contact state's stretch of a run: samples ``[k0, k1)`` of the sample buffer (rows in
    that state's integrator layout, ``core.layout``), its state, onset slip direction and
    sliding layout (``polar``), and the energy the transitions before it removed
    (``impact_loss``) [J]."""

    __slots__ = ("k0", "k1", "state", "slip_dir", "impact_loss", "friction_work", "polar")

    def __init__(self, k0, state, slip_dir, impact_loss, friction_work, polar=False):
        self.k0 = k0
        self.k1 = k0
        self.state = state
        self.slip_dir = slip_dir
        self.impact_loss = impact_loss
        self.friction_work = friction_work  # at the segment's start (rolling keeps it)
        self.polar = polar


#: event kinds of a run's ``event`` dimension (``Result``: ``event_kind``)
EVENT_KINDS = ("slip", "stick", "lift_off", "impact", "chatter_end")


class _Stepper:
    """The compiled loop of ``method`` for states of ``n`` entries, with its memory."""

    def __init__(self, method: str, y: np.ndarray, f: np.ndarray, p: np.ndarray, rigid: bool, rtol: float,
                 atol: float):
        from eulerdisk.core import integrate as I

        if method == "radau":
            from eulerdisk.core import radau as RD

            self.h = I.initial_step(y, f, p, rigid, rtol, atol, 3)
            self.chunk = RD.radau_chunk
            self.extra = (*RD.new_work(y.size), RD.RADAU_C, RD.RADAU_E, RD.RADAU_T, RD.RADAU_TI, RD.RADAU_P,
                          RD.MU_REAL, RD.MU_COMPLEX)  # its memory between chunks, then its coefficients
        else:
            self.h = I.initial_step(y, f, p, rigid, rtol, atol)
            self.chunk = I.integrate_chunk
            self.extra = (I.DOP_A, I.DOP_B, I.DOP_E3, I.DOP_E5, I.DOP_D, I.DOP_A_EXTRA)  # its coefficients


def _run_compiled(cfg: Config, y0: np.ndarray, p: np.ndarray, progress: bool, rigid: bool | None = None,
                  method: str = "dop853") -> RawRun:
    """Drive a compiled loop (``dop853``: explicit, :func:`~eulerdisk.core.integrate.integrate_chunk`;
    ``radau``: implicit, :func:`~eulerdisk.core.radau.radau_chunk`) chunk by chunk, growing the
    sample buffers, showing progress and keeping what was computed on Ctrl-C or a failure.

    With ``contact.model = "coulomb"`` the run goes on through the contact's transitions
    (``core.contact``): each is an event of the loop, after which the state is rebuilt in the
    new contact state's layout and the loop restarts (docs/contact.md)."""
    from eulerdisk.core import contact as CT
    from eulerdisk.core import integrate as I
    from eulerdisk.core import layout as LY

    rigid = cfg.model.rigid if rigid is None else rigid
    coulomb = cfg.contact.model == "coulomb"
    p = p.copy()
    p[LY.P_RIGID] = 1.0 if rigid else 0.0
    p[LY.P_CONTACT_STATE] = LY.ROLLING
    t_end = cfg.run.t_end
    dt = cfg.run.output_dt
    n_total = int(math.floor(t_end / dt + 1e-9)) + 2
    # the sample buffers grow as the run goes: a long t_end that an event cuts short must
    # not allocate its whole grid up front; each chunk writes at most CHUNK_SAMPLES samples
    chunk_samples = 50_000
    cap = min(n_total, 2 * chunk_samples + 3)
    width = LY.N_FLIGHT if coulomb else y0.size  # a row holds the widest state of the run
    out_t = np.empty(cap)
    out_y = np.empty((cap, width))
    counters = np.zeros(3, dtype=np.int64)
    y = y0.copy()
    exact = p[LY.P_SGN_EXACT] > 0.5
    if exact:  # the moments' modes at launch (core.stick)
        from eulerdisk.core import stick as ST

        y[10] += ST.initial_modes(y, p, rigid)
    moment_events: list[tuple] = []
    f = np.empty_like(y)
    I.rhs(y, p, rigid, f)
    counters[0] += 1
    rtol, atol = cfg.solver.rtol, cfg.solver.atol
    stepper = _Stepper(method, y, f, p, rigid, rtol, atol)
    h_max = cfg.solver.max_step or np.inf
    mu_max = cfg.run.mu_max or 0.0
    if coulomb:  # the slip event of the rolling state (mu = 0: any friction force slips)
        mu_max = max(p[LY.P_MU_STATIC], 1e-300) if math.isfinite(p[LY.P_MU_STATIC]) else 0.0
    theta_min = math.radians(cfg.run.theta_min_deg)
    t = 0.0
    k = 0
    status, message = "failed", ""
    bar = _Progress(t_end, progress)
    wall0 = time.perf_counter()
    n_chunks = 200
    state = LY.ROLLING
    slip_dir = (1.0, 0.0)
    sliding_method = None  # the integrator of the sliding segments, if any
    v_polar = p[LY.P_V_POLAR]  # set per segment: only Radau's sliding goes polar (_set_polar)
    p[LY.P_V_POLAR] = math.inf
    if coulomb:  # a launch whose rolling would need more friction than mu N starts sliding
        yf0 = CT.to_free(y, LY.ROLLING, p)[0]
        if cfg.initial.gap > 0 or cfg.initial.gap_rate > 0:  # launched above the table: flight
            yf0[2] += cfg.initial.gap
            yf0[9] += cfg.initial.gap_rate
            state = LY.FLIGHT
        else:
            state, yf0, slip_dir = CT.settle(yf0, p, rigid)
        if state != LY.ROLLING:
            p[LY.P_CONTACT_STATE] = state
            p[LY.P_SLIP_DIR:LY.P_SLIP_DIR + 2] = slip_dir
            seg_method = _segment_method(cfg, method, state, rigid)
            _set_polar(p, state, seg_method, v_polar, yf0)
            y = CT.from_free(yf0, state, float(y[10]), 0.0, p)
            if exact:  # the modes again, in the state of the launch
                y[DISSIPATED[state]] += _moment_modes_for(y, p, rigid, state)
            f = np.empty_like(y)
            I.rhs(y, p, rigid, f)
            if state == LY.SLIDING:
                sliding_method = seg_method
            stepper = _Stepper(seg_method, y, f, p, rigid, rtol, atol)
    moment_segments = [(0, 0.0, p[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3].copy())]
    segments = [_Segment(0, state, slip_dir, 0.0, 0.0, p[LY.P_SLIP_POLAR] > 0.5)]
    events: list[tuple] = []
    painleve_launch = state == LY.SLIDING and CT.sliding_contact(yf0, p, rigid, slip_dir)[1] <= 0
    if painleve_launch:  # the compliance event is armed only above 0: the launch is checked here
        status, message = "inconsistent", (
            "Painleve-like inconsistency at launch (t = 0): sliding would start with a normal compliance <= 0 "
            "(no normal force keeps the disk on the table; docs/contact.md)")
        out_t, out_y, k = _append_sample(out_t, out_y, k, 0.0, _row(y, width))
    try:
        code = I.RUNNING
        chunk = 0
        while not painleve_launch:
            chunk += 1
            t_stop = min(t_end, t_end * chunk / n_chunks, (k + chunk_samples) * dt)
            need = min(n_total + 1, k + chunk_samples + 3)
            if need > cap:
                cap = min(n_total + 1, max(need, 2 * cap))
                out_t = np.resize(out_t, cap)
                out_y = np.resize(out_y, (cap, width))
            code, t, stepper.h, k = stepper.chunk(
                t, y, f, stepper.h, t_end, t_stop, 10**9, p, rigid, rtol, atol, h_max,
                theta_min, mu_max, dt, out_t, out_y, k, counters, *stepper.extra,
            )
            bar.update(t)
            if code == I.RUNNING:
                continue
            if exact and I.MOMENT_1 <= code <= I.MOMENT_1 + 2:
                # a moment component sticks or slips: the event state (sample k - 1) is dropped as at
                # a contact transition, the modes are settled and the loop restarts
                k -= 1
                i = code - I.MOMENT_1
                modes_before = p[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3].astype(int)
                sticking = modes_before[i] == ST.MODE_STICK
                loss = ST.settle(y, p, rigid, [] if sticking else [i], [i] if sticking else [], CT.moment_ops(state))
                y[DISSIPATED[state]] += loss
                modes_after = p[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3].astype(int)
                for j in (i, *(c for c in range(3) if c != i and modes_after[c] != modes_before[c])):
                    # the event's component, then any other that settle released
                    moment_events.append((t, j, int(modes_before[j]), int(modes_after[j]), loss if j == i else 0.0))
                moment_segments.append((k, t, p[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3].copy()))
                zeno = CT.zeno_message([e[0] for e in moment_events[-CT.ZENO_EVENTS:]], t,
                                       "stick-slip events of the dissipative moment", "docs/dissipation.md")
                if zeno:
                    status, message = "zeno", zeno
                    break
                I.rhs(y, p, rigid, f)
                counters[0] += 1
                h_prev = stepper.h
                stepper = _Stepper(_segment_method(cfg, method, state, rigid), y, f, p, rigid, rtol, atol)
                stepper.h = h_prev
                if t >= t_end:
                    code = I.COMPLETED
                    break
                continue
            if not coulomb or code not in (I.CONTACT_LOST, I.SLIP, I.POLAR):
                break
            # a transition of the contact: the event state was written as sample k - 1; it is
            # dropped (the grid stays regular) and the run goes on in the new state
            k -= 1
            segments[-1].k1 = k
            yf, dissipated, friction = CT.to_free(y, state, p)
            if code == I.POLAR:  # not a transition of the contact: the sliding state changes its form
                last = segments[-1]
                p[LY.P_SLIP_POLAR] = 1.0
                y = CT.from_free(yf, state, dissipated, friction, p)
                f = np.empty_like(y)
                I.rhs(y, p, rigid, f)
                counters[0] += 1
                stepper = _Stepper(_segment_method(cfg, method, state, rigid), y, f, p, rigid, rtol, atol)
                segments.append(_Segment(k, state, last.slip_dir, last.impact_loss, friction, True))
                if t >= t_end:
                    code = I.COMPLETED
                    break
                continue
            if state == LY.ROLLING:  # rolling does not integrate the friction work: it keeps it
                friction = segments[-1].friction_work
            energy_before = CT.total_energy(yf, p)
            new_dir = (1.0, 0.0)
            if state == LY.ROLLING and code == I.SLIP:
                kind = "slip"
                lam = CT.rolling_force(yf, p, rigid)
                ft = math.hypot(lam[0], lam[1])
                new_state, new_dir = LY.SLIDING, (-lam[0] / ft, -lam[1] / ft)
            elif state == LY.SLIDING and code == I.SLIP:
                kind = "stick"
                new_state, yf, new_dir = CT.settle(yf, p, rigid)
            elif state in (LY.ROLLING, LY.SLIDING):  # the normal force reached 0
                kind = "lift_off"
                new_state = LY.FLIGHT
            else:  # the gap closed
                kind = "impact"
                imp = CT.impact(yf, p, cfg.contact.restitution, rigid)
                if not imp.consistent:
                    status, message = "inconsistent", (
                        f"Painleve-like impact at t = {t:.9g} s: no Coulomb impulse gives the rim a normal velocity "
                        f">= 0 (docs/contact.md)")
                    break
                yf = imp.yf
                if imp.vn_after > 0.5 * cfg.gravity.g * CT.CHATTER_FLIGHT_S:
                    # the bounce starts from the table (the event fired gap_arm below it), so that
                    # the impact event is armed at once however short the flight
                    yf[2] = p[1] * math.sin(yf[4])
                    new_state = LY.FLIGHT
                else:
                    new_state, yf, new_dir = CT.settle(yf, p, rigid)
                    if imp.chatter_end:
                        kind = "chatter_end"
            loss = energy_before - CT.total_energy(yf, p)
            events.append((t, kind, state, new_state, loss))
            if new_state == LY.SLIDING and CT.sliding_contact(yf, p, rigid, new_dir)[1] <= 0:
                status, message = "inconsistent", (
                    f"Painleve-like inconsistency at t = {t:.9g} s: sliding would start with a normal compliance "
                    f"<= 0 (no normal force keeps the disk on the table; docs/contact.md)")
                break
            zeno = CT.zeno_message([e[0] for e in events[-CT.ZENO_EVENTS:]], t, "contact events", "docs/contact.md")
            if zeno:
                status, message = "zeno", zeno
                break
            state = new_state
            p[LY.P_CONTACT_STATE] = state
            p[LY.P_SLIP_DIR] = new_dir[0]
            p[LY.P_SLIP_DIR + 1] = new_dir[1]
            seg_method = _segment_method(cfg, method, state, rigid)
            _set_polar(p, state, seg_method, v_polar, yf)
            y = CT.from_free(yf, state, dissipated, friction, p)
            if exact:  # the moments' modes in the new contact state (none act in flight)
                y[DISSIPATED[state]] += _moment_modes_for(y, p, rigid, state)
                moment_segments.append((k, t, p[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3].copy()))
            f = np.empty_like(y)
            I.rhs(y, p, rigid, f)
            counters[0] += 1
            if state == LY.SLIDING:
                sliding_method = seg_method
            stepper = _Stepper(seg_method, y, f, p, rigid, rtol, atol)
            segments.append(_Segment(k, state, new_dir, segments[-1].impact_loss + loss, friction,
                                     p[LY.P_SLIP_POLAR] > 0.5))
            if t >= t_end:
                code = I.COMPLETED
                break
        if status not in ("inconsistent", "zeno"):
            status = STATUS_NAMES[code]
        if code == I.FAILED:
            message = f"step size underflow at t = {t:.9g} s"
        elif code == I.INCONSISTENT:
            message = (f"Painleve-like inconsistency at t = {t:.9g} s: the sliding disk's normal compliance vanished "
                       f"(no normal force keeps it on the table; docs/contact.md)")
        elif code == I.COMPLETED and (k == 0 or out_t[k - 1] < t):
            out_t, out_y, k = _append_sample(out_t, out_y, k, t, _row(y, width))
    except KeyboardInterrupt:
        status, message = "interrupted", f"interrupted by the user at t = {t:.9g} s"
    except ArithmeticError as err:  # the kernels use numpy's error model; this is a backstop
        status, message = "failed", f"{type(err).__name__}: {err} at t = {t:.9g} s"
    finally:
        bar.close()
    if status in ("failed", "interrupted") and k and out_t[k - 1] < t:
        out_t, out_y, k = _append_sample(out_t, out_y, k, t, _row(y, width))
    segments[-1].k1 = k
    raw = RawRun(out_t[:k].copy(), out_y[:k].copy(), status, message, int(counters[0]), int(counters[1]),
                 int(counters[2]), time.perf_counter() - wall0, method, rigid)
    if exact:
        modes = np.zeros((k, 3), dtype=np.int8)
        for k0, _t, m in moment_segments:
            modes[k0:] = m
        raw.moment_modes, raw.moment_events = modes, moment_events
        raw.moment_timeline = [(t0, m) for _k, t0, m in moment_segments]
    if coulomb:
        raw.y, raw.contact = _canonical(raw.y, segments, events, p)
        raw.sliding_method = sliding_method
    return raw


#: the index of the dissipated energy in each contact state's integrator layout (core.layout)
DISSIPATED = {0: 10, 1: 12, 2: 14}


def _moment_modes_for(y: np.ndarray, p: np.ndarray, rigid: bool, state: int) -> float:
    """Set the exact moment law's modes at the start of a segment in ``state`` (the rolling or
    sliding state ``y``: :func:`~eulerdisk.core.stick.initial_modes`; flight: none act,
    :func:`~eulerdisk.core.stick.flight_modes`). Returns the energy [J] the projections removed."""
    from eulerdisk.core import contact as CT
    from eulerdisk.core import layout as LY
    from eulerdisk.core import stick as ST

    if state == LY.FLIGHT:
        ST.flight_modes(p)
        return 0.0
    return ST.initial_modes(y, p, rigid, CT.moment_ops(state))


def _set_polar(p: np.ndarray, state: int, seg_method: str, v_polar: float, yf: np.ndarray) -> None:
    """Set the sliding layout of a segment starting at ``yf`` in ``p``: the polar form (at once
    if ``|v_P| >= v_polar``, else from the ``POLAR`` event on) only for Radau, whose simplified
    Newton iteration it is for (``core.free.sliding_to_free``). DOP853 keeps the Cartesian
    form, which the polar one does not improve for it: on the toy's first creeping slip (mu =
    0.3, 24.1-25.4 s) 5.25-5.42 M rhs evaluations in polar form against 5.36 M."""
    from eulerdisk.core import contact as CT
    from eulerdisk.core import layout as LY

    p[LY.P_V_POLAR] = v_polar if seg_method == "radau" else math.inf
    p[LY.P_SLIP_POLAR] = 1.0 if state == LY.SLIDING and CT.polar_layout(yf, p) else 0.0


def _segment_method(cfg: Config, method: str, state: int, rigid: bool) -> str:
    """The integrator of a segment: sliding is integrated with Radau unless ``solver.method =
    "dop853"`` says otherwise. Where slip starts or ends the slip speed is small and the
    friction's direction relaxes at a rate ``~ mu N / (m_eff |v_P|)``: stiff, so that the
    explicit method's steps shrink with ``|v_P|``. Measured: the toy's (rigid) creeping slip,
    230 000 DOP853 steps in 0.09 s; the paper's disk (deformable) with mu = 0.2 over 8 s, 3.2 M
    rhs evaluations on DOP853 against 0.53 M with its sliding on Radau (the polar slip velocity
    and its error weight, ``core.layout.error_scale``; docs/contact.md). Rolling and flight keep
    the run's method."""
    from eulerdisk.core import layout as LY

    if state == LY.SLIDING and cfg.solver.method != "dop853":
        return "radau"
    return method


def _row(y: np.ndarray, width: int) -> np.ndarray:
    out = np.zeros(width)
    out[: y.size] = y
    return out


def _canonical(Y: np.ndarray, segments: list, events: list, p: np.ndarray) -> tuple[np.ndarray, dict]:
    """The samples of a run with contact states as the rolling layout's 11 columns (``dissipated``
    then counting all of it: moment, damping, friction and transitions) and the contact's own
    columns (``RawRun.contact``)."""
    from eulerdisk.core import layout as LY
    from eulerdisk.core.free import rim_velocity

    n = Y.shape[0]
    R = p[1]
    y11 = np.empty((n, LY.N_ROLLING))
    state = np.zeros(n, dtype=np.int8)
    free = np.full((n, 4), np.nan)  # z1, x1', y1', z1' of the sliding and flight samples
    friction = np.zeros(n)
    impact = np.zeros(n)
    slip_dir = np.zeros((n, 3))  # the friction's direction and the speed that turns it (core.free.slip_direction)
    vb = p[LY.P_V_BLEND]
    for sg in segments:
        a, b = sg.k0, min(sg.k1, n)
        if b <= a:
            continue
        rows = Y[a:b]
        state[a:b] = sg.state
        slip_dir[a:b, :2] = sg.slip_dir
        impact[a:b] = sg.impact_loss
        if sg.state == LY.ROLLING:
            y11[a:b] = rows[:, :11]
            friction[a:b] = sg.friction_work
        elif sg.state == LY.SLIDING:
            y11[a:b] = rows[:, [0, 1, 2, 3, 4, 5, 8, 9, 10, 11, 12]]
            ph, th, phd, thd, psd = rows[:, 2], rows[:, 3], rows[:, 8], rows[:, 9], rows[:, 10]
            if sg.polar:  # (rho, alpha)
                sx, sy, d = np.cos(rows[:, 7]), np.sin(rows[:, 7]), rows[:, 6]
                vx, vy = d * sx, d * sy
            else:
                vx, vy = rows[:, 6], rows[:, 7]
                if p[LY.P_FRICTION_LAW] == LY.FRICTION_SMOOTH:
                    d = np.hypot(vx, vy)
                    safe = np.where(d > 0, d, 1.0)
                    sx, sy = np.where(d > 0, vx / safe, 1.0), np.where(d > 0, vy / safe, 0.0)
                else:
                    bx, by = vx + vb * sg.slip_dir[0], vy + vb * sg.slip_dir[1]
                    d = np.hypot(bx, by)
                    sx, sy = bx / d, by / d
            slip_dir[a:b] = np.column_stack([sx, sy, d])
            ux, uy = rim_velocity.py_func(R, ph, th, phd, thd, psd)  # numpy on the columns: no compiled variant
            free[a:b] = np.column_stack([R * np.sin(th), vx - ux, vy - uy, R * np.cos(th) * thd])
            friction[a:b] = rows[:, 13]
        else:
            y11[a:b] = rows[:, [0, 1, 3, 4, 5, 6, 10, 11, 12, 13, 14]]
            free[a:b] = rows[:, [2, 7, 8, 9]]
            friction[a:b] = rows[:, 15]
    y11[:, 10] += friction + impact
    contact = {"state": state, "free": free, "friction_work": friction, "impact_loss": impact,
               "slip_dir": slip_dir, "events": events}
    return y11, contact


def moment_modes(raw: RawRun) -> np.ndarray:
    """The moments' modes of each sample (``(n, 3)`` floats for the compiled evaluations; zeros,
    the pointwise sign, unless the run used the exact moment law)."""
    if raw.moment_modes is None:
        return np.zeros((raw.t.size, 3))
    return np.ascontiguousarray(raw.moment_modes, dtype=float)


def _run_quasistatic(cfg: Config, y0: np.ndarray, p: np.ndarray, progress: bool) -> RawRun:
    """Quasi-static reduction of the bending mode: integrate the rigid disk, then give ``w1``
    the value that balances its forcing at each sample (``core.outputs.quasi_static_w1``);
    ``w1'`` is the time derivative of that along the rigid motion
    (``core.outputs.quasi_static_w1_rate``), independent of the sampling.

    For disks whose bending mode is far faster than the rolling (the toy, coins). The
    mode's free vibration and its feedback on the rigid motion (O(w1/R)) are dropped.
    """
    from eulerdisk.core.outputs import quasi_static_w1, quasi_static_w1_rate  # rolling samples

    y = y0.copy()
    y[5] = 0.0
    y[9] = 0.0
    raw = _run_compiled(cfg, y, p, progress, rigid=True)
    t0 = time.perf_counter()
    if raw.t.size:
        states = np.ascontiguousarray(raw.y)
        w1 = np.empty(raw.t.size)
        w1_dot = np.empty(raw.t.size)
        modes = moment_modes(raw)
        quasi_static_w1(states, p, modes, w1)
        quasi_static_w1_rate(states, w1, p, modes, w1_dot)
        if raw.contact is not None and np.any(raw.contact["state"] != 0):
            from eulerdisk.core.outputs import quasi_static_free_w1

            c = raw.contact
            YF = np.column_stack([states[:, 0], states[:, 1], c["free"][:, 0], states[:, 2:6], c["free"][:, 1:4],
                                  states[:, 6:10]])
            quasi_static_free_w1(np.ascontiguousarray(YF), c["state"], np.ascontiguousarray(c["slip_dir"]), p,
                                 modes, w1, w1_dot)
        raw.y[:, 5] = w1
        raw.y[:, 9] = w1_dot
    raw.method = "quasistatic"
    raw.wall_s += time.perf_counter() - t0
    return raw


def check_initial_contact(cfg: Config, y0: np.ndarray, p: np.ndarray) -> None:
    """An initial state whose normal force is not positive cannot start in contact with the
    table: raise :class:`ConfigError` naming the fields that set it."""
    from eulerdisk.core.integrate import force_of, rhs

    dy = np.empty_like(y0)
    rhs(y0, p, cfg.model.rigid, dy)
    lam = np.empty(3)
    force_of(y0, dy, p, lam)
    if not lam[2] > 0:
        fields = "initial.w1, initial.w1_dot" + (", initial.omega_axis" if cfg.initial.mode == "axis" else "")
        raise ConfigError("initial", f"the normal force at t = 0 would be {lam[2]:.6g} N <= 0, so the disk "
                                     f"cannot start on the table; allowed: states with N(0) > 0 (check {fields})")


def predicted_samples(cfg: Config, *, coarse: bool = True, t_limit: float | None = None) -> tuple[int, float]:
    """How many samples a run of ``cfg`` will write, and the time it will end at.

    The upper bound is the grid up to ``run.t_end``. A run that an event may end first
    (``theta < run.theta_min_deg``, the contact lost, slip) is predicted with ``coarse``: the
    rigid disk integrated at ``rtol = 1e-6`` with samples far apart (a small fraction of the
    run's own cost); its end time gives the count. The deformable disk's end differs from the
    rigid one's by O(w1/R): the count is within 0.1 % for the presets (tests/test_faults.py).
    The pre-run uses the regularised moment law (``dissipation.sgn = "tanh"``) whatever the
    run's: a smooth right-hand side at the loose tolerance (with the exact law at ``rtol =
    1e-6`` the rigid toy's stick-slip of theta' while sliding underflowed the step at 86.6 s;
    with tanh it ends at 98.43999 s, the exact run at 98.44002 s). A pre-run that fails
    predicts nothing: the bound is given. ``t_limit`` stops the pre-run there: a run still
    going at ``t_limit`` is given the bound.
    """
    dt = cfg.run.output_dt
    t_end = cfg.run.t_end
    bound = int(math.floor(t_end / dt + 1e-9)) + 2
    horizon = t_end if t_limit is None else min(t_end, t_limit)
    if not coarse or horizon <= 0:
        return bound, t_end
    quick = cfg.replace({"solver.rtol": max(cfg.solver.rtol, 1e-6), "solver.atol": max(cfg.solver.atol, 1e-9),
                         "run.t_end": horizon, "run.output_dt": max(dt, horizon / 200.0),
                         "dissipation.sgn": "tanh"})
    p = parameter_vector(quick)
    y0 = initial_state(quick)
    raw = _run_compiled(quick, y0, p, progress=False, rigid=True)
    if raw.status in ("completed", "failed") or raw.t.size == 0:
        return bound, t_end
    t_stop = float(raw.t[-1])
    return min(bound, int(math.floor(t_stop / dt + 1e-9)) + 2), t_stop


def integrate(cfg: Config, progress: bool = False) -> RawRun:
    """Run the integrator chosen by ``solver.method`` and return the raw samples."""
    p = parameter_vector(cfg)
    y0 = initial_state(cfg)
    if cfg.initial.gap == 0 and cfg.initial.gap_rate == 0:
        check_initial_contact(cfg, y0, p)
    method = choose_method(cfg)
    if method == "quasistatic":
        return _run_quasistatic(cfg, y0, p, progress)
    return _run_compiled(cfg, y0, p, progress, method=method)


def simulate(config: Config, *, progress: bool = False):
    """Simulate the disk described by ``config`` and return a :class:`~eulerdisk.Result`.

    The run ends at ``run.t_end`` or at the first event that ends it (``theta <
    run.theta_min_deg``; with the rolling contact also normal force <= 0 and ``|F_t|/N >
    run.mu_max``; with ``contact.model = "coulomb"`` slip, lift-off and impacts are transitions
    of the run, and a Painleve-like inconsistency or an accumulation of events ends it with
    status ``inconsistent`` or ``zeno``: docs/contact.md); the result's ``status`` says which.
    A solver failure or Ctrl-C does not raise: the result holds what was computed, with
    status ``failed`` or ``interrupted``.  An impossible initial state (no steady motion
    for ``initial.b``, a normal force <= 0 at t = 0) raises :class:`ConfigError`.
    """
    from eulerdisk.result import Result

    if not isinstance(config, Config):
        raise TypeError("simulate() takes an eulerdisk.Config (see eulerdisk.load_preset)")
    old = None
    if progress and signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        old = signal.signal(signal.SIGINT, signal.default_int_handler)
    if config.model.basis == "free-plate":
        from eulerdisk import modal

        modal.check_supported(config)
        with warnings.catch_warnings():  # the config's own ThinPlateWarning was given when it was made
            warnings.simplefilter("ignore", ThinPlateWarning)
            rigid_cfg = config.replace({"model.rigid": True})
        y0 = initial_state(rigid_cfg)
        with compile_notice(enabled=progress):
            try:
                basis = modal.build_basis(config)  # once: the quadrature of its rows takes ~0.2-0.5 s
                method = modal.choose_method(config, basis, y0)
                modal.check_supported(config, method)
                if method == "quasistatic":
                    p = parameter_vector(config)
                    if config.initial.gap == 0 and config.initial.gap_rate == 0:
                        check_initial_contact(rigid_cfg, y0, p)
                    raw = _run_compiled(config, y0, p, progress, rigid=True)
                    return modal.quasi_static_result(config, raw, basis)
                if config.contact.model == "coulomb":
                    from eulerdisk import modal_contact

                    return modal_contact.simulate_contact(config, y0, _Progress(config.run.t_end, progress), basis)
                return modal.simulate_free_plate(config, y0, _Progress(config.run.t_end, progress), method, basis)
            finally:
                if old is not None:
                    signal.signal(signal.SIGINT, old)
    with compile_notice(enabled=progress):
        try:
            raw = integrate(config, progress=progress)
        finally:
            if old is not None:
                signal.signal(signal.SIGINT, old)
        return Result.from_raw(config, raw)
