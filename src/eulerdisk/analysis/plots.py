"""The paper's figures and the diagnostics of one run (matplotlib's object API, Agg).

Two sets of axes. A run of the paper's disk (:func:`paper_axes`: the steel disk of Villanueva
& Epstein (2005), or its Fig. 8 variant with E halved, whatever the other settings) is drawn
on the paper's axes, eq. 20: ``k t`` on the time axis, ``w1/R``, ``psi'/k`` and forces over
``E R c``, with ``k = sqrt(nu E / (rho c R))`` (docs/model.md sec. 7). Any other disk (the toy, the
quarter, a config of one's own) is drawn in physical units: seconds, metres (with an SI
prefix chosen for the data), rad/s and newtons.

Drawing costs the same for 10^4 and 10^6 samples: a long series is reduced, before it is
drawn, to the minimum and the maximum of each of :data:`ENVELOPE_BINS` bins of time
(:func:`envelope_indices`, tsdownsample's MinMax), more bins than the axes have pixel columns,
so that the plotted line reaches every extreme of the data and the picture is the one the full
series would give. The points drawn are samples of the data, never averages.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

#: bins of the min/max envelope along the time axis: about 1.7x the ~600 pixel columns of a
#: 7 in wide axes at 110 dpi, so that every pixel column holds at least one whole bin
ENVELOPE_BINS = 1024
#: the paper's steel disk (Sec. III): radius, thickness, density, Poisson's ratio and the
#: Young's moduli of its Figs 3-7, 9-11 (193 GPa) and Fig. 8 (E halved)
PAPER_DISK = {"radius": 0.5, "thickness": 0.01, "density": 7860.0, "poisson_ratio": 0.30}
PAPER_MODULI = (193e9, 96.5e9)


def paper_axes(cfg) -> bool:
    """Whether ``cfg``'s figures use the paper's scaled axes: the disk is the paper's steel disk
    (:data:`PAPER_DISK`, E one of :data:`PAPER_MODULI`), the one its figures show."""
    d = cfg.disk
    return (all(getattr(d, k) == v for k, v in PAPER_DISK.items())
            and any(d.youngs_modulus == e for e in PAPER_MODULI))


def envelope_indices(x: np.ndarray, ys, n_bins: int = ENVELOPE_BINS) -> np.ndarray:
    """The indices of the samples to draw for the series ``ys`` (one or several) against ``x``.

    For each series, the index of its minimum and of its maximum in each of ``n_bins`` bins of
    ``x`` (tsdownsample's MinMax; NaN-aware: a bin holding a NaN keeps it, so gaps stay gaps);
    the union over the series, with the first and the last sample, in order. A series of at
    most ``4 n_bins`` samples is kept whole.

    Parameters
    ----------
    x : numpy.ndarray
        Increasing abscissae (the sample times).
    ys : numpy.ndarray or sequence of numpy.ndarray
        Series of ``x``'s length.
    n_bins : int
        Bins along ``x``.

    Returns
    -------
    numpy.ndarray
        Sorted unique indices into ``x``.
    """
    x = np.ascontiguousarray(x, dtype=float)
    series = [ys] if isinstance(ys, np.ndarray) and ys.ndim == 1 else list(ys)
    n = x.size
    if n <= 4 * n_bins:
        return np.arange(n)
    from tsdownsample import MinMaxDownsampler, NaNMinMaxDownsampler

    keep = [np.array([0, n - 1])]
    for y in series:
        y = np.ascontiguousarray(y, dtype=float)
        down = NaNMinMaxDownsampler() if np.isnan(y).any() else MinMaxDownsampler()
        keep.append(np.asarray(down.downsample(x, y, n_out=2 * n_bins), dtype=np.int64))
    return np.unique(np.concatenate(keep))


def plot_envelope(ax, x, y, *args, **kw):
    """``ax.plot(x, y, ...)`` of the min/max envelope of a long series (:func:`envelope_indices`)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    i = envelope_indices(x, y)
    return ax.plot(x[i], y[i], *args, **kw)


#: zlib level of the PNGs: 1 encodes the run's 8 figures in 0.04 s instead of 0.18 s (level 6), the
#: files ~25 % larger (line plots on white compress well either way)
PNG_COMPRESS_LEVEL = 1
#: the figures' margins (fractions of the figure) for 7 in wide figures with sci-notation ticks
#: and a title: fixed, so that saving draws each figure once (tight or constrained layout measure
#: every text first and doubled the cost of the run's figures)
MARGINS_IN = {"left": 0.11, "right": 0.97, "bottom": 0.12, "top": 0.92, "hspace": 0.12}


def new_figure(nrows: int = 1, ncols: int = 1, *, figsize=(7.0, 4.2), dpi: int = 110, **subplot_kw):
    """A figure and its axes, from matplotlib's object API (no pyplot: nothing global to close).

    Returns ``(figure, axes)``; ``axes`` as :meth:`matplotlib.figure.Figure.subplots` gives it."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    axes = fig.subplots(nrows, ncols, **subplot_kw)
    fig.subplots_adjust(**MARGINS_IN)  # fixed margins: a layout engine measures every text twice
    fig._eulerdisk_margins = True
    return fig, axes


def _save(fig, path: Path) -> None:
    """Write ``fig`` as a PNG at ``path``, atomically, and release it (also a pyplot figure)."""
    from eulerdisk._atomic import atomic_path

    try:
        with atomic_path(path, suffix=".png") as tmp:
            if fig.get_layout_engine() is None and getattr(fig, "_eulerdisk_margins", None) is None:
                fig.tight_layout()  # a pyplot figure of the report's: laid out as before
            fig.savefig(tmp, format="png", pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    finally:
        plt = sys.modules.get("matplotlib.pyplot")
        if plt is not None:
            plt.close(fig)


def si_scale(values: np.ndarray, unit: str) -> tuple[float, str]:
    """A factor and a label that show ``values`` (in ``unit``) with an SI prefix: the prefix of
    the largest power of 1000 below their largest magnitude (none for 0, and none outside
    nano to giga). ``(1e6, "µm")`` for bending amplitudes of micrometres."""
    v = np.asarray(values, dtype=float)
    top = float(np.nanmax(np.abs(v))) if v.size and np.isfinite(v).any() else 0.0
    if not top > 0:
        return 1.0, unit
    prefixes = {-9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G"}
    e = int(np.clip(3 * np.floor(np.log10(top) / 3), -9, 9))
    return 10.0 ** (-e), prefixes[e] + unit


def draw_contact_path(ax, ds, start_label: str, title: str, lw: float) -> None:
    """The x-y path of the contact point P (paper Fig. 7) on ``ax``, with its start marked.

    A long path is drawn through the samples of the min/max envelopes of x(t) and y(t)
    (:func:`envelope_indices` of both), in time order: the path's extent is the data's."""
    x, y = ds["contact_x"].values, ds["contact_y"].values
    i = envelope_indices(ds["t"].values, [x, y], n_bins=4 * ENVELOPE_BINS)
    ax.plot(x[i], y[i], lw=lw)
    ax.plot(ds["contact_x"].values[0], ds["contact_y"].values[0], "o", ms=4, label=start_label)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)


#: the contact states (``contact_state``'s flag values): name and colour of the band under theta
CONTACT_STATES = ((0, "rolling", "#4c72b0"), (1, "sliding", "#dd8452"), (2, "flight", "#c44e52"))
#: the friction coefficients of dry material pairs (the band of ``friction_ratio.png``)
DRY_FRICTION = (0.1, 1.0)


def state_spans(t: np.ndarray, state: np.ndarray) -> dict[int, list[tuple[float, float]]]:
    """The runs of equal contact state as ``state -> [(t_start, duration), ...]``.

    A run of samples ``i..j`` of one state spans ``t[i]`` to ``t[j + 1]`` (the next state's first
    sample; the last run ends at ``t[-1]``), so the spans tile ``[t[0], t[-1]]``.  One span per
    run, not per sample: a long rolling run is one rectangle.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, increasing.
    state : numpy.ndarray
        The contact state at each sample (0 rolling, 1 sliding, 2 flight).

    Returns
    -------
    dict
        For each state present, its spans in the form :meth:`matplotlib.axes.Axes.broken_barh` takes.
    """
    t = np.asarray(t, dtype=float)
    state = np.asarray(state)
    if t.size == 0:
        return {}
    starts = np.concatenate([[0], np.flatnonzero(np.diff(state) != 0) + 1])
    ends = np.concatenate([starts[1:], [t.size - 1]])
    spans: dict[int, list[tuple[float, float]]] = {}
    for a, b in zip(starts, ends):
        spans.setdefault(int(state[a]), []).append((float(t[a]), float(t[b] - t[a])))
    return spans


def _contact_words(cfg) -> str:
    ct = cfg.contact
    if ct.model == "rolling":
        return "contact.model = rolling: ideal rolling, bilateral"
    mu_k = ct.mu_kinetic if ct.mu_kinetic is not None else ct.mu
    kin = f", mu_kinetic = {mu_k:g}" if mu_k != ct.mu else ""
    return f"contact.model = coulomb: mu = {ct.mu:g}{kin}, restitution = {ct.restitution:g}"


def theta_figure(ds, cfg):
    """The inclination against t, with a band under it coloured by the contact state.

    The band is a second axes sharing t: one rectangle per run of equal ``contact_state``
    (:func:`state_spans`), rolling, sliding and flight in the colours of ``CONTACT_STATES``.
    A rolling-model run is one colour; the title says which contact model ran.

    Parameters
    ----------
    ds : xarray.Dataset
        A run's dataset (``t``, ``theta``, ``contact_state``; a dataset without
        ``contact_state`` is drawn as rolling throughout).
    cfg : Config
        The run's config (the contact model, for the title and the legend).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Patch

    t = ds["t"].values
    state = ds["contact_state"].values if "contact_state" in ds else np.zeros(t.size, dtype=np.int8)
    fig, (ax, band) = new_figure(2, 1, figsize=(7.0, 4.6), sharex=True, gridspec_kw={"height_ratios": [12, 1]})
    fig.subplots_adjust(right=0.86)  # room for the band's legend
    plot_envelope(ax, t, np.degrees(ds["theta"].values), lw=0.8)
    ax.set_ylabel("θ (deg)")
    ax.set_title(f"Inclination ({_contact_words(cfg)})", fontsize=10)
    ax.grid(alpha=0.3)
    ax.tick_params(labelbottom=False)
    spans = state_spans(t, state)
    shown = [0, 1, 2] if cfg.contact.model != "rolling" else sorted(spans)
    handles = []
    for value, name, colour in CONTACT_STATES:
        if value in spans:
            band.broken_barh(spans[value], (0, 1), facecolors=colour, edgecolor="none")
        if value in shown:
            handles.append(Patch(facecolor=colour, label=name))
    band.set_ylim(0, 1)
    band.set_yticks([])
    band.set_ylabel("contact", rotation=0, ha="right", va="center", fontsize=8)
    band.set_xlabel("t (s)")
    if t.size > 1 and t[-1] > t[0]:
        band.set_xlim(t[0], t[-1])
    band.legend(handles=handles, fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False,
                borderaxespad=0.0, handlelength=1.2)
    return fig


