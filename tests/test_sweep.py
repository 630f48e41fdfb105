"""Parameter sweeps from Python: the sweep file and its validation, the cases, the outputs,
resume and interruption (cases run in this process, ``workers=0``; runs of 0.2 s).

The local worker processes and kills are in ``test_cli_sweep.py``, the Dask cluster in
``test_sweep_dask.py``.
"""

from __future__ import annotations

import csv
import json
import pickle
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from sweep_helpers import done_per_case as _done_per_case
from sweep_helpers import records as _records

import eulerdisk
from eulerdisk.config import ConfigError
from eulerdisk.result import SUMMARY_KEYS, VARIABLES
from eulerdisk.sweeps import open_sweep, run_sweep, store, sweep
from eulerdisk.sweeps import worker as _sweep_worker
from eulerdisk.sweeps.spec import build_spec, latin_hypercube, load_sweep, spec_from_dict

SHORT = {"run.t_end": 0.2}
GRID = {"disk.youngs_modulus": [96.5e9, 193e9], "initial.theta0_deg": {"linspace": [15, 25, 3]}}


# ---------------------------------------------------------------------------------- the cases
def test_grid_is_the_full_factorial_first_field_slowest(pseudosteady):
    spec = build_spec("pseudosteady", GRID, overrides=SHORT)
    assert len(spec.cases) == 6
    assert spec.fields == ("disk.youngs_modulus", "initial.theta0_deg")
    got = [(c.values["disk.youngs_modulus"], c.values["initial.theta0_deg"]) for c in spec.cases]
    assert got == [(96.5e9, 15.0), (96.5e9, 20.0), (96.5e9, 25.0), (193e9, 15.0), (193e9, 20.0), (193e9, 25.0)]
    for c in spec.cases:
        assert c.config == pseudosteady.replace(SHORT | c.values)
        assert c.config.to_toml() == c.toml
    assert len({c.sha256 for c in spec.cases}) == 6
    assert spec.n_t == 21 and spec.time_grid()[-1] == pytest.approx(0.2)


def test_ranges_and_scales():
    spec = build_spec("pseudosteady", {"disk.youngs_modulus": {"logspace": [10, 11, 3]},
                                       "disk.thickness": {"geomspace": [0.005, 0.02, 3]}}, overrides=SHORT)
    assert sorted({c.values["disk.youngs_modulus"] for c in spec.cases}) == pytest.approx([1e10, 10**10.5, 1e11])
    assert sorted({c.values["disk.thickness"] for c in spec.cases}) == pytest.approx([0.005, 0.01, 0.02])
    assert spec.scales == {"disk.youngs_modulus": "log", "disk.thickness": "log"}


def test_sweep_file_equals_the_python_form(tmp_path):
    """Quoted dotted keys, nested tables and TOML dotted keys all name a field."""
    f = tmp_path / "s.toml"
    f.write_text('base = "pseudosteady"\n[set]\nrun.t_end = 0.2\n'
                 '[grid]\n"disk.youngs_modulus" = [96.5e9, 193e9]\ninitial.theta0_deg = { linspace = [15, 25, 3] }\n'
                 '[[cases]]\ndisk.youngs_modulus = 50e9\n[[cases]]\n[cases.initial]\ntheta0_deg = 12.5\n'
                 '[output]\ndt = 0.05\n')
    spec = load_sweep(f)
    ref = build_spec("pseudosteady", GRID, cases=[{"disk.youngs_modulus": 50e9}, {"initial.theta0_deg": 12.5}],
                     overrides=SHORT, dt=0.05)
    assert [c.sha256 for c in spec.cases] == [c.sha256 for c in ref.cases]
    assert spec.digest == ref.digest
    assert [c.origin for c in spec.cases] == ["grid"] * 6 + ["cases"] * 2
    # an explicit case keeps the base value of the fields it does not set
    assert spec.cases[6].values == {"disk.youngs_modulus": 50e9, "initial.theta0_deg": 20.0}


def test_base_config_file_relative_to_the_sweep_file(tmp_path, pseudosteady):
    (tmp_path / "disk.toml").write_text(pseudosteady.replace({"disk.radius": 0.4}).to_toml())
    (tmp_path / "s.toml").write_text('base = "disk.toml"\n[grid]\n"run.t_end" = [0.1, 0.2]\n')
    spec = load_sweep(tmp_path / "s.toml")
    assert all(c.config.disk.radius == 0.4 for c in spec.cases)


