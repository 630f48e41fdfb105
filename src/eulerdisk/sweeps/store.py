"""A sweep's output folder: manifest, one file per finished case, journal, assembled outputs.

Layout of ``DIR``::

    manifest.json        what the sweep is: every case's resolved config and its SHA-256,
                         the time grid, the variables (written once, atomically)
    sweep.toml           the sweep file as given
    cases/case-000012.npz one per finished case, written atomically by the driver as soon as
                         the case finishes: ``data`` (n_variables x n_t) and ``record`` (JSON:
                         summary, swept values, config hash, worker, run id)
    journal.jsonl        append-only history: one ``run`` and one ``end`` line per invocation,
                         one ``done`` line per finished case (``lost`` if its file vanished)
    sweep.nc | sweep.zarr  the whole sweep, dims case x t (assembled at the end, atomically)
    summary.csv          one row per case: the swept values and every summary field
    summary.parquet      the same table, typed (float64, int64, string, bool; missing as null)
    .lock                held (flock) while a driver works on the folder

A case is finished when its file exists, loads, and its record's config hash is the
manifest's.  ``--resume`` runs only the others, so a sweep killed at any point (even
between writing a case's file and its journal line: the journal is reconciled on resume)
ends with every case recorded exactly once.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from eulerdisk._atomic import atomic_path, atomic_write_bytes
from eulerdisk.config import ConfigError
from eulerdisk.sweeps.spec import MANIFEST_VERSION, SweepSpec

MANIFEST = "manifest.json"
SWEEP_COPY = "sweep.toml"
CASES = "cases"
JOURNAL = "journal.jsonl"
TABLE = "summary.csv"
PARQUET = "summary.parquet"
LOCK = ".lock"
DATASETS = {"netcdf": "sweep.nc", "zarr": "sweep.zarr"}
#: our files; ``--force`` removes these and nothing else
OWN = (MANIFEST, SWEEP_COPY, CASES, JOURNAL, TABLE, PARQUET, *DATASETS.values())
#: statuses of a case that has a result (an interrupted case is run again on resume)
FINISHED = ("completed", "theta_min", "contact_lost", "slip", "failed", "inconsistent", "zeno")
PENDING = "pending"




def case_file(index: int) -> str:
    return f"case-{index:06d}.npz"


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(type(o))


class SweepDir:
    """The output folder of one sweep (see the module docstring)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._lock_fd: int | None = None

    # ------------------------------------------------------------------ setup
    def open(self, spec: SweepSpec, resume: bool, force: bool) -> dict[str, Any] | None:
        """Create or check the folder, take the lock, write the manifest.

        Returns the existing manifest when resuming, else None.  Raises :class:`ConfigError`
        when the folder is not usable as asked (a different sweep, not empty, in use).
        """
        p = self.path
        if p.exists() and not p.is_dir():
            raise ConfigError("--out", f"{str(p)!r} exists and is not a folder")
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise ConfigError("--out", f"cannot create {str(p)!r}: {e.strerror or e}") from None
        self._lock()
        try:
            return self._open_locked(spec, resume, force)
        except BaseException:
            self.close()
            raise

    def _open_locked(self, spec: SweepSpec, resume: bool, force: bool) -> dict[str, Any] | None:
        p = self.path
        manifest = self.read_manifest()
        if manifest is not None and not force:
            if not resume:
                raise ConfigError("--out", f"{str(p)!r} holds a sweep already; pass --resume to finish it or "
                                           f"--force to start it over")
            why = manifest_mismatch(manifest, spec)
            if why:
                raise ConfigError("SWEEP", f"the sweep changed since {str(p)!r} was started ({why}); pass --force "
                                           f"to start over or choose another --out")
            self._clean_temporaries()
            return manifest
        if manifest is None and any(x.name != LOCK for x in p.iterdir()) and not force:
            raise ConfigError("--out", f"{str(p)!r} exists, is not empty and holds no sweep; choose another --out "
                                       f"or pass --force")
        if force:
            for name in OWN:
                q = p / name
                if q.is_dir():
                    shutil.rmtree(q)
                elif q.exists():
                    q.unlink()
            self._clean_temporaries()
        (p / CASES).mkdir(exist_ok=True)
        atomic_write_bytes(p / SWEEP_COPY, (spec.source_text or "").encode())
        manifest = make_manifest(spec)
        atomic_write_bytes(p / MANIFEST, (json.dumps(manifest, indent=1, default=_json_default) + "\n").encode())
        return None

    def _lock(self) -> None:
        try:
            import fcntl
        except ImportError:  # not POSIX: no protection against two drivers
            return
        fd = os.open(self.path / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            other = os.pread(fd, 64, 0).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise ConfigError("--out", f"{str(self.path)!r} is in use by another sweep (pid {other})") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._lock_fd = fd

    def close(self) -> None:
        """Release the lock (the kernel releases it too if the driver dies)."""
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    def _clean_temporaries(self) -> None:
        for folder in (self.path, self.path / CASES):
            if folder.is_dir():
                for q in folder.glob(".*.tmp*"):
                    shutil.rmtree(q, ignore_errors=True) if q.is_dir() else q.unlink(missing_ok=True)

    def read_manifest(self) -> dict[str, Any] | None:
        q = self.path / MANIFEST
        if not q.exists():
            return None
        try:
            return json.loads(q.read_text())
        except (OSError, ValueError) as e:
            raise ConfigError("--out", f"{str(q)!r} is not a readable sweep manifest: {e}") from None

    # ------------------------------------------------------------------ cases
    def write_case(self, record: dict[str, Any], data: np.ndarray) -> None:
        """One finished case, atomically (temporary file + rename)."""
        buf = io.BytesIO()
        text = json.dumps(record, default=_json_default)
        np.savez(buf, data=np.ascontiguousarray(data, dtype=np.float64), record=np.array(text))
        atomic_write_bytes(self.path / CASES / case_file(record["index"]), buf.getvalue())

    def read_case(self, index: int, with_data: bool = True) -> tuple[dict[str, Any], np.ndarray | None] | None:
        q = self.path / CASES / case_file(index)
        try:
            with np.load(q, allow_pickle=False) as z:
                record = json.loads(str(z["record"]))
                data = z["data"] if with_data else None
        except (OSError, ValueError, KeyError):
            return None
        return record, data

    def finished(self, manifest_cases: list[dict[str, Any]]) -> dict[int, dict[str, Any]]:
        """``index -> record`` of the finished cases (file present, hash as in the manifest,
        a finished status)."""
        out = {}
        folder = self.path / CASES
        present = {q.name for q in folder.iterdir()} if folder.is_dir() else set()
        for c in manifest_cases:
            if case_file(c["index"]) not in present:
                continue
            got = self.read_case(c["index"], with_data=False)
            if got is None:
                continue
            record = got[0]
            if record.get("sha256") == c["sha256"] and record.get("summary", {}).get("status") in FINISHED:
                out[c["index"]] = record
        return out

    # ------------------------------------------------------------------ journal
    def journal(self, event: dict[str, Any]) -> None:
        """Append one line (flushed: survives a kill of this process)."""
        line = json.dumps(event | {"time": round(time.time(), 3)}, default=_json_default) + "\n"
        with open(self.path / JOURNAL, "a", encoding="utf-8") as fh:
            fh.write(line)
            fh.flush()

    def read_journal(self) -> list[dict[str, Any]]:
        q = self.path / JOURNAL
        if not q.exists():
            return []
        out = []
        for line in q.read_text(encoding="utf-8").splitlines():
            try:
                out.append(json.loads(line))
            except ValueError:  # a line cut by a crash of the machine
                continue
        return out

    def reconcile_journal(self, finished: dict[int, dict[str, Any]]) -> None:
        """One ``done`` line for every finished case: add those lost when the driver died
        between writing a case and its line; mark ``lost`` the cases whose file is gone."""
        done: dict[int, int] = {}
        for e in self.read_journal():
            if e.get("event") == "done":
                done[e["case"]] = done.get(e["case"], 0) + 1
            elif e.get("event") == "lost":
                done[e["case"]] = done.get(e["case"], 0) - 1
        for i, rec in finished.items():
            if done.get(i, 0) < 1:
                self.journal({"event": "done", "case": i, "run_id": rec.get("run_id"),
                              "status": rec["summary"]["status"], "recovered": True})
        for i, k in done.items():
            if k > 0 and i not in finished:
                self.journal({"event": "lost", "case": i})


def make_manifest(spec: SweepSpec) -> dict[str, Any]:
    from eulerdisk._version import __version__

    return {
        "manifest_version": MANIFEST_VERSION,
        "digest": spec.digest,
        "eulerdisk_version": __version__,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "base": spec.base_name,
        "description": spec.description,
        "fields": list(spec.fields),
        "scales": spec.scales,
        "dt": spec.dt,
        "n_t": spec.n_t,
        "variables": list(spec.variables),
        "format": spec.format,
        "cases": [{"index": c.index, "origin": c.origin, "sha256": c.sha256, "values": c.values, "config": c.toml}
                  for c in spec.cases],
    }


def manifest_mismatch(manifest: dict[str, Any], spec: SweepSpec) -> str:
    """Why ``spec`` is not the sweep of ``manifest`` ('' when it is)."""
    if manifest.get("digest") == spec.digest:
        return ""
    old = manifest.get("cases", [])
    if len(old) != len(spec.cases):
        return f"{len(spec.cases)} cases now, {len(old)} then"
    for o, c in zip(old, spec.cases):
        if o.get("sha256") != c.sha256:
            return f"case {c.index} ({', '.join(f'{k}={v}' for k, v in c.values.items()) or 'base'}) differs"
    if manifest.get("dt") != spec.dt:
        return f"output.dt {spec.dt} now, {manifest.get('dt')} then"
    if manifest.get("variables") != list(spec.variables):
        return "output.variables differ"
    return "the time grid or format version differs"


# ---------------------------------------------------------------------------------- outputs
def summary_keys(records) -> list[str]:
    from eulerdisk.result import SUMMARY_KEYS

    keys = list(SUMMARY_KEYS)
    extra = sorted({k for r in records for k in r["summary"]} - set(keys))
    return keys + extra


def table_rows(manifest: dict[str, Any], records: dict[int, dict[str, Any]]) -> tuple[list[str], list[list[Any]]]:
    """Header and rows of the summary table: ``case``, the swept fields, every summary field,
    ``config_sha256``; a case not finished has status ``pending``."""
    fields = list(manifest["fields"])
    keys = summary_keys(records.values())
    header = ["case", *fields, *keys, "config_sha256"]
    rows = []
    for c in manifest["cases"]:
        rec = records.get(c["index"])
        summ = rec["summary"] if rec else {"status": PENDING}
        rows.append([c["index"], *(c["values"].get(f) for f in fields), *(summ.get(k) for k in keys), c["sha256"]])
    return header, rows


def _csv_cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    if isinstance(v, (list, tuple)):  # model_warnings: a JSON list of its lines
        return json.dumps(list(v))
    return str(v)


def write_table(path: Path, manifest: dict[str, Any], records: dict[int, dict[str, Any]]) -> None:
    """``summary.csv``, atomically (floats with ``repr``: exact round trip)."""
    header, rows = table_rows(manifest, records)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([_csv_cell(v) for v in r])
    atomic_write_bytes(path, buf.getvalue().encode())


#: summary columns typed by name when no case has a value yet (else by their values)
_STRING_COLUMNS = {"status", "message", "contact_model", "sliding_method", "method", "model_warnings",
                   "eulerdisk_version", "config_sha256"}
_INT_COLUMNS = {"case", "n_impacts", "n_slip_onsets", "rhs_evaluations", "steps"}


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and not math.isfinite(v))