def friction_ratio_figure(ds, cfg):
    """``|F_t|/N`` against t, with the friction the contact may use.

    Coulomb runs: the horizontal lines of ``contact.mu`` (and of ``contact.mu_kinetic`` when it
    differs).  Rolling runs: a shaded band of the friction coefficients dry material pairs give
    (mu ~ 0.1-1, ``DRY_FRICTION``), where the ideal rolling stops being physical (and the line
    of ``run.mu_max`` if set).  In flight there is no contact and no ratio.  Log y axis when
    the ratio and the lines span more than 1.5 decades.

    Parameters
    ----------
    ds : xarray.Dataset
        A run's dataset (``t``, ``friction_ratio``, optionally ``contact_state``).
    cfg : Config
        The run's config.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure()
    t = ds["t"].values
    q = np.asarray(ds["friction_ratio"].values, dtype=float).copy()
    if "contact_state" in ds:
        q[ds["contact_state"].values == 2] = np.nan  # in flight: no contact
    q[~np.isfinite(q)] = np.nan  # N <= 0
    plot_envelope(ax, t, q, lw=0.6, color="k", label="|F_t|/N")
    ct = cfg.contact
    refs = []
    if ct.model == "rolling":
        lo, hi = DRY_FRICTION
        ax.axhspan(lo, hi, color="#dd8452", alpha=0.18, lw=0,
                   label=f"dry friction of real materials, mu ~ {lo:g}-{hi:g}")
        refs += [lo, hi]
        if cfg.run.mu_max is not None:
            ax.axhline(cfg.run.mu_max, color="#c44e52", ls="--", lw=0.9, label=f"run.mu_max = {cfg.run.mu_max:g}")
            refs.append(cfg.run.mu_max)
        title = "Friction the ideal rolling needs (contact.model = rolling)"
    else:
        mu_k = ct.mu_kinetic if ct.mu_kinetic is not None else ct.mu
        ax.axhline(ct.mu, color="#c44e52", ls="--", lw=0.9, label=f"contact.mu = {ct.mu:g} (static)")
        refs.append(ct.mu)
        if mu_k != ct.mu:
            ax.axhline(mu_k, color="#4c72b0", ls=":", lw=0.9, label=f"contact.mu_kinetic = {mu_k:g}")
            refs.append(mu_k)
        title = "Friction ratio (contact.model = coulomb)"
    pos = q[np.isfinite(q) & (q > 0)]
    if not np.any(np.isfinite(q)):  # in flight throughout (or N <= 0): nothing to draw but the lines
        ax.text(0.5, 0.5, "no contact force: in flight throughout", transform=ax.transAxes, ha="center",
                fontsize=9, color="0.4")
    elif pos.size:
        lo_q = float(np.percentile(pos, 1))
        hi_q = float(np.max(pos))
        top = max([hi_q, *refs])
        bottom = min([lo_q, *[r for r in refs if r > 0]])
        if bottom > 0 and top / bottom > 10**1.5:
            from matplotlib.ticker import FuncFormatter, NullFormatter

            ax.set_yscale("log")
            ax.set_ylim(bottom / 1.5, top * 1.5)
            # plain numbers (0.01, 0.1, 1): the default 10^n labels are mathtext, whose parser costs
            # this figure more than drawing it
            ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            ax.yaxis.set_minor_formatter(NullFormatter())
    if t.size > 1 and t[-1] > t[0]:
        ax.set_xlim(t[0], t[-1])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|F_t|/N")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    if ax.get_yscale() == "log":
        ax.grid(alpha=0.12, which="minor")
    ax.legend(fontsize=8, loc="upper left")
    return fig


#: the figures of :func:`write_figures`, by the axes they are drawn on (:func:`paper_axes`)
FIGURE_NAMES = {
    True: ("w1_over_R", "psi_dot_over_k", "friction_force", "normal_force", "contact_path", "theta", "friction_ratio",
           "energy"),
    False: ("w1", "psi_dot", "friction_force", "normal_force", "contact_path", "theta", "friction_ratio", "energy"),
}


def figure_names(cfg) -> tuple[str, ...]:
    """The names (file stems) of the figures :func:`write_figures` draws for a run of ``cfg``
    (``model.basis = "free-plate"``: the rim deflection at P in place of ``w1``, and the modal
    coordinates' figure ``modes``)."""
    names = FIGURE_NAMES[paper_axes(cfg)]
    if cfg.model.basis == "free-plate":
        names = tuple({"w1": "rim_deflection", "w1_over_R": "rim_deflection_over_R"}.get(n, n) for n in names)
        names += ("modes",)
    return names


def write_figures(result, folder: str | Path) -> list[Path]:
    """Write the run's figures into ``folder``; returns the paths written.

    The paper's disk (:func:`paper_axes`) on the paper's axes: ``w1_over_R.png`` (paper Figs 3,
    8-11), ``psi_dot_over_k.png`` (Fig 4), ``friction_force.png`` (Fig 5) and
    ``normal_force.png`` (Fig 6) against ``k t``, forces over ``E R c``. Any other disk in
    physical units: ``w1.png``, ``psi_dot.png``, ``friction_force.png`` and ``normal_force.png``
    against t in seconds (metres with an SI prefix, rad/s, newtons). Both: ``contact_path.png``
    (Fig 7), ``theta.png`` (with the contact state as a band under it, see
    :func:`theta_figure`), ``friction_ratio.png`` (``|F_t|/N`` against the friction real
    materials give or the run's ``contact.mu``, see :func:`friction_ratio_figure`) and
    ``energy.png``. Long series are drawn through their min/max envelope (the module's
    docstring).
    """
    folder = Path(folder)
    ds = result.columns
    cfg = result.config
    if ds.sizes["t"] < 2:
        return []
    paper = paper_axes(cfg)
    k = cfg.k_per_s
    R = cfg.disk.radius
    scale_f = cfg.disk.youngs_modulus * R * cfg.disk.thickness
    t = ds["t"].values
    if paper:
        x = k * t
        xlabel = f"k t   (k = √(ν E/(ρ c R)) = {k:.5g} 1/s)"
    else:
        x = t
        xlabel = "t (s)"
    out = []

    def line(name, y, ylabel, title):
        fig, ax = new_figure()
        plot_envelope(ax, x, y, lw=0.6)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        ax.grid(alpha=0.3)
        p = folder / f"{name}.png"
        _save(fig, p)
        out.append(p)

    modal = "w1" not in ds
    bend = ds["rim_deflection"].values if modal else ds["w1"].values
    psd = ds["psi_dot"].values
    ft, nf = ds["friction_force"].values, ds["normal_force"].values
    if paper and modal:
        line("rim_deflection_over_R", bend / R, "W/R", "Rim deflection at the contact point (free-plate modes)")
    elif modal:
        f, u = si_scale(bend, "m")
        line("rim_deflection", bend * f, f"W ({u})", "Rim deflection at the contact point (free-plate modes)")
    if paper:
        if not modal:
            line("w1_over_R", bend / R, "w1/R", "Bending amplitude (paper Fig. 3)")
        line("psi_dot_over_k", psd / k, "ψ'/k", "Spin rate (paper Fig. 4)")
        line("friction_force", ft / scale_f, "|F_t|/(E R c)", "Friction force magnitude (paper Fig. 5)")
        line("normal_force", nf / scale_f, "N/(E R c)", "Normal force (paper Fig. 6)")
    else:
        if not modal:
            f, u = si_scale(bend, "m")
            line("w1", bend * f, f"w1 ({u})", "Bending amplitude")
        line("psi_dot", psd, "ψ' (rad/s)", "Spin rate")
        line("friction_force", ft, "|F_t| (N)", "Friction force magnitude")
        line("normal_force", nf, "N (N)", "Normal force")

    fig, ax = new_figure()
    draw_contact_path(ax, ds, "t = 0", "Path of the contact point P" + (" (paper Fig. 7)" if paper else ""),
                      lw=0.6)
    p = folder / "contact_path.png"
    _save(fig, p)
    out.append(p)

    fig = theta_figure(ds, cfg)
    p = folder / "theta.png"
    _save(fig, p)
    out.append(p)

    fig = friction_ratio_figure(ds, cfg)
    p = folder / "friction_ratio.png"
    _save(fig, p)
    out.append(p)

    fig, (a1, a2) = new_figure(2, 1, figsize=(7.0, 5.6), sharex=True)
    e = ds["energy"].values
    d = ds["dissipated"].values
    i = envelope_indices(t, [e, d, e + d])
    a1.plot(t[i], e[i], label="energy T + Vg + Ve")
    a1.plot(t[i], d[i], label="dissipated")
    a1.plot(t[i], (e + d)[i], "k--", lw=0.8, label="energy + dissipated")
    a1.set_ylabel("J")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a1.set_title("Energy balance", fontsize=10)
    plot_envelope(a2, t, (e + d - e[0]) / abs(e[0]), lw=0.6)
    a2.set_ylabel("relative balance error")
    a2.set_xlabel("t (s)")
    a2.grid(alpha=0.3)
    a2.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    p = folder / "energy.png"
    _save(fig, p)
    out.append(p)
    if modal:
        fig = modes_figure(ds, cfg)
        p = folder / "modes.png"
        _save(fig, p)
        out.append(p)
    return out


def modes_figure(ds, cfg):
    """The modal coordinates of a free-plate run, one panel per ``(n, s)`` (its cos and sin members
    together), against t."""
    names = [v for v in ds.variables if v.startswith("q_") and not v.endswith("_dot")]
    groups: dict[str, list[str]] = {}
    for v in names:
        groups.setdefault(v.rsplit("_", 1)[0], []).append(v)
    n = max(len(groups), 1)
    fig, axes = new_figure(n, 1, figsize=(7.0, 1.6 + 1.3 * n), sharex=True, squeeze=False)
    t = ds["t"].values
    for ax, (label, members) in zip(axes[:, 0], groups.items()):
        for v in members:
            y = ds[v].values
            f, u = si_scale(y, "m")
            plot_envelope(ax, t, y * f, lw=0.5, label=v.rsplit("_", 1)[1])
        n_s = label[2:].replace("_", ",")
        ax.set_ylabel(f"({n_s}) ({u})", fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    axes[0, 0].set_title("Modal coordinates (rim value of each shape = 1)", fontsize=10)
    return fig
