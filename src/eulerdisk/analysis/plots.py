"""The paper's figures and the diagnostics of one run (matplotlib, Agg backend).

Scalings as in Villanueva & Epstein (2005), eq. 20: ``k t`` on the time axis, ``w1/R``,
``psi'/k`` and forces over ``E R c``, with ``k = sqrt(nu E / (rho c R))`` (docs/model.md sec. 7).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _figure():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=110)
    return fig, ax


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    from eulerdisk._atomic import atomic_path

    try:
        with atomic_path(path, suffix=".png") as tmp:
            fig.tight_layout()
            fig.savefig(tmp, format="png")
    finally:
        plt.close(fig)


def draw_contact_path(ax, ds, start_label: str, title: str, lw: float) -> None:
    """The x-y path of the contact point P (paper Fig. 7) on ``ax``, with its start marked."""
    ax.plot(ds["contact_x"].values, ds["contact_y"].values, lw=lw)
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
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    t = ds["t"].values
    state = ds["contact_state"].values if "contact_state" in ds else np.zeros(t.size, dtype=np.int8)
    fig, (ax, band) = plt.subplots(2, 1, figsize=(7.0, 4.6), dpi=110, sharex=True,
                                   gridspec_kw={"height_ratios": [12, 1]})
    ax.plot(t, np.degrees(ds["theta"].values), lw=0.8)
    ax.set_ylabel(r"$\theta$ (deg)")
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
    fig, ax = _figure()
    t = ds["t"].values
    q = np.asarray(ds["friction_ratio"].values, dtype=float).copy()
    if "contact_state" in ds:
        q[ds["contact_state"].values == 2] = np.nan  # in flight: no contact
    q[~np.isfinite(q)] = np.nan  # N <= 0
    ax.plot(t, q, lw=0.6, color="k", label=r"$|F_t|/N$")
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
            ax.set_yscale("log")
            ax.set_ylim(bottom / 1.5, top * 1.5)
    if t.size > 1 and t[-1] > t[0]:
        ax.set_xlim(t[0], t[-1])
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$|F_t|/N$")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    if ax.get_yscale() == "log":
        ax.grid(alpha=0.12, which="minor")
    ax.legend(fontsize=8, loc="upper left")
    return fig


def write_figures(result, folder: str | Path) -> list[Path]:
    """Write the run's figures into ``folder``; returns the paths written.

    ``w1_over_R.png`` (paper Figs 3, 8-11), ``psi_dot_over_k.png`` (Fig 4),
    ``friction_force.png`` (Fig 5), ``normal_force.png`` (Fig 6), ``contact_path.png``
    (Fig 7), ``theta.png`` (with the contact state as a band under it, see
    :func:`theta_figure`), ``friction_ratio.png`` (``|F_t|/N`` against the friction real
    materials give or the run's ``contact.mu``, see :func:`friction_ratio_figure`) and
    ``energy.png``.
    """
    folder = Path(folder)
    ds = result.dataset
    cfg = result.config
    if ds.sizes["t"] < 2:
        return []
    k = cfg.k_per_s
    R = cfg.disk.radius
    scale_f = cfg.disk.youngs_modulus * R * cfg.disk.thickness
    t = ds["t"].values
    kt = k * t
    label_kt = rf"$k t$   ($k=\sqrt{{\nu E/(\rho c R)}}$ = {k:.5g} s$^{{-1}}$)"
    out = []

    def line(name, y, ylabel, title):
        fig, ax = _figure()
        ax.plot(kt, y, lw=0.6)
        ax.set_xlabel(label_kt)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        ax.grid(alpha=0.3)
        p = folder / f"{name}.png"
        _save(fig, p)
        out.append(p)

    line("w1_over_R", ds["w1"].values / R, r"$w_1/R$", "Bending amplitude (paper Fig. 3)")
    line("psi_dot_over_k", ds["psi_dot"].values / k, r"$\dot\psi/k$", "Spin rate (paper Fig. 4)")
    line("friction_force", ds["friction_force"].values / scale_f, r"$|F_t|/(E R c)$",
         "Friction force magnitude (paper Fig. 5)")
    line("normal_force", ds["normal_force"].values / scale_f, r"$N/(E R c)$", "Normal force (paper Fig. 6)")

    fig, ax = _figure()
    draw_contact_path(ax, ds, "t = 0", "Path of the contact point P (paper Fig. 7)", lw=0.6)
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

    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 5.6), dpi=110, sharex=True)
    e = ds["energy"].values
    d = ds["dissipated"].values
    a1.plot(t, e, label="energy T + Vg + Ve")
    a1.plot(t, d, label="dissipated")
    a1.plot(t, e + d, "k--", lw=0.8, label="energy + dissipated")
    a1.set_ylabel("J")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a1.set_title("Energy balance", fontsize=10)
    a2.plot(t, (e + d - e[0]) / abs(e[0]), lw=0.6)
    a2.set_ylabel("relative balance error")
    a2.set_xlabel("t (s)")
    a2.grid(alpha=0.3)
    a2.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    p = folder / "energy.png"
    _save(fig, p)
    out.append(p)
    return out
