"""`eulerdisk animate`: a headless 3-D GIF of the rolling disk, or an MP4 by the ffmpeg that imageio-ffmpeg ships."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image

import eulerdisk
from eulerdisk import cli
from eulerdisk.analysis import animate as an


@pytest.fixture(scope="module")
def result_nc(tmp_path_factory):
    cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 1.0})
    r = eulerdisk.simulate(cfg)
    d = tmp_path_factory.mktemp("run")
    r.to_netcdf(d / "result.nc")
    (d / "summary.json").write_text(r.summary_json())
    return d / "result.nc", r


def test_gif_frames_show_the_disk_moving(result_nc, tmp_path, capsys):
    nc, r = result_nc
    out = tmp_path / "disk.gif"
    assert cli.main(["animate", str(nc), "--out", str(out), "--fps", "8", "--exaggerate", "500", "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "9 frames at 8 fps" in printed and "exaggerated 500x" in printed
    im = Image.open(out)
    assert im.format == "GIF" and im.n_frames == 9
    frames = []
    for i in range(im.n_frames):
        im.seek(i)
        frames.append(np.asarray(im.convert("RGB"), dtype=float))
    assert frames[0].shape[0] > 200 and frames[0].shape[1] > 300
    # the disk rolls: consecutive frames differ, and a red contact point is drawn in each
    for a, b in zip(frames, frames[1:]):
        assert np.mean(np.abs(a - b)) > 0.05
    for f in frames:  # one palette for all frames keeps the marker's pure red
        red = (f[..., 0] > 200) & (f[..., 1] < 60) & (f[..., 2] < 60)
        assert red.sum() >= 10


def test_rotation_matrix_and_auto_exaggeration(result_nc):
    from eulerdisk.simulation import rotation_matrix

    A = an._rotation(np.array([0.3, -1.0]), np.array([0.4, 0.1]), np.array([1.1, 2.0]))
    assert np.allclose(A[0], rotation_matrix(0.3, 0.4, 1.1)) and np.allclose(A[1], rotation_matrix(-1.0, 0.1, 2.0))
    _, r = result_nc
    ex = an.auto_exaggeration(r)
    peak = float(np.max(np.abs(r.dataset["w1"].values)))
    assert 0.05 < ex * peak / r.config.disk.radius < 0.25  # ~12 % of R, one significant digit
    assert ex == float(f"{ex:.1g}")


def test_mp4_is_written_and_decodes_to_every_frame(result_nc, tmp_path, capsys):
    """No system ffmpeg needed: the MP4 is H.264, non-empty, and reads back (imageio-ffmpeg) with
    the frame count, size and frame rate stated; the frames show the disk moving and the red
    contact point; nothing but the MP4 is left in the folder (written atomically)."""
    import imageio_ffmpeg

    nc, _ = result_nc
    out = tmp_path / "disk.mp4"
    assert an.mp4_available()
    assert cli.main(["animate", str(nc), "--out", str(out), "--fps", "6", "--exaggerate", "500", "--quiet"]) == 0
    assert "7 frames at 6 fps" in capsys.readouterr().out
    assert out.stat().st_size > 1000
    assert [p.name for p in tmp_path.iterdir()] == ["disk.mp4"]
    gen = imageio_ffmpeg.read_frames(str(out))
    meta = next(gen)
    w, h = meta["size"]
    frames = [np.frombuffer(f, dtype=np.uint8).reshape(h, w, 3).astype(float) for f in gen]
    assert len(frames) == 7
    assert meta["fps"] == pytest.approx(6.0) and meta["codec"].startswith("h264")
    assert w % 16 == 0 and h % 16 == 0 and w > 300 and h > 200
    for a, b in zip(frames, frames[1:]):
        assert np.mean(np.abs(a - b)) > 0.05
    for f in frames:  # H.264 blurs colours a little: a reddish blob of the contact point
        red = (f[..., 0] > 170) & (f[..., 1] < 90) & (f[..., 2] < 90)
        assert red.sum() >= 5


def test_mp4_without_an_encoder_exits_2(result_nc, tmp_path, capsys, monkeypatch):
    nc, _ = result_nc
    monkeypatch.setattr(an, "mp4_available", lambda: False)
    assert cli.main(["animate", str(nc), "--out", str(tmp_path / "x.mp4"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ffmpeg" in err and ".gif" in err
    assert not (tmp_path / "x.mp4").exists()


def test_animate_bad_input_exits_2(result_nc, tmp_path, capsys):
    nc, _ = result_nc
    for argv in (["animate", str(nc), "--out", str(tmp_path / "x.avi")],
                 ["animate", str(nc), "--exaggerate", "0", "--out", str(tmp_path / "x.gif")],
                 ["animate", str(nc), "--start", "5", "--out", str(tmp_path / "x.gif")],
                 ["animate", str(nc), "--fps", "1000", "--speed", "0.01", "--out", str(tmp_path / "x.gif")],
                 ["animate", str(tmp_path / "nope.nc")]):
        assert cli.main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("eulerdisk: error:") and err.count("\n") == 1, err
    assert not list(tmp_path.glob("*.gif"))
    assert math.isfinite(an.auto_exaggeration(eulerdisk.Result.from_netcdf(nc)))