def test_latin_hypercube_is_seeded_and_stratified():
    lhs = {"samples": 10, "seed": 7, "initial.theta0_deg": [10, 30],
           "disk.youngs_modulus": {"loguniform": [5e10, 5e11]}}
    a = build_spec("pseudosteady", lhs=lhs, overrides=SHORT)
    b = build_spec("pseudosteady", lhs=lhs, overrides=SHORT)
    c = build_spec("pseudosteady", lhs=lhs | {"seed": 8}, overrides=SHORT)
    assert [x.sha256 for x in a.cases] == [x.sha256 for x in b.cases]
    assert [x.sha256 for x in a.cases] != [x.sha256 for x in c.cases]
    th = np.array([x.values["initial.theta0_deg"] for x in a.cases])
    E = np.array([x.values["disk.youngs_modulus"] for x in a.cases])
    assert sorted(np.floor((th - 10) / 2).astype(int)) == list(range(10))  # one point per stratum
    assert sorted(np.floor(np.log(E / 5e10) / np.log(10) * 10).astype(int)) == list(range(10))
    assert a.scales["disk.youngs_modulus"] == "log"
    pts = latin_hypercube(1000, [(0.0, 1.0, "linear")], seed=1)
    assert sorted(int(p[0] * 1000) for p in pts) == list(range(1000))


@pytest.mark.parametrize(
    "kwargs, needles",
    [
        ({"grid": {"disk.youngs_modulu": [1e11]}}, ["grid.disk.youngs_modulu", "did you mean 'disk.youngs_modulus'"]),
        ({"grid": {"disk.youngs_modulus": [1e11, -1.0, 2e11]}},
         ["disk.youngs_modulus", "-1.0 is out of range", "> 0", "case 1 of 3"]),
        ({"grid": {"initial.theta0_deg": {"linspace": [10, 95, 2]}}},
         ["initial.theta0_deg", "in (0, 90)", "case 1 of 2", "initial.theta0_deg=95"]),
        ({"grid": {"initial.theta0_deg": {"linspace": [10, 30]}}}, ["grid.initial.theta0_deg", "[start, stop, n]"]),
        ({"grid": {"initial.theta0_deg": {"linspace": [10, 30, 2.5]}}}, ["grid.initial.theta0_deg", "integer"]),
        ({"grid": {"disk.youngs_modulus": {"logspace": [5e10, 4e11, 3]}}}, ["logspace", "exponents", "geomspace"]),
        ({"grid": {"disk.youngs_modulus": {"range": [1, 2]}}}, ["grid.disk.youngs_modulus", "linspace"]),
        ({"grid": {"disk.youngs_modulus": 1e11}}, ["grid.disk.youngs_modulus", "not a list"]),
        ({"grid": {"disk.thickness": [0.01, 0.6]}}, ["disk.thickness", "< disk.radius", "case 1"]),
        ({"lhs": {"samples": 4, "initial.theta0_deg": [30, 10]}}, ["lhs.initial.theta0_deg", "low < high"]),
        ({"lhs": {"initial.theta0_deg": [10, 30]}}, ["lhs.samples", "missing"]),
        ({"lhs": {"samples": 4, "seed": -1, "initial.theta0_deg": [10, 30]}}, ["lhs.seed", ">= 0"]),
        ({"cases": [{"run.t_end": [1, 2]}]}, ["cases[0].run.t_end", "single value"]),
        ({"grid": {"run.t_end": [0.1]}, "dt": 0.5}, ["output.dt", "<= the longest run.t_end"]),
        ({"grid": {"run.t_end": [0.1]}, "variables": ["theta", "omega"]}, ["output.variables", "'omega'"]),
        ({"grid": {"run.t_end": [0.1]}, "format": "hdf"}, ["output.format", "netcdf"]),
        ({"grid": {"run.t_end": [0.1]}, "overrides": {"disk.radius": -1}}, ["disk.radius", "[set]"]),
        ({}, ["no cases"]),
    ],
)
def test_bad_sweeps_raise_one_line_naming_the_field(kwargs, needles):
    with pytest.raises(ConfigError) as err:
        build_spec("pseudosteady", **kwargs)
    text = str(err.value)
    assert "\n" not in text
    for n in needles:
        assert n in text, text


