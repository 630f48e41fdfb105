"""The real disks' sound in real time (speed 1, pitch 1: no scaling): the whirr's pitch is the simulated one."""

import io
import warnings

import numpy as np
import pytest
from scipy.io import wavfile

import eulerdisk
from eulerdisk.analysis.sound import make_sound, wav_bytes
from eulerdisk.config import ThinPlateWarning


def _peak_hz(x, rate):
    x = (x - x.mean()) * np.hanning(x.size)
    n = 8 * x.size
    spec = np.abs(np.fft.rfft(x, n))
    f = np.fft.rfftfreq(n, 1 / rate)
    i = np.argmax(spec[1:]) + 1
    a, b, c = np.log(spec[i - 1 : i + 2])
    return f[i] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])


@pytest.fixture(scope="module")
def quarter():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ThinPlateWarning)
        return eulerdisk.simulate(eulerdisk.load_preset("quarter"))


@pytest.mark.filterwarnings("ignore::eulerdisk.config.ThinPlateWarning")  # toy, quarter: expected
def test_real_time_wav_has_the_simulated_pitch(quarter):
    """Within windows of the quarter's spin (0.4 s each, where the pitch changes < 1%), the WAV's
    dominant frequency equals that of the simulated normal force within 1%; and it rises."""
    ds = quarter.dataset
    t_end = quarter.summary["t_final_s"]
    heard = []
    for a in (4.0, 10.0, t_end - 1.5):
        b = a + 0.4
        snd = make_sound(quarter, "normal_force", speed=1.0, pitch=1.0, level=0.0, t_start=a, t_end=b)
        rate, data = wavfile.read(io.BytesIO(wav_bytes(snd)))
        assert rate == 44_100 and data.dtype == np.int16
        assert abs(data.size / rate - 0.4) < 1e-3  # real time: 0.4 s of motion is 0.4 s of sound
        f_wav = _peak_hz(data.astype(float), rate)
        sel = (ds["t"].values >= a) & (ds["t"].values <= b)
        N = ds["normal_force"].values[sel]
        t = ds["t"].values[sel]
        N = N - np.polyval(np.polyfit(t, N, 2), t)
        f_sim = _peak_hz(N, 1 / (t[1] - t[0]))
        assert f_wav == pytest.approx(f_sim, rel=0.01)
        heard.append(f_wav)
    assert heard[0] < heard[1] < heard[2]
    assert heard[2] > 5 * heard[0]
