"""result.nc as written: compressed and chunked along t, lossless by default; float32 on request,
losing what it says it loses."""

from __future__ import annotations

import numpy as np
import pytest

import eulerdisk
from eulerdisk.config import ConfigError
from eulerdisk.result import NETCDF_CHUNK_SAMPLES, PRECISION_WORDS, Result


@pytest.fixture(scope="module")
def sliding_run():
    """A short coulomb run of the toy that slips: every kind of variable (state, forces,
    energies, slip velocities, contact state, events) is non-trivial."""
    cfg = eulerdisk.load_preset("toy").replace({"run.t_end": 0.4, "contact.mu": 0.05, "run.output_dt": 1e-5})
    return eulerdisk.simulate(cfg)


def test_float64_is_lossless_bit_for_bit(sliding_run, tmp_path):
    """Every variable and every attribute reads back exactly (zlib and shuffle are lossless)."""
    p = tmp_path / "result.nc"
    sliding_run.to_netcdf(p)
    back = Result.from_netcdf(p).dataset
    ds = sliding_run.dataset
    assert set(back.variables) == set(ds.variables)
    for name in ds.variables:
        assert back[name].dtype == ds[name].dtype, name
        assert np.array_equal(back[name].values, ds[name].values, equal_nan=True), name
        assert back[name].attrs.get("units") == ds[name].attrs.get("units"), name
    assert "output_precision" not in back.attrs


def test_the_file_is_compressed_and_chunked_along_t(sliding_run, tmp_path):
    """Each time series has the zlib and shuffle filters and chunks of NETCDF_CHUNK_SAMPLES along
    t; the file is smaller than its data."""
    import netCDF4

    p = tmp_path / "result.nc"
    sliding_run.to_netcdf(p)
    n = sliding_run.dataset.sizes["t"]
    assert n > NETCDF_CHUNK_SAMPLES  # more than one chunk
    with netCDF4.Dataset(p) as nc:
        for name in ("theta", "normal_force", "contact_state", "t"):
            v = nc.variables[name]
            f = v.filters()
            assert f["zlib"] and f["shuffle"], (name, f)
            assert v.chunking() == [NETCDF_CHUNK_SAMPLES], (name, v.chunking())
    data = sum(v.nbytes for v in sliding_run.dataset.variables.values())
    assert p.stat().st_size < 0.8 * data


def test_float32_loses_at_most_half_an_ulp_of_float32(sliding_run, tmp_path):
    """``run.output_precision = "float32"``: the time series are stored as float32, each within
    2**-24 (relative) of the computed value; t and the event times stay float64, bit for bit; the
    file says what it lost; it is smaller than the lossless one."""
    p64, p32 = tmp_path / "a.nc", tmp_path / "b.nc"
    sliding_run.to_netcdf(p64)
    sliding_run.to_netcdf(p32, precision="float32")
    import netCDF4

    with netCDF4.Dataset(p32) as nc:
        assert nc.variables["theta"].dtype == np.float32
        assert nc.variables["t"].dtype == np.float64
        assert nc.getncattr("output_precision") == PRECISION_WORDS["float32"]
    back = Result.from_netcdf(p32).dataset
    ds = sliding_run.dataset
    assert np.array_equal(back["t"].values, ds["t"].values)
    assert np.array_equal(back["event_time"].values, ds["event_time"].values)
    for name in ("theta", "phi", "psi_dot", "normal_force", "energy", "slip_velocity_x"):
        a, b = ds[name].values, back[name].values.astype(float)
        finite = np.isfinite(a)
        err = np.abs(b[finite] - a[finite])
        assert np.all(err <= 2.0**-24 * np.abs(a[finite])), name  # round to nearest: half an ulp
        assert np.any(err > 0), name  # it did round
    assert p32.stat().st_size < 0.75 * p64.stat().st_size


def test_a_wrong_precision_is_a_config_error():
    cfg = eulerdisk.load_preset("pseudosteady")
    with pytest.raises(ConfigError, match="run.output_precision.*float64, float32"):
        cfg.replace({"run.output_precision": "float16"}).validate()


def test_the_config_precision_is_the_default(sliding_run, tmp_path):
    cfg = sliding_run.config.replace({"run.output_precision": "float32"})
    r = Result(sliding_run.dataset, sliding_run.summary, cfg)
    r.to_netcdf(tmp_path / "r.nc")
    import netCDF4

    with netCDF4.Dataset(tmp_path / "r.nc") as nc:
        assert nc.variables["theta"].dtype == np.float32


def test_a_change_to_the_dataset_is_what_is_written(sliding_run, tmp_path):
    """Once the Dataset exists (an access to ``result.dataset``), it is the result: a variable
    changed there is written, and drawn (``columns``)."""
    import xarray as xr

    r = eulerdisk.simulate(sliding_run.config.replace({"run.t_end": 0.01}))
    assert r._dataset is None  # a run builds no Dataset
    r.dataset["theta"] = r.dataset["theta"] * 0 + 0.25
    assert np.all(r.columns["theta"].values == 0.25)
    r.to_netcdf(tmp_path / "r.nc")
    with xr.open_dataset(tmp_path / "r.nc") as back:
        assert np.all(back["theta"].values == 0.25)