@pytest.mark.parametrize(
    "data, needles",
    [
        ({"grid": {"run.t_end": [0.1]}}, ["base", "missing"]),
        ({"base": "pseudo", "grid": {"run.t_end": [0.1]}}, ["base", "neither a preset"]),
        ({"base": "pseudosteady", "gird": {"run.t_end": [0.1]}}, ["gird", "did you mean 'grid'"]),
        ({"base": "pseudosteady", "grid": {"run.t_end": [0.1]}, "output": {"step": 0.1}}, ["output.step"]),
    ],
)
def test_bad_sweep_file_keys(data, needles):
    with pytest.raises(ConfigError) as err:
        spec_from_dict(data)
    for n in needles:
        assert n in str(err.value), str(err.value)


def test_impossible_initial_state_is_found_before_anything_runs(tmp_path):
    spec = build_spec("pseudosteady", {"initial.w1": [0.0, 5e-4]}, overrides=SHORT)
    with pytest.raises(ConfigError, match=r"normal force at t = 0.*case 1 of 2"):
        run_sweep(spec, tmp_path / "out", workers=0, progress=False)
    assert not (tmp_path / "out").exists()


def test_payload_and_result_are_plain_data():
    """What crosses the wire: builtins and one numpy array (pickles without the package's classes)."""
    spec = build_spec("pseudosteady", {"initial.theta0_deg": [20.0]}, overrides=SHORT, variables=["theta"])
    payload = _sweep_worker.make_payload(spec.cases[0], spec.dt, spec.n_t, spec.variables, "x")

    def plain(o):
        if isinstance(o, dict):
            return all(isinstance(k, str) and plain(v) for k, v in o.items())
        if isinstance(o, list):
            return all(plain(v) for v in o)
        return o is None or isinstance(o, (str, int, float, bool))

    assert plain(payload)
    assert b"eulerdisk" not in pickle.dumps(payload).replace(b"eulerdisk_version", b"")
    res = _sweep_worker.run_case(pickle.loads(pickle.dumps(payload)))
    data = res.pop("data")
    assert isinstance(data, np.ndarray) and data.dtype == np.float64 and data.shape == (1, spec.n_t)
    assert plain(res)


# ---------------------------------------------------------------------------------- results
def test_sweep_equals_single_runs_resampled(pseudosteady):
    """Every case bit for bit what ``simulate`` gives, on the common grid; a case that loses
    contact early is NaN after its end, with its status."""
    grid = {"initial.w1": [0.0, -6e-4], "initial.theta0_deg": [15.0, 25.0]}
    ds = sweep("pseudosteady", grid, overrides={"run.t_end": 0.3}, dt=0.01, workers=0)
    assert dict(ds.sizes) == {"case": 4, "t": 31}
    assert np.array_equal(ds["t"].values, np.arange(31) * 0.01)
    assert set(VARIABLES) <= set(ds.data_vars) and set(SUMMARY_KEYS) <= set(ds.data_vars)
    for i in range(4):
        vals = {k: float(ds[k].values[i]) for k in grid}
        r = eulerdisk.simulate(pseudosteady.replace({"run.t_end": 0.3} | vals))
        ts = r.dataset["t"].values
        inside = ds["t"].values <= ts[-1]
        for v in ("theta", "w1", "normal_force", "psi_dot", "energy"):
            expect = np.interp(ds["t"].values[inside], ts, r.dataset[v].values)
            assert np.array_equal(ds[v].values[i, inside], expect), (i, v)
            assert np.isnan(ds[v].values[i, ~inside]).all()
        assert ds["status"].values[i] == r.summary["status"]
        for k in SUMMARY_KEYS:
            if k != "wall_s":
                got = ds[k].values[i]
                want = r.summary[k]
                if isinstance(want, list):  # model_warnings: its JSON text in the sweep's table
                    want = json.dumps(want)
                assert (got == want) or (want is None and (got == "" or np.isnan(got))), (k, got, want)
        assert ds["config"].values[i] == r.config.to_toml()
    assert list(ds["status"].values) == ["completed", "completed", "contact_lost", "contact_lost"]


