"""The result of a simulation: an xarray Dataset with units, long names and provenance."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from eulerdisk._atomic import atomic_path, atomic_write_bytes, file_mode  # noqa: F401 (re-exported)
from eulerdisk._version import __version__
from eulerdisk.assumptions import model_warnings
from eulerdisk.config import Config, parameter_vector

# name -> (units, long_name)
VARIABLES: dict[str, tuple[str, str]] = {
    "x1": ("m", "x of the disk centre"),
    "y1": ("m", "y of the disk centre"),
    "z1": ("m", "height of the disk centre"),
    "phi": ("rad", "heading (first 3-1-3 Euler angle)"),
    "theta": ("rad", "inclination of the disk to the table (90 deg = upright)"),
    "psi": ("rad", "spin angle (third Euler angle); the contact point is at rim parameter -psi"),
    "w1": ("m", "bending amplitude (paraboloid mode)"),
    "x1_dot": ("m/s", "rate of x1"),
    "y1_dot": ("m/s", "rate of y1"),
    "z1_dot": ("m/s", "rate of z1"),
    "phi_dot": ("rad/s", "rate of phi"),
    "theta_dot": ("rad/s", "rate of theta"),
    "psi_dot": ("rad/s", "rate of psi"),
    "w1_dot": ("m/s", "rate of w1"),
    "Fx": ("N", "x component of the contact force on the disk (lambda1)"),
    "Fy": ("N", "y component of the contact force on the disk (lambda2)"),
    "Fz": ("N", "z component of the contact force on the disk (lambda3)"),
    "normal_force": ("N", "normal contact force (lambda3)"),
    "friction_force": ("N", "magnitude of the tangential contact force"),
    "friction_ratio": ("1", "friction force / normal force, the friction coefficient the rolling needs"),
    "contact_x": ("m", "x of the contact point P"),
    "contact_y": ("m", "y of the contact point P"),
    "kinetic_energy": ("J", "kinetic energy T"),
    "gravity_energy": ("J", "gravitational potential energy Vg"),
    "elastic_energy": ("J", "bending energy Ve"),
    "energy": ("J", "total energy T + Vg + Ve"),
    "dissipated": ("J", "energy dissipated since t = 0, all of it: the dissipative moment, structural damping, "
                        "rolling resistance, air, friction and impacts (energy + dissipated is conserved)"),
    "gap": ("m", "height of the lowest rim point above the table (0 in contact)"),
    "slip_velocity_x": ("m/s", "x velocity of the material point at P (0 while rolling)"),
    "slip_velocity_y": ("m/s", "y velocity of the material point at P (0 while rolling)"),
    "friction_work": ("J", "energy dissipated by sliding friction since t = 0"),
    "impact_loss": ("J", "energy removed by impacts and the contact's other transitions since t = 0"),
    "moment_e1": ("N m", "dry-friction moment about e1 (the line of nodes; d1 and rolling resistance mu1 N)"),
    "moment_e2": ("N m", "dry-friction moment about e2 (horizontal, normal to the line of nodes; d2 and mu2 N)"),
    "moment_e3": ("N m", "dry-friction moment about e3 (the vertical; d3 and mu3 N)"),
}
#: integer variables on t (name -> units, long_name, flag_values, flag_meanings)
FLAG_VARIABLES: dict[str, tuple[str, str, tuple, str]] = {
    "contact_state": ("1", "contact state", (0, 1, 2), "rolling sliding flight"),
    "moment_state_e1": ("1", "state of the dry-friction moment about e1", (0, 1, 2, 3),
                        "regularised slipping sticking none_in_flight"),
    "moment_state_e2": ("1", "state of the dry-friction moment about e2", (0, 1, 2, 3),
                        "regularised slipping sticking none_in_flight"),
    "moment_state_e3": ("1", "state of the dry-friction moment about e3", (0, 1, 2, 3),
                        "regularised slipping sticking none_in_flight"),
}
#: the variables of the ``moment_event`` dimension: the exact moment law's stick and slip events
MOMENT_EVENT_VARIABLES: dict[str, tuple[str, str]] = {
    "moment_event_time": ("s", "time of the moment's stick or slip event"),
    "moment_event_component": ("1", "the component that sticks or slips (1, 2, 3: about e1, e2, e3)"),
    "moment_event_mode_before": ("1", "its mode before: -1, 1 slipping with omega . e_i < 0, > 0; 2 sticking"),
    "moment_event_mode_after": ("1", "its mode after: -1, 1 slipping with omega . e_i < 0, > 0; 2 sticking"),
}
#: the variables of the ``event`` dimension: the contact's transitions (contact.model = coulomb)
EVENT_VARIABLES: dict[str, tuple[str, str]] = {
    "event_time": ("s", "time of the contact event"),
    "event_kind": ("1", "kind of contact event"),
    "event_state_before": ("1", "contact state before the event"),
    "event_state_after": ("1", "contact state after the event"),
    "event_energy_loss": ("J", "energy the event removed (the impact loss; tiny for slip and stick)"),
}
EVENT_KIND_MEANINGS = "slip stick lift_off impact chatter_end"

SUMMARY_KEYS = (
    "status", "message", "contact_model", "t_final_s", "theta_final_deg", "contact_lost_at_s", "min_normal_force_N",
    "max_friction_ratio", "slip_onset_s", "first_flight_s", "n_impacts", "n_slip_onsets", "time_sliding_s",
    "time_in_flight_s", "sliding_method", "moment_law", "n_moment_events", "time_sticking_e1_s",
    "time_sticking_e2_s", "time_sticking_e3_s", "energy_balance_error_rel", "max_contact_height_residual_m",
    "max_contact_velocity_residual_m_s", "rhs_evaluations", "steps", "wall_s", "k_per_s",
    "method", "model_warnings", "eulerdisk_version",
)


def _dry_moments(cfg: Config, p: np.ndarray, Y: np.ndarray, rigid: bool, modes: np.ndarray, normal: np.ndarray,
                 state: np.ndarray, free_moment: np.ndarray) -> np.ndarray:
    """The dry-friction moments ``m_i`` [N m] about ``e_i`` at each sample (``(n, 3)``): under the
    exact law from the set-valued solve (a sticking component's multiplier: rolling samples
    ``core.outputs.evaluate_moments``, sliding ones ``free_moment`` from
    ``core.outputs.evaluate_free_outputs``), else ``-(d_i + mu_i N) sgn(omega . e_i)`` with the
    run's regularised sign; none in flight."""
    n = Y.shape[0]
    out = np.zeros((n, 3))
    if n == 0:
        return out
    s = cfg.dissipation
    if s.sgn == "exact":
        from eulerdisk.core.outputs import evaluate_moments

        evaluate_moments(Y, p, rigid, modes, out)
        out[state != 0] = free_moment[state != 0]
        return out
    om = np.column_stack([Y[:, 7], -Y[:, 8] * np.sin(Y[:, 3]), Y[:, 6] + Y[:, 8] * np.cos(Y[:, 3])])
    sgn = np.tanh(om / s.sgn_width) if s.sgn == "tanh" else om / np.sqrt(om * om + s.sgn_width ** 2)
    rolling = s.model == "rolling_resistance"
    for i, (d, mu) in enumerate(zip((s.d1, s.d2, s.d3), (s.rolling_mu1, s.rolling_mu2, s.rolling_mu3))):
        out[:, i] = -(d + (mu * normal if rolling else 0.0)) * sgn[:, i]
    out[state == 2] = 0.0
    return out


