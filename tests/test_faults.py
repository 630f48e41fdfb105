"""Faults that must not lose a run: SIGTERM and SIGHUP, a full disk, an unwritable folder; the
size estimate behind the refusal; the progress bar's clock."""

from __future__ import annotations

import collections
import contextlib
import errno
import io
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import xarray as xr
from preset_runs import preset_run

import eulerdisk
from eulerdisk.cli import EXIT_OUTPUT, main


# ----------------------------------------------------------------------------------------------
# signals on a real process
# ----------------------------------------------------------------------------------------------
def _start_run(out: Path) -> tuple[subprocess.Popen, list[str]]:
    """``eulerdisk run toy`` with the full (Radau) model: about 20 s of integration here."""
    proc = subprocess.Popen([sys.executable, "-m", "eulerdisk", "run", "toy", "--set", "solver.method=radau",
                             "--out", str(out), "--no-figures"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, bufsize=1)
    err: list[str] = []

    def read():
        while True:
            chunk = proc.stderr.read(64)
            if not chunk:
                return
            err.append(chunk)

    threading.Thread(target=read, daemon=True).start()
    return proc, err


def _wait_until_integrating(proc: subprocess.Popen, err: list[str], timeout: float = 240.0) -> None:
    """The progress bar appears once the integration has run 2 s (after any compilation)."""
    t0 = time.monotonic()
    while "s simulated" not in "".join(err):
        if proc.poll() is not None or time.monotonic() - t0 > timeout:
            raise AssertionError("the run never showed its progress bar: " + "".join(err)[-500:])
        time.sleep(0.1)
    time.sleep(1.0)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::eulerdisk.config.ThinPlateWarning")
@pytest.mark.parametrize(("sig", "status"), [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_a_termination_signal_during_integration_writes_the_partial_result(tmp_path, sig, status):
    """SIGTERM or SIGHUP while the toy's full model integrates: the partial result is written with
    status ``interrupted``, the exit status is 128 + the signal, no traceback. A second signal
    0.05 s after the first (while the result is being written) is ignored: the files are complete."""
    out = tmp_path / "o"
    proc, err = _start_run(out)
    try:
        _wait_until_integrating(proc, err)
        proc.send_signal(sig)
        time.sleep(0.05)
        proc.send_signal(sig)
        proc.wait(timeout=120)
    finally:
        proc.kill()
    time.sleep(0.2)
    text = "".join(err)
    assert proc.returncode == status, text[-800:]
    assert "Traceback" not in text
    assert f"interrupted ({signal.Signals(sig).name}): partial result" in text
    r = eulerdisk.Result.from_netcdf(out / "result.nc")
    assert r.summary["status"] == "interrupted"
    assert 0 < r.summary["t_final_s"] < 98.0  # the toy's whole spin ends at 98.1 s
    with xr.open_dataset(out / "result.nc") as ds:
        assert ds.sizes["t"] > 1000 and float(ds["t"][-1]) == pytest.approx(r.summary["t_final_s"], abs=1e-3)
    assert sorted(p.name for p in out.iterdir()) == ["config.toml", "result.nc", "summary.json"]


def test_the_handlers_are_restored_after_a_command(tmp_path):
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    assert main(["presets"]) == 0
    assert {s: signal.getsignal(s) for s in before} == before


# ----------------------------------------------------------------------------------------------
# output that cannot be written
# ----------------------------------------------------------------------------------------------
SHORT = ["--set", "run.t_end=0.2", "--quiet"]


@pytest.mark.parametrize(("code", "words"), [(errno.ENOSPC, "no space left on device"),
                                             (errno.EACCES, "permission denied"),
                                             (errno.EROFS, "read-only file system")])
def test_a_netcdf_that_cannot_be_written_is_one_line_and_keeps_the_summary(tmp_path, monkeypatch, capsys, code,
                                                                           words):
    """Fault injection: the NetCDF write fails with ENOSPC, EACCES or EROFS. One line naming the
    file, the cause and where the numbers went; exit 74; summary.json and config.toml kept, no
    result.nc and no temporary left."""
    from eulerdisk.result import Result

    def fail(self, path):
        raise OSError(code, os.strerror(code), str(path))

    monkeypatch.setattr(Result, "to_netcdf", fail)
    out = tmp_path / "o"
    assert main(["run", "pseudosteady", "--out", str(out), *SHORT]) == EXIT_OUTPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert f"cannot write {str(out / 'result.nc')!r}: {words}" in err[0]
    assert "summary.json" in err[0] and "time series were not written" in err[0]
    assert sorted(p.name for p in out.iterdir()) == ["config.toml", "summary.json"]


def test_figures_that_cannot_be_written_keep_the_result(tmp_path, monkeypatch, capsys):
    from eulerdisk.analysis import plots

    def fail(result, folder):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(Path(folder) / "theta.png"))

    monkeypatch.setattr(plots, "write_figures", fail)
    out = tmp_path / "o"
    assert main(["run", "pseudosteady", "--out", str(out), *SHORT]) == EXIT_OUTPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "theta.png" in err[0] and "no space left on device" in err[0], err
    assert "result.nc, summary.json and config.toml are complete" in err[0]
    assert eulerdisk.Result.from_netcdf(out / "result.nc").summary["status"] == "completed"


@contextlib.contextmanager
def _small_fs(folder: Path, size: str):
    """A real filesystem of ``size`` (tmpfs) at ``folder``, where the test may mount one (root)."""
    folder.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)], capture_output=True,
                       text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here: {r.stderr.strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=False)


