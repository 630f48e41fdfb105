"""Hear the disk: a run's bending amplitude (or normal force) as a 16-bit, 44.1 kHz WAV.

The paper's disk is forced at a few hertz (1.9 to 9 Hz in the 16 s pseudosteady run, loudest
near 2.6 Hz) and rings at its natural frequency near 84 Hz: the first is below hearing, the second
low. Time and pitch are therefore scaled **independently**:

- ``speed`` ``S``: the sound lasts the simulated span divided by ``S`` (default 2: the 16 s run
  becomes 8 s of sound);
- ``pitch`` ``P``: every simulated frequency ``f`` is heard at ``P * f``, whatever the speed.
  The default ``"auto"`` puts the loudest simulated tone near 700 Hz (``P = 700 Hz / f_loudest``,
  two significant digits), or leaves it alone (``P = 1``) if it is already audible
  (200 Hz - 4 kHz). For the paper's run that is ``P = 270``: the forcing 1.9-9 Hz is heard at
  0.5-2.4 kHz, the loudest tone (2.62 Hz) at 706 Hz; the 84 Hz ring (x 270 = 23 kHz) lies above the
  sound's band and is filtered out (``--pitch 20`` hears it at 1.7 kHz). ``"tape"`` means
  ``P = S``: played faster like a tape, every frequency multiplied by the speed, as before.

How (all stated by :meth:`Sound.describe`):

1. the signal minus its quasi-static part (``w1 - w1_qs``, :func:`~eulerdisk.analysis.spectral.quasi_static_w1`,
   or ``N - m g``), then a zero-phase high-pass at ``highpass_hz`` (simulated hertz) that removes
   the slow drift left;
2. a zero-phase low-pass below ``0.45 * rate / P`` simulated hertz (what would land above 0.45 of
   the sample rate is removed, no aliasing), then sampled every ``P / rate`` simulated seconds by a
   cubic spline: played at ``rate`` this is a tape at speed ``P`` (frequencies x ``P``, duration / ``P``);
3. if ``P != S``, time-stretched by ``P / S`` to the requested duration, frequencies kept, by the
   phase vocoder of **librosa** (``librosa.stft``, ``librosa.phase_vocoder``, ``librosa.istft``; Hann
   window spanning four periods of the loudest tone, hop a quarter of it). The phase vocoder keeps
   each spectral peak's instantaneous frequency (measured from the phase advance between frames),
   so a tone of ``f`` simulated hertz is heard at ``P * f`` within a percent or two;
4. optional loudness levelling: divided by ``rms ** level`` with ``rms`` the running RMS over
   ``level_window_s`` seconds of sound (Hann-weighted) (``level = 0``: none, the physical amplitudes; ``1``: all
   parts equally loud; the default 0.5 halves the dynamic range in decibels, so the start-up ring is
   not much louder than the whirr). A slowly varying gain leaves the frequencies where they are;
5. a 0.5 ms fade-in and 10 ms fade-out, then normalised to a peak of 0.89 of full scale, 16-bit PCM.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from eulerdisk.config import ConfigError

SAMPLE_RATE = 44_100
DEFAULT_SPEED = 2.0
DEFAULT_PITCH = "auto"
DEFAULT_LEVEL = 0.5
SIGNALS = ("w1", "normal_force", "rim_deflection")
#: ``pitch = "auto"`` puts the loudest simulated tone here [Hz], unless it is already in ``AUDIBLE``
AUTO_TARGET_HZ = 700.0
AUDIBLE = (200.0, 4000.0)
#: refuse to render more sound than this [s] (or to sample the simulated span more densely than that)
MAX_SOUND_S = 600.0
#: what lands above this fraction of the sample rate is filtered out before sampling
BAND = 0.45


@dataclass
class Sound:
    """A rendered sound.

    Attributes
    ----------
    samples : numpy.ndarray
        int16 PCM samples, mono.
    rate : int
        Sample rate [Hz] (44 100).
    speed : float
        Time compression: the sound lasts ``(t1 - t0) / speed``.
    pitch : float
        Frequency factor: a simulated frequency ``f`` sounds at ``pitch * f`` (independent of ``speed``).
    pitch_rule : str
        How ``pitch`` was chosen: ``"given"``, ``"auto"`` or ``"tape"``.
    method : str
        The resynthesis used (a phase vocoder's library and settings, or none for a tape).
    signal : str
        Which variable was played.
    t0, t1 : float
        The simulated time span [s].
    level : float
        Levelling exponent used.
    info : dict
        The frequencies that matter, simulated and as heard (see :meth:`describe`); ``loudest_hz``
        (simulated) and ``loudest_heard_hz`` (measured in the rendered sound) among them.
    """

    samples: np.ndarray
    rate: int
    speed: float
    signal: str
    t0: float
    t1: float
    level: float
    highpass_hz: float
    pitch: float = 0.0
    pitch_rule: str = "given"
    method: str = ""
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        if not self.pitch:
            self.pitch = self.speed

    @property
    def duration_s(self) -> float:
        return self.samples.size / self.rate

    def describe(self) -> str:
        """One paragraph stating the scaling and what it does to the disk's frequencies."""
        i, p = self.info, self.pitch
        top = BAND * self.rate

        def heard(f: float) -> str:
            h = f * p
            s = f"{h:.4g} Hz" if h < 1e4 else f"{h / 1000:.4g} kHz"
            return s + (f": above the sound's band ({top / 1000:.3g} kHz), filtered out" if h > top else "")

        rule = {"auto": f"auto: the loudest simulated tone near {AUTO_TARGET_HZ:g} Hz, or kept if already audible",
                "tape": "tape: = speed"}.get(self.pitch_rule, "")
        parts = [f"speed {self.speed:g}: {self.t1 - self.t0:.4g} s simulated -> {self.duration_s:.4g} s of sound",
                 f"pitch {p:g}{f' ({rule})' if rule else ''}: every frequency x {p:g}, independent of the speed"]
        if i.get("loudest_hz"):
            s = f"loudest simulated tone {i['loudest_hz']:.3g} Hz -> {heard(i['loudest_hz'])}"
            if i.get("loudest_heard_hz"):
                s += f" (loudest in the sound, measured: {i['loudest_heard_hz']:.4g} Hz)"
            parts.append(s)
        if i.get("forced_hz"):
            lo, hi = i["forced_hz"]
            parts.append(f"forced {lo:.3g}-{hi:.3g} Hz -> {lo * p:.4g}-{heard(hi)}")
        if i.get("natural_hz"):
            parts.append(f"natural {i['natural_hz']:.4g} Hz -> {heard(i['natural_hz'])}")
        parts.append(f"resynthesis: {self.method or 'none'}")
        parts.append(f"signal {self.signal} minus its quasi-static part, high-passed at {self.highpass_hz:g} Hz "
                     f"(simulated); loudness levelling exponent {self.level:g} (0 = physical amplitudes); "
                     f"{self.rate} Hz, 16-bit mono")
        return "; ".join(parts)


def _signal(result, name: str) -> tuple[np.ndarray, np.ndarray]:
    from eulerdisk.analysis.spectral import quasi_static_w1

    ds = result.dataset
    here = [n for n in SIGNALS if n in ds]  # w1: the paraboloid's runs; rim_deflection: the free plate's
    if name not in here:
        raise ConfigError("--signal", f"{name!r} is not a signal of this result; allowed: {', '.join(here)}")
    t = np.asarray(ds["t"].values, dtype=float)
    if name == "w1":
        x = ds["w1"].values - quasi_static_w1(result)
    elif name == "rim_deflection":
        # the rim's deflection at the contact point (model.basis = "free-plate"), its mean removed (the
        # high-pass below takes the slow sag under the travelling load)
        x = ds["rim_deflection"].values - float(np.mean(ds["rim_deflection"].values))
    else:
        x = ds["normal_force"].values - result.config.mass * result.config.gravity.g
    ok = np.isfinite(x)
    return t[ok], np.asarray(x[ok], dtype=float)


def _running_rms(y: np.ndarray, n: int) -> np.ndarray:
    """RMS in a Hann-weighted window of ``n`` samples (smooth, so the gain has no steps)."""
    from scipy.signal import fftconvolve

    n = max(3, min(n, y.size))
    k = np.hanning(n)
    k /= k.sum()
    return np.sqrt(np.maximum(fftconvolve(y * y, k, mode="same"), 0.0))


def frequencies_of(result, t0: float | None = None, t1: float | None = None) -> dict:
    """The run's forced-frequency range and natural frequency [Hz] (for the printed scaling).

    The forced frequency is :func:`~eulerdisk.analysis.spectral.forced_frequency` after the first
    second (or fifth) of the span, its extremes; the natural one is the linearised bending frequency
    (``analysis.linear``). Empty for a free-plate run (several natural frequencies: ``eulerdisk modes``).
    """
    from eulerdisk.analysis import spectral as sp

    out: dict = {}
    if result.config.model.basis != "paraboloid":
        # several modes: no one natural frequency (eulerdisk modes lists them); forced_frequency reads w1
        return out
    try:
        from eulerdisk.analysis.linear import linear_modes

        m = linear_modes(result.config)
        if m.bending:
            out["natural_hz"] = m.bending / (2 * math.pi)
    except Exception:  # a steady state may not exist for an arbitrary run
        pass
    try:
        t = result.dataset["t"].values
        a = t[0] if t0 is None else t0
        b = t[-1] if t1 is None else t1
        tf, f = sp.forced_frequency(result, f_nat=out.get("natural_hz", 80.0), t_start=a + min(1.0, 0.2 * (b - a)))
        f = f[tf <= b]
        if f.size >= 3:
            out["forced_hz"] = (float(np.min(f)), float(np.max(f)))
    except Exception:  # too short a run, say
        pass
    return out


def loudest_frequency(x: np.ndarray, fs: float, lo: float = 0.0) -> float:
    """The frequency [Hz] of the highest peak above ``lo`` of the Hann-windowed power spectrum of
    ``x`` sampled at ``fs`` (4x zero-padded, parabola through the top three bins of the log power);
    0 for a silent signal."""
    x = np.asarray(x, dtype=float)
    if x.size < 4 or not np.any(x):
        return 0.0
    nfft = 1 << int(math.ceil(math.log2(4 * x.size)))
    p = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(x.size), nfft)) ** 2
    f = np.fft.rfftfreq(nfft, 1 / fs)
    band = np.flatnonzero(f >= lo)[1:-1] if lo > 0 else np.arange(1, f.size - 1)
    if band.size == 0:
        return 0.0
    k = int(band[np.argmax(p[band])])
    if p[k] <= 0:
        return 0.0
    a, b, c = np.log(np.maximum(p[k - 1 : k + 2], np.finfo(float).tiny))
    den = a - 2 * b + c
    return float(f[k] + (0.5 * (a - c) / den if den < 0 else 0.0) * (f[1] - f[0]))