def _arrow_column(name: str, values: list[Any]):
    """One column of the summary table as a typed pyarrow array: the CSV's values, with the CSV's
    empty cells (None, a non-finite float) as null; all booleans -> bool, all integers -> int64,
    numbers -> float64, else the CSV's text (a list as its JSON) -> string."""
    import pyarrow as pa

    present = [v for v in values if not _missing(v)]
    cells = [None if _missing(v) else v for v in values]
    if name in _STRING_COLUMNS or any(isinstance(v, (str, list, tuple)) for v in present):
        return pa.array([None if v is None else _csv_cell(v) for v in cells], type=pa.string())
    if present and all(isinstance(v, bool) for v in present):
        return pa.array(cells, type=pa.bool_())
    if any(isinstance(v, bool) for v in present):  # booleans mixed with numbers: as the CSV writes them
        return pa.array([None if v is None else _csv_cell(v) for v in cells], type=pa.string())
    if all(isinstance(v, int) for v in present) and (present or name in _INT_COLUMNS):
        return pa.array(cells, type=pa.int64())
    if all(isinstance(v, (int, float)) for v in present):
        return pa.array([None if v is None else float(v) for v in cells], type=pa.float64())
    return pa.array([None if v is None else _csv_cell(v) for v in cells], type=pa.string())


