"""`eulerdisk sound`: the WAV is 16-bit 44.1 kHz, lasts the simulated span / speed, and its frequencies are
the simulated ones x the pitch, whatever the speed (a tape when pitch = speed, librosa's phase vocoder else)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.io import wavfile

import eulerdisk
from eulerdisk import cli
from eulerdisk.analysis import sound as snd
from eulerdisk.analysis import spectral as sp
from eulerdisk.analysis.linear import linear_modes

T_END = 6.0


@pytest.fixture(scope="module")
def result_nc(tmp_path_factory):
    cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": T_END})
    r = eulerdisk.simulate(cfg)
    d = tmp_path_factory.mktemp("run")
    r.to_netcdf(d / "result.nc")
    (d / "summary.json").write_text(r.summary_json())
    return d / "result.nc", r


def _fft_peak(x: np.ndarray, rate: float, lo: float, hi: float) -> float:
    """Peak frequency in [lo, hi] of a Hann-windowed, 8x zero-padded FFT with a parabola through the
    three top bins of the log-power (an estimator written independently of the package)."""
    n = x.size
    nfft = 1 << int(np.ceil(np.log2(8 * n)))
    X = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(n), nfft)) ** 2
    f = np.fft.rfftfreq(nfft, 1 / rate)
    band = np.flatnonzero((f >= lo) & (f <= hi))
    i = band[np.argmax(X[band])]
    a, b, c = np.log(X[i - 1 : i + 2])
    return float(f[i] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0]))


def _upcrossing_freq(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return 0.5 * (tc[1:] + tc[:-1]), 1 / np.diff(tc)


def _band(x: np.ndarray, rate: float, lo: float, hi: float) -> np.ndarray:
    from scipy import signal

    sos = signal.butter(2, [lo, hi], "bandpass", fs=rate, output="sos")
    return signal.sosfiltfilt(sos, x, padlen=min(x.size - 1, int(3 * rate / lo)))  # the same span in both


@pytest.mark.parametrize(("speed", "level"), [(20.0, None), (8.0, 0.0)])
def test_tape_frequencies_are_the_simulated_ones_times_the_speed(result_nc, tmp_path, capsys, speed, level):
    """--pitch tape (pitch = speed, the old scaling): default levelling 0.5, and physical amplitudes at
    another speed; every period of the forced vibration is where it should be."""
    nc, r = result_nc
    out = tmp_path / "disk.wav"
    extra = [] if level is None else ["--level", str(level)]
    assert cli.main(["sound", str(nc), "--out", str(out), "--speed", str(speed), "--pitch", "tape", *extra]) == 0
    printed = capsys.readouterr().out
    assert f"speed {speed:g}: " in printed and f"every frequency x {speed:g}" in printed
    assert "played as a tape" in printed
    rate, y = wavfile.read(out)
    assert rate == 44100 and y.dtype == np.int16 and y.ndim == 1
    assert abs(y.size - (T_END / speed) * rate) <= 2
    assert 0.8 * 32767 < np.max(np.abs(y.astype(int))) <= 32767
    png = tmp_path / "disk_spectrogram.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    audio = y.astype(float)
    t_sim, w = sp.signal_of(r, "w1")
    fs_sim = 1 / (t_sim[1] - t_sim[0])
    fn = linear_modes(r.config).bending / (2 * np.pi)
    # natural frequency: the simulated w1's spectral peak, after the start-up ringing, against the WAV's
    skip_sim, skip_wav = t_sim >= 1.0, np.arange(audio.size) / rate >= 1.0 / speed
    f_sim = _fft_peak(w[skip_sim], fs_sim, 0.6 * fn, 1.5 * fn)
    f_wav = _fft_peak(audio[skip_wav], rate, 0.6 * fn * speed, 1.5 * fn * speed)
    assert f_wav == pytest.approx(speed * f_sim, rel=0.01)
    assert f_sim == pytest.approx(fn, rel=0.02)  # and that is the disk's natural frequency
    # forced frequency, period by period: zero crossings of both, band-passed alike, matched in time.
    # The sound plays w1 - w1_qs high-passed at 0.5 Hz (its stated processing); the same here.
    lo, hi = 0.8, 8.0  # around the forced frequency (~2 Hz here), far below the natural one
    vib = sp.highpass(t_sim, w - sp.quasi_static_w1(r), 0.5, order=2)
    ts, fsim = _upcrossing_freq(t_sim, _band(vib, fs_sim, lo, hi))
    tw, fwav = _upcrossing_freq(np.arange(audio.size) / rate, _band(audio, rate, lo * speed, hi * speed))
    # clear of the filters' edges, and of the start-up ring, whose first half-cycle the 0.5 ms fade-in trims
    inner = (ts > 2.0) & (ts < T_END - 1.0)
    assert inner.sum() >= 5
    nearest = np.abs(tw[None, :] - ts[inner, None] / speed).argmin(axis=1)  # the same period in the WAV
    assert np.all(np.abs(tw[nearest] - ts[inner] / speed) < 0.1 / (speed * fsim[inner]))
    q = fwav[nearest] / (speed * fsim[inner])
    assert np.allclose(q, 1.0, atol=0.01)
    assert 1.5 < np.median(fsim[inner]) < 3.0  # a few hertz: the nutation-driven forced vibration


def test_normal_force_signal_and_default_output(result_nc, capsys):
    nc, r = result_nc
    argv = ["sound", str(nc), "--signal", "normal_force", "--level", "0", "--speed", "3", "--pitch", "50"]
    assert cli.main(argv) == 0
    assert "pitch 50: every frequency x 50" in capsys.readouterr().out
    wav = nc.with_name("sound_normal_force.wav")
    rate, y = wavfile.read(wav)
    assert rate == 44100 and y.size > 1000
    assert nc.with_name("sound_normal_force_spectrogram.png").exists()
    # the normal force oscillates at the forced frequency of w1: same dominant low frequency
    t_sim, N = sp.signal_of(r, "normal_force")
    m = t_sim >= 1.0
    f_sim = _fft_peak(N[m], 1 / (t_sim[1] - t_sim[0]), 0.8, 20)
    m2 = np.arange(y.size) / rate >= 1.0 / 3
    assert abs(y.size - (T_END / 3) * rate) <= 1
    assert _fft_peak(y[m2].astype(float), rate, 40, 1000) == pytest.approx(50 * f_sim, rel=0.02)


def test_levelling_keeps_frequencies_and_compresses_loudness(result_nc):
    _, r = result_nc
    s0 = snd.make_sound(r, speed=20, pitch="tape", level=0.0)
    s1 = snd.make_sound(r, speed=20, pitch="tape", level=1.0)
    a0, a1 = s0.samples.astype(float), s1.samples.astype(float)
    n = a0.size

    def crest(a):  # peak over RMS: the start-up ring makes the physical sound spiky
        return np.max(np.abs(a)) / np.sqrt(np.mean(a**2))

    assert crest(a1) < crest(a0)
    fn = linear_modes(r.config).bending / (2 * np.pi)
    tail = slice(n // 4, n)
    assert _fft_peak(a1[tail], 44100, 12 * fn, 30 * fn) == pytest.approx(
        _fft_peak(a0[tail], 44100, 12 * fn, 30 * fn), rel=0.005)


def test_sound_bad_input_exits_2_with_one_line(result_nc, tmp_path, capsys):
    nc, _ = result_nc
    for argv in (["sound", str(tmp_path / "missing.nc")],
                 ["sound", str(nc), "--out", str(tmp_path / "x.mp3")],
                 ["sound", str(nc), "--speed", "-1", "--out", str(tmp_path / "x.wav")],
                 ["sound", str(nc), "--speed", "nan", "--out", str(tmp_path / "x.wav")],
                 ["sound", str(nc), "--pitch", "0", "--out", str(tmp_path / "x.wav")],
                 ["sound", str(nc), "--pitch", "-2", "--out", str(tmp_path / "x.wav")],
                 ["sound", str(nc), "--pitch", "nan", "--out", str(tmp_path / "x.wav")],
                 ["sound", str(nc), "--pitch", "inf", "--out", str(tmp_path / "x.wav")],
                 ["sound", str(nc), "--level", "2", "--out", str(tmp_path / "x.wav")]):
        assert cli.main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("eulerdisk: error:") and err.count("\n") == 1, err
        for opt in ("--speed", "--pitch"):
            if opt in argv:
                assert opt in err and ("allowed" in err or "not a number" in err), err
    assert not (tmp_path / "x.wav").exists()
    bad = tmp_path / "bad.nc"
    bad.write_text("not netcdf")
    assert cli.main(["sound", str(bad)]) == 2
    assert "not a readable eulerdisk result" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        cli.main(["sound", str(nc), "--signal", "theta"])
    assert e.value.code == 2
    capsys.readouterr()
    with pytest.raises(SystemExit) as e:
        cli.main(["sound", str(nc), "--pitch", "high"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--pitch" in err and "auto" in err and "tape" in err, err


def _simulated_vibration(r):
    """w1 minus its quasi-static part, high-passed at 0.5 Hz: what the sound plays (its stated processing)."""
    t, w = sp.signal_of(r, "w1")
    return t, sp.highpass(t, w - sp.quasi_static_w1(r), 0.5, order=2), 1 / (t[1] - t[0])


@pytest.mark.parametrize(("speed", "pitch"), [(1.0, 1.0), (0.5, 1.0), (2.0, 270.0), (0.5, 60.0), (5.0, 100.0)])
def test_loudest_tone_is_pitch_times_the_simulated_one(result_nc, speed, pitch):
    """Physical amplitudes (level 0): in each 1.5 s of the run (three windows tiling 1 s to 5.5 s),
    the WAV's loudest tone (in the same stretch of the sound, simulated times / speed) is pitch x
    the simulated w1's loudest tone among those that fit in the sound's band, within 1.5 %; the
    package's stated loudest tone is the simulated one's (1 %); and the WAV lasts the span / speed
    (one sample).  The whole run's loudest tone is not compared: the forced tone is a chirp whose
    6 s spectrum has a broad top, and its argmax is not stable under a time stretch (speed 0.5,
    pitch 60: the WAV's whole-run peak sits at 2.149 Hz x pitch with the exact moment law and at
    1.937 Hz x pitch with tanh, where the simulated spectrum, peaked at 2.014 Hz in both, has 0.55
    and 0.77 of its top, although every window's tone is the same under both laws to 1e-4)."""
    _, r = result_nc
    s = snd.make_sound(r, speed=speed, pitch=pitch, level=0.0)
    assert s.speed == speed and s.pitch == pitch
    assert ("tape" in s.method) == (speed == pitch) and ("librosa" in s.method) == (speed != pitch)
    t, vib, fs = _simulated_vibration(r)
    assert abs(s.samples.size - (t[-1] - t[0]) / speed * s.rate) <= 1
    y = s.samples.astype(float)
    tau = np.arange(y.size) / s.rate
    top = 0.9 * snd.BAND * s.rate / pitch  # simulated Hz below the anti-alias filter's edge
    for a in (1.0, 2.5, 4.0):
        b = a + 1.5
        f_sim = _fft_peak(vib[(t >= a) & (t < b)], fs, 0.6, top)
        f_wav = _fft_peak(y[(tau >= a / speed) & (tau < b / speed)], s.rate, 0.6 * pitch, top * pitch)
        assert f_wav == pytest.approx(pitch * f_sim, rel=0.015), a
    f_sim = _fft_peak(vib, fs, 0.6, top)
    assert s.info["loudest_hz"] == pytest.approx(f_sim, rel=0.01)


def test_speed_does_not_move_the_pitch(result_nc):
    """Pitch 200 at speeds 1 and 4: the same stretch of the run sounds at the same frequency (1 %),
    200 x the simulated one; the sound is 4x shorter."""
    _, r = result_nc
    t, vib, fs = _simulated_vibration(r)
    sounds = {speed: snd.make_sound(r, speed=speed, pitch=200.0, level=0.0) for speed in (1.0, 4.0)}
    assert sounds[1.0].samples.size / sounds[4.0].samples.size == pytest.approx(4.0, rel=1e-4)
    for a in (1.0, 2.5, 4.0):
        b = a + 1.5
        heard = {}
        for speed, s in sounds.items():
            tau = np.arange(s.samples.size) / s.rate
            heard[speed] = _fft_peak(s.samples[(tau >= a / speed) & (tau < b / speed)].astype(float), s.rate, 100, 9000)
        assert heard[4.0] == pytest.approx(heard[1.0], rel=0.01), a
        assert heard[1.0] == pytest.approx(200 * _fft_peak(vib[(t >= a) & (t < b)], fs, 0.5, 45), rel=0.015), a


def test_auto_pitch_rule():
    assert snd.auto_pitch(2.6) == 270.0  # 700 / 2.6 = 269.2, two significant digits
    assert snd.auto_pitch(0.07) == 10000.0
    assert snd.auto_pitch(500.0) == 1.0 and snd.auto_pitch(3000.0) == 1.0  # audible already: left alone
    assert snd.auto_pitch(10000.0) == pytest.approx(0.07)
    assert snd.auto_pitch(0.0) == 1.0


@pytest.mark.slow
def test_default_sound_of_the_papers_run_is_long_and_audible(tmp_path, capsys):
    """`eulerdisk run pseudosteady` (16 s) then `eulerdisk sound` with the defaults: >= 8 s of sound whose
    loudest tone is in 200 Hz - 4 kHz (a laptop's speaker), and the command says so."""
    out = tmp_path / "ps"
    assert cli.main(["run", "pseudosteady", "--out", str(out), "--no-figures", "--quiet"]) == 0
    capsys.readouterr()
    assert cli.main(["sound", str(out / "result.nc")]) == 0
    printed = capsys.readouterr().out
    rate, y = wavfile.read(out / "sound_w1.wav")
    assert y.size / rate >= 8.0 - 1 / rate
    f = _fft_peak(y.astype(float), rate, 20, 20000)
    assert 200 < f < 4000
    assert "speed 2: 16 s simulated -> 8 s of sound" in printed and "pitch 270 (auto" in printed
    assert "librosa" in printed and "loudest simulated tone" in printed