def auto_pitch(loudest_hz: float) -> float:
    """The ``pitch = "auto"`` factor: 1 if ``loudest_hz`` is already in :data:`AUDIBLE`, else
    ``AUTO_TARGET_HZ / loudest_hz`` to two significant digits (1 for a silent signal)."""
    if not (loudest_hz > 0 and math.isfinite(loudest_hz)) or AUDIBLE[0] <= loudest_hz <= AUDIBLE[1]:
        return 1.0
    x = AUTO_TARGET_HZ / loudest_hz
    e = 10 ** (math.floor(math.log10(x)) - 1)
    return float(round(x / e) * e)


def _stretch(xw: np.ndarray, n_out: int, rate_ratio: float, period: float) -> tuple[np.ndarray, str]:
    """Time-stretch ``xw`` to ``n_out`` samples, frequencies kept, by librosa's phase vocoder
    (``rate_ratio = speed / pitch``, librosa's ``rate``); ``period`` is the loudest tone's
    period [samples of xw], the Hann window spans four of them."""
    import librosa

    nfft = int(round(4 * period)) if period > 0 else 2048
    nfft = max(16, min(nfft, xw.size))
    nfft -= nfft % 2
    hop = max(1, nfft // 4)
    D = librosa.stft(xw, n_fft=nfft, hop_length=hop, window="hann", center=True)
    D = librosa.phase_vocoder(D, rate=rate_ratio, hop_length=hop)
    y = librosa.istft(D, hop_length=hop, n_fft=nfft, window="hann", center=True, length=n_out)
    stretch = 1 / rate_ratio
    how = (f"librosa {librosa.__version__} phase vocoder: time-stretched x{stretch:.4g} "
           f"(STFT Hann window {nfft} samples = {nfft / period if period > 0 else float('nan'):.2g} periods "
           f"of the loudest tone, hop {hop})")
    return np.asarray(y, dtype=float), how


def _factor(name: str, v) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ConfigError(name, f"{v!r} is not a number") from None
    if not (v > 0 and math.isfinite(v)):
        raise ConfigError(name, f"{v!r} is out of range; allowed: a finite number > 0"
                                + (' (or "auto", "tape")' if name == "--pitch" else ""))
    return v


def make_sound(result, signal: str = "w1", *, speed: float = DEFAULT_SPEED, pitch: float | str = DEFAULT_PITCH,
               level: float = DEFAULT_LEVEL, level_window_s: float = 0.1, highpass_hz: float = 0.5,
               t_start: float | None = None, t_end: float | None = None, rate: int = SAMPLE_RATE) -> Sound:
    """Render a run as sound (see the module docstring for every step).

    Parameters
    ----------
    result : Result
    signal : {"w1", "normal_force", "rim_deflection"}
        ``w1`` for the paraboloid's runs, ``rim_deflection`` (the rim's deflection at the contact point)
        for the free plate's.
    speed : float
        Time compression (> 0): the sound lasts the simulated span / ``speed``.
    pitch : float or {"auto", "tape"}
        Frequency factor (> 0), independent of ``speed``; ``"auto"``: the loudest simulated tone
        near 700 Hz (see :func:`auto_pitch`); ``"tape"``: equal to ``speed``.
    level : float
        Loudness levelling exponent in ``[0, 1]``.
    level_window_s : float
        Running-RMS window of the levelling [s of sound].
    highpass_hz : float
        High-pass cut-off [simulated Hz] removing the slow drift.
    t_start, t_end : float, optional
        Simulated time span to play (default: the whole run).
    rate : int
        Sample rate [Hz].

    Returns
    -------
    Sound
    """
    from scipy.interpolate import CubicSpline

    from eulerdisk.analysis import spectral as sp

    speed = _factor("--speed", speed)
    rule = pitch if isinstance(pitch, str) else "given"
    if rule not in ("auto", "tape", "given"):
        pitch = _factor("--pitch", pitch)  # a number as text
        rule = "given"
    elif rule == "given":
        pitch = _factor("--pitch", pitch)
    if not 0 <= level <= 1:
        raise ConfigError("--level", f"{level!r} is out of range; allowed: in [0, 1]")
    t, x = _signal(result, signal)
    if t.size < 16:
        raise ConfigError("RESULT", f"the run has {t.size} samples; a sound needs at least 16")
    a = t[0] if t_start is None else max(t[0], t_start)
    b = t[-1] if t_end is None else min(t[-1], t_end)
    m = (t >= a) & (t <= b)
    t, x = t[m], x[m]
    if t.size < 16:
        raise ConfigError("--start/--end", "the chosen span holds fewer than 16 samples")
    t, x, fs = sp._uniform(t, x)
    if highpass_hz > 0 and highpass_hz < 0.5 * fs:
        x = sp.highpass(t, x, highpass_hz, order=2)
    loudest = loudest_frequency(x, fs, lo=highpass_hz)
    if rule == "auto":
        pitch = auto_pitch(loudest)
    elif rule == "tape":
        pitch = speed
    span = t[-1] - t[0]
    n_out = int(math.floor(span / speed * rate)) + 1
    if n_out > MAX_SOUND_S * rate:
        raise ConfigError("--speed", f"{speed:g} would make {span / speed:.4g} s of sound (limit {MAX_SOUND_S:g} s); "
                                     f"allowed: >= {span / MAX_SOUND_S:.3g} for this span")
    n_w = int(math.floor(span / pitch * rate)) + 1
    if n_w > MAX_SOUND_S * rate:
        raise ConfigError("--pitch", f"{pitch:g} is too low for this span (the signal would be sampled "
                                     f"{n_w} times); allowed: >= {span / MAX_SOUND_S:.3g}")
    if n_w < 16:
        raise ConfigError("--pitch", f"{pitch:g} is too high for this span ({n_w} samples of the simulated signal); "
                                     f"allowed: <= {span * rate / 16:.3g}")
    nyq_sim = BAND * rate / pitch  # simulated Hz that land at 0.45 * rate
    if nyq_sim < 0.5 * fs:
        x = sp.lowpass(t, x, nyq_sim, order=8)
    # a tape at speed `pitch`: frequencies x pitch, duration / pitch
    y = CubicSpline(t, x)(t[0] + np.arange(n_w) * (pitch / rate))
    if n_w == n_out and pitch == speed:
        method = "none: played as a tape (pitch = speed)"
    else:  # then stretched by pitch / speed to the duration asked, frequencies kept
        period = rate / (pitch * loudest) if loudest > 0 else 0.0
        y, method = _stretch(y, n_out, speed / pitch, period)
    if level > 0:
        rms = _running_rms(y, int(round(level_window_s * rate)))
        floor = 1e-3 * float(np.max(rms)) if rms.size else 0.0
        y = y / np.maximum(rms, max(floor, np.finfo(float).tiny)) ** level
    nin, nout = min(y.size, int(0.0005 * rate)), min(y.size, int(0.010 * rate))
    if nin:
        y[:nin] *= np.linspace(0.0, 1.0, nin)
    if nout:
        y[-nout:] *= np.linspace(1.0, 0.0, nout)
    peak = float(np.max(np.abs(y))) if y.size else 0.0
    if peak > 0:
        y = y * (0.89 / peak)
    samples = np.round(y * 32767).astype(np.int16)
    info = frequencies_of(result, a, b)
    if loudest > 0:
        info["loudest_hz"] = loudest
        info["loudest_heard_hz"] = loudest_frequency(samples.astype(float), rate, lo=min(20.0, highpass_hz * pitch))
    return Sound(samples=samples, rate=rate, speed=float(speed), pitch=float(pitch), pitch_rule=rule,
                 method=method, signal=signal, t0=float(a), t1=float(b), level=float(level),
                 highpass_hz=float(highpass_hz), info=info)


def wav_bytes(sound: Sound) -> bytes:
    """The sound as the bytes of a WAV file (RIFF, PCM 16-bit mono)."""
    import io

    from scipy.io import wavfile

    buf = io.BytesIO()
    wavfile.write(buf, sound.rate, sound.samples)
    return buf.getvalue()


def write_wav(sound: Sound, path: str | Path) -> Path:
    """Write the WAV atomically; returns the path."""
    from eulerdisk.result import atomic_write_bytes

    path = Path(path)
    atomic_write_bytes(path, wav_bytes(sound))
    return path


def spectrogram_png(sound: Sound, path: str | Path, title: str | None = None) -> Path:
    """A spectrogram of the sound itself (time in seconds of sound, frequency as heard, log scale),
    with the simulated time and frequency on the opposite axes; written atomically as PNG."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from eulerdisk.analysis import spectral as sp
    from eulerdisk.analysis.plots import _save

    y = sound.samples.astype(float) / 32767.0
    tau = np.arange(y.size) / sound.rate
    win = min(max(0.02, sound.duration_s / 12), 0.25)
    spec = sp.spectrogram(tau, y, window_s=win, overlap=0.8, detrend="constant", pad=2)
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=110)
    fmin = 15.0
    keep = spec.f >= fmin
    db = spec.db(1e-8)[keep]
    ax.pcolormesh(spec.t, spec.f[keep], db, shading="auto", cmap="magma", vmin=-80, vmax=0, rasterized=True)
    ax.set_yscale("log")
    ax.set_ylim(fmin, min(sound.rate / 2, 20000))
    ax.set_xlabel("time in the sound (s)")
    ax.set_ylabel("frequency heard (Hz)")
    sec = ax.secondary_yaxis("right", functions=(lambda f: f / sound.pitch, lambda f: f * sound.pitch))
    sec.set_ylabel("simulated frequency (Hz)")
    top = ax.secondary_xaxis("top", functions=(lambda s: sound.t0 + s * sound.speed,
                                                lambda t: (t - sound.t0) / sound.speed))
    top.set_xlabel("simulated time (s)")
    ax.set_title(title or f"Sound of {sound.signal}, {sound.speed:g}x speed, pitch x {sound.pitch:g}", fontsize=10)
    _save(fig, Path(path))
    return Path(path)