def test_outputs_on_disk(tmp_path):
    out = tmp_path / "s"
    ds = sweep("pseudosteady", GRID, overrides=SHORT, dt=0.02, variables=["theta", "w1"], out=out, workers=0)
    assert {p.name for p in out.iterdir()} >= {"manifest.json", "sweep.nc", "summary.csv", "journal.jsonl", "cases"}
    assert len(list((out / "cases").glob("case-*.npz"))) == 6
    on_disk = open_sweep(out).load()
    assert set(on_disk.data_vars) == set(ds.data_vars)
    for v in ("theta", "w1"):
        assert np.array_equal(on_disk[v].values, ds[v].values)
        assert on_disk[v].attrs["units"] == VARIABLES[v][0]
    assert np.array_equal(on_disk["disk.youngs_modulus"].values, ds["disk.youngs_modulus"].values)
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6
    assert list(rows[0])[:3] == ["case", "disk.youngs_modulus", "initial.theta0_deg"]
    assert set(SUMMARY_KEYS) <= set(rows[0])
    assert [float(r["initial.theta0_deg"]) for r in rows] == [15.0, 20.0, 25.0] * 2
    assert [float(r["t_final_s"]) for r in rows] == list(ds["t_final_s"].values)  # exact round trip
    assert all(r["status"] == "completed" for r in rows)
    assert _done_per_case(out) == {i: 1 for i in range(6)}
    assert (out / "manifest.json").stat().st_mode & 0o044  # readable by others (umask)
    table = _assert_parquet_is_the_csv(out)
    assert table.column("contact_lost_at_s").null_count == 6  # a missing value: never lost, null
    assert table.column("initial.theta0_deg").to_pylist() == [15.0, 20.0, 25.0] * 2
    assert table.column("t_final_s").to_pylist() == list(ds["t_final_s"].values)
    assert not list(out.glob(".*tmp*"))