class Column:
    """One variable of :class:`Columns`: its dimensions, numpy values and attributes (the part of
    ``xarray.DataArray``'s interface the run path uses: ``values``, ``attrs``, ``dims``,
    ``dtype``, ``ndim``, ``shape``)."""

    __slots__ = ("dims", "values", "attrs")

    def __init__(self, dims: tuple[str, ...], values: np.ndarray, attrs: dict[str, Any]):
        self.dims = tuple(dims)
        self.values = values
        self.attrs = attrs

    @property
    def dtype(self):
        return self.values.dtype

    @property
    def ndim(self) -> int:
        return self.values.ndim

    @property
    def shape(self) -> tuple[int, ...]:
        return self.values.shape


class Columns:
    """A result's variables as plain numpy arrays, without xarray: what a run and its outputs
    need (the summary, the NetCDF writer, the figures), with the part of ``xarray.Dataset``'s
    interface they use (``ds[name].values``, ``name in ds``, ``ds.sizes``, ``ds.attrs``,
    ``ds.variables``). :meth:`to_dataset` gives the Dataset (:attr:`Result.dataset` calls it on
    first access). Importing xarray and building a Dataset costs a fresh process 1.3 s (xarray
    looks for dask, which the sweeps install, at its first Variable); a run needs neither."""

    def __init__(self, data: dict[str, Column], coords: dict[str, Column], attrs: dict[str, Any] | None = None):
        self.coords = dict(coords)
        self.data_vars = dict(data)
        self.attrs = dict(attrs or {})

    def __getitem__(self, name: str) -> Column:
        return self.data_vars[name] if name in self.data_vars else self.coords[name]

    def __setitem__(self, name: str, col: Column) -> None:
        self.data_vars[name] = col

    def __contains__(self, name: str) -> bool:
        return name in self.data_vars or name in self.coords

    @property
    def variables(self) -> dict[str, Column]:
        """Every variable, the coordinates first (as ``xarray.Dataset.variables`` orders them)."""
        return {**self.coords, **self.data_vars}

    @property
    def sizes(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for c in self.variables.values():
            for d, n in zip(c.dims, c.shape):
                out.setdefault(d, n)
        return out

    def to_dataset(self):
        """The ``xarray.Dataset`` of these variables (sharing their arrays)."""
        import xarray as xr

        ds = xr.Dataset({k: (c.dims, c.values, c.attrs) for k, c in self.data_vars.items()},
                        coords={k: (c.dims, c.values, c.attrs) for k, c in self.coords.items()})
        ds.attrs.update(self.attrs)
        return ds

    @classmethod
    def from_dataset(cls, ds) -> Columns:
        return cls({k: Column(v.dims, v.values, dict(v.attrs)) for k, v in ds.data_vars.items()},
                   {k: Column(v.dims, v.values, dict(v.attrs)) for k, v in ds.coords.items()}, dict(ds.attrs))


def write_netcdf4(cols: Columns, attrs: dict[str, Any], encoding: dict[str, dict[str, Any]], path) -> None:
    """Write ``cols`` as a NetCDF-4 file at ``path`` with netCDF4 itself (no xarray): a
    dimension per dimension name, a variable per column (the coordinates first, ``t`` a
    coordinate variable, so xarray reads it back as the Dataset it was), each with its
    attributes and its ``encoding`` (:func:`netcdf_encoding`); no fill value (every value is
    written); the global ``attrs``."""
    import netCDF4

    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        for dim, n in cols.sizes.items():
            nc.createDimension(dim, n)
        for name, col in cols.variables.items():
            e = dict(encoding.get(name, {}))
            dtype = np.dtype(e.pop("dtype", col.dtype))
            v = nc.createVariable(name, dtype, col.dims, fill_value=False, **e)
            v.setncatts({k: val for k, val in col.attrs.items()})
            if col.values.size:
                v[:] = np.asarray(col.values).astype(dtype, copy=False)
        nc.setncatts(attrs)


class Result:
    """A simulation's output.

    Attributes
    ----------
    dataset : xarray.Dataset
        Coordinate ``t`` [s] and the variables of ``VARIABLES``, each with ``units`` and
        ``long_name``; attributes hold the resolved config (TOML), ``k_per_s``, the status
        and the package version.
    summary : dict
        The run's summary (the keys of ``SUMMARY_KEYS``), also written as ``summary.json``;
        ``model_warnings`` lists, one line each, the model's assumptions the run left
        (:func:`eulerdisk.assumptions.model_warnings`).
    config : Config
    """

    def __init__(self, dataset, summary: dict[str, Any], config: Config):
        self._dataset = dataset
        self._columns: Columns | None = None
        self.summary = summary
        self.config = config

    @property
    def dataset(self):
        """The result as an ``xarray.Dataset`` (built from :attr:`columns` on first access: a run
        and its outputs, ``eulerdisk run``, never import xarray)."""
        if self._dataset is None:
            self._dataset = self._columns.to_dataset()
        return self._dataset

    @dataset.setter
    def dataset(self, ds) -> None:
        self._dataset = ds
        self._columns = None

    @property
    def columns(self):
        """The variables as numpy arrays, without xarray: a :class:`Columns`, or the Dataset once
        there is one (loaded, built from one, or built by an access to :attr:`dataset`, whose
        changes are then the result's); both give ``[name].values``, ``.attrs``, ``.sizes`` and
        ``name in``."""
        return self._dataset if self._dataset is not None else self._columns

    @classmethod
    def _from_columns(cls, columns: Columns, summary: dict[str, Any], config: Config) -> Result:
        r = cls(None, summary, config)
        r._columns = columns
        return r

    @property
    def status(self) -> str:
        return self.summary["status"]

    def __repr__(self) -> str:
        s = self.summary
        return (f"<eulerdisk.Result status={s['status']!r} t_final={s['t_final_s']:.6g} s "
                f"theta_final={s['theta_final_deg']:.6g} deg samples={self.columns.sizes['t']}>")

    @classmethod
    def from_raw(cls, cfg: Config, raw) -> Result:
        from eulerdisk.core.outputs import (
            OUTPUT_COLUMNS,
            contact_kinematics,
            evaluate_free_outputs,
            evaluate_outputs,
        )

        p = parameter_vector(cfg)
        Y = np.ascontiguousarray(raw.y, dtype=float)
        n = Y.shape[0]
        rigid = getattr(raw, "rigid", cfg.model.rigid)
        contact = getattr(raw, "contact", None)
        out = np.empty((n, len(OUTPUT_COLUMNS)))
        state = np.zeros(n, dtype=np.int8) if contact is None else contact["state"]
        mm = getattr(raw, "moment_modes", None)
        modes = np.zeros((n, 3)) if mm is None else np.ascontiguousarray(mm, dtype=float)
        free_moment = np.zeros((n, 3))  # the exact law's moments at the sliding samples
        if n:
            evaluate_outputs(Y, p, rigid, modes, out)
            if contact is not None and np.any(state != 0):
                evaluate_free_outputs(Y, np.ascontiguousarray(contact["free"]), state,
                                      np.ascontiguousarray(contact["slip_dir"]), p, rigid, modes, out, free_moment)
        col = {name: out[:, i] for i, name in enumerate(OUTPUT_COLUMNS)}
        YF = np.column_stack([Y[:, 0], Y[:, 1], col["z1"], Y[:, 2:6], col["x1_dot"], col["y1_dot"], col["z1_dot"],
                              Y[:, 6:10]]) if n else np.empty((0, 14))
        kin = np.empty((n, 3))
        if n:
            contact_kinematics(np.ascontiguousarray(YF), p, kin)
        data = {
            "x1": Y[:, 0], "y1": Y[:, 1], "z1": col["z1"], "phi": Y[:, 2], "theta": Y[:, 3], "psi": Y[:, 4],
            "w1": Y[:, 5], "x1_dot": col["x1_dot"], "y1_dot": col["y1_dot"], "z1_dot": col["z1_dot"],
            "phi_dot": Y[:, 6], "theta_dot": Y[:, 7], "psi_dot": Y[:, 8], "w1_dot": Y[:, 9],
            "Fx": col["Fx"], "Fy": col["Fy"], "Fz": col["Fz"], "normal_force": col["Fz"],
            "friction_force": np.hypot(col["Fx"], col["Fy"]),
            "contact_x": col["contact_x"], "contact_y": col["contact_y"],
            "kinetic_energy": col["kinetic_energy"], "gravity_energy": col["gravity_energy"],
            "elastic_energy": col["elastic_energy"],
            "energy": col["kinetic_energy"] + col["gravity_energy"] + col["elastic_energy"],
            "dissipated": Y[:, 10],
            "gap": kin[:, 0], "slip_velocity_x": kin[:, 1], "slip_velocity_y": kin[:, 2],
            "friction_work": np.zeros(n) if contact is None else contact["friction_work"],
            "impact_loss": np.zeros(n) if contact is None else contact["impact_loss"],
        }
        with np.errstate(divide="ignore", invalid="ignore"):
            data["friction_ratio"] = np.where(col["Fz"] > 0, data["friction_force"] / col["Fz"], np.inf)
        moment = _dry_moments(cfg, p, Y, rigid, modes, col["Fz"], state, free_moment)
        for i in range(3):
            data[f"moment_e{i + 1}"] = moment[:, i]
        ds = Columns({k: Column(("t",), np.asarray(data[k], dtype=float), {"units": u, "long_name": ln})
                      for k, (u, ln) in VARIABLES.items()},
                     coords={"t": Column(("t",), np.asarray(raw.t, dtype=float), {"units": "s", "long_name": "time"})})
        units, long_name, values, meanings = FLAG_VARIABLES["contact_state"]
        ds["contact_state"] = Column(("t",), np.asarray(state, dtype=np.int8),
                                     {"units": units, "long_name": long_name,
                                      "flag_values": np.array(values, dtype=np.int8), "flag_meanings": meanings})
        for i in range(3):
            units, long_name, values, meanings = FLAG_VARIABLES[f"moment_state_e{i + 1}"]
            ms = np.zeros(n, dtype=np.int8) if mm is None else np.where(modes[:, i] == 2, 2, 1).astype(np.int8)
            ms[state == 2] = 3  # flight: no moment acts
            ds[f"moment_state_e{i + 1}"] = Column(("t",), ms, {"units": units, "long_name": long_name,
                                                               "flag_values": np.array(values, dtype=np.int8),
                                                               "flag_meanings": meanings})
        mev = getattr(raw, "moment_events", None) or []
        mcols = {"moment_event_time": np.array([e[0] for e in mev], dtype=float),
                 "moment_event_component": np.array([e[1] + 1 for e in mev], dtype=np.int8),
                 "moment_event_mode_before": np.array([e[2] for e in mev], dtype=np.int8),
                 "moment_event_mode_after": np.array([e[3] for e in mev], dtype=np.int8)}
        for name, (units, long_name) in MOMENT_EVENT_VARIABLES.items():
            ds[name] = Column(("moment_event",), mcols[name], {"units": units, "long_name": long_name})
        for name, ev_col in event_columns([] if contact is None else contact["events"]).items():
            ds[name] = ev_col
        summary = _summary(cfg, raw, ds, col["contact_height_residual"], col["contact_velocity_residual"])
        ds.attrs.update(dataset_attributes(cfg, summary, raw.method))
        return cls._from_columns(ds, summary, cfg)

    @classmethod
    def from_netcdf(cls, path: str | Path) -> Result:
        """Load a ``result.nc`` written by :meth:`to_netcdf` (with its summary beside it, if any)."""
        import tomllib

        import xarray as xr

        with xr.open_dataset(path) as ds:
            ds = ds.load()
        cfg = Config.from_dict(tomllib.loads(ds.attrs["config"]))
        sp = Path(path).with_name("summary.json")
        summary = json.loads(sp.read_text()) if sp.exists() else {"status": ds.attrs.get("status")}
        return cls(ds, summary, cfg)

    def to_netcdf(self, path: str | Path, precision: str | None = None) -> None:
        """Write the dataset as NetCDF-4, compressed and chunked along ``t``, atomically.

        Parameters
        ----------
        path : str or Path
            The file to write (replaced only once complete).
        precision : {"float64", "float32"}, optional
            The stored precision of the time series (default: the config's
            ``run.output_precision``). ``"float64"`` is lossless: every value reads back bit for
            bit. ``"float32"`` rounds each time series to a 24-bit significand (relative error
            up to 2**-24 = 6.0e-8: e.g. 6e-4 rad on ``phi`` = 1e4 rad); ``t`` and the event
            times stay float64. See :func:`netcdf_encoding`.
        """
        precision = precision or self.config.run.output_precision
        cols = Columns.from_dataset(self._dataset) if self._dataset is not None else self._columns
        enc = netcdf_encoding(cols, precision)
        attrs = dict(cols.attrs)
        if precision != "float64":
            attrs["output_precision"] = PRECISION_WORDS[precision]
        with atomic_path(path) as tmp:
            write_netcdf4(cols, attrs, enc, tmp)

    def summary_json(self) -> str:
        return json.dumps(self.summary, indent=2, allow_nan=False, default=_json_default) + "\n"


#: samples per HDF5 chunk along ``t`` (128 kB of float64): a reader of a window decompresses
#: at most two chunks more than it needs; the compression ratio is the same within 1 % from 4096 up
NETCDF_CHUNK_SAMPLES = 16_384
#: zlib level: 1 compresses the toy's time series to 58 % of their size, level 9 to 57 % at 3x the
#: time (benchmarks/bench_outputs.py); with the byte shuffle filter, which groups the bytes of equal
#: significance (sign and exponent bytes repeat, the low mantissa bytes are noise)
NETCDF_COMPLEVEL = 1
#: what ``run.output_precision`` keeps (the file's ``output_precision`` attribute when not float64)
PRECISION_WORDS = {
    "float64": "float64: every value as computed (lossless)",
    "float32": "float32: every time series but t rounded to a 24-bit significand (relative error <= 2**-24 = "
               "6.0e-8, e.g. 6e-4 rad on phi = 1e4 rad, and energy + dissipated read back only to ~1e-7 of the "
               "energy); t, the event times and the summary keep float64",
}


def dataset_attributes(cfg: Config, summary: dict[str, Any], method: str) -> dict[str, Any]:
    """The global attributes of a run's Dataset: the resolved config, ``k``, the status, the method,
    the version and the references (CF-1.8)."""
    return {
        "title": "eulerdisk simulation",
        "config": cfg.to_toml(),
        "k_per_s": cfg.k_per_s,
        "k_definition": "k = sqrt(nu E / (rho c R)) (docs/model.md sec. 7)",
        "status": summary["status"],
        "message": summary["message"],
        "method": method,
        "eulerdisk_version": __version__,
        "Conventions": "CF-1.8",
        "references": "R. Villanueva and M. Epstein, Vibrations of Euler's disk, Phys. Rev. E 71, 066609 (2005)",
    }


def netcdf_encoding(ds, precision: str = "float64") -> dict[str, dict[str, Any]]:
    """The NetCDF-4 encoding :meth:`Result.to_netcdf` writes ``ds`` with: every variable zlib
    compressed (level :data:`NETCDF_COMPLEVEL`) with the shuffle filter, chunked along its
    dimension by :data:`NETCDF_CHUNK_SAMPLES`; with ``precision = "float32"`` the float time
    series stored as float32 (``t`` and ``event_time`` stay float64). Lossless for float64:
    zlib and shuffle are exact, and every reader of NetCDF-4/HDF5 has them."""
    if precision not in PRECISION_WORDS:
        raise ValueError(f"precision must be one of {', '.join(PRECISION_WORDS)}, not {precision!r}")
    enc: dict[str, dict[str, Any]] = {}
    for name, var in ds.variables.items():
        if var.ndim != 1 or var.shape[0] == 0:
            continue  # HDF5 chunks need a length: empty and scalar variables stay contiguous
        e: dict[str, Any] = {"zlib": True, "complevel": NETCDF_COMPLEVEL, "shuffle": True,
                             "chunksizes": (min(var.shape[0], NETCDF_CHUNK_SAMPLES),)}
        if precision == "float32" and var.dtype == np.float64 and name not in ("t", "event_time"):
            e["dtype"] = "float32"
        enc[name] = e
    return enc


#: the bytes of result.nc that do not grow with the samples (NetCDF/HDF5 header, attributes,
#: the resolved config, the moment events' dimension): measured 48 355 B for the presets, rounded up
NETCDF_HEADER_BYTES = 53_248


#: bytes per contact event in ``result.nc``: its five variables (two float64, three int8); with them the
#: estimate of the quarter's and the toy's files (2691 and 3919 events) is within 6 kB of the real size
NETCDF_EVENT_BYTES = 19


def netcdf_bytes(n_samples: int, n_events: int = 0, precision: str = "float64") -> int:
    """An upper bound of the size of the ``result.nc`` that :meth:`Result.to_netcdf` writes for
    ``n_samples`` samples and ``n_events`` contact events: the size of its data uncompressed
    (every variable of :data:`VARIABLES` as float64, or float32 with ``precision = "float32"``,
    the time coordinate as float64, the contact state as int8, ``NETCDF_EVENT_BYTES`` per
    event) plus the header. The compressed file is smaller (58 % of it for the toy's 98 s
    spin; tests/test_faults.py). The disk-space check uses it: a run's event count is not
    known before it, and the check counts none (0.3 % of the quarter's file for its 2691)."""
    width = 8 if precision == "float64" else 4
    return (int(n_samples) * (width * len(VARIABLES) + 8 + len(FLAG_VARIABLES)) + NETCDF_HEADER_BYTES
            + NETCDF_EVENT_BYTES * int(n_events))


def _json_default(o):
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    raise TypeError(type(o))


def _finite_or_none(v: float):
    return float(v) if math.isfinite(v) else None


def event_columns(events: list) -> dict[str, Column]:
    """The ``event_*`` variables (dimension ``event``, :data:`EVENT_VARIABLES`) of a run's contact events
    ``(t, kind, state before, state after, energy loss)``, with their units and flag meanings."""
    kinds = EVENT_KIND_MEANINGS.split()
    _units, _long_name, values, meanings = FLAG_VARIABLES["contact_state"]
    ev = {
        "event_time": np.array([e[0] for e in events], dtype=float),
        "event_kind": np.array([kinds.index(e[1]) for e in events], dtype=np.int8),
        "event_state_before": np.array([e[2] for e in events], dtype=np.int8),
        "event_state_after": np.array([e[3] for e in events], dtype=np.int8),
        "event_energy_loss": np.array([e[4] for e in events], dtype=float),
    }
    cols = {}
    for name, (units, long_name) in EVENT_VARIABLES.items():
        attrs = {"units": units, "long_name": long_name}
        if name == "event_kind":
            attrs.update(flag_values=np.arange(len(kinds), dtype=np.int8), flag_meanings=EVENT_KIND_MEANINGS)
        elif name.startswith("event_state"):
            attrs.update(flag_values=np.array(values, dtype=np.int8), flag_meanings=meanings)
        cols[name] = Column(("event",), ev[name], attrs)
    return cols


def event_summary(ds) -> dict[str, Any]:
    """The summary's counts and spans of the contact's events, from the ``event_*`` variables and
    ``contact_state`` of ``ds`` (at least one sample): the first slip, the first flight, the impacts
    (``chatter_end`` included), the slip onsets, and the time spent sliding and flying (exact, from the
    events, not from the samples)."""
    kinds = EVENT_KIND_MEANINGS.split()
    state = ds["contact_state"].values
    t_final = float(ds["t"].values[-1])
    ev_t = ds["event_time"].values
    ev_kind = [kinds[int(k)] for k in ds["event_kind"].values]
    ev_after = ds["event_state_after"].values
    spans = np.zeros(3)
    t_prev, s_prev = 0.0, int(state[0])
    for te, sa in zip(list(ev_t) + [t_final], list(ev_after) + [None]):
        spans[s_prev] += te - t_prev
        if sa is not None:
            t_prev, s_prev = te, int(sa)
    slips = [float(te) for te, k in zip(ev_t, ev_kind) if k == "slip"]
    first_sliding = [float(te) for te, sa in zip(ev_t, ev_after) if int(sa) == 1]
    flights = [float(te) for te, sa in zip(ev_t, ev_after) if int(sa) == 2]
    if state[0] == 1:  # launched sliding (its rolling would need more than mu N) or in flight
        first_sliding.insert(0, 0.0)
    if state[0] == 2:
        flights.insert(0, 0.0)
    return {
        "slip_onset_s": min(slips + first_sliding) if (slips or first_sliding) else None,
        "first_flight_s": flights[0] if flights else None,
        "n_impacts": sum(k in ("impact", "chatter_end") for k in ev_kind),
        "n_slip_onsets": len(slips),
        "time_sliding_s": float(spans[1]),
        "time_in_flight_s": float(spans[2]),
    }


def _summary(cfg: Config, raw, ds, height_residual, velocity_residual) -> dict[str, Any]:
    """The run's summary; the residuals are those of the derived constraints (eqs. 8-10)
    evaluated on the integrator's centre rates."""
    n = ds.sizes["t"]
    if n == 0:
        return {k: None for k in SUMMARY_KEYS} | {"status": raw.status, "message": raw.message, "model_warnings": []}
    e = ds["energy"].values
    d = ds["dissipated"].values
    e0 = e[0]
    bal = float(np.max(np.abs(e + d - e0)) / abs(e0)) if e0 != 0 else float("nan")
    state = ds["contact_state"].values
    in_contact = state != 2
    N = ds["normal_force"].values[in_contact] if np.any(in_contact) else np.array([np.nan])
    ratio = ds["friction_ratio"].values[in_contact] if np.any(in_contact) else np.array([np.nan])
    lost = None
    if raw.status == "contact_lost":
        lost = float(ds["t"].values[-1])
    t_final = float(ds["t"].values[-1])
    stuck: list = [None, None, None]
    mev = getattr(raw, "moment_events", None)
    timeline = getattr(raw, "moment_timeline", None)
    if cfg.dissipation.sgn == "exact" and timeline is not None:
        # time in each component's sticking, from every change of the modes (the moments' events
        # and the contact's transitions), to the run's end
        for i in range(3):
            total = 0.0
            for (t0, m), (t1, _m) in zip(timeline, [*timeline[1:], (t_final, None)]):
                if int(m[i]) == 2:
                    total += max(min(t1, t_final) - t0, 0.0)
            stuck[i] = float(total)
    return {
        "status": raw.status,
        "message": raw.message,
        "contact_model": cfg.contact.model,
        "t_final_s": float(ds["t"].values[-1]),
        "theta_final_deg": math.degrees(float(ds["theta"].values[-1])),
        "contact_lost_at_s": lost,
        "min_normal_force_N": _finite_or_none(float(np.min(N))),
        "max_friction_ratio": _finite_or_none(float(np.max(ratio))),
        **event_summary(ds),
        "sliding_method": getattr(raw, "sliding_method", None),
        "moment_law": cfg.dissipation.sgn,
        "n_moment_events": len(mev) if mev is not None else 0,
        "time_sticking_e1_s": stuck[0],
        "time_sticking_e2_s": stuck[1],
        "time_sticking_e3_s": stuck[2],
        "energy_balance_error_rel": _finite_or_none(bal),
        "max_contact_height_residual_m": float(np.max(height_residual)),
        "max_contact_velocity_residual_m_s": float(np.max(velocity_residual)),
        "rhs_evaluations": int(raw.rhs_evaluations),
        "steps": int(raw.steps),
        "wall_s": float(raw.wall_s),
        "k_per_s": float(cfg.k_per_s),
        "method": raw.method,
        "model_warnings": model_warnings(cfg, ds, raw.method),
        "eulerdisk_version": __version__,
    }
