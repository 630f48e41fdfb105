"""Spectral analysis of a run: spectrogram, ridge tracking, instantaneous frequency,
amplitude envelope, dominant frequencies and the energy budget.

Every function takes plain arrays ``(t, x)`` (``t`` in seconds, uniformly sampled) or, through
:func:`signal_of`, a variable of any :class:`~eulerdisk.Result` or an ``xarray.DataArray`` with a
``t`` coordinate::

    from eulerdisk.analysis import spectral as sp
    t, w = sp.signal_of(result, "w1")
    f_t, f = sp.instantaneous_frequency(t, w, band=(0.5, 40.0))     # the forced frequency [Hz]
    spec = sp.spectrogram(t, w, window_s=2.0)
    r = sp.track_ridge(spec, fmin=60.0, fmax=120.0)                  # the natural frequency
    budget = sp.energy_budget(result)                                # where the energy went

Frequencies are in hertz (cycles per second) throughout; ``analysis.linear`` works in rad/s.
Only numpy and scipy are used (no plotting).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "Spectrogram", "Ridge", "EnergyBudget", "signal_of", "sample_rate", "bandpass", "highpass", "lowpass",
    "spectrogram", "track_ridge", "instantaneous_frequency", "amplitude_envelope", "windowed_peak_to_peak",
    "dominant_frequency", "spectrum", "forced_frequency", "quasi_static_w1", "energy_budget", "dissipation_powers",
]


# ----------------------------------------------------------------------------------------------
# inputs
# ----------------------------------------------------------------------------------------------
def signal_of(source: Any, name: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(t, x)`` as float arrays from a Result and a variable name, a Dataset and a name,
    or a DataArray with a ``t`` coordinate.

    Parameters
    ----------
    source : Result, xarray.Dataset or xarray.DataArray
    name : str, optional
        The variable (e.g. ``"w1"``, ``"normal_force"``); required unless ``source`` is a DataArray.

    Returns
    -------
    t, x : numpy.ndarray
        Time [s] and the values, non-finite samples dropped.
    """
    ds = getattr(source, "dataset", source)
    if name is not None:
        if name not in ds:
            raise KeyError(f"no variable {name!r}; have: {', '.join(map(str, ds.data_vars))}")
        da = ds[name]
    else:
        da = ds
    t = np.asarray(da["t"].values, dtype=float)
    x = np.asarray(da.values, dtype=float)
    ok = np.isfinite(x) & np.isfinite(t)
    return t[ok], x[ok]


def sample_rate(t: np.ndarray) -> float:
    """The sampling rate [Hz] of a uniformly sampled time axis (the median spacing)."""
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        raise ValueError("need at least two samples")
    dt = np.median(np.diff(t))
    if not dt > 0:
        raise ValueError("time must increase")
    return 1.0 / float(dt)