def _assert_parquet_is_the_csv(out):
    """summary.parquet has summary.csv's columns and rows, each value the CSV's (exactly: floats are
    written with repr), typed: an empty CSV cell is null (or an empty string in a string column)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pq.read_table(out / "summary.parquet")
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert table.column_names == list(rows[0]) and table.num_rows == len(rows)
    for name in table.column_names:
        typ = table.schema.field(name).type
        assert typ in (pa.float64(), pa.int64(), pa.string(), pa.bool_()), (name, typ)
        for got, row in zip(table.column(name).to_pylist(), rows):
            cell = row[name]
            if cell == "":
                assert got is None or (typ == pa.string() and got == ""), (name, got)
            elif typ == pa.float64():
                assert got == float(cell), (name, got, cell)
            elif typ == pa.int64():
                assert got == int(cell), (name, got, cell)
            elif typ == pa.bool_():
                assert cell in ("true", "false") and got == (cell == "true"), (name, got, cell)
            else:
                assert got == cell, (name, got, cell)
    types = {f.name: f.type for f in table.schema}
    assert types["case"] == types["steps"] == types["n_impacts"] == pa.int64()
    assert types["t_final_s"] == types["disk.youngs_modulus"] == pa.float64()
    assert types["status"] == types["config_sha256"] == pa.string()
    return table


def test_a_failing_case_is_recorded_and_the_others_go_on(tmp_path, monkeypatch):
    import eulerdisk.simulation as sim

    real = sim.simulate

    def flaky(cfg, **kw):
        if cfg.initial.theta0_deg == 20.0:
            raise RuntimeError("boom at 20 deg")
        return real(cfg, **kw)

    monkeypatch.setattr(sim, "simulate", flaky)
    spec = build_spec("pseudosteady", GRID, overrides=SHORT, variables=["theta"])
    outcome = run_sweep(spec, tmp_path / "s", workers=0, progress=False)
    assert outcome.n_failed == 2 and outcome.statuses["completed"] == 4
    ds = outcome.dataset
    assert list(ds["status"].values) == ["completed", "failed", "completed"] * 2
    assert "RuntimeError: boom at 20 deg" in ds["message"].values[1]
    assert np.isnan(ds["theta"].values[1]).all() and not np.isnan(ds["theta"].values[0]).any()
    # a failed case is a result: resume does not run it again
    again = run_sweep(spec, tmp_path / "s", workers=0, progress=False, resume=True)
    assert again.n_run == 0 and again.n_skipped == 6


def test_resume_runs_only_the_missing_cases(tmp_path):
    out = tmp_path / "s"
    spec = build_spec("pseudosteady", GRID, overrides=SHORT, variables=["theta"])
    first = run_sweep(spec, out, workers=0, progress=False)
    for i in (1, 4):
        (out / "cases" / store.case_file(i)).unlink()
    (out / "cases" / ".case-000002.npz.abc.tmp").write_bytes(b"half a file")  # a write cut by kill -9
    kept = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in (out / "cases").glob("case-*.npz")}
    second = run_sweep(spec, out, workers=0, progress=False, resume=True)
    assert (second.n_skipped, second.n_run) == (4, 2)
    recs = _records(out)
    assert sorted(recs) == list(range(6))
    assert {i for i, r in recs.items() if r["run_id"] == second.run_id} == {1, 4}
    assert {i for i, r in recs.items() if r["run_id"] == first.run_id} == {0, 2, 3, 5}
    for p in (out / "cases").glob("case-*.npz"):
        if p.name in kept:
            assert (p.stat().st_ino, p.stat().st_mtime_ns) == kept[p.name]
    assert not list((out / "cases").glob(".*tmp"))
    assert _done_per_case(out) == {i: 1 for i in range(6)}
    third = run_sweep(spec, out, workers=0, progress=False, resume=True)
    assert third.n_run == 0
    assert np.array_equal(third.dataset["theta"].values, first.dataset["theta"].values)


def test_a_changed_sweep_or_a_used_folder_is_refused(tmp_path):
    out = tmp_path / "s"
    spec = build_spec("pseudosteady", GRID, overrides=SHORT, variables=["theta"])
    run_sweep(spec, out, workers=0, progress=False)
    with pytest.raises(ConfigError, match="holds a sweep already; pass --resume"):
        run_sweep(spec, out, workers=0, progress=False)
    changed = build_spec("pseudosteady", GRID, overrides={"run.t_end": 0.25}, variables=["theta"])
    with pytest.raises(ConfigError, match=r"the sweep changed .*case 0 .* differs"):
        run_sweep(changed, out, workers=0, progress=False, resume=True)
    fewer = build_spec("pseudosteady", {"initial.theta0_deg": [20.0]}, overrides=SHORT, variables=["theta"])
    with pytest.raises(ConfigError, match="1 cases now, 6 then"):
        run_sweep(fewer, out, workers=0, progress=False, resume=True)
    redo = run_sweep(changed, out, workers=0, progress=False, force=True)
    assert redo.n_run == 6 and all(r["run_id"] == redo.run_id for r in _records(out).values())
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="not empty and holds no sweep"):
        run_sweep(spec, other, workers=0, progress=False)


def test_interrupt_keeps_the_finished_cases_and_resume_finishes(tmp_path, monkeypatch):
    out = tmp_path / "s"
    spec = build_spec("pseudosteady", GRID, overrides=SHORT, variables=["theta"])
    real = _sweep_worker.run_case
    calls = []

    def interrupted_at_the_third(payload):
        calls.append(payload["index"])
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(payload)

    monkeypatch.setattr(_sweep_worker, "run_case", interrupted_at_the_third)
    first = run_sweep(spec, out, workers=0, progress=False)
    assert first.interrupted and first.n_run == 2
    assert list(first.dataset["status"].values) == ["completed"] * 2 + ["pending"] * 4
    assert np.isnan(first.dataset["theta"].values[2:]).all()
    with open(out / "summary.csv", newline="") as fh:
        assert [r["status"] for r in csv.DictReader(fh)] == ["completed"] * 2 + ["pending"] * 4
    table = _assert_parquet_is_the_csv(out)  # the pending cases: null in typed columns
    assert table.column("steps").to_pylist()[2:] == [None] * 4 and table.column("steps").null_count == 4
    assert table.column("t_final_s").null_count == 4
    monkeypatch.setattr(_sweep_worker, "run_case", real)
    second = run_sweep(spec, out, workers=0, progress=False, resume=True)
    assert not second.interrupted and (second.n_skipped, second.n_run) == (2, 4)
    assert list(second.dataset["status"].values) == ["completed"] * 6
    assert _done_per_case(out) == {i: 1 for i in range(6)}


def test_python_api_raises_keyboard_interrupt(monkeypatch):
    monkeypatch.setattr(_sweep_worker, "run_case", lambda p: (_ for _ in ()).throw(KeyboardInterrupt))
    with pytest.raises(KeyboardInterrupt):
        sweep("pseudosteady", {"initial.theta0_deg": [20.0]}, overrides=SHORT, workers=0)


def test_import_stays_light_and_sweep_is_the_function():
    code = ("import sys, eulerdisk, eulerdisk.sweeps, eulerdisk.cli.sweep\n"
            "heavy = [k for k in ('dask', 'distributed', 'xarray', 'numba', 'matplotlib', 'pyarrow', 'librosa',\n"
            "                     'imageio_ffmpeg') if k in sys.modules]\n"
            "assert not heavy, heavy\n"
            "assert eulerdisk.sweep is eulerdisk.sweeps.sweep\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
    ds = eulerdisk.sweep("pseudosteady", {"initial.theta0_deg": [20.0]}, overrides={"run.t_end": 0.05}, workers=0,
                         variables=["theta"])
    assert ds.sizes["case"] == 1


def test_example_sweep_files_are_valid():
    for f in sorted((Path(__file__).resolve().parents[1] / "examples").glob("sweep_*.toml")):
        spec = load_sweep(f)
        assert spec.cases, f
        assert tomllib.loads(f.read_text())["base"]


def test_python_arguments_are_kept_as_a_sweep_file(tmp_path):
    """A sweep given in Python is written as a sweep file that gives the same cases."""
    out = tmp_path / "s"
    lhs = {"samples": 3, "seed": 4, "initial.theta0_deg": [12, 28]}
    sweep("pseudosteady", {"disk.youngs_modulus": {"geomspace": [5e10, 2e11, 2]}}, cases=[{"model.rigid": True}],
          lhs=lhs, overrides={"run.t_end": 0.05}, dt=0.01, variables=["theta"], out=out, workers=0)
    again = load_sweep(out / "sweep.toml")
    manifest = json.loads((out / "manifest.json").read_text())
    assert [c.sha256 for c in again.cases] == [c["sha256"] for c in manifest["cases"]]
    assert open_sweep(out).attrs["sweep"] == (out / "sweep.toml").read_text()


class _PoolBrokenBeforeSubmit:
    """Stands in for ProcessPoolExecutor when its workers died before the driver submitted
    a case: the ping future fails and ``submit`` itself raises, the race CI once hit."""

    pools = 0

    def __init__(self, *args, **kwargs):
        type(self).pools += 1
        self.calls = 0

    def submit(self, fn, *args):
        from concurrent.futures import Future
        from concurrent.futures.process import BrokenProcessPool

        self.calls += 1
        if self.calls > 1:
            raise BrokenProcessPool("A child process terminated abruptly")
        fut = Future()
        fut.set_exception(BrokenProcessPool("A child process terminated abruptly"))
        return fut

    def shutdown(self, wait=True, cancel_futures=False):
        pass


def test_a_pool_broken_before_the_first_submit_is_retried_then_one_error(monkeypatch):
    """``submit`` raising BrokenProcessPool is a dead pool like any other: no case is blamed,
    the pool is rebuilt MAX_EMPTY_POOLS times, then SweepError (one line), no traceback."""
    import concurrent.futures

    from eulerdisk.sweeps import backends

    monkeypatch.setattr(concurrent.futures, "ProcessPoolExecutor", _PoolBrokenBeforeSubmit)
    _PoolBrokenBeforeSubmit.pools = 0
    results = []
    payloads = [{"index": i, "config": ""} for i in range(3)]
    with pytest.raises(backends.SweepError, match="died 3 times in a row"):
        backends.run_local(payloads, 2, results.append, lambda msg: None)
    assert _PoolBrokenBeforeSubmit.pools == backends.MAX_EMPTY_POOLS
    assert results == []


def test_an_interrupt_right_after_a_case_file_is_written_keeps_the_case(tmp_path, monkeypatch):
    """Ctrl-C in the window between a case's file being written and the driver's bookkeeping of it
    (the journal line that follows): the case is on disk, so the interrupted sweep's dataset and table
    must list it as completed, and its journal must have its ``done`` line (CI once caught sweep.nc
    with a case file but status ``pending``)."""
    spec = build_spec("pseudosteady", {"disk.youngs_modulus": [96.5e9, 150e9, 193e9]}, overrides=SHORT)
    real = store.SweepDir.journal
    calls = {"done": 0}

    def journal(self, event):
        if event.get("event") == "done" and not event.get("recovered"):
            calls["done"] += 1
            if calls["done"] == 2:  # the second case: its file is written, its line is not
                raise KeyboardInterrupt
        return real(self, event)

    monkeypatch.setattr(store.SweepDir, "journal", journal)
    out = run_sweep(spec, tmp_path / "o", workers=0, progress=False)
    assert out.interrupted
    files = sorted(p.name for p in (tmp_path / "o" / store.CASES).iterdir())
    assert len(files) == 2
    statuses = list(open_sweep(tmp_path / "o").load()["status"].values)
    assert statuses.count("completed") == 2 and statuses.count("pending") == 1
    done = _done_per_case(tmp_path / "o")
    assert sorted(done) == [0, 1] and all(v == 1 for v in done.values())
