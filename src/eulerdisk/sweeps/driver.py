"""The sweep driver: build the cases, run them on a backend, store each as it finishes.

:func:`sweep` (``eulerdisk.sweep``) is the one-call API; :func:`run_sweep` runs a
:class:`~eulerdisk.sweeps.spec.SweepSpec` into a folder. The spec format is in
``eulerdisk.sweeps.spec``, the folder layout in ``eulerdisk.sweeps.store``, the backends (this
process, local worker processes, a dask.distributed cluster) in ``eulerdisk.sweeps.backends``,
and what a worker does with one case in ``eulerdisk.sweeps.worker``.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import tempfile
import threading
import time
import uuid
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eulerdisk.config import Config, ConfigError
from eulerdisk.sweeps import backends
from eulerdisk.sweeps.backends import SweepError, default_workers
from eulerdisk.sweeps.spec import SweepSpec, build_spec, check_startable, load_sweep, spec_from_dict

__all__ = ["sweep", "run_sweep", "load_sweep", "build_spec", "spec_from_dict", "open_sweep", "SweepSpec",
           "SweepOutcome", "SweepError", "default_workers"]

#: rewrite summary.csv and summary.parquet at most this often while a sweep runs [s]
TABLE_PERIOD = 30.0


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    out : Path
        The output folder.
    n_cases : int
        Cases in the sweep.
    n_skipped : int
        Cases already finished (``resume``).
    n_run : int
        Cases finished by this call.
    statuses : Counter
        Status of every finished case (all calls).
    interrupted : bool
        Stopped by Ctrl-C / SIGTERM; rerun with ``resume`` to finish.
    run_id : str
        This call's id (in the case records and the journal).
    wall_s : float
        Wall time of the execution phase (workers started, cases run).
    dataset : xarray.Dataset or None
        The assembled sweep (in memory).
    paths : dict
        ``dataset`` and ``table`` paths written.
    executor : str
        How the cases ran.
    warnings : list of str
    """

    out: Path
    n_cases: int
    n_skipped: int = 0
    n_run: int = 0
    statuses: Counter = field(default_factory=Counter)
    interrupted: bool = False
    run_id: str = ""
    wall_s: float = 0.0
    dataset: Any = None
    paths: dict[str, Path] = field(default_factory=dict)
    executor: str = ""
    warnings: list[str] = field(default_factory=list)

    @property
    def n_failed(self) -> int:
        return self.statuses.get("failed", 0)

    @property
    def n_finished(self) -> int:
        return sum(self.statuses.values())


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """SIGTERM ends the sweep like Ctrl-C (finished cases kept, partial outputs written).

    Only where nobody handles SIGTERM yet: under ``eulerdisk sweep`` the command line's own
    handler (``eulerdisk.cli.common``) does it, and sets the exit status 143."""
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        yield
        return

    def handler(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


# ---------------------------------------------------------------------------------- driver
def run_sweep(
    spec: SweepSpec,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: Any = None,
    resume: bool = False,
    force: bool = False,
    progress: bool = True,
    echo=None,
    write_outputs: bool = True,
) -> SweepOutcome:
    """Run a sweep into the folder ``out``.

    Parameters
    ----------
    spec : SweepSpec
        From :func:`load_sweep` or :func:`build_spec`.
    out : str or Path
        Output folder (see ``eulerdisk.sweeps.store`` for its layout).
    workers : int, optional
        Local worker processes (default: every core); 0 runs the cases in this process.
    scheduler : str or distributed.Client, optional
        Run on this dask.distributed cluster instead (``"tcp://host:port"``).
    resume : bool
        Continue the sweep already in ``out``: finished cases are not run again.  A changed
        sweep raises :class:`ConfigError`.
    force : bool
        Start over: remove an earlier sweep's files from ``out``.
    progress : bool
        A progress bar (tqdm, on stderr): cases done, failed, time left.
    echo : callable, optional
        Where one-line notices go (default: stderr).
    write_outputs : bool
        Write ``sweep.nc``/``sweep.zarr``, ``summary.csv`` and ``summary.parquet`` at the end (the per-case files are
        always written).

    Returns
    -------
    SweepOutcome
        ``interrupted`` is set when Ctrl-C or SIGTERM stopped it; the outputs then hold the
        finished cases and status ``pending`` for the others.

    Raises
    ------
    ConfigError
        A case that cannot start, an unusable ``out``, a changed sweep on ``resume``, a
        scheduler that cannot be reached, a bad ``workers``.
    """
    from eulerdisk._version import __version__
    from eulerdisk.sweeps import store
    from eulerdisk.sweeps.worker import make_payload

    if echo is None:
        def echo(msg: str) -> None:
            print(msg, file=sys.stderr, flush=True)
    if scheduler is not None and workers is not None:
        raise ConfigError("--workers", "give either workers or a scheduler, not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 0):
        raise ConfigError("--workers", f"{workers!r} is out of range; allowed: an integer >= 0 "
                                       f"(0: run the cases in this process)")
    check_startable(spec)  # every case can start: before anything is written or run

    sd = store.SweepDir(out)
    sd.open(spec, resume=resume, force=force)
    outcome = SweepOutcome(out=sd.path, n_cases=len(spec.cases), run_id=uuid.uuid4().hex[:12],
                           warnings=list(spec.warnings))
    try:
        manifest = sd.read_manifest()
        records = sd.finished(manifest["cases"])
        sd.reconcile_journal(records)
        outcome.n_skipped = len(records)
        outcome.statuses.update(r["summary"]["status"] for r in records.values())
        todo = [c for c in spec.cases if c.index not in records]
        n = 0
        if scheduler is not None:
            outcome.executor = f"dask scheduler {scheduler if isinstance(scheduler, str) else 'client'}"
        else:
            n = default_workers() if workers is None else workers
            n = min(n, max(len(todo), 1))
            outcome.executor = "this process" if n == 0 else f"{n} local worker process{'es' if n != 1 else ''}"
        sd.journal({"event": "run", "run_id": outcome.run_id, "pid": os.getpid(), "executor": outcome.executor,
                    "cases": len(spec.cases), "skipped": len(records), "todo": len(todo)})
        warned_version = [False]
        bar = _bar(len(spec.cases), len(records), outcome.statuses.get("failed", 0), progress)
        last_table = [time.monotonic()]

        def on_result(res: dict[str, Any]) -> None:
            i = res["index"]
            case = spec.cases[i]
            summ = res["summary"]
            record = {"index": i, "sha256": case.sha256, "values": case.values, "summary": summ,
                      "run_id": outcome.run_id, "pid": res.get("pid"), "host": res.get("host"),
                      "elapsed_s": res.get("elapsed_s"), "finished_at": round(time.time(), 3)}
            sd.write_case(record, res["data"])
            finished = summ["status"] in store.FINISHED  # an interrupted case runs again on resume
            sd.journal({"event": "done" if finished else "unfinished", "case": i, "run_id": outcome.run_id,
                        "status": summ["status"], "pid": res.get("pid"), "host": res.get("host"),
                        "elapsed_s": res.get("elapsed_s")})
            if finished:
                records[i] = record
                outcome.statuses[summ["status"]] += 1
            outcome.n_run += 1
            v = summ.get("eulerdisk_version")
            if v and v != __version__ and not warned_version[0]:
                warned_version[0] = True
                echo(f"eulerdisk: warning: a worker runs eulerdisk {v}, this driver {__version__}")
            bar.update(1)
            if summ["status"] not in ("completed",):
                bar.set_postfix_str(_postfix(outcome.statuses), refresh=False)
            if write_outputs and time.monotonic() - last_table[0] > TABLE_PERIOD:
                store.write_tables(sd.path, manifest, records)
                last_table[0] = time.monotonic()

        payloads = [make_payload(c, spec.dt, spec.n_t, spec.variables, __version__) for c in todo]
        wall0 = time.perf_counter()
        try:
            with _sigterm_as_interrupt():
                if not payloads:
                    pass
                elif scheduler is not None:
                    backends.run_dask(payloads, scheduler, on_result, echo, outcome.run_id)
                elif n == 0:
                    backends.run_in_process(payloads, on_result, echo)
                else:
                    backends.run_local(payloads, n, on_result, echo)
        except KeyboardInterrupt:
            outcome.interrupted = True
        finally:
            outcome.wall_s = time.perf_counter() - wall0
            bar.close()
        if outcome.interrupted:
            # an interrupt between a case's file being written and on_result's bookkeeping leaves
            # that case out of ``records``: the files on disk are the truth (seen in CI: two case
            # files, one of them still "pending" in sweep.nc)
            for i, rec in sd.finished(manifest["cases"]).items():
                if i not in records:
                    records[i] = rec
                    outcome.statuses[rec["summary"]["status"]] += 1
                    outcome.n_run += rec.get("run_id") == outcome.run_id
            sd.reconcile_journal(records)
        sd.journal({"event": "end", "run_id": outcome.run_id, "ran": outcome.n_run,
                    "interrupted": outcome.interrupted, "wall_s": round(outcome.wall_s, 3)})
        ds = store.assemble(sd, manifest, records, spec.source_text)
        outcome.dataset = ds
        if write_outputs:
            outcome.paths["dataset"] = store.write_dataset(sd, ds, spec.format)
            store.write_tables(sd.path, manifest, records)
            outcome.paths["table"] = sd.path / store.TABLE
            outcome.paths["parquet"] = sd.path / store.PARQUET
        return outcome
    finally:
        sd.close()


def _postfix(statuses: Counter) -> str:
    ended = {k: v for k, v in statuses.items() if k not in ("completed", "failed")}
    text = f"failed {statuses.get('failed', 0)}"
    if ended:
        text += ", " + ", ".join(f"{k} {v}" for k, v in sorted(ended.items()))
    return text


class _NoBar:
    def update(self, n: int = 1) -> None:
        pass

    def set_postfix_str(self, s: str = "", refresh: bool = True) -> None:
        pass

    def close(self) -> None:
        pass


def _bar(total: int, initial: int, failed: int, enabled: bool):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc="sweep", unit="case", file=sys.stderr, dynamic_ncols=True,
                smoothing=0.1, postfix=f"failed {failed}")


def open_sweep(path: str | Path):
    """The assembled dataset of a sweep folder (``sweep.nc`` or ``sweep.zarr``), opened lazily."""
    import xarray as xr

    from eulerdisk.sweeps import store

    p = Path(path)
    for fmt, name in store.DATASETS.items():
        if (p / name).exists():
            return xr.open_zarr(p / name) if fmt == "zarr" else xr.open_dataset(p / name)
    raise ConfigError(str(path), "holds no sweep dataset (sweep.nc or sweep.zarr)")


def sweep(
    base: str | Path | Config | dict,
    grid: dict[str, Any] | None = None,
    *,
    cases: list[dict[str, Any]] | None = None,
    lhs: dict[str, Any] | None = None,
    overrides: dict[str, Any] | None = None,
    dt: float | None = None,
    variables: list[str] | None = None,
    out: str | Path | None = None,
    workers: int | None = None,
    scheduler: Any = None,
    resume: bool = False,
    force: bool = False,
    progress: bool = False,
    format: str = "netcdf",
):
    """Run a parameter sweep and return it as one dataset.

    Parameters
    ----------
    base : str, Path, Config or dict
        A preset name, a config file, a :class:`~eulerdisk.Config` or a nested config dict.
    grid : dict, optional
        ``"section.field" -> values``, full factorial (the first field varies slowest):
        a list, or ``{"linspace": [a, b, n]}``, ``{"logspace": [e0, e1, n]}`` (powers of 10),
        ``{"geomspace": [a, b, n]}``.
    cases : list of dict, optional
        Explicit cases (``"section.field" -> value`` each), after the grid's.
    lhs : dict, optional
        A seeded Latin hypercube, after the explicit cases:
        ``{"samples": 20, "seed": 1, "initial.theta0_deg": [10, 30],
        "disk.youngs_modulus": {"loguniform": [5e10, 4e11]}}``.
    overrides : dict, optional
        ``"section.field" -> value`` applied to every case (a sweep file's ``[set]``).
    dt : float, optional
        Spacing of the common time grid [s] (default 0.01).
    variables : list of str, optional
        Result variables to keep (default all).
    out : str or Path, optional
        Write the sweep there (per-case files as they finish, ``sweep.nc``, ``summary.csv``, ``summary.parquet``);
        default: a temporary folder, removed afterwards.
    workers : int, optional
        Local worker processes (default: every core; 0: in this process).  With local
        processes, call this under ``if __name__ == "__main__":`` in a script.
    scheduler : str or distributed.Client, optional
        A dask.distributed cluster to run on instead.
    resume, force : bool
        See :func:`run_sweep` (only with ``out``).
    progress : bool
        Show a progress bar.
    format : str
        ``"netcdf"`` or ``"zarr"`` (for ``out``).

    Returns
    -------
    xarray.Dataset
        Dims ``case`` x ``t``: the result variables on the common grid (NaN after a case's
        end), every summary field per case (``status``, ``t_final_s``, ...), the swept fields
        as coordinates along ``case``, ``config`` (each case's TOML).

    Raises
    ------
    ConfigError
        For any bad field, value or case, before anything runs.
    KeyboardInterrupt
        When interrupted (with ``out``, the finished cases are kept: rerun with ``resume=True``).
    """
    import warnings

    spec = build_spec(base, grid=grid, cases=cases, lhs=lhs, overrides=overrides, dt=dt, variables=variables,
                      format=format)
    for w in spec.warnings:
        warnings.warn(w, stacklevel=2)
    if out is None:
        if resume:
            raise ConfigError("resume", "needs out=DIR (the folder of the sweep to finish)")
        with tempfile.TemporaryDirectory(prefix="eulerdisk-sweep-") as tmp:
            outcome = run_sweep(spec, tmp, workers=workers, scheduler=scheduler, progress=progress,
                                echo=_warn, write_outputs=False)
            ds = outcome.dataset
    else:
        outcome = run_sweep(spec, out, workers=workers, scheduler=scheduler, resume=resume, force=force,
                            progress=progress, echo=_warn)
        ds = outcome.dataset
    if outcome.interrupted:
        raise KeyboardInterrupt
    return ds


def _warn(msg: str) -> None:
    import warnings

    warnings.warn(msg.removeprefix("eulerdisk: warning: "), RuntimeWarning, stacklevel=3)