def write_parquet(path: Path, manifest: dict[str, Any], records: dict[int, dict[str, Any]]) -> None:
    """``summary.parquet``: the rows and columns of ``summary.csv``, typed (see :func:`_arrow_column`),
    atomically (pyarrow, imported here only: ``import eulerdisk`` stays light)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    header, rows = table_rows(manifest, records)
    table = pa.table({h: _arrow_column(h, [r[j] for r in rows]) for j, h in enumerate(header)})
    with atomic_path(path, suffix=".parquet.tmp") as tmp:
        pq.write_table(table, tmp)


def write_tables(folder: Path, manifest: dict[str, Any], records: dict[int, dict[str, Any]]) -> None:
    """``summary.csv`` and ``summary.parquet`` in ``folder``."""
    write_table(folder / TABLE, manifest, records)
    write_parquet(folder / PARQUET, manifest, records)


def assemble(sd: SweepDir, manifest: dict[str, Any], records: dict[int, dict[str, Any]], source_text: str = ""):
    """The whole sweep as one ``xarray.Dataset`` (dims ``case`` x ``t``), read from the case
    files; cases not finished are NaN with status ``pending``."""
    import xarray as xr

    from eulerdisk.result import VARIABLES

    variables = manifest["variables"]
    n_case, n_t = len(manifest["cases"]), manifest["n_t"]
    t = np.arange(n_t) * manifest["dt"]
    block = np.full((len(variables), n_case, n_t), np.nan)
    for c in manifest["cases"]:
        if c["index"] in records:
            got = sd.read_case(c["index"])
            if got is not None and got[1].shape == (len(variables), n_t):
                block[:, c["index"], :] = got[1]
    header, rows = table_rows(manifest, records)
    columns = {h: [r[j] for r in rows] for j, h in enumerate(header)}
    data_vars: dict[str, Any] = {}
    for i, name in enumerate(variables):
        units, long_name = VARIABLES.get(name, ("", name))
        data_vars[name] = (("case", "t"), block[i], {"units": units, "long_name": long_name})
    for key in summary_keys(records.values()):
        data_vars[key] = ("case", _column(columns[key]), {"long_name": f"summary: {key}"})
    data_vars["config"] = ("case", np.array([c["config"] for c in manifest["cases"]], dtype=object),
                           {"long_name": "the case's fully resolved config (TOML)"})
    data_vars["config_sha256"] = ("case", np.array([c["sha256"] for c in manifest["cases"]], dtype=object),
                                  {"long_name": "SHA-256 of the config TOML"})
    coords: dict[str, Any] = {
        "case": ("case", np.arange(n_case), {"long_name": "case index"}),
        "t": ("t", t, {"units": "s", "long_name": "time (common grid)"}),
    }
    from eulerdisk.config import FIELDS

    for f in manifest["fields"]:
        unit = FIELDS.get(f, ("",))[0]
        coords[f] = ("case", _column(columns[f]), {"units": unit, "long_name": f"swept field {f}",
                                                    "scale": manifest.get("scales", {}).get(f, "linear")})
    n_done = sum(1 for c in manifest["cases"] if c["index"] in records)
    attrs = {
        "title": "eulerdisk parameter sweep",
        "base": manifest.get("base", ""),
        "description": manifest.get("description", ""),
        "swept_fields": ", ".join(manifest["fields"]),
        "dt": manifest["dt"],
        "cases_finished": n_done,
        "cases_total": n_case,
        "sweep": source_text,
        "eulerdisk_version": manifest.get("eulerdisk_version", ""),
        "Conventions": "CF-1.8",
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def _column(values: list[Any]) -> np.ndarray:
    """A numeric column as float64 (None -> NaN), booleans as bool, else strings (a list, such as
    ``model_warnings``, as its JSON text)."""
    values = [json.dumps(list(v)) if isinstance(v, (list, tuple)) else v for v in values]
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present) and len(present) == len(values):
        return np.array(values, dtype=bool)
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return np.array([math.nan if v is None else float(v) for v in values], dtype=np.float64)
    return np.array(["" if v is None else str(v) for v in values], dtype=object)


def write_dataset(sd: SweepDir, ds, fmt: str) -> Path:
    """Write the assembled dataset atomically: NetCDF (``sweep.nc``) or Zarr (``sweep.zarr``)."""
    target = sd.path / DATASETS[fmt]
    if fmt == "netcdf":
        with atomic_path(target) as tmp:
            ds.to_netcdf(tmp, engine="netcdf4")
        return target
    tmp = Path(tempfile.mkdtemp(dir=sd.path, prefix=f".{target.name}.", suffix=".tmp"))
    try:
        import warnings

        with warnings.catch_warnings():  # zarr 3: "consolidated metadata is not part of the specification"
            warnings.filterwarnings("ignore", message=".*[Cc]onsolidated metadata.*")
            ds.to_zarr(tmp, mode="w")
        old = None
        if target.exists():
            old = target.with_name(f".{target.name}.old.tmp")
            if old.exists():
                shutil.rmtree(old)
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target