@pytest.fixture
def tiny_fs(tmp_path):
    """A real 2 MB filesystem; skipped where none can be mounted."""
    with _small_fs(tmp_path / "tiny", "2m") as d:
        yield d


@pytest.mark.filterwarnings("ignore::eulerdisk.config.ThinPlateWarning")
@pytest.mark.parametrize(("size", "fits"), [("20m", True), ("10m", False)])
def test_a_run_an_event_ends_early_is_judged_by_its_predicted_end(tmp_path, size, fits):
    """The quarter asks for t_end = 100 s (90 MB of samples) but its spin ends at 14.6 s (13.1 MB): on
    20 MB it is accepted (the coarse pre-run predicts the end), on 10 MB refused (the pre-run, cut
    where the outputs would fill the disk, is still going there)."""
    import warnings

    from eulerdisk.cli.run import check_room
    from eulerdisk.config import ConfigError

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cfg = eulerdisk.load_preset("quarter")
    with _small_fs(tmp_path / "fs", size) as d:
        if fits:
            check_room(cfg, d / "o", figures=True)
        else:
            with pytest.raises(ConfigError, match=r"has 10\.\d MB free"):
                check_room(cfg, d / "o", figures=True)


def test_a_run_that_cannot_fit_is_refused_at_once(tiny_fs, capsys):
    """8 s of the paper's case write 4.7 MB: refused before anything runs or is created (exit 2),
    with the estimate and the free space."""
    t0 = time.perf_counter()
    assert main(["run", "pseudosteady", "--set", "run.t_end=8", "--out", str(tiny_fs / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    m = re.search(r"result\.nc ([\d.]+) MB: (\d+) samples to t = 8 s.* has ([\d.]+) MB free", err[0])
    assert m, err[0]
    assert float(m.group(1)) == pytest.approx(4.73, abs=0.01) and int(m.group(2)) == 16002
    assert float(m.group(3)) <= 2.1
    assert not (tiny_fs / "o").exists()
    assert time.perf_counter() - t0 < 60  # at once: no integration of the run itself (generous for CI)


def test_a_disk_that_fills_during_the_write_is_one_line_and_nothing_half_written(tiny_fs, monkeypatch, capsys):
    """The estimate fooled (another process could fill the disk): the real NetCDF write fails on the
    real full filesystem (netCDF4 says only 'HDF error'); the cause is found and named."""
    import shutil

    usage = collections.namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage(10**12, 0, 10**12))
    out = tiny_fs / "o"
    assert main(["run", "pseudosteady", "--set", "run.t_end=8", "--out", str(out), "--quiet"]) == EXIT_OUTPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert f"cannot write {str(out / 'result.nc')!r}: no space left on device" in err[0]
    assert sorted(p.name for p in out.iterdir()) == ["config.toml", "summary.json"]  # no temporary left


def test_a_read_only_filesystem_is_named(tiny_fs, capsys):
    """A real read-only filesystem (the tmpfs remounted read-only): EROFS, named, exit 74."""
    (tiny_fs / "o").mkdir()
    r = subprocess.run(["mount", "-o", "remount,ro", str(tiny_fs)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot remount read-only here: {r.stderr.strip()}")
    assert main(["run", "pseudosteady", "--out", str(tiny_fs / "o"), *SHORT]) == EXIT_OUTPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "config.toml" in err[0] and "read-only file system" in err[0], err


# ----------------------------------------------------------------------------------------------
# the size estimate
# ----------------------------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("preset", ["pseudosteady", "pseudosteady-soft", "nonsteady", "toy", "quarter"])
def test_the_size_estimate_matches_the_written_file(tmp_path, preset):
    """The estimate (the NetCDF's uncompressed size per sample; the end of an event-ended run
    predicted by the coarse rigid pre-run) against the real run of each preset: the predicted
    size within 2 % of the size for the samples the run wrote (the rigid pre-run's end-time
    error O(w1/R); the issue asks 20 %), and the compressed file never larger than the bound."""
    import warnings

    from eulerdisk.result import netcdf_bytes
    from eulerdisk.simulation import predicted_samples

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cfg = eulerdisk.load_preset(preset)
        n, _ = predicted_samples(cfg)
    r = preset_run(preset)  # the preset's whole run, shared with test_end_of_spin's
    r.to_netcdf(tmp_path / "result.nc")
    real = (tmp_path / "result.nc").stat().st_size
    bound = netcdf_bytes(r.dataset.sizes["t"], r.dataset.sizes["event"])
    assert netcdf_bytes(n) == pytest.approx(bound, rel=0.02), (preset, netcdf_bytes(n), bound)
    assert real <= bound, (preset, real, bound)
    # the uncompressed size, as the bound counts it: exact but for the header (the events' bytes with it)
    plain = tmp_path / "plain.nc"
    r.dataset.to_netcdf(plain, engine="netcdf4")
    assert bound == pytest.approx(plain.stat().st_size, rel=2e-3)
    assert real < 0.8 * plain.stat().st_size  # compressed


# ----------------------------------------------------------------------------------------------
# the progress bar
# ----------------------------------------------------------------------------------------------
def test_the_progress_bars_elapsed_time_advances(monkeypatch):
    """It was stuck at [00:00<00:00]: the bar appears after 2 s and counts from the first update."""
    from eulerdisk.simulation import _Progress

    stream = io.StringIO()
    monkeypatch.setattr(sys, "stderr", stream)
    clock = [1000.0]
    bar = _Progress(10.0, True, clock=lambda: clock[0])
    bar.update(0.0)
    shown = []
    for k in range(1, 7):
        clock[0] += 1.0
        bar.update(k * 1.0)
        shown.append(bar.elapsed())
    bar.close()
    assert shown == [0.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    printed = re.findall(r"\[(\d\d):(\d\d)<", stream.getvalue())
    assert [int(m) * 60 + int(s) for m, s in printed][-1] == 6


def test_sound_that_cannot_be_written_is_one_line(tmp_path, monkeypatch, capsys):
    """The other writing commands name the file and the cause too (here ``sound`` on a full disk)."""
    from eulerdisk.analysis import sound as snd

    assert main(["run", "pseudosteady", "--out", str(tmp_path / "o"), *SHORT, "--no-figures"]) == 0

    def fail(s, path):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(snd, "write_wav", fail)
    assert main(["sound", str(tmp_path / "o" / "result.nc"), "--out", str(tmp_path / "s.wav")]) == EXIT_OUTPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "s.wav" in err[0] and "no space left on device" in err[0], err