def _uniform(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Resample onto a uniform grid if the spacing varies by more than 1e-6 (e.g. a final
    event sample), otherwise return the input."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    fs = sample_rate(t)
    d = np.diff(t)
    if np.max(np.abs(d * fs - 1.0)) > 1e-6:
        n = int(math.floor((t[-1] - t[0]) * fs + 1e-9)) + 1
        tu = t[0] + np.arange(n) / fs
        return tu, np.interp(tu, t, x), fs
    return t, x, fs


# ----------------------------------------------------------------------------------------------
# filters
# ----------------------------------------------------------------------------------------------
def _sos_filter(x: np.ndarray, fs: float, kind: str, freq, order: int) -> np.ndarray:
    from scipy import signal

    nyq = 0.5 * fs
    wn = np.atleast_1d(np.asarray(freq, dtype=float)) / nyq
    if np.any(wn <= 0):
        raise ValueError("filter frequencies must be > 0")
    if np.any(wn >= 1):
        if kind == "lowpass":
            return np.asarray(x, dtype=float).copy()
        if kind == "bandpass":
            return _sos_filter(x, fs, "highpass", float(freq[0]), order)
        raise ValueError(f"cut-off {freq} Hz is at or above the Nyquist frequency {nyq} Hz")
    sos = signal.butter(order, wn if wn.size > 1 else wn[0], btype=kind, output="sos")
    x = np.asarray(x, dtype=float)
    # mirror padding (no step, no added mean) of three periods of the lowest cut-off: the filter's start-up transient
    # then decays inside the padding instead of in the signal
    padlen = min(x.size - 1, max(3 * (2 * len(sos) + 1), int(3 * fs / float(np.min(np.atleast_1d(freq))))))
    return signal.sosfiltfilt(sos, x, padtype="even", padlen=padlen)


def bandpass(t: np.ndarray, x: np.ndarray, low: float, high: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth band-pass ``[low, high]`` Hz (``sosfiltfilt``, so no delay).

    Parameters
    ----------
    t, x : numpy.ndarray
        Uniformly sampled time [s] and signal.
    low, high : float
        Pass band [Hz]; ``high`` at or above the Nyquist frequency makes it a high-pass.
    order : int
        Butterworth order of each pass (the effective order is doubled by ``filtfilt``).
    """
    if not 0 < low < high:
        raise ValueError("need 0 < low < high")
    return _sos_filter(x, sample_rate(t), "bandpass", [low, high], order)


def highpass(t: np.ndarray, x: np.ndarray, cutoff: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth high-pass at ``cutoff`` Hz."""
    return _sos_filter(x, sample_rate(t), "highpass", cutoff, order)


def lowpass(t: np.ndarray, x: np.ndarray, cutoff: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass at ``cutoff`` Hz (a cut-off above Nyquist returns a copy)."""
    return _sos_filter(x, sample_rate(t), "lowpass", cutoff, order)


# ----------------------------------------------------------------------------------------------
# spectra
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Spectrogram:
    """A short-time power spectrum.

    Attributes
    ----------
    t : numpy.ndarray
        Centre time of each window [s] (in the signal's time axis).
    f : numpy.ndarray
        Frequency of each bin [Hz].
    power : numpy.ndarray
        Power spectrum, shape ``(len(f), len(t))``, in (signal units)^2 (``scaling="spectrum"``:
        a sinusoid of amplitude ``A`` gives a peak of ``A^2/2``).
    window_s : float
        Window length [s].
    """

    t: np.ndarray
    f: np.ndarray
    power: np.ndarray
    window_s: float

    def db(self, floor: float = 1e-12) -> np.ndarray:
        """``10 log10(power / max)``, clipped at ``10 log10(floor)``."""
        p = self.power / max(float(np.max(self.power)), np.finfo(float).tiny)
        return 10.0 * np.log10(np.maximum(p, floor))


def spectrogram(t: np.ndarray, x: np.ndarray, *, window_s: float = 1.0, overlap: float = 0.75,
                detrend: str | bool = "linear", pad: int = 4) -> Spectrogram:
    """Short-time Fourier power spectrum with a Hann window.

    Parameters
    ----------
    t, x : numpy.ndarray
        Time [s] and signal (resampled onto a uniform grid if needed).
    window_s : float
        Window length [s]; the frequency resolution is about ``1/window_s`` Hz.
    overlap : float
        Fraction of a window shared by neighbours, in ``[0, 1)``.
    detrend : {"linear", "constant", False}
        What is removed from each window first (``"linear"`` removes a drifting mean, as the
        quasi-static sag of ``w1`` is).
    pad : int
        Zero padding factor of the FFT (interpolates the spectrum; does not add resolution).

    Returns
    -------
    Spectrogram
    """
    from scipy import signal

    t, x, fs = _uniform(t, x)
    nper = max(8, min(int(round(window_s * fs)), x.size))
    nover = min(nper - 1, int(round(overlap * nper)))
    nfft = int(2 ** math.ceil(math.log2(nper * max(1, pad))))
    f, tt, S = signal.spectrogram(x, fs=fs, window="hann", nperseg=nper, noverlap=nover, nfft=nfft,
                                  detrend=detrend, scaling="spectrum", mode="psd")
    return Spectrogram(t=t[0] + tt, f=f, power=S, window_s=nper / fs)


def spectrum(t: np.ndarray, x: np.ndarray, *, detrend: str | bool = "linear", pad: int = 8
             ) -> tuple[np.ndarray, np.ndarray]:
    """One power spectrum of the whole signal (Hann window, zero padded ``pad`` times).

    Returns
    -------
    f, power : numpy.ndarray
        Frequency [Hz] and power ((signal units)^2).
    """
    from scipy import signal

    t, x, fs = _uniform(t, x)
    n = x.size
    nfft = int(2 ** math.ceil(math.log2(n * max(1, pad))))
    f, p = signal.periodogram(x, fs=fs, window="hann", nfft=nfft, detrend=detrend, scaling="spectrum")
    return f, p


def _parabolic_peak(f: np.ndarray, p: np.ndarray, i: int) -> tuple[float, float]:
    """Sub-bin peak position and height by a parabola through log-power at ``i-1, i, i+1``."""
    if 0 < i < len(p) - 1 and p[i - 1] > 0 and p[i] > 0 and p[i + 1] > 0:
        a, b, c = np.log(p[i - 1]), np.log(p[i]), np.log(p[i + 1])
        den = a - 2 * b + c
        if den < 0:
            d = 0.5 * (a - c) / den
            df = f[1] - f[0]
            return float(f[i] + d * df), float(np.exp(b - 0.25 * (a - c) * d))
    return float(f[i]), float(p[i])


def dominant_frequency(t: np.ndarray, x: np.ndarray, fmin: float = 0.0, fmax: float = np.inf, *,
                       detrend: str | bool = "linear", pad: int = 8) -> tuple[float, float]:
    """The frequency [Hz] of the highest spectral peak in ``[fmin, fmax]`` and its power.

    The peak is located on a zero-padded Hann spectrum and refined by a parabola through the
    log-power of its three highest bins (accurate to a small fraction of ``1/duration``).
    """
    f, p = spectrum(t, x, detrend=detrend, pad=pad)
    band = np.flatnonzero((f >= fmin) & (f <= fmax))
    if band.size == 0:
        raise ValueError(f"no frequency bins in [{fmin}, {fmax}] Hz")
    i = int(band[np.argmax(p[band])])
    return _parabolic_peak(f, p, i)


@dataclass(frozen=True)
class Ridge:
    """The track of a spectral peak through a spectrogram.

    Attributes
    ----------
    t : numpy.ndarray
        Window centre times [s].
    f : numpy.ndarray
        Peak frequency in each window [Hz] (sub-bin, by parabolic interpolation).
    power : numpy.ndarray
        Peak power in each window.
    contrast : numpy.ndarray
        Peak power over the median power of the search band in that window (how clearly the
        ridge stands out; ~1 means no peak).
    """

    t: np.ndarray
    f: np.ndarray
    power: np.ndarray
    contrast: np.ndarray


def track_ridge(spec: Spectrogram, fmin: float = 0.0, fmax: float = np.inf, *,
                guide: np.ndarray | None = None, rel_width: float = 0.3,
                max_jump: float | None = None) -> Ridge:
    """Follow the strongest peak of a spectrogram in a band, window by window.

    Parameters
    ----------
    spec : Spectrogram
    fmin, fmax : float
        Search band [Hz].
    guide : numpy.ndarray, optional
        An expected frequency per window [Hz] (e.g. ``|psi'|/2 pi``); if given, each window is
        searched only within ``guide * (1 -+ rel_width)`` (and inside ``[fmin, fmax]``).
    rel_width : float
        Half width of the guided search band, relative to the guide.
    max_jump : float, optional
        Largest allowed change between neighbouring windows [Hz]; a peak further from the previous
        one than this is replaced by the best peak within ``max_jump`` of it (continuity).

    Returns
    -------
    Ridge
    """
    f, P = spec.f, spec.power
    n = P.shape[1]
    fr = np.full(n, np.nan)
    pw = np.full(n, np.nan)
    con = np.full(n, np.nan)
    prev = None
    for j in range(n):
        lo, hi = fmin, fmax
        if guide is not None and np.isfinite(guide[j]):
            lo = max(lo, guide[j] * (1 - rel_width))
            hi = min(hi, guide[j] * (1 + rel_width))
        band = np.flatnonzero((f >= lo) & (f <= hi))
        if band.size == 0:
            continue
        col = P[:, j]
        i = int(band[np.argmax(col[band])])
        if max_jump is not None and prev is not None and abs(f[i] - prev) > max_jump:
            near = band[np.abs(f[band] - prev) <= max_jump]
            if near.size:
                i = int(near[np.argmax(col[near])])
        fr[j], pw[j] = _parabolic_peak(f, col, i)
        med = float(np.median(col[band]))
        con[j] = pw[j] / med if med > 0 else np.inf
        prev = fr[j]
    return Ridge(t=spec.t, f=fr, power=pw, contrast=con)


# ----------------------------------------------------------------------------------------------
# instantaneous frequency and envelope
# ----------------------------------------------------------------------------------------------
def instantaneous_frequency(t: np.ndarray, x: np.ndarray, band: tuple[float, float] | None = None, *,
                            method: str = "zero_crossing", hysteresis: float = 0.3, smooth_s: float = 0.0
                            ) -> tuple[np.ndarray, np.ndarray]:
    """The instantaneous frequency [Hz] of a (narrow-band) oscillation.

    Parameters
    ----------
    t, x : numpy.ndarray
        Time [s] and signal.
    band : (float, float), optional
        Zero-phase band-pass ``[low, high]`` Hz applied first (isolates one component and removes
        the mean); without it only a linear trend is removed.
    method : {"zero_crossing", "hilbert"}
        ``zero_crossing``: one value per full period, ``1 / (t_k+1 - t_k)`` between successive
        upward zero crossings (located by linear interpolation), placed at the middle of the period.
        Robust and unbiased for a single dominant tone; with ``hysteresis`` a crossing counts only
        after the signal has been below ``-hysteresis`` times its local amplitude (``sqrt(2)`` x the
        running RMS over ``1/band[0]`` seconds, or 1 s) since the previous one, so that a weak
        second tone riding on the first adds no crossings. ``hilbert``: the derivative of the
        unwrapped phase of the analytic signal, one value per sample (noisier; sensitive to a
        second tone).
    hysteresis : float
        For ``zero_crossing``: the arming threshold relative to the local envelope (0 switches it off).
    smooth_s : float
        For ``hilbert``: moving-average length [s] applied to the result.

    Returns
    -------
    t_f, f : numpy.ndarray
        Times [s] and frequencies [Hz]; empty if the signal has fewer than two crossings.
    """
    t, x, fs = _uniform(t, x)
    if band is not None:
        y = bandpass(t, x, band[0], band[1])
    else:
        from scipy import signal

        y = signal.detrend(x, type="linear")
    if method == "zero_crossing":
        up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
        if hysteresis > 0 and up.size:
            # local amplitude: sqrt(2) x the running RMS over one period of the band's lowest
            # frequency (insensitive to brief spikes, unlike the Hilbert envelope)
            n = max(1, min(y.size, int(round(fs / (band[0] if band is not None else 1.0)))))
            env = np.sqrt(2.0 * np.convolve(y * y, np.ones(n) / n, mode="same"))
            low = np.concatenate([[0], np.cumsum(y < -hysteresis * env)])
            keep = [up[0]]
            for c in up[1:]:
                if low[c + 1] - low[keep[-1] + 1] > 0:
                    keep.append(c)
            up = np.asarray(keep)
        if up.size < 2:
            return np.empty(0), np.empty(0)
        frac = -y[up] / (y[up + 1] - y[up])
        tc = t[up] + frac * (t[up + 1] - t[up])
        period = np.diff(tc)
        return 0.5 * (tc[1:] + tc[:-1]), 1.0 / period
    if method == "hilbert":
        from scipy import signal

        ph = np.unwrap(np.angle(signal.hilbert(y)))
        f = np.gradient(ph, t) / (2 * np.pi)
        if smooth_s > 0:
            n = max(1, int(round(smooth_s * fs)))
            f = np.convolve(f, np.ones(n) / n, mode="same")
        return t, f
    raise ValueError(f"unknown method {method!r}; allowed: zero_crossing, hilbert")


def amplitude_envelope(t: np.ndarray, x: np.ndarray, band: tuple[float, float] | None = None, *,
                       smooth_s: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude envelope ``|x + i H(x)|`` (Hilbert transform) of a narrow-band oscillation.

    Parameters
    ----------
    t, x : numpy.ndarray
    band : (float, float), optional
        Band-pass [Hz] applied first; without it the mean and a linear trend are removed.
    smooth_s : float
        Moving-average length [s] applied to the envelope.

    Returns
    -------
    t, envelope : numpy.ndarray
        For a sinusoid of amplitude ``A`` the envelope is ``A``.
    """
    from scipy import signal

    t, x, fs = _uniform(t, x)
    y = bandpass(t, x, band[0], band[1]) if band is not None else signal.detrend(x, type="linear")
    env = np.abs(signal.hilbert(y))
    if smooth_s > 0:
        n = max(1, int(round(smooth_s * fs)))
        env = np.convolve(env, np.ones(n) / n, mode="same")
    return t, env


def windowed_peak_to_peak(t: np.ndarray, x: np.ndarray, window_s: float, *, detrend: int | bool = 1
                          ) -> tuple[np.ndarray, np.ndarray]:
    """Peak-to-peak of ``x`` in consecutive windows of ``window_s`` seconds, a polynomial of degree
    ``detrend`` (1: a line; 2: a parabola, for a curving trend; 0/False: none) fitted and removed from
    each window first: a filter-free amplitude measure, free of the edge effects of filters.

    Returns
    -------
    t_mid, ptp : numpy.ndarray
        Window centres [s] and peak-to-peak values.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    edges = np.arange(t[0], t[-1] + 1e-12, window_s)
    tm, pp = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        m = (t >= a) & (t < b)
        if m.sum() < 3:
            continue
        y = x[m]
        if detrend:
            c = np.polyfit(t[m] - a, y, int(detrend))
            y = y - np.polyval(c, t[m] - a)
        tm.append(0.5 * (a + b))
        pp.append(float(np.ptp(y)))
    return np.array(tm), np.array(pp)


# ----------------------------------------------------------------------------------------------
# physics helpers
# ----------------------------------------------------------------------------------------------
def forced_frequency(result, *, f_nat: float | None = None, t_start: float = 0.0, hysteresis: float = 0.3
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The instantaneous forced frequency [Hz] of the bending vibration of a run.

    Zero-crossing frequency (:func:`instantaneous_frequency`) of ``w1 - w1_qs``
    (:func:`quasi_static_w1`: removing the sag first keeps the filter from ringing on the start
    ``w1(0) = 0``) band-passed to ``[0.5 Hz, f_nat/2]``, which excludes the natural frequency.

    Parameters
    ----------
    result : Result
    f_nat : float, optional
        Natural frequency [Hz]; default the linearised bending frequency of the run's config
        (``analysis.linear.linear_modes``), or 80 Hz for a rigid disk.
    t_start : float
        Ignore the samples before this time [s] (e.g. the start-up ringing of the bending mode,
        whose slow after-effect would otherwise pass the band-pass filter).
    hysteresis : float
        See :func:`instantaneous_frequency`.

    Returns
    -------
    t, f : numpy.ndarray
    """
    if f_nat is None:
        from eulerdisk.analysis.linear import linear_modes

        b = linear_modes(result.config).bending
        f_nat = b / (2 * math.pi) if b else 80.0
    t = np.asarray(result.dataset["t"].values, dtype=float)
    x = np.asarray(result.dataset["w1"].values, dtype=float) - quasi_static_w1(result)
    m = t >= t_start
    if m.sum() < 16:
        return np.empty(0), np.empty(0)
    return instantaneous_frequency(t[m], x[m], band=(0.5, 0.5 * f_nat), hysteresis=hysteresis)


def quasi_static_w1(result) -> np.ndarray:
    """The quasi-static bending ``w1_qs = -m g cos(theta) / (2 K)`` [m] along the run.

    It balances gravity (eq. 6, ``dVg/dw1 = m g cos(theta)/2``) against the bending stiffness
    ``K = d^2 Ve/dw1^2 = 2 pi E c^3 / (3 (1 - nu) R^2)`` (eq. 7), i.e. the sag the disk would have
    if it were at rest at the current inclination; ``w1 - w1_qs`` is the vibration.
    """
    cfg = result.config
    d = cfg.disk
    K = 2 * math.pi * d.youngs_modulus * d.thickness**3 / (3 * (1 - d.poisson_ratio) * d.radius**2)
    theta = np.asarray(result.dataset["theta"].values, dtype=float)
    return -cfg.mass * cfg.gravity.g * np.cos(theta) / (2 * K)


@dataclass
class EnergyBudget:
    """Where the energy of a run went.

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    kinetic, gravity, elastic, total : numpy.ndarray
        ``T``, ``Vg``, ``Ve`` and ``T + Vg + Ve`` [J].
    dissipated : numpy.ndarray
        Work against all dissipation since t = 0 [J], integrated by the solver.
    by_mechanism : dict of str to numpy.ndarray
        Cumulative work [J] of each mechanism, ``"d1"`` (moment on ``theta'``), ``"d2"`` (on
        ``-psi' sin theta``), ``"d3"`` (on ``phi' + psi' cos theta``), ``"beta"`` (structural
        damping ``beta w1'^2``), by the trapezoidal rule on the samples.
    balance_error_rel : float
        ``max |total + dissipated - total(0)| / |total(0)|``.
    quadrature_error_rel : float
        ``|sum of by_mechanism - dissipated| / dissipated`` at the end (sampling error of the
        trapezoidal split; the solver's ``dissipated`` is exact to the tolerance).
    """

    t: np.ndarray
    kinetic: np.ndarray
    gravity: np.ndarray
    elastic: np.ndarray
    total: np.ndarray
    dissipated: np.ndarray
    by_mechanism: dict[str, np.ndarray] = field(default_factory=dict)
    balance_error_rel: float = float("nan")
    quadrature_error_rel: float = float("nan")

    def final_shares(self) -> dict[str, float]:
        """Fraction of the total dissipated work due to each mechanism at the end of the run."""
        tot = sum(float(v[-1]) for v in self.by_mechanism.values())
        return {k: (float(v[-1]) / tot if tot > 0 else float("nan")) for k, v in self.by_mechanism.items()}


def _sgn(x: np.ndarray, eps: float, mode: str) -> np.ndarray:
    if mode == "exact":  # d_i sgn(x) x = d_i |x|: zero while the component sticks (x = 0)
        return np.sign(x)
    if mode == "tanh":
        return np.tanh(x / eps)
    return x / np.sqrt(x * x + eps * eps)


def dissipation_powers(result) -> dict[str, np.ndarray]:
    """Instantaneous dissipated power [W] of each mechanism (docs/model.md sec. 5), from the state.

    ``P_i = d_i sgn(omega . e_i) (omega . e_i)`` with ``omega . e_1 = theta'``,
    ``omega . e_2 = -psi' sin theta``, ``omega . e_3 = phi' + psi' cos theta`` and the run's
    ``sgn`` (the exact law's: ``P_i = d_i |omega . e_i|``, zero while the component sticks; the
    regularised ones with their width); ``P_beta = beta w1'^2``.
    """
    ds = result.dataset
    s = result.config.dissipation
    th = ds["theta"].values
    om = {
        "d1": ds["theta_dot"].values,
        "d2": -ds["psi_dot"].values * np.sin(th),
        "d3": ds["phi_dot"].values + ds["psi_dot"].values * np.cos(th),
    }
    out = {k: getattr(s, k) * _sgn(v, s.sgn_width, s.sgn) * v for k, v in om.items()}
    out["beta"] = s.beta * ds["w1_dot"].values ** 2
    return out


def energy_budget(result) -> EnergyBudget:
    """The energy budget of a run: the energies, the total dissipated work and its split by
    mechanism (see :class:`EnergyBudget`)."""
    from scipy.integrate import cumulative_trapezoid

    ds = result.dataset
    t = ds["t"].values
    total = ds["energy"].values
    diss = ds["dissipated"].values
    by = {k: cumulative_trapezoid(p, t, initial=0.0) for k, p in dissipation_powers(result).items()}
    e0 = float(total[0]) if total.size else float("nan")
    bal = float(np.max(np.abs(total + diss - e0)) / abs(e0)) if total.size and e0 != 0 else float("nan")
    split = sum(float(v[-1]) for v in by.values()) if by else 0.0
    quad = abs(split - float(diss[-1])) / float(diss[-1]) if diss.size and diss[-1] > 0 else float("nan")
    return EnergyBudget(t=t, kinetic=ds["kinetic_energy"].values, gravity=ds["gravity_energy"].values,
                        elastic=ds["elastic_energy"].values, total=total, dissipated=diss, by_mechanism=by,
                        balance_error_rel=bal, quadrature_error_rel=quad)
